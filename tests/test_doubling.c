/*
 * test_doubling.c - successive doubling against the exact renderer:
 * the lattice, the three algorithms, schedules, tiles and threads.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#include "camera.h"
#include "csg.h"
#include "internal.h"
#include "shade.h"
#include "vec.h"

typedef struct image {
	vc_framebuffer fb;
	vc_stats st;
} image;

static vc_scene *scene(const char *text)
{
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	vc_status st = vc_scene_parse(s, text, strlen(text), "test");
	if (st)
		fail_msg("parse: %s at %d:%d", vc_scene_error(s)->message,
		         vc_scene_error(s)->line, vc_scene_error(s)->col);
	return s;
}

static void alloc_image(image *im, int w, int h)
{
	memset(im, 0, sizeof *im);
	tu_fb_new(&im->fb, w, h);
	/* NaN and -7 mark pixels nobody wrote */
	size_t n = (size_t)w * (size_t)h;
	for (size_t i = 0; i < 4 * n; i++)
		im->fb.rgba[i] = NAN;
	for (size_t i = 0; i < n; i++)
		im->fb.id[i] = -7;
}

static void free_image(image *im)
{
	tu_fb_free(&im->fb);
}

static void render_opts(vc_scene *s, const char *code, int threads, int tile,
                        int sweeps, int quadratic, int w, int h, image *im)
{
	assert_int_equal(vc_set_image(s, w, h), VC_OK);
	alloc_image(im, w, h);
	vc_render_options o;
	vc_render_options_default(&o);
	o.threads = threads;
	o.tile = tile;
	o.sweeps = sweeps;
	o.quadratic = quadratic;
	if (!strcmp(code, "adaptive")) {
		memset(&o.schedule, 0, sizeof o.schedule);
		o.schedule.inclusion = VC_AUTO_LEVELS;
		o.policy = vc_policy_auto;
	} else {
		assert_int_equal(vc_schedule_parse(code, &o.schedule), VC_OK);
	}
	assert_int_equal(vc_render(s, &o, &im->fb, &im->st), VC_OK);
}

static void render(vc_scene *s, const char *code, int threads, int tile,
                   int w, int h, image *im)
{
	render_opts(s, code, threads, tile, 0, 0, w, h, im);
}

static size_t npix(const image *im)
{
	return (size_t)im->fb.width * (size_t)im->fb.height;
}

static size_t wrong_ids(const image *a, const image *b)
{
	size_t n = 0;
	for (size_t i = 0; i < npix(a); i++)
		n += a->fb.id[i] != b->fb.id[i];
	return n;
}

static bool same_bytes(const image *a, const image *b)
{
	return tu_fb_differ(&a->fb, &b->fb) == 0;
}

static uint64_t level_points(const vc_stats *st)
{
	uint64_t n = 0;
	for (int l = 0; l <= st->levels; l++)
		for (int k = 0; k < VC_ALG_COUNT; k++)
			n += st->level[l].points[k];
	return n;
}

static const char sphere_scene[] =
	"camera { eye 0 -6 1 target 0 0 0 fov 40 }\n"
	"light { position 5 -8 6 }\n"
	"object sphere { center 0 0 0 radius 1.5 } { color 0.9 0.5 0.2 }\n";

/* A convex solid with many faces: a box cut by a sphere and a cylinder. */
static const char convex_scene[] =
	"camera { eye 4 -6 3 target 0 0 0 fov 35 }\n"
	"light { position 5 -8 6 }\n"
	"object intersection {\n"
	"  box { min -1 -1 -1 max 1 1 1 }\n"
	"  sphere { radius 1.35 }\n"
	"  cylinder { from 0 0 -2 to 0 0 2 radius 1.2 }\n"
	"  rotate 10 20 30\n"
	"}\n";

/* A plate with a small hole: a geometric accident (PAPER.md section 5). */
static const char hole_scene[] =
	"camera { eye 0 0 10 target 0 0 0 up 0 1 0 fov 30 }\n"
	"light { position 2 3 10 }\n"
	"object difference {\n"
	"  box { min -2 -2 -0.2 max 2 2 0 }\n"
	"  cylinder { from 0.4 0.3 -1 to 0.4 0.3 1 radius 0.15 }\n"
	"}\n";

/* Fig. 13-14: a thin pole in front of a wall.  The points either side of
 * it see only the wall, and the wall's crossing is on the boundary for
 * the point in between too, so inclusion cannot tell that the pole is
 * nearer. */
static const char pole_scene[] =
	"camera { eye 0 -10 0 target 0 0 0 fov 30 }\n"
	"light { position 3 -10 4 }\n"
	"object box { min -3 1 -3 max 3 2 3 }\n"
	"object cylinder { from 0.23 -1 -3 to 0.23 -1 3 radius 0.04 }\n";

/* 000 is the exact renderer: compare with a plain loop over pixels built
 * from the core's pieces, bit for bit. */
static void exact_equals_plain_loop(void **state)
{
	(void)state;
	vc_scene *s = scene(convex_scene);
	image im;
	render(s, "000", 2, 0, 97, 61, &im);
	cam_basis cam;
	cam_setup(s, 97, 61, &cam);
	csg_scratch w;
	assert_int_equal(csg_scratch_init(s, &w), VC_OK);
	shade_ctx sc;
	shade_setup(s, false, &sc);
	for (int y = 0; y < 61; y++)
		for (int x = 0; x < 97; x++) {
			size_t i = (size_t)y * 97 + (size_t)x;
			double o[3], d[3];
			cam_ray(&cam, x, y, o, d);
			csg_hit hit;
			float rgb[3] = { s->background[0], s->background[1], s->background[2] };
			int32_t id = -1;
			if (csg_first_hit(s, &w, o, d, s->tol, INFINITY, &hit)) {
				double p[3], n[3];
				v3_madd(p, o, hit.t, d);
				csg_normal(s, &hit, p, n);
				shade_hit(s, &w, &sc, &hit, p, n, d, rgb);
				id = hit.surf;
				assert_true(im.fb.depth[i] == (float)hit.t);
			}
			assert_int_equal(im.fb.id[i], id);
			assert_memory_equal(&im.fb.rgba[4 * i], rgb, sizeof rgb);
		}
	csg_scratch_free(s, &w);
	assert_int_equal(im.st.retraces, 0);
	free_image(&im);
	vc_scene_destroy(s);
}

/* On a sphere and on a convex solid, vecindad-inclusion makes no wrong
 * surface, at every level count; and where the surface is right the
 * depth is bit-identical, which shows each point used its final pixel's
 * ray. */
static void inclusion_exact_on_convex(void **state)
{
	(void)state;
	const char *scenes[2] = { sphere_scene, convex_scene };
	const char *codes[4] = { "100", "300", "600", "900" };
	for (int k = 0; k < 2; k++) {
		vc_scene *s = scene(scenes[k]);
		image ex;
		render(s, "000", 2, 0, 321, 241, &ex);
		for (int c = 0; c < 4; c++) {
			image im;
			render(s, codes[c], 2, 512, 321, 241, &im);
			assert_int_equal(wrong_ids(&im, &ex), 0);
			for (size_t i = 0; i < npix(&im); i++)
				if (memcmp(&im.fb.depth[i], &ex.fb.depth[i], 4))
					fail_msg("scene %d code %s pixel %zu: depth %.9g vs %.9g",
					         k, codes[c], i, im.fb.depth[i], ex.fb.depth[i]);
			assert_true(same_bytes(&im, &ex));
			free_image(&im);
		}
		free_image(&ex);
		vc_scene_destroy(s);
	}
}

static size_t hole_pixels(const image *im, int32_t plate_top)
{
	/* pixels of the window inside the plate's silhouette that do not
	 * show its top face: the hole's wall or what is seen through it */
	size_t n = 0;
	for (int y = 32; y < 96; y++)
		for (int x = 32; x < 96; x++)
			n += im->fb.id[y * 128 + x] != plate_top;
	return n;
}

/* A hole narrower than the coarse spacing: vecindad from a coarse start
 * never sees it; vecindad-inclusion finds it in full, because its points
 * inside the hole find no neighbour surface on the boundary and are
 * re-traced (section 7). */
static void hole_found_by_inclusion(void **state)
{
	(void)state;
	vc_scene *s = scene(hole_scene);
	image ex, v, vi;
	render(s, "000", 1, 0, 128, 128, &ex);
	int32_t top = ex.fb.id[64 * 128 + 40];
	assert_true(top >= 0);
	size_t holes = hole_pixels(&ex, top);
	assert_true(holes > 20);  /* the hole covers a few dozen pixels */
	render(s, "060", 1, 128, 128, 128, &v);
	render(s, "600", 1, 128, 128, 128, &vi);
	/* vecindad has no inclusion test, so beyond the plate's edges the
	 * top plane runs on: judge it inside the plate only */
	assert_int_equal(hole_pixels(&v, top), 0);
	assert_true(wrong_ids(&v, &ex) >= holes);
	assert_int_equal(wrong_ids(&vi, &ex), 0);
	assert_true(vi.st.retraces > 0);
	free_image(&ex);
	free_image(&v);
	free_image(&vi);
	vc_scene_destroy(s);
}

/* Fig. 13-14, today's behaviour.  With the pole between coarse columns,
 * the points either side of it see only the wall, and the wall's crossing
 * passes the inclusion test: the paper's vecindad-inclusion misses the
 * pole.  vecino's guard (csg_first_hit_unknown: surfaces of solids no
 * neighbour saw, whose envelopes lie in front of the hit) finds it, so
 * 600 is exact here; vecindad (060), which has no guard, still loses it. */
static void pathological_pole(void **state)
{
	(void)state;
	vc_scene *s = scene(pole_scene);
	image ex, vi, v;
	render(s, "000", 1, 0, 129, 129, &ex);
	render(s, "600", 1, 129, 129, 129, &vi);
	render(s, "060", 1, 129, 129, 129, &v);
	int32_t wall = ex.fb.id[129 * 64 + 10];
	size_t pole = 0;
	for (size_t i = 0; i < npix(&ex); i++)
		pole += ex.fb.id[i] >= 0 && ex.fb.id[i] != wall;
	assert_true(pole > 100);
	/* no coarse point (stride 64: columns 0, 64, 128) is on the pole */
	for (int y = 0; y < 129; y += 64)
		for (int x = 0; x < 129; x += 64)
			assert_int_equal(ex.fb.id[y * 129 + x], wall);
	assert_int_equal(wrong_ids(&vi, &ex), 0);
	uint64_t occluded = 0;
	for (int l = 1; l <= vi.st.levels; l++)
		occluded += vi.st.level[l].occluded;
	assert_true(occluded > 0);
	/* vecindad: every pole pixel is wrong, and nothing else */
	assert_int_equal(wrong_ids(&v, &ex), pole);
	free_image(&ex);
	free_image(&vi);
	free_image(&v);
	vc_scene_destroy(s);
}

/* Every final pixel is computed exactly once, for any size. */
static void odd_sizes(void **state)
{
	(void)state;
	static const int sizes[][2] = { { 1, 1 }, { 2, 3 }, { 1000, 1 }, { 1, 77 },
	                                { 321, 321 }, { 65, 64 }, { 1920, 1080 } };
	static const char *codes[] = { "000", "222", "600", "006", "123", "adaptive",
	                               "auto" };
	vc_scene *s = scene(convex_scene);
	for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
		int w = sizes[k][0], h = sizes[k][1];
		image ex;
		render(s, "000", 2, 0, w, h, &ex);
		for (size_t c = 0; c < sizeof codes / sizeof codes[0]; c++) {
			image im;
			render(s, codes[c], 2, 0, w, h, &im);
			assert_int_equal(level_points(&im.st), (uint64_t)w * (uint64_t)h);
			for (size_t i = 0; i < npix(&im); i++) {
				if (isnan(im.fb.rgba[4 * i]) || im.fb.id[i] == -7)
					fail_msg("%dx%d %s: pixel %zu never written", w, h, codes[c], i);
			}
			if (!strcmp(codes[c], "600") && wrong_ids(&im, &ex) != 0) {
				for (size_t i = 0; i < npix(&im); i++)
					if (im.fb.id[i] != ex.fb.id[i])
						print_message("%dx%d pixel %zu,%zu: %d, exact %d\n", w, h,
						              i % (size_t)w, i / (size_t)w,
						              im.fb.id[i], ex.fb.id[i]);
				fail();
			}
			free_image(&im);
		}
		free_image(&ex);
	}
	vc_scene_destroy(s);
}

/* Output and counters are the same at 1, 2 and 3 threads. */
static void thread_independence(void **state)
{
	(void)state;
	vc_scene *s = scene(hole_scene);
	const char *codes[] = { "000", "222", "adaptive", "auto" };
	for (int c = 0; c < 3; c++) {
		image a, b;
		render(s, codes[c], 1, 40, 150, 110, &a);
		for (int t = 2; t <= 3; t++) {
			render(s, codes[c], t, 40, 150, 110, &b);
			assert_true(same_bytes(&a, &b));
			assert_int_equal(a.st.surface_tests, b.st.surface_tests);
			assert_int_equal(a.st.inclusion_tests, b.st.inclusion_tests);
			assert_int_equal(a.st.retraces, b.st.retraces);
			assert_memory_equal(a.st.level, b.st.level, sizeof a.st.level);
			free_image(&b);
		}
		free_image(&a);
	}
	vc_scene_destroy(s);
}

/* The level structure: each doubling computes about three times the
 * points known before it, and the coarse lattice of a tile is its
 * multiples of 2^k plus its last row and column. */
static void level_counts(void **state)
{
	(void)state;
	vc_scene *s = scene(sphere_scene);
	image im;
	/* one 321x321 tile = 6x6 points doubled six times, as in the paper */
	render(s, "222", 1, 321, 321, 321, &im);
	assert_int_equal(im.st.levels, 6);
	uint64_t known = 0;
	for (int l = 0; l <= 6; l++) {
		uint64_t pts = 0;
		for (int k = 0; k < VC_ALG_COUNT; k++)
			pts += im.st.level[l].points[k];
		uint64_t side = ((uint64_t)320 >> (6 - l)) + 1;
		assert_int_equal(known + pts, side * side);
		known += pts;
	}
	assert_int_equal(im.st.level[0].points[VC_ALG_EXACT], 36);
	assert_int_equal(im.st.level[1].points[VC_ALG_INCLUSION], 121 - 36);
	assert_int_equal(im.st.level[3].points[VC_ALG_NEIGHBOUR], 41 * 41 - 21 * 21);
	assert_int_equal(im.st.level[6].points[VC_ALG_INTERPOLATE], 321 * 321 - 161 * 161);
	free_image(&im);
	vc_scene_destroy(s);
}

/* Schedule codes: parse, reject, and tiles too small for a code. */
static void schedule_codes(void **state)
{
	(void)state;
	vc_schedule sc;
	assert_int_equal(vc_schedule_parse("123", &sc), VC_OK);
	assert_int_equal(sc.inclusion, 1);
	assert_int_equal(sc.neighbour, 2);
	assert_int_equal(sc.interpolate, 3);
	assert_int_equal(vc_schedule_parse("12", &sc), VC_ERR_RANGE);
	assert_int_equal(vc_schedule_parse("12345", &sc), VC_ERR_RANGE);
	assert_int_equal(vc_schedule_parse("1234", &sc), VC_OK);
	assert_int_equal(sc.adaptive, 4);
	assert_int_equal(vc_schedule_levels(&sc), 10);
	assert_int_equal(vc_schedule_parse("1235", &sc), VC_ERR_RANGE);
	assert_int_equal(vc_schedule_parse("a00", &sc), VC_ERR_RANGE);
	assert_int_equal(vc_schedule_parse("955", &sc), VC_ERR_RANGE);
	assert_int_equal(vc_schedule_parse("a5", &sc), VC_ERR_RANGE);
	vc_scene *s = scene(sphere_scene);
	image im;
	alloc_image(&im, 640, 480);
	vc_render_options o;
	vc_render_options_default(&o);
	memset(&o.schedule, 0, sizeof o.schedule);
	o.schedule.inclusion = 6;
	o.tile = 32;  /* stride 64 leaves the first doubling nothing to do */
	assert_int_equal(vc_render(s, &o, &im.fb, NULL), VC_ERR_RANGE);
	o.tile = 33;
	assert_int_equal(vc_render(s, &o, &im.fb, NULL), VC_OK);
	o.schedule.inclusion = -1;
	assert_int_equal(vc_render(s, &o, &im.fb, NULL), VC_ERR_RANGE);
	free_image(&im);
	vc_scene_destroy(s);
}

static vc_schedule fixed_policy(void *ctx, const vc_tile_view *t)
{
	int *calls = ctx;
	/* several threads ask at once */
#pragma omp atomic
	(*calls)++;
	vc_schedule sc = { 0, t->levels, 0, 0, 0 };
	return sc;
}

static vc_schedule bad_policy(void *ctx, const vc_tile_view *t)
{
	(void)ctx;
	vc_schedule sc = { t->levels + 1, 0, 0, 0, 0 };
	return sc;
}

/* A policy is asked once per tile; its answer must keep the level count,
 * or the base schedule stands. */
static void policies(void **state)
{
	(void)state;
	vc_scene *s = scene(convex_scene);
	image a, b;
	alloc_image(&a, 200, 100);
	alloc_image(&b, 200, 100);
	assert_int_equal(vc_set_image(s, 200, 100), VC_OK);
	vc_render_options o;
	vc_render_options_default(&o);
	memset(&o.schedule, 0, sizeof o.schedule);
	o.tile = 64;
	o.schedule.inclusion = 4;
	int calls = 0;
	o.policy = fixed_policy;
	o.policy_ctx = &calls;
	assert_int_equal(vc_render(s, &o, &a.fb, &a.st), VC_OK);
	/* tiles whose rays all miss every envelope need no policy */
	assert_true(a.st.level[0].empty_tiles < 4 * 2);
	assert_int_equal(calls, 4 * 2 - (int)a.st.level[0].empty_tiles);
	o.policy = NULL;
	o.schedule.inclusion = 0;
	o.schedule.neighbour = 4;
	assert_int_equal(vc_render(s, &o, &b.fb, &b.st), VC_OK);
	assert_true(same_bytes(&a, &b));  /* the policy's 040 everywhere */
	o.policy = bad_policy;
	o.schedule.inclusion = 4;
	o.schedule.neighbour = 0;
	assert_int_equal(vc_render(s, &o, &b.fb, &b.st), VC_OK);
	assert_int_equal(b.st.level[1].points[VC_ALG_NEIGHBOUR], 0);
	assert_true(b.st.level[1].points[VC_ALG_INCLUSION] > 0);
	free_image(&a);
	free_image(&b);
	vc_scene_destroy(s);
}

/* Raises the stop flag in ctx once the coarse lattice of the tile is
 * traced (the policy is asked then), keeping the schedule. */
static vc_schedule stopping_policy(void *ctx, const vc_tile_view *t)
{
	volatile sig_atomic_t *stop = ctx;
	*stop = 1;
	vc_schedule sc = { 0, t->levels, 0, 0, 0 };
	return sc;
}

/* vc_render_options.stop is read row by row, not only between tiles: a
 * flag raised inside the one tile of the picture stops the render before
 * the finer levels write the rest of it; one raised before the render
 * lets nothing be written; a flag left at 0 changes nothing. */
static void stop_within_a_tile(void **state)
{
	(void)state;
	vc_scene *s = scene(sphere_scene);
	image a, b;
	assert_int_equal(vc_set_image(s, 128, 128), VC_OK);
	alloc_image(&a, 128, 128);
	vc_render_options o;
	vc_render_options_default(&o);
	memset(&o.schedule, 0, sizeof o.schedule);
	o.schedule.inclusion = 4;
	o.tile = 128;
	o.threads = 1;
	volatile sig_atomic_t stop = 0;
	o.stop = &stop;
	o.policy = stopping_policy;
	o.policy_ctx = (void *)&stop;
	assert_int_equal(vc_render(s, &o, &a.fb, NULL), VC_ERR_CANCELLED);
	size_t unwritten = 0;
	for (size_t i = 0; i < npix(&a); i++)
		unwritten += a.fb.id[i] == -7;
	/* the coarse lattice (every 16th row and column) is all it wrote */
	assert_true(unwritten >= npix(&a) - 9 * 9 * 4);
	free_image(&a);

	alloc_image(&a, 128, 128);
	o.policy = NULL;
	o.tile = 32;
	o.threads = 2;
	assert_int_equal(vc_render(s, &o, &a.fb, NULL), VC_ERR_CANCELLED);
	for (size_t i = 0; i < npix(&a); i++)
		assert_int_equal(a.fb.id[i], -7);
	stop = 0;
	assert_int_equal(vc_render(s, &o, &a.fb, NULL), VC_OK);
	o.stop = NULL;
	alloc_image(&b, 128, 128);
	assert_int_equal(vc_render(s, &o, &b.fb, NULL), VC_OK);
	assert_true(same_bytes(&a, &b));
	free_image(&a);
	free_image(&b);
	vc_scene_destroy(s);
}

/* The built-in rule of --schedule auto. */
static void auto_policy_rule(void **state)
{
	(void)state;
	vc_tile_view t;
	memset(&t, 0, sizeof t);
	t.levels = 4;
	t.points = 9;
	t.background = 9;
	vc_schedule sc = vc_policy_auto(NULL, &t);
	assert_true(sc.inclusion == 2 && sc.adaptive == 2 && sc.neighbour == 0 &&
	            sc.interpolate == 0);
	t.background = 0;
	t.surfaces = 1;
	sc = vc_policy_auto(NULL, &t);
	assert_true(sc.inclusion == 2 && sc.adaptive == 2);
	t.surfaces = 3;
	sc = vc_policy_auto(NULL, &t);
	assert_true(sc.inclusion == 3 && sc.adaptive == 1);
	t.surfaces = 1;
	t.background = 2;
	sc = vc_policy_auto(NULL, &t);
	assert_true(sc.inclusion == 3 && sc.adaptive == 1);
	t.levels = 1;
	sc = vc_policy_auto(NULL, &t);
	assert_true(sc.inclusion == 0 && sc.adaptive == 1);
}

/* Interpolation: no ray at all, colour between its neighbours'. */
static void interpolation_casts_no_rays(void **state)
{
	(void)state;
	vc_scene *s = scene(sphere_scene);
	image im;
	render(s, "004", 1, 0, 64, 64, &im);
	for (int l = 1; l <= 4; l++) {
		assert_int_equal(im.st.level[l].surface_tests, 0);
		assert_int_equal(im.st.level[l].inclusion_tests, 0);
	}
	/* only the coarse points were traced, but those whose block's pruned
	 * tree is empty, which are background without a ray */
	assert_int_equal(im.st.rays, im.st.level[0].points[VC_ALG_EXACT] -
	                             im.st.level[0].pruned_background);
	/* the first step-1 point of the first doubling is the mean of the
	 * four coarse points around it */
	size_t c[4] = { 0, 16, 16 * 64, 16 * 64 + 16 }, m = 8 * 64 + 8;
	for (int k = 0; k < 3; k++) {
		float mean = 0;
		for (int i = 0; i < 4; i++)
			mean += im.fb.rgba[4 * c[i] + k] / 4;
		assert_float_equal(im.fb.rgba[4 * m + k], mean, 1e-6);
	}
	free_image(&im);
	vc_scene_destroy(s);
}

/* With shadows on, the doubling levels pay shadow rays only for points
 * they trace; interpolated points pay none. */
static void shadows_only_where_traced(void **state)
{
	(void)state;
	vc_scene *s = scene("light { position 4 -6 8 }\n"
	                    "shadows\n"
	                    "object sphere { center 0 0 1 radius 1 }\n"
	                    "object plane { normal 0 0 1 offset 0 }\n");
	image im, ex;
	render(s, "000", 2, 0, 160, 120, &ex);
	assert_true(ex.st.shadow_rays > 0);
	render(s, "303", 2, 0, 160, 120, &im);
	for (int l = 4; l <= 6; l++)
		assert_int_equal(im.st.level[l].shadow_rays, 0);
	assert_true(im.st.level[1].shadow_rays > 0);
	free_image(&im);
	free_image(&ex);
	vc_scene_destroy(s);
}

/* The covering shortcut of primary rays (csg_first_hit_primary: a ray
 * that meets no covering primitive misses, without trying the others)
 * changes nothing: every pixel of every scene in scenes/ agrees with the
 * plain exact hit. */
static void covering_shortcut_is_exact(void **state)
{
	(void)state;
	static const char *files[] = {
		"scenes/bottle.scn", "scenes/boxes.scn", "scenes/cones.scn",
		"scenes/cylinders.scn", "scenes/holes.scn", "scenes/shadows.scn",
		"scenes/spheres.scn", "scenes/paper/ansi.scn", "scenes/paper/botella.scn",
		"scenes/paper/decaucho.scn", "scenes/paper/dif_cilin.scn",
		"scenes/paper/empaque.scn",
	};
	for (size_t k = 0; k < sizeof files / sizeof files[0]; k++) {
		FILE *f = fopen(files[k], "rb");
		if (!f)
			fail_msg("cannot open %s (run from the repository's root)", files[k]);
		vc_scene *s = vc_scene_new();
		assert_int_equal(vc_scene_parse_file(s, f, files[k]), VC_OK);
		fclose(f);
		assert_int_equal(vc_set_image(s, 160, 120), VC_OK);
		cam_basis cam;
		cam_setup(s, 160, 120, &cam);
		csg_scratch w;
		assert_int_equal(csg_scratch_init(s, &w), VC_OK);
		bool inside = csg_in_positive(s, cam.eye);
		for (int y = 0; y < 120; y++)
			for (int x = 0; x < 160; x++) {
				double o[3], d[3];
				cam_ray(&cam, x, y, o, d);
				csg_hit a, b;
				bool ha = csg_first_hit(s, &w, o, d, s->tol, INFINITY, &a);
				bool hb = csg_first_hit_primary(s, &w, o, d, s->tol, INFINITY,
				                                inside, &b);
				if (ha != hb || (ha && (a.surf != b.surf || a.t != b.t)))
					fail_msg("%s pixel %d,%d differs", files[k], x, y);
			}
		csg_scratch_free(s, &w);
		vc_scene_destroy(s);
	}
}

static void render_extra(vc_scene *s, const char *code, int sweeps,
                         int quadratic, int w, int h, image *im)
{
	render_opts(s, code, 0, 0, sweeps, quadratic, w, h, im);
}

static uint64_t sweep_retraces(const image *im)
{
	uint64_t n = 0;
	for (int l = 0; l <= im->st.levels; l++)
		n += im->st.level[l].sweep_retraces;
	return n;
}

/* Correction sweeps re-trace the pixels that stand out, so a lossy code
 * loses less of a thin pole; pixels already exact are never re-traced. */
static void correction_sweeps(void **state)
{
	(void)state;
	vc_scene *s = scene(pole_scene);
	image ex, plain, swept, exact_swept;
	render_extra(s, "000", 0, 0, 160, 120, &ex);
	render_extra(s, "222", 0, 0, 160, 120, &plain);
	render_extra(s, "222", 2, 0, 160, 120, &swept);
	size_t before = wrong_ids(&plain, &ex), after = wrong_ids(&swept, &ex);
	assert_true(before > 0);
	assert_true(after < before);
	assert_true(sweep_retraces(&swept) > 0);
	assert_int_equal(sweep_retraces(&plain), 0);
	/* the exact default has nothing to correct */
	render_extra(s, "auto", 2, 0, 160, 120, &exact_swept);
	assert_int_equal(sweep_retraces(&exact_swept), 0);
	assert_true(same_bytes(&exact_swept, &ex));
	free_image(&ex);
	free_image(&plain);
	free_image(&swept);
	free_image(&exact_swept);
	vc_scene_destroy(s);
}

static double colour_error(const image *a, const image *b)
{
	double e = 0;
	for (size_t i = 0; i < 4 * npix(a); i++)
		e += fabs(a->fb.rgba[i] - b->fb.rgba[i]);
	return e;
}

/* Second-degree interpolation follows the shading of a sphere more
 * closely than the linear mean, and changes nothing but colour. */
static void quadratic_interpolation(void **state)
{
	(void)state;
	vc_scene *s = scene(sphere_scene);
	image ex, lin, quad;
	render_extra(s, "000", 0, 0, 161, 121, &ex);
	render_extra(s, "003", 0, 0, 161, 121, &lin);
	render_extra(s, "003", 0, 1, 161, 121, &quad);
	double el = colour_error(&lin, &ex), eq = colour_error(&quad, &ex);
	assert_true(eq < el);
	assert_int_equal(wrong_ids(&lin, &quad), 0);
	assert_int_equal(lin.st.rays, quad.st.rays);
	free_image(&ex);
	free_image(&lin);
	free_image(&quad);
	vc_scene_destroy(s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(exact_equals_plain_loop),
		cmocka_unit_test(inclusion_exact_on_convex),
		cmocka_unit_test(hole_found_by_inclusion),
		cmocka_unit_test(pathological_pole),
		cmocka_unit_test(odd_sizes),
		cmocka_unit_test(thread_independence),
		cmocka_unit_test(level_counts),
		cmocka_unit_test(schedule_codes),
		cmocka_unit_test(policies),
		cmocka_unit_test(stop_within_a_tile),
		cmocka_unit_test(auto_policy_rule),
		cmocka_unit_test(interpolation_casts_no_rays),
		cmocka_unit_test(shadows_only_where_traced),
		cmocka_unit_test(covering_shortcut_is_exact),
		cmocka_unit_test(correction_sweeps),
		cmocka_unit_test(quadratic_interpolation),
	};
	return cmocka_run_group_tests_name("doubling", tests, NULL, NULL);
}
