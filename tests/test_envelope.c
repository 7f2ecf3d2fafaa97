/*
 * test_envelope.c - bounding spheres (PAPER.md section 3): the union,
 * intersection and two-ellipse envelopes on hand-worked cases and random
 * pairs; the property that every solid lies inside its node's sphere, for
 * random primitives under random affine maps combined by random CSG
 * trees, compiled for real; the tightness of primitive envelopes; and the
 * rebalancing that keeps the tree of a 10,000-term union or a 10,000-long
 * chain of differences shallow.
 */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "envelope.h"
#include "quadric.h"
#include "testutil.h"
#include "vec.h"

#define PI 3.14159265358979323846

static sphere_env env(double x, double y, double z, double r)
{
	sphere_env e = { { x, y, z }, r };
	return e;
}

static void assert_env(sphere_env e, double x, double y, double z, double r,
                       double eps)
{
	assert_near(e.c[0], x, eps);
	assert_near(e.c[1], y, eps);
	assert_near(e.c[2], z, eps);
	assert_near(e.r, r, eps);
}

static bool inside(const sphere_env *e, const double p[3], double slack)
{
	if (e->r == INFINITY)
		return true;
	if (e->r < 0)
		return false;
	return v3_dist(p, e->c) <= e->r + slack;
}

/* ---- env_union ------------------------------------------------------------ */

static void test_union_hand(void **state)
{
	(void)state;
	/* two unit spheres at distance 2: radius 2 about the midpoint */
	sphere_env u = env_union(env(0, 0, 0, 1), env(2, 0, 0, 1));
	assert_env(u, 1, 0, 0, 2, 1e-15);
	u = env_union(env(2, 0, 0, 1), env(0, 0, 0, 1));
	assert_env(u, 1, 0, 0, 2, 1e-15);
	/* unequal: r = (10 + 1 + 3) / 2 = 7, centre 6 along the axis */
	u = env_union(env(0, 0, 0, 1), env(10, 0, 0, 3));
	assert_env(u, 6, 0, 0, 7, 1e-14);
	/* diagonal: centres 0 and (3, 4, 0) * 2, radii 2 and 1: d = 10,
	 * r = 6.5, centre (0.6, 0.8, 0) * 4.5 */
	u = env_union(env(0, 0, 0, 2), env(6, 8, 0, 1));
	assert_env(u, 2.7, 3.6, 0, 6.5, 1e-14);
	/* contained, and internally tangent: the bigger one itself */
	sphere_env big = env(0, 0, 0, 5);
	u = env_union(big, env(1, 0, 0, 1));
	assert_memory_equal(&u, &big, sizeof u);
	u = env_union(env(1, 1, 1, 1), big);
	assert_memory_equal(&u, &big, sizeof u);
	sphere_env two = env(0, 0, 0, 2);
	u = env_union(two, env(1, 0, 0, 1));
	assert_memory_equal(&u, &two, sizeof u);
	/* identical */
	u = env_union(env(3, 2, 1, 0.5), env(3, 2, 1, 0.5));
	assert_env(u, 3, 2, 1, 0.5, 0);
	/* an empty operand changes nothing */
	sphere_env e = env(1, 2, 3, 4);
	u = env_union(e, env(0, 0, 0, -1));
	assert_memory_equal(&u, &e, sizeof u);
	u = env_union(env(0, 0, 0, -1), e);
	assert_memory_equal(&u, &e, sizeof u);
	/* an unbounded operand makes it unbounded */
	u = env_union(e, env(0, 0, 0, INFINITY));
	assert_true(u.r == INFINITY);
	u = env_union(env(0, 0, 0, INFINITY), e);
	assert_true(u.r == INFINITY);
	/* points: radius 0 spheres at distance 2 */
	u = env_union(env(-1, 0, 0, 0), env(1, 0, 0, 0));
	assert_env(u, 0, 0, 0, 1, 1e-15);
}

/* ---- env_intersection ------------------------------------------------------ */

static void test_intersection_hand(void **state)
{
	(void)state;
	/* disjoint: provably empty */
	sphere_env i = env_intersection(env(0, 0, 0, 1), env(3, 0, 0, 1));
	assert_true(i.r < 0);
	i = env_intersection(env(0, 0, 0, 1), env(0, 0, 2.0000001, 1));
	assert_true(i.r < 0);
	/* the lens of two unit spheres at distance 1: the circle x = 0.5 of
	 * radius sqrt(3) / 2 */
	i = env_intersection(env(0, 0, 0, 1), env(1, 0, 0, 1));
	assert_near(i.c[0], 0.5, 1e-15);
	assert_near(i.c[1], 0, 0);
	assert_near(i.c[2], 0, 0);
	assert_near(i.r, sqrt(3) / 2, 1e-9 * sqrt(3) / 2);
	assert_true(i.r >= sqrt(3) / 2);
	/* along another axis, with radii 2 and 1 at distance 2: the circle
	 * plane is at x = (4 + 4 - 1) / 4 = 1.75, h = sqrt(4 - 49 / 16) */
	i = env_intersection(env(0, 0, 0, 2), env(0, 2, 0, 1));
	assert_near(i.c[1], 1.75, 1e-15);
	assert_near(i.r, sqrt(15.0 / 16), 1e-9);
	/* externally tangent: a point */
	i = env_intersection(env(0, 0, 0, 1), env(2, 0, 0, 1));
	assert_true(i.r >= 0);
	assert_true(i.r < 1e-6);
	assert_near(i.c[0], 1, 1e-15);
	/* contained: the smaller one */
	sphere_env small = env(1, 0, 0, 1);
	i = env_intersection(env(0, 0, 0, 5), small);
	assert_memory_equal(&i, &small, sizeof i);
	i = env_intersection(small, env(0, 0, 0, 5));
	assert_memory_equal(&i, &small, sizeof i);
	/* more than a hemisphere of the smaller one is in the lens (circle
	 * plane beyond its centre): the smaller one */
	sphere_env b = env(1.5, 0, 0, 1);
	i = env_intersection(env(0, 0, 0, 2), b);
	assert_memory_equal(&i, &b, sizeof i);
	sphere_env a = env(0, 0, 0, 1);
	i = env_intersection(a, env(1.5, 0, 0, 2));
	assert_memory_equal(&i, &a, sizeof i);
	/* empty and unbounded operands */
	i = env_intersection(env(0, 0, 0, -1), env(0, 0, 0, 1));
	assert_true(i.r < 0);
	i = env_intersection(env(0, 0, 0, 1), env(0, 0, 0, -1));
	assert_true(i.r < 0);
	sphere_env e = env(1, 2, 3, 4);
	i = env_intersection(env(0, 0, 0, INFINITY), e);
	assert_memory_equal(&i, &e, sizeof i);
	i = env_intersection(e, env(0, 0, 0, INFINITY));
	assert_memory_equal(&i, &e, sizeof i);
}

/* A random point of the ball e (uniform). */
static void ball_point(uint64_t *rng, const sphere_env *e, double p[3])
{
	double u[3];
	tu_unit(rng, u);
	v3_madd(p, e->c, e->r * cbrt(tu_rand(rng)), u);
}

/* Random pairs: every point of a u b is in the union's sphere, which is
 * the minimal one; every point of a n b is in the intersection's, which
 * is no larger than the smaller operand. */
static void test_pairs_random(void **state)
{
	(void)state;
	uint64_t rng = 4711;
	long in_both = 0;
	for (int it = 0; it < 3000; it++) {
		sphere_env a, b;
		for (int k = 0; k < 3; k++) {
			a.c[k] = tu_uniform(&rng, -3, 3);
			b.c[k] = tu_uniform(&rng, -3, 3);
		}
		a.r = tu_uniform(&rng, 0.1, 4);
		b.r = tu_uniform(&rng, 0.1, 4);
		sphere_env u = env_union(a, b), i = env_intersection(a, b);
		double d = v3_dist(a.c, b.c);
		if (d + b.r > a.r && d + a.r > b.r)
			assert_near(u.r, 0.5 * (d + a.r + b.r), 1e-12 * (d + a.r + b.r));
		else
			assert_near(u.r, fmax(a.r, b.r), 0);
		if (i.r >= 0)
			assert_true(i.r <= fmin(a.r, b.r));
		else
			assert_true(d > a.r + b.r);
		for (int k = 0; k < 200; k++) {
			double p[3];
			ball_point(&rng, k % 2 ? &a : &b, p);
			assert_true(inside(&u, p, 1e-12));
			if (v3_dist(p, a.c) <= a.r && v3_dist(p, b.c) <= b.r) {
				in_both++;
				if (!inside(&i, p, 1e-12))
					fail_msg("point of a n b outside (%g %g %g) r %g",
					         i.c[0], i.c[1], i.c[2], i.r);
			}
		}
		/* the boundary circle of the lens itself */
		if (d > fabs(a.r - b.r) && d < a.r + b.r) {
			double x = (d * d + a.r * a.r - b.r * b.r) / (2 * d);
			double h = sqrt(fmax(0, a.r * a.r - x * x));
			double w[3], n1[3], n2[3], q[3];
			v3_sub(w, b.c, a.c);
			v3_normalize(w);
			double t[3] = { 1, 0, 0 };
			if (fabs(w[0]) > 0.6)
				v3_set(t, 0, 1, 0);
			v3_cross(n1, w, t);
			v3_normalize(n1);
			v3_cross(n2, w, n1);
			for (int k = 0; k < 64; k++) {
				double th = k * (2 * PI / 64);
				v3_madd(q, a.c, x, w);
				v3_madd(q, q, h * cos(th), n1);
				v3_madd(q, q, h * sin(th), n2);
				assert_true(inside(&i, q, 1e-12 * (1 + d)));
			}
		}
	}
	assert_true(in_both > 10000);
}

/* ---- env_two_ellipses ------------------------------------------------------- */

static void test_two_ellipses_hand(void **state)
{
	(void)state;
	/* the end discs of a unit cylinder of length 2 along z: the best sphere
	 * is about (0, 0, 1) with radius sqrt(2), and the closed form is exact
	 * when the discs are normal to the axis (up to its 1e-12 margin) */
	double e0[3] = { 0, 0, 0 }, e1[3] = { 0, 0, 2 };
	double ax[3] = { 1, 0, 0 }, ay[3] = { 0, 1, 0 }, z[3] = { 0, 0, 0 };
	sphere_env e = env_two_ellipses(e0, ax, ay, e1, ax, ay);
	double slack = 1e-11;
	assert_true(e.r >= sqrt(2));
	assert_true(e.r <= sqrt(2) + slack);
	assert_near(e.c[0], 0, 1e-15);
	assert_near(e.c[1], 0, 1e-15);
	assert_near(e.c[2], 1, 1e-15);
	/* a cone of base radius 1 and height 1: the base's own sphere, radius 1
	 * about the base centre, also holds the apex */
	double top[3] = { 0, 0, 1 };
	e = env_two_ellipses(e0, ax, ay, top, z, z);
	assert_true(e.r >= 1);
	assert_true(e.r <= 1 + slack);
	assert_near(e.c[2], 0, 1e-15);
	/* a tall cone, height 4: the best centre x above the base has
	 * 1 + x^2 = (4 - x)^2, x = 15 / 8, radius 17 / 8 */
	double tall[3] = { 0, 0, 4 };
	e = env_two_ellipses(e0, ax, ay, tall, z, z);
	assert_true(e.r >= 17.0 / 8);
	assert_true(e.r <= 17.0 / 8 + slack);
	assert_near(e.c[2], 15.0 / 8, 1e-15);
	/* a cylinder sheared along x, discs at 0 and (10, 0, 1): the centre
	 * (5, 0, 0.5) and |w|^2 + 2 |w.a| + 1 = 36.25, which is also the
	 * least possible, half the distance from (-1, 0, 0) to (11, 0, 1) */
	double s1[3] = { 10, 0, 1 };
	e = env_two_ellipses(e0, ax, ay, s1, ax, ay);
	assert_true(e.r >= 0.5 * sqrt(145));
	assert_true(e.r <= sqrt(36.25) + slack * 10);
}

/* Random ellipse pairs (skewed axes, as a non-uniform scale makes them):
 * dense points of both ellipses lie inside. */
static void test_two_ellipses_random(void **state)
{
	(void)state;
	uint64_t rng = 1999;
	for (int it = 0; it < 300; it++) {
		double e0[3], e1[3], a0[3], b0[3], a1[3], b1[3];
		for (int k = 0; k < 3; k++) {
			e0[k] = tu_uniform(&rng, -5, 5);
			e1[k] = tu_uniform(&rng, -5, 5);
			a0[k] = tu_uniform(&rng, -3, 3);
			b0[k] = tu_uniform(&rng, -3, 3);
		}
		double k1 = it % 3 == 0 ? 0 : tu_uniform(&rng, 0, 2);
		/* some nearly flat: a and b almost parallel, as a strong shear
		 * makes them */
		if (it % 4 == 1)
			v3_madd(b0, b0, 1e3, a0);
		v3_scale(a1, a0, k1);
		v3_scale(b1, b0, k1);
		/* some far from the origin, where the coordinates' rounding
		 * is larger than the ellipses' own size's */
		if (it % 5 == 2)
			for (int k = 0; k < 3; k++) {
				e0[k] += 3e7 * (k + 1);
				e1[k] += 3e7 * (k + 1);
			}
		sphere_env e = env_two_ellipses(e0, a0, b0, e1, a1, b1);
		assert_true(env_bounded(&e));
		/* never much looser than the box of both ellipses */
		double box = 0;
		for (int k = 0; k < 3; k++) {
			double r0 = sqrt(a0[k] * a0[k] + b0[k] * b0[k]);
			double r1 = sqrt(a1[k] * a1[k] + b1[k] * b1[k]);
			double h = fmax(e0[k] + r0, e1[k] + r1) -
			           fmin(e0[k] - r0, e1[k] - r1);
			box += h * h;
		}
		assert_true(e.r <= 0.5 * sqrt(box) * (1 + 1e-9) + 1e-3);
		for (int k = 0; k < 4096; k++) {
			double th = tu_uniform(&rng, 0, 2 * PI), p[3];
			const double *c = k % 2 ? e1 : e0, *a = k % 2 ? a1 : a0,
			             *b = k % 2 ? b1 : b0;
			v3_madd(p, c, cos(th), a);
			v3_madd(p, p, sin(th), b);
			assert_true(inside(&e, p, 0));
		}
	}
}

/* ---- compiled scenes: every solid inside its node's sphere ----------------- */

enum { P_SPHERE, P_CYLINDER, P_CONE, P_CONE0, P_BOX, P_KINDS };

typedef struct rprim {
	int kind;
	double p[8];     /* centre/radius, from/to/radii, or lo/hi */
	double m[12];    /* primitive space -> its parent's space */
	double full[12]; /* primitive space -> world, through every transform */
} rprim;

static void random_prim(uint64_t *rng, rprim *rp, int kind)
{
	rp->kind = kind;
	for (int k = 0; k < 3; k++) {
		rp->p[k] = tu_uniform(rng, -1, 1);
		rp->p[3 + k] = rp->p[k] + tu_uniform(rng, -2, 2);
	}
	rp->p[6] = tu_uniform(rng, 0.1, 1.5);
	rp->p[7] = tu_uniform(rng, 0.1, 1.5);
	if (kind == P_SPHERE)
		rp->p[3] = rp->p[6];
	if (kind == P_CONE0) {
		if (tu_rand(rng) < 0.5)
			rp->p[6] = 0;
		else
			rp->p[7] = 0;
	}
	if (kind == P_BOX)
		for (int k = 0; k < 3; k++) {
			double c = rp->p[k];
			rp->p[k] = c - tu_uniform(rng, 0.05, 1.5);
			rp->p[3 + k] = c + tu_uniform(rng, 0.05, 1.5);
		}
	tu_affine(rng, rp->m, 0.3, 3, 3, NULL);
	memcpy(rp->full, rp->m, sizeof rp->full);
}

static vc_solid add_prim(vc_scene *s, const rprim *rp)
{
	vc_solid a = -1, b = -1;
	vc_status st = VC_ERR_MISUSE;
	switch (rp->kind) {
	case P_SPHERE: st = vc_sphere(s, rp->p, rp->p[3], &a); break;
	case P_CYLINDER: st = vc_cylinder(s, rp->p, rp->p + 3, rp->p[6], &a); break;
	case P_CONE:
	case P_CONE0:
		st = vc_cone(s, rp->p, rp->p + 3, rp->p[6], rp->p[7], &a);
		break;
	default: st = vc_box(s, rp->p, rp->p + 3, &a); break;
	}
	assert_int_equal(st, VC_OK);
	assert_int_equal(vc_transform(s, a, rp->m, &b), VC_OK);
	return b;
}

/* A point of the closed primitive, in its own space, mapped to the world:
 * uniform-ish inside, and one in four on its boundary. */
static void prim_point(uint64_t *rng, const rprim *rp, double out[3])
{
	const double *q = rp->p;
	bool edge = tu_rand(rng) < 0.25;
	double p[3];
	switch (rp->kind) {
	case P_SPHERE: {
		double u[3];
		tu_unit(rng, u);
		v3_madd(p, q, q[3] * (edge ? 1 : cbrt(tu_rand(rng))), u);
		break;
	}
	case P_BOX:
		for (int k = 0; k < 3; k++)
			p[k] = tu_uniform(rng, q[k], q[3 + k]);
		if (edge) {
			int ax = (int)(tu_rand(rng) * 3) % 3;
			p[ax] = tu_rand(rng) < 0.5 ? q[ax] : q[3 + ax];
		}
		break;
	default: {
		/* cylinder or cone about the axis from q to q + 3 */
		double w[3], u[3], v[3], t[3] = { 1, 0, 0 };
		v3_sub(w, q + 3, q);
		double s = edge && tu_rand(rng) < 0.5 ? (tu_rand(rng) < 0.5 ? 0 : 1)
		                                      : tu_rand(rng);
		double r0 = q[6], r1 = rp->kind == P_CYLINDER ? q[6] : q[7];
		double r = r0 + (r1 - r0) * s;
		double rho = r * (edge ? 1 : sqrt(tu_rand(rng)));
		double th = tu_uniform(rng, 0, 2 * PI);
		double wn[3];
		v3_copy(wn, w);
		v3_normalize(wn);
		if (fabs(wn[0]) > 0.6)
			v3_set(t, 0, 1, 0);
		v3_cross(u, t, wn);
		v3_normalize(u);
		v3_cross(v, wn, u);
		v3_madd(p, q, s, w);
		v3_madd(p, p, rho * cos(th), u);
		v3_madd(p, p, rho * sin(th), v);
		break;
	}
	}
	m34_point(out, rp->full, p);
}

/* Membership by brute force, without envelopes: closed solids, with a
 * small slack so that sampled boundary points count as in. */
static bool ref_in(const vc_scene *s, int32_t n, const double p[3], double slack)
{
	const node *nd = &s->nodes[n];
	if (nd->op == N_LEAF) {
		const prim *pr = &s->prims[nd->left];
		for (int32_t k = 0; k < pr->count; k++) {
			const surfref *r = &s->refs[pr->first + k];
			const surface *sf = &s->surf[r->surf];
			double g[3];
			quad_gradient(sf, p, g);
			double f = quad_eval(sf, p) * r->sign;
			if (f > slack * v3_len(g))
				return false;
		}
		return true;
	}
	bool l = ref_in(s, nd->left, p, slack);
	if (nd->op == N_UNION)
		return l || ref_in(s, nd->right, p, slack);
	if (nd->op == N_INTERSECTION)
		return l && ref_in(s, nd->right, p, slack);
	return l && !ref_in(s, nd->right, p, -slack);
}

static void parents_of(const vc_scene *s, int32_t *parent)
{
	for (int32_t i = 0; i < s->nnodes; i++)
		parent[i] = -1;
	for (int32_t j = 0; j < s->nnodes; j++) {
		const node *nd = &s->nodes[j];
		if (nd->op == N_LEAF)
			continue;
		/* post-order: children come first */
		assert_true(nd->left < j && nd->right < j);
		assert_int_equal(parent[nd->left], -1);
		assert_int_equal(parent[nd->right], -1);
		parent[nd->left] = j;
		parent[nd->right] = j;
	}
	for (int32_t i = 0; i + 1 < s->nnodes; i++)
		assert_true(parent[i] >= 0);
	assert_int_equal(parent[s->nnodes - 1], -1);
}

/* Builds a random tree over prims[lo..hi) with leaves in that order, so the
 * compiled primitive i is prims[i]. */
static vc_solid random_tree(uint64_t *rng, vc_scene *s, rprim *prims,
                            int lo, int hi, bool unions_only);

/* The subtree over prims[lo..hi), sometimes under a transform of its own
 * (nested transforms compose). */
static vc_solid random_subtree(uint64_t *rng, vc_scene *s, rprim *prims,
                               int lo, int hi, bool unions_only)
{
	vc_solid a = random_tree(rng, s, prims, lo, hi, unions_only), b;
	if (tu_rand(rng) < 0.7)
		return a;
	double m[12];
	tu_affine(rng, m, 0.5, 2, 2, NULL);
	assert_int_equal(vc_transform(s, a, m, &b), VC_OK);
	for (int i = lo; i < hi; i++)
		m34_mul(prims[i].full, m, prims[i].full);
	return b;
}

static vc_solid random_tree(uint64_t *rng, vc_scene *s, rprim *prims,
                            int lo, int hi, bool unions_only)
{
	if (hi - lo == 1)
		return add_prim(s, &prims[lo]);
	int mid = lo + 1 + (int)(tu_rand(rng) * (hi - lo - 1));
	if (mid >= hi)
		mid = hi - 1;
	vc_solid a = random_subtree(rng, s, prims, lo, mid, unions_only);
	vc_solid b = random_subtree(rng, s, prims, mid, hi, unions_only);
	double x = tu_rand(rng);
	vc_op op = unions_only || x < 0.4 ? VC_UNION
	                                  : x < 0.7 ? VC_INTERSECTION : VC_DIFFERENCE;
	vc_solid out;
	assert_int_equal(vc_csg(s, op, a, b, &out), VC_OK);
	return out;
}

static void check_containment(bool unions_only, uint64_t seed)
{
	uint64_t rng = seed;
	long checked = 0, ancestors = 0;
	for (int sc = 0; sc < 60; sc++) {
		rprim prims[12];
		int np = 1 + (int)(tu_rand(&rng) * 12) % 12;
		for (int i = 0; i < np; i++)
			random_prim(&rng, &prims[i], (sc + i) % P_KINDS);
		vc_scene *s = vc_scene_new();
		vc_solid root = random_subtree(&rng, s, prims, 0, np, unions_only);
		assert_int_equal(vc_object(s, root, VC_NO_MATERIAL), VC_OK);
		assert_int_equal(vc_scene_compile(s), VC_OK);
		assert_int_equal(s->nprims, np);
		int32_t *parent = malloc(sizeof(int32_t) * (size_t)s->nnodes);
		int32_t *leaf = malloc(sizeof(int32_t) * (size_t)np);
		assert_non_null(parent);
		assert_non_null(leaf);
		parents_of(s, parent);
		for (int i = 0; i < np; i++)
			leaf[i] = -1;
		for (int32_t j = 0; j < s->nnodes; j++)
			if (s->nodes[j].op == N_LEAF)
				leaf[s->nodes[j].left] = j;
		for (int i = 0; i < np; i++) {
			static const uint8_t bk[P_KINDS] = { B_SPHERE, B_CYLINDER, B_CONE,
			                                     B_CONE, B_BOX };
			assert_true(leaf[i] >= 0);
			assert_int_equal(s->prims[i].kind, bk[prims[i].kind]);
			for (int k = 0; k < 300; k++) {
				double p[3];
				prim_point(&rng, &prims[i], p);
				double slack = 1e-12 * (1 + v3_len(p));
				/* the sample really is in the primitive (closed) */
				assert_true(ref_in(s, leaf[i], p, 1e-9));
				const sphere_env *e = &s->nodes[leaf[i]].env;
				if (!inside(e, p, slack))
					fail_msg("prim %d (kind %d): point %g from the centre, "
					         "radius %.17g", i, prims[i].kind,
					         v3_dist(p, e->c), e->r);
				checked++;
				for (int32_t a = parent[leaf[i]]; a >= 0; a = parent[a]) {
					if (!ref_in(s, a, p, 1e-9))
						continue;
					ancestors++;
					const sphere_env *ea = &s->nodes[a].env;
					if (!inside(ea, p, slack))
						fail_msg("node %d (op %d) of scene %d: point of its "
						         "solid %g from the centre, radius %.17g",
						         a, s->nodes[a].op, sc, v3_dist(p, ea->c),
						         ea->r);
				}
			}
		}
		free(parent);
		free(leaf);
		vc_scene_destroy(s);
	}
	assert_true(checked > 50000);
	assert_true(ancestors > 50000);
}

static void test_prims_in_union_tree(void **state)
{
	(void)state;
	check_containment(true, 31);
}

static void test_prims_in_mixed_tree(void **state)
{
	(void)state;
	check_containment(false, 32);
}

/* ---- tightness -------------------------------------------------------------- */

static vc_scene *one(vc_scene *s, vc_solid a)
{
	assert_int_equal(vc_object(s, a, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	assert_int_equal(s->nnodes, 1);
	return s;
}

static void test_tightness(void **state)
{
	(void)state;
	vc_solid a, b;
	/* a sphere's envelope is the sphere */
	vc_scene *s = vc_scene_new();
	double c[3] = { 1, -2, 3 };
	assert_int_equal(vc_sphere(s, c, 2.5, &a), VC_OK);
	one(s, a);
	assert_near(s->nodes[0].env.r, 2.5, 1e-9 * 2.5);
	assert_true(s->nodes[0].env.r >= 2.5);
	assert_near(s->nodes[0].env.c[0], 1, 0);
	assert_near(s->nodes[0].env.c[1], -2, 0);
	assert_near(s->nodes[0].env.c[2], 3, 0);
	vc_scene_destroy(s);

	/* ... also rotated and uniformly scaled by 3 */
	uint64_t rng = 77;
	for (int it = 0; it < 100; it++) {
		double m[12];
		tu_rotation(&rng, m);
		for (int i = 0; i < 12; i++)
			m[i] *= 3;
		m[3] = 1; m[7] = 2; m[11] = 3;
		s = vc_scene_new();
		assert_int_equal(vc_sphere(s, c, 2.5, &a), VC_OK);
		assert_int_equal(vc_transform(s, a, m, &b), VC_OK);
		one(s, b);
		assert_near(s->nodes[0].env.r, 7.5, 1e-9 * 7.5);
		assert_true(s->nodes[0].env.r >= 7.5 * (1 - 1e-15));
		vc_scene_destroy(s);
	}
	/* an ellipsoid: the largest semi-axis */
	s = vc_scene_new();
	double k[3] = { 1, 4, 2 }, z[3] = { 0, 0, 0 };
	assert_int_equal(vc_sphere(s, z, 1.5, &a), VC_OK);
	assert_int_equal(vc_scale(s, a, k, &b), VC_OK);
	one(s, b);
	assert_near(s->nodes[0].env.r, 6, 1e-9 * 6);
	vc_scene_destroy(s);

	/* a box's envelope is its circumsphere: half the diagonal */
	s = vc_scene_new();
	double lo[3] = { -1, 0, 2 }, hi[3] = { 1, 3, 8 };
	assert_int_equal(vc_box(s, lo, hi, &a), VC_OK);
	one(s, a);
	assert_near(s->nodes[0].env.r, 0.5 * sqrt(4 + 9 + 36), 1e-15);
	assert_near(s->nodes[0].env.c[0], 0, 0);
	assert_near(s->nodes[0].env.c[1], 1.5, 0);
	assert_near(s->nodes[0].env.c[2], 5, 0);
	vc_scene_destroy(s);
	/* ... rotated: the same */
	for (int it = 0; it < 100; it++) {
		double m[12];
		tu_rotation(&rng, m);
		s = vc_scene_new();
		assert_int_equal(vc_box(s, lo, hi, &a), VC_OK);
		assert_int_equal(vc_transform(s, a, m, &b), VC_OK);
		one(s, b);
		assert_near(s->nodes[0].env.r, 3.5, 1e-12);
		vc_scene_destroy(s);
	}

	/* a cylinder, radius 1 and length 4: sqrt(1 + 4) plus the sampling
	 * allowance 2 pi / 256 */
	s = vc_scene_new();
	double f[3] = { 0, 0, 0 }, t[3] = { 0, 0, 4 };
	assert_int_equal(vc_cylinder(s, f, t, 1, &a), VC_OK);
	one(s, a);
	assert_true(s->nodes[0].env.r >= sqrt(5));
	assert_true(s->nodes[0].env.r <= sqrt(5) + 2 * PI / 256 + 1e-12);
	assert_near(s->nodes[0].env.c[2], 2, 1e-15);
	vc_scene_destroy(s);
	/* a cone with its apex at the top, base radius 2, height 1: the
	 * base's sphere, radius 2 about the base centre */
	s = vc_scene_new();
	double t1[3] = { 0, 0, 1 };
	assert_int_equal(vc_cone(s, f, t1, 2, 0, &a), VC_OK);
	one(s, a);
	assert_true(s->nodes[0].env.r >= 2);
	assert_true(s->nodes[0].env.r <= 2 + 4 * PI / 256 + 1e-12);
	assert_near(s->nodes[0].env.c[2], 0, 1e-15);
	vc_scene_destroy(s);
	/* a half-space is unbounded */
	s = vc_scene_new();
	double n[3] = { 0, 0, 1 };
	assert_int_equal(vc_halfspace(s, n, 0, &a), VC_OK);
	one(s, a);
	assert_true(s->nodes[0].env.r == INFINITY);
	vc_scene_destroy(s);
}

/* ---- rebalancing -------------------------------------------------------------- */

#define MANY 10000

static void test_rebalance_union(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	vc_solid *kids = malloc(sizeof(vc_solid) * MANY), u;
	assert_non_null(kids);
	for (int i = 0; i < MANY; i++) {
		double c[3] = { i % 100, i / 100, 0 };
		assert_int_equal(vc_sphere(s, c, 0.3, &kids[i]), VC_OK);
	}
	assert_int_equal(vc_csg_n(s, VC_UNION, kids, MANY, &u), VC_OK);
	assert_int_equal(vc_object(s, u, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	vc_info info;
	assert_int_equal(vc_scene_info(s, &info), VC_OK);
	assert_int_equal(info.primitives, MANY);
	assert_int_equal(info.csg_nodes, MANY - 1);
	assert_int_equal(s->nnodes, 2 * MANY - 1);
	/* a binary tree of 10,000 leaves is at least ceil(log2 10000) + 1 = 15
	 * deep; the built chain would be 10,000 */
	if (!(info.depth >= 15 && info.depth <= 20))
		fail_msg("depth %lld", (long long)info.depth);
	/* the root's sphere holds every sphere */
	const sphere_env *root = &s->nodes[s->nnodes - 1].env;
	for (int i = 0; i < MANY; i++) {
		double c[3] = { i % 100, i / 100, 0 };
		assert_true(v3_dist(c, root->c) + 0.3 <= root->r * (1 + 1e-12));
	}
	free(kids);
	vc_scene_destroy(s);
}

/* ((A - B1) - B2) ... - B10000, as vc_csg_n builds it: a left chain of
 * differences that compile rewrites as A - (B1 u ... u B10000). */
static void test_rebalance_difference_chain(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	vc_solid *kids = malloc(sizeof(vc_solid) * (MANY + 1)), d;
	assert_non_null(kids);
	double lo[3] = { -1, -1, -1 }, hi[3] = { 100, 100, 1 };
	assert_int_equal(vc_box(s, lo, hi, &kids[0]), VC_OK);
	for (int i = 0; i < MANY; i++) {
		double c[3] = { i % 100, i / 100, 1 };
		assert_int_equal(vc_sphere(s, c, 0.25, &kids[i + 1]), VC_OK);
	}
	assert_int_equal(vc_csg_n(s, VC_DIFFERENCE, kids, MANY + 1, &d), VC_OK);
	assert_int_equal(vc_object(s, d, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	vc_info info;
	assert_int_equal(vc_scene_info(s, &info), VC_OK);
	assert_int_equal(info.primitives, MANY + 1);
	assert_int_equal(info.csg_nodes, MANY);
	/* root difference, over the box and a balanced union of the spheres */
	if (!(info.depth >= 16 && info.depth <= 20))
		fail_msg("depth %lld", (long long)info.depth);
	const node *root = &s->nodes[s->nnodes - 1];
	assert_int_equal(root->op, N_DIFFERENCE);
	assert_int_equal(s->nodes[root->left].op, N_LEAF);
	assert_int_equal(s->nodes[root->right].op, N_UNION);
	/* the difference still means the same: a dimple is out, between the
	 * dimples is in, below the dimples is in */
	for (int i = 0; i < MANY; i += 37) {
		double in_dimple[3] = { i % 100, i / 100, 0.9 };
		double between[3] = { i % 100 + 0.5, i / 100 + 0.5, 0.9 };
		double below[3] = { i % 100, i / 100, 0.7 };
		assert_false(ref_in(s, s->nnodes - 1, in_dimple, 0));
		assert_true(ref_in(s, s->nnodes - 1, between, 0));
		assert_true(ref_in(s, s->nnodes - 1, below, 0));
	}
	free(kids);
	vc_scene_destroy(s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_union_hand),
		cmocka_unit_test(test_intersection_hand),
		cmocka_unit_test(test_pairs_random),
		cmocka_unit_test(test_two_ellipses_hand),
		cmocka_unit_test(test_two_ellipses_random),
		cmocka_unit_test(test_prims_in_union_tree),
		cmocka_unit_test(test_prims_in_mixed_tree),
		cmocka_unit_test(test_tightness),
		cmocka_unit_test(test_rebalance_union),
		cmocka_unit_test(test_rebalance_difference_chain),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
