/*
 * envelope.c - bounding spheres (PAPER.md section 3).  Spheres were chosen
 * for the cheapness of their test, not their tightness; each operation
 * keeps the envelope as small as is cheap to prove.
 */
#include <math.h>

#include "envelope.h"
#include "vec.h"

static sphere_env make_env(const double c[3], double r)
{
	sphere_env e;
	v3_copy(e.c, c);
	e.r = r;
	return e;
}

sphere_env env_union(sphere_env a, sphere_env b)
{
	if (a.r < 0)
		return b;
	if (b.r < 0)
		return a;
	if (a.r == INFINITY || b.r == INFINITY) {
		double z[3] = { 0, 0, 0 };
		return make_env(z, INFINITY);
	}
	double d = v3_dist(a.c, b.c);
	if (d + b.r <= a.r)
		return a;
	if (d + a.r <= b.r)
		return b;
	double r = 0.5 * (d + a.r + b.r);
	double dir[3], c[3];
	v3_sub(dir, b.c, a.c);
	v3_madd(c, a.c, (r - a.r) / d, dir);
	/* rounding of the centre must not let either sphere poke out */
	double need = fmax(v3_dist(c, a.c) + a.r, v3_dist(c, b.c) + b.r);
	return make_env(c, fmax(r, need));
}

sphere_env env_intersection(sphere_env a, sphere_env b)
{
	if (a.r < 0)
		return a;
	if (b.r < 0)
		return b;
	if (a.r == INFINITY)
		return b;
	if (b.r == INFINITY)
		return a;
	sphere_env small = a.r <= b.r ? a : b;
	double d = v3_dist(a.c, b.c);
	if (d > a.r + b.r) {
		sphere_env e = a;
		e.r = -1;
		return e;
	}
	if (d == 0 || d + small.r <= fmax(a.r, b.r))
		return small;
	/* Both caps of the lens are less than hemispheres when the plane of
	 * the intersection circle lies between the centres; then the circle's
	 * own sphere holds the lens. */
	double x = (d * d + a.r * a.r - b.r * b.r) / (2 * d);
	if (x <= 0 || x >= d)
		return small;
	double h = sqrt(fmax(0.0, a.r * a.r - x * x));
	if (h >= small.r)
		return small;
	double dir[3], c[3];
	v3_sub(dir, b.c, a.c);
	v3_madd(c, a.c, x / d, dir);
	return make_env(c, h * (1 + 1e-12));
}

/* For the ellipse e + a cos th + b sin th seen from c, with w = e - c:
 * |p - c|^2 = |w|^2 + 2 (w.a cos th + w.b sin th) + |a cos th + b sin th|^2,
 * and each varying term is at most its own maximum, sqrt((w.a)^2 + (w.b)^2)
 * and the larger eigenvalue of the Gram matrix of a, b.  So the square of
 * the farthest distance is at most |w|^2 + 2 alpha + lambda (exact when w is
 * normal to the ellipse's plane, as for an untransformed cylinder's axis). */
typedef struct ellipse_terms {
	double alpha_dir;  /* sqrt((d.a)^2 + (d.b)^2) for the axis d */
	double lambda;     /* the Gram matrix's larger eigenvalue */
} ellipse_terms;

static ellipse_terms ellipse_terms_of(const double d[3], const double a[3],
                                      const double b[3])
{
	ellipse_terms t;
	double aa = v3_dot(a, a), bb = v3_dot(b, b), ab = v3_dot(a, b);
	double da = v3_dot(d, a), db = v3_dot(d, b);
	double h = 0.5 * (aa - bb);
	t.alpha_dir = sqrt(da * da + db * db);
	t.lambda = 0.5 * (aa + bb) + sqrt(h * h + ab * ab);
	return t;
}

/* The axis-aligned box of both ellipses, whose half-extent along k is
 * sqrt(a_k^2 + b_k^2) about e; its circumsphere is the fallback when the
 * axial bound is loose (a sheared primitive). */
static sphere_env box_sphere(const double e0[3], const double a0[3],
                             const double b0[3], const double e1[3],
                             const double a1[3], const double b1[3])
{
	double lo[3], hi[3], c[3], h[3];
	for (int k = 0; k < 3; k++) {
		double r0 = sqrt(a0[k] * a0[k] + b0[k] * b0[k]);
		double r1 = sqrt(a1[k] * a1[k] + b1[k] * b1[k]);
		lo[k] = fmin(e0[k] - r0, e1[k] - r1);
		hi[k] = fmax(e0[k] + r0, e1[k] + r1);
		c[k] = 0.5 * (lo[k] + hi[k]);
		h[k] = fmax(hi[k] - c[k], c[k] - lo[k]);
	}
	return make_env(c, v3_len(h));
}

sphere_env env_two_ellipses(const double e0[3], const double a0[3],
                            const double b0[3], const double e1[3],
                            const double a1[3], const double b1[3])
{
	/* The centre c = e0 + t D on the axis D = e1 - e0: the bound for the
	 * first end grows with t as t^2 |D|^2 + 2 t alpha0 + lambda0 and that
	 * for the second shrinks, and their difference is linear in t, so
	 * they meet at one t, the best on the axis when it lies in [0, 1]. */
	double d[3];
	v3_sub(d, e1, e0);
	double dd = v3_dot(d, d);
	ellipse_terms t0 = ellipse_terms_of(d, a0, b0);
	ellipse_terms t1 = ellipse_terms_of(d, a1, b1);
	double den = 2 * (dd + t0.alpha_dir + t1.alpha_dir);
	double t = den > 0 ? (dd + 2 * t1.alpha_dir + t1.lambda - t0.lambda) / den
	                   : 0;
	t = fmin(fmax(t, 0), 1);
	double c[3], w0[3], w1[3];
	v3_madd(c, e0, t, d);
	/* the terms again from the rounded centre, which is what is stored */
	v3_sub(w0, e0, c);
	v3_sub(w1, e1, c);
	ellipse_terms u0 = ellipse_terms_of(w0, a0, b0);
	ellipse_terms u1 = ellipse_terms_of(w1, a1, b1);
	double q = fmax(v3_dot(w0, w0) + 2 * u0.alpha_dir + u0.lambda,
	                v3_dot(w1, w1) + 2 * u1.alpha_dir + u1.lambda);
	/* a relative margin far above the few roundings of the sums, and
	 * one for the coordinates' own rounding */
	double slack = 1e-12 * (sqrt(q) + v3_len(c));
	sphere_env axial = make_env(c, sqrt(q) * (1 + 1e-12) + slack);
	sphere_env box = box_sphere(e0, a0, b0, e1, a1, b1);
	box.r = box.r * (1 + 1e-12) + 1e-12 * (box.r + v3_len(box.c));
	return box.r < axial.r ? box : axial;
}
