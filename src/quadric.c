/*
 * quadric.c - ray-surface roots for planes, spheres, cylinders and cones.
 * Quadrics are solved in their canonical frame, where the coefficients are
 * small and well scaled whatever the scene's size and position, and every
 * point enters relative to the surface's anchor (internal.h), so that a
 * scene far from the world origin keeps the digits of its own size.
 */
#include <math.h>
#include <string.h>

#include "quadric.h"
#include "vec.h"

/* Roots of a t^2 + b t + c = 0 without cancellation: q = -(b + sign(b)
 * sqrt(disc)) / 2, roots q/a and c/q.  disc = b^2 - 4ac comes from the
 * caller, computed without cancellation.  *shape is where a t^2 + b t + c
 * <= 0 (enum quad_shape), read off the same numbers as the roots. */
static int solve_quadratic(double a, double b, double c, double disc,
                           double t[2], int *shape)
{
	*shape = isnan(a) || isnan(b) || isnan(c) ? QS_UNDEFINED :
	         a > 0 ? QS_BETWEEN : QS_OUTSIDE;
	if (a == 0) {
		/* linear: b t + c = 0 (disc equals b^2 only up to rounding) */
		if (b == 0 || !isfinite(b) || !isfinite(c)) {
			if (*shape != QS_UNDEFINED)
				*shape = b != 0 ? QS_UNDEFINED : c <= 0 ? QS_ALL : QS_NONE;
			return 0;
		}
		t[0] = -c / b;
		if (*shape != QS_UNDEFINED)
			*shape = b > 0 ? QS_BELOW : QS_ABOVE;
		return 1;
	}
	if (disc < 0 || !isfinite(disc)) {
		if (*shape != QS_UNDEFINED)
			*shape = !(disc < 0) ? QS_UNDEFINED : a > 0 ? QS_NONE : QS_ALL;
		return 0;
	}
	double sq = sqrt(disc);
	double q = -0.5 * (b + (b >= 0 ? sq : -sq));
	if (q == 0) {
		/* b == 0 and disc == 0: then c == 0 and the double root is 0 */
		t[0] = t[1] = 0;
		return 2;
	}
	double r0 = q / a, r1 = c / q;
	if (r0 <= r1) {
		t[0] = r0; t[1] = r1;
	} else {
		t[0] = r1; t[1] = r0;
	}
	if (isnan(r0) || isnan(r1))
		*shape = QS_UNDEFINED;
	return 2;
}

/* The local point L (x) + rel of x, a point relative to the anchor. */
static void local_rel(const surface *s, const double x[3], double q[3])
{
	m34_vector(q, s->m, x);
	v3_add(q, q, s->rel);
}

void quad_local(const surface *s, const double p[3], double q[3])
{
	double x[3];
	v3_sub(x, p, s->o);
	local_rel(s, x, q);
}

void quad_origin(const surface *s, const double o[3], double lo[3])
{
	/* o - anchor is exact for an origin near the scene, and accurate to
	 * its own size otherwise: the roots keep the digits of the distance
	 * from the ray's origin, not of the distance from the world's */
	double x[3];
	v3_sub(x, o, s->o);
	if (s->kind == SURF_PLANE)
		lo[0] = s->rel[0] - v3_dot(s->n, x);
	else
		local_rel(s, x, lo);
}

int quad_span_from(const surface *s, const double lo[3], const double d[3],
                   double t[2], int *shape)
{
	if (s->kind == SURF_PLANE) {
		/* f = -num + t den along the ray */
		double den = v3_dot(s->n, d), num = lo[0];
		if (den == 0) {
			*shape = isnan(num) ? QS_UNDEFINED : num >= 0 ? QS_ALL : QS_NONE;
			return 0;
		}
		t[0] = num / den;
		*shape = isnan(t[0]) ? QS_UNDEFINED : den > 0 ? QS_BELOW : QS_ABOVE;
		return 1;
	}
	double ld[3];
	m34_vector(ld, s->m, d);
	/* b^2 - 4ac by Lagrange's identity, (lo.ld)^2 - (lo.lo)(ld.ld) =
	 * -|lo x ld|^2 (with the cone's signs), from the components w_ij =
	 * lo_i ld_j - lo_j ld_i: the squares of b and 4ac cancel when the
	 * origin is far from the surface (a unit sphere at distance 1e8 lost
	 * every digit of its discriminant), their difference does not. */
	double w01 = lo[0] * ld[1] - lo[1] * ld[0];
	double w02 = lo[0] * ld[2] - lo[2] * ld[0];
	double w12 = lo[1] * ld[2] - lo[2] * ld[1];
	double a, b, c, disc;
	switch (s->kind) {
	case SURF_SPHERE:
		a = v3_dot(ld, ld);
		b = 2 * v3_dot(lo, ld);
		c = v3_dot(lo, lo) - 1;
		disc = 4 * (a - (w01 * w01 + w02 * w02 + w12 * w12));
		break;
	case SURF_CYLINDER:
		a = ld[0] * ld[0] + ld[1] * ld[1];
		b = 2 * (lo[0] * ld[0] + lo[1] * ld[1]);
		c = lo[0] * lo[0] + lo[1] * lo[1] - 1;
		disc = 4 * (a - w01 * w01);
		break;
	default: /* SURF_CONE */
		a = ld[0] * ld[0] + ld[1] * ld[1] - ld[2] * ld[2];
		b = 2 * (lo[0] * ld[0] + lo[1] * ld[1] - lo[2] * ld[2]);
		c = lo[0] * lo[0] + lo[1] * lo[1] - lo[2] * lo[2];
		disc = 4 * (w02 * w02 + w12 * w12 - w01 * w01);
		break;
	}
	return solve_quadratic(a, b, c, disc, t, shape);
}

int quad_span(const surface *s, const double o[3], const double d[3],
              double t[2], int *shape)
{
	double lo[3];
	quad_origin(s, o, lo);
	return quad_span_from(s, lo, d, t, shape);
}

int quad_roots(const surface *s, const double o[3], const double d[3],
               double t[2])
{
	int shape;
	return quad_span(s, o, d, t, &shape);
}

double quad_eval_rel(const surface *s, const double x[3])
{
	if (s->kind == SURF_PLANE)
		return v3_dot(s->n, x) - s->rel[0];
	double q[3];
	local_rel(s, x, q);
	switch (s->kind) {
	case SURF_SPHERE: return q[0] * q[0] + q[1] * q[1] + q[2] * q[2] - 1;
	case SURF_CYLINDER: return q[0] * q[0] + q[1] * q[1] - 1;
	default: return q[0] * q[0] + q[1] * q[1] - q[2] * q[2];
	}
}

double quad_eval(const surface *s, const double p[3])
{
	double x[3];
	v3_sub(x, p, s->o);
	return quad_eval_rel(s, x);
}

void quad_gradient_rel(const surface *s, const double x[3], double g[3])
{
	if (s->kind == SURF_PLANE) {
		v3_copy(g, s->n);
		return;
	}
	double q[3], lg[3];
	local_rel(s, x, q);
	switch (s->kind) {
	case SURF_SPHERE: v3_set(lg, 2 * q[0], 2 * q[1], 2 * q[2]); break;
	case SURF_CYLINDER: v3_set(lg, 2 * q[0], 2 * q[1], 0); break;
	default: v3_set(lg, 2 * q[0], 2 * q[1], -2 * q[2]); break;
	}
	m34_tvector(g, s->m, lg);
}

void quad_gradient(const surface *s, const double p[3], double g[3])
{
	double x[3];
	v3_sub(x, p, s->o);
	quad_gradient_rel(s, x, g);
}

void quad_plane_from_local(surface *s, const double a[3], double b,
                           const double inv[12])
{
	/* a.(inv p) + b = (inv^T a).p + (a.t_inv + b) */
	double n[3];
	m34_tvector(n, inv, a);
	double off = a[0] * inv[3] + a[1] * inv[7] + a[2] * inv[11] + b;
	double len = v3_len(n);
	memset(s, 0, sizeof *s);
	s->kind = SURF_PLANE;
	v3_scale(s->n, n, 1.0 / len);
	s->d = -off / len;
	s->rel[0] = s->d;
}

void quad_make(surface *s, int kind, const double world_to_local[12])
{
	memset(s, 0, sizeof *s);
	s->kind = (uint8_t)kind;
	memcpy(s->m, world_to_local, sizeof s->m);
	v3_set(s->rel, s->m[3], s->m[7], s->m[11]);
}

void quad_anchor(surface *s, const double origin[3])
{
	v3_copy(s->o, origin);
	if (s->kind == SURF_PLANE) {
		s->rel[0] = s->d;
		s->d = s->rel[0] + v3_dot(s->n, origin);
		return;
	}
	double lo[3];
	v3_set(s->rel, s->m[3], s->m[7], s->m[11]);
	m34_vector(lo, s->m, origin);
	s->m[3] = s->rel[0] - lo[0];
	s->m[7] = s->rel[1] - lo[1];
	s->m[11] = s->rel[2] - lo[2];
}
