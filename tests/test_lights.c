/*
 * test_lights.c - vc_get_light and vc_set_light (issue 11, item 5): a
 * light read back as it was added, moved after compile so that the next
 * render sees it where it now is, and the range and value errors.
 */
#include <math.h>
#include <stdlib.h>

#include "testutil.h"
#include "vecino.h"

static void test_get_set(void **state)
{
	const double at[3] = {1, -2, 3}, white[3] = {1, 1, 1};
	double p[3], c[3];
	(void)state;
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	assert_int_equal(vc_get_light(s, 0, p, c), VC_ERR_RANGE);
	assert_int_equal(vc_add_light(s, at, white), VC_OK);
	assert_int_equal(vc_get_light(s, 0, p, c), VC_OK);
	for (int i = 0; i < 3; i++) {
		assert_true(p[i] == at[i]);
		assert_true(c[i] == 1);
	}
	assert_int_equal(vc_get_light(s, 1, p, c), VC_ERR_RANGE);
	assert_int_equal(vc_get_light(s, -1, p, c), VC_ERR_RANGE);
	assert_int_equal(vc_get_light(NULL, 0, p, c), VC_ERR_MISUSE);
	const double moved[3] = {-4, 5, 6}, bad[3] = {NAN, 0, 0};
	const double neg[3] = {1, -1, 1};
	assert_int_equal(vc_set_light(s, 0, moved, white), VC_OK);
	assert_int_equal(vc_get_light(s, 0, p, c), VC_OK);
	assert_true(p[0] == -4 && p[1] == 5 && p[2] == 6);
	assert_int_equal(vc_set_light(s, 1, moved, white), VC_ERR_RANGE);
	assert_int_equal(vc_set_light(s, 0, bad, white), VC_ERR_RANGE);
	assert_int_equal(vc_set_light(s, 0, moved, neg), VC_ERR_RANGE);
	assert_int_equal(vc_set_light(s, 0, NULL, white), VC_ERR_MISUSE);
	vc_scene_destroy(s);
}

/* A light moved after compile lights the next render from where it is:
 * the same picture as a scene built with the light there. */
static void test_move_after_compile(void **state)
{
	static const char a[] =
		"light { position 5 -5 5 }\n"
		"object sphere { center 0 0 0 radius 1 }\n";
	static const char b[] =
		"light { position -5 -5 5 }\n"
		"object sphere { center 0 0 0 radius 1 }\n";
	const double to[3] = {-5, -5, 5}, white[3] = {1, 1, 1};
	(void)state;
	vc_scene *s = vc_scene_new(), *t = vc_scene_new();
	assert_int_equal(vc_scene_parse(s, a, sizeof a - 1, "a"), VC_OK);
	assert_int_equal(vc_scene_parse(t, b, sizeof b - 1, "b"), VC_OK);
	assert_int_equal(vc_set_image(s, 32, 24), VC_OK);
	assert_int_equal(vc_set_image(t, 32, 24), VC_OK);
	float *p = calloc(32 * 24 * 4, sizeof(float));
	float *q = calloc(32 * 24 * 4, sizeof(float));
	assert_true(p && q);
	vc_framebuffer fp = {32, 24, p, NULL, NULL, NULL};
	vc_framebuffer fq = {32, 24, q, NULL, NULL, NULL};
	assert_int_equal(vc_render(s, NULL, &fp, NULL), VC_OK);
	assert_int_equal(vc_render(t, NULL, &fq, NULL), VC_OK);
	assert_memory_not_equal(p, q, sizeof(float) * 32 * 24 * 4);
	assert_int_equal(vc_set_light(s, 0, to, white), VC_OK);
	assert_int_equal(vc_render(s, NULL, &fp, NULL), VC_OK);
	assert_memory_equal(p, q, sizeof(float) * 32 * 24 * 4);
	free(p);
	free(q);
	vc_scene_destroy(s);
	vc_scene_destroy(t);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_get_set),
		cmocka_unit_test(test_move_after_compile),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
