/*
 * fuzz_render.c - libFuzzer target for the renderer: the fuzz bytes drive
 * the builder API (a few primitives with parameters from the bytes, random
 * CSG operations, transforms and paints), a camera, an image of at most
 * 32x32 pixels, a schedule (all four algorithms), a tile size, a thread
 * count, a policy (sometimes one that answers nonsense),
 * AOVs and sometimes a cancelling progress callback.  The render must end
 * without a fault, return what the API promises for the options given,
 * write only finite colours, depths (+inf on a miss) and normals, give the
 * same bytes at 1 and 2 threads, and encode as PNG and EXR into memory.
 * A rejected scene is not a finding; a crash, leak, undefined behaviour or
 * broken promise is (abort() makes libFuzzer keep the input).
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "vecino.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#ifndef FUZZ_CHECK
#define FUZZ_CHECK(c) do { if (!(c)) abort(); } while (0)
#endif
/* To see the scene an input builds, compile with
 * -DFUZZ_TRACE='fprintf(stderr, __VA_ARGS__)' (and <stdio.h>). */
#ifndef FUZZ_TRACE
#define FUZZ_TRACE(...) ((void)0)
#endif

#define MAX_SIDE 32
#define MAX_SOLIDS 48
/* Primitives a solid may stand for once its shared parts are expanded:
 * reuse doubles them, and compiling thousands of coincident ones takes
 * minutes, which would be a timeout rather than a finding. */
#define MAX_LEAVES 64

/* The fuzz bytes read in order; past the end every byte reads as 0. */
typedef struct reader {
	const uint8_t *p;
	size_t n;
} reader;

static unsigned byte(reader *r)
{
	if (r->n == 0)
		return 0;
	r->n--;
	return *r->p++;
}

static unsigned word(reader *r)
{
	unsigned hi = byte(r);
	return hi << 8 | byte(r);
}

/* A number in [lo, hi], or now and then one of the awkward values the
 * builder must either accept and render or reject cleanly. */
static double num(reader *r, double lo, double hi)
{
	static const double special[] = {
		0.0, -0.0, 1e-12, -1e-12, 1e12, -1e12, 1e-300, 1e300, 4.9e-324,
		1.0, -1.0, 0.5, 1e6, 1e-6, 90.0, 180.0
	};
	unsigned tag = byte(r);
	if (tag >= 240)
		return special[tag - 240];
	return lo + (hi - lo) * (double)word(r) / 65535.0;
}

static void vec(reader *r, double v[3], double lo, double hi)
{
	for (int i = 0; i < 3; i++)
		v[i] = num(r, lo, hi);
}

/* Pushes a new primitive; returns whether the builder took it. */
static int primitive(vc_scene *s, reader *r, vc_solid *out)
{
	double a[3], b[3], r0, r1;
	switch (byte(r) % 5) {
	case 0:
		vec(r, a, -3, 3);
		r0 = num(r, 0, 3);
		FUZZ_TRACE("sphere %g %g %g  %g\n", a[0], a[1], a[2], r0);
		return vc_sphere(s, a, r0, out) == VC_OK;
	case 1:
		vec(r, a, -3, 3);
		vec(r, b, -3, 3);
		r0 = num(r, 0, 2);
		FUZZ_TRACE("cylinder %g %g %g  %g %g %g  %g\n", a[0], a[1], a[2],
		           b[0], b[1], b[2], r0);
		return vc_cylinder(s, a, b, r0, out) == VC_OK;
	case 2:
		vec(r, a, -3, 3);
		vec(r, b, -3, 3);
		r0 = num(r, 0, 2);
		r1 = num(r, 0, 2);
		FUZZ_TRACE("cone %g %g %g  %g %g %g  %g %g\n", a[0], a[1], a[2],
		           b[0], b[1], b[2], r0, r1);
		return vc_cone(s, a, b, r0, r1, out) == VC_OK;
	case 3:
		vec(r, a, -3, 3);
		vec(r, b, -3, 3);
		FUZZ_TRACE("box %g %g %g  %g %g %g\n", a[0], a[1], a[2], b[0], b[1],
		           b[2]);
		return vc_box(s, a, b, out) == VC_OK;
	default:
		vec(r, a, -1, 1);
		r0 = num(r, -3, 3);
		FUZZ_TRACE("plane %g %g %g  %g\n", a[0], a[1], a[2], r0);
		return vc_halfspace(s, a, r0, out) == VC_OK;
	}
}

/* A new solid from the top of the stack: transformed or painted. */
static int modify(vc_scene *s, reader *r, vc_solid a, vc_solid *out)
{
	double v[3], m[12];
	vc_material mat;
	switch (byte(r) % 5) {
	case 0:
		vec(r, v, -3, 3);
		FUZZ_TRACE("translate %d  %g %g %g\n", a, v[0], v[1], v[2]);
		return vc_translate(s, a, v, out) == VC_OK;
	case 1:
		vec(r, v, -360, 360);
		FUZZ_TRACE("rotate %d  %g %g %g\n", a, v[0], v[1], v[2]);
		return vc_rotate(s, a, v, out) == VC_OK;
	case 2:
		vec(r, v, -2, 2);
		FUZZ_TRACE("scale %d  %g %g %g\n", a, v[0], v[1], v[2]);
		return vc_scale(s, a, v, out) == VC_OK;
	case 3:
		for (int i = 0; i < 12; i++)
			m[i] = num(r, -2, 2);
		FUZZ_TRACE("transform %d  %g %g %g %g  %g %g %g %g  %g %g %g %g\n",
		           a, m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8],
		           m[9], m[10], m[11]);
		return vc_transform(s, a, m, out) == VC_OK;
	default:
		vec(r, v, 0, 1);
		if (vc_material_new(s, v, num(r, 0, 1), num(r, 0, 1), &mat))
			return 0;
		FUZZ_TRACE("paint %d  %g %g %g\n", a, v[0], v[1], v[2]);
		return vc_paint(s, a, mat, out) == VC_OK;
	}
}

/* Builds the geometry and the settings; returns whether it compiled. */
static int build(vc_scene *s, reader *r)
{
	vc_solid stack[MAX_SOLIDS];
	int leaves[MAX_SOLIDS];  /* of each solid on the stack */
	int n = 0, steps = 1 + (int)(byte(r) % 24);
	for (int i = 0; i < steps; i++) {
		unsigned op = byte(r) % 8;
		vc_solid out;
		if (n == 0 || op <= 2) {
			if (n < MAX_SOLIDS && primitive(s, r, &out)) {
				leaves[n] = 1;
				stack[n++] = out;
			}
		} else if (op <= 4 && n >= 2) {
			/* a CSG node of the top k solids */
			int k = 2 + (int)(byte(r) % (unsigned)(n - 1)), sum = 0;
			vc_op cop = (vc_op)(byte(r) % 3);
			for (int j = n - k; j < n; j++)
				sum += leaves[j];
			if (sum > MAX_LEAVES)
				continue;
			FUZZ_TRACE("csg %d of the top %d\n", (int)cop, k);
			if (vc_csg_n(s, cop, stack + n - k, (size_t)k, &out) == VC_OK) {
				n -= k;
				leaves[n] = sum;
				stack[n++] = out;
			}
		} else if (op <= 6) {
			if (modify(s, r, stack[n - 1], &out))
				stack[n - 1] = out;
		} else if (n < MAX_SOLIDS) {
			/* the same solid used twice, by reference */
			int j = (int)(byte(r) % (unsigned)n);
			stack[n] = stack[j];
			leaves[n] = leaves[j];
			FUZZ_TRACE("reuse %d\n", stack[n]);
			n++;
		}
	}
	if (n == 0) {
		static const double o[3] = { 0, 0, 0 };
		if (vc_sphere(s, o, 1, &stack[n++]) != VC_OK)
			return 0;
	}
	int objects = 1 + (int)(byte(r) % 3);
	for (int i = 0; i < objects; i++) {
		vc_material mat = VC_NO_MATERIAL;
		double c[3];
		if (byte(r) & 1) {
			vec(r, c, 0, 1);
			if (vc_material_new(s, c, 1, 1, &mat) != VC_OK)
				mat = VC_NO_MATERIAL;
		}
		vc_solid a = stack[byte(r) % (unsigned)n];
		FUZZ_TRACE("object %d material %d\n", a, mat);
		FUZZ_CHECK(vc_object(s, a, mat) == VC_OK);
	}
	int lights = (int)(byte(r) % 3);
	for (int i = 0; i < lights; i++) {
		double p[3], c[3];
		vec(r, p, -10, 10);
		vec(r, c, 0, 1);
		FUZZ_TRACE("light %g %g %g  %g %g %g\n", p[0], p[1], p[2], c[0], c[1],
		           c[2]);
		(void)vc_add_light(s, p, c);
	}
	double bg[3];
	vec(r, bg, 0, 1);
	(void)vc_set_background(s, bg);
	(void)vc_set_ambient(s, num(r, 0, 1));
	(void)vc_set_shadows(s, (int)(byte(r) & 1));
	vc_status st = vc_scene_compile(s);
	if (st != VC_OK) {
		FUZZ_CHECK(vc_scene_error(s)->message[0] != '\0');
		return 0;
	}
	if (byte(r) & 1) {
		double eye[3], target[3], up[3];
		vec(r, eye, -12, 12);
		vec(r, target, -3, 3);
		vec(r, up, -1, 1);
		double fov = num(r, 1, 179);
		FUZZ_TRACE("camera %g %g %g  %g %g %g  %g %g %g  %g\n", eye[0], eye[1],
		           eye[2], target[0], target[1], target[2], up[0], up[1],
		           up[2], fov);
		(void)vc_set_camera(s, eye, target, up, fov);
	}
	FUZZ_CHECK(vc_set_image(s, 1 + (int)(byte(r) % MAX_SIDE),
	                        1 + (int)(byte(r) % MAX_SIDE)) == VC_OK);
	return 1;
}

/* A policy that answers from a seed and the tile's place, so that its
 * answers do not depend on which thread asks first; sometimes with a
 * schedule of the wrong length or absurd numbers, which the renderer must
 * ignore. */
typedef struct policy_seed {
	unsigned seed;
} policy_seed;

static vc_schedule fuzz_policy(void *ctx, const vc_tile_view *t)
{
	const policy_seed *ps = ctx;
	uint32_t h = ps->seed * 2654435761u ^ (uint32_t)t->x * 40503u ^
	             (uint32_t)t->y * 9973u ^ (uint32_t)t->surfaces;
	vc_schedule sc;
	memset(&sc, 0, sizeof sc);
	h ^= h >> 15;
	h *= 2246822519u;
	h ^= h >> 13;
	switch (h % 4) {
	case 0:
		sc.inclusion = INT32_MAX;
		sc.neighbour = INT32_MAX;
		sc.interpolate = (int)(h >> 8) % 3 - 1;
		sc.adaptive = (int)(h >> 12) % 3 - 1;
		return sc;
	case 1:
		return vc_policy_auto(NULL, t);
	default: {
		int k = t->levels, a = (int)((h >> 4) % (unsigned)(k + 1));
		int b = (int)((h >> 12) % (unsigned)(k - a + 1));
		int c = (int)((h >> 20) % (unsigned)(k - a - b + 1));
		sc.inclusion = a;
		sc.adaptive = b;
		sc.neighbour = c;
		sc.interpolate = k - a - b - c + (h % 4 == 3 && (h & 0x100) ? 1 : 0);
		return sc;
	}
	}
}

/* Stops the render after `after` tiles. */
typedef struct canceller {
	long after;
	long calls;
} canceller;

static int cancel_after(void *ctx, long done, long total)
{
	canceller *c = ctx;
	FUZZ_CHECK(done >= 1 && done <= total);
	c->calls++;
	return done >= c->after;
}

static int count_sink(void *ctx, const void *data, size_t len)
{
	(void)data;
	*(size_t *)ctx += len;
	return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	reader r = { data, size };
	vc_scene *s = vc_scene_new();
	if (!s)
		return 0;
	if (!build(s, &r)) {
		vc_scene_destroy(s);
		return 0;
	}
	vc_info info;
	FUZZ_CHECK(vc_scene_info(s, &info) == VC_OK);
	int w = info.width, h = info.height;
	size_t npx = (size_t)w * (size_t)h;

	vc_render_options ro;
	vc_render_options_default(&ro);
	int levels = (int)(byte(&r) % (VC_MAX_LEVELS + 1));
	int left = levels;
	ro.schedule.certified = (int)(byte(&r) % (unsigned)(left + 1));
	left -= ro.schedule.certified;
	ro.schedule.inclusion = (int)(byte(&r) % (unsigned)(left + 1));
	left -= ro.schedule.inclusion;
	ro.schedule.adaptive = (int)(byte(&r) % (unsigned)(left + 1));
	left -= ro.schedule.adaptive;
	ro.schedule.neighbour = (int)(byte(&r) % (unsigned)(left + 1));
	ro.schedule.interpolate = left - ro.schedule.neighbour;
	unsigned t = byte(&r);
	ro.tile = t < 64 ? 0 : (int)(t % 96) + 1;
	ro.threads = 1 + (int)(byte(&r) % 2);
	ro.shadows = (int)(byte(&r) % 3) - 1;
	unsigned pol = byte(&r) % 4;
	policy_seed ps = { byte(&r) };
	if (pol == 1)
		ro.policy = vc_policy_auto;
	else if (pol == 2) {
		ro.policy = fuzz_policy;
		ro.policy_ctx = &ps;
	}
	canceller cancel = { 0, 0 };
	unsigned c = byte(&r);
	if (c >= 224) {
		cancel.after = 1 + (long)(c % 4);
		ro.progress = cancel_after;
		ro.progress_ctx = &cancel;
	}
	unsigned aov = byte(&r);
	FUZZ_TRACE("image %dx%d schedule %d%d%d%d certified %d tile %d threads %d "
	           "shadows %d policy %u cancel %ld aov %u\n", w, h,
	           ro.schedule.inclusion, ro.schedule.neighbour,
	           ro.schedule.interpolate, ro.schedule.adaptive,
	           ro.schedule.certified, ro.tile, ro.threads, ro.shadows, pol,
	           cancel.after, aov);

	vc_framebuffer fb;
	memset(&fb, 0, sizeof fb);
	fb.width = w;
	fb.height = h;
	fb.rgba = malloc(sizeof(float) * 4 * npx);
	fb.depth = aov & 1 ? malloc(sizeof(float) * npx) : NULL;
	fb.normal = aov & 2 ? malloc(sizeof(float) * 3 * npx) : NULL;
	fb.id = aov & 4 ? malloc(sizeof(int32_t) * npx) : NULL;
	FUZZ_CHECK(fb.rgba && (!(aov & 1) || fb.depth) &&
	           (!(aov & 2) || fb.normal) && (!(aov & 4) || fb.id));

	/* The tile must be larger than the first doubling's stride; the
	 * default tile always is, and exact-doubling levels give themselves
	 * up to fit, so only the others count. */
	int fixed = levels - ro.schedule.certified;
	int tile_ok = ro.tile == 0 || fixed == 0 || (1 << (fixed - 1)) < ro.tile;
	int want = levels;
	while (ro.tile && want > fixed && (1 << (want - 1)) >= ro.tile)
		want--;
	vc_stats stats;
	vc_status st = vc_render(s, &ro, &fb, &stats);
	if (!tile_ok) {
		FUZZ_CHECK(st == VC_ERR_RANGE);
	} else if (ro.progress) {
		int tsz = ro.tile ? ro.tile
		                  : ((1 << levels) > 64 ? 1 << levels : 64);
		long tiles = (long)((w + tsz - 1) / tsz) * ((h + tsz - 1) / tsz);
		FUZZ_CHECK(st == (tiles >= cancel.after ? VC_ERR_CANCELLED : VC_OK));
		FUZZ_CHECK(cancel.calls >= 1);
	} else {
		FUZZ_CHECK(st == VC_OK);
		FUZZ_CHECK(stats.pixels == npx && stats.levels == want);
		for (size_t i = 0; i < npx; i++) {
			for (int k = 0; k < 4; k++)
				FUZZ_CHECK(isfinite(fb.rgba[4 * i + (size_t)k]));
			if (fb.depth)
				FUZZ_CHECK(fb.depth[i] >= 0 && !isnan(fb.depth[i]));
			if (fb.normal)
				for (int k = 0; k < 3; k++)
					FUZZ_CHECK(isfinite(fb.normal[3 * i + (size_t)k]));
			if (fb.id)
				FUZZ_CHECK(fb.id[i] >= -1 &&
				           fb.id[i] < info.distinct_surfaces);
			if (fb.id && fb.depth)
				FUZZ_CHECK((fb.id[i] < 0) == isinf(fb.depth[i]));
		}
		/* The same bytes at the other thread count. */
		float *again = malloc(sizeof(float) * 4 * npx);
		FUZZ_CHECK(again != NULL);
		vc_framebuffer fb2 = fb;
		fb2.rgba = again;
		fb2.depth = NULL;
		fb2.normal = NULL;
		fb2.id = NULL;
		ro.threads = 3 - ro.threads;
		FUZZ_CHECK(vc_render(s, &ro, &fb2, NULL) == VC_OK);
		FUZZ_CHECK(memcmp(again, fb.rgba, sizeof(float) * 4 * npx) == 0);
		free(again);

		size_t bytes = 0;
		FUZZ_CHECK(vc_write_png_to(count_sink, &bytes, &fb,
		                           aov & 8 ? VC_PNG_16BIT : 0) == VC_OK);
		FUZZ_CHECK(bytes > 8);
		if (aov & 16) {
			bytes = 0;
			FUZZ_CHECK(vc_write_exr_to(count_sink, &bytes, &fb, 0) == VC_OK);
			FUZZ_CHECK(bytes > 4);
		}
	}
	free(fb.rgba);
	free(fb.depth);
	free(fb.normal);
	free(fb.id);
	vc_scene_destroy(s);
	return 0;
}
