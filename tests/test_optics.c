/* test_optics.c - the optical model against closed forms: Fresnel at
 * normal incidence, the lateral offset through a slab, total internal
 * reflection, a mirror sphere's image of a point light, the decay of a
 * mirror chain; the exact default with secondary rays; the doubling's
 * rule for reflective pixels; what a scene without such materials pays. */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#include "camera.h"
#include "csg.h"
#include "optics.h"
#include "quadric.h"
#include "secondary.h"
#include "vec.h"

static vc_scene *parse(const char *text)
{
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	vc_status st = vc_scene_parse(s, text, strlen(text), "t");
	if (st != VC_OK)
		fail_msg("%s", vc_scene_error(s)->message);
	return s;
}

/* A ray's colour as the renderer makes a pixel's: its exact first hit,
 * shaded, plus what its secondary rays bring. */
typedef struct tracer {
	vc_scene *s;
	csg_scratch w;
	shade_ctx c;
} tracer;

static void tracer_init(tracer *t, const char *text)
{
	t->s = parse(text);
	assert_int_equal(csg_scratch_init(t->s, &t->w), VC_OK);
	shade_setup(t->s, t->s->shadows, &t->c);
}

static void tracer_free(tracer *t)
{
	csg_scratch_free(t->s, &t->w);
	vc_scene_destroy(t->s);
}

static void trace(tracer *t, const double o[3], const double d[3], float rgb[3])
{
	csg_hit h;
	double dn[3];
	v3_copy(dn, d);
	v3_normalize(dn);
	if (!csg_first_hit(t->s, &t->w, o, dn, t->s->tol, INFINITY, &h)) {
		for (int i = 0; i < 3; i++)
			rgb[i] = t->s->background[i];
		return;
	}
	double p[3], n[3];
	v3_madd(p, o, h.t, dn);
	csg_normal(t->s, &h, p, n);
	int32_t owner = csg_owner(t->s, &t->w, &h, p);
	shade_owned(t->s, &t->w, &t->c, &h, owner, 0, p, n, dn, rgb);
	sec_add(t->s, &t->w, &t->c, &h, owner, p, n, dn, rgb);
}

/* ---- Fresnel at normal incidence: ((n - 1) / (n + 1))^2 ---------------- */

static void fresnel_normal_incidence(void **state)
{
	(void)state;
	static const double ior[] = { 1.0, 1.33, 1.5, 2.42, 4.0 };
	for (size_t k = 0; k < sizeof ior / sizeof ior[0]; k++) {
		double n = ior[k], want = (n - 1) * (n - 1) / ((n + 1) * (n + 1));
		assert_near(opt_fresnel(1, 1, n), want, 1e-15);
		assert_near(opt_fresnel(1, n, 1), want, 1e-15);  /* from inside */
	}
	/* and through the renderer: a Fresnel mirror of ior 1.5 seen head on
	 * under a white sky shows 4 % of it */
	tracer t;
	tracer_init(&t, "background 1 1 1\n"
	                "material g { color 0 0 0 ambient 0 diffuse 0 "
	                "reflection 1 1 1 ior 1.5 fresnel }\n"
	                "object plane { normal 0 0 1 offset 0 } { material g }\n");
	float rgb[3];
	trace(&t, (const double[3]){ 0.3, -0.2, 5 }, (const double[3]){ 0, 0, -1 }, rgb);
	for (int i = 0; i < 3; i++)
		assert_near(rgb[i], 0.04, 1e-7);
	assert_int_equal(t.c.secondary[SEC_REFLECT], 1);
	tracer_free(&t);
}

/* ---- a slab's lateral offset ------------------------------------------- */

/* A glass slab 0 <= z <= h of index n over a floor at z = -1 whose half
 * x < 0 is red and x >= 0 green; a ray at angle th from the vertical
 * entering the slab's top at x0 lands on the floor at
 *   x0 + h tan(tt) + tan(th),   sin(tt) = sin(th) / n,
 * its path displaced sideways by h sin(th - tt) / cos(tt) from the
 * straight line.  The colour changes where that lands on x = 0. */
static void slab_lateral_offset(void **state)
{
	(void)state;
	const double h = 0.7, n = 1.5;
	tracer t;
	tracer_init(&t, "ambient 1\n"
	                "material glass { color 0 0 0 ambient 0 diffuse 0 "
	                "transmission 1 1 1 ior 1.5 }\n"
	                "material red { color 1 0 0 diffuse 0 }\n"
	                "material green { color 0 1 0 diffuse 0 }\n"
	                "object box { min -50 -50 0 max 50 50 0.7 } { material glass }\n"
	                "object box { min -50 -50 -3 max 0 50 -1 } { material red }\n"
	                "object box { min 0 -50 -3 max 50 50 -1 } { material green }\n");
	static const double deg[] = { 10, 30, 45, 60 };
	for (size_t k = 0; k < sizeof deg / sizeof deg[0]; k++) {
		double th = deg[k] * acos(-1) / 180, tt = asin(sin(th) / n);
		double d[3] = { sin(th), 0, -cos(th) };
		double lo = -3, hi = 1;  /* red at lo, green at hi */
		for (int it = 0; it < 60; it++) {
			double x0 = (lo + hi) / 2, o[3] = { x0 - 2 * sin(th), 0.1, h + 2 * cos(th) };
			float rgb[3];
			trace(&t, o, d, rgb);
			assert_true(rgb[0] > 0.5 || rgb[1] > 0.5);
			if (rgb[0] > 0.5)
				lo = x0;
			else
				hi = x0;
		}
		double want = -(h * tan(tt) + tan(th));
		assert_near(lo, want, 1e-9);
		/* the same as the offset formula: the landing point moves by
		 * offset / cos(th) against the unbent line */
		double offset = h * sin(th - tt) / cos(tt);
		assert_near(-(h + 1) * tan(th) - lo, -offset / cos(th), 1e-9);
	}
	/* entering and leaving: two refractions a ray */
	assert_true(t.c.secondary[SEC_REFRACT] > 0);
	assert_int_equal(t.c.secondary[SEC_INTERNAL], 0);
	tracer_free(&t);
}

/* ---- total internal reflection ----------------------------------------- */

/* Through a glass cube's top at 45 degrees, a ray meets the side at
 * 90 - tt = 61.9 degrees, beyond the critical angle asin(1 / 1.5) = 41.8:
 * it is reflected whole, leaves by the bottom and sees the green floor,
 * never the red wall beyond the side.  Of index 1 it goes straight
 * through the side to the wall. */
static void total_internal_reflection(void **state)
{
	(void)state;
	double crit = asin(1 / 1.5);
	assert_near(opt_fresnel(cos(crit + 1e-9), 1.5, 1), 1, 0);
	assert_true(opt_fresnel(cos(crit - 1e-6), 1.5, 1) < 1);
	double t3[3], dn[3] = { 0, 0, 1 };
	for (int k = 0; k < 2; k++) {
		double a = crit + (k ? 1e-9 : -1e-9);
		double d[3] = { sin(a), 0, -cos(a) };
		assert_true(opt_refract(t3, d, dn, 1.5, 1) == (k == 0));
	}
	for (int k = 0; k < 2; k++) {
		char text[1024];
		snprintf(text, sizeof text,
		         "ambient 1\n"
		         "material glass { color 0 0 0 ambient 0 diffuse 0 "
		         "transmission 1 1 1 ior %s }\n"
		         "material red { color 1 0 0 diffuse 0 }\n"
		         "material green { color 0 1 0 diffuse 0 }\n"
		         "object box { min -1 -1 -1 max 1 1 1 } { material glass }\n"
		         "object box { min 3 -50 -50 max 4 50 50 } { material red }\n"
		         "object box { min -50 -50 -3 max 2.9 50 -2 } { material green }\n",
		         k ? "1" : "1.5");
		tracer t;
		tracer_init(&t, text);
		double s2 = sqrt(0.5);
		float rgb[3];
		trace(&t, (const double[3]){ 0.5 - s2, 0, 1 + s2 },
		      (const double[3]){ s2, 0, -s2 }, rgb);
		if (k == 0) {
			assert_true(rgb[0] == 0 && rgb[1] == 1);
			assert_int_equal(t.c.secondary[SEC_INTERNAL], 1);
			assert_int_equal(t.c.secondary[SEC_REFRACT], 2);
		} else {
			assert_true(rgb[0] == 1 && rgb[1] == 0);
			assert_int_equal(t.c.secondary[SEC_INTERNAL], 0);
		}
		tracer_free(&t);
	}
}

/* ---- a mirror sphere's image of a point light -------------------------- */

/* The closed form, pixel by pixel: the pixel's ray meets the unit sphere
 * at the origin where it does, is mirrored about the normal there, and
 * shows the bright ball (radius r at L) when the mirrored ray meets it.
 * The render must agree on every pixel but those whose mirrored ray
 * passes within a hair of the ball's rim; the Blinn-Phong highlight of
 * the same light peaks on the pixel whose normal is nearest the half
 * vector. */
static bool ray_sphere(const double o[3], const double d[3], const double c[3],
                       double r, double *t)
{
	double oc[3];
	v3_sub(oc, o, c);
	double b = v3_dot(oc, d), q = v3_dot(oc, oc) - r * r, disc = b * b - q;
	if (disc < 0)
		return false;
	*t = -b - sqrt(disc);
	return *t > 0;
}

static void mirror_sphere_image(void **state)
{
	(void)state;
	enum { W = 151 };
	const double L[3] = { 3, -4, 2 }, r = 0.5, zero[3] = { 0, 0, 0 };
	vc_scene *s = parse("image 151 151\n"
	                    "camera { eye 0 -5 0 target 0 0 0 fov 25 }\n"
	                    "light { position 3 -4 2 }\n"
	                    "ambient 1\n"
	                    "background 0 0 0\n"
	                    "material m { color 0 0 0 ambient 0 diffuse 0 "
	                    "reflection 1 1 1 specular 1 1 1 shininess 20000 }\n"
	                    "material lamp { color 1 1 1 diffuse 0 }\n"
	                    "object sphere { center 0 0 0 radius 1 } { material m }\n"
	                    "object sphere { center 3 -4 2 radius 0.5 } { material lamp }\n");
	vc_framebuffer fb;
	tu_fb_new(&fb, W, W);
	assert_int_equal(vc_render(s, NULL, &fb, NULL), VC_OK);
	int inside = 0, best = -1;
	double best_cos = -2, best_px = -1;
	for (int y = 0; y < W; y++)
		for (int x = 0; x < W; x++) {
			double o[3], d[3], t, p[3], n[3], m[3], tb;
			assert_int_equal(vc_pixel_ray(s, x, y, o, d), VC_OK);
			float v = fb.rgba[4 * (y * W + x)];
			if (!ray_sphere(o, d, zero, 1, &t))
				continue;
			v3_madd(p, o, t, d);
			v3_copy(n, p);
			v3_normalize(n);
			v3_madd(m, d, -2 * v3_dot(d, n), n);
			/* the mirrored ray's distance from the ball's centre */
			double oc[3], perp[3];
			v3_sub(oc, L, p);
			double tc = v3_dot(oc, m);
			v3_madd(perp, oc, -tc, m);
			double miss = v3_len(perp) - r;
			bool lit = ray_sphere(p, m, L, r, &tb);
			if (fabs(miss) > 1e-3 * r) {
				if (lit != (v >= 0.99f))
					fail_msg("pixel %d %d: %g, closed form says %d", x, y,
					         (double)v, lit);
				inside += lit;
			}
			double l[3], hv[3];
			v3_sub(l, L, p);
			v3_normalize(l);
			v3_sub(hv, l, d);
			v3_normalize(hv);
			if (v3_dot(n, hv) > best_cos) {
				best_cos = v3_dot(n, hv);
				best = y * W + x;
				best_px = v;
			}
		}
	/* the ball's image covers some pixels; the highlight is on one of
	 * them, and it is the brightest of the picture */
	assert_true(inside >= 30);
	for (int i = 0; i < W * W; i++)
		assert_true(fb.rgba[4 * i] <= fb.rgba[4 * best]);
	assert_true(best_px > 1.5);
	tu_fb_free(&fb);
	vc_scene_destroy(s);
}

/* ---- from inside a difference ------------------------------------------- */

/* A hollow glass ball (a ball minus a smaller one) before a green wall: a
 * ray along a diameter meets its four surfaces head on, so it goes
 * straight, refracted four times (in, out into the hollow, in, out), and
 * shows the wall with the absorption of the two walls' 2 x 0.3 of glass;
 * a ray off the axis, bent, still comes out (the wall, never black). */
static void through_a_difference(void **state)
{
	(void)state;
	tracer t;
	tracer_init(&t, "ambient 1\n"
	                "material glass { color 0 0 0 ambient 0 diffuse 0 "
	                "transmission 1 1 1 ior 1.5 absorption 0.5 0.5 0.5 }\n"
	                "material green { color 0 1 0 diffuse 0 }\n"
	                "object difference { sphere { center 0 0 0 radius 1 }\n"
	                "  sphere { center 0 0 0 radius 0.7 } } { material glass }\n"
	                "object box { min -50 5 -50 max 50 6 50 } { material green }\n");
	float rgb[3];
	trace(&t, (const double[3]){ 0, -5, 0 }, (const double[3]){ 0, 1, 0 }, rgb);
	assert_int_equal(t.c.secondary[SEC_REFRACT], 4);
	assert_int_equal(t.c.secondary[SEC_INTERNAL], 0);
	assert_near(rgb[1], exp(-0.5 * 0.6), 1e-6);
	assert_true(rgb[0] == 0 && rgb[2] == 0);
	for (int k = 1; k <= 8; k++) {
		double off = 0.1 * k;
		trace(&t, (const double[3]){ off, -5, 0.03 * k }, (const double[3]){ 0, 1, 0 },
		      rgb);
		assert_true(rgb[1] > 0.2 && rgb[0] == 0);
	}
	tracer_free(&t);
}

/* ---- shadows through glass ---------------------------------------------- */

/* A light straight above a white floor, a glass slab 1 thick between: the
 * shadow ray crosses the slab at normal incidence twice, so the floor
 * gets kt^2 (1 - F0)^2 exp(-sigma) of the light, F0 = 0.04 for ior 1.5
 * (in green, which the glass does not absorb, kt^2 (1 - F0)^2); beside
 * the slab, all of it. */
static void shadow_through_glass(void **state)
{
	(void)state;
	tracer t;
	tracer_init(&t, "ambient 0\nshadows\n"
	                "light { position 0 0 10 }\n"
	                "material white { color 1 1 1 ambient 0 diffuse 1 }\n"
	                "material glass { color 0 0 0 ambient 0 diffuse 0 "
	                "transmission 0.9 0.8 0.7 absorption 0.1 0 0.3 ior 1.5 fresnel }\n"
	                "object plane { normal 0 0 1 offset 0 } { material white }\n"
	                "object box { min -5 -5 1 max 5 5 2 } { material glass }\n");
	static const double kt[3] = { 0.9, 0.8, 0.7 }, sigma[3] = { 0.1, 0, 0.3 };
	float rgb[3];
	/* from under the slab to the floor at the origin */
	trace(&t, (const double[3]){ -3, 0, 0.5 }, (const double[3]){ 3, 0, -0.5 }, rgb);
	for (int i = 0; i < 3; i++)
		assert_near(rgb[i], kt[i] * kt[i] * 0.96 * 0.96 * exp(-sigma[i]), 1e-6);
	assert_int_equal(t.c.shadow_rays, 1);
	assert_int_equal(t.c.shadow_transmissions, 1);
	assert_int_equal(t.c.secondary[SEC_REFLECT] + t.c.secondary[SEC_REFRACT], 0);
	/* far beside the slab the light is whole */
	trace(&t, (const double[3]){ 20, 0, 0.5 }, (const double[3]){ -3, 0, -0.5 }, rgb);
	double ndl = 10 / sqrt(17 * 17 + 100.0);
	for (int i = 0; i < 3; i++)
		assert_near(rgb[i], ndl, 1e-6);
	tracer_free(&t);
}

/* What a shadow ray from p along L to dist brings through the glass
 * below (kt, sigma, index 1.5, Fresnel), crossing by crossing as
 * vecino(5) puts it: each first hit from the last crossing takes
 * kt (1 - F), and each stretch inside exp(-sigma len). */
static const double glass_kt[3] = { 0.9, 0.8, 0.7 };
static const double glass_sigma[3] = { 0.1, 0, 0.3 };

static bool reference_transmittance(const vc_scene *s, csg_scratch *w,
                                    const double p[3], const double L[3],
                                    double dist, int32_t from, float cutoff,
                                    double att[3])
{
	double q[3];
	v3_copy(q, p);
	for (int i = 0; i < 3; i++)
		att[i] = 1;
	for (int k = 0; k < 64; k++) {
		csg_hit h;
		uint64_t tests = 0;
		if (!csg_first_hit_from(s, w, q, L, dist, from, &tests, &h))
			return true;
		for (int i = 0; i < 3; i++)
			q[i] += h.t * L[i];
		double n[3];
		csg_normal(s, &h, q, n);
		if (!(opt_material(s, csg_owner(s, w, &h, q))->optics & MAT_TRANSMIT))
			return false;
		double c = fabs(v3_dot(L, n));
		double keep = 1 - opt_fresnel(c < 1 ? c : 1, 1, 1.5), big = 0;
		bool leaving = v3_dot(L, n) > 0;  /* the stretch gone was inside */
		for (int i = 0; i < 3; i++) {
			att[i] *= glass_kt[i] * keep;
			if (leaving)
				att[i] *= exp(-glass_sigma[i] * h.t);
			big = att[i] > big ? att[i] : big;
		}
		if (big == 0 || !(big >= cutoff))
			return false;
		from = h.surf;
		dist -= h.t;
	}
	fail_msg("a shadow ray crossed 64 boundaries");
	return false;
}

/* A floor, a hollow glass bottle, a glass ball, an opaque pole and
 * block. */
static const char glass_scene[] =
	"camera { eye 6.5 -9.5 7.5  target 0 0.6 2.3  fov 36 }\n"
	"material glass { color 0 0 0 ambient 0 diffuse 0 "
	"transmission 0.9 0.8 0.7 absorption 0.1 0 0.3 ior 1.5 fresnel }\n"
	"object box { min -6 -5 -0.3  max 6 7 0 }\n"
	"object difference {\n"
	"  union { cylinder { from 0 0 0  to 0 0 3  radius 1 }\n"
	"          cone { from 0 0 3  to 0 0 3.8  radius 1 0.38 } }\n"
	"  union { cylinder { from 0 0 0.15  to 0 0 3  radius 0.9 }\n"
	"          cone { from 0 0 3  to 0 0 3.72  radius 0.9 0.28 } }\n"
	"} { material glass }\n"
	"object sphere { center -2 1.5 1  radius 0.8 } { material glass }\n"
	"object cylinder { from 1.6 1.2 0  to 1.6 1.2 4.2  radius 0.09 }\n"
	"object box { min 1.5 -2.5 0  max 2.5 -1.5 2.5 }\n";

/* The glass scene with a thread's scratch, its pruning and the culling
 * of its shadow and secondary segments. */
typedef struct glass_fix {
	vc_scene *s;
	csg_scratch w;
	cam_basis cam;
	prune_ctx pc;
	cull cl;
} glass_fix;

static void fixture_open(glass_fix *f, const char *text)
{
	f->s = parse(text);
	assert_int_equal(csg_scratch_init(f->s, &f->w), VC_OK);
	cam_setup(f->s, 64, 48, &f->cam);
	assert_int_equal(prune_setup(f->s, &f->cam, &f->pc), VC_OK);
	assert_int_equal(cull_build(f->s, &f->pc, &f->cl), VC_OK);
}

static void glass_open(glass_fix *f)
{
	fixture_open(f, glass_scene);
}

static void glass_close(glass_fix *f)
{
	cull_free(f->s, &f->cl);
	prune_free(f->s, &f->pc);
	csg_scratch_free(f->s, &f->w);
	vc_scene_destroy(f->s);
}

/* The first hit h at p of a ray along d (unit) from a random point
 * around the objects towards them; false for a miss. */
static bool random_hit(glass_fix *f, uint64_t *seed, double d[3], csg_hit *h,
                       double p[3])
{
	double o[3] = { tu_uniform(seed, -8, 8), tu_uniform(seed, -8, 8),
	                tu_uniform(seed, 0.5, 8) };
	double aim[3] = { tu_uniform(seed, -2.5, 2.5), tu_uniform(seed, -2, 2.5),
	                  tu_uniform(seed, -0.2, 4) };
	v3_sub(d, aim, o);
	v3_normalize(d);
	if (!csg_first_hit(f->s, &f->w, o, d, 0, INFINITY, h))
		return false;
	v3_madd(p, o, h->t, d);
	return true;
}

/* Shadow rays from random points of a hollow glass bottle, a glass ball,
 * an opaque pole and block and a floor towards random lights: what
 * opt_transmittance finds, on the scene's tree and on the pruned ones
 * (cull.h, which in a scene with glass tests every bounded leaf, the
 * ball too), is the light the crossings let through one by one, and it
 * is blocked where they are; a secondary ray from the same point finds
 * the same first hit on both trees. */
static void transmittance_by_crossings(void **state)
{
	(void)state;
	glass_fix f;
	glass_open(&f);
	vc_scene *s = f.s;
	csg_scratch *w = &f.w;
	cull *cl = &f.cl;
	int leaves = 0;
	for (int32_t i = 0; i < s->nnodes; i++)
		leaves += s->nodes[i].op == N_LEAF;
	assert_int_equal(cl->n, leaves);
	for (int32_t i = 0; i < s->nprims; i++)
		assert_true(cl->bit[i] >= 0);
	uint64_t seed = 0x7a55ULL;
	int through = 0, blocked = 0, clear = 0, pruned = 0, hits = 0;
	for (int k = 0; k < 6000; k++) {
		double d[3], p[3], lp[3], L[3];
		csg_hit h;
		if (!random_hit(&f, &seed, d, &h, p))
			continue;
		/* a light above, anywhere around the objects */
		v3_set(lp, tu_uniform(&seed, -9, 9), tu_uniform(&seed, -9, 9),
		       tu_uniform(&seed, 0.5, 12));
		v3_sub(L, lp, p);
		double dist = v3_normalize(L);
		double want[3];
		bool lit = reference_transmittance(s, w, p, L, dist, h.surf, 1e-4f,
		                                   want);
		/* the first hit of a ray along L, bit for bit, with fewer tests */
		uint64_t tests[2] = { 0, 0 };
		csg_hit on[2] = { { 0, 0, 0 }, { 0, 0, 0 } };
		bool met = csg_first_hit_from(s, w, p, L, INFINITY, h.surf, &tests[0],
		                              &on[0]);
		assert_true(met == cull_first_hit_from(s, cl, w, p, L, INFINITY,
		                                       h.surf, &tests[1], &on[1]));
		assert_true(!met || (on[0].surf == on[1].surf &&
		                     on[0].side == on[1].side &&
		                     memcmp(&on[0].t, &on[1].t, sizeof on[0].t) == 0));
		assert_true(tests[1] <= tests[0]);
		pruned += tests[1] < tests[0];
		hits += met;
		for (int tree = 0; tree < 2; tree++) {
			float att[3];
			bool crossed;
			bool got = opt_transmittance(s, w, tree ? cl : NULL, p, L, dist,
			                             h.surf, 1e-4f, att, &crossed);
			assert_int_equal(got, lit);
			for (int i = 0; i < 3; i++)
				assert_near(att[i], lit ? want[i] : 0, 1e-6 * (1 + want[i]));
			if (tree == 0) {
				through += got && crossed;
				blocked += !got;
				clear += got && !crossed;
			}
		}
	}
	assert_true(through > 500 && blocked > 300 && clear > 500);
	assert_true(hits > 500 && pruned > 1000);
	glass_close(&f);
}

/* The objects of glass_scene under three lights (one coloured, one
 * low) with a highlight on the glass, then on an opaque black mirror,
 * then under nine lights, and with a transmission above 1. */
#define SHINY_OBJECTS \
	"object box { min -6 -5 -0.3  max 6 7 0 }\n" \
	"object difference {\n" \
	"  union { cylinder { from 0 0 0  to 0 0 3  radius 1 }\n" \
	"          cone { from 0 0 3  to 0 0 3.8  radius 1 0.38 } }\n" \
	"  union { cylinder { from 0 0 0.15  to 0 0 3  radius 0.9 }\n" \
	"          cone { from 0 0 3  to 0 0 3.72  radius 0.9 0.28 } }\n" \
	"} { material shiny }\n" \
	"object sphere { center -2 1.5 1  radius 0.8 } { material shiny }\n" \
	"object cylinder { from 1.6 1.2 0  to 1.6 1.2 4.2  radius 0.09 }\n" \
	"object box { min 1.5 -2.5 0  max 2.5 -1.5 2.5 } { material tinted }\n"
#define SHINY_LIGHTS \
	"light { position -5 -9 10 }\n" \
	"light { position 9 -6 4  color 0.3 0.35 0.4 }\n" \
	"light { position 2 8 1.5  color 0.5 0.5 0.5 }\n"
#define TINTED "material tinted { color 0.5 0.2 0.1 diffuse 0 ambient 0.3 " \
	"specular 0.5 0.5 0.5 shininess 8 }\n"
static const char *const shiny_scenes[] = {
	"shadows\n" SHINY_LIGHTS TINTED
	"material shiny { color 0 0 0 ambient 0 diffuse 0 specular 1 0.9 0.8 "
	"shininess 30 transmission 0.9 0.8 0.7 absorption 0.1 0 0.3 ior 1.5 "
	"fresnel }\n" SHINY_OBJECTS,
	"shadows\n" SHINY_LIGHTS TINTED
	"material shiny { color 0.2 0.2 0.2 ambient 0.1 diffuse 0 "
	"specular 1 1 1 shininess 30 reflection 0.8 0.8 0.8 }\n" SHINY_OBJECTS,
	"shadows\n" SHINY_LIGHTS SHINY_LIGHTS SHINY_LIGHTS TINTED
	"material shiny { color 0 0 0 ambient 0 diffuse 0 specular 1 1 1 "
	"shininess 30 transmission 0.9 0.9 0.9 ior 1.5 }\n" SHINY_OBJECTS,
	"shadows\n" SHINY_LIGHTS TINTED
	"material shiny { color 0 0 0 ambient 0 diffuse 0 specular 1 1 1 "
	"shininess 30 transmission 1.5 1 1 ior 1.5 }\n" SHINY_OBJECTS,
};

/* Shiny scene sc with shadows on, its segments culled; bounded but the
 * last, whose transmission is above 1. */
static void shiny_open(glass_fix *f, shade_ctx *c, size_t sc)
{
	fixture_open(f, shiny_scenes[sc]);
	shade_setup(f->s, true, c);
	c->culling = &f->cl;
	assert_true(c->bounded == (sc != 3));
}

/* shade_unasked against shade_owned with nothing known: the same floats
 * at every hit of random rays, with no more shadow rays, fewer on glass
 * whose highlight only some lights reach.  Above a transmission of 1 a
 * light may bring more than it does unblocked, and every ray is cast. */
static void unasked_as_owned(void **state)
{
	(void)state;
	for (size_t sc = 0; sc < sizeof shiny_scenes / sizeof *shiny_scenes; sc++) {
		glass_fix f;
		shade_ctx c;
		shiny_open(&f, &c, sc);
		uint64_t seed = 0x5a17ULL + sc;
		int saved = 0, cast = 0, colours = 0;
		for (int k = 0; k < 4000; k++) {
			double d[3], p[3], n[3];
			csg_hit h;
			if (!random_hit(&f, &seed, d, &h, p))
				continue;
			csg_normal(f.s, &h, p, n);
			int32_t owner = csg_owner(f.s, &f.w, &h, p);
			float want[3], got[3];
			uint64_t r0 = c.shadow_rays;
			shade_owned(f.s, &f.w, &c, &h, owner, 0, p, n, d, want);
			uint64_t r1 = c.shadow_rays;
			shade_unasked(f.s, &f.w, &c, &h, owner, p, n, d, got);
			uint64_t r2 = c.shadow_rays;
			assert_memory_equal(want, got, sizeof got);
			assert_true(r2 - r1 <= r1 - r0);
			if (sc == 3)
				assert_true(r2 - r1 == r1 - r0);
			saved += r2 - r1 < r1 - r0;
			cast += r2 > r1 && opt_material(f.s, owner)->diffuse == 0;
			colours += want[0] > 0;
		}
		if (sc != 3)
			assert_true(saved > 100 && cast > 100 && colours > 1000);
		glass_close(&f);
	}
}

/* A hit's shadow rays cast only where they can change what comes out
 * with its secondary rays' light (sec_radiance's, at every depth): at
 * every hit of random rays the same
 * floats and the same key as with every shadow ray cast (the scene taken
 * as not bounded, which settles every hit at once), with no more shadow
 * rays, fewer at many hits. */
static void deferred_as_cast(void **state)
{
	(void)state;
	for (size_t sc = 0; sc < sizeof shiny_scenes / sizeof *shiny_scenes; sc++) {
		glass_fix f;
		shade_ctx c;
		shiny_open(&f, &c, sc);
		bool bounded = c.bounded;
		assert_true(c.optics && c.max_depth > 1);
		uint64_t seed = 0xdefe7ULL + sc;
		int saved = 0, secondary = 0;
		for (int k = 0; k < 3000; k++) {
			double d[3], p[3], n[3];
			csg_hit h;
			if (!random_hit(&f, &seed, d, &h, p))
				continue;
			csg_normal(f.s, &h, p, n);
			int32_t owner = csg_owner(f.s, &f.w, &h, p);
			float want[3], nested[3];
			c.bounded = false;
			uint64_t r0 = c.shadow_rays, s0 = c.secondary[SEC_REFLECT] +
			              c.secondary[SEC_REFRACT];
			shade_owned(f.s, &f.w, &c, &h, owner, 0, p, n, d, want);
			uint64_t key = sec_add(f.s, &f.w, &c, &h, owner, p, n, d, want);
			uint64_t r1 = c.shadow_rays;
			secondary += c.secondary[SEC_REFLECT] + c.secondary[SEC_REFRACT] >
			             s0;
			c.bounded = bounded;
			shade_owned(f.s, &f.w, &c, &h, owner, 0, p, n, d, nested);
			assert_int_equal(sec_add(f.s, &f.w, &c, &h, owner, p, n, d, nested),
			                 key);
			uint64_t r2 = c.shadow_rays;
			assert_memory_equal(want, nested, sizeof nested);
			assert_true(r2 - r1 <= r1 - r0);
			if (!bounded)
				assert_true(r2 - r1 == r1 - r0);
			saved += r2 - r1 < r1 - r0;
		}
		assert_true(secondary > 500);
		if (bounded)
			assert_true(saved > 20);
		glass_close(&f);
	}
}

/* A box's slab test, one slab after another as written in the book:
 * entry and exit clipped to [0, tmax], the box missed when the entry
 * comes after the exit.  A bound through p along a zero component of d
 * gives a NaN, which neither comparison takes. */
static bool slab_missed(const double lo[3], const double hi[3],
                        const double p[3], const double d[3], double tmax)
{
	double t0 = 0, t1 = tmax;
	for (int i = 0; i < 3; i++) {
		double inv = 1 / d[i];
		double near = inv < 0 ? hi[i] : lo[i], far = inv < 0 ? lo[i] : hi[i];
		double ta = (near - p[i]) * inv, tz = (far - p[i]) * inv;
		if (ta > t0)
			t0 = ta;
		if (tz < t1)
			t1 = tz;
	}
	return !(t0 <= t1);
}

/* cull_boxes_missed, every box in one vectorised loop, against each box's
 * slab test on its own, on segments from random points, points on the
 * boxes' faces and edges, along random and axis-parallel directions (zero
 * and negative zero components), to random ends and to infinity: the
 * same bits, each box both met and missed; in a plain scene (three
 * boxes, the loop six wide), the glass scene (eight) and the glass scene
 * with two balls more (ten) and four (twelve). */
static void boxes_missed_box_by_box(void **state)
{
	(void)state;
	static const char two[] =
		"object sphere { center 4 4 1  radius 0.5 }\n"
		"object sphere { center -4 4 1  radius 0.5 }\n";
	static const char other[] =
		"object sphere { center 4 -3 2  radius 0.4 }\n"
		"object sphere { center -4 -3 2  radius 0.4 }\n";
	/* the glass scene and two balls more, or four */
	char more[2][sizeof glass_scene + sizeof two + sizeof other];
	snprintf(more[0], sizeof more[0], "%s%s", glass_scene, two);
	snprintf(more[1], sizeof more[1], "%s%s%s", glass_scene, two, other);
	const char *scenes[4] = {
		"object box { min -6 -5 -0.3  max 6 7 0 }\n"
		"object cylinder { from 1.6 1.2 0  to 1.6 1.2 4.2  radius 0.09 }\n"
		"object cylinder { from -1 1 0  to -1 1.2 3  radius 0.05 }\n",
		glass_scene, more[0], more[1]
	};
	/* the loop's widths: 6, 8, 10, 12 */
	static const int boxes[4] = { 3, 8, 10, 12 };
	for (int sc = 0; sc < 4; sc++) {
		vc_scene *s = parse(scenes[sc]);
		cam_basis cam;
		prune_ctx pc;
		cull cl;
		cam_setup(s, 64, 48, &cam);
		assert_int_equal(prune_setup(s, &cam, &pc), VC_OK);
		assert_int_equal(cull_build(s, &pc, &cl), VC_OK);
		assert_int_equal(cl.n, boxes[sc]);
		int met[CULL_MAX] = { 0 }, missed[CULL_MAX] = { 0 };
		uint64_t seed = 0xb0c5ULL + (uint64_t)sc;
		for (int r = 0; r < 40000; r++) {
			double p[3], d[3];
			int k = (int)tu_uniform(&seed, 0, cl.n - 1e-9);
			for (int i = 0; i < 3; i++) {
				p[i] = tu_uniform(&seed, -8, 8);
				d[i] = tu_uniform(&seed, -1, 1);
			}
			/* on a face, an edge or a corner of box k */
			for (int i = 0; i < 3 && r % 3 == 1; i++)
				if (tu_uniform(&seed, 0, 1) < 0.5)
					p[i] = cl.box[k][tu_uniform(&seed, 0, 1) < 0.5][i];
			/* parallel to an axis or a face */
			for (int i = 0; i < 3 && r % 4 == 2; i++)
				if (tu_uniform(&seed, 0, 1) < 0.4)
					d[i] = tu_uniform(&seed, 0, 1) < 0.5 ? 0.0 : -0.0;
			if (d[0] == 0 && d[1] == 0 && d[2] == 0)
				d[2] = 1;
			v3_normalize(d);
			double tmax = r % 5 == 0 ? INFINITY : tu_uniform(&seed, 0, 12);
			unsigned want = 0;
			for (int b = 0; b < cl.n; b++)
				want |= (unsigned)slab_missed(cl.box[b][0], cl.box[b][1], p, d,
			                                        tmax) << b;
			assert_int_equal(cull_boxes_missed(&cl, p, d, tmax), want);
			for (int b = 0; b < cl.n; b++) {
				missed[b] += want >> b & 1;
				met[b] += !(want >> b & 1);
			}
		}
		for (int b = 0; b < cl.n; b++)
			assert_true(met[b] > 100 && missed[b] > 100);
		cull_free(s, &cl);
		prune_free(s, &pc);
		vc_scene_destroy(s);
	}
}

/* The tested leaves that a segment from p on surface from leaves for
 * good at p, found as cull.c first did, through the surface's owners and
 * each owner's references: a half-space of from that ends, by quad_span's
 * roots, within the tolerance. */
static unsigned left_by_owners(const vc_scene *s, const cull *c,
                               const double p[3], const double d[3],
                               int32_t from, unsigned miss)
{
	double t[2];
	int shape;
	quad_span(&s->surf[from], p, d, t, &shape);
	for (int32_t i = s->owner_first[from]; i < s->owner_first[from + 1]; i++) {
		int32_t pi = s->owners[i];
		const prim *pr = &s->prims[pi];
		for (int32_t k = 0; c->bit[pi] >= 0 && k < pr->count; k++) {
			const surfref *r = &s->refs[pr->first + k];
			if (r->surf != from)
				continue;
			bool ends = r->sign > 0
			            ? shape == QS_NONE ||
			              (shape == QS_BELOW && t[0] <= s->tol) ||
			              (shape == QS_BETWEEN && t[1] <= s->tol)
			            : shape == QS_ALL ||
			              (shape == QS_ABOVE && t[0] <= s->tol) ||
			              (shape == QS_OUTSIDE && t[1] <= s->tol);
			if (ends)
				miss |= 1u << c->bit[pi];
		}
	}
	return miss;
}

/* Segments from random surface points of the glass scene, into and out
 * of their surfaces: cull_tree's tree is the one of the leaves whose
 * boxes they miss and of those they leave for good at their start, as
 * found through the owners; many leave one. */
static void leaves_left_by_owners(void **state)
{
	(void)state;
	glass_fix f;
	glass_open(&f);
	vc_scene *s = f.s;
	csg_scratch *w = &f.w;
	cull *cl = &f.cl;
	uint64_t seed = 0x1ea7ULL;
	int left = 0, kept = 0;
	for (int r = 0; r < 20000; r++) {
		double o[3], d[3], p[3], e[3];
		for (int i = 0; i < 3; i++) {
			o[i] = tu_uniform(&seed, -8, 8);
			e[i] = tu_uniform(&seed, -1, 1);
		}
		o[2] = fabs(o[2]) + 0.5;
		v3_set(d, tu_uniform(&seed, -2, 2) - o[0], tu_uniform(&seed, -2, 2) - o[1],
		       tu_uniform(&seed, -0.5, 4) - o[2]);
		v3_normalize(d);
		csg_hit h;
		if (!csg_first_hit(s, w, o, d, 0, INFINITY, &h))
			continue;
		v3_madd(p, o, h.t, d);
		v3_normalize(e);
		double tmax = r % 2 ? INFINITY : tu_uniform(&seed, 0, 10);
		unsigned boxes = cull_boxes_missed(cl, p, e, tmax);
		unsigned want = left_by_owners(s, cl, p, e, h.surf, boxes);
		int32_t root;
		const node *t = cull_tree(s, cl, p, e, tmax, h.surf, &root);
		assert_ptr_equal(t, cl->nodes + cl->first[want]);
		assert_int_equal(root, cl->root[want]);
		left += want != boxes;
		kept += want == boxes;
	}
	assert_true(left > 1000 && kept > 1000);
	glass_close(&f);
}

/* ---- a mirror chain ------------------------------------------------------ */

/* Between two mirrors of weight k, 1 apart, a ray climbing tan(a) = 10 / n
 * across meets them n times before the lit wall at x = 10: it brings k^n
 * of the wall's light, with max_depth n; none with n - 1, nor with a
 * cut-off above k^n. */
static void mirror_chain_decay(void **state)
{
	(void)state;
	const double k = 0.8;
	for (int n = 1; n <= 9; n++)
		for (int c = 0; c < 3; c++) {
			char text[1024];
			snprintf(text, sizeof text,
			         "ambient 1\n"
			         "material m { color 0 0 0 ambient 0 diffuse 0 "
			         "reflection 0.8 0.8 0.8 }\n"
			         "material wall { color 1 1 1 diffuse 0 }\n"
			         "object box { min -5 -5 -1 max 10 5 0 } { material m }\n"
			         "object box { min -5 -5 1 max 10 5 2 } { material m }\n"
			         "object box { min 10 -5 -1 max 11 5 2 } { material wall }\n");
			tracer t;
			tracer_init(&t, text);
			assert_int_equal(vc_set_trace(t.s, c == 1 ? n - 1 : n,
			                              c == 2 ? pow(k, n) * 1.01 : 0), VC_OK);
			shade_setup(t.s, false, &t.c);
			double tn = 10.0 / n, dir[3] = { tn, 0, -1 };
			float rgb[3];
			/* the mirrors are met at x = (j + 1/2) tn, j < n */
			trace(&t, (const double[3]){ 0, 0, 0.5 }, dir, rgb);
			double want = c == 0 ? pow(k, n) : 0;
			for (int i = 0; i < 3; i++)
				assert_near(rgb[i], want, 1e-6 * want + 1e-12);
			uint64_t cast = t.c.secondary[SEC_REFLECT];
			assert_int_equal(cast, c == 0 ? (uint64_t)n : (uint64_t)n - 1);
			tracer_free(&t);
		}
}

/* ---- the doubling with secondary rays --------------------------------- */

static const char pole_scene[] =
	"image 128 96\n"
	"camera { eye 0 -6 2.2  target 0 0 0.3  fov 40 }\n"
	"light { position 4 -5 8 }\n"
	"background 0.6 0.7 0.9\n"
	"material mirror { color 0.05 0.05 0.05 reflection 0.9 0.9 0.9 }\n"
	"material pole { color 0.9 0.1 0.1 }\n"
	"object box { min -5 -5 -1 max 5 5 0 } { material mirror }\n"
	"object cylinder { from 0.3 1.5 0 to 0.3 1.5 3 radius 0.12 } "
	"{ material pole }\n";

static void render_code(vc_scene *s, const char *code, vc_framebuffer *fb,
                        vc_stats *st)
{
	vc_render_options opt;
	vc_render_options_default(&opt);
	assert_int_equal(vc_schedule_parse(code, &opt.schedule), VC_OK);
	assert_int_equal(vc_render(s, &opt, fb, st), VC_OK);
}

/* A mirror floor reflects a pole 5 pixels wide.  Interpolating doublings
 * (2 levels of adaptive, or of the paper's interpolation) see the mirror
 * as one surface everywhere; the rule that neighbours must agree on what
 * their first secondary rays hit makes them trace where the reflection
 * begins and ends.  What is left is interpolation's own error on the
 * pole's shading, inside the reflection as on the pole seen directly:
 * no mirror pixel beside the reflection's edge is more than 0.05 off,
 * and no more of the reflection than of the pole.  (Without the rule,
 * 0002 has 150 of the reflection's 166 pixels off, up to 0.39.) */
static bool reddish(const float *px)
{
	return px[0] > 2 * px[1];
}

static void mirror_reflects_pole(void **state)
{
	(void)state;
	enum { W = 128, H = 96 };
	vc_scene *s = parse(pole_scene);
	vc_framebuffer ex, fb;
	tu_fb_new(&ex, W, H);
	tu_fb_new(&fb, W, H);
	vc_stats st;
	render_code(s, "000", &ex, &st);
	int32_t floor_id = ex.id[(H - 1) * W + 2], pole_id = -1;
	for (int x = 0; x < W; x++)
		if (ex.id[20 * W + x] >= 0 && ex.id[20 * W + x] != ex.id[20 * W])
			pole_id = ex.id[20 * W + x];
	assert_true(pole_id >= 0);
	static const char *const codes[] = { "0002", "002" };
	for (int k = 0; k < 2; k++) {
		render_code(s, codes[k], &fb, &st);
		int refl = 0, refl_off = 0, edge_off = 0, pole_off = 0;
		for (int y = 1; y < H - 1; y++)
			for (int x = 1; x < W - 1; x++) {
				int i = y * W + x;
				float e = 0;
				for (int c = 0; c < 3; c++)
					e = fmaxf(e, fabsf(fb.rgba[4 * i + c] - ex.rgba[4 * i + c]));
				if (ex.id[i] == pole_id)
					pole_off += e > 0.05f;
				if (ex.id[i] != floor_id)
					continue;
				bool r = reddish(&ex.rgba[4 * i]), edge = false;
				for (int dy = -1; dy <= 1; dy++)
					for (int dx = -1; dx <= 1; dx++)
						edge |= reddish(&ex.rgba[4 * (i + dy * W + dx)]) != r;
				refl += r;
				refl_off += r && e > 0.05f;
				edge_off += edge && e > 0.05f;
			}
		assert_true(refl > 100);
		if (edge_off != 0 || refl_off > pole_off)
			fail_msg("%s: %d pixels off at the reflection's edges, %d of its "
			         "%d inside, %d on the pole", codes[k], edge_off, refl_off,
			         refl, pole_off);
		/* the pure interpolation traced where the rule said so */
		if (k == 1)
			assert_true(st.optics_traced > 0);
	}
	tu_fb_free(&ex);
	tu_fb_free(&fb);
	vc_scene_destroy(s);
}

/* The exact default stays exact with secondary rays: every buffer of
 * auto equals 000's, at one and two threads; so does the streamed
 * render's counters. */
static void exact_default_with_glass(void **state)
{
	(void)state;
	vc_scene *s = parse("image 96 72\n"
	                    "camera { eye 0 -8 3  target 0 0 0.8  fov 40 }\n"
	                    "light { position 5 -6 9 }\n"
	                    "shadows\n"
	                    "material mirror { color 0.1 0.1 0.1 reflection 0.8 0.8 0.8 }\n"
	                    "material glass { color 0 0 0 ambient 0 diffuse 0 "
	                    "specular 1 1 1 shininess 200 reflection 1 1 1 "
	                    "transmission 1 1 1 ior 1.5 absorption 0.3 0.05 0.3 fresnel }\n"
	                    "material red { color 0.8 0.1 0.1 specular 0.4 0.4 0.4 }\n"
	                    "object box { min -4 -4 -0.5 max 4 4 0 } { material mirror }\n"
	                    "object difference { sphere { center 0 0 1 radius 1 } "
	                    "sphere { center 0 0 1 radius 0.8 } } { material glass }\n"
	                    "object cylinder { from 1.8 1 0 to 1.8 1 2.5 radius 0.08 } "
	                    "{ material red }\n");
	vc_framebuffer ex, fb;
	tu_fb_new(&ex, 96, 72);
	tu_fb_new(&fb, 96, 72);
	vc_stats a, b;
	render_code(s, "000", &ex, &a);
	for (int threads = 1; threads <= 2; threads++) {
		vc_render_options opt;
		vc_render_options_default(&opt);
		opt.threads = threads;
		assert_int_equal(vc_render(s, &opt, &fb, &b), VC_OK);
		assert_int_equal(tu_fb_differ(&ex, &fb), 0);
		/* the certificates settled hits there, blocks among them */
		uint64_t cert = 0, blocks = 0;
		for (int l = 0; l <= b.levels; l++) {
			cert += b.level[l].certified;
			blocks += b.level[l].block_certified;
		}
		assert_true(cert > 1000 && blocks > 0);
		/* the same secondary rays, however the hits were settled */
		assert_int_equal(a.secondary_rays, b.secondary_rays);
		assert_int_equal(a.refraction_rays, b.refraction_rays);
		assert_true(b.internal_reflection_rays > 0 && b.shadow_transmissions > 0);
		assert_int_equal(b.secondary_rays, b.reflection_rays + b.refraction_rays +
		                 b.internal_reflection_rays);
		assert_int_equal(b.aov_buffers, 3);
	}
	tu_fb_free(&ex);
	tu_fb_free(&fb);
	vc_scene_destroy(s);
}

/* A scene of none of these materials pays nothing: no secondary ray, no
 * secondary surface test; with shadows off no shadow ray; no AOV buffer
 * written when none was given; a highlight alone casts no secondary ray. */
static void pay_only_for_use(void **state)
{
	(void)state;
	static const char *const scenes[] = {
		"image 64 48\nobject sphere { center 0 0 0 radius 1 }\n",
		"image 64 48\nmaterial m { specular 1 1 1 }\n"
		"object sphere { center 0 0 0 radius 1 } { material m }\n",
		/* a mirror that max_depth 0 turns off */
		"image 64 48\nmax_depth 0\nmaterial m { reflection 1 1 1 }\n"
		"object sphere { center 0 0 0 radius 1 } { material m }\n",
	};
	for (int k = 0; k < 3; k++) {
		vc_scene *s = parse(scenes[k]);
		float rgba[64 * 48 * 4];
		vc_framebuffer fb = { 64, 48, rgba, NULL, NULL, NULL };
		vc_stats st;
		assert_int_equal(vc_render(s, NULL, &fb, &st), VC_OK);
		assert_int_equal(st.secondary_rays, 0);
		assert_int_equal(st.secondary_surface_tests, 0);
		assert_int_equal(st.shadow_rays, 0);
		assert_int_equal(st.shadow_transmissions, 0);
		assert_int_equal(st.aov_buffers, 0);
		assert_true(st.rays > 0);
		vc_scene_destroy(s);
	}
	/* and a mirror does cast them */
	vc_scene *s = parse("image 64 48\nmaterial m { reflection 1 1 1 }\n"
	                    "object sphere { center 0 0 0 radius 1 } { material m }\n");
	float rgba[64 * 48 * 4];
	vc_framebuffer fb = { 64, 48, rgba, NULL, NULL, NULL };
	vc_stats st;
	assert_int_equal(vc_render(s, NULL, &fb, &st), VC_OK);
	assert_true(st.reflection_rays > 0);
	assert_int_equal(st.refraction_rays, 0);
	vc_scene_destroy(s);
}

/* The builder refuses what the language refuses. */
static void optics_refused(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	vc_material m;
	assert_int_equal(vc_material_new(s, (const double[3]){ 1, 1, 1 }, 1, 1, &m), VC_OK);
	vc_optics o;
	vc_optics_default(&o);
	assert_int_equal(vc_material_optics(s, m, &o), VC_OK);
	assert_int_equal(vc_material_optics(s, m + 1, &o), VC_ERR_MISUSE);
	o.ior = 0;
	assert_int_equal(vc_material_optics(s, m, &o), VC_ERR_RANGE);
	vc_optics_default(&o);
	o.reflection[1] = -0.5;
	assert_int_equal(vc_material_optics(s, m, &o), VC_ERR_RANGE);
	vc_optics_default(&o);
	o.absorption[2] = NAN;
	assert_int_equal(vc_material_optics(s, m, &o), VC_ERR_RANGE);
	vc_optics_default(&o);
	o.shininess = 0;
	assert_int_equal(vc_material_optics(s, m, &o), VC_ERR_RANGE);
	assert_int_equal(vc_set_trace(s, -1, 0.1), VC_ERR_RANGE);
	assert_int_equal(vc_set_trace(s, VC_MAX_TRACE_DEPTH + 1, 0.1), VC_ERR_RANGE);
	assert_int_equal(vc_set_trace(s, 3, -1), VC_ERR_RANGE);
	assert_int_equal(vc_set_trace(s, 3, INFINITY), VC_ERR_RANGE);
	assert_int_equal(vc_set_trace(s, VC_MAX_TRACE_DEPTH, 0), VC_OK);
	vc_scene_destroy(s);
	static const struct { const char *text, *msg; } bad[] = {
		{ "material m { ior -1 }\nobject sphere { radius 1 }\n",
		  "t:1:1: material: ior must be > 0 and at most 1e6" },
		{ "material m { fresnel fresnel }\nobject sphere { radius 1 }\n",
		  "t:1:22: duplicate 'fresnel'" },
		{ "max_depth 2.5\nobject sphere { radius 1 }\n",
		  "t:1:1: max_depth must be an integer from 0 to 64" },
		{ "cutoff 1\ncutoff 2\nobject sphere { radius 1 }\n",
		  "t:2:1: duplicate 'cutoff' (first given at line 1)" },
	};
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		vc_scene *t = vc_scene_new();
		assert_int_not_equal(vc_scene_parse(t, bad[i].text, strlen(bad[i].text), "t"),
		                     VC_OK);
		const vc_error *e = vc_scene_error(t);
		char got[256];
		snprintf(got, sizeof got, "%s:%d:%d: %s", e->file, e->line, e->col,
		         e->message);
		assert_string_equal(got, bad[i].msg);
		vc_scene_destroy(t);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(fresnel_normal_incidence),
		cmocka_unit_test(slab_lateral_offset),
		cmocka_unit_test(total_internal_reflection),
		cmocka_unit_test(mirror_sphere_image),
		cmocka_unit_test(mirror_chain_decay),
		cmocka_unit_test(shadow_through_glass),
		cmocka_unit_test(transmittance_by_crossings),
		cmocka_unit_test(unasked_as_owned),
		cmocka_unit_test(deferred_as_cast),
		cmocka_unit_test(boxes_missed_box_by_box),
		cmocka_unit_test(leaves_left_by_owners),
		cmocka_unit_test(through_a_difference),
		cmocka_unit_test(mirror_reflects_pole),
		cmocka_unit_test(exact_default_with_glass),
		cmocka_unit_test(pay_only_for_use),
		cmocka_unit_test(optics_refused),
	};
	return cmocka_run_group_tests_name("optics", tests, NULL, NULL);
}
