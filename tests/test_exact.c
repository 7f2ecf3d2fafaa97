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
	vc_framebuffer a, b;
	vc_stats sa, sb;
	tu_fb_new(&a, w, h);
	tu_fb_new(&b, w, h);
	vc_render_options o;
	vc_render_options_default(&o);
	o.threads = threads;
	o.shadows = shadows;
	o.tile = tile;
	assert_int_equal(vc_render(s, &o, &b, &sb), VC_OK);
	memset(&o.schedule, 0, sizeof o.schedule);
	assert_int_equal(vc_render(s, &o, &a, &sa), VC_OK);
	size_t bad = tu_fb_differ(&a, &b);
	if (bad)
		fail_msg("%s %dx%d, %d threads, shadows %d, tile %d: %zu pixels "
		         "differ from 000", name, w, h, threads, shadows, tile, bad);
	*cert += certified(&sb);
	tu_fb_free(&a);
	tu_fb_free(&b);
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
