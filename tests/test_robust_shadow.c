/*
 * test_robust_shadow.c - shadows when a light touches a solid (issue 10):
 * a point is unlit only when the segment to the light crosses a solid's
 * boundary, and touching it at the light is not crossing.  Lights on a
 * box's top face, on its edge, at its vertex, at the centre of a side
 * face, and at the top, bottom and side points of a sphere, each lighting
 * a large face that looks at it, with and without a second solid casting
 * a shadow on that face.  Every pixel is judged against an answer worked
 * out here in closed form (ray against a plane, segment against a box by
 * slabs and against a ball by its nearest point), sharing nothing with
 * the library but the pixel-ray mapping (vc_pixel_ray): lit when the
 * segment meets no solid except at the light, shadowed when it runs
 * through one (as it does, up to the light, when the face looks at the
 * light through the solid it touches).  Pixels within 1e-6 of deciding
 * either way are left out.
 */
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vecino.h"

#define N 97

typedef struct shape {
	int kind;            /* 0 none, 1 box, 2 ball */
	double a[3], b[3];   /* box min, max; ball centre, (radius, -, -) */
} shape;

typedef struct config {
	const char *name;
	shape lamp;          /* the solid the light touches */
	double light[3];
	int axis;            /* the receiving face: coordinate axis = value */
	double value;
	double sign;         /* the receiver lies on this side of its face */
	shape blocker;       /* a second solid, or none */
	double eye[3], target[3], up[3];
} config;

static double dot3(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* The parameter interval [*s0, *s1] of o + s d inside the closed shape;
 * false when the line misses it. */
static bool inside_span(const shape *sh, const double o[3], const double d[3],
                        double *s0, double *s1)
{
	if (sh->kind == 1) {
		double lo = -INFINITY, hi = INFINITY;
		for (int i = 0; i < 3; i++) {
			if (d[i] == 0) {
				if (o[i] < sh->a[i] || o[i] > sh->b[i])
					return false;
				continue;
			}
			double u = (sh->a[i] - o[i]) / d[i], v = (sh->b[i] - o[i]) / d[i];
			if (u > v) {
				double t = u;
				u = v;
				v = t;
			}
			lo = fmax(lo, u);
			hi = fmin(hi, v);
		}
		*s0 = lo;
		*s1 = hi;
		return lo <= hi;
	}
	if (sh->kind == 2) {
		double oc[3] = { o[0] - sh->a[0], o[1] - sh->a[1], o[2] - sh->a[2] };
		double A = dot3(d, d), B = dot3(oc, d), C = dot3(oc, oc) - sh->b[0] * sh->b[0];
		double disc = B * B - A * C;
		if (disc < 0)
			return false;
		double q = sqrt(disc);
		*s0 = (-B - q) / A;
		*s1 = (-B + q) / A;
		return true;
	}
	return false;
}

/* The segment from p (s = 0) to the light (s = 1) against a shape: 1 when
 * it runs through the shape's inside, 0 when it meets it at most at the
 * light (or not at all), -1 when that is within margin of changing. */
static int segment_blocked(const shape *sh, const double p[3],
                           const double light[3], double margin)
{
	if (sh->kind == 0)
		return 0;
	double d[3] = { light[0] - p[0], light[1] - p[1], light[2] - p[2] };
	double len = sqrt(dot3(d, d));
	double s0, s1;
	if (sh->kind == 2) {
		/* the ball: the segment's point nearest the centre */
		double oc[3] = { sh->a[0] - p[0], sh->a[1] - p[1], sh->a[2] - p[2] };
		double s = fmax(0, fmin(1, dot3(oc, d) / dot3(d, d)));
		double q[3] = { p[0] + s * d[0] - sh->a[0], p[1] + s * d[1] - sh->a[1],
		                p[2] + s * d[2] - sh->a[2] };
		double dist = sqrt(dot3(q, q)), r = sh->b[0];
		if (dist > r + margin)
			return 0;
		/* the light on the sphere: the chord ends at s = 1; the segment
		 * runs inside when the chord's other end lies before it */
		if (!inside_span(sh, p, d, &s0, &s1))
			return 0;
		if (s1 < 1 - margin / len && s1 > 0)
			return dist < r - margin ? 1 : -1;
		if (s0 < 1 - margin / len && s1 > 0)
			return s0 > margin / len ? 1 : -1;
		return fabs(s0 - 1) * len <= margin ? (s1 > 1 ? 0 : -1) : 0;
	}
	if (!inside_span(sh, p, d, &s0, &s1))
		return 0;
	/* inside for s in [s0, s1]: blocked when that overlaps (0, 1) by more
	 * than the margin */
	double a = fmax(s0, 0), b = fmin(s1, 1);
	if (b - a > margin / len && a < 1 - margin / len)
		return 1;
	if (b - a < -margin / len || a > 1 - margin / len * 0.5)
		return 0;
	return -1;
}

static void box_text(char *buf, size_t n, const shape *sh)
{
	if (sh->kind == 1)
		snprintf(buf, n, "object box { min %.17g %.17g %.17g max %.17g %.17g %.17g }\n",
		         sh->a[0], sh->a[1], sh->a[2], sh->b[0], sh->b[1], sh->b[2]);
	else if (sh->kind == 2)
		snprintf(buf, n, "object sphere { center %.17g %.17g %.17g radius %.17g }\n",
		         sh->a[0], sh->a[1], sh->a[2], sh->b[0]);
	else
		buf[0] = 0;
}

/* Renders one configuration; returns its wrong pixels. */
static int run(const config *c, int *judged_out)
{
	char lamp[256], blk[256], recv[256], text[2048];
	box_text(lamp, sizeof lamp, &c->lamp);
	box_text(blk, sizeof blk, &c->blocker);
	/* the receiver: a slab 1 thick behind its face, 40 across */
	shape r = { 1, { -20, -20, -20 }, { 20, 20, 20 } };
	r.a[c->axis] = c->sign > 0 ? c->value : c->value - 1;
	r.b[c->axis] = c->sign > 0 ? c->value + 1 : c->value;
	box_text(recv, sizeof recv, &r);
	snprintf(text, sizeof text,
	         "image %d %d\nambient 0\nshadows\n"
	         "camera { eye %.17g %.17g %.17g target %.17g %.17g %.17g "
	         "up %.17g %.17g %.17g fov 70 }\n"
	         "light { position %.17g %.17g %.17g }\n%s%s%s",
	         N, N, c->eye[0], c->eye[1], c->eye[2], c->target[0], c->target[1],
	         c->target[2], c->up[0], c->up[1], c->up[2], c->light[0],
	         c->light[1], c->light[2], lamp, blk, recv);
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	if (vc_scene_parse(s, text, strlen(text), c->name))
		fail_msg("%s: %s", c->name, vc_scene_error(s)->message);
	float *rgba = malloc(sizeof(float) * 4 * N * N);
	float *depth = malloc(sizeof(float) * N * N);
	assert_non_null(rgba);
	assert_non_null(depth);
	vc_framebuffer fb = { N, N, rgba, depth, NULL, NULL };
	assert_int_equal(vc_render(s, NULL, &fb, NULL), VC_OK);
	int wrong = 0, judged = 0, lit = 0, dark = 0;
	for (int y = 0; y < N; y++)
		for (int x = 0; x < N; x++) {
			double o[3], d[3], s0, s1;
			assert_int_equal(vc_pixel_ray(s, x, y, o, d), VC_OK);
			int a = c->axis;
			if (fabs(d[a]) < 1e-3)
				continue;
			double t = (c->value - o[a]) / d[a];
			if (!(t > 0))
				continue;
			/* the face must be the first thing the ray meets */
			const shape *other[2] = { &c->lamp, &c->blocker };
			bool hidden = false;
			for (int k = 0; k < 2; k++)
				if (inside_span(other[k], o, d, &s0, &s1) && s1 > 0 &&
				    s0 < t + 1e-6)
					hidden = true;
			if (hidden)
				continue;
			double p[3] = { o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2] };
			if (fabs(p[(a + 1) % 3]) > 19 || fabs(p[(a + 2) % 3]) > 19)
				continue;
			/* the light is in front of the face */
			if ((c->light[a] - c->value) * -c->sign <= 0)
				continue;
			int b0 = segment_blocked(&c->lamp, p, c->light, 1e-6);
			int b1 = segment_blocked(&c->blocker, p, c->light, 1e-6);
			if (b0 < 0 || b1 < 0)
				continue;
			size_t i = (size_t)y * N + (size_t)x;
			if (fabs(depth[i] - t) > 1e-5 * t)
				fail_msg("%s: pixel (%d,%d) depth %g, the face is at %g", c->name,
				         x, y, depth[i], t);
			bool want = !(b0 || b1), got = rgba[4 * i] > 1e-4f;
			judged++;
			lit += want;
			dark += !want;
			if (want != got) {
				if (wrong < 3)
					print_message("  %s: pixel (%d,%d) %s, expected %s\n",
					              c->name, x, y, got ? "lit" : "shadowed",
					              want ? "lit" : "shadowed");
				wrong++;
			}
		}
	print_message("%-26s %5d pixels judged (%d lit, %d shadowed): %d wrong\n",
	              c->name, judged, lit, dark, wrong);
	*judged_out = judged;
	free(rgba);
	free(depth);
	vc_scene_destroy(s);
	return wrong;
}

#define BOX { 1, { -1, -1, 0 }, { 1, 1, 1 } }
#define BALL { 2, { 0, 0, 0 }, { 1, 0, 0 } }
#define NONE { 0, { 0, 0, 0 }, { 0, 0, 0 } }

static const config configs[] = {
	{ "box top face", BOX, { 0, 0, 1 }, 2, 3, 1, NONE,
	  { 0.5, -6, 0.6 }, { 0, 1, 3 }, { 0, 0, 1 } },
	{ "box top face + ball", BOX, { 0, 0, 1 }, 2, 3, 1,
	  { 2, { 1.2, 0.8, 2 }, { 0.4, 0, 0 } },
	  { 0.5, -6, 0.6 }, { 0, 1, 3 }, { 0, 0, 1 } },
	{ "box edge", BOX, { 1, 0, 1 }, 2, 3, 1, NONE,
	  { 0.5, -6, 0.6 }, { 0, 1, 3 }, { 0, 0, 1 } },
	{ "box vertex", BOX, { 1, 1, 1 }, 2, 3, 1, NONE,
	  { 0.5, -6, 0.6 }, { 0, 1, 3 }, { 0, 0, 1 } },
	{ "box vertex + ball", BOX, { 1, 1, 1 }, 2, 3, 1,
	  { 2, { 1.6, 1.5, 1.8 }, { 0.3, 0, 0 } },
	  { 0.5, -6, 0.6 }, { 0, 1, 3 }, { 0, 0, 1 } },
	{ "box side face", BOX, { 1, 0, 0.5 }, 0, 3, 1, NONE,
	  { 1.5, -6, 0.8 }, { 3, 0, 0.5 }, { 0, 0, 1 } },
	{ "sphere top", BALL, { 0, 0, 1 }, 2, 3, 1, NONE,
	  { 0.5, -6, 0.6 }, { 0, 1, 3 }, { 0, 0, 1 } },
	{ "sphere bottom", BALL, { 0, 0, -1 }, 2, -3, -1, NONE,
	  { 0.5, -6, -0.6 }, { 0, 1, -3 }, { 0, 0, 1 } },
	{ "sphere bottom + ball", BALL, { 0, 0, -1 }, 2, -3, -1,
	  { 2, { 1, 0.5, -2 }, { 0.3, 0, 0 } },
	  { 0.5, -6, -0.6 }, { 0, 1, -3 }, { 0, 0, 1 } },
	/* the segments run through the solid the light touches */
	{ "box top face, from below", BOX, { 0, 0, 1 }, 2, -3, -1, NONE,
	  { 0.5, -6, -0.6 }, { 0, 1, -3 }, { 0, 0, 1 } },
	{ "sphere bottom, from above", BALL, { 0, 0, -1 }, 2, 3, 1, NONE,
	  { 0.5, -6, 1.2 }, { 0, 1, 3 }, { 0, 0, 1 } },
	{ "sphere side", BALL, { 1, 0, 0 }, 0, 3, 1, NONE,
	  { 1.5, -6, 0.3 }, { 3, 0, 0 }, { 0, 0, 1 } },
	{ "sphere side + ball", BALL, { 1, 0, 0 }, 0, 3, 1,
	  { 2, { 2, 0.5, 0.3 }, { 0.3, 0, 0 } },
	  { 1.5, -6, 0.3 }, { 3, 0, 0 }, { 0, 0, 1 } },
};

static void test_light_on_solid(void **state)
{
	(void)state;
	int wrong = 0;
	for (size_t i = 0; i < sizeof configs / sizeof configs[0]; i++) {
		int judged = 0;
		wrong += run(&configs[i], &judged);
		assert_true(judged > 1000);
	}
	assert_int_equal(wrong, 0);
}

/* The blocker sphere's shadow must appear: the reference is not "all
 * lit" by construction. */
static void test_reference_sees_shadows(void **state)
{
	(void)state;
	const config *c = &configs[1];
	int dark = 0;
	for (int k = 0; k < 200; k++) {
		double p[3] = { -2 + 6.0 * k / 200, 2.5 * (k % 7) / 7 - 1, 3 };
		dark += segment_blocked(&c->blocker, p, c->light, 1e-6) == 1;
	}
	assert_true(dark > 0);
	double below[3] = { 5, 0, 0.5 };
	assert_int_equal(segment_blocked(&c->lamp, below, c->light, 1e-6), 1);
	double above[3] = { 5, 0, 3 };
	assert_int_equal(segment_blocked(&c->lamp, above, c->light, 1e-6), 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_reference_sees_shadows),
		cmocka_unit_test(test_light_on_solid),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
