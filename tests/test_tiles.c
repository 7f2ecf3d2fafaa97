/*
 * test_tiles.c - vc_tiles (issue 15): a picture rendered a rectangle of
 * tiles at a time, in a scrambled order and in rectangles of every shape
 * the grid allows, holds vc_render's pixels bit for bit in every buffer,
 * and the rectangles' counters summed with vc_stats_add() are
 * vc_render's, for several schedules, tile sizes, thread counts and a
 * policy; rectangles off the grid are refused; a handle keeps the camera
 * it was made with; the progress callback can stop a rectangle; and a
 * failed allocation at any point of vc_tiles_new() leaves nothing behind.
 */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vecino.h"

static const char scene_text[] =
	"shadows on\n"
	"light { position 6 -8 10 }\n"
	"light { position -5 -3 6 color 0.4 0.4 0.5 }\n"
	"object difference {\n"
	"  box { min -1 -1 0  max 1 1 1 }\n"
	"  cylinder { from 0 0 -1  to 0 0 2  radius 0.4 }\n"
	"}\n"
	"object sphere { center 1.5 0.5 0.5  radius 0.5 }\n"
	"object cone { from -1.6 0 0  to -1.6 0 1.2  radius 0.5 0 }\n";

enum { W = 173, H = 101 };

typedef struct picture {
	float rgba[W * H * 4], depth[W * H], normal[W * H * 3];
	int32_t id[W * H];
} picture;

static vc_scene *load(vc_alloc_fn alloc, void *ud)
{
	vc_scene *s = alloc ? vc_scene_new_with_allocator(alloc, ud)
	                    : vc_scene_new();
	if (!s)
		return NULL;
	if (vc_scene_parse(s, scene_text, sizeof scene_text - 1, "tiles") ||
	    vc_set_image(s, W, H)) {
		vc_scene_destroy(s);
		return NULL;
	}
	return s;
}

/* Renders the rectangle of cols x rows tiles at tile (tx, ty) with t and
 * copies it into pic. */
static void render_rect(vc_tiles *t, int tx, int ty, int cols, int rows,
                        picture *pic, vc_stats *sum)
{
	int side;
	vc_tiles_grid(t, &side, NULL, NULL);
	int x = tx * side, y = ty * side;
	int w = x + cols * side < W ? cols * side : W - x;
	int h = y + rows * side < H ? rows * side : H - y;
	size_t n = (size_t)w * (size_t)h;
	float *rgba = malloc(4 * n * sizeof(float)), *depth = malloc(n * sizeof(float));
	float *normal = malloc(3 * n * sizeof(float));
	int32_t *id = malloc(n * sizeof(int32_t));
	assert_true(rgba && depth && normal && id);
	vc_framebuffer fb = { w, h, rgba, depth, normal, id };
	vc_stats st;
	assert_int_equal(vc_tiles_render(t, x, y, &fb, &st), VC_OK);
	assert_int_equal(st.pixels, (uint64_t)n);
	vc_stats_add(sum, &st);
	for (int r = 0; r < h; r++) {
		size_t to = (size_t)(y + r) * W + (size_t)x, from = (size_t)r * (size_t)w;
		memcpy(pic->rgba + 4 * to, rgba + 4 * from, 4 * (size_t)w * sizeof(float));
		memcpy(pic->depth + to, depth + from, (size_t)w * sizeof(float));
		memcpy(pic->normal + 3 * to, normal + 3 * from, 3 * (size_t)w * sizeof(float));
		memcpy(pic->id + to, id + from, (size_t)w * sizeof(int32_t));
	}
	free(rgba);
	free(depth);
	free(normal);
	free(id);
}

/* The counters that must agree, with the time and the thread count (of
 * the largest call) set aside.  Both structs were zeroed whole (memset)
 * before their members were set, so memcmp sees no stray padding, and
 * a counter added to vc_stats but not to vc_stats_add() makes it fail. */
static void assert_same_counts(vc_stats a, vc_stats b)
{
	a.seconds = b.seconds = 0;
	a.threads = b.threads = 0;
	assert_int_equal(a.pixels, b.pixels);
	assert_int_equal(a.rays, b.rays);
	assert_int_equal(a.surface_tests, b.surface_tests);
	assert_int_equal(a.shadow_rays, b.shadow_rays);
	assert_int_equal(memcmp(&a, &b, sizeof a), 0);
}

/* Covers the grid with rectangles of varying shape, in an order scrambled
 * by seed: each tile row is cut into runs of 1 to 3 tiles, and every
 * other pair of rows is taken two rows at a time. */
static void render_scrambled(vc_tiles *t, uint64_t seed, picture *pic,
                             vc_stats *sum)
{
	int cols, rows;
	vc_tiles_grid(t, NULL, &cols, &rows);
	enum { MAXR = 4096 };
	static int rx[MAXR], ry[MAXR], rw[MAXR], rh[MAXR];
	int n = 0;
	for (int y = 0; y < rows;) {
		int h = (y / 2) % 2 == 1 && y + 1 < rows ? 2 : 1;
		for (int x = 0; x < cols;) {
			int w = 1 + (int)(tu_rand(&seed) * 3);
			if (x + w > cols)
				w = cols - x;
			assert_true(n < MAXR);
			rx[n] = x;
			ry[n] = y;
			rw[n] = w;
			rh[n] = h;
			n++;
			x += w;
		}
		y += h;
	}
	for (int i = n - 1; i > 0; i--) {
		int j = (int)(tu_rand(&seed) * (i + 1));
		int a = rx[i], b = ry[i], c = rw[i], d = rh[i];
		rx[i] = rx[j]; ry[i] = ry[j]; rw[i] = rw[j]; rh[i] = rh[j];
		rx[j] = a; ry[j] = b; rw[j] = c; rh[j] = d;
	}
	for (int i = 0; i < n; i++)
		render_rect(t, rx[i], ry[i], rw[i], rh[i], pic, sum);
}

static void test_same_as_render(void **state)
{
	(void)state;
	vc_scene *s = load(NULL, NULL);
	assert_non_null(s);
	picture *ref = calloc(1, sizeof *ref), *got = malloc(sizeof *got);
	assert_true(ref && got);
	vc_framebuffer fb = { W, H, ref->rgba, ref->depth, ref->normal, ref->id };
	static const char *codes[] = { "auto", "000", "222", "2002" };
	static const int tiles[] = { 16, 40, 64 };
	uint64_t seed = 0x9e3779b97f4a7c15ull;
	for (size_t c = 0; c < sizeof codes / sizeof codes[0]; c++)
		for (size_t k = 0; k < sizeof tiles / sizeof tiles[0]; k++)
			for (int th = 1; th <= 2; th++) {
				vc_render_options ro;
				vc_render_options_default(&ro);
				assert_int_equal(vc_schedule_parse(codes[c], &ro.schedule), VC_OK);
				if (c == 3)
					ro.policy = vc_policy_auto;
				ro.threads = th;
				ro.tile = tiles[k];
				vc_stats want, sum;
				vc_status st = vc_render(s, &ro, &fb, &want);
				vc_tiles *t;
				if (st == VC_ERR_RANGE) {
					/* 222's coarse lattice does not fit a
					 * 16-pixel tile: refused alike */
					assert_int_equal(vc_tiles_new(&t, s, &ro), VC_ERR_RANGE);
					continue;
				}
				assert_int_equal(st, VC_OK);
				assert_int_equal(vc_tiles_new(&t, s, &ro), VC_OK);
				int side, cols, rows;
				vc_tiles_grid(t, &side, &cols, &rows);
				assert_int_equal(side, want.tile);
				assert_int_equal(cols, (W + side - 1) / side);
				assert_int_equal(rows, (H + side - 1) / side);
				memset(got, 0x7f, sizeof *got);
				memset(&sum, 0, sizeof sum);
				render_scrambled(t, seed++, got, &sum);
				vc_tiles_destroy(t);
				assert_int_equal(memcmp(ref, got, sizeof *ref), 0);
				assert_same_counts(sum, want);
			}
	free(ref);
	free(got);
	vc_scene_destroy(s);
}

static void test_refused(void **state)
{
	(void)state;
	vc_scene *s = load(NULL, NULL);
	assert_non_null(s);
	vc_render_options ro;
	vc_render_options_default(&ro);
	ro.tile = 32;
	vc_tiles *t = (vc_tiles *)&ro;
	assert_int_equal(vc_tiles_new(NULL, s, &ro), VC_ERR_MISUSE);
	assert_int_equal(vc_tiles_new(&t, NULL, &ro), VC_ERR_MISUSE);
	assert_null(t);
	ro.threads = -1;
	assert_int_equal(vc_tiles_new(&t, s, &ro), VC_ERR_RANGE);
	assert_null(t);
	ro.threads = 1;
	vc_scene *raw = vc_scene_new();
	assert_int_equal(vc_tiles_new(&t, raw, &ro), VC_ERR_MISUSE);
	vc_scene_destroy(raw);
	assert_int_equal(vc_tiles_new(&t, s, &ro), VC_OK);
	static float px[64 * 64 * 4];
	struct { int x, y, w, h; } bad[] = {
		{ 1, 0, 32, 32 },     /* off the grid */
		{ 0, 16, 32, 32 },
		{ 0, 0, 31, 32 },     /* a cut tile inside the picture */
		{ 0, 0, 32, 20 },
		{ 160, 0, 32, 32 },   /* past the right edge */
		{ 0, 96, 32, 32 },    /* past the bottom */
		{ 192, 0, 32, 32 },   /* outside */
		{ -32, 0, 32, 32 },
		{ 0, 0, 0, 32 },
	};
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		vc_framebuffer fb = { bad[i].w, bad[i].h, px, NULL, NULL, NULL };
		assert_int_equal(vc_tiles_render(t, bad[i].x, bad[i].y, &fb, NULL),
		                 VC_ERR_RANGE);
	}
	vc_framebuffer edge = { W - 160, H - 96, px, NULL, NULL, NULL };
	assert_int_equal(vc_tiles_render(t, 160, 96, &edge, NULL), VC_OK);
	vc_framebuffer none = { 32, 32, NULL, NULL, NULL, NULL };
	assert_int_equal(vc_tiles_render(t, 0, 0, &none, NULL), VC_ERR_MISUSE);
	assert_int_equal(vc_tiles_render(NULL, 0, 0, &edge, NULL), VC_ERR_MISUSE);
	int side = -1, cols = -1, rows = -1;
	vc_tiles_grid(NULL, &side, &cols, &rows);
	assert_int_equal(side + cols + rows, 0);
	vc_tiles_destroy(t);
	vc_tiles_destroy(NULL);
	vc_stats_add(NULL, NULL);
	vc_scene_destroy(s);
}

/* A handle renders the camera it was made with; a new one sees a new
 * camera. */
static void test_camera_at_new(void **state)
{
	(void)state;
	vc_scene *s = load(NULL, NULL);
	assert_non_null(s);
	picture *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
	assert_true(a && b);
	vc_framebuffer fa = { W, H, a->rgba, NULL, NULL, NULL };
	vc_framebuffer fb = { W, H, b->rgba, NULL, NULL, NULL };
	vc_render_options ro;
	vc_render_options_default(&ro);
	assert_int_equal(vc_render(s, &ro, &fa, NULL), VC_OK);
	vc_tiles *old;
	assert_int_equal(vc_tiles_new(&old, s, &ro), VC_OK);
	const double eye[3] = { 4, -6, 3 }, at[3] = { 0, 0, 0.5 }, up[3] = { 0, 0, 1 };
	assert_int_equal(vc_set_camera(s, eye, at, up, 35), VC_OK);
	assert_int_equal(vc_tiles_render(old, 0, 0, &fb, NULL), VC_OK);
	assert_int_equal(memcmp(a->rgba, b->rgba, sizeof a->rgba), 0);
	vc_tiles_destroy(old);
	vc_tiles *now;
	assert_int_equal(vc_render(s, &ro, &fa, NULL), VC_OK);
	assert_int_equal(vc_tiles_new(&now, s, &ro), VC_OK);
	assert_int_equal(vc_tiles_render(now, 0, 0, &fb, NULL), VC_OK);
	assert_int_equal(memcmp(a->rgba, b->rgba, sizeof a->rgba), 0);
	vc_tiles_destroy(now);
	free(a);
	free(b);
	vc_scene_destroy(s);
}

static int stop_at_third(void *ctx, long done, long total)
{
	(void)total;
	*(long *)ctx = done;
	return done == 3;
}

static void test_progress_stops(void **state)
{
	(void)state;
	vc_scene *s = load(NULL, NULL);
	assert_non_null(s);
	vc_render_options ro;
	vc_render_options_default(&ro);
	ro.threads = 1;
	ro.tile = 16;
	long last = 0;
	ro.progress = stop_at_third;
	ro.progress_ctx = &last;
	vc_tiles *t;
	assert_int_equal(vc_tiles_new(&t, s, &ro), VC_OK);
	static float px[64 * 32 * 4];
	vc_framebuffer fb = { 64, 32, px, NULL, NULL, NULL };
	assert_int_equal(vc_tiles_render(t, 16, 32, &fb, NULL), VC_ERR_CANCELLED);
	assert_int_equal(last, 3);
	vc_framebuffer one = { 16, 16, px, NULL, NULL, NULL };
	assert_int_equal(vc_tiles_render(t, 0, 0, &one, NULL), VC_OK);
	assert_int_equal(last, 1);
	vc_tiles_destroy(t);
	vc_scene_destroy(s);
}

/* An allocator that fails from the n-th call on, counting live blocks. */
typedef struct failing {
	long calls, fail_at, live;
} failing;

static void *fail_alloc(void *ud, void *ptr, size_t osize, size_t nsize)
{
	failing *f = ud;
	(void)osize;
	if (nsize == 0) {
		if (ptr)
			f->live--;
		free(ptr);
		return NULL;
	}
	if (f->fail_at > 0 && ++f->calls >= f->fail_at)
		return NULL;
	void *p = realloc(ptr, nsize);
	if (p && !ptr)
		f->live++;
	return p;
}

static void test_alloc_failures(void **state)
{
	(void)state;
	failing f = { 0, 0, 0 };
	vc_scene *s = load(fail_alloc, &f);
	assert_non_null(s);
	long before = f.live;
	vc_render_options ro;
	vc_render_options_default(&ro);
	ro.threads = 2;
	vc_status st = VC_ERR_NOMEM;
	long n;
	for (n = 1; st == VC_ERR_NOMEM && n < 10000; n++) {
		f.calls = 0;
		f.fail_at = n;
		vc_tiles *t = (vc_tiles *)&f;
		st = vc_tiles_new(&t, s, &ro);
		f.fail_at = 0;
		if (st == VC_OK) {
			vc_tiles_destroy(t);
			break;
		}
		assert_int_equal(st, VC_ERR_NOMEM);
		assert_null(t);
		assert_int_equal(f.live, before);
	}
	assert_int_equal(st, VC_OK);
	assert_true(n > 2);  /* the handle and its workers were allocated */
	assert_int_equal(f.live, before);
	vc_scene_destroy(s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_same_as_render),
		cmocka_unit_test(test_refused),
		cmocka_unit_test(test_camera_at_new),
		cmocka_unit_test(test_progress_stops),
		cmocka_unit_test(test_alloc_failures),
	};
	return cmocka_run_group_tests_name("tiles", tests, NULL, NULL);
}
