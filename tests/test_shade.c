/* test_shade.c - which material a face takes. */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#include "vecino.h"

/* A box standing on a floor shares the floor's plane (the surfaces are
 * merged); the floor must keep its own colour away from the box whatever
 * the declaration order. */
static void merged_face_keeps_its_material(void **state)
{
	(void)state;
	static const char *texts[2] = {
		"object box { min -1 -1 0 max 1 1 1 } { color 0.9 0.1 0.1 }\n"
		"object plane { normal 0 0 1 offset 0 } { color 0.2 0.2 0.9 }\n",
		"object plane { normal 0 0 1 offset 0 } { color 0.2 0.2 0.9 }\n"
		"object box { min -1 -1 0 max 1 1 1 } { color 0.9 0.1 0.1 }\n",
	};
	for (int k = 0; k < 2; k++) {
		vc_scene *s = vc_scene_new();
		assert_int_equal(vc_scene_parse(s, texts[k], strlen(texts[k]), "t"), VC_OK);
		vc_info in;
		assert_int_equal(vc_scene_info(s, &in), VC_OK);
		assert_int_equal(in.distinct_surfaces, in.surfaces - 1);
		assert_int_equal(vc_set_image(s, 80, 60), VC_OK);
		float rgba[80 * 60 * 4];
		vc_framebuffer fb = { 80, 60, rgba, NULL, NULL, NULL };
		assert_int_equal(vc_render(s, NULL, &fb, NULL), VC_OK);
		/* the bottom row shows the floor: blue dominates */
		for (int x = 0; x < 80; x++) {
			const float *px = &rgba[4 * (59 * 80 + x)];
			assert_true(px[2] > px[0]);
		}
		/* the centre shows the box: red dominates */
		const float *c = &rgba[4 * (30 * 80 + 40)];
		assert_true(c[0] > c[2]);
		vc_scene_destroy(s);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(merged_face_keeps_its_material),
	};
	return cmocka_run_group_tests_name("shade", tests, NULL, NULL);
}
