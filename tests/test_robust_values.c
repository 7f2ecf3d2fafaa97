/*
 * test_robust_values.c - values that slipped through and values refused
 * wrongly (issue 10, items 3 and 4).
 *
 * Overflow: coordinates and sizes beyond 1e100, and derived values that
 * overflow (a length, a reciprocal radius, a primitive moved by large
 * transforms), are refused with VC_ERR_RANGE, by the builder where the
 * value is given (so the scene language reports its place), by compile
 * where only the product of transforms shows it; before, they compiled to
 * bounds "0 0 0 1" and an empty picture.
 */
#include <float.h>
#include <string.h>

#include "internal.h"
#include "quadric.h"
#include "testutil.h"
#include "vec.h"

static const double O[3] = { 0, 0, 0 }, Z[3] = { 0, 0, 1 };

static void test_builder_overflow(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	vc_solid a;
	double far[3] = { 0, 0, 1e160 };
	assert_int_equal(vc_cylinder(s, O, far, 1, &a), VC_ERR_RANGE);
	assert_int_equal(vc_cylinder(s, far, Z, 1, &a), VC_ERR_RANGE);
	assert_int_equal(vc_sphere(s, O, 1.7976931348623157e308, &a), VC_ERR_RANGE);
	assert_int_equal(vc_sphere(s, far, 1, &a), VC_ERR_RANGE);
	assert_int_equal(vc_sphere(s, O, 1e101, &a), VC_ERR_RANGE);
	double lo[3] = { -1e300, -1e300, -1e300 }, hi[3] = { 1e300, 1e300, 1e300 };
	assert_int_equal(vc_box(s, lo, hi, &a), VC_ERR_RANGE);
	assert_int_equal(vc_cone(s, O, Z, 1e300, 0, &a), VC_ERR_RANGE);
	assert_int_equal(vc_cone(s, O, Z, 0, 1e300, &a), VC_ERR_RANGE);
	/* reciprocals that overflow: a radius or a length below 1/DBL_MAX */
	assert_int_equal(vc_sphere(s, O, 1e-310, &a), VC_ERR_RANGE);
	double tiny[3] = { 0, 0, 1e-320 };
	assert_int_equal(vc_cylinder(s, O, tiny, 1, &a), VC_ERR_RANGE);
	double shortz[3] = { 0, 0, 1e-250 };
	assert_int_equal(vc_cone(s, O, shortz, 1e90, 0, &a), VC_ERR_RANGE);
	/* a plane beyond 1e100 of the origin */
	double n[3] = { 1e-300, 0, 0 };
	assert_int_equal(vc_halfspace(s, n, 1, &a), VC_ERR_RANGE);
	/* the edge of the range is accepted */
	double edge[3] = { 0, 0, 5e99 };
	assert_int_equal(vc_sphere(s, edge, 1e99, &a), VC_OK);
	assert_int_equal(vc_sphere(s, O, 1e-300, &a), VC_OK);
	vc_scene_destroy(s);
}

/* The scene language reports the builder's error with its place. */
static void test_parser_place(void **state)
{
	(void)state;
	static const char *const texts[] = {
		"object cylinder { from 0 0 1e160 }\n",
		"object sphere { radius 1.7976931348623157e308 }\n",
		"object box { min -1e300 -1e300 -1e300 max 1e300 1e300 1e300 }\n",
		"object cone { radius 1e300 0 }\n",
	};
	for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++) {
		vc_scene *s = vc_scene_new();
		assert_int_equal(vc_scene_parse(s, texts[i], strlen(texts[i]), "x.scn"),
		                 VC_ERR_RANGE);
		const vc_error *e = vc_scene_error(s);
		assert_int_equal(e->line, 1);
		assert_true(e->col >= 8);
		assert_string_equal(e->file, "x.scn");
		vc_scene_destroy(s);
	}
}

/* Products of transforms that overflow are refused by compile. */
static void test_compile_overflow(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	vc_solid a, b, c;
	double lo[3] = { 1e90, 1e90, 1e90 }, hi[3] = { 2e90, 2e90, 2e90 };
	double k[3] = { 1e90, 1e90, 1e90 };
	assert_int_equal(vc_box(s, lo, hi, &a), VC_OK);
	assert_int_equal(vc_scale(s, a, k, &b), VC_OK);
	assert_int_equal(vc_object(s, b, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_ERR_RANGE);
	vc_scene_destroy(s);
	/* a cylinder stretched beyond every range by nested scales, whose
	 * product overflows (1e400) or not (1e200) */
	for (int n = 2; n <= 4; n += 2) {
		s = vc_scene_new();
		double big[3] = { 1e100, 1e100, 1e100 };
		assert_int_equal(vc_cylinder(s, O, Z, 1, &a), VC_OK);
		for (int i = 0; i < n; i++) {
			assert_int_equal(vc_scale(s, a, big, &c), VC_OK);
			a = c;
		}
		assert_int_equal(vc_object(s, a, VC_NO_MATERIAL), VC_OK);
		assert_int_equal(vc_scene_compile(s), VC_ERR_RANGE);
		vc_scene_destroy(s);
	}
	(void)b;
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_builder_overflow),
		cmocka_unit_test(test_parser_place),
		cmocka_unit_test(test_compile_overflow),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
