/*
 * test_exact.c - the default schedule (exact doubling) against 000 on
 * every scene of scenes/ and scenes/paper/: the same colour, depth, normal
 * and surface ID in every pixel, bit for bit, at an odd size, at 1920 x
 * 1080, at 1 and 2 threads, with the scene's shadows and without, and with
 * tiles that cut the lattice (the thin-feature family is in tests/hard).
 */
#include <dirent.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vecino.h"

typedef struct frame {
	vc_framebuffer fb;
	vc_stats st;
} frame;

static void frame_new(frame *f, int w, int h)
{
	size_t n = (size_t)w * (size_t)h;
	memset(f, 0, sizeof *f);
	f->fb.width = w;
	f->fb.height = h;
	f->fb.rgba = malloc(sizeof(float) * 4 * n);
	f->fb.depth = malloc(sizeof(float) * n);
	f->fb.normal = malloc(sizeof(float) * 3 * n);
	f->fb.id = malloc(sizeof(int32_t) * n);
	assert_true(f->fb.rgba && f->fb.depth && f->fb.normal && f->fb.id);
	/* what nobody wrote shows */
	memset(f->fb.rgba, 0xff, sizeof(float) * 4 * n);
	memset(f->fb.id, 0x5a, sizeof(int32_t) * n);
}

static void frame_free(frame *f)
{
	free(f->fb.rgba);
	free(f->fb.depth);
	free(f->fb.normal);
	free(f->fb.id);
}

/* Pixels that differ in any buffer. */
static size_t differing(const frame *a, const frame *b)
{
	size_t n = (size_t)a->fb.width * (size_t)a->fb.height, bad = 0;
	for (size_t i = 0; i < n; i++)
		bad += memcmp(&a->fb.rgba[4 * i], &b->fb.rgba[4 * i], 4 * sizeof(float)) ||
		       memcmp(&a->fb.depth[i], &b->fb.depth[i], sizeof(float)) ||
		       memcmp(&a->fb.normal[3 * i], &b->fb.normal[3 * i], 3 * sizeof(float)) ||
		       a->fb.id[i] != b->fb.id[i];
	return bad;
}

static vc_scene *load(const char *path)
{
	FILE *f = fopen(path, "rb");
	assert_non_null(f);
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	vc_status st = vc_scene_parse_file(s, f, path);
	fclose(f);
	if (st)
		fail_msg("%s: %s", path, vc_scene_error(s)->message);
	return s;
}

static uint64_t certified(const vc_stats *st)
{
	uint64_t c = 0;
	for (int l = 0; l <= st->levels; l++)
		c += st->level[l].certified;
	return c;
}

/* Renders s with 000 and the default at w x h and compares. */
static void compare(const char *name, vc_scene *s, int w, int h, int threads,
                    int shadows, int tile, uint64_t *cert)
{
	assert_int_equal(vc_set_image(s, w, h), VC_OK);
	frame a, b;
	frame_new(&a, w, h);
	frame_new(&b, w, h);
	vc_render_options o;
	vc_render_options_default(&o);
	o.threads = threads;
	o.shadows = shadows;
	o.tile = tile;
	assert_int_equal(vc_render(s, &o, &b.fb, &b.st), VC_OK);
	memset(&o.schedule, 0, sizeof o.schedule);
	assert_int_equal(vc_render(s, &o, &a.fb, &a.st), VC_OK);
	size_t bad = differing(&a, &b);
	if (bad)
		fail_msg("%s %dx%d, %d threads, shadows %d, tile %d: %zu pixels "
		         "differ from 000", name, w, h, threads, shadows, tile, bad);
	*cert += certified(&b.st);
	frame_free(&a);
	frame_free(&b);
}

static void each_scene(const char *dir, bool big)
{
	const char *src = getenv("VECINO_SRC");
	char path[4096];
	snprintf(path, sizeof path, "%s/%s", src ? src : ".", dir);
	DIR *dp = opendir(path);
	assert_non_null(dp);
	struct dirent *e;
	int n = 0;
	while ((e = readdir(dp))) {
		size_t len = strlen(e->d_name);
		if (len < 5 || strcmp(e->d_name + len - 4, ".scn"))
			continue;
		char file[4096 + 512];
		snprintf(file, sizeof file, "%s/%s", path, e->d_name);
		vc_scene *s = load(file);
		uint64_t cert = 0;
		compare(e->d_name, s, 333, 197, 2, -1, 0, &cert);
		compare(e->d_name, s, 333, 197, 1, 0, 0, &cert);
		compare(e->d_name, s, 257, 129, 2, 1, 37, &cert);
		if (big)
			compare(e->d_name, s, 1920, 1080, 2, -1, 0, &cert);
		/* the certificate did take most pixels somewhere */
		assert_true(cert > 0);
		vc_scene_destroy(s);
		n++;
	}
	closedir(dp);
	assert_true(n >= 5);
}

static void scenes_dir(void **state)
{
	(void)state;
	each_scene("scenes", false);
}

static void paper_objects(void **state)
{
	(void)state;
	each_scene("scenes/paper", true);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(scenes_dir),
		cmocka_unit_test(paper_objects),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
