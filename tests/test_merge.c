/*
 * test_merge.c - coincident surfaces: the search by keys, copies and grids
 * (merge.c, spatial.c) merges exactly what the rule says, which the
 * exhaustive comparison of every pair of touching envelopes decides: the
 * same surfaces, signs and owners on random scenes full of shared faces,
 * copies, concentric spheres, stacked cylinders, near misses around the
 * tolerance, tiny and skewed primitives, near the origin and far from it.
 * Hand cases pin the counts; spatial_pairs is checked against all pairs.
 */
#include <stdlib.h>
#include <string.h>

#include "envelope.h"
#include "spatial.h"
#include "testutil.h"
#include "vec.h"

/* ---- spatial_pairs ------------------------------------------------------- */

typedef struct seen {
	int32_t n;
	unsigned char *count;   /* n x n */
} seen;

static void count_pair(void *ctx, int32_t i, int32_t j)
{
	seen *sn = ctx;
	int32_t a = i < j ? i : j, b = i < j ? j : i;
	sn->count[(size_t)a * (size_t)sn->n + (size_t)b]++;
}

static void check_pairs(vc_scene *s, const sphere_env *env, int32_t n,
                        const bool *mark, double tol)
{
	seen sn = { n, calloc((size_t)n * (size_t)n, 1) };
	assert_non_null(sn.count);
	assert_int_equal(spatial_pairs(s, env, n, mark, tol, count_pair, &sn),
	                 VC_OK);
	int32_t touching = 0;
	for (int32_t i = 0; i < n; i++)
		for (int32_t j = i + 1; j < n; j++) {
			unsigned char c = sn.count[(size_t)i * (size_t)n + (size_t)j];
			double d = v3_dist(env[i].c, env[j].c);
			bool want = d <= env[i].r + env[j].r + tol &&
			            (!mark || mark[i] || mark[j]);
			/* each touching pair once; a pair reported must touch
			 * (to the documented 1e-9) and have a marked member */
			if (want) {
				assert_int_equal(c, 1);
				touching++;
			} else {
				assert_true(c == 0 || (d <= (env[i].r + env[j].r + tol) *
				                                 (1 + 1e-9) &&
				                       (!mark || mark[i] || mark[j])));
			}
		}
	assert_true(touching > 0);
	free(sn.count);
}

static void test_spatial_random(void **state)
{
	(void)state;
	uint64_t rng = 4242;
	vc_scene *s = vc_scene_new();
	enum { N = 600 };
	sphere_env *env = malloc(sizeof(sphere_env) * N);
	bool *mark = malloc(N);
	assert_non_null(env);
	assert_non_null(mark);
	for (int it = 0; it < 12; it++) {
		/* radii over six orders of magnitude, rows, piles of copies,
		 * spheres just touching, far from the origin */
		double far = it % 3 == 2 ? 1e7 : 0;
		for (int i = 0; i < N; i++) {
			sphere_env *e = &env[i];
			int shape = it % 4;
			double r = exp(tu_uniform(&rng, log(1e-4), log(10)));
			for (int k = 0; k < 3; k++)
				e->c[k] = far + tu_uniform(&rng, -20, 20);
			if (shape == 1)   /* a row along y */
				v3_set(e->c, far, far + i * 0.5, far);
			if (shape == 2 && i > 0 && i % 3)   /* copies */
				*e = env[i - 1];
			e->r = shape == 1 ? 0.25 : r;
			if (shape == 3 && i > 0) {
				/* touching the previous one exactly */
				double u[3];
				tu_unit(&rng, u);
				e->r = env[i - 1].r * tu_uniform(&rng, 0.1, 2);
				v3_madd(e->c, env[i - 1].c, env[i - 1].r + e->r, u);
			}
			mark[i] = tu_rand(&rng) < 0.1;
		}
		double tol = it % 2 ? 1e-9 : 0.01;
		check_pairs(s, env, N, NULL, tol);
		check_pairs(s, env, N, mark, tol);
	}
	free(env);
	free(mark);
	vc_scene_destroy(s);
}

/* ---- the merge against the exhaustive rule ------------------------------- */

typedef struct recipe {
	int kind;           /* 0 sphere, 1 box, 2 cylinder, 3 cone, 4 half-space */
	double p[8];
	double m[12];
	bool xf;
} recipe;

static vc_solid build(vc_scene *s, const recipe *r, const double off[3])
{
	vc_solid a = -1, b;
	const double *p = r->p;
	switch (r->kind) {
	case 0: assert_int_equal(vc_sphere(s, p, p[3], &a), VC_OK); break;
	case 1: assert_int_equal(vc_box(s, p, p + 3, &a), VC_OK); break;
	case 2: assert_int_equal(vc_cylinder(s, p, p + 3, p[6], &a), VC_OK); break;
	case 3:
		assert_int_equal(vc_cone(s, p, p + 3, p[6], p[7], &a), VC_OK);
		break;
	default: assert_int_equal(vc_halfspace(s, p, p[3], &a), VC_OK); break;
	}
	if (r->xf) {
		assert_int_equal(vc_transform(s, a, r->m, &b), VC_OK);
		a = b;
	}
	assert_int_equal(vc_translate(s, a, off, &b), VC_OK);
	return b;
}

/* Coordinates on a half-unit lattice, so that faces, axes and centres
 * coincide, sometimes moved by a small amount around the tolerance. */
static double lat(uint64_t *rng)
{
	return 0.5 * (double)(int)tu_uniform(rng, -6, 6);
}

static double nudge(uint64_t *rng)
{
	/* none, or 1e-10 to 1e-6 evenly in the logarithm: the tolerance of
	 * these scenes is about 1e-8 */
	double v = tu_rand(rng) < 0.4 ? 0 : exp(tu_uniform(rng, log(1e-10),
	                                                   log(1e-6)));
	return tu_rand(rng) < 0.5 ? -v : v;
}

static void random_recipe(uint64_t *rng, recipe *r, const recipe *prev,
                          int nprev)
{
	if (nprev > 0 && tu_rand(rng) < 0.25) {
		/* a copy, or a copy moved a little, or scaled about its centre */
		*r = prev[(int)tu_uniform(rng, 0, nprev)];
		if (tu_rand(rng) < 0.5)
			r->p[(int)tu_uniform(rng, 0, 3)] += nudge(rng);
		if (r->kind == 0 && tu_rand(rng) < 0.5)
			r->p[3] *= tu_uniform(rng, 0.3, 0.9);   /* concentric */
		/* or a sphere of about tol on the surface of a sphere: flat
		 * enough for the rule to merge, when it is first in the order
		 * of left ends (the rule tests that way only) */
		if (r->kind == 0 && !r->xf && tu_rand(rng) < 0.3) {
			r->p[0] -= r->p[3];
			r->p[3] = exp(tu_uniform(rng, log(1e-9), log(1e-7)));
		}
		return;
	}
	memset(r, 0, sizeof *r);
	double u = tu_rand(rng);
	r->kind = u < 0.3 ? 0 : u < 0.6 ? 1 : u < 0.8 ? 2 : u < 0.95 ? 3 : 4;
	double *p = r->p;
	for (int k = 0; k < 3; k++)
		p[k] = lat(rng) + nudge(rng);
	switch (r->kind) {
	case 0:
		p[3] = 0.5 * (1 + (int)tu_uniform(rng, 0, 4));
		break;
	case 1:
		for (int k = 0; k < 3; k++)
			p[3 + k] = p[k] + 0.5 * (1 + (int)tu_uniform(rng, 0, 3)) +
			           nudge(rng);
		break;
	case 2:
	case 3: {
		int ax = (int)tu_uniform(rng, 0, 3);
		for (int k = 0; k < 3; k++)
			p[3 + k] = p[k];
		p[3 + ax] += 0.5 * (1 + (int)tu_uniform(rng, 0, 4));
		p[6] = 0.5 * (1 + (int)tu_uniform(rng, 0, 2)) + nudge(rng);
		p[7] = r->kind == 3 ? 0.25 * (int)tu_uniform(rng, 0, 3) : 0;
		break;
	}
	default: {
		int ax = (int)tu_uniform(rng, 0, 3);
		memset(p, 0, 3 * sizeof *p);
		p[ax] = tu_rand(rng) < 0.5 ? 1 : -1;
		p[3] = lat(rng) + nudge(rng);
		break;
	}
	}
	u = tu_rand(rng);
	if (u < 0.15) {
		r->xf = true;
		tu_rotation(rng, r->m);
	} else if (u < 0.25) {
		r->xf = true;
		tu_affine(rng, r->m, 0.2, 3, 0, NULL);
	}
}

static vc_scene *compile_recipes(const recipe *r, int n, const double off[3],
                                 bool exhaustive)
{
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	s->merge_exhaustive = exhaustive;
	for (int i = 0; i < n; i++)
		assert_int_equal(vc_object(s, build(s, &r[i], off), VC_NO_MATERIAL),
		                 VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	return s;
}

static void assert_same_merge(const vc_scene *a, const vc_scene *b)
{
	assert_int_equal(a->nsurf, b->nsurf);
	assert_int_equal(a->nrefs, b->nrefs);
	for (int32_t k = 0; k < a->nrefs; k++) {
		assert_int_equal(a->refs[k].surf, b->refs[k].surf);
		assert_int_equal(a->refs[k].sign, b->refs[k].sign);
	}
	for (int32_t i = 0; i <= a->nsurf; i++)
		assert_int_equal(a->owner_first[i], b->owner_first[i]);
	for (int32_t k = 0; k < a->nrefs; k++)
		assert_int_equal(a->owners[k], b->owners[k]);
}

static void test_merge_random(void **state)
{
	(void)state;
	uint64_t rng = 1111;
	enum { N = 160 };
	recipe *r = malloc(sizeof(recipe) * N);
	assert_non_null(r);
	int64_t merged = 0, refs = 0;
	for (int it = 0; it < 40; it++) {
		for (int i = 0; i < N; i++)
			random_recipe(&rng, &r[i], r, i);
		double off[3] = { 0, 0, 0 };
		if (it % 4 == 3)
			v3_set(off, 3e6, -2e6, 1e6);
		vc_scene *fast = compile_recipes(r, N, off, false);
		vc_scene *slow = compile_recipes(r, N, off, true);
		assert_same_merge(fast, slow);
		merged += fast->nrefs - fast->nsurf;
		refs += fast->nrefs;
		vc_scene_destroy(fast);
		vc_scene_destroy(slow);
	}
	/* the scenes do share surfaces: a good part of the references */
	assert_true(merged > refs / 10);
	free(r);
}

/* ---- hand cases ---------------------------------------------------------- */

static vc_scene *spheres(int n, bool concentric, bool exhaustive)
{
	vc_scene *s = vc_scene_new();
	s->merge_exhaustive = exhaustive;
	double c[3] = { 1, 2, 3 };
	vc_solid *kid = malloc(sizeof(vc_solid) * (size_t)n), u;
	assert_non_null(kid);
	for (int i = 0; i < n; i++)
		assert_int_equal(vc_sphere(s, c, concentric ? 1 + i * 1e-3 : 1,
		                           &kid[i]), VC_OK);
	assert_int_equal(vc_csg_n(s, VC_UNION, kid, (size_t)n, &u), VC_OK);
	assert_int_equal(vc_object(s, u, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	free(kid);
	return s;
}

static void test_merge_hand(void **state)
{
	(void)state;
	/* 500 identical spheres are one surface, 500 concentric ones 500 */
	for (int conc = 0; conc < 2; conc++) {
		vc_scene *a = spheres(500, conc, false), *b = spheres(500, conc, true);
		assert_int_equal(a->nsurf, conc ? 500 : 1);
		assert_same_merge(a, b);
		vc_scene_destroy(a);
		vc_scene_destroy(b);
	}
	/* a row of 50 unit boxes along y, face to face: the two x faces, the
	 * two z faces and the 51 y faces */
	vc_scene *s = vc_scene_new();
	for (int i = 0; i < 50; i++) {
		double lo[3] = { 0, i, 0 }, hi[3] = { 1, i + 1, 1 };
		vc_solid a;
		assert_int_equal(vc_box(s, lo, hi, &a), VC_OK);
		assert_int_equal(vc_object(s, a, VC_NO_MATERIAL), VC_OK);
	}
	assert_int_equal(vc_scene_compile(s), VC_OK);
	assert_int_equal(s->nsurf, 4 + 51);
	vc_scene_destroy(s);
	/* three cylinders stacked on one axis: one side, four caps; moved
	 * 1e-3 apart sideways, three sides */
	for (int moved = 0; moved < 2; moved++) {
		s = vc_scene_new();
		for (int i = 0; i < 3; i++) {
			double f[3] = { moved * 1e-3 * i, 0, i }, t[3] = { f[0], 0, i + 1 };
			vc_solid a;
			assert_int_equal(vc_cylinder(s, f, t, 0.5, &a), VC_OK);
			assert_int_equal(vc_object(s, a, VC_NO_MATERIAL), VC_OK);
		}
		assert_int_equal(vc_scene_compile(s), VC_OK);
		assert_int_equal(s->nsurf, moved ? 3 + 4 : 1 + 4);
		vc_scene_destroy(s);
	}
}

/* Cones, which have no key (searched as wild, each kind apart), among
 * spheres and boxes: two cones 1e-12 apart, within the tolerance, are one
 * cone surface with their caps shared, a third 1e-3 aside is another; the
 * same as the exhaustive merge. */
static void test_merge_wild(void **state)
{
	(void)state;
	vc_scene *sc[2];
	for (int k = 0; k < 2; k++) {
		vc_scene *s = sc[k] = vc_scene_new();
		s->merge_exhaustive = k == 1;
		for (int i = 0; i < 3; i++) {
			double dx = i == 1 ? 1e-12 : i == 2 ? 1e-3 : 0;
			double f[3] = { dx, 0, 0 }, t[3] = { dx, 0, 1 };
			double c[3] = { 3 + i, 0, 0 }, lo[3] = { 0, 2 + i, 0 };
			double hi[3] = { 1, 2.5 + i, 1 };
			vc_solid a;
			assert_int_equal(vc_cone(s, f, t, 0.5, 0.25, &a), VC_OK);
			assert_int_equal(vc_object(s, a, VC_NO_MATERIAL), VC_OK);
			assert_int_equal(vc_sphere(s, c, 0.25, &a), VC_OK);
			assert_int_equal(vc_object(s, a, VC_NO_MATERIAL), VC_OK);
			assert_int_equal(vc_box(s, lo, hi, &a), VC_OK);
			assert_int_equal(vc_object(s, a, VC_NO_MATERIAL), VC_OK);
		}
		assert_int_equal(vc_scene_compile(s), VC_OK);
	}
	int cones = 0;
	for (int32_t i = 0; i < sc[0]->nsurf; i++)
		cones += sc[0]->surf[i].kind == SURF_CONE;
	assert_int_equal(cones, 2);
	assert_same_merge(sc[0], sc[1]);
	vc_scene_destroy(sc[0]);
	vc_scene_destroy(sc[1]);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_spatial_random),
		cmocka_unit_test(test_merge_random),
		cmocka_unit_test(test_merge_hand),
		cmocka_unit_test(test_merge_wild),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
