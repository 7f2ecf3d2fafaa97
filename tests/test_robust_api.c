/*
 * test_robust_api.c - arguments at the edges of their domains (issue 10,
 * items 7 and 4): vc_pixel_ray refuses pixel coordinates that are not
 * numbers or so large that no direction is left (VC_ERR_RANGE, not VC_OK
 * with a NaN or zero direction); vc_scene_fail keeps places and status
 * codes within their ranges.
 */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "testutil.h"
#include "vec.h"

static vc_scene *unit_scene(void)
{
	vc_scene *s = vc_scene_new();
	double c[3] = { 0, 0, 0 };
	vc_solid a;
	assert_non_null(s);
	assert_int_equal(vc_sphere(s, c, 1, &a), VC_OK);
	assert_int_equal(vc_object(s, a, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	return s;
}

/* The ray is either refused or a unit direction. */
static vc_status ray(const vc_scene *s, double x, double y, double d[3])
{
	double o[3];
	d[0] = d[1] = d[2] = 7;
	vc_status st = vc_pixel_ray(s, x, y, o, d);
	if (st == VC_OK) {
		assert_true(v3_finite(d) && v3_finite(o));
		assert_near(v3_len(d), 1, 1e-12);
	}
	return st;
}

static void test_pixel_ray_domain(void **state)
{
	(void)state;
	vc_scene *s = unit_scene();
	double d[3];
	assert_int_equal(ray(s, NAN, 0, d), VC_ERR_RANGE);
	assert_int_equal(ray(s, 0, NAN, d), VC_ERR_RANGE);
	assert_int_equal(ray(s, INFINITY, 0, d), VC_ERR_RANGE);
	assert_int_equal(ray(s, 0, -INFINITY, d), VC_ERR_RANGE);
	assert_int_equal(ray(s, 1e300, 1e300, d), VC_ERR_RANGE);
	assert_int_equal(ray(s, -1e300, 3, d), VC_ERR_RANGE);
	assert_int_equal(ray(s, DBL_MAX, DBL_MAX, d), VC_ERR_RANGE);
	/* inside the documented bound, far outside the image: a direction */
	assert_int_equal(ray(s, 1073741824.0, -1073741824.0, d), VC_OK);
	assert_int_equal(ray(s, -1e6, 2e6, d), VC_OK);
	assert_int_equal(ray(s, 1073741824.0 * 2, 0, d), VC_ERR_RANGE);
	/* ordinary pixels are unchanged */
	assert_int_equal(ray(s, 0, 0, d), VC_OK);
	assert_int_equal(ray(s, -0.5, 479.5, d), VC_OK);
	vc_scene_destroy(s);
}

static void test_scene_fail_ranges(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	const vc_error *e = vc_scene_error(s);
	/* places below 1 mean "no place": 0 */
	assert_int_equal(vc_scene_fail(s, VC_ERR_SYNTAX, "f", -3, -9, "m"),
	                 VC_ERR_SYNTAX);
	assert_int_equal(e->status, VC_ERR_SYNTAX);
	assert_int_equal(e->line, 0);
	assert_int_equal(e->col, 0);
	assert_string_equal(e->message, "m");
	assert_string_equal(e->file, "f");
	assert_int_equal(vc_scene_fail(s, VC_ERR_RANGE, NULL, 4, -1, NULL),
	                 VC_ERR_RANGE);
	assert_int_equal(e->line, 4);
	assert_int_equal(e->col, 0);
	assert_string_equal(e->message, vc_status_str(VC_ERR_RANGE));
	assert_int_equal(vc_scene_fail(s, VC_ERR_IO, "g", 12, 7, "x"), VC_ERR_IO);
	assert_int_equal(e->line, 12);
	assert_int_equal(e->col, 7);
	/* an unknown status is stored (and returned) as API misuse */
	vc_status bad[] = { (vc_status)12345, (vc_status)-1,
	                    (vc_status)(VC_ERR_CANCELLED + 1) };
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		assert_int_equal(vc_scene_fail(s, bad[i], NULL, 1, 1, "odd"),
		                 VC_ERR_MISUSE);
		assert_int_equal(e->status, VC_ERR_MISUSE);
		assert_string_equal(e->message, "odd");
	}
	/* every known one as given */
	for (int k = VC_OK; k <= VC_ERR_CANCELLED; k++) {
		assert_int_equal(vc_scene_fail(s, (vc_status)k, NULL, 1, 1, NULL), k);
		assert_int_equal(e->status, k);
	}
	vc_scene_destroy(s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_pixel_ray_domain),
		cmocka_unit_test(test_scene_fail_ranges),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
