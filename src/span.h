/* span.h - the solid along one ray as sorted closed intervals (Roth's ray
 * casting): each leaf's from its surfaces' roots, combined up the tree by
 * the set operations.  A first hit then costs one pass over the tree,
 * instead of one inclusion test for every candidate root in front of it. */
#ifndef VC_SPAN_H
#define VC_SPAN_H

#include <math.h>
#include <string.h>

#include "internal.h"
#include "quadric.h"
#include "vec.h"

/* One interval [lo, hi] of the ray in the solid; each end is a root of
 * surface s (-1: infinite), with the solid on side d of it there (1: on
 * f <= 0, 2: on f >= 0), as csg_classify's masks mean it. */
typedef struct span {
	double lo, hi;
	int32_t slo, shi;
	uint8_t dlo, dhi;
} span;

/* Per-surface roots of the current ray. */
typedef struct span_root {
	double t[2];
	int8_t n, shape;
} span_root;

typedef struct span_frame {
	int32_t node, base, left;
	uint8_t phase;
} span_frame;

/* Where the work is counted: the thread's counters. */
typedef struct span_tally {
	uint64_t *envelope_tests, *surface_tests;
} span_tally;

/* Per-thread scratch; all NULL for a scene too large for it (span_fits). */
typedef struct span_scratch {
	span *iv;
	size_t cap;
	span_root *root;
	uint32_t *stamp;
	uint32_t ray;
	span_frame *frames;
	/* each surface's quad_origin terms of the eye, made when a ray from
	 * it first meets the surface in this render (eye_stamp[sf] ==
	 * eye_epoch; epoch 0: no eye) */
	double eye[3];
	double (*at_eye)[3];
	uint32_t *eye_stamp, eye_epoch;
	bool from_eye;  /* span_list's ray starts at the eye */
} span_scratch;

/* Whether the scene's trees are small enough for spans: the intervals a
 * ray can need are bounded by its primitives' half-spaces. */
bool span_fits(const vc_scene *s);
vc_status span_scratch_init(const vc_scene *s, span_scratch *w);
void span_scratch_free(const vc_scene *s, span_scratch *w);

/* The origin of this render's primary rays, whose roots then skip the
 * origin's terms (nothing for a scratch without spans). */
void span_set_eye(const vc_scene *s, span_scratch *w, const double eye[3]);

/* Whether o is the eye span_set_eye gave. */
static inline bool span_at_eye(const span_scratch *w, const double o[3])
{
	return w->eye_epoch != 0 && memcmp(o, w->eye, sizeof w->eye) == 0;
}

/* quad_span of surface sf along o + t d, from the eye's terms when
 * from_eye (o is the eye: span_at_eye), bit for bit. */
static inline int span_quad_from(const vc_scene *s, span_scratch *w,
                                 int32_t sf, bool from_eye, const double o[3],
                                 const double d[3], double t[2], int *shape)
{
	const surface *u = &s->surf[sf];
	if (!from_eye)
		return quad_span(u, o, d, t, shape);
	if (w->eye_stamp[sf] != w->eye_epoch) {
		w->eye_stamp[sf] = w->eye_epoch;
		quad_origin(u, o, w->at_eye[sf]);
	}
	return quad_span_from(u, w->at_eye[sf], d, t, shape);
}

/* The same for one surface of a ray: o compared with the eye here. */
static inline int span_quad(const vc_scene *s, span_scratch *w, int32_t sf,
                            const double o[3], const double d[3],
                            double t[2], int *shape)
{
	return span_quad_from(s, w, sf, span_at_eye(w, o), o, d, t, shape);
}

/* Whether the ray o + t d (d of unit length) meets envelope e, inflated
 * by tol, for some t in [tmin, tmax].  The distance of the centre from
 * the line is computed directly, so a far-away ray does not lose it to
 * cancellation. */
static inline bool span_env_meets(const sphere_env *e, double tol,
                                  const double o[3], const double d[3],
                                  double tmin, double tmax)
{
	if (e->r == INFINITY)
		return true;
	if (e->r < 0)
		return false;
	double oc[3], perp[3];
	v3_sub(oc, e->c, o);
	double tc = v3_dot(oc, d);
	v3_madd(perp, oc, -tc, d);
	double r = e->r + tol;
	double h2 = r * r - v3_dot(perp, perp);
	if (h2 < 0)
		return false;
	double h = sqrt(h2);
	return tc + h >= tmin && tc - h <= tmax;
}

/* The intervals of the tree nodes[0..root] along o + t d that may hold
 * a boundary point in (tmin, tmax), sorted, into *list (w's scratch, good
 * until its next ray): their count, -1 when some root met is not a
 * number. */
long span_list(const vc_scene *s, span_scratch *w, span_tally *tally,
               const node *nodes, int32_t root, const double o[3],
               const double d[3], double tmin, double tmax,
               const span **list);

/* The first boundary point in (tmin, tmax) of the tree nodes[0..root]
 * (post-order) along o + t d, but the root skip_t of surface skip_surf
 * (-1: none): 1 with *t, *surf and *side, 0 when there is none, -1 when
 * some root met is not a number (overflow): the caller then asks the
 * inclusion test. */
int span_first_hit(const vc_scene *s, span_scratch *w, span_tally *tally,
                   const node *nodes, int32_t root, const double o[3],
                   const double d[3], double tmin, double tmax,
                   int32_t skip_surf, double skip_t, double *t,
                   int32_t *surf, uint8_t *side);

#endif
