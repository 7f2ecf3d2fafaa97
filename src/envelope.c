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

/* The farthest distance from c to the ellipse e + a cos th + b sin th:
 * the maximum over 256 samples plus the longest possible gap between a
 * point of the ellipse and its nearest sample, which makes it a bound. */
static double ellipse_reach(const double c[3], const double e[3],
                            const double a[3], const double b[3])
{
	const int n = 256;
	double best = 0;
	for (int i = 0; i < n; i++) {
		double th = 2 * 3.14159265358979323846 * i / n;
		double p[3];
		v3_madd(p, e, cos(th), a);
		v3_madd(p, p, sin(th), b);
		best = fmax(best, v3_dist(p, c));
	}
	return best + (v3_len(a) + v3_len(b)) * (3.14159265358979323846 / n);
}

sphere_env env_two_ellipses(const double e0[3], const double a0[3],
                            const double b0[3], const double e1[3],
                            const double a1[3], const double b1[3])
{
	/* The best centre lies on the axis; try points along it. */
	sphere_env best = { { 0, 0, 0 }, INFINITY };
	for (int i = 0; i <= 32; i++) {
		double c[3], axis[3];
		v3_sub(axis, e1, e0);
		v3_madd(c, e0, i / 32.0, axis);
		double r = fmax(ellipse_reach(c, e0, a0, b0),
		                ellipse_reach(c, e1, a1, b1));
		if (r < best.r)
			best = make_env(c, r);
	}
	return best;
}
