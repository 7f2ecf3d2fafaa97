/*
 * test_aa.c - anti-aliasing by doubling below the pixel (src/aa.c): the
 * coverage of an edge against the analytic area and against the uniform
 * N x N grid, worked out here from vc_pixel_ray(); a pole narrower than
 * a pixel found wherever the uniform grid finds it, over the background
 * (also in the gaps between proved blocks' pixel rays) and (by the
 * guard of the neighbourhood rule) in front of a face; with aa_strict,
 * every pixel's coverage the grid's; the same bytes at 1, 2 and 3
 * threads; --aa 1 the one-ray picture bit for bit; AOVs of the centre
 * ray; samples growing with the edges, not the area.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vecino.h"

static vc_scene *parse(const char *text)
{
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	if (vc_scene_parse(s, text, strlen(text), "<test>"))
		fail_msg("%s", vc_scene_error(s)->message);
	return s;
}

/* A scene file of the source tree (VECINO_SRC, else here). */
static vc_scene *load(const char *rel)
{
	const char *src = getenv("VECINO_SRC");
	char path[4096];
	snprintf(path, sizeof path, "%s/%s", src ? src : ".", rel);
	return tu_load(path);
}

static void render_with(const vc_scene *s, const vc_render_options *o,
                        vc_framebuffer *fb, vc_stats *st)
{
	vc_info in;
	assert_int_equal(vc_scene_info(s, &in), VC_OK);
	tu_fb_new(fb, in.width, in.height);
	vc_status r = vc_render(s, o, fb, st);
	if (r)
		fail_msg("render: %s", vc_status_str(r));
}

static void render(const vc_scene *s, int aa, int uniform, int filter,
                   int threads, vc_framebuffer *fb, vc_stats *st)
{
	vc_render_options o;
	vc_render_options_default(&o);
	o.aa = aa;
	o.aa_uniform = uniform;
	o.aa_filter = filter;
	o.threads = threads;
	render_with(s, &o, fb, st);
}

/* Sample i of n along a pixel, from its centre. */
static double pos(int i, int n)
{
	return (i + 0.5) / n - 0.5;
}

/* The world x at which the ray through image point (u, v) meets the
 * plane y = py (the camera looks along +y from y = -10). */
static double world_x(const vc_scene *s, double u, double v, double py,
                      double *z)
{
	double o[3], d[3];
	assert_int_equal(vc_pixel_ray(s, u, v, o, d), VC_OK);
	double t = (py - o[1]) / d[1];
	if (z)
		*z = o[2] + t * d[2];
	return o[0] + t * d[0];
}

#define CAMERA "camera { eye 0 -10 0  target 0 0 0  up 0 0 1  fov 40 }\n"

/* A box whose near face y = -1 has its left edge at world x0, turned
 * deg degrees about the view axis (the y axis, through the origin).  For
 * x0 < 0 its side face there looks away from the eye, so that only the
 * face's edge is seen. */
static vc_scene *edge_scene(double x0, double deg)
{
	char text[512];
	snprintf(text, sizeof text,
	         "image 40 30\n" CAMERA "background none\n"
	         "object box { min %.17g -1 -60  max 60 1 60 } { rotate 0 %.17g 0 }\n",
	         x0, deg);
	return parse(text);
}

/* Whether the sample ray through (u, v) hits the turned box's face: the
 * point on y = -1 turned back by -deg has x > x0. */
static int inside_edge(const vc_scene *s, double u, double v, double x0,
                       double deg)
{
	double z, x = world_x(s, u, v, -1, &z);
	const double pi = 3.14159265358979323846;
	double c = cos(deg * pi / 180), sn = sin(deg * pi / 180);
	double xl = x * c - z * sn;
	/* no sample within rounding of the edge: the answer is clear */
	assert_true(fabs(xl - x0) > 1e-9);
	return xl > x0;
}

/* Every pixel's alpha is the fraction of the uniform N x N grid's
 * samples inside the half-plane, exactly. */
static void check_grid_coverage(const vc_scene *s, const vc_framebuffer *fb,
                                int n, double x0, double deg)
{
	for (int y = 0; y < fb->height; y++)
		for (int x = 0; x < fb->width; x++) {
			int k = 0;
			for (int j = 0; j < n; j++)
				for (int i = 0; i < n; i++)
					k += inside_edge(s, x + pos(i, n), y + pos(j, n), x0, deg);
			float want = (float)((double)k / (n * n));
			float got = fb->rgba[4 * ((size_t)y * fb->width + x) + 3];
			if (got != want)
				fail_msg("N %d, %g deg: pixel %d %d alpha %.9g, grid %.9g", n,
				         deg, x, y, got, want);
		}
}

/* A vertical edge at image column ue: within 1/N^2 of the analytic area
 * where ue is 1/(8 N^2) past a line of the sample lattice, and the grid's
 * count for slanted edges. */
static void half_plane_coverage(void **state)
{
	(void)state;
	for (int n = 2; n <= 8; n *= 2)
		for (int m = 0; m <= n; m++) {
			vc_scene *probe = edge_scene(0, 0);
			/* column of the edge: pixel 17's left side, m samples in */
			double ue = 16.5 + (double)m / n + 1.0 / (8.0 * n * n);
			double x0 = world_x(probe, ue, 12, -1, NULL);
			vc_scene_destroy(probe);
			vc_scene *s = edge_scene(x0, 0);
			vc_framebuffer fb;
			vc_stats st;
			render(s, n, 0, VC_FILTER_BOX, 2, &fb, &st);
			for (int y = 0; y < fb.height; y++)
				for (int x = 0; x < fb.width; x++) {
					double area = x + 0.5 - ue;
					area = area < 0 ? 0 : area > 1 ? 1 : area;
					float a = fb.rgba[4 * ((size_t)y * fb.width + x) + 3];
					if (!(fabs(a - area) <= 1.0 / (n * n)))
						fail_msg("N %d m %d: pixel %d %d coverage %.9g, area %.9g",
						         n, m, x, y, a, area);
				}
			check_grid_coverage(s, &fb, n, x0, 0);
			/* the edge pixels only were subdivided: one column */
			assert_true(st.aa_subdivided <= 2 * (uint64_t)fb.height);
			tu_fb_free(&fb);
			vc_scene_destroy(s);
		}
	static const double turn[3] = { 11.25, 30, 63 };
	for (int n = 2; n <= 8; n *= 2)
		for (int k = 0; k < 3; k++) {
			/* left of the eye: the box's side face looks away */
			double x0 = -0.0123456789;
			vc_scene *s = edge_scene(x0, turn[k]);
			vc_framebuffer fb;
			render(s, n, 0, VC_FILTER_BOX, 2, &fb, NULL);
			check_grid_coverage(s, &fb, n, x0, turn[k]);
			tu_fb_free(&fb);
			vc_scene_destroy(s);
		}
}

/* The tent redistributes coverage and keeps it: across a vertical edge
 * (every row alike), each row's alphas add up to the box's. */
static void tent_keeps_coverage(void **state)
{
	(void)state;
	vc_scene *probe = edge_scene(0, 0);
	double x0 = world_x(probe, 16.8, 12, -1, NULL);
	vc_scene_destroy(probe);
	vc_scene *s = edge_scene(x0, 0);
	vc_framebuffer box, tent;
	render(s, 4, 0, VC_FILTER_BOX, 1, &box, NULL);
	render(s, 4, 0, VC_FILTER_TENT, 1, &tent, NULL);
	size_t differ = 0;
	for (int y = 0; y < box.height; y++) {
		double a = 0, b = 0;
		for (int x = 0; x < box.width; x++) {
			size_t i = 4 * ((size_t)y * box.width + x) + 3;
			a += box.rgba[i];
			b += tent.rgba[i];
			differ += box.rgba[i] != tent.rgba[i];
		}
		assert_near(b, a, 1e-4);
	}
	assert_true(differ > 0);  /* and it is another filter */
	tu_fb_free(&box);
	tu_fb_free(&tent);
	vc_scene_destroy(s);
}

/* The scene head plus n vertical poles of radius r pixels through image
 * columns u[] (on the plane y = 0, measured on row v), each with tail
 * after its primitive. */
static vc_scene *poles(const char *head, const double *u, int n, double r,
                       double v, const char *tail)
{
	vc_scene *probe = parse(head);
	double px = world_x(probe, 1, v, 0, NULL) - world_x(probe, 0, v, 0, NULL);
	char text[8192];
	int len = snprintf(text, sizeof text, "%s", head);
	for (int k = 0; k < n; k++) {
		double x = world_x(probe, u[k], v, 0, NULL);
		len += snprintf(text + len, sizeof text - (size_t)len,
		                "object cylinder { from %.17g 0 -40  to %.17g 0 40  "
		                "radius %.17g }%s\n", x, x, r * px, tail);
		assert_true(len < (int)sizeof text);
	}
	vc_scene_destroy(probe);
	return parse(text);
}

/* Poles 0.2 pixel wide at six sub-pixel offsets: the adaptive render's
 * coverage is the uniform grid's in every pixel, bit for bit. */
static void thin_pole(void **state)
{
	(void)state;
	const char *head = "image 48 16\n" CAMERA "background none\n"
	                   "object sphere { center 0 -100 0  radius 1 }\n";
	double u[6];
	for (int k = 0; k < 6; k++)
		u[k] = 4 + 7 * k + k / 6.0;
	vc_scene *s = poles(head, u, 6, 0.1, 8, "");
	vc_framebuffer one;
	render(s, 1, 0, VC_FILTER_BOX, 2, &one, NULL);
	for (int n = 2; n <= 8; n *= 2) {
		vc_framebuffer a, u;
		vc_stats sa, su;
		render(s, n, 0, VC_FILTER_BOX, 2, &a, &sa);
		render(s, n, 1, VC_FILTER_BOX, 2, &u, &su);
		int found = 0, missed_by_one = 0;
		for (size_t i = 0; i < (size_t)a.width * a.height; i++) {
			float aa = a.rgba[4 * i + 3], ua = u.rgba[4 * i + 3];
			if (aa != ua)
				fail_msg("N %d: pixel %zu coverage %.9g, uniform grid %.9g", n,
				         i % (size_t)a.width, aa, ua);
			found += ua > 0;
			missed_by_one += ua > 0 && one.rgba[4 * i + 3] == 0;
		}
		/* 8 samples a side, 1/8 pixel apart, see every pole in every
		 * row, most of them between pixel centres; fewer see some */
		assert_true(found >= (n == 8 ? 6 * a.height : a.height));
		assert_true(missed_by_one >= (n == 8 ? 3 * a.height : 1));
		/* for fewer samples than the uniform grid */
		assert_true(sa.rays < su.rays / 4);
		tu_fb_free(&a);
		tu_fb_free(&u);
	}
	tu_fb_free(&one);
	vc_scene_destroy(s);
}

/* Poles 0.06 pixel wide in the gap between each two 4 x 4 blocks (and
 * 16 x 16 sub-tiles), at every sixteenth of a pixel across it: no pixel
 * ray hits one, but a proof of a block or sub-tile over its pixels' rays
 * alone would take one that its samples see for background.  The
 * adaptive render's coverage is the uniform grid's in every pixel, and
 * that grid sees the poles on its sample lines (N = 8: every other one;
 * 4: one in four; 2: one in eight). */
static void poles_between_blocks(void **state)
{
	(void)state;
	/* a narrow view, so that a pole's width in the image is nearly the
	 * same everywhere */
	const char *head = "image 64 8\n"
	                   "camera { eye 0 -10 0  target 0 0 0  up 0 0 1  fov 5 }\n"
	                   "background none\n"
	                   "object sphere { center 0 -100 0  radius 1 }\n";
	double u[15];
	for (int b = 0; b < 15; b++)
		u[b] = 4 * b + 3 + (b + 1) / 16.0;
	vc_scene *s = poles(head, u, 15, 0.03, 4, "");
	vc_framebuffer one;
	render(s, 1, 0, VC_FILTER_BOX, 2, &one, NULL);
	for (size_t i = 0; i < (size_t)one.width * one.height; i++)
		assert_true(one.rgba[4 * i + 3] == 0);
	for (int n = 2; n <= 8; n *= 2) {
		vc_framebuffer a, u;
		render(s, n, 0, VC_FILTER_BOX, 2, &a, NULL);
		render(s, n, 1, VC_FILTER_BOX, 2, &u, NULL);
		int found = 0;
		for (size_t i = 0; i < (size_t)a.width * a.height; i++) {
			float aa = a.rgba[4 * i + 3], ua = u.rgba[4 * i + 3];
			if (aa != ua)
				fail_msg("N %d: pixel %zu %zu coverage %.9g, uniform grid %.9g",
				         n, i % (size_t)a.width, i / (size_t)a.width, aa, ua);
			found += ua > 0;
		}
		assert_true(found >= n * a.height);
		tu_fb_free(&a);
		tu_fb_free(&u);
	}
	tu_fb_free(&one);
	vc_scene_destroy(s);
}

/* The largest difference of a colour channel between two renders. */
static float max_diff(const vc_framebuffer *a, const vc_framebuffer *b)
{
	float m = 0;
	for (size_t i = 0; i < 4 * (size_t)a->width * a->height; i++)
		if ((i & 3) != 3 && fabsf(a->rgba[i] - b->rgba[i]) > m)
			m = fabsf(a->rgba[i] - b->rgba[i]);
	return m;
}

/* Black poles 0.4 pixel wide between pixel centres, in front of a
 * white wall, with no proofs at all (schedule 000): every wall pixel
 * comes under the neighbourhood rule, and the guard (another object's
 * primitive can meet the pixel) still subdivides those the poles cross,
 * so the render stays near the uniform grid's, which the one-ray render
 * is not. */
static void thin_pole_before_face(void **state)
{
	(void)state;
	const char *head = "image 48 16\n" CAMERA
	                   "light { position 0 -10 0 }\n"
	                   "object plane { normal 0 -1 0  offset -2 } { color 1 1 1 }\n";
	double u[4];
	for (int k = 0; k < 4; k++)
		u[k] = 6.25 + 10 * k;
	vc_scene *s = poles(head, u, 4, 0.2, 8, " { color 0 0 0 }");
	vc_schedule none;
	assert_int_equal(vc_schedule_parse("000", &none), VC_OK);
	vc_framebuffer fb[3];
	vc_stats st[3];
	for (int k = 0; k < 3; k++) {
		vc_render_options o;
		vc_render_options_default(&o);
		o.schedule = none;
		o.aa = k ? 4 : 1;
		o.aa_uniform = k == 2;
		render_with(s, &o, &fb[k], &st[k]);
	}
	/* the one ray misses every pole (0.4 of a black pixel lost) */
	assert_true(max_diff(&fb[0], &fb[2]) > 0.3f);
	assert_true(max_diff(&fb[1], &fb[2]) < 0.02f);
	/* the poles' pixels subdivided (on each row at least the one whose
	 * samples a pole crosses), the wall's kept */
	assert_true(st[1].aa_subdivided >= 4 * 16);
	assert_true(st[1].aa_subdivided < 48 * 16 / 2);
	for (int k = 0; k < 3; k++)
		tu_fb_free(&fb[k]);
	vc_scene_destroy(s);
}

/* aa_strict: only proved pixels keep their ray, so every pixel's
 * coverage is the uniform grid's, bit for bit, on the paper object whose
 * faces the certificate follows worst; without it the neighbourhood rule
 * spares pixels, and the picture stays near. */
static void strict_coverage(void **state)
{
	(void)state;
	vc_scene *s = load("scenes/paper/ansi.scn");
	assert_int_equal(vc_set_image(s, 96, 72), VC_OK);
	vc_framebuffer fb[3];
	vc_stats st[3];
	for (int k = 0; k < 3; k++) {
		vc_render_options o;
		vc_render_options_default(&o);
		o.aa = 4;
		o.transparent = 1;
		o.aa_strict = k == 1;
		o.aa_uniform = k == 2;
		render_with(s, &o, &fb[k], &st[k]);
	}
	for (size_t i = 0; i < (size_t)fb[0].width * fb[0].height; i++)
		if (fb[1].rgba[4 * i + 3] != fb[2].rgba[4 * i + 3])
			fail_msg("strict: pixel %zu coverage %.9g, uniform grid %.9g", i,
			         fb[1].rgba[4 * i + 3], fb[2].rgba[4 * i + 3]);
	assert_true(st[0].aa_subdivided < st[1].aa_subdivided);
	assert_true(max_diff(&fb[0], &fb[2]) < 0.1f);
	for (int k = 0; k < 3; k++)
		tu_fb_free(&fb[k]);
	vc_scene_destroy(s);
}

/* 1, 2 and 3 threads, small tiles, both filters, both backgrounds: the
 * same bytes in every buffer. */
static void threads_same_bytes(void **state)
{
	(void)state;
	vc_scene *s = load("scenes/paper/ansi.scn");
	assert_int_equal(vc_set_image(s, 200, 150), VC_OK);
	for (int f = 0; f < 2; f++)
		for (int tr = 0; tr < 2; tr++) {
			vc_framebuffer fb[3];
			for (int t = 0; t < 3; t++) {
				vc_info in;
				assert_int_equal(vc_scene_info(s, &in), VC_OK);
				tu_fb_new(&fb[t], in.width, in.height);
				vc_render_options o;
				vc_render_options_default(&o);
				o.aa = 4;
				o.aa_filter = f ? VC_FILTER_TENT : VC_FILTER_BOX;
				o.transparent = tr;
				o.threads = t + 1;
				o.tile = 32;
				o.shadows = 1;
				assert_int_equal(vc_render(s, &o, &fb[t], NULL), VC_OK);
			}
			assert_int_equal(tu_fb_differ(&fb[0], &fb[1]), 0);
			assert_int_equal(tu_fb_differ(&fb[0], &fb[2]), 0);
			for (int t = 0; t < 3; t++)
				tu_fb_free(&fb[t]);
		}
	vc_scene_destroy(s);
}

/* --aa 1, whatever the other anti-aliasing options, is the render
 * without them bit for bit; AOVs under --aa 4 are the centre ray's. */
static void aa1_identical(void **state)
{
	(void)state;
	vc_scene *s = load("scenes/bottle.scn");
	assert_int_equal(vc_set_image(s, 160, 120), VC_OK);
	vc_framebuffer plain, one, four;
	vc_stats sp, s1, s4;
	tu_fb_new(&plain, 160, 120);
	assert_int_equal(vc_render(s, NULL, &plain, &sp), VC_OK);
	tu_fb_new(&one, 160, 120);
	vc_render_options o;
	vc_render_options_default(&o);
	o.aa = 1;
	o.aa_filter = VC_FILTER_TENT;
	o.aa_threshold = 0.5;
	assert_int_equal(vc_render(s, &o, &one, &s1), VC_OK);
	assert_int_equal(tu_fb_differ(&plain, &one), 0);
	assert_true(sp.rays == s1.rays && s1.aa_subdivided == 0 && s1.aa == 1);
	render(s, 4, 0, VC_FILTER_BOX, 2, &four, &s4);
	size_t n = 160 * 120, colour = 0;
	for (size_t i = 0; i < n; i++) {
		assert_memory_equal(&four.depth[i], &plain.depth[i], sizeof(float));
		assert_memory_equal(&four.normal[3 * i], &plain.normal[3 * i],
		                    3 * sizeof(float));
		assert_int_equal(four.id[i], plain.id[i]);
		assert_true(four.rgba[4 * i + 3] == 1);  /* an opaque background */
		colour += memcmp(&four.rgba[4 * i], &plain.rgba[4 * i],
		                 3 * sizeof(float)) != 0;
	}
	assert_true(colour > 0 && s4.aa_subdivided > 0);
	tu_fb_free(&plain);
	tu_fb_free(&one);
	tu_fb_free(&four);
	vc_scene_destroy(s);
}

/* Out-of-range options are refused. */
static void bad_options(void **state)
{
	(void)state;
	vc_scene *s = parse("image 8 8\nobject sphere { radius 1 }\n");
	vc_framebuffer fb;
	tu_fb_new(&fb, 8, 8);
	static const int bad_n[5] = { -1, 3, 6, 32, 17 };
	for (int k = 0; k < 5; k++) {
		vc_render_options o;
		vc_render_options_default(&o);
		o.aa = bad_n[k];
		assert_int_equal(vc_render(s, &o, &fb, NULL), VC_ERR_RANGE);
	}
	vc_render_options o;
	vc_render_options_default(&o);
	o.aa = 2;
	o.aa_threshold = -0.1;
	assert_int_equal(vc_render(s, &o, &fb, NULL), VC_ERR_RANGE);
	o.aa_threshold = NAN;
	assert_int_equal(vc_render(s, &o, &fb, NULL), VC_ERR_RANGE);
	o.aa_threshold = 0.1;
	o.aa_filter = 2;
	assert_int_equal(vc_render(s, &o, &fb, NULL), VC_ERR_RANGE);
	tu_fb_free(&fb);
	vc_scene_destroy(s);
}

/* A sphere at 4 times the size: 4 times the subdivided pixels or so (its
 * outline), not 16 (its area). */
static void edges_not_area(void **state)
{
	(void)state;
	uint64_t sub[2];
	for (int k = 0; k < 2; k++) {
		vc_scene *s = parse("image 80 60\n" CAMERA
		                    "object sphere { radius 2.5 }\n");
		assert_int_equal(vc_set_image(s, 80 << (2 * k), 60 << (2 * k)), VC_OK);
		vc_framebuffer fb;
		vc_stats st;
		render(s, 4, 0, VC_FILTER_BOX, 2, &fb, &st);
		sub[k] = st.aa_subdivided;
		tu_fb_free(&fb);
		vc_scene_destroy(s);
	}
	assert_true(sub[0] > 0);
	assert_true(sub[1] < 6 * sub[0]);
}

/* A shadow's edge on a floor is subdivided too, and the adaptive render
 * stays near the uniform grid's there. */
static void shadow_edges(void **state)
{
	(void)state;
	static const char *text =
	        "image 96 72\n"
	        "camera { eye 0 -8 6  target 0 0 0  up 0 0 1  fov 40 }\n"
	        "light { position 3 -2 9 }\n"
	        "object plane { normal 0 0 1  offset 0 } { color 0.8 0.8 0.8 }\n"
	        "object sphere { center 0 0 1.2  radius 1 }\n";
	vc_scene *s = parse(text);
	vc_framebuffer off, on, uni;
	vc_stats soff, son;
	render(s, 4, 0, VC_FILTER_BOX, 2, &off, &soff);
	assert_int_equal(vc_set_shadows(s, 1), VC_OK);
	render(s, 4, 0, VC_FILTER_BOX, 2, &on, &son);
	render(s, 4, 1, VC_FILTER_BOX, 2, &uni, NULL);
	assert_true(son.aa_subdivided > soff.aa_subdivided + 20);
	double worst = 0;
	for (size_t i = 0; i < 96 * 72 * 4; i++) {
		double d = fabs(on.rgba[i] - uni.rgba[i]);
		worst = d > worst ? d : worst;
	}
	assert_true(worst < 0.05);
	tu_fb_free(&off);
	tu_fb_free(&on);
	tu_fb_free(&uni);
	vc_scene_destroy(s);
}

/* An allocator that fails the fail_at-th allocation it is asked for
 * (counting from 0; -1: none). */
static long fail_at = -1, allocs;
static void *failing_alloc(void *ud, void *ptr, size_t osize, size_t nsize)
{
	(void)ud;
	(void)osize;
	if (nsize == 0) {
		free(ptr);
		return NULL;
	}
	if (fail_at >= 0 && allocs++ == fail_at)
		return NULL;
	return realloc(ptr, nsize);
}

/* Each allocation of an anti-aliased render failed in turn: VC_ERR_NOMEM
 * and nothing leaked (the sanitizer build), until the render succeeds. */
static void nomem(void **state)
{
	(void)state;
	static const char *text = "image 40 30\n" CAMERA "background none\n"
	                          "object sphere { radius 2 }\n";
	vc_scene *s = vc_scene_new_with_allocator(failing_alloc, NULL);
	assert_non_null(s);
	assert_int_equal(vc_scene_parse(s, text, strlen(text), "<nomem>"), VC_OK);
	vc_framebuffer fb;
	tu_fb_new(&fb, 40, 30);
	vc_render_options o;
	vc_render_options_default(&o);
	o.aa = 4;
	o.aa_filter = VC_FILTER_TENT;
	o.threads = 2;
	vc_status st = VC_ERR_NOMEM;
	long k = 0;
	for (; st == VC_ERR_NOMEM && k < 10000; k++) {
		allocs = 0;
		fail_at = k;
		st = vc_render(s, &o, &fb, NULL);
		fail_at = -1;
	}
	assert_int_equal(st, VC_OK);
	assert_true(k > 5);  /* the scratch's allocations were each failed */
	tu_fb_free(&fb);
	vc_scene_destroy(s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(half_plane_coverage),
		cmocka_unit_test(tent_keeps_coverage),
		cmocka_unit_test(thin_pole),
		cmocka_unit_test(poles_between_blocks),
		cmocka_unit_test(thin_pole_before_face),
		cmocka_unit_test(strict_coverage),
		cmocka_unit_test(threads_same_bytes),
		cmocka_unit_test(aa1_identical),
		cmocka_unit_test(bad_options),
		cmocka_unit_test(edges_not_area),
		cmocka_unit_test(shadow_edges),
		cmocka_unit_test(nomem),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
