/* Shared helpers for the cmocka unit tests. */
#ifndef VC_TESTUTIL_H
#define VC_TESTUTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>
#include <stdlib.h>
#include <string.h>

#include "vecino.h"

/* cmocka 1.1.5 has no assert_double_equal: compare doubles with a stated
 * absolute tolerance and print both values when they differ. */
#define assert_near(a, b, eps) do { \
	double a_ = (a), b_ = (b), e_ = (eps); \
	if (!(fabs(a_ - b_) <= e_)) \
		fail_msg("%s = %.17g, expected %.17g (+-%g)", #a, a_, b_, e_); \
} while (0)

/* A small deterministic generator (xorshift64*) for property tests, so a
 * failing case can be replayed from its seed. */
static inline double tu_rand(uint64_t *state)
{
	uint64_t x = *state;
	x ^= x >> 12; x ^= x << 25; x ^= x >> 27;
	*state = x;
	return (double)((x * 2685821657736338717ull) >> 11) * 0x1.0p-53;
}

static inline double tu_uniform(uint64_t *state, double lo, double hi)
{
	return lo + (hi - lo) * tu_rand(state);
}

/* A uniformly random rotation (row-major 3x3 inside a 3x4 map with zero
 * translation), from a normalised random quaternion. */
static inline void tu_rotation(uint64_t *state, double m[12])
{
	double q[4], n2;
	do {
		for (int i = 0; i < 4; i++)
			q[i] = tu_uniform(state, -1, 1);
		n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
	} while (n2 > 1 || n2 < 1e-3);
	double k = 1 / sqrt(n2), w = q[0] * k, x = q[1] * k, y = q[2] * k,
	       z = q[3] * k;
	double r[12] = {
		1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y), 0,
		2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x), 0,
		2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y), 0,
	};
	for (int i = 0; i < 12; i++)
		m[i] = r[i];
}

/* A random affine map R1 diag(s) R2 + t with |s_i| in [smin, smax]
 * (sometimes negative: a reflection) and |t_i| <= tmax.  The scales are
 * returned in s (may be NULL). */
static inline void tu_affine(uint64_t *state, double m[12], double smin,
                             double smax, double tmax, double s[3])
{
	double r1[12], r2[12], k[3];
	tu_rotation(state, r1);
	tu_rotation(state, r2);
	for (int i = 0; i < 3; i++) {
		k[i] = tu_uniform(state, smin, smax);
		if (tu_rand(state) < 0.2)
			k[i] = -k[i];
		if (s)
			s[i] = k[i];
	}
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			double v = 0;
			for (int l = 0; l < 3; l++)
				v += r1[i * 4 + l] * k[l] * r2[l * 4 + j];
			m[i * 4 + j] = v;
		}
	for (int i = 0; i < 3; i++)
		m[i * 4 + 3] = tu_uniform(state, -tmax, tmax);
}

/* A uniformly random unit vector. */
static inline void tu_unit(uint64_t *state, double v[3])
{
	double n2;
	do {
		for (int i = 0; i < 3; i++)
			v[i] = tu_uniform(state, -1, 1);
		n2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
	} while (n2 > 1 || n2 < 1e-4);
	double k = 1 / sqrt(n2);
	for (int i = 0; i < 3; i++)
		v[i] *= k;
}

/* The scene file at path, parsed and compiled (the test fails with the
 * parser's message otherwise); caller destroys it. */
static inline vc_scene *tu_load(const char *path)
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

/* A w x h framebuffer with every AOV, filled with garbage (0xa5 bytes)
 * so that a pixel nobody writes shows. */
static inline void tu_fb_new(vc_framebuffer *fb, int w, int h)
{
	size_t n = (size_t)w * (size_t)h;
	memset(fb, 0, sizeof *fb);
	fb->width = w;
	fb->height = h;
	fb->rgba = malloc(sizeof(float) * 4 * n);
	fb->depth = malloc(sizeof(float) * n);
	fb->normal = malloc(sizeof(float) * 3 * n);
	fb->id = malloc(sizeof(int32_t) * n);
	assert_true(fb->rgba && fb->depth && fb->normal && fb->id);
	memset(fb->rgba, 0xa5, sizeof(float) * 4 * n);
	memset(fb->depth, 0xa5, sizeof(float) * n);
	memset(fb->normal, 0xa5, sizeof(float) * 3 * n);
	memset(fb->id, 0xa5, sizeof(int32_t) * n);
}

static inline void tu_fb_free(vc_framebuffer *fb)
{
	free(fb->rgba);
	free(fb->depth);
	free(fb->normal);
	free(fb->id);
}

/* The pixels of a and b (of one size) that differ in any buffer. */
static inline size_t tu_fb_differ(const vc_framebuffer *a,
                                  const vc_framebuffer *b)
{
	size_t n = (size_t)a->width * (size_t)a->height, bad = 0;
	for (size_t i = 0; i < n; i++)
		bad += memcmp(&a->rgba[4 * i], &b->rgba[4 * i], 4 * sizeof(float)) ||
		       memcmp(&a->depth[i], &b->depth[i], sizeof(float)) ||
		       memcmp(&a->normal[3 * i], &b->normal[3 * i], 3 * sizeof(float)) ||
		       a->id[i] != b->id[i];
	return bad;
}

#endif
