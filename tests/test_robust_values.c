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
 *
 * Conditioning judged relatively: a far eye, a tiny up or plane normal, a
 * sphere scaled by 1e-100, a diagonal of 1e300 and a shear of 1e200 with
 * determinant 1 are all accepted; truly singular maps are still refused.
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

static void test_camera_relative(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	vc_solid a;
	assert_int_equal(vc_sphere(s, O, 1, &a), VC_OK);
	assert_int_equal(vc_object(s, a, VC_NO_MATERIAL), VC_OK);
	double e1[3] = { 1e300, -5, 0 }, e2[3] = { 1e155, 0, 0 };
	assert_int_equal(vc_set_camera(s, e1, O, Z, 40), VC_OK);
	assert_int_equal(vc_set_camera(s, e2, O, Z, 40), VC_OK);
	double up[3] = { 0, 0, 1e-300 }, eye[3] = { 5, -5, 2 };
	assert_int_equal(vc_set_camera(s, eye, O, up, 40), VC_OK);
	/* a tiny view direction is a direction too */
	double near[3] = { 1e-300, 0, 0 };
	assert_int_equal(vc_set_camera(s, near, O, Z, 40), VC_OK);
	/* still refused: parallel, zero, the same point, overflowing */
	double par[3] = { 1e-300, 0, 0 }, zero[3] = { 0, 0, 0 };
	assert_int_equal(vc_set_camera(s, eye, O, zero, 40), VC_ERR_RANGE);
	assert_int_equal(vc_set_camera(s, O, O, Z, 40), VC_ERR_RANGE);
	double ez[3] = { 0, 0, 7 };
	assert_int_equal(vc_set_camera(s, ez, O, Z, 40), VC_ERR_RANGE);
	assert_int_equal(vc_set_camera(s, near, O, par, 40), VC_ERR_RANGE);
	double hi[3] = { 1.5e308, 0, 0 }, lo[3] = { -1.5e308, 0, 0 };
	assert_int_equal(vc_set_camera(s, hi, lo, Z, 40), VC_ERR_RANGE);
	/* the camera in effect is unit and right-handed after the far eye */
	assert_int_equal(vc_set_camera(s, e2, O, Z, 40), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	double o[3], d[3];
	assert_int_equal(vc_pixel_ray(s, 320, 240, o, d), VC_OK);
	assert_near(d[0], -1, 1e-6);
	vc_scene_destroy(s);
}

static void test_plane_tiny_normal(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	vc_solid a;
	double n[3] = { 1e-300, 0, 0 };
	assert_int_equal(vc_halfspace(s, n, 0, &a), VC_OK);
	double n2[3] = { 1e300, 1e300, 0 };
	vc_solid b;
	assert_int_equal(vc_halfspace(s, n2, 1e300, &b), VC_OK);
	assert_int_equal(vc_object(s, a, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_object(s, b, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	/* x <= 0, and x + y <= 1 */
	double in[3] = { -1, 0, 0 }, out[3] = { 1, 0, 0 }, q[3] = { 0.6, 0.6, 0 };
	assert_true(quad_eval(&s->surf[0], in) < 0);
	assert_true(quad_eval(&s->surf[0], out) > 0);
	assert_near(quad_eval(&s->surf[1], q), 0.2 / sqrt(2.0), 1e-12);
	vc_scene_destroy(s);
}

static void test_transform_conditioning(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	vc_solid a, b;
	assert_int_equal(vc_sphere(s, O, 1, &a), VC_OK);
	double k[3] = { 1e-100, 1e-100, 1e-100 };
	assert_int_equal(vc_scale(s, a, k, &b), VC_OK);
	double diag[12] = { 1e300, 0, 0, 0, 0, 1e300, 0, 0, 0, 0, 1e300, 0 };
	double shear[12] = { 1, 1e200, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
	vc_solid c;
	assert_int_equal(vc_transform(s, a, diag, &c), VC_OK);
	assert_int_equal(vc_transform(s, a, shear, &c), VC_OK);
	double sing[12] = { 1, 2, 0, 0, 2, 4, 0, 0, 0, 0, 1, 0 };
	assert_int_equal(vc_transform(s, a, sing, &c), VC_ERR_RANGE);
	/* squashed by 1e-17 along a direction no axis has: its inverse
	 * cannot be computed to any digit */
	double cs = cos(0.5), sn = sin(0.5);
	double rot[12] = { cs, -sn, 0, 0, sn, cs, 0, 0, 0, 0, 1, 0 };
	double rott[12] = { cs, sn, 0, 0, -sn, cs, 0, 0, 0, 0, 1, 0 };
	double sq[12] = { 1, 0, 0, 0, 0, 1e-17, 0, 0, 0, 0, 1, 0 }, near[12];
	m34_mul(near, sq, rott);
	m34_mul(near, rot, near);
	assert_int_equal(vc_transform(s, a, near, &c), VC_ERR_RANGE);
	/* the tiny sphere compiles and is where it should be */
	assert_int_equal(vc_object(s, b, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	vc_info in;
	assert_int_equal(vc_scene_info(s, &in), VC_OK);
	assert_near(in.radius, 1e-100, 1e-110);
	double p[3] = { 0.5e-100, 0, 0 };
	assert_near(quad_eval(&s->surf[0], p), -0.75, 1e-12);
	vc_scene_destroy(s);
	/* m34_invert itself: exact inverses of the diagonal and the shear */
	double inv[12];
	assert_int_equal(m34_invert(inv, diag), 1);
	for (int i = 0; i < 3; i++)
		assert_near(inv[5 * i], 1e-300, 1e-315);
	assert_int_equal(m34_invert(inv, shear), 1);
	assert_true(inv[0] == 1 && inv[1] == -1e200 && inv[5] == 1 && inv[10] == 1);
	double sc[12] = { 1e-100, 0, 0, 3e-100, 0, 1e-100, 0, 0, 0, 0, 1e-100, 0 };
	assert_int_equal(m34_invert(inv, sc), 1);
	assert_near(inv[0], 1e100, 1e85);
	assert_near(inv[3], -3, 1e-15);
	/* singular in doubles: a volume factor below DBL_MIN */
	double tiny[12] = { 1e-200, 0, 0, 0, 0, 1e-200, 0, 0, 0, 0, 1e-200, 0 };
	assert_int_equal(m34_invert(inv, tiny), 0);
}

/* What compile cannot trace is refused there: a sphere 1e-300 across. */
static void test_compile_too_thin(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	vc_solid a;
	assert_int_equal(vc_sphere(s, O, 1e-300, &a), VC_OK);
	assert_int_equal(vc_object(s, a, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_ERR_RANGE);
	vc_scene_destroy(s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_builder_overflow),
		cmocka_unit_test(test_parser_place),
		cmocka_unit_test(test_compile_overflow),
		cmocka_unit_test(test_camera_relative),
		cmocka_unit_test(test_plane_tiny_normal),
		cmocka_unit_test(test_transform_conditioning),
		cmocka_unit_test(test_compile_too_thin),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
