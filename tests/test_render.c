/*
 * test_render.c - the camera and the render driver: the pixel-ray mapping
 * documented in camera.c recomputed here for several pixels and image
 * shapes; a head-on sphere's centre pixel (depth, normal, ID) and its
 * background pixels; byte-identical output and identical counters at any
 * thread count and tile size; misuse; and the Lambert shading of one pixel
 * against the hand-computed value, with several lights, the headlight, and
 * shadows.
 */
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vec.h"
#include "vecino.h"

#define PI 3.14159265358979323846

/* ---- fixtures ------------------------------------------------------------ */

typedef struct image {
	vc_framebuffer fb;
} image;

static void image_new(image *im, int w, int h)
{
	tu_fb_new(&im->fb, w, h);
}

static void image_free(image *im)
{
	tu_fb_free(&im->fb);
}

static bool image_same(const image *a, const image *b)
{
	return tu_fb_differ(&a->fb, &b->fb) == 0;
}

static vc_solid sphere(vc_scene *s, double x, double y, double z, double r)
{
	double c[3] = { x, y, z };
	vc_solid a;
	assert_int_equal(vc_sphere(s, c, r, &a), VC_OK);
	return a;
}

static void camera(vc_scene *s, double ex, double ey, double ez, double tx,
                   double ty, double tz, double ux, double uy, double uz,
                   double fov)
{
	double e[3] = { ex, ey, ez }, t[3] = { tx, ty, tz }, u[3] = { ux, uy, uz };
	assert_int_equal(vc_set_camera(s, e, t, u, fov), VC_OK);
}

/* ---- the pixel-ray mapping ------------------------------------------------ */

/* camera.c: w = normalize(target - eye), u = normalize(w x up), v = u x w,
 * h = tan(fov / 2), a = W / H; pixel (x, y) looks along
 * normalize(w + sx u + sy v), sx = (2 (x + 0.5) / W - 1) h a,
 * sy = (1 - 2 (y + 0.5) / H) h. */
static void expected_ray(const double eye[3], const double target[3],
                         const double up[3], double fov, int W, int H,
                         double x, double y, double d[3])
{
	double w[3], u[3], v[3];
	v3_sub(w, target, eye);
	v3_normalize(w);
	v3_cross(u, w, up);
	v3_normalize(u);
	v3_cross(v, u, w);
	double h = tan(fov / 2 * PI / 180), a = (double)W / H;
	double sx = (2 * (x + 0.5) / W - 1) * h * a;
	double sy = (1 - 2 * (y + 0.5) / H) * h;
	for (int i = 0; i < 3; i++)
		d[i] = w[i] + sx * u[i] + sy * v[i];
	v3_normalize(d);
}

static void check_mapping(vc_scene *s, const double eye[3],
                          const double target[3], const double up[3],
                          double fov, int W, int H)
{
	const double px[][2] = {
		{ 0, 0 }, { W - 1, 0 }, { 0, H - 1 }, { W - 1, H - 1 },
		{ W / 2, H / 2 }, { 17, 3 }, { 2.25, 7.5 }, { -0.5, -0.5 },
		{ W - 0.5, H - 0.5 }, { W / 3.0, H * 0.8 },
	};
	for (size_t k = 0; k < sizeof px / sizeof px[0]; k++) {
		double o[3], d[3], want[3];
		assert_int_equal(vc_pixel_ray(s, px[k][0], px[k][1], o, d), VC_OK);
		expected_ray(eye, target, up, fov, W, H, px[k][0], px[k][1], want);
		for (int i = 0; i < 3; i++) {
			assert_near(o[i], eye[i], 0);
			assert_near(d[i], want[i], 1e-14);
		}
		assert_near(v3_len(d), 1, 1e-15);
	}
}

static void test_pixel_ray_mapping(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	double eye[3] = { 1, 2, 3 }, target[3] = { 4, -1, 5 }, up[3] = { 0, 0, 1 };
	assert_int_equal(vc_object(s, sphere(s, 4, -1, 5, 1), VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_set_camera(s, eye, target, up, 50), VC_OK);
	assert_int_equal(vc_set_image(s, 160, 90), VC_OK);
	double o[3], d[3];
	assert_int_equal(vc_pixel_ray(s, 0, 0, o, d), VC_ERR_MISUSE);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	check_mapping(s, eye, target, up, 50, 160, 90);
	/* settings may change after compile: a tall image, another camera */
	assert_int_equal(vc_set_image(s, 90, 160), VC_OK);
	check_mapping(s, eye, target, up, 50, 90, 160);
	double e2[3] = { -3, 0, 0 }, t2[3] = { 0, 0, 0 }, u2[3] = { 0, 1, 1 };
	assert_int_equal(vc_set_camera(s, e2, t2, u2, 90), VC_OK);
	assert_int_equal(vc_set_image(s, 7, 5), VC_OK);
	check_mapping(s, e2, t2, u2, 90, 7, 5);
	/* a non-unit up changes nothing */
	double u3[3] = { 0, 5, 5 };
	assert_int_equal(vc_set_camera(s, e2, t2, u3, 90), VC_OK);
	check_mapping(s, e2, t2, u2, 90, 7, 5);
	vc_scene_destroy(s);
}

/* Hand-worked geometry of the mapping: looking down -z from (0, 0, 10)
 * with y up, the top edge's middle is fov / 2 above the axis, the left
 * edge's middle atan(h a) to the left, and pixel (0, 0) is up-left. */
static void test_pixel_ray_geometry(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	assert_int_equal(vc_object(s, sphere(s, 0, 0, 0, 1), VC_NO_MATERIAL), VC_OK);
	camera(s, 0, 0, 10, 0, 0, 0, 0, 1, 0, 60);
	assert_int_equal(vc_set_image(s, 40, 20), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	double o[3], d[3];
	/* w = (0, 0, -1), u = w x up = (1, 0, 0), v = (0, 1, 0) */
	assert_int_equal(vc_pixel_ray(s, 19.5, -0.5, o, d), VC_OK);
	assert_near(d[0], 0, 1e-15);
	assert_near(d[1], sin(PI / 6), 1e-15);
	assert_near(d[2], -cos(PI / 6), 1e-15);
	assert_int_equal(vc_pixel_ray(s, -0.5, 9.5, o, d), VC_OK);
	double ang = atan(tan(PI / 6) * 2);
	assert_near(d[0], -sin(ang), 1e-15);
	assert_near(d[1], 0, 1e-15);
	assert_near(d[2], -cos(ang), 1e-15);
	assert_int_equal(vc_pixel_ray(s, 0, 0, o, d), VC_OK);
	assert_true(d[0] < 0 && d[1] > 0 && d[2] < 0);
	/* mirror pixels mirror the ray */
	double d2[3];
	assert_int_equal(vc_pixel_ray(s, 39, 19, o, d2), VC_OK);
	assert_near(d2[0], -d[0], 1e-15);
	assert_near(d2[1], -d[1], 1e-15);
	assert_near(d2[2], d[2], 1e-15);
	/* the image centre is the view direction */
	assert_int_equal(vc_pixel_ray(s, 19.5, 9.5, o, d), VC_OK);
	assert_near(d[0], 0, 0);
	assert_near(d[1], 0, 0);
	assert_near(d[2], -1, 0);
	vc_scene_destroy(s);
}

/* A 1x1 image's only ray is the view direction. */
static void test_one_pixel_ray(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	assert_int_equal(vc_object(s, sphere(s, 0, 0, 0, 1), VC_NO_MATERIAL), VC_OK);
	camera(s, 1, -2, 3, 4, 5, -6, 0, 0, 1, 35);
	assert_int_equal(vc_set_image(s, 1, 1), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	double o[3], d[3], w[3] = { 3, 7, -9 };
	v3_normalize(w);
	assert_int_equal(vc_pixel_ray(s, 0, 0, o, d), VC_OK);
	for (int i = 0; i < 3; i++)
		assert_near(d[i], w[i], 1e-15);
	assert_near(o[0], 1, 0);
	assert_near(o[1], -2, 0);
	assert_near(o[2], 3, 0);
	/* and it renders: the ray passes 1.9 from the centre, a miss */
	image im;
	image_new(&im, 1, 1);
	assert_int_equal(vc_render(s, NULL, &im.fb, NULL), VC_OK);
	assert_int_equal(im.fb.id[0], -1);
	image_free(&im);
	vc_scene_destroy(s);
}

/* ---- a sphere seen head-on -------------------------------------------------- */

static void test_sphere_head_on(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	assert_int_equal(vc_object(s, sphere(s, 0, 0, 0, 1), VC_NO_MATERIAL), VC_OK);
	camera(s, 0, -5, 0, 0, 0, 0, 0, 0, 1, 40);
	assert_int_equal(vc_set_image(s, 31, 31), VC_OK);
	double bg[3] = { 0.25, 0.5, 0.75 };
	assert_int_equal(vc_set_background(s, bg), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	image im;
	image_new(&im, 31, 31);
	vc_stats st;
	assert_int_equal(vc_render(s, NULL, &im.fb, &st), VC_OK);
	size_t c = 15 * 31 + 15;
	/* depth: eye distance minus radius */
	assert_near(im.fb.depth[c], 4, 1e-6);
	/* the normal points back at the eye */
	assert_near(im.fb.normal[3 * c + 0], 0, 1e-6);
	assert_near(im.fb.normal[3 * c + 1], -1, 1e-6);
	assert_near(im.fb.normal[3 * c + 2], 0, 1e-6);
	assert_int_equal(im.fb.id[c], 0);
	assert_near(im.fb.rgba[4 * c + 3], 1, 0);
	/* the four corners miss */
	const size_t corners[4] = { 0, 30, 30 * 31, 31 * 31 - 1 };
	for (int k = 0; k < 4; k++) {
		size_t i = corners[k];
		assert_int_equal(im.fb.id[i], -1);
		assert_true(isinf(im.fb.depth[i]) && im.fb.depth[i] > 0);
		for (int j = 0; j < 3; j++) {
			assert_near(im.fb.normal[3 * i + j], 0, 0);
			assert_near(im.fb.rgba[4 * i + j], (float)bg[j], 0);
		}
		assert_near(im.fb.rgba[4 * i + 3], 1, 0);
	}
	/* every pixel agrees with the analytic sphere: hit iff the ray passes
	 * within 1 of the centre, depth from the near root, unit normal */
	int hits = 0;
	for (int y = 0; y < 31; y++)
		for (int x = 0; x < 31; x++) {
			double o[3], d[3];
			assert_int_equal(vc_pixel_ray(s, x, y, o, d), VC_OK);
			double b = v3_dot(o, d), cc = v3_dot(o, o) - 1, disc = b * b - cc;
			size_t i = (size_t)y * 31 + (size_t)x;
			if (fabs(disc) < 1e-6)
				continue;
			if (disc < 0) {
				assert_int_equal(im.fb.id[i], -1);
				continue;
			}
			hits++;
			double t = -b - sqrt(disc);
			assert_int_equal(im.fb.id[i], 0);
			assert_near(im.fb.depth[i], t, 1e-5);
			double n[3] = { im.fb.normal[3 * i], im.fb.normal[3 * i + 1],
			                im.fb.normal[3 * i + 2] };
			assert_near(v3_len(n), 1, 1e-6);
			for (int j = 0; j < 3; j++)
				assert_near(n[j], o[j] + t * d[j], 1e-5);
		}
	assert_true(hits > 100);
	assert_int_equal(st.pixels, 31 * 31);
	/* the default: a ray for every pixel but those of blocks whose
	 * pruned tree is empty or whose rays are proved to miss */
	uint64_t pruned = 0;
	for (int l = 0; l <= st.levels; l++)
		pruned += st.level[l].pruned_background +
		          st.level[l].block_background;
	assert_int_equal(st.rays + pruned, 31 * 31);
	assert_int_equal(st.shadow_rays, 0);
	assert_true(st.surface_tests > 0 && st.inclusion_tests > 0);
	/* AOVs are optional: rgba alone gives the same colours */
	image rgba_only;
	image_new(&rgba_only, 31, 31);
	vc_framebuffer fb = { 31, 31, rgba_only.fb.rgba, NULL, NULL, NULL };
	assert_int_equal(vc_render(s, NULL, &fb, NULL), VC_OK);
	assert_memory_equal(fb.rgba, im.fb.rgba, 31 * 31 * 4 * sizeof(float));
	image_free(&rgba_only);
	image_free(&im);
	vc_scene_destroy(s);
}

/* ---- determinism ---------------------------------------------------------- */

/* A scene with a bit of everything: a hollow ball opened by a hole, a box
 * minus a cylinder, a cone, a half-space floor; two lights and shadows. */
static vc_scene *busy_scene(int w, int h)
{
	vc_scene *s = vc_scene_new();
	vc_solid a, b, c;
	double col[3] = { 0.9, 0.4, 0.2 };
	vc_material m;
	assert_int_equal(vc_material_new(s, col, 0.3, 0.8, &m), VC_OK);
	assert_int_equal(vc_csg(s, VC_DIFFERENCE, sphere(s, 0, 0, 1, 1),
	                        sphere(s, 0, 0, 1, 0.8), &a), VC_OK);
	double f[3] = { 0, -2, 1 }, t[3] = { 0, 0, 1 };
	assert_int_equal(vc_cylinder(s, f, t, 0.4, &b), VC_OK);
	assert_int_equal(vc_csg(s, VC_DIFFERENCE, a, b, &c), VC_OK);
	assert_int_equal(vc_object(s, c, m), VC_OK);
	double lo[3] = { 1.5, -0.5, 0 }, hi[3] = { 2.5, 0.5, 1 };
	assert_int_equal(vc_box(s, lo, hi, &a), VC_OK);
	double f2[3] = { 2, -1, 0.5 }, t2[3] = { 2, 1, 0.5 };
	assert_int_equal(vc_cylinder(s, f2, t2, 0.3, &b), VC_OK);
	assert_int_equal(vc_csg(s, VC_DIFFERENCE, a, b, &c), VC_OK);
	assert_int_equal(vc_object(s, c, VC_NO_MATERIAL), VC_OK);
	double f3[3] = { -2, 0, 0 }, t3[3] = { -2, 0, 1.5 };
	assert_int_equal(vc_cone(s, f3, t3, 0.7, 0, &a), VC_OK);
	assert_int_equal(vc_object(s, a, m), VC_OK);
	double n[3] = { 0, 0, 1 };   /* the floor z <= 0, cut to a slab */
	double lo4[3] = { -4, -4, -1 }, hi4[3] = { 4, 4, 0 };
	assert_int_equal(vc_halfspace(s, n, 0, &a), VC_OK);
	assert_int_equal(vc_box(s, lo4, hi4, &b), VC_OK);
	assert_int_equal(vc_csg(s, VC_INTERSECTION, a, b, &c), VC_OK);
	assert_int_equal(vc_object(s, c, VC_NO_MATERIAL), VC_OK);
	double l1[3] = { 4, -5, 6 }, l2[3] = { -5, -2, 3 }, lc[3] = { 1, 1, 1 },
	       lc2[3] = { 0.3, 0.3, 0.5 };
	assert_int_equal(vc_add_light(s, l1, lc), VC_OK);
	assert_int_equal(vc_add_light(s, l2, lc2), VC_OK);
	assert_int_equal(vc_set_shadows(s, 1), VC_OK);
	camera(s, 1, -7, 4, 0, 0, 0.7, 0, 0, 1, 45);
	assert_int_equal(vc_set_image(s, w, h), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	return s;
}

/* An allocator that records the largest block asked for. */
static void *largest_alloc(void *ud, void *ptr, size_t osize, size_t nsize)
{
	(void)osize;
	size_t *big = ud;
	if (nsize == 0) {
		free(ptr);
		return NULL;
	}
	if (nsize > *big)
		*big = nsize;
	return realloc(ptr, nsize);
}

/* A tile larger than the picture costs what the picture needs: scratch
 * is sized by the tile, which is cut to the picture (issue 10, item 6:
 * --tile 65536 on a 64 x 48 image ran out of memory). */
static void test_huge_tile_small_image(void **state)
{
	(void)state;
	size_t big = 0;
	vc_scene *s = vc_scene_new_with_allocator(largest_alloc, &big);
	static const char text[] = "image 64 48\nobject sphere { }\n";
	assert_int_equal(vc_scene_parse(s, text, sizeof text - 1, "t"), VC_OK);
	image im;
	image_new(&im, 64, 48);
	vc_render_options opt;
	vc_render_options_default(&opt);
	opt.tile = 65536;
	vc_stats st;
	big = 0;
	assert_int_equal(vc_render(s, &opt, &im.fb, &st), VC_OK);
	assert_true(st.tile <= 64);
	assert_true(big < (size_t)1 << 20);
	image_free(&im);
	vc_scene_destroy(s);
}

static void test_threads_and_tiles(void **state)
{
	(void)state;
	const int W = 67, H = 45;
	vc_scene *s = busy_scene(W, H);
	image ref, im;
	image_new(&ref, W, H);
	image_new(&im, W, H);
	vc_render_options opt;
	vc_render_options_default(&opt);
	opt.threads = 1;
	opt.tile = 32;
	vc_stats st_ref, st;
	assert_int_equal(vc_render(s, &opt, &ref.fb, &st_ref), VC_OK);
	/* the picture has something in it: several surfaces and background */
	int ids[64] = { 0 }, distinct = 0, bgs = 0;
	for (int i = 0; i < W * H; i++) {
		int32_t id = ref.fb.id[i];
		if (id < 0)
			bgs++;
		else if (id < 64 && !ids[id]++)
			distinct++;
	}
	assert_true(distinct >= 6 && bgs > 50);
	assert_true(st_ref.shadow_rays > 0);
	/* every pixel has its ray, or is background for certain without one */
	uint64_t pruned = 0;
	for (int l = 0; l <= st_ref.levels; l++)
		pruned += st_ref.level[l].pruned_background +
		          st_ref.level[l].block_background;
	assert_int_equal(st_ref.rays + pruned, W * H);
	assert_int_equal(st_ref.threads, 1);

	const int threads[] = { 1, 2, 3 }, tiles[] = { 1, 7, 32, 1000 };
	for (int ti = 0; ti < 4; ti++) {
		vc_stats first;
		memset(&first, 0, sizeof first);
		for (int th = 0; th < 3; th++) {
			opt.threads = threads[th];
			opt.tile = tiles[ti];
			memset(im.fb.rgba, 0x5a, (size_t)W * H * 4 * sizeof(float));
			memset(im.fb.id, 0x5a, (size_t)W * H * sizeof(int32_t));
			assert_int_equal(vc_render(s, &opt, &im.fb, &st), VC_OK);
			if (!image_same(&ref, &im))
				fail_msg("%d threads, tile %d: the image differs", threads[th],
				         tiles[ti]);
			if (th == 0) {
				first = st;
			} else if (st.envelope_tests != first.envelope_tests ||
			           st.surface_tests != first.surface_tests ||
			           st.inclusion_tests != first.inclusion_tests ||
			           st.shadow_rays != first.shadow_rays ||
			           st.rays != first.rays || st.pixels != first.pixels) {
				fail_msg("tile %d: counters at %d threads differ from 1 thread",
				         tiles[ti], threads[th]);
			}
		}
	}
	/* every pixel traced exactly (000) gives the default's picture, bit
	 * for bit, whatever the tiles */
	opt.threads = 2;
	memset(&opt.schedule, 0, sizeof opt.schedule);
	for (int ti = 0; ti < 4; ti++) {
		opt.tile = tiles[ti];
		assert_int_equal(vc_render(s, &opt, &im.fb, &st), VC_OK);
		if (!image_same(&ref, &im))
			fail_msg("000 at tile %d differs from the default", tiles[ti]);
	}
	image_free(&ref);
	image_free(&im);
	vc_scene_destroy(s);
}

/* ---- misuse ---------------------------------------------------------------- */

static void test_render_misuse(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	assert_int_equal(vc_object(s, sphere(s, 0, 0, 0, 1), VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_set_image(s, 8, 6), VC_OK);
	image im;
	image_new(&im, 8, 6);
	/* not compiled yet */
	assert_int_equal(vc_render(s, NULL, &im.fb, NULL), VC_ERR_MISUSE);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	assert_int_equal(vc_render(s, NULL, &im.fb, NULL), VC_OK);
	/* wrong sizes, either way */
	vc_framebuffer fb = im.fb;
	fb.width = 6;
	fb.height = 8;
	assert_int_equal(vc_render(s, NULL, &fb, NULL), VC_ERR_MISUSE);
	fb.width = 8;
	fb.height = 5;
	assert_int_equal(vc_render(s, NULL, &fb, NULL), VC_ERR_MISUSE);
	fb.width = 9;
	fb.height = 6;
	assert_int_equal(vc_render(s, NULL, &fb, NULL), VC_ERR_MISUSE);
	/* no rgba */
	fb = im.fb;
	fb.rgba = NULL;
	assert_int_equal(vc_render(s, NULL, &fb, NULL), VC_ERR_MISUSE);
	assert_int_equal(vc_render(s, NULL, NULL, NULL), VC_ERR_MISUSE);
	assert_int_equal(vc_render(NULL, NULL, &im.fb, NULL), VC_ERR_MISUSE);
	/* the image size may change after compile: then the old buffer is
	 * the wrong size */
	assert_int_equal(vc_set_image(s, 4, 3), VC_OK);
	assert_int_equal(vc_render(s, NULL, &im.fb, NULL), VC_ERR_MISUSE);
	double o[3], d[3];
	assert_int_equal(vc_pixel_ray(NULL, 0, 0, o, d), VC_ERR_MISUSE);
	assert_int_equal(vc_pixel_ray(s, 0, 0, NULL, d), VC_ERR_MISUSE);
	assert_int_equal(vc_pixel_ray(s, 0, 0, o, NULL), VC_ERR_MISUSE);
	image_free(&im);
	vc_scene_destroy(s);
}

/* ---- shading ----------------------------------------------------------------- */

/* The centre pixel of a unit sphere seen from (0, -5, 0): p = (0, -1, 0),
 * N = (0, -1, 0). */
static void centre_rgb(vc_scene *s, int shadows, float rgb[3])
{
	image im;
	image_new(&im, 31, 31);
	vc_render_options opt;
	vc_render_options_default(&opt);
	opt.shadows = shadows;
	assert_int_equal(vc_render(s, &opt, &im.fb, NULL), VC_OK);
	size_t c = 15 * 31 + 15;
	assert_int_equal(im.fb.id[c], 0);
	for (int i = 0; i < 3; i++)
		rgb[i] = im.fb.rgba[4 * c + i];
	image_free(&im);
}

static vc_scene *lit_sphere(const double color[3], double ka, double kd,
                            double ambient)
{
	vc_scene *s = vc_scene_new();
	vc_material m;
	assert_int_equal(vc_material_new(s, color, ka, kd, &m), VC_OK);
	assert_int_equal(vc_object(s, sphere(s, 0, 0, 0, 1), m), VC_OK);
	camera(s, 0, -5, 0, 0, 0, 0, 0, 0, 1, 40);
	assert_int_equal(vc_set_image(s, 31, 31), VC_OK);
	assert_int_equal(vc_set_ambient(s, ambient), VC_OK);
	return s;
}

static void test_lambert(void **state)
{
	(void)state;
	const double alb[3] = { 0.9, 0.5, 0.2 }, ka = 0.3, kd = 0.7, amb = 0.25;
	float rgb[3];

	/* one light at (3, -4, 5): L = (3, -3, 5) / sqrt(43), N.L = 3 / sqrt(43) */
	vc_scene *s = lit_sphere(alb, ka, kd, amb);
	double l1[3] = { 3, -4, 5 }, c1[3] = { 1, 0.8, 0.6 };
	assert_int_equal(vc_add_light(s, l1, c1), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	centre_rgb(s, -1, rgb);
	double ndl = 3 / sqrt(43);
	for (int i = 0; i < 3; i++)
		assert_near(rgb[i], amb * ka * alb[i] + kd * ndl * alb[i] * c1[i], 1e-6);
	vc_scene_destroy(s);

	/* a second light at (-3, -4, 0): N.L = 3 / sqrt(18), added */
	s = lit_sphere(alb, ka, kd, amb);
	double l2[3] = { -3, -4, 0 }, c2[3] = { 0.5, 0.25, 2 };
	assert_int_equal(vc_add_light(s, l1, c1), VC_OK);
	assert_int_equal(vc_add_light(s, l2, c2), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	centre_rgb(s, -1, rgb);
	double ndl2 = 3 / sqrt(18);
	for (int i = 0; i < 3; i++)
		assert_near(rgb[i], amb * ka * alb[i] + kd * ndl * alb[i] * c1[i] +
		                    kd * ndl2 * alb[i] * c2[i], 1e-6);
	vc_scene_destroy(s);

	/* a light behind the sphere: N.L < 0, ambient only */
	s = lit_sphere(alb, ka, kd, amb);
	double l3[3] = { 0, 5, 0.5 };
	assert_int_equal(vc_add_light(s, l3, c1), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	centre_rgb(s, -1, rgb);
	for (int i = 0; i < 3; i++)
		assert_near(rgb[i], amb * ka * alb[i], 1e-7);
	vc_scene_destroy(s);

	/* no light: the headlight at the eye, white, N.L = 1 */
	s = lit_sphere(alb, ka, kd, amb);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	centre_rgb(s, -1, rgb);
	for (int i = 0; i < 3; i++)
		assert_near(rgb[i], amb * ka * alb[i] + kd * alb[i], 1e-6);
	vc_scene_destroy(s);

	/* the default material: grey 0.8, ambient and diffuse factors 1; the
	 * default scene ambient 0.1 */
	s = vc_scene_new();
	assert_int_equal(vc_object(s, sphere(s, 0, 0, 0, 1), VC_NO_MATERIAL), VC_OK);
	camera(s, 0, -5, 0, 0, 0, 0, 0, 0, 1, 40);
	assert_int_equal(vc_set_image(s, 31, 31), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	centre_rgb(s, -1, rgb);
	for (int i = 0; i < 3; i++)
		assert_near(rgb[i], 0.1 * 0.8 + 0.8, 1e-6);
	vc_scene_destroy(s);
}

/* A small ball between the light and the lit point: shadowed only with
 * shadows on (by the scene or by the options). */
static void test_shadow(void **state)
{
	(void)state;
	const double alb[3] = { 0.9, 0.5, 0.2 }, ka = 0.3, kd = 0.7, amb = 0.25;
	float rgb[3];
	vc_scene *s = lit_sphere(alb, ka, kd, amb);
	/* the light at (6, -6, 0): L = (6, -5, 0) / sqrt(61), N.L = 5 / sqrt(61);
	 * the blocker halfway, at (3, -3.5, 0), off the view ray */
	double l[3] = { 6, -6, 0 }, c[3] = { 1, 1, 1 };
	assert_int_equal(vc_add_light(s, l, c), VC_OK);
	assert_int_equal(vc_object(s, sphere(s, 3, -3.5, 0, 0.5), VC_NO_MATERIAL),
	                 VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	double lit = kd * 5 / sqrt(61);
	centre_rgb(s, -1, rgb);            /* the scene says: off */
	for (int i = 0; i < 3; i++)
		assert_near(rgb[i], (amb * ka + lit) * alb[i], 1e-6);
	centre_rgb(s, 1, rgb);             /* on by the options */
	for (int i = 0; i < 3; i++)
		assert_near(rgb[i], amb * ka * alb[i], 1e-7);
	centre_rgb(s, 0, rgb);
	for (int i = 0; i < 3; i++)
		assert_near(rgb[i], (amb * ka + lit) * alb[i], 1e-6);
	vc_scene_destroy(s);

	/* on by the scene */
	s = lit_sphere(alb, ka, kd, amb);
	assert_int_equal(vc_add_light(s, l, c), VC_OK);
	assert_int_equal(vc_object(s, sphere(s, 3, -3.5, 0, 0.5), VC_NO_MATERIAL),
	                 VC_OK);
	assert_int_equal(vc_set_shadows(s, 1), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	centre_rgb(s, -1, rgb);
	for (int i = 0; i < 3; i++)
		assert_near(rgb[i], amb * ka * alb[i], 1e-7);
	/* the blocker moved out of the way would light it: check the shadow
	 * ray count instead, one per pixel that faces the light */
	image im;
	image_new(&im, 31, 31);
	vc_stats st;
	assert_int_equal(vc_render(s, NULL, &im.fb, &st), VC_OK);
	assert_true(st.shadow_rays > 0);
	assert_true(st.shadow_rays <= 31 * 31);
	image_free(&im);

	/* the exact default proves most of the blocker's shadow dark without
	 * a ray, to 000's picture; 000 and a render without shadows try no
	 * such proof */
	image a, b;
	assert_int_equal(vc_set_image(s, 64, 64), VC_OK);
	image_new(&a, 64, 64);
	image_new(&b, 64, 64);
	vc_render_options o;
	vc_render_options_default(&o);
	vc_stats sa, sb;
	assert_int_equal(vc_render(s, &o, &a.fb, &sa), VC_OK);
	memset(&o.schedule, 0, sizeof o.schedule);
	assert_int_equal(vc_render(s, &o, &b.fb, &sb), VC_OK);
	assert_true(image_same(&a, &b));
	assert_true(sa.shadow_dark > 0 && sa.shadow_dark <= sa.dark_tests);
	assert_true(sb.shadow_rays > 0);
	assert_int_equal(sb.shadow_dark, 0);
	assert_int_equal(sb.dark_tests, 0);
	vc_render_options_default(&o);
	o.shadows = 0;
	assert_int_equal(vc_render(s, &o, &a.fb, &sa), VC_OK);
	assert_int_equal(sa.shadow_rays + sa.shadow_dark + sa.dark_tests, 0);
	image_free(&a);
	image_free(&b);
	vc_scene_destroy(s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_pixel_ray_mapping),
		cmocka_unit_test(test_pixel_ray_geometry),
		cmocka_unit_test(test_one_pixel_ray),
		cmocka_unit_test(test_sphere_head_on),
		cmocka_unit_test(test_threads_and_tiles),
		cmocka_unit_test(test_huge_tile_small_image),
		cmocka_unit_test(test_render_misuse),
		cmocka_unit_test(test_lambert),
		cmocka_unit_test(test_shadow),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
