/*
 * fuzz_text.h - what the libFuzzer targets of the two text readers share
 * (fuzz_parse.c, the scene language; fuzz_openscad.c, OpenSCAD's CSG
 * export): the fuzz bytes are a text (NUL bytes and all), read into a
 * fresh scene and, on success, asked for its counts and one pixel ray.
 * Any fault, leak or undefined behaviour is a finding; a rejected text is
 * not, but its error must be one short message with a place.
 *
 * The scene allocates from a budget of SCENE_BUDGET bytes.  A few lines
 * of solids made of solids expand to any number of primitives, and
 * merging thousands of coincident ones takes minutes: the budget turns
 * those into quick out-of-memory failures (whose paths get fuzzed too)
 * instead of timeouts.  No scene of a fuzz input's size needs as much
 * otherwise.
 */
#ifndef VC_FUZZ_TEXT_H
#define VC_FUZZ_TEXT_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "vecino.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define SCENE_BUDGET ((size_t)1 << 19)

/* A failed check: abort() is a crash to libFuzzer, which saves the input. */
#define FUZZ_CHECK(c) do { if (!(c)) abort(); } while (0)

/* A vc_alloc_fn that fails beyond the budget; ud is the bytes held. */
static void *budget_alloc(void *ud, void *ptr, size_t osize, size_t nsize)
{
	size_t *held = ud;
	if (nsize == 0) {
		free(ptr);
		*held -= osize;
		return NULL;
	}
	if (nsize > osize && nsize - osize > SCENE_BUDGET - *held)
		return NULL;
	void *p = realloc(ptr, nsize);
	if (p)
		*held = *held - osize + nsize;
	return p;
}

/* One fuzz input read by parse (vc_scene_parse or
 * vc_scene_parse_openscad) as the file name, and checked. */
static int fuzz_text(const uint8_t *data, size_t size,
                     vc_status (*parse)(vc_scene *, const char *, size_t,
                                        const char *),
                     const char *name)
{
	size_t held = 0;
	vc_scene *s = vc_scene_new_with_allocator(budget_alloc, &held);
	if (!s)
		return 0;
	vc_status st = parse(s, (const char *)data, size, name);
	const vc_error *e = vc_scene_error(s);
	FUZZ_CHECK(e != NULL && e->status == st);
	FUZZ_CHECK(e->message != NULL && e->file != NULL);
	if (st != VC_OK) {
		/* One clear message; a place unless the whole text is at fault
		 * (too large) or the compiler failed after the parse. */
		FUZZ_CHECK(e->message[0] != '\0');
		FUZZ_CHECK(e->line >= 0 && e->col >= 0);
		FUZZ_CHECK(strlen(e->message) < 256);
	} else {
		vc_info in;
		FUZZ_CHECK(vc_scene_info(s, &in) == VC_OK);
		FUZZ_CHECK(in.objects >= 1 && in.width >= 1 && in.height >= 1);
		FUZZ_CHECK(isfinite(in.fov) && in.fov > 0 && in.fov < 180);
		double o[3], d[3];
		FUZZ_CHECK(vc_pixel_ray(s, 0.5 * in.width, 0.5 * in.height, o, d)
		           == VC_OK);
		FUZZ_CHECK(isfinite(o[0]) && isfinite(o[1]) && isfinite(o[2]));
		FUZZ_CHECK(isfinite(d[0]) && isfinite(d[1]) && isfinite(d[2]));
	}
	vc_scene_destroy(s);
	FUZZ_CHECK(held == 0);  /* every block freed, with its own size */
	return 0;
}

#endif
