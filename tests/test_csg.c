/*
 * test_csg.c - inclusion, the exact first hit and the shadow query
 * (PAPER.md sections 2-3): csg_classify's in/on/out on hand-worked points
 * and against a brute-force classifier on random trees; coincident faces
 * (a box minus a box sharing faces, two boxes sharing a face, stacked
 * cylinders) merged into one surface and rendered without speckles or
 * internal faces; csg_first_hit on hollows, holes and from inside a
 * solid; csg_blocked free of acne on lit surfaces and true behind an
 * occluder.
 */
#include <stdlib.h>
#include <string.h>

#include "csg.h"
#include "quadric.h"
#include "testutil.h"
#include "vec.h"

/* ---- fixtures ------------------------------------------------------------ */

typedef struct fixture {
	vc_scene *s;
	csg_scratch w;
} fixture;

static void compile(fixture *fx, vc_solid a)
{
	assert_int_equal(vc_object(fx->s, a, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_scene_compile(fx->s), VC_OK);
	assert_int_equal(csg_scratch_init(fx->s, &fx->w), VC_OK);
}

static void release(fixture *fx)
{
	csg_scratch_free(fx->s, &fx->w);
	vc_scene_destroy(fx->s);
	fx->s = NULL;
}

static vc_solid sphere(vc_scene *s, double x, double y, double z, double r)
{
	double c[3] = { x, y, z };
	vc_solid a;
	assert_int_equal(vc_sphere(s, c, r, &a), VC_OK);
	return a;
}

static vc_solid box(vc_scene *s, double x0, double y0, double z0, double x1,
                    double y1, double z1)
{
	double lo[3] = { x0, y0, z0 }, hi[3] = { x1, y1, z1 };
	vc_solid a;
	assert_int_equal(vc_box(s, lo, hi, &a), VC_OK);
	return a;
}

static vc_solid cylinder(vc_scene *s, double x0, double y0, double z0,
                         double x1, double y1, double z1, double r)
{
	double f[3] = { x0, y0, z0 }, t[3] = { x1, y1, z1 };
	vc_solid a;
	assert_int_equal(vc_cylinder(s, f, t, r, &a), VC_OK);
	return a;
}

static vc_solid op(vc_scene *s, vc_op o, vc_solid a, vc_solid b)
{
	vc_solid r;
	assert_int_equal(vc_csg(s, o, a, b, &r), VC_OK);
	return r;
}

/* The ID of the only surface of kind k through world point p with a
 * gradient parallel to n there (either way); fails unless there is exactly
 * one, so it also checks that coincident surfaces were merged. */
static int32_t surf_at(const vc_scene *s, int kind, const double p[3],
                       const double n[3])
{
	int32_t found = -1;
	int count = 0;
	for (int32_t i = 0; i < s->nsurf; i++) {
		const surface *sf = &s->surf[i];
		if (sf->kind != kind)
			continue;
		double g[3];
		quad_gradient(sf, p, g);
		double gl = v3_len(g);
		if (!(gl > 0) || fabs(quad_eval(sf, p)) > 1e-9 * gl)
			continue;
		if (fabs(fabs(v3_dot(g, n)) / (gl * v3_len(n)) - 1) > 1e-9)
			continue;
		found = i;
		count++;
	}
	if (count != 1)
		fail_msg("%d surfaces of kind %d through (%g %g %g)", count, kind,
		         p[0], p[1], p[2]);
	return found;
}

static unsigned classify(fixture *fx, double x, double y, double z, int32_t on)
{
	double p[3] = { x, y, z };
	return csg_classify(fx->s, &fx->w, p, on);
}

/* ---- csg_classify --------------------------------------------------------- */

static void test_classify_sphere(void **state)
{
	(void)state;
	fixture fx = { vc_scene_new(), { 0 } };
	compile(&fx, sphere(fx.s, 1, 2, 3, 2));
	assert_int_equal(classify(&fx, 1, 2, 3, -1), 3);
	assert_int_equal(classify(&fx, 2.9, 2, 3, -1), 3);
	assert_int_equal(classify(&fx, 3.1, 2, 3, -1), 0);
	assert_int_equal(classify(&fx, 1, 2, 6, -1), 0);
	assert_int_equal(classify(&fx, 100, 2, 3, -1), 0);
	/* on the surface: with on = the sphere, the boundary (the solid is on
	 * f <= 0: bit 0); without it, a closed solid's point */
	assert_int_equal(classify(&fx, 1, 2, 5, 0), 1);
	assert_int_equal(classify(&fx, -1, 2, 3, 0), 1);
	assert_int_equal(classify(&fx, 1, 2, 5, -1), 3);
	/* on = the sphere but the point is far away: still out */
	assert_int_equal(classify(&fx, 1, 2, 50, 0), 0);
	/* on-surface points found by rays, at random */
	uint64_t rng = 5;
	for (int i = 0; i < 1000; i++) {
		double u[3], o[3], c[3] = { 1, 2, 3 }, d[3], t[2], p[3];
		tu_unit(&rng, u);
		v3_madd(o, c, 10, u);
		tu_unit(&rng, d);
		v3_madd(d, d, -3, u);
		v3_normalize(d);
		if (quad_roots(&fx.s->surf[0], o, d, t) != 2)
			continue;
		v3_madd(p, o, t[0], d);
		assert_int_equal(csg_classify(fx.s, &fx.w, p, 0), 1);
		unsigned m = csg_classify(fx.s, &fx.w, p, -1);
		assert_true(m == 0 || m == 3);
	}
	release(&fx);
}

static void test_classify_box(void **state)
{
	(void)state;
	fixture fx = { vc_scene_new(), { 0 } };
	compile(&fx, box(fx.s, 0, 0, 0, 1, 2, 3));
	double px[3] = { 1, 1, 1.5 }, nx[3] = { 1, 0, 0 };
	int32_t x1 = surf_at(fx.s, SURF_PLANE, px, nx);
	assert_int_equal(classify(&fx, 0.5, 1, 1.5, -1), 3);
	assert_int_equal(classify(&fx, 1.5, 1, 1.5, -1), 0);
	assert_int_equal(classify(&fx, 0.5, -0.1, 1.5, -1), 0);
	assert_int_equal(classify(&fx, 0.5, 1, 3.1, -1), 0);
	/* on the face x = 1 */
	assert_int_equal(classify(&fx, 1, 1, 1.5, x1), 1);
	assert_int_equal(classify(&fx, 1, 1, 1.5, -1), 3);
	/* on the plane x = 1 but outside the face */
	assert_int_equal(classify(&fx, 1, 5, 1.5, x1), 0);
	assert_int_equal(classify(&fx, 1, 1, -0.5, x1), 0);
	/* an interior point claimed to be on x = 1 is on its half-space's
	 * boundary by the caller's word: bit 0 only */
	assert_int_equal(classify(&fx, 0.5, 1, 1.5, x1), 1);
	release(&fx);
}

static void test_classify_difference(void **state)
{
	(void)state;
	/* the box [0,2]^3 minus the ball of radius 0.5 about (2, 1, 1) */
	fixture fx = { vc_scene_new(), { 0 } };
	compile(&fx, op(fx.s, VC_DIFFERENCE, box(fx.s, 0, 0, 0, 2, 2, 2),
	                sphere(fx.s, 2, 1, 1, 0.5)));
	double n1[3] = { 1, 0, 0 };
	double px0[3] = { 0, 1, 1 }, px2[3] = { 2, 1.6, 1 }, ps[3] = { 1.5, 1, 1 };
	int32_t x0 = surf_at(fx.s, SURF_PLANE, px0, n1);
	int32_t x2 = surf_at(fx.s, SURF_PLANE, px2, n1);
	int32_t sp = surf_at(fx.s, SURF_SPHERE, ps, n1);
	assert_int_equal(classify(&fx, 0.5, 1, 1, -1), 3);
	assert_int_equal(classify(&fx, 1.9, 1, 1, -1), 0);   /* in the ball */
	assert_int_equal(classify(&fx, 2.1, 1, 1, -1), 0);   /* outside the box */
	assert_int_equal(classify(&fx, 1.9, 1.8, 1, -1), 3);
	/* on the ball's surface inside the box: the solid is on f >= 0 */
	assert_int_equal(classify(&fx, 1.5, 1, 1, sp), 2);
	assert_int_equal(classify(&fx, 2, 1.5, 1, sp), 2);
	/* on the box's faces */
	assert_int_equal(classify(&fx, 0, 1, 1, x0), 1);
	assert_int_equal(classify(&fx, 2, 1.6, 1, x2), 1);
	/* the part of the face x = 2 the ball removed */
	assert_int_equal(classify(&fx, 2, 1, 1, x2), 0);
	assert_int_equal(classify(&fx, 2, 1.2, 1.1, x2), 0);
	/* the ball's surface outside the box is not boundary */
	assert_int_equal(classify(&fx, 2.5, 1, 1, sp), 0);
	release(&fx);

	/* a hemisphere: ball n (z <= 0) */
	fx.s = vc_scene_new();
	double nz[3] = { 0, 0, 1 };
	vc_solid h;
	assert_int_equal(vc_halfspace(fx.s, nz, 0, &h), VC_OK);
	compile(&fx, op(fx.s, VC_INTERSECTION, sphere(fx.s, 0, 0, 0, 1), h));
	double o[3] = { 0, 0, 0 }, bot[3] = { 0, 0, -1 };
	int32_t pl = surf_at(fx.s, SURF_PLANE, o, nz);
	int32_t sph = surf_at(fx.s, SURF_SPHERE, bot, nz);
	assert_int_equal(classify(&fx, 0, 0, -0.5, -1), 3);
	assert_int_equal(classify(&fx, 0, 0, 0.5, -1), 0);
	assert_int_equal(classify(&fx, 0.3, 0.2, 0, pl), 1);
	assert_int_equal(classify(&fx, 3, 0, 0, pl), 0);
	assert_int_equal(classify(&fx, 0, 0, -1, sph), 1);
	assert_int_equal(classify(&fx, 0, 0, 1, sph), 0);
	release(&fx);
}

/* ---- random trees against a brute-force classifier ------------------------ */

static bool ref_in(const vc_scene *s, int32_t n, const double p[3])
{
	const node *nd = &s->nodes[n];
	if (nd->op == N_LEAF) {
		const prim *pr = &s->prims[nd->left];
		for (int32_t k = 0; k < pr->count; k++) {
			const surfref *r = &s->refs[pr->first + k];
			if (quad_eval(&s->surf[r->surf], p) * r->sign > 0)
				return false;
		}
		return true;
	}
	bool l = ref_in(s, nd->left, p), r = ref_in(s, nd->right, p);
	return nd->op == N_UNION ? l || r : nd->op == N_INTERSECTION ? l && r
	                                                             : l && !r;
}

/* Distance to the nearest surface, to first order. */
static double near_surface(const vc_scene *s, const double p[3])
{
	double best = INFINITY;
	for (int32_t i = 0; i < s->nsurf; i++) {
		double g[3];
		quad_gradient(&s->surf[i], p, g);
		double gl = v3_len(g);
		double f = fabs(quad_eval(&s->surf[i], p));
		best = fmin(best, gl > 0 ? f / gl : (f == 0 ? 0 : INFINITY));
	}
	return best;
}

static vc_solid random_solid(uint64_t *rng, vc_scene *s, int depth)
{
	if (depth == 0 || tu_rand(rng) < 0.25) {
		double c[3], e[3], m[12];
		for (int k = 0; k < 3; k++) {
			c[k] = tu_uniform(rng, -2, 2);
			e[k] = c[k] + tu_uniform(rng, -1.5, 1.5);
		}
		vc_solid a, b;
		int kind = (int)(tu_rand(rng) * 5);
		if (kind == 4) {
			/* unbounded: folded on top of the balanced groups */
			double n[3];
			tu_unit(rng, n);
			assert_int_equal(vc_halfspace(s, n, tu_uniform(rng, -1, 1), &a),
			                 VC_OK);
			return a;
		}
		if (kind == 0)
			a = sphere(s, c[0], c[1], c[2], tu_uniform(rng, 0.3, 1.5));
		else if (kind == 1)
			a = box(s, c[0] - 1, c[1] - 0.5, c[2] - 0.7, c[0] + 0.4,
			        c[1] + 1, c[2] + 0.6);
		else if (kind == 2)
			a = cylinder(s, c[0], c[1], c[2], e[0], e[1], e[2],
			             tu_uniform(rng, 0.2, 1));
		else
			assert_int_equal(vc_cone(s, c, e, tu_uniform(rng, 0, 1),
			                         tu_uniform(rng, 0.2, 1), &a), VC_OK);
		tu_affine(rng, m, 0.5, 2, 1, NULL);
		assert_int_equal(vc_transform(s, a, m, &b), VC_OK);
		return b;
	}
	vc_solid l = random_solid(rng, s, depth - 1);
	vc_solid r = random_solid(rng, s, depth - 1);
	double x = tu_rand(rng);
	return op(s, x < 0.55 ? VC_UNION : x < 0.75 ? VC_INTERSECTION : VC_DIFFERENCE,
	          l, r);
}

/* Without a surface, csg_classify answers 0 or 3, and agrees with the
 * brute-force classifier away from surfaces: the envelopes and the short
 * cuts prune nothing that matters.  On a surface, at a ray's first hit,
 * the answer is the side csg_first_hit reports. */
static void test_classify_random(void **state)
{
	(void)state;
	uint64_t rng = 8675309;
	long in = 0, out = 0, hits = 0, misses = 0;
	for (int sc = 0; sc < 150; sc++) {
		fixture fx = { vc_scene_new(), { 0 } };
		compile(&fx, random_solid(&rng, fx.s, 4));
		for (int k = 0; k < 400; k++) {
			double p[3];
			/* in the bounded part's envelope, or around it */
			double u[3];
			tu_unit(&rng, u);
			v3_madd(p, fx.s->bounds.c, fx.s->bounds.r * tu_uniform(&rng, 0, 1.2), u);
			unsigned m = csg_classify(fx.s, &fx.w, p, -1);
			assert_true(m == 0 || m == 3);
			if (near_surface(fx.s, p) < 1e-9)
				continue;
			bool want = ref_in(fx.s, fx.s->nnodes - 1, p);
			if ((m == 3) != want)
				fail_msg("scene %d: (%g %g %g) classified %u", sc, p[0], p[1],
				         p[2], m);
			if (want)
				in++;
			else
				out++;
		}
		for (int k = 0; k < 200; k++) {
			double o[3], d[3], u[3], aim[3];
			tu_unit(&rng, u);
			v3_scale(o, u, 8);
			for (int i = 0; i < 3; i++)
				aim[i] = tu_uniform(&rng, -2, 2);
			v3_sub(d, aim, o);
			v3_normalize(d);
			csg_hit hit;
			if (!csg_first_hit(fx.s, &fx.w, o, d, 0, INFINITY, &hit)) {
				/* a miss: no boundary anywhere along the ray */
				bool at_o = ref_in(fx.s, fx.s->nnodes - 1, o);
				for (int j = 1; j <= 64; j++) {
					double q[3];
					v3_madd(q, o, j * 0.25, d);
					if (near_surface(fx.s, q) > 1e-9 &&
					    ref_in(fx.s, fx.s->nnodes - 1, q) != at_o)
						fail_msg("scene %d: a missed ray crosses the solid at "
						         "t = %g", sc, j * 0.25);
				}
				misses++;
				continue;
			}
			double p[3];
			v3_madd(p, o, hit.t, d);
			assert_int_equal(csg_classify(fx.s, &fx.w, p, hit.surf), hit.side);
			/* no boundary before the first hit: just before it, and at
			 * a random point before it, the membership is the origin's */
			double q[3], eps = 1e-6;
			bool at_o = ref_in(fx.s, fx.s->nnodes - 1, o);
			v3_madd(q, o, hit.t - eps, d);
			if (near_surface(fx.s, q) > 1e-9 && near_surface(fx.s, o) > 1e-9) {
				assert_true(ref_in(fx.s, fx.s->nnodes - 1, q) == at_o);
				v3_madd(q, o, hit.t * tu_rand(&rng), d);
				if (near_surface(fx.s, q) > 1e-9)
					assert_true(ref_in(fx.s, fx.s->nnodes - 1, q) == at_o);
				hits++;
			}
		}
		release(&fx);
	}
	if (!(in > 4000 && out > 4000 && hits > 4000 && misses > 1000))
		fail_msg("in %ld out %ld hits %ld misses %ld", in, out, hits, misses);
}

/* The first hit by intervals (span.c) is the first hit by inclusion tests
 * (csg_resolve), bit for bit, on random trees of every primitive kind,
 * for rays from outside, from inside and grazing the envelopes, on the
 * whole tree and from a point of the solid.  The inclusion path is the
 * one scenes too large for spans take. */
static void test_span_matches_inclusion(void **state)
{
	(void)state;
	uint64_t rng = 20261217;
	long hits = 0, misses = 0, inside = 0;
	for (int sc = 0; sc < 200; sc++) {
		fixture fx = { vc_scene_new(), { 0 } };
		compile(&fx, random_solid(&rng, fx.s, 1 + sc % 5));
		assert_non_null(fx.w.span.iv);
		span *keep = fx.w.span.iv;
		for (int k = 0; k < 300; k++) {
			double o[3], d[3], u[3], aim[3];
			tu_unit(&rng, u);
			/* from afar, or from within the scene's envelope */
			double r = k % 3 == 0 ? tu_uniform(&rng, 0, 1) * fx.s->bounds.r : 8;
			v3_madd(o, fx.s->bounds.c, r, u);
			for (int i = 0; i < 3; i++)
				aim[i] = fx.s->bounds.c[i] + tu_uniform(&rng, -1.2, 1.2) *
				         fx.s->bounds.r;
			v3_sub(d, aim, o);
			if (k % 7 == 0) {
				/* along an axis: rays parallel to faces and cylinder axes */
				v3_set(d, 0, 0, 0);
				d[k % 3] = k % 2 ? 1 : -1;
			}
			v3_normalize(d);
			double tmin = k % 5 == 0 ? 0.5 : fx.s->tol;
			csg_hit a, b;
			fx.w.span.iv = keep;
			bool ha = csg_first_hit(fx.s, &fx.w, o, d, tmin, INFINITY, &a);
			fx.w.span.iv = NULL;
			bool hb = csg_first_hit(fx.s, &fx.w, o, d, tmin, INFINITY, &b);
			fx.w.span.iv = keep;
			if (ha != hb)
				fail_msg("scene %d ray %d: spans %s, inclusion %s", sc, k,
				         ha ? "hit" : "miss", hb ? "hit" : "miss");
			if (!ha) {
				misses++;
				continue;
			}
			if (a.t != b.t || a.surf != b.surf || a.side != b.side)
				fail_msg("scene %d ray %d: spans t %.17g surf %d side %d, "
				         "inclusion t %.17g surf %d side %d", sc, k, a.t,
				         a.surf, a.side, b.t, b.surf, b.side);
			hits++;
			inside += csg_classify(fx.s, &fx.w, o, -1) == 3;
		}
		fx.w.span.iv = keep;
		release(&fx);
	}
	if (!(hits > 20000 && misses > 5000 && inside > 500))
		fail_msg("hits %ld misses %ld from inside %ld", hits, misses, inside);
}

/* Shadow rays by spans (csg_blocked) answer as by inclusion tests, from
 * first hits on random trees towards random lights, near and far, and
 * with the light on the far side of the solid. */
static void test_span_blocked_matches_inclusion(void **state)
{
	(void)state;
	uint64_t rng = 1217;
	long blocked = 0, lit = 0;
	for (int sc = 0; sc < 150; sc++) {
		fixture fx = { vc_scene_new(), { 0 } };
		compile(&fx, random_solid(&rng, fx.s, 1 + sc % 5));
		span *keep = fx.w.span.iv;
		for (int k = 0; k < 200; k++) {
			double o[3], d[3], u[3], aim[3];
			tu_unit(&rng, u);
			v3_madd(o, fx.s->bounds.c, 8, u);
			for (int i = 0; i < 3; i++)
				aim[i] = fx.s->bounds.c[i] + tu_uniform(&rng, -1, 1) *
				         fx.s->bounds.r;
			v3_sub(d, aim, o);
			v3_normalize(d);
			csg_hit hit;
			if (!csg_first_hit(fx.s, &fx.w, o, d, 0, INFINITY, &hit))
				continue;
			double p[3], light[3], L[3];
			v3_madd(p, o, hit.t, d);
			tu_unit(&rng, u);
			double r = k % 2 ? 10 : tu_uniform(&rng, 0.2, 1.5) * fx.s->bounds.r;
			v3_madd(light, fx.s->bounds.c, r, u);
			if (k % 3 == 0) {
				/* grazing: a light all but in the tangent plane, where
				 * the root at p itself strays from 0 */
				double n[3], tg[3];
				csg_normal(fx.s, &hit, p, n);
				v3_cross(tg, n, u);
				if (v3_len(tg) > 0.1) {
					v3_normalize(tg);
					v3_madd(tg, tg, tu_uniform(&rng, -1e-7, 1e-7), n);
					v3_madd(light, p, 5, tg);
				}
			}
			v3_sub(L, light, p);
			double dist = v3_len(L);
			v3_scale(L, L, 1 / dist);
			fx.w.span.iv = keep;
			bool a = csg_blocked(fx.s, &fx.w, p, L, dist, hit.surf);
			fx.w.span.iv = NULL;
			bool b = csg_blocked(fx.s, &fx.w, p, L, dist, hit.surf);
			fx.w.span.iv = keep;
			if (a != b)
				fail_msg("scene %d ray %d: spans %s, inclusion %s", sc, k,
				         a ? "blocked" : "lit", b ? "blocked" : "lit");
			blocked += a;
			lit += !a;
		}
		release(&fx);
	}
	if (!(blocked > 2000 && lit > 5000))
		fail_msg("blocked %ld lit %ld", blocked, lit);
}

/* ---- coincident faces ------------------------------------------------------- */

#define RW 64
#define RH 64

typedef struct image {
	vc_framebuffer fb;
	float rgba[RW * RH * 4];
	float depth[RW * RH];
	int32_t id[RW * RH];
} image;

/* s's picture under schedule code (NULL: the default). */
static void render_code(vc_scene *s, image *im, const char *code)
{
	memset(im, 0, sizeof *im);
	im->fb.width = RW;
	im->fb.height = RH;
	im->fb.rgba = im->rgba;
	im->fb.depth = im->depth;
	im->fb.id = im->id;
	vc_render_options opt;
	vc_render_options_default(&opt);
	if (code)
		assert_int_equal(vc_schedule_parse(code, &opt.schedule), VC_OK);
	assert_int_equal(vc_render(s, &opt, &im->fb, NULL), VC_OK);
}

static void render(vc_scene *s, image *im)
{
	render_code(s, im, NULL);
}

/* A rigid map with no exact numbers in it, applied to whole solids and to
 * the camera, so coincidence has to survive rounding. */
static void odd_rigid(double m[12], double inv[12])
{
	const double k = 3.14159265358979323846 / 180;
	double d1 = 17 * k, d2 = 29 * k, d3 = 41 * k, a[12];
	double rx[12] = { 1, 0, 0, 0, 0, cos(d1), -sin(d1), 0,
	                  0, sin(d1), cos(d1), 0 };
	double ry[12] = { cos(d2), 0, sin(d2), 0, 0, 1, 0, 0,
	                  -sin(d2), 0, cos(d2), 0 };
	double rz[12] = { cos(d3), -sin(d3), 0, 0.3, sin(d3), cos(d3), 0, -0.7,
	                  0, 0, 1, 0.2 };
	m34_mul(a, ry, rx);
	m34_mul(m, rz, a);
	assert_int_equal(m34_invert(inv, m), 1);
}

static vc_solid place(vc_scene *s, vc_solid a, const double m[12])
{
	vc_solid b;
	assert_int_equal(vc_transform(s, a, m, &b), VC_OK);
	return b;
}

/* Sets the camera from local eye/target/up through m. */
static void local_camera(vc_scene *s, const double m[12], double ex, double ey,
                         double ez, double tx, double ty, double tz,
                         double ux, double uy, double uz)
{
	double e[3] = { ex, ey, ez }, t[3] = { tx, ty, tz }, u[3] = { ux, uy, uz };
	double we[3], wt[3], wu[3];
	m34_point(we, m, e);
	m34_point(wt, m, t);
	m34_vector(wu, m, u);
	assert_int_equal(vc_set_camera(s, we, wt, wu, 40), VC_OK);
	assert_int_equal(vc_set_image(s, RW, RH), VC_OK);
}

/* Pixel (x, y)'s ray in local coordinates. */
static void local_ray(const vc_scene *s, const double inv[12], int x, int y,
                      double o[3], double d[3])
{
	double wo[3], wd[3];
	assert_int_equal(vc_pixel_ray(s, x, y, wo, wd), VC_OK);
	m34_point(o, inv, wo);
	m34_vector(d, inv, wd);
}

/* A box minus a box sharing five of its faces:
 * [0,2]^3 - [1,2]x[0,2]x[0,2] = [0,1]x[0,2]x[0,2].  Seen head-on through the
 * face y = 0: the kept half shows one surface ID, the removed half (where
 * both boxes' y = 0 faces coincide) shows nothing. */
static void test_coincident_difference(void **state)
{
	(void)state;
	double m[12], inv[12];
	odd_rigid(m, inv);
	vc_scene *s = vc_scene_new();
	vc_solid a = box(s, 0, 0, 0, 2, 2, 2), b = box(s, 1, 0, 0, 2, 2, 2);
	assert_int_equal(vc_object(s, place(s, op(s, VC_DIFFERENCE, a, b), m),
	                           VC_NO_MATERIAL), VC_OK);
	local_camera(s, m, 1, -6, 1, 1, 0, 1, 0, 0, 1);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	vc_info info;
	assert_int_equal(vc_scene_info(s, &info), VC_OK);
	assert_int_equal(info.surfaces, 12);
	assert_int_equal(info.planes, 12);
	/* x = 2, y = 0, y = 2, z = 0, z = 2 are shared; x = 1 is new */
	assert_int_equal(info.distinct_surfaces, 7);
	double lp[3] = { 0.5, 0, 1 }, ln[3] = { 0, 1, 0 }, wp[3], wn[3];
	m34_point(wp, m, lp);
	m34_vector(wn, m, ln);
	int32_t y0 = surf_at(s, SURF_PLANE, wp, wn);

	image *im = malloc(sizeof *im);
	assert_non_null(im);
	render(s, im);
	int face = 0, removed = 0, outside = 0;
	const double g = 1e-3;
	for (int y = 0; y < RH; y++)
		for (int x = 0; x < RW; x++) {
			double o[3], d[3];
			local_ray(s, inv, x, y, o, d);
			double t = -o[1] / d[1], px = o[0] + t * d[0], pz = o[2] + t * d[2];
			int32_t id = im->id[y * RW + x];
			if (pz > g && pz < 2 - g && px > g && px < 1 - g) {
				face++;
				if (id != y0)
					fail_msg("pixel (%d, %d) on the kept face: id %d, want %d",
					         x, y, id, y0);
			} else if (pz > g && pz < 2 - g && px > 1 + g && px < 2 - g) {
				removed++;
				if (id != -1)
					fail_msg("pixel (%d, %d) on the removed face: id %d", x, y,
					         id);
			} else if (px < -g || px > 2 + g || pz < -g || pz > 2 + g) {
				outside++;
				assert_int_equal(id, -1);
			}
		}
	assert_true(face > 300 && removed > 300 && outside > 300);
	free(im);
	vc_scene_destroy(s);
}

/* Two boxes sharing the face x = 1: [0,1]^3 u [1,2]x[0,1]x[0,1].  The
 * shared face is one surface, and it never shows: not from outside, not
 * from a camera inside the first box looking through it. */
static void test_coincident_union(void **state)
{
	(void)state;
	double m[12], inv[12];
	odd_rigid(m, inv);
	vc_scene *s = vc_scene_new();
	vc_solid a = box(s, 0, 0, 0, 1, 1, 1), b = box(s, 1, 0, 0, 2, 1, 1);
	assert_int_equal(vc_object(s, place(s, op(s, VC_UNION, a, b), m),
	                           VC_NO_MATERIAL), VC_OK);
	local_camera(s, m, 1, -5, 0.5, 1, 0, 0.5, 0, 0, 1);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	vc_info info;
	assert_int_equal(vc_scene_info(s, &info), VC_OK);
	assert_int_equal(info.surfaces, 12);
	/* y = 0, y = 1, z = 0, z = 1 and the shared x = 1 merge */
	assert_int_equal(info.distinct_surfaces, 7);
	double wp[3], wn[3];
	double lp1[3] = { 1, 0.5, 0.5 }, lnx[3] = { 1, 0, 0 };
	m34_point(wp, m, lp1);
	m34_vector(wn, m, lnx);
	int32_t shared = surf_at(s, SURF_PLANE, wp, wn);
	double lp2[3] = { 2, 0.5, 0.5 };
	m34_point(wp, m, lp2);
	int32_t x2 = surf_at(s, SURF_PLANE, wp, wn);
	double lp3[3] = { 0.5, 0, 0.5 }, lny[3] = { 0, 1, 0 };
	m34_point(wp, m, lp3);
	m34_vector(wn, m, lny);
	int32_t y0 = surf_at(s, SURF_PLANE, wp, wn);

	image *im = malloc(sizeof *im);
	assert_non_null(im);
	/* head-on through y = 0: one ID across both boxes' halves, no seam */
	render(s, im);
	int face = 0, seam = 0;
	const double g = 1e-3;
	for (int y = 0; y < RH; y++)
		for (int x = 0; x < RW; x++) {
			double o[3], d[3];
			local_ray(s, inv, x, y, o, d);
			double t = -o[1] / d[1], px = o[0] + t * d[0], pz = o[2] + t * d[2];
			int32_t id = im->id[y * RW + x];
			assert_true(id != shared);
			if (pz > g && pz < 1 - g && px > g && px < 2 - g) {
				face++;
				if (fabs(px - 1) < 0.1)
					seam++;
				if (id != y0)
					fail_msg("pixel (%d, %d): id %d, want %d", x, y, id, y0);
			}
		}
	assert_true(face > 300 && seam > 20);

	/* from eight oblique directions */
	for (int v = 0; v < 8; v++) {
		double ex = 1 + 4 * cos(v * 0.785 + 0.3), ey = 0.5 + 4 * sin(v * 0.785 + 0.3);
		double ez = v % 2 ? 3 : -2;
		local_camera(s, m, ex, ey, ez, 1, 0.5, 0.5, 0, 0, 1);
		render(s, im);
		int hit = 0;
		for (int i = 0; i < RW * RH; i++) {
			if (im->id[i] == shared)
				fail_msg("view %d: the internal face shows at pixel %d", v, i);
			hit += im->id[i] >= 0;
		}
		assert_true(hit > 200);
	}

	/* from inside the first box, looking through the shared face at x = 2 */
	local_camera(s, m, 0.5, 0.5, 0.5, 2, 0.5, 0.5, 0, 0, 1);
	render(s, im);
	int through = 0;
	for (int y = 0; y < RH; y++)
		for (int x = 0; x < RW; x++) {
			double o[3], d[3];
			local_ray(s, inv, x, y, o, d);
			int32_t id = im->id[y * RW + x];
			if (id == shared)
				fail_msg("inside: the internal face shows at (%d, %d)", x, y);
			double t = (2 - o[0]) / d[0];
			double py = o[1] + t * d[1], pz = o[2] + t * d[2];
			if (py > g && py < 1 - g && pz > g && pz < 1 - g) {
				through++;
				if (id != x2)
					fail_msg("inside: pixel (%d, %d) id %d, want the far face %d",
					         x, y, id, x2);
			}
		}
	assert_true(through > 1000);
	free(im);
	vc_scene_destroy(s);
}

/* Two cylinders of one radius stacked on a shared cap: one lateral
 * surface, the caps z = 0, z = 1 (shared, internal) and z = 2. */
static void test_coincident_cylinders(void **state)
{
	(void)state;
	double m[12], inv[12];
	odd_rigid(m, inv);
	vc_scene *s = vc_scene_new();
	vc_solid a = cylinder(s, 0, 0, 0, 0, 0, 1, 1);
	vc_solid b = cylinder(s, 0, 0, 1, 0, 0, 2, 1);
	assert_int_equal(vc_object(s, place(s, op(s, VC_UNION, a, b), m),
	                           VC_NO_MATERIAL), VC_OK);
	local_camera(s, m, 0, -6, 1, 0, 0, 1, 0, 0, 1);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	vc_info info;
	assert_int_equal(vc_scene_info(s, &info), VC_OK);
	assert_int_equal(info.surfaces, 6);
	assert_int_equal(info.cylinders, 2);
	assert_int_equal(info.distinct_surfaces, 4);
	double wp[3], wn[3];
	double lside[3] = { 0, -1, 0.5 }, lny[3] = { 0, 1, 0 };
	m34_point(wp, m, lside);
	m34_vector(wn, m, lny);
	int32_t side = surf_at(s, SURF_CYLINDER, wp, wn);
	double lside2[3] = { 0, -1, 1.5 };
	m34_point(wp, m, lside2);
	assert_int_equal(surf_at(s, SURF_CYLINDER, wp, wn), side);
	double lc1[3] = { 0, 0, 1 }, lnz[3] = { 0, 0, 1 };
	m34_point(wp, m, lc1);
	m34_vector(wn, m, lnz);
	int32_t mid = surf_at(s, SURF_PLANE, wp, wn);
	double lc2[3] = { 0, 0, 2 };
	m34_point(wp, m, lc2);
	int32_t top = surf_at(s, SURF_PLANE, wp, wn);

	image *im = malloc(sizeof *im);
	assert_non_null(im);
	render(s, im);
	int lateral = 0, seam = 0;
	const double g = 1e-3;
	for (int y = 0; y < RH; y++)
		for (int x = 0; x < RW; x++) {
			double o[3], d[3], t[2];
			local_ray(s, inv, x, y, o, d);
			int32_t id = im->id[y * RW + x];
			assert_true(id != mid);
			/* the first root on the local cylinder x^2 + y^2 = 1 */
			double A = d[0] * d[0] + d[1] * d[1], B = 2 * (o[0] * d[0] + o[1] * d[1]);
			double C = o[0] * o[0] + o[1] * o[1] - 1, disc = B * B - 4 * A * C;
			if (disc <= 0)
				continue;
			t[0] = (-B - sqrt(disc)) / (2 * A);
			double px = o[0] + t[0] * d[0], pz = o[2] + t[0] * d[2];
			if (pz > g && pz < 2 - g && fabs(px) < 0.95) {
				lateral++;
				if (fabs(pz - 1) < 0.1)
					seam++;
				if (id != side)
					fail_msg("pixel (%d, %d): id %d, want the side %d", x, y,
					         id, side);
			}
		}
	assert_true(lateral > 500 && seam > 30);

	/* from above at an angle, and from inside the lower one looking up */
	local_camera(s, m, 3, -3, 5, 0, 0, 1, 0, 0, 1);
	render(s, im);
	int tops = 0;
	for (int i = 0; i < RW * RH; i++) {
		assert_true(im->id[i] != mid);
		tops += im->id[i] == top;
	}
	assert_true(tops > 100);
	local_camera(s, m, 0, 0, 0.5, 0, 0, 2, 0, 1, 0);
	render(s, im);
	int through = 0;
	for (int y = 0; y < RH; y++)
		for (int x = 0; x < RW; x++) {
			double o[3], d[3];
			local_ray(s, inv, x, y, o, d);
			int32_t id = im->id[y * RW + x];
			if (id == mid)
				fail_msg("inside: the internal cap shows at (%d, %d)", x, y);
			double t = (2 - o[2]) / d[2];
			double px = o[0] + t * d[0], py = o[1] + t * d[1];
			if (px * px + py * py < 0.9) {
				through++;
				if (id != top)
					fail_msg("inside: pixel (%d, %d) id %d, want the top %d", x,
					         y, id, top);
			}
		}
	assert_true(through > 1000);
	free(im);
	vc_scene_destroy(s);
}

/* Two boxes of two colours stacked along z, each the intersection of six
 * half-spaces, so that their side planes merge into surfaces shared by
 * both while each half-space alone holds all along them: every side pixel
 * takes the colour of the box it lies on, under 000 and the default
 * (whose block fills leave such faces to each pixel), the same bytes. */
static void test_coincident_colours(void **state)
{
	(void)state;
	static const char text[] =
	    "background 0.2 0.2 0.2\n"
	    "camera { eye 6 -9 1  target 0 0 0  up 0 0 1  fov 40 }\n"
	    "light { position 4 -10 6 }\n"
	    "object intersection {\n"
	    "  plane { normal 1 0 0  offset 1 }  plane { normal -1 0 0  offset 1 }\n"
	    "  plane { normal 0 1 0  offset 1 }  plane { normal 0 -1 0  offset 1 }\n"
	    "  plane { normal 0 0 1  offset -0.2 }  plane { normal 0 0 -1  offset 2 }\n"
	    "} { color 1 0 0 }\n"
	    "object intersection {\n"
	    "  plane { normal 1 0 0  offset 1 }  plane { normal -1 0 0  offset 1 }\n"
	    "  plane { normal 0 1 0  offset 1 }  plane { normal 0 -1 0  offset 1 }\n"
	    "  plane { normal 0 0 1  offset 2 }  plane { normal 0 0 -1  offset -0.2 }\n"
	    "} { color 0 0 1 }\n";
	image *im[2];
	vc_scene *scene[2];
	for (int k = 0; k < 2; k++) {
		vc_scene *s = scene[k] = vc_scene_new();
		assert_int_equal(vc_scene_parse(s, text, sizeof text - 1, "stack"),
		                 VC_OK);
		assert_int_equal(vc_set_image(s, RW, RH), VC_OK);
		im[k] = malloc(sizeof *im[k]);
		assert_non_null(im[k]);
		render_code(s, im[k], k == 0 ? "000" : NULL);
	}
	assert_memory_equal(im[0]->rgba, im[1]->rgba, sizeof im[0]->rgba);
	/* every lit pixel: above the gap blue, below it red, by world z
	 * from the ray's depth */
	long above = 0, below = 0;
	for (int y = 0; y < RH; y++)
		for (int x = 0; x < RW; x++) {
			int i = y * RW + x;
			if (im[0]->id[i] < 0)
				continue;
			double o[3], d[3];
			assert_int_equal(vc_pixel_ray(scene[0], x, y, o, d), VC_OK);
			double z = o[2] + im[0]->depth[i] * d[2];
			const float *c = &im[0]->rgba[4 * i];
			if (z > 0.3) {
				assert_true(c[2] > c[0]);
				above++;
			} else if (z < -0.3) {
				assert_true(c[0] > c[2]);
				below++;
			}
		}
	assert_true(above > 300 && below > 300);
	for (int k = 0; k < 2; k++) {
		vc_scene_destroy(scene[k]);
		free(im[k]);
	}
}

/* A face merged from a solid of no material (the default grey) and one
 * painted: a hemisphere cut by the plane z = 0, through the half-space
 * z <= 0 alone (one plane, so that it holds all along the face), coming
 * first, on a red floor z <= 0.  Every floor pixel away from the
 * hemisphere is red, under 000 and the default alike: the grey's
 * material (VC_NO_MATERIAL, -1) is a material of its own to csg_owner,
 * not "every material". */
static void test_coincident_unpainted(void **state)
{
	(void)state;
	static const char text[] =
	    "background 0 0 0\n"
	    "camera { eye 0 -6 4  target 0 0 0  up 0 0 1  fov 40 }\n"
	    "light { position 5 -5 10 }\n"
	    "object difference { sphere { center 0 0 0  radius 1 }\n"
	    "                    plane { normal 0 0 1  offset 0 } }\n"
	    "object plane { normal 0 0 1  offset 0 } { color 1 0 0 }\n";
	for (int k = 0; k < 2; k++) {
		vc_scene *s = vc_scene_new();
		assert_int_equal(vc_scene_parse(s, text, sizeof text - 1, "floor"),
		                 VC_OK);
		assert_int_equal(vc_set_image(s, RW, RH), VC_OK);
		image *im = malloc(sizeof *im);
		assert_non_null(im);
		render_code(s, im, k == 0 ? "000" : NULL);
		long floor = 0;
		for (int y = 0; y < RH; y++)
			for (int x = 0; x < RW; x++) {
				int i = y * RW + x;
				if (im->id[i] < 0)
					continue;
				double o[3], d[3];
				assert_int_equal(vc_pixel_ray(s, x, y, o, d), VC_OK);
				double p[3] = { o[0] + im->depth[i] * d[0],
				                o[1] + im->depth[i] * d[1],
				                o[2] + im->depth[i] * d[2] };
				if (fabs(p[2]) > 1e-6 || p[0] * p[0] + p[1] * p[1] < 1.5)
					continue;
				const float *c = &im->rgba[4 * i];
				if (!(c[0] > 0.05f && c[1] == 0 && c[2] == 0))
					fail_msg("schedule %s: floor pixel (%d, %d) at (%g, %g) "
					         "is %g %g %g, not red", k ? "default" : "000",
					         x, y, p[0], p[1], c[0], c[1], c[2]);
				floor++;
			}
		assert_true(floor > 500);
		free(im);
		vc_scene_destroy(s);
	}
}

/* ---- csg_first_hit ----------------------------------------------------------- */

static bool first_hit(fixture *fx, double ox, double oy, double oz, double dx,
                      double dy, double dz, csg_hit *hit)
{
	double o[3] = { ox, oy, oz }, d[3] = { dx, dy, dz };
	v3_normalize(d);
	return csg_first_hit(fx->s, &fx->w, o, d, 0, INFINITY, hit);
}

static void hit_normal(fixture *fx, double ox, double oy, double oz,
                       const double d[3], const csg_hit *hit, double n[3])
{
	double o[3] = { ox, oy, oz }, p[3], dn[3];
	v3_copy(dn, d);
	v3_normalize(dn);
	v3_madd(p, o, hit->t, dn);
	csg_normal(fx->s, hit, p, n);
}

static void test_first_hit_hollow(void **state)
{
	(void)state;
	/* a hollow ball: radius 2 minus radius 1 */
	fixture fx = { vc_scene_new(), { 0 } };
	compile(&fx, op(fx.s, VC_DIFFERENCE, sphere(fx.s, 0, 0, 0, 2),
	                sphere(fx.s, 0, 0, 0, 1)));
	double px[3] = { 1, 0, 0 }, px2[3] = { 2, 0, 0 }, n1[3] = { 1, 0, 0 };
	int32_t inner = surf_at(fx.s, SURF_SPHERE, px, n1);
	int32_t outer = surf_at(fx.s, SURF_SPHERE, px2, n1);
	csg_hit h;
	double dx[3] = { 1, 0, 0 }, n[3];
	/* from outside: the outer shell, whatever lies behind */
	assert_true(first_hit(&fx, -5, 0, 0, 1, 0, 0, &h));
	assert_near(h.t, 3, 1e-14);
	assert_int_equal(h.surf, outer);
	assert_int_equal(h.side, 1);
	hit_normal(&fx, -5, 0, 0, dx, &h, n);
	assert_near(n[0], -1, 1e-15);
	/* above the hollow: the outer shell at x = -sqrt(4 - 2.25) */
	assert_true(first_hit(&fx, -5, 0, 1.5, 1, 0, 0, &h));
	assert_near(h.t, 5 - sqrt(1.75), 1e-14);
	assert_int_equal(h.surf, outer);
	/* from the cavity: the inner wall, the solid beyond it (side 2), and
	 * the normal points back into the cavity */
	assert_true(first_hit(&fx, 0, 0, 0, 1, 0, 0, &h));
	assert_near(h.t, 1, 1e-15);
	assert_int_equal(h.surf, inner);
	assert_int_equal(h.side, 2);
	hit_normal(&fx, 0, 0, 0, dx, &h, n);
	assert_near(n[0], -1, 1e-15);
	/* from inside the shell: the outer surface from inside */
	assert_true(first_hit(&fx, 1.5, 0, 0, 1, 0, 0, &h));
	assert_near(h.t, 0.5, 1e-15);
	assert_int_equal(h.surf, outer);
	assert_int_equal(h.side, 1);
	/* tmax before the hit: none */
	double o[3] = { -5, 0, 0 };
	assert_false(csg_first_hit(fx.s, &fx.w, o, dx, 0, 2.9, &h));
	/* tmin past the first hit: the inner wall at x = -1 */
	assert_true(csg_first_hit(fx.s, &fx.w, o, dx, 3.1, INFINITY, &h));
	assert_near(h.t, 4, 1e-14);
	assert_int_equal(h.surf, inner);
	/* a miss */
	assert_false(first_hit(&fx, -5, 3, 0, 1, 0, 0, &h));
	release(&fx);
}

static void test_first_hit_holes(void **state)
{
	(void)state;
	/* a block with a blind hole of radius 0.5 drilled along x to x = 2 */
	fixture fx = { vc_scene_new(), { 0 } };
	compile(&fx, op(fx.s, VC_DIFFERENCE, box(fx.s, 0, -2, -2, 4, 2, 2),
	                cylinder(fx.s, -1, 0, 0, 2, 0, 0, 0.5)));
	double pb[3] = { 2, 0, 0 }, n1[3] = { 1, 0, 0 }, pf[3] = { 0, 1, 0 };
	double pw[3] = { 1, 0.5, 0 }, ny[3] = { 0, 1, 0 };
	int32_t bottom = surf_at(fx.s, SURF_PLANE, pb, n1);
	int32_t front = surf_at(fx.s, SURF_PLANE, pf, n1);
	int32_t wall = surf_at(fx.s, SURF_CYLINDER, pw, ny);
	csg_hit h;
	double dx[3] = { 1, 0, 0 }, n[3];
	/* down the hole: the far wall (the hole's bottom), facing the ray */
	assert_true(first_hit(&fx, -5, 0, 0, 1, 0, 0, &h));
	assert_near(h.t, 7, 1e-14);
	assert_int_equal(h.surf, bottom);
	assert_int_equal(h.side, 2);
	hit_normal(&fx, -5, 0, 0, dx, &h, n);
	assert_near(n[0], -1, 1e-15);
	assert_true(first_hit(&fx, -5, 0.3, 0.2, 1, 0, 0, &h));
	assert_near(h.t, 7, 1e-14);
	/* beside the hole: the front face */
	assert_true(first_hit(&fx, -5, 1, 0, 1, 0, 0, &h));
	assert_near(h.t, 5, 1e-14);
	assert_int_equal(h.surf, front);
	assert_int_equal(h.side, 1);
	/* obliquely into the hole: its wall, at (1, 0.5, 0) */
	assert_true(first_hit(&fx, -1, 0, 0, 1, 0.25, 0, &h));
	assert_near(h.t, sqrt(4 + 0.25), 1e-14);
	assert_int_equal(h.surf, wall);
	assert_int_equal(h.side, 2);
	release(&fx);

	/* a through hole: down its axis nothing is hit */
	fx.s = vc_scene_new();
	compile(&fx, op(fx.s, VC_DIFFERENCE, box(fx.s, 0, -2, -2, 4, 2, 2),
	                cylinder(fx.s, -1, 0, 0, 5, 0, 0, 0.5)));
	assert_false(first_hit(&fx, -5, 0, 0, 1, 0, 0, &h));
	assert_false(first_hit(&fx, -5, 0.2, -0.3, 1, 0, 0, &h));
	/* nearly along it, y drifting 0.05 per unit: at x = 4, y = 0.45 */
	assert_false(first_hit(&fx, 0, 0.25, 0, 1, 0.05, 0, &h));
	release(&fx);
}

static void test_first_hit_inside(void **state)
{
	(void)state;
	fixture fx = { vc_scene_new(), { 0 } };
	compile(&fx, box(fx.s, -1, -1, -1, 1, 1, 1));
	double px[3] = { 1, 0, 0 }, n1[3] = { 1, 0, 0 };
	int32_t x1 = surf_at(fx.s, SURF_PLANE, px, n1);
	csg_hit h;
	double dx[3] = { 1, 0, 0 }, n[3];
	/* the exit surface, with the outward normal */
	assert_true(first_hit(&fx, 0, 0, 0, 1, 0, 0, &h));
	assert_near(h.t, 1, 1e-15);
	assert_int_equal(h.surf, x1);
	assert_int_equal(h.side, 1);
	hit_normal(&fx, 0, 0, 0, dx, &h, n);
	assert_near(n[0], 1, 1e-15);
	/* toward a corner: the exit is at the nearest plane, t = 1 / 0.8 */
	assert_true(first_hit(&fx, 0, 0, 0, 0.6, 0.8, 0, &h));
	assert_near(h.t, 1.25, 1e-14);
	release(&fx);

	/* a union of overlapping balls, from inside the first: the crossing
	 * into the second is not boundary, the exit of the second is */
	fx.s = vc_scene_new();
	compile(&fx, op(fx.s, VC_UNION, sphere(fx.s, 0, 0, 0, 1),
	                sphere(fx.s, 1, 0, 0, 1)));
	assert_true(first_hit(&fx, 0, 0, 0, 1, 0, 0, &h));
	assert_near(h.t, 2, 1e-15);
	assert_true(first_hit(&fx, -5, 0, 0, 1, 0, 0, &h));
	assert_near(h.t, 4, 1e-15);
	/* random directions from inside a ball of radius 2: t = 2 */
	release(&fx);
	fx.s = vc_scene_new();
	compile(&fx, sphere(fx.s, 0, 0, 0, 2));
	uint64_t rng = 3;
	for (int i = 0; i < 1000; i++) {
		double d[3], o[3] = { 0, 0, 0 };
		tu_unit(&rng, d);
		assert_true(csg_first_hit(fx.s, &fx.w, o, d, 0, INFINITY, &h));
		assert_near(h.t, 2, 1e-14);
		assert_int_equal(h.side, 1);
	}
	release(&fx);
}

/* ---- csg_blocked --------------------------------------------------------------- */

/* Points on the lit side of convex solids are never in their own shadow:
 * the root at the point itself is left out, not offset. */
static void test_blocked_no_acne(void **state)
{
	(void)state;
	uint64_t rng = 99991;
	for (int kind = 0; kind < 3; kind++) {
		fixture fx = { vc_scene_new(), { 0 } };
		double m[12];
		tu_affine(&rng, m, 0.3, 3, 2, NULL);
		vc_solid a = kind == 0 ? sphere(fx.s, 0, 0, 0, 1)
		           : kind == 1 ? box(fx.s, -1, -0.5, -0.7, 0.6, 1, 0.9)
		                       : cylinder(fx.s, 0, 0, -1, 0, 0, 1, 0.7);
		compile(&fx, kind == 0 ? a : place(fx.s, a, m));
		const sphere_env *b = &fx.s->bounds;
		double light[3] = { 0, 0, 0 };
		int lit = 0;
		for (int i = 0; lit < 10000; i++) {
			if (i >= 1000000)
				fail_msg("kind %d: only %d lit points in %d rays", kind, lit, i);
			double u[3], o[3], d[3], p[3], n[3], L[3];
			if (i % 50 == 0) {
				/* a new light now and then */
				tu_unit(&rng, u);
				v3_madd(light, b->c, b->r * tu_uniform(&rng, 1.5, 20), u);
			}
			double aim[3];
			tu_unit(&rng, u);
			v3_madd(o, b->c, 3 * b->r, u);
			tu_unit(&rng, d);
			v3_madd(aim, b->c, 0.5 * b->r * tu_rand(&rng), d);
			v3_sub(d, aim, o);
			v3_normalize(d);
			csg_hit h;
			if (!csg_first_hit(fx.s, &fx.w, o, d, 0, INFINITY, &h))
				continue;
			v3_madd(p, o, h.t, d);
			csg_normal(fx.s, &h, p, n);
			v3_sub(L, light, p);
			double dist = v3_normalize(L);
			if (!(v3_dot(n, L) > 1e-9))
				continue;
			lit++;
			if (csg_blocked(fx.s, &fx.w, p, L, dist, h.surf))
				fail_msg("kind %d: a lit point is shadowed (n.L = %g)", kind,
				         v3_dot(n, L));
		}
		release(&fx);
	}
}

static void test_blocked_occluder(void **state)
{
	(void)state;
	fixture fx = { vc_scene_new(), { 0 } };
	compile(&fx, op(fx.s, VC_UNION, sphere(fx.s, 0, 0, 0, 1),
	                sphere(fx.s, 3, 0, 0, 1)));
	double p[3] = { 1, 0, 0 }, n1[3] = { 1, 0, 0 }, L[3] = { 1, 0, 0 };
	int32_t a = surf_at(fx.s, SURF_SPHERE, p, n1);
	/* the light at x = 10: the second ball is in the way */
	assert_true(csg_blocked(fx.s, &fx.w, p, L, 9, a));
	/* the light at x = 1.5, before the second ball */
	assert_false(csg_blocked(fx.s, &fx.w, p, L, 0.5, a));
	/* off-axis: the second ball subtends 30 degrees either side, so a
	 * slope of 0.7 passes it (at 2 sin(atan 0.7) = 1.15 from its centre)
	 * and 0.45 does not (0.82) */
	double L2[3] = { 1, 0.7, 0 };
	v3_normalize(L2);
	assert_false(csg_blocked(fx.s, &fx.w, p, L2, 20, a));
	double L3[3] = { 1, 0.45, 0 };
	v3_normalize(L3);
	assert_true(csg_blocked(fx.s, &fx.w, p, L3, 20, a));
	/* up from the top of the first ball: nothing */
	double top[3] = { 0, 0, 1 }, up[3] = { 0, 0, 1 }, nz[3] = { 0, 0, 1 };
	assert_int_equal(surf_at(fx.s, SURF_SPHERE, top, nz), a);
	assert_false(csg_blocked(fx.s, &fx.w, top, up, 100, a));
	/* from the far side of the first ball toward +x: through its own
	 * body (its second root) */
	double back[3] = { -1, 0, 0 };
	assert_true(csg_blocked(fx.s, &fx.w, back, L, 5, a));
	release(&fx);

	/* the inside of a hollow ball is in the shell's shadow */
	fx.s = vc_scene_new();
	compile(&fx, op(fx.s, VC_DIFFERENCE, sphere(fx.s, 0, 0, 0, 2),
	                sphere(fx.s, 0, 0, 0, 1)));
	double pi[3] = { -1, 0, 0 };
	int32_t inner = surf_at(fx.s, SURF_SPHERE, pi, n1);
	assert_true(csg_blocked(fx.s, &fx.w, pi, L, 20, inner));
	/* ... but not toward a light inside the cavity */
	assert_false(csg_blocked(fx.s, &fx.w, pi, L, 1, inner));
	release(&fx);
}

/* The first hits of rays from the eye, through a scratch that keeps the
 * eye's terms of each surface (span_set_eye), equal a plain scratch's
 * bit for bit: a difference of a sphere, a cylinder, a cone and a box on
 * a floor, from one eye, then from a second (the terms of the first
 * must not serve it), then from points that are not the eye. */
static void test_eye_terms(void **state)
{
	(void)state;
	static const char text[] =
	    "object difference { union { sphere { center 0 0 0  radius 1 }\n"
	    "  cone { from 0 0 0.5  to 0 0 2  radius 0.8 0.2 } }\n"
	    "  cylinder { from 0 0 -2  to 0 0 2  radius 0.4 }\n"
	    "  box { min 0.3 -2 -0.2  max 2 2 0.2 } }\n"
	    "object plane { normal 0 0 1  offset -1 }\n";
	vc_scene *s = vc_scene_new();
	assert_int_equal(vc_scene_parse(s, text, sizeof text - 1, "eye"), VC_OK);
	csg_scratch kept, plain;
	assert_int_equal(csg_scratch_init(s, &kept), VC_OK);
	assert_int_equal(csg_scratch_init(s, &plain), VC_OK);
	assert_true(kept.span.cap > 0);
	const double eyes[3][3] = { { 4, -6, 3 }, { -3, 5, 2.5 }, { 0, 0, 6 } };
	uint64_t rng = 77;
	long hits = 0;
	for (int e = 0; e < 3; e++) {
		if (e < 2)
			span_set_eye(s, &kept.span, eyes[e]);
		for (int k = 0; k < 3000; k++) {
			double d[3], c[3];
			tu_unit(&rng, c);
			v3_scale(c, c, 0.9 * tu_rand(&rng));
			v3_sub(d, c, eyes[e]);
			v3_normalize(d);
			csg_hit a, b;
			bool ha = csg_first_hit_primary(s, &kept, eyes[e], d, s->tol,
			                                INFINITY, false, &a);
			bool hb = csg_first_hit_primary(s, &plain, eyes[e], d, s->tol,
			                                INFINITY, false, &b);
			assert_int_equal(ha, hb);
			if (ha && (memcmp(&a.t, &b.t, sizeof a.t) != 0 ||
			           a.surf != b.surf || a.side != b.side))
				fail_msg("eye %d: t %.17g surface %d side %d, a plain scratch "
				         "%.17g %d %d", e, a.t, (int)a.surf, a.side, b.t,
				         (int)b.surf, b.side);
			hits += ha;
		}
	}
	assert_true(hits > 4000);
	csg_scratch_free(s, &kept);
	csg_scratch_free(s, &plain);
	vc_scene_destroy(s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_classify_sphere),
		cmocka_unit_test(test_classify_box),
		cmocka_unit_test(test_classify_difference),
		cmocka_unit_test(test_classify_random),
		cmocka_unit_test(test_span_matches_inclusion),
		cmocka_unit_test(test_span_blocked_matches_inclusion),
		cmocka_unit_test(test_coincident_difference),
		cmocka_unit_test(test_coincident_union),
		cmocka_unit_test(test_coincident_cylinders),
		cmocka_unit_test(test_coincident_colours),
		cmocka_unit_test(test_coincident_unpainted),
		cmocka_unit_test(test_eye_terms),
		cmocka_unit_test(test_first_hit_hollow),
		cmocka_unit_test(test_first_hit_holes),
		cmocka_unit_test(test_first_hit_inside),
		cmocka_unit_test(test_blocked_no_acne),
		cmocka_unit_test(test_blocked_occluder),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
