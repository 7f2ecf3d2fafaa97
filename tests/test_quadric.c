/*
 * test_quadric.c - ray roots, values and gradients of the four surface
 * kinds, built through the real builder and compile path (so the
 * world-to-local maps are the ones the renderer uses): hand-worked roots,
 * rays from inside, tangent and grazing rays, the degenerate a = 0 cases
 * (a ray along a cylinder's axis, a ray parallel to a cone's generator),
 * the cone's apex, planes parallel to the ray; random-ray property tests
 * over random affine maps; and the stable form of the quadratic on a case
 * where the textbook formula loses every digit.
 */
#include <float.h>
#include <string.h>

#include "quadric.h"
#include "testutil.h"
#include "vec.h"

/* ---- fixtures ------------------------------------------------------------ */

/* Compiles a scene whose only object is solid a. */
static void finish(vc_scene *s, vc_solid a)
{
	assert_int_equal(vc_object(s, a, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
}

/* The k-th surface of the given kind, in declaration order. */
static const surface *surf_of(const vc_scene *s, int kind, int k)
{
	for (int32_t i = 0; i < s->nsurf; i++)
		if (s->surf[i].kind == kind && k-- == 0)
			return &s->surf[i];
	fail_msg("no surface of kind %d number %d", kind, k);
	return NULL;
}

static vc_scene *sphere_scene(double cx, double cy, double cz, double r)
{
	vc_scene *s = vc_scene_new();
	vc_solid a;
	double c[3] = { cx, cy, cz };
	assert_non_null(s);
	assert_int_equal(vc_sphere(s, c, r, &a), VC_OK);
	finish(s, a);
	return s;
}

static vc_scene *cylinder_scene(const double f[3], const double t[3], double r)
{
	vc_scene *s = vc_scene_new();
	vc_solid a;
	assert_non_null(s);
	assert_int_equal(vc_cylinder(s, f, t, r, &a), VC_OK);
	finish(s, a);
	return s;
}

static vc_scene *cone_scene(const double f[3], const double t[3], double r0,
                            double r1)
{
	vc_scene *s = vc_scene_new();
	vc_solid a;
	assert_non_null(s);
	assert_int_equal(vc_cone(s, f, t, r0, r1, &a), VC_OK);
	finish(s, a);
	return s;
}

static int roots(const surface *sf, double ox, double oy, double oz,
                 double dx, double dy, double dz, double t[2])
{
	double o[3] = { ox, oy, oz }, d[3] = { dx, dy, dz };
	t[0] = t[1] = NAN;
	return quad_roots(sf, o, d, t);
}

/* ---- hand-worked roots: spheres ------------------------------------------ */

static void test_sphere_hand(void **state)
{
	(void)state;
	double t[2];
	vc_scene *s = sphere_scene(0, 0, 0, 1);
	assert_int_equal(s->nsurf, 1);
	const surface *sf = surf_of(s, SURF_SPHERE, 0);
	/* along x through the unit sphere from x = -5 */
	assert_int_equal(roots(sf, -5, 0, 0, 1, 0, 0, t), 2);
	assert_near(t[0], 4, 1e-15);
	assert_near(t[1], 6, 1e-15);
	/* the same ray backwards: roots -6, -4, still ascending */
	assert_int_equal(roots(sf, -5, 0, 0, -1, 0, 0, t), 2);
	assert_near(t[0], -6, 1e-15);
	assert_near(t[1], -4, 1e-15);
	/* a direction of length 2 halves t */
	assert_int_equal(roots(sf, -5, 0, 0, 2, 0, 0, t), 2);
	assert_near(t[0], 2, 1e-15);
	assert_near(t[1], 3, 1e-15);
	/* off-centre: y = 0.6 meets x^2 = 0.64 */
	assert_int_equal(roots(sf, -5, 0.6, 0, 1, 0, 0, t), 2);
	assert_near(t[0], 4.2, 1e-14);
	assert_near(t[1], 5.8, 1e-14);
	/* from inside: one root behind, one ahead */
	assert_int_equal(roots(sf, 0, 0, 0, 0, 0, 1, t), 2);
	assert_near(t[0], -1, 1e-15);
	assert_near(t[1], 1, 1e-15);
	assert_int_equal(roots(sf, 0.5, 0, 0, 1, 0, 0, t), 2);
	assert_near(t[0], -1.5, 1e-15);
	assert_near(t[1], 0.5, 1e-15);
	/* a miss */
	assert_int_equal(roots(sf, -5, 2, 0, 1, 0, 0, t), 0);
	/* values and gradients */
	double p[3] = { 2, 0, 0 }, g[3];
	assert_near(quad_eval(sf, p), 3, 1e-15);
	p[0] = 0;
	assert_near(quad_eval(sf, p), -1, 1e-15);
	vc_scene_destroy(s);

	/* a sphere of radius 2 at (1, 2, 3), from below along z */
	s = sphere_scene(1, 2, 3, 2);
	sf = surf_of(s, SURF_SPHERE, 0);
	assert_int_equal(roots(sf, 1, 2, -10, 0, 0, 1, t), 2);
	assert_near(t[0], 11, 1e-14);
	assert_near(t[1], 15, 1e-14);
	/* f = |(p - c) / r|^2 - 1, gradient 2 (p - c) / r^2 */
	double q[3] = { 1, 2, 7 };
	assert_near(quad_eval(sf, q), 3, 1e-14);
	quad_gradient(sf, q, g);
	assert_near(g[0], 0, 1e-15);
	assert_near(g[1], 0, 1e-15);
	assert_near(g[2], 2, 1e-14);
	vc_scene_destroy(s);
}

/* A tangent ray gives its double root twice; a hair outside gives none, a
 * hair inside two close roots around the tangent point, and the count
 * changes only once as the ray moves out through the tangent. */
static void test_sphere_tangent(void **state)
{
	(void)state;
	double t[2];
	vc_scene *s = sphere_scene(0, 0, 0, 1);
	const surface *sf = surf_of(s, SURF_SPHERE, 0);
	assert_int_equal(roots(sf, -5, 1, 0, 1, 0, 0, t), 2);
	assert_near(t[0], 5, 0);
	assert_near(t[1], 5, 0);
	assert_int_equal(roots(sf, -5, 1 + 1e-9, 0, 1, 0, 0, t), 0);
	assert_int_equal(roots(sf, -5, 1 - 1e-9, 0, 1, 0, 0, t), 2);
	/* x^2 = 1 - (1 - 1e-9)^2 ~= 2e-9 */
	assert_near(t[0], 5 - sqrt(2e-9), 1e-12);
	assert_near(t[1], 5 + sqrt(2e-9), 1e-12);
	int changes = 0, last = 2;
	for (int i = -1000; i <= 1000; i++) {
		double y = 1 + i * 1e-15;
		int n = roots(sf, -5, y, 0, 1, 0, 0, t);
		assert_true(n == 0 || n == 2);
		if (n == 2) {
			/* the roots stay close to the tangent point: within
			 * sqrt(1 - y^2) <= sqrt(2e-12) */
			assert_true(t[0] <= t[1]);
			assert_near(t[0], 5, 1.5e-6);
			assert_near(t[1], 5, 1.5e-6);
		}
		if (n != last)
			changes++;
		last = n;
	}
	assert_int_equal(changes, 1);
	vc_scene_destroy(s);

	/* radius 3 (an inexact 1/3 in the map): tangent at x = 0 */
	s = sphere_scene(0, 0, 0, 3);
	sf = surf_of(s, SURF_SPHERE, 0);
	int n = roots(sf, -15, 3, 0, 1, 0, 0, t);
	assert_true(n == 0 || n == 2);
	if (n == 2) {
		assert_near(t[0], 15, 1e-6);
		assert_near(t[1], 15, 1e-6);
	}
	assert_int_equal(roots(sf, -15, 3 * (1 + 1e-9), 0, 1, 0, 0, t), 0);
	assert_int_equal(roots(sf, -15, 3 * (1 - 1e-9), 0, 1, 0, 0, t), 2);
	vc_scene_destroy(s);
}

/* ---- cylinders ------------------------------------------------------------ */

static void test_cylinder_hand(void **state)
{
	(void)state;
	double t[2];
	double f[3] = { 0, 0, -1 }, to[3] = { 0, 0, 1 };
	vc_scene *s = cylinder_scene(f, to, 1);
	/* the lateral surface and two caps */
	assert_int_equal(s->nsurf, 3);
	const surface *cy = surf_of(s, SURF_CYLINDER, 0);
	assert_int_equal(roots(cy, -5, 0, 0, 1, 0, 0, t), 2);
	assert_near(t[0], 4, 1e-15);
	assert_near(t[1], 6, 1e-15);
	/* the surface is infinite: z does not matter */
	assert_int_equal(roots(cy, -5, 0, 100, 1, 0, 0, t), 2);
	assert_near(t[0], 4, 1e-15);
	assert_near(t[1], 6, 1e-15);
	/* oblique: the axial component of d is ignored, the radial one is
	 * (1, 0) so the roots are the same */
	assert_int_equal(roots(cy, -5, 0, 0, 1, 0, 7, t), 2);
	assert_near(t[0], 4, 1e-15);
	assert_near(t[1], 6, 1e-15);
	/* along the axis, inside or outside: a = 0, b = 0, no roots */
	assert_int_equal(roots(cy, 0.5, 0, -5, 0, 0, 1, t), 0);
	assert_int_equal(roots(cy, 0, 0, -5, 0, 0, -3, t), 0);
	assert_int_equal(roots(cy, 3, 0, -5, 0, 0, 1, t), 0);
	/* the caps are the planes z = -1 and z = 1 */
	const surface *c0 = surf_of(s, SURF_PLANE, 0), *c1 = surf_of(s, SURF_PLANE, 1);
	assert_int_equal(roots(c0, 0.5, 0, -5, 0, 0, 1, t), 1);
	assert_near(t[0], 4, 1e-15);
	assert_int_equal(roots(c1, 0.5, 0, -5, 0, 0, 1, t), 1);
	assert_near(t[0], 6, 1e-15);
	/* tangent to the side */
	assert_int_equal(roots(cy, -5, 1, 0, 1, 0, 0, t), 2);
	assert_near(t[0], 5, 0);
	assert_near(t[1], 5, 0);
	assert_int_equal(roots(cy, -5, 1 + 1e-9, 0, 1, 0, 0, t), 0);
	/* from inside */
	assert_int_equal(roots(cy, 0, 0, 0, 0, 1, 0, t), 2);
	assert_near(t[0], -1, 1e-15);
	assert_near(t[1], 1, 1e-15);
	/* values: x^2 + y^2 - 1, and the gradient has no axial part */
	double p[3] = { 3, 4, 9 }, g[3];
	assert_near(quad_eval(cy, p), 24, 1e-13);
	quad_gradient(cy, p, g);
	assert_near(g[0], 6, 1e-14);
	assert_near(g[1], 8, 1e-14);
	assert_near(g[2], 0, 1e-15);
	vc_scene_destroy(s);

	/* radius 2 along y through x = 1: x in [-1, 3] on the ray y = 0, z = 0 */
	double f2[3] = { 1, -1, 0 }, t2[3] = { 1, 1, 0 };
	s = cylinder_scene(f2, t2, 2);
	cy = surf_of(s, SURF_CYLINDER, 0);
	assert_int_equal(roots(cy, -5, 0, 0, 1, 0, 0, t), 2);
	assert_near(t[0], 4, 1e-14);
	assert_near(t[1], 8, 1e-14);
	/* along the axis direction (0, 1, 0): no roots */
	assert_int_equal(roots(cy, 1.5, -10, 0.5, 0, 1, 0, t), 0);
	vc_scene_destroy(s);
}

/* ---- cones ---------------------------------------------------------------- */

static void test_cone_hand(void **state)
{
	(void)state;
	double t[2];
	/* apex at the origin, radius 1 at z = 1: the cone x^2 + y^2 = z^2 */
	double f[3] = { 0, 0, 0 }, to[3] = { 0, 0, 1 };
	vc_scene *s = cone_scene(f, to, 0, 1);
	const surface *co = surf_of(s, SURF_CONE, 0);
	/* across the axis at z = 0.5: radius 0.5 */
	assert_int_equal(roots(co, -5, 0, 0.5, 1, 0, 0, t), 2);
	assert_near(t[0], 4.5, 1e-15);
	assert_near(t[1], 5.5, 1e-15);
	/* the double cone: z = -0.5 too */
	assert_int_equal(roots(co, -5, 0, -0.5, 1, 0, 0, t), 2);
	assert_near(t[0], 4.5, 1e-15);
	assert_near(t[1], 5.5, 1e-15);
	/* through the apex, across the axis: double root at the apex */
	assert_int_equal(roots(co, -2, 0, 0, 1, 0, 0, t), 2);
	assert_near(t[0], 2, 0);
	assert_near(t[1], 2, 0);
	/* through the apex along the axis */
	assert_int_equal(roots(co, 0, 0, -5, 0, 0, 1, t), 2);
	assert_near(t[0], 5, 0);
	assert_near(t[1], 5, 0);
	/* through the apex from outside the nappes, at slope 2 */
	assert_int_equal(roots(co, -1, 0, -2, 1, 0, 2, t), 2);
	assert_near(t[0], 1, 0);
	assert_near(t[1], 1, 0);
	/* parallel to the generator (1, 0, 1): a = 0, one root.
	 * From (0, 0, 1): -2t - 1 = 0 at t = -0.5, the point (-0.5, 0, 0.5). */
	assert_int_equal(roots(co, 0, 0, 1, 1, 0, 1, t), 1);
	assert_near(t[0], -0.5, 1e-15);
	/* from (-3, 0, 1): -8t + 8 = 0 at t = 1, the point (-2, 0, 2) */
	assert_int_equal(roots(co, -3, 0, 1, 1, 0, 1, t), 1);
	assert_near(t[0], 1, 1e-15);
	/* parallel to a generator, in the plane y = 0.5: a = 0 again;
	 * from (0, 0.5, 1), t^2 + 0.25 = (1 + t)^2 at t = -0.375 */
	assert_int_equal(roots(co, 0, 0.5, 1, 1, 0, 1, t), 1);
	assert_near(t[0], -0.375, 1e-15);
	/* on the generator itself: f = 0 along the whole ray, no root */
	assert_int_equal(roots(co, 1, 0, 1, 1, 0, 1, t), 0);
	/* a miss: a ray at z = 3 outside the radius 3 */
	assert_int_equal(roots(co, -5, 3.5, 3, 1, 0, 0, t), 0);
	/* value and gradient at (1, 0, 1): f = 0, outward normal (1, 0, -1) */
	double p[3] = { 1, 0, 1 }, g[3];
	assert_near(quad_eval(co, p), 0, 1e-15);
	quad_gradient(co, p, g);
	assert_near(g[0], 2, 1e-15);
	assert_near(g[1], 0, 1e-15);
	assert_near(g[2], -2, 1e-15);
	p[0] = 0;
	assert_true(quad_eval(co, p) < 0);   /* on the axis: the solid side */
	vc_scene_destroy(s);

	/* a truncated cone, radius 2 at z = 0 to radius 1 at z = 2: apex at
	 * z = 4, half-angle atan(1/2); across at z = 2 the radius is 1 */
	double f2[3] = { 0, 0, 0 }, t2[3] = { 0, 0, 2 };
	s = cone_scene(f2, t2, 2, 1);
	co = surf_of(s, SURF_CONE, 0);
	assert_int_equal(roots(co, 0, -5, 2, 0, 1, 0, t), 2);
	assert_near(t[0], 4, 1e-14);
	assert_near(t[1], 6, 1e-14);
	/* through the apex (0, 0, 4) */
	assert_int_equal(roots(co, -3, 0, 4, 1, 0, 0, t), 2);
	assert_near(t[0], 3, 1e-14);
	assert_near(t[1], 3, 1e-14);
	/* parallel to the generator from (2, 0, 0) to (0, 0, 4), d = (-1, 0, 2),
	 * from (0, 0, -2) on the axis: |x| = t against r(z) = 2 - z / 2 =
	 * 3 - t, so t = 1.5 */
	assert_int_equal(roots(co, 0, 0, -2, -1, 0, 2, t), 1);
	assert_near(t[0], 1.5, 1e-14);
	vc_scene_destroy(s);
}

/* ---- planes --------------------------------------------------------------- */

static void test_plane_hand(void **state)
{
	(void)state;
	double t[2];
	vc_scene *s = vc_scene_new();
	vc_solid a;
	double n[3] = { 0, 0, 2 };
	/* 2z <= 4: the plane z = 2, normalised to n = (0, 0, 1), d = 2 */
	assert_int_equal(vc_halfspace(s, n, 4, &a), VC_OK);
	finish(s, a);
	const surface *pl = surf_of(s, SURF_PLANE, 0);
	assert_near(pl->n[2], 1, 0);
	assert_near(pl->d, 2, 0);
	assert_int_equal(roots(pl, 0, 0, 0, 0, 0, 1, t), 1);
	assert_near(t[0], 2, 0);
	assert_int_equal(roots(pl, 7, -3, 5, 0, 0, -2, t), 1);
	assert_near(t[0], 1.5, 0);
	assert_int_equal(roots(pl, 0, 0, 5, 0, 0, 1, t), 1);
	assert_near(t[0], -3, 0);
	/* parallel: no root, whether off the plane or in it */
	assert_int_equal(roots(pl, 0, 0, 0, 1, 1, 0, t), 0);
	assert_int_equal(roots(pl, 0, 0, 2, 1, 0, 0, t), 0);
	/* starting on it */
	assert_int_equal(roots(pl, 3, 4, 2, 1, 1, 1, t), 1);
	assert_near(t[0], 0, 0);
	/* f is a signed distance: <= 0 on the solid side */
	double p[3] = { 5, 5, -1 }, g[3];
	assert_near(quad_eval(pl, p), -3, 0);
	p[2] = 10;
	assert_near(quad_eval(pl, p), 8, 0);
	quad_gradient(pl, p, g);
	assert_near(g[2], 1, 0);
	vc_scene_destroy(s);

	/* the six planes of a box, in declaration order x-, x+, y-, y+, z-, z+ */
	s = vc_scene_new();
	double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 2, 3 };
	assert_int_equal(vc_box(s, lo, hi, &a), VC_OK);
	finish(s, a);
	assert_int_equal(s->nsurf, 6);
	const double want_t[6] = { 1, 2, 1, 3, 1, 4 };
	for (int i = 0; i < 6; i++) {
		const surface *b = surf_of(s, SURF_PLANE, i);
		int ax = i / 2;
		double o[3] = { 0.5, 1, 1.5 }, d[3] = { 0, 0, 0 };
		o[ax] = -1;
		d[ax] = 1;
		assert_int_equal(quad_roots(b, o, d, t), 1);
		assert_near(t[0], want_t[i], 1e-15);
		/* the other two axes are parallel to this plane */
		for (int k = 1; k < 3; k++) {
			double d2[3] = { 0, 0, 0 };
			d2[(ax + k) % 3] = 1;
			assert_int_equal(quad_roots(b, o, d2, t), 0);
		}
		/* the box centre is on the solid side of every plane */
		double c[3] = { 0.5, 1, 1.5 };
		assert_true(quad_eval(b, c) < 0);
		/* the gradient points out of the box */
		double g2[3];
		quad_gradient(b, c, g2);
		assert_near(g2[ax], i % 2 ? 1 : -1, 0);
	}
	vc_scene_destroy(s);
}

/* quad_make and quad_plane_from_local directly, without the builder. */
static void test_direct_construction(void **state)
{
	(void)state;
	double t[2];
	surface sf;
	/* a sphere of radius 2 at (3, 0, 0): world -> local (p - c) / 2 */
	double m[12] = { 0.5, 0, 0, -1.5, 0, 0.5, 0, 0, 0, 0, 0.5, 0 };
	quad_make(&sf, SURF_SPHERE, m);
	assert_int_equal(sf.kind, SURF_SPHERE);
	assert_int_equal(roots(&sf, 0, 0, 0, 1, 0, 0, t), 2);
	assert_near(t[0], 1, 1e-15);
	assert_near(t[1], 5, 1e-15);
	/* the plane x <= 1 in a local frame that the world reaches by
	 * p = 2 q + (1, 0, 0): the world plane x <= 3; inv maps world to local */
	double a[3] = { 1, 0, 0 };
	double inv[12] = { 0.5, 0, 0, -0.5, 0, 0.5, 0, 0, 0, 0, 0.5, 0 };
	quad_plane_from_local(&sf, a, -1, inv);
	assert_int_equal(sf.kind, SURF_PLANE);
	assert_near(sf.n[0], 1, 0);
	assert_near(sf.d, 3, 1e-15);
	assert_int_equal(roots(&sf, 0, 0, 0, 1, 0, 0, t), 1);
	assert_near(t[0], 3, 1e-15);
	double p[3] = { 5, 0, 0 };
	assert_near(quad_eval(&sf, p), 2, 1e-15);

	/* the canonical cone x^2 + y^2 = z^2 with the identity map; d = (3, 4, 5)
	 * is parallel to a generator, so a = 0 exactly */
	double id[12] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
	quad_make(&sf, SURF_CONE, id);
	/* b = 2 (12 - 12 - 5) = -10, c = 24: t = 2.4, at (11.2, 6.6, 13) */
	assert_int_equal(roots(&sf, 4, -3, 1, 3, 4, 5, t), 1);
	assert_near(t[0], 2.4, 1e-15);
	/* b = 0 too, c = 25: the ray never meets the cone */
	assert_int_equal(roots(&sf, 4, -3, 0, 3, 4, 5, t), 0);
	/* a = b = c = 0: the ray is a generator; no isolated root */
	assert_int_equal(roots(&sf, 3, 4, 5, 3, 4, 5, t), 0);
}

/* ---- the stable form ------------------------------------------------------- */

/* A unit sphere at distance 1e8 along the ray: b^2 and 4ac are 4e16 and
 * 4e16 - 4, so the textbook discriminant b^2 - 4ac is 0 in double and
 * (-b - sqrt(disc)) / 2a gives 1e8 instead of 1e8 - 1: every digit of the
 * distance to the surface is lost.  The near root must come out to full
 * relative precision. */
static void test_stable_far_sphere(void **state)
{
	(void)state;
	double t[2];
	vc_scene *s = sphere_scene(1e8, 0, 0, 1);
	const surface *sf = surf_of(s, SURF_SPHERE, 0);
	/* what the textbook formula makes of this case, in the same frame */
	double lo[3], ld[3], o[3] = { 0, 0, 0 }, d[3] = { 1, 0, 0 };
	m34_point(lo, sf->m, o);
	m34_vector(ld, sf->m, d);
	double a = v3_dot(ld, ld), b = 2 * v3_dot(lo, ld), c = v3_dot(lo, lo) - 1;
	double naive = (-b - sqrt(b * b - 4 * a * c)) / (2 * a);
	assert_true(fabs(naive - (1e8 - 1)) >= 0.5);

	assert_int_equal(roots(sf, 0, 0, 0, 1, 0, 0, t), 2);
	assert_near(t[0], 1e8 - 1, 4 * DBL_EPSILON * 1e8);
	assert_near(t[1], 1e8 + 1, 4 * DBL_EPSILON * 1e8);
	/* off-centre by 0.6: 1e8 -+ 0.8 */
	assert_int_equal(roots(sf, 0, 0.6, 0, 1, 0, 0, t), 2);
	assert_near(t[0], 1e8 - 0.8, 4 * DBL_EPSILON * 1e8);
	assert_near(t[1], 1e8 + 0.8, 4 * DBL_EPSILON * 1e8);
	/* just a hair outside the silhouette still misses */
	assert_int_equal(roots(sf, 0, 1 + 1e-6, 0, 1, 0, 0, t), 0);
	vc_scene_destroy(s);

	/* obliquely: centre 3e8 (1, 2, 2) / 3, d = (1, 2, 2) of length 3,
	 * roots 1e8 -+ 1/3 */
	s = sphere_scene(1e8, 2e8, 2e8, 1);
	sf = surf_of(s, SURF_SPHERE, 0);
	assert_int_equal(roots(sf, 0, 0, 0, 1, 2, 2, t), 2);
	assert_near(t[0], 1e8 - 1.0 / 3, 8 * DBL_EPSILON * 1e8);
	assert_near(t[1], 1e8 + 1.0 / 3, 8 * DBL_EPSILON * 1e8);
	vc_scene_destroy(s);

	/* a cylinder of radius 1 whose axis (along z) is 1e8 away, and a 45
	 * degree cone whose apex is: the same cancellation */
	double f[3] = { 1e8, 0, -1 }, to[3] = { 1e8, 0, 1 };
	s = cylinder_scene(f, to, 1);
	sf = surf_of(s, SURF_CYLINDER, 0);
	assert_int_equal(roots(sf, 0, 0.6, 0.5, 1, 0, 0, t), 2);
	assert_near(t[0], 1e8 - 0.8, 4 * DBL_EPSILON * 1e8);
	assert_near(t[1], 1e8 + 0.8, 4 * DBL_EPSILON * 1e8);
	vc_scene_destroy(s);
	double f2[3] = { 1e8, 0, 0 }, t2[3] = { 1e8, 0, 1 };
	s = cone_scene(f2, t2, 0, 1);
	sf = surf_of(s, SURF_CONE, 0);
	assert_int_equal(roots(sf, 0, 0, 0.6, 1, 0, 0, t), 2);
	assert_near(t[0], 1e8 - 0.6, 4 * DBL_EPSILON * 1e8);
	assert_near(t[1], 1e8 + 0.6, 4 * DBL_EPSILON * 1e8);
	vc_scene_destroy(s);
}

/* Far-away spheres at random distances 1e2..1e9 (in radii) and random
 * directions: both roots to within a few ulps of a reference worked out
 * geometrically (t = tc -+ sqrt(1 - h^2) / |d|) in extended precision.
 * The textbook discriminant is off by eps D relative here. */
static void test_stable_far_random(void **state)
{
	(void)state;
#if LDBL_MANT_DIG >= 64
	uint64_t rng = 8080;
	for (int it = 0; it < 2000; it++) {
		double u[3], perp[3], c[3], o[3] = { 0, 0, 0 }, t[2];
		double dist = pow(10, tu_uniform(&rng, 2, 9));
		double r = tu_uniform(&rng, 0.5, 2);
		tu_unit(&rng, u);
		for (int k = 0; k < 3; k++)
			c[k] = dist * r * u[k];
		/* a direction that passes within 0.9 r of the centre */
		tu_unit(&rng, perp);
		double d[3];
		for (int k = 0; k < 3; k++)
			d[k] = c[k] + 0.9 * r * tu_rand(&rng) * perp[k];
		v3_normalize(d);
		vc_scene *s = sphere_scene(c[0], c[1], c[2], r);
		const surface *sf = surf_of(s, SURF_SPHERE, 0);
		assert_int_equal(quad_roots(sf, o, d, t), 2);
		/* the reference, in the surface's own frame */
		long double lo[3], ld[3], a = 0, b = 0, h2 = 0;
		for (int i = 0; i < 3; i++) {
			const double *row = &sf->m[i * 4];
			lo[i] = row[3];
			ld[i] = (long double)row[0] * d[0] + (long double)row[1] * d[1] +
			        (long double)row[2] * d[2];
			a += ld[i] * ld[i];
			b += lo[i] * ld[i];
		}
		long double tc = -b / a;
		for (int i = 0; i < 3; i++) {
			long double q = lo[i] + tc * ld[i];
			h2 += q * q;
		}
		long double half = sqrtl((1 - h2) / a);
		double want0 = (double)(tc - half), want1 = (double)(tc + half);
		double tol = 8 * DBL_EPSILON * fabs(want1);
		if (!(fabs(t[0] - want0) <= tol) || !(fabs(t[1] - want1) <= tol))
			fail_msg("distance %g: roots %.17g %.17g, expected %.17g %.17g",
			         dist, t[0], t[1], want0, want1);
		vc_scene_destroy(s);
	}
#endif
}

/* ---- random-ray properties ------------------------------------------------- */

enum { K_SPHERE, K_CYLINDER, K_CONE, K_CONE0, K_BOX, K_HALFSPACE, K_COUNT };

/* A random primitive of kind k under a random affine map (rotation,
 * non-uniform scale, sometimes a reflection, translation). */
static vc_scene *random_scene(uint64_t *rng, int k)
{
	vc_scene *s = vc_scene_new();
	vc_solid a = -1, b;
	double c[3], e[3];
	for (int i = 0; i < 3; i++) {
		c[i] = tu_uniform(rng, -2, 2);
		e[i] = c[i] + tu_uniform(rng, -2, 2);
	}
	double r0 = tu_uniform(rng, 0.2, 2), r1 = tu_uniform(rng, 0.2, 2);
	switch (k) {
	case K_SPHERE:
		assert_int_equal(vc_sphere(s, c, r0, &a), VC_OK);
		break;
	case K_CYLINDER:
		assert_int_equal(vc_cylinder(s, c, e, r0, &a), VC_OK);
		break;
	case K_CONE:
		assert_int_equal(vc_cone(s, c, e, r0, r1, &a), VC_OK);
		break;
	case K_CONE0:
		if (tu_rand(rng) < 0.5)
			r0 = 0;
		else
			r1 = 0;
		assert_int_equal(vc_cone(s, c, e, r0, r1, &a), VC_OK);
		break;
	case K_BOX: {
		double lo[3], hi[3];
		for (int i = 0; i < 3; i++) {
			lo[i] = c[i] - tu_uniform(rng, 0.1, 2);
			hi[i] = c[i] + tu_uniform(rng, 0.1, 2);
		}
		assert_int_equal(vc_box(s, lo, hi, &a), VC_OK);
		break;
	}
	default: {
		double n[3];
		tu_unit(rng, n);
		assert_int_equal(vc_halfspace(s, n, tu_uniform(rng, -2, 2), &a), VC_OK);
		break;
	}
	}
	double m[12];
	tu_affine(rng, m, 0.2, 5, 10, NULL);
	assert_int_equal(vc_transform(s, a, m, &b), VC_OK);
	finish(s, b);
	return s;
}

typedef struct prop_count {
	long rays, roots, refired;
} prop_count;

/* Every root lies on the surface to first order, and a ray started at a
 * root along the same direction finds that root again at ~0 and no other
 * root at the same spot: its remaining root is the original ray's other
 * root, shifted. */
static void check_ray(const surface *sf, const double o[3], const double d[3],
                      double size, prop_count *pc)
{
	double t[2];
	int n = quad_roots(sf, o, d, t);
	double dl = v3_len(d);
	assert_true(n >= 0 && n <= 2);
	if (n == 2 && !(t[0] <= t[1]))
		fail_msg("roots out of order: %.17g %.17g", t[0], t[1]);
	for (int i = 0; i < n; i++) {
		double p[3], g[3];
		assert_true(isfinite(t[i]));
		v3_madd(p, o, t[i], d);
		double scale = size + v3_len(o) + fabs(t[i]) * dl;
		quad_gradient(sf, p, g);
		double gl = v3_len(g);
		if (!(gl > 1e-6))
			continue;  /* the cone's apex: no distance to first order */
		double dist = fabs(quad_eval(sf, p)) / gl;
		if (!(dist <= 1e-9 * scale))
			fail_msg("kind %d: root %.17g is %g off the surface (scale %g)",
			         sf->kind, t[i], dist, scale);
		pc->roots++;

		/* start again from p */
		double t2[2];
		int n2 = quad_roots(sf, p, d, t2);
		double eps = 1e-9 * scale / dl;
		if (n == 2 && fabs(t[1] - t[0]) * dl > 1e-6 * scale) {
			/* a clear crossing: both roots again, one at 0 */
			if (n2 != 2)
				fail_msg("kind %d: %d roots from a hit, expected 2", sf->kind, n2);
			int z = fabs(t2[0]) <= fabs(t2[1]) ? 0 : 1;
			double other = t[1 - i] - t[i];
			if (!(fabs(t2[z]) <= eps))
				fail_msg("kind %d: the hit itself at %g, not ~0", sf->kind, t2[z]);
			if (!(fabs(t2[1 - z] - other) <= 1e-7 * fabs(other) + eps))
				fail_msg("kind %d: other root %.17g, expected %.17g",
				         sf->kind, t2[1 - z], other);
			if (!(fabs(t2[1 - z]) > 100 * eps))
				fail_msg("kind %d: hit again at the same spot (%g)",
				         sf->kind, t2[1 - z]);
			pc->refired++;
		} else if (n == 1) {
			/* planes and the cone's linear case: only the hit itself */
			if (n2 == 1) {
				if (!(fabs(t2[0]) <= eps))
					fail_msg("kind %d: single root from a hit at %g",
					         sf->kind, t2[0]);
			} else {
				assert_true(n2 == 0 || n2 == 2);
				for (int j = 0; j < n2; j++)
					if (fabs(t2[j]) > eps)
						assert_true(fabs(t2[j]) > 100 * eps);
			}
			pc->refired++;
		}
	}
	pc->rays++;
}

static void property_kind(int k, uint64_t seed)
{
	uint64_t rng = seed;
	prop_count pc = { 0, 0, 0 };
	for (int sc = 0; sc < 200; sc++) {
		vc_scene *s = random_scene(&rng, k);
		const sphere_env *env = &s->bounds;
		double size = env->r + v3_len(env->c);
		for (int r = 0; r < 50; r++) {
			double o[3], d[3], aim[3], u[3];
			tu_unit(&rng, u);
			v3_madd(o, env->c, env->r * tu_uniform(&rng, 0, 4), u);
			if (r % 2 == 0) {
				/* aim at a point of the envelope: mostly hits */
				tu_unit(&rng, u);
				v3_madd(aim, env->c, env->r * tu_rand(&rng), u);
				v3_sub(d, aim, o);
				if (!(v3_normalize(d) > 0))
					tu_unit(&rng, d);
			} else {
				tu_unit(&rng, d);
			}
			/* some directions are not of unit length */
			if (r % 5 == 1)
				v3_scale(d, d, tu_uniform(&rng, 0.1, 10));
			for (int32_t i = 0; i < s->nsurf; i++)
				check_ray(&s->surf[i], o, d, size, &pc);
		}
		vc_scene_destroy(s);
	}
	/* enough of the rays did hit for the properties to mean something */
	if (pc.rays < 10000 || pc.roots < 5000 || pc.refired < 2500)
		fail_msg("kind %d: %ld rays, %ld roots, %ld re-fired", k, pc.rays,
		         pc.roots, pc.refired);
}

static void test_random_sphere(void **state) { (void)state; property_kind(K_SPHERE, 11); }
static void test_random_cylinder(void **state) { (void)state; property_kind(K_CYLINDER, 22); }
static void test_random_cone(void **state) { (void)state; property_kind(K_CONE, 33); }
static void test_random_cone_apex(void **state) { (void)state; property_kind(K_CONE0, 44); }
static void test_random_box(void **state) { (void)state; property_kind(K_BOX, 55); }
static void test_random_halfspace(void **state) { (void)state; property_kind(K_HALFSPACE, 66); }

/* The gradient points out of the solid side: a small step along it raises
 * f, and f is negative just inside.  Checked at random surface points of
 * random transformed quadrics (found as ray roots). */
static void test_gradient_outward(void **state)
{
	(void)state;
	uint64_t rng = 2024;
	long checked = 0;
	for (int k = 0; k < K_COUNT; k++)
		for (int sc = 0; sc < 40; sc++) {
			vc_scene *s = random_scene(&rng, k);
			for (int r = 0; r < 50; r++) {
				double o[3], d[3], u[3], t[2];
				tu_unit(&rng, u);
				v3_madd(o, s->bounds.c, 3 * s->bounds.r, u);
				v3_sub(d, s->bounds.c, o);
				v3_normalize(d);
				tu_unit(&rng, u);
				v3_madd(d, d, 0.2, u);
				for (int32_t i = 0; i < s->nsurf; i++) {
					const surface *sf = &s->surf[i];
					int n = quad_roots(sf, o, d, t);
					for (int j = 0; j < n; j++) {
						double p[3], g[3], q[3];
						v3_madd(p, o, t[j], d);
						quad_gradient(sf, p, g);
						double gl = v3_len(g);
						if (!(gl > 1e-3))
							continue;
						double h = 1e-6 * (s->bounds.r + 1);
						v3_madd(q, p, h / gl, g);
						double up = quad_eval(sf, q);
						v3_madd(q, p, -h / gl, g);
						double down = quad_eval(sf, q);
						/* f is quadratic, so its central difference is
						 * exactly the directional derivative */
						assert_true(up > 0);
						assert_true(down < 0);
						assert_near(up - down, 2 * h * gl, 1e-6 * h * gl);
						checked++;
					}
				}
			}
			vc_scene_destroy(s);
		}
	assert_true(checked > 5000);
}

/* quad_origin then quad_span_from, the eye's terms kept for the render's
 * primary rays (span_quad), give quad_span's roots and shape bit for bit:
 * one origin (an eye, near or far) and many directions per random
 * surface, some along the axes. */
static void test_span_from_origin(void **state)
{
	(void)state;
	uint64_t rng = 4242;
	long roots = 0;
	for (int it = 0; it < 300; it++) {
		vc_scene *s = random_scene(&rng, it % K_COUNT);
		double o[3], lo[3];
		tu_unit(&rng, o);
		v3_scale(o, o, pow(10, tu_uniform(&rng, 0, 6)));
		for (int32_t sf = 0; sf < s->nsurf; sf++) {
			const surface *u = &s->surf[sf];
			quad_origin(u, o, lo);
			for (int k = 0; k < 40; k++) {
				double d[3], t0[2] = { 0, 0 }, t1[2] = { 0, 0 };
				int sh0, sh1;
				if (k < 3) {
					v3_set(d, k == 0, k == 1, k == 2);
				} else {
					double c[3];
					tu_unit(&rng, d);
					/* most towards the primitive, as an eye's rays are */
					v3_scale(c, o, -1);
					v3_madd(d, c, tu_uniform(&rng, 0, 0.5) * v3_len(o), d);
					v3_normalize(d);
				}
				int n0 = quad_span(u, o, d, t0, &sh0);
				int n1 = quad_span_from(u, lo, d, t1, &sh1);
				if (n0 != n1 || sh0 != sh1 ||
				    memcmp(t0, t1, sizeof(double) * (size_t)n0) != 0)
					fail_msg("kind %d: quad_span %d roots %.17g %.17g shape %d, "
					         "from the origin's terms %d roots %.17g %.17g "
					         "shape %d", u->kind, n0, t0[0], t0[1], sh0, n1,
					         t1[0], t1[1], sh1);
				roots += n0;
			}
		}
		vc_scene_destroy(s);
	}
	assert_true(roots > 5000);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_sphere_hand),
		cmocka_unit_test(test_sphere_tangent),
		cmocka_unit_test(test_cylinder_hand),
		cmocka_unit_test(test_cone_hand),
		cmocka_unit_test(test_plane_hand),
		cmocka_unit_test(test_direct_construction),
		cmocka_unit_test(test_stable_far_sphere),
		cmocka_unit_test(test_stable_far_random),
		cmocka_unit_test(test_random_sphere),
		cmocka_unit_test(test_random_cylinder),
		cmocka_unit_test(test_random_cone),
		cmocka_unit_test(test_random_cone_apex),
		cmocka_unit_test(test_random_box),
		cmocka_unit_test(test_random_halfspace),
		cmocka_unit_test(test_gradient_outward),
		cmocka_unit_test(test_span_from_origin),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
