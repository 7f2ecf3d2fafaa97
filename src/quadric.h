/* quadric.h - one surface: ray roots, implicit value, gradient. */
#ifndef VC_QUADRIC_H
#define VC_QUADRIC_H

#include "internal.h"

/* The roots t of o + t d on surface s, ascending, in the surface's own
 * frame by the stable quadratic form; returns how many (0, 1 or 2).  A
 * tangent ray gives its double root twice. */
int quad_roots(const surface *s, const double o[3], const double d[3],
               double t[2]);

/* Where f <= 0 along a ray, as quad_span gives it with the roots t0 <= t1
 * it returns: nowhere, everywhere, t <= t0, t >= t0, t0 <= t <= t1, or
 * outside (t0, t1); undefined when the numbers are not (NaN), which puts
 * the ray in neither half-space, as quad_eval's NaN does. */
enum quad_shape {
	QS_NONE, QS_ALL, QS_BELOW, QS_ABOVE, QS_BETWEEN, QS_OUTSIDE, QS_UNDEFINED
};

/* quad_roots' roots, bit for bit, and the shape of f <= 0 between them. */
int quad_span(const surface *s, const double o[3], const double d[3],
              double t[2], int *shape);

/* quad_span in two steps, for rays that share their origin o (a
 * render's primary rays): the terms of o alone, into lo (a plane's
 * needs lo[0] only), then the roots along d from them, bit for bit
 * quad_span's. */
void quad_origin(const surface *s, const double o[3], double lo[3]);
int quad_span_from(const surface *s, const double lo[3], const double d[3],
                   double t[2], int *shape);

/* f(p): <= 0 on the surface's solid side; a signed distance for planes. */
double quad_eval(const surface *s, const double p[3]);

/* The world-space gradient of f at p (not normalised): it points out of
 * the solid side. */
void quad_gradient(const surface *s, const double p[3], double g[3]);

/* The same at the point s->o + x, given by x: exact for points of the
 * compiled frame, which share the anchor (merge.c works there). */
double quad_eval_rel(const surface *s, const double x[3]);
void quad_gradient_rel(const surface *s, const double x[3], double g[3]);

/* The point p in the surface's canonical frame. */
void quad_local(const surface *s, const double p[3], double q[3]);

/* Makes a plane surface from the half-space a.q + b <= 0 of local points q,
 * mapped to the world by p = M q.  inv is the inverse of M. */
void quad_plane_from_local(surface *s, const double a[3], double b,
                           const double inv[12]);

/* Makes a quadric surface of the given kind whose canonical frame is
 * reached from the world by the map world_to_local.  Both makers anchor
 * the surface at the world origin. */
void quad_make(surface *s, int kind, const double world_to_local[12]);

/* Re-anchors a surface made in the frame whose origin is the world point
 * origin (its maps act on p - origin): it keeps those maps as its exact
 * form and its world form becomes theirs moved by origin, rounded. */
void quad_anchor(surface *s, const double origin[3]);

#endif
