/*
 * test_stream.c - vc_render_rows (issue 11, item 3): the bands come in
 * order, each of a tile's height (the last one shorter), cover the
 * picture once, and hold vc_render's pixels bit for bit in every buffer,
 * at one and two threads and odd tile sizes; a non-zero return stops the
 * render; misuse is refused; and a streamed render into a vc_writer makes
 * the same file as the whole-picture writer, in PNG too, where the
 * pieces of a band-by-band PNG are deflated on a thread of their own
 * (png.c), also when the sink fails part way.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>

#include "testutil.h"
#include "vecino.h"

static const char scene_text[] =
	"light { position 6 -8 10 }\n"
	"object difference {\n"
	"  box { min -1 -1 0  max 1 1 1 }\n"
	"  cylinder { from 0 0 -1  to 0 0 2  radius 0.4 }\n"
	"}\n"
	"object sphere { center 1.5 0.5 0.5  radius 0.5 }\n";

enum { W = 173, H = 101 };

typedef struct whole {
	float rgba[W * H * 4], depth[W * H], normal[W * H * 3];
	int32_t id[W * H];
} whole;

typedef struct collect {
	whole *got;
	int next_y, calls, stop_after;
	int tile;
	int bad;  /* a band out of order or of the wrong height */
} collect;

static int on_rows(void *ctx, const vc_framebuffer *rows, int y)
{
	collect *c = ctx;
	int want_h = H - y < c->tile ? H - y : c->tile;
	if (y != c->next_y || rows->height != want_h || rows->width != W)
		c->bad = 1;
	size_t at = (size_t)y * W, n = (size_t)rows->height * W;
	memcpy(c->got->rgba + 4 * at, rows->rgba, 4 * n * sizeof(float));
	memcpy(c->got->depth + at, rows->depth, n * sizeof(float));
	memcpy(c->got->normal + 3 * at, rows->normal, 3 * n * sizeof(float));
	memcpy(c->got->id + at, rows->id, n * sizeof(int32_t));
	c->next_y = y + rows->height;
	return ++c->calls == c->stop_after;
}

static vc_scene *load(void)
{
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	assert_int_equal(vc_scene_parse(s, scene_text, sizeof scene_text - 1,
	                                "stream"), VC_OK);
	assert_int_equal(vc_set_image(s, W, H), VC_OK);
	return s;
}

static void test_same_pixels(void **state)
{
	(void)state;
	vc_scene *s = load();
	whole *ref = calloc(1, sizeof *ref), *got = calloc(1, sizeof *got);
	assert_true(ref && got);
	vc_framebuffer fb = {W, H, ref->rgba, ref->depth, ref->normal, ref->id};
	static const int tiles[] = {16, 40, 64, 200};
	for (int th = 1; th <= 2; th++)
		for (size_t k = 0; k < sizeof tiles / sizeof tiles[0]; k++) {
			vc_render_options ro;
			vc_render_options_default(&ro);
			ro.threads = th;
			ro.tile = tiles[k];
			vc_stats st;
			assert_int_equal(vc_render(s, &ro, &fb, NULL), VC_OK);
			memset(got, 0xff, sizeof *got);
			collect c = {got, 0, 0, 0, 0, 0};
			assert_int_equal(vc_render_rows(s, &ro, &fb, on_rows, &c, &st),
			                 VC_OK);
			assert_int_equal(c.next_y, H);
			assert_memory_equal(got, ref, sizeof *ref);
			assert_int_equal(st.pixels, (uint64_t)W * H);
		}
	free(ref);
	free(got);
	vc_scene_destroy(s);
}

/* Heights: checked in a second pass, now that the tile is known. */
static void test_band_order(void **state)
{
	(void)state;
	vc_scene *s = load();
	whole *got = calloc(1, sizeof *got);
	float px[4];
	vc_framebuffer shape = {W, H, px, px, px, NULL};
	vc_render_options ro;
	vc_render_options_default(&ro);
	ro.tile = 24;
	shape.id = (int32_t *)(void *)px;
	collect c = {got, 0, 0, 0, 24, 0};
	assert_int_equal(vc_render_rows(s, &ro, &shape, on_rows, &c, NULL), VC_OK);
	assert_int_equal(c.bad, 0);
	assert_int_equal(c.calls, (H + 23) / 24);
	/* a non-zero return stops it */
	collect d = {got, 0, 0, 2, 24, 0};
	assert_int_equal(vc_render_rows(s, &ro, &shape, on_rows, &d, NULL),
	                 VC_ERR_CANCELLED);
	assert_int_equal(d.calls, 2);
	/* misuse */
	assert_int_equal(vc_render_rows(s, &ro, &shape, NULL, NULL, NULL),
	                 VC_ERR_MISUSE);
	shape.width = W + 1;
	assert_int_equal(vc_render_rows(s, &ro, &shape, on_rows, &c, NULL),
	                 VC_ERR_MISUSE);
	shape.width = W;
	shape.rgba = NULL;
	assert_int_equal(vc_render_rows(s, &ro, &shape, on_rows, &c, NULL),
	                 VC_ERR_MISUSE);
	free(got);
	vc_scene_destroy(s);
}

typedef struct membuf {
	unsigned char *data;
	size_t len;
} membuf;

static int to_mem(void *ctx, const void *data, size_t len)
{
	membuf *m = ctx;
	unsigned char *g = realloc(m->data, m->len + len);
	if (g == NULL)
		return 1;
	memcpy(g + m->len, data, len);
	m->data = g;
	m->len += len;
	return 0;
}

static int into_writer(void *ctx, const vc_framebuffer *rows, int y)
{
	(void)y;
	return vc_writer_rows(ctx, rows) != VC_OK;
}

/* Streamed into a vc_writer: the EXR of the whole-picture writer, byte
 * for byte, with every AOV and tiles that cut the 16-line chunks. */
static void test_stream_to_writer(void **state)
{
	(void)state;
	vc_scene *s = load();
	whole *ref = calloc(1, sizeof *ref);
	assert_non_null(ref);
	vc_framebuffer fb = {W, H, ref->rgba, ref->depth, ref->normal, ref->id};
	vc_render_options ro;
	vc_render_options_default(&ro);
	ro.tile = 40;
	assert_int_equal(vc_render(s, &ro, &fb, NULL), VC_OK);
	membuf a = {NULL, 0}, b = {NULL, 0};
	assert_int_equal(vc_write_exr_to(to_mem, &a, &fb, 0), VC_OK);
	vc_writer *w;
	assert_int_equal(vc_writer_open_to(&w, to_mem, &b, VC_FORMAT_EXR, &fb, 0),
	                 VC_OK);
	assert_int_equal(vc_render_rows(s, &ro, &fb, into_writer, w, NULL), VC_OK);
	assert_int_equal(vc_writer_close(w), VC_OK);
	assert_int_equal(a.len, b.len);
	assert_memory_equal(a.data, b.data, a.len);
	free(a.data);
	free(b.data);
	free(ref);
	vc_scene_destroy(s);
}

/* A sink that fails, as a full disk does, once it holds limit bytes. */
typedef struct capped {
	membuf m;
	size_t limit;
	int calls_after;  /* calls after the failure */
	int failed;
} capped;

static int to_capped(void *ctx, const void *data, size_t len)
{
	capped *c = ctx;
	if (c->failed) {
		c->calls_after++;
		return 1;
	}
	if (c->m.len + len > c->limit) {
		c->failed = 1;
		errno = ENOSPC;
		return 1;
	}
	return to_mem(&c->m, data, len);
}

/* A tall picture streamed into a PNG writer on two threads, whose pieces
 * (379 rows at this width) end inside the bands of 40 rows: the same
 * bytes as the whole-picture writer's, 8 and 16 bits; and a sink that
 * fails in the second piece or at the end of the last stops the render,
 * fails the close with VC_ERR_IO, and is not called again. */
static void test_stream_png(void **state)
{
	(void)state;
	enum { TH = 1200 };
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	assert_int_equal(vc_scene_parse(s, scene_text, sizeof scene_text - 1,
	                                "stream"), VC_OK);
	assert_int_equal(vc_set_image(s, W, TH), VC_OK);
	float *rgba = malloc(sizeof(float) * 4 * W * TH);
	assert_non_null(rgba);
	vc_framebuffer fb = {W, TH, rgba, NULL, NULL, NULL};
	omp_set_num_threads(2);
	vc_render_options ro;
	vc_render_options_default(&ro);
	ro.tile = 40;
	ro.threads = 2;
	assert_int_equal(vc_render(s, &ro, &fb, NULL), VC_OK);
	for (unsigned flags = 0; flags <= VC_PNG_16BIT; flags += VC_PNG_16BIT) {
		membuf a = {NULL, 0}, b = {NULL, 0};
		assert_int_equal(vc_write_png_to(to_mem, &a, &fb, flags), VC_OK);
		vc_writer *w;
		assert_int_equal(vc_writer_open_to(&w, to_mem, &b, VC_FORMAT_PNG,
		                                   &fb, flags), VC_OK);
		assert_int_equal(vc_render_rows(s, &ro, &fb, into_writer, w, NULL),
		                 VC_OK);
		assert_int_equal(vc_writer_close(w), VC_OK);
		assert_int_equal(a.len, b.len);
		assert_memory_equal(a.data, b.data, a.len);

		/* inside the second piece, and in the last one's end */
		for (int k = 0; k < 2; k++) {
			capped c = {{NULL, 0}, k ? a.len - 5 : a.len / 2, 0, 0};
			assert_int_equal(vc_writer_open_to(&w, to_capped, &c,
			                                   VC_FORMAT_PNG, &fb, flags),
			                 VC_OK);
			assert_int_equal(vc_render_rows(s, &ro, &fb, into_writer, w,
			                                NULL), VC_ERR_CANCELLED);
			assert_int_equal(vc_writer_close(w), VC_ERR_IO);
			assert_true(c.failed);
			assert_int_equal(c.calls_after, 0);
			free(c.m.data);
		}
		free(a.data);
		free(b.data);
	}
	free(rgba);
	vc_scene_destroy(s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_same_pixels),
		cmocka_unit_test(test_band_order),
		cmocka_unit_test(test_stream_to_writer),
		cmocka_unit_test(test_stream_png),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
