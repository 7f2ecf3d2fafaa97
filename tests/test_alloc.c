/*
 * test_alloc.c - allocation failure: the whole pipeline (parse from a
 * stream, compile, render with schedule 222 and shadows, PNG 8 and 16 bit
 * and EXR with every AOV written to memory) of a scene with every kind of
 * primitive and CSG operation is run once for each allocation N it makes,
 * with the N-th allocation failing.  Every failure must come back as
 * VC_ERR_NOMEM from the stage that met it (no crash; leaks are the
 * sanitizer run's business), the failed stage must leave its objects
 * usable, and a failure the library absorbs must not change a byte of the
 * result.  A second test lets every allocation from the N-th on fail.
 *
 * Allocations counted: the scene's allocator hook (the scene, compile and
 * render), the library's own malloc/realloc/calloc calls (the parser, the
 * stream reader, the writers), caught by linking this test with
 * -Wl,--wrap=malloc,--wrap=realloc,--wrap=calloc, and the OpenEXR core's
 * (exr_set_default_memory_routines).  Not counted: what libpng and zlib
 * allocate inside their shared libraries, which --wrap cannot reach and
 * the simplified libpng API offers no hook for.
 */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

/* openexr.h declares anonymous unions, which -Wpedantic rejects in C99;
 * the library's ABI is C11-compatible, so only the warning is silenced. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#include <openexr.h>
#pragma GCC diagnostic pop

#include "testutil.h"
#include "vecino.h"

/* ---- the failing allocators ---------------------------------------------- */

static int armed;          /* count (and fail) only inside the pipeline */
static long counted;       /* allocations seen since armed */
static long fail_at;       /* the one to fail (1-based); 0: none */
static int fail_after;     /* fail every one from fail_at on */
static long injected;      /* failures handed out */
static long scene_live;    /* bytes held through the scene hook */

/* The writers' threads allocate (through the OpenEXR core) side by
 * side: the count is kept under a lock. */
static pthread_mutex_t count_mu = PTHREAD_MUTEX_INITIALIZER;

static int should_fail(void)
{
	int fail = 0;
	if (!armed)
		return 0;
	pthread_mutex_lock(&count_mu);
	counted++;
	if (fail_at > 0 && (counted == fail_at || (fail_after && counted > fail_at))) {
		injected++;
		fail = 1;
	}
	pthread_mutex_unlock(&count_mu);
	return fail;
}

void *__real_malloc(size_t n);
void *__real_realloc(void *p, size_t n);
void *__real_calloc(size_t k, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_realloc(void *p, size_t n);
void *__wrap_calloc(size_t k, size_t n);

void *__wrap_malloc(size_t n)
{
	return should_fail() ? NULL : __real_malloc(n);
}

void *__wrap_realloc(void *p, size_t n)
{
	return should_fail() ? NULL : __real_realloc(p, n);
}

void *__wrap_calloc(size_t k, size_t n)
{
	return should_fail() ? NULL : __real_calloc(k, n);
}

static void *exr_alloc(size_t n)
{
	return should_fail() ? NULL : __real_malloc(n);
}

/* The blocks the scene hook handed out and their sizes: the hook's
 * contract (vc_alloc_fn) is that osize is the block's size, which an
 * arena or pool allocator would rely on. */
#define MAX_BLOCKS 8192
static struct block { void *p; size_t size; } blocks[MAX_BLOCKS];
static int nblocks;
static long size_mismatches;

static struct block *find_block(const void *p)
{
	for (int i = 0; i < nblocks; i++)
		if (blocks[i].p == p)
			return &blocks[i];
	return NULL;
}

/* Checks that ptr is a live block of osize bytes and forgets it. */
static void forget_block(const void *ptr, size_t osize)
{
	struct block *b = find_block(ptr);
	if (!b || b->size != osize) {
		if (size_mismatches++ == 0)
			print_error("the scene hook got osize %zu for a block of %zu\n",
			            osize, b ? b->size : 0);
	}
	if (b)
		*b = blocks[--nblocks];
}

static void *scene_alloc(void *ud, void *ptr, size_t osize, size_t nsize)
{
	(void)ud;
	if (nsize == 0) {
		forget_block(ptr, osize);
		free(ptr);
		scene_live -= (long)osize;
		return NULL;
	}
	if (should_fail())
		return NULL;
	void *p = __real_realloc(ptr, nsize);
	if (p) {
		if (ptr)
			forget_block(ptr, osize);
		else if (osize != 0 && size_mismatches++ == 0)
			print_error("the scene hook got osize %zu for a new block\n",
			            osize);
		assert_true(nblocks < MAX_BLOCKS);
		blocks[nblocks].p = p;
		blocks[nblocks].size = nsize;
		nblocks++;
		scene_live += (long)nsize - (long)osize;
	}
	return p;
}

/* ---- the pipeline ------------------------------------------------------ */

/* Every primitive kind, union, intersection and difference, a reused named
 * solid, transforms, named and inline materials, two lights, shadows. */
static const char scene_text[] =
	"image 80 60\n"
	"shadows\n"
	"light { position 6 -8 10 }\n"
	"light { position -6 -4 5  color 0.4 0.4 0.5 }\n"
	"material steel { color 0.6 0.65 0.7  diffuse 0.9 }\n"
	"solid drill = cylinder { from 0 0 -2  to 0 0 2  radius 0.2 }\n"
	"object plane { normal 0 0 1  offset -1 } { color 0.5 0.5 0.45 }\n"
	"object difference {\n"
	"  intersection {\n"
	"    box { min -1 -1 -1  max 1 1 1 }\n"
	"    sphere { radius 1.35 }\n"
	"  }\n"
	"  drill  drill { rotate 90 0 0 }  drill { rotate 0 90 0 }\n"
	"  material steel\n"
	"}\n"
	"object union {\n"
	"  cone { from 2 0 -1  to 2 0 1  radius 0.6 0.1 }\n"
	"  sphere { center 2 0 1.2  radius 0.3  color 0.9 0.2 0.1 }\n"
	"  translate 0 1 0\n"
	"}\n";

enum { W = 80, H = 60, NPX = W * H };

/* A growing byte buffer: the sink of the writers. */
typedef struct bytes {
	unsigned char *p;
	size_t n, cap;
} bytes;

/* The sink allocates with the real allocator: its memory is the test's. */
static int to_bytes(void *ctx, const void *data, size_t len)
{
	bytes *b = ctx;
	if (b->n + len > b->cap) {
		size_t cap = b->cap ? b->cap : 4096;
		while (cap < b->n + len)
			cap *= 2;
		unsigned char *q = __real_realloc(b->p, cap);
		if (!q)
			return 1;
		b->p = q;
		b->cap = cap;
	}
	memcpy(b->p + b->n, data, len);
	b->n += len;
	return 0;
}

/* The outputs of one run; the first complete run is the reference. */
typedef struct result {
	float rgba[NPX * 4], depth[NPX], normal[NPX * 3];
	int32_t id[NPX];
	bytes png8, png16, exr;
} result;

static void result_free(result *r)
{
	free(r->png8.p);
	free(r->png16.p);
	free(r->exr.p);
	memset(&r->png8, 0, sizeof r->png8);
	memset(&r->png16, 0, sizeof r->png16);
	memset(&r->exr, 0, sizeof r->exr);
}

enum { ST_NEW, ST_PARSE, ST_RENDER, ST_PNG8, ST_PNG16, ST_EXR, ST_DONE,
       NSTAGES };
static const char *const stage_name[NSTAGES] = {
	"scene", "parse", "render", "png8", "png16", "exr", "done"
};

static void render_options(vc_render_options *ro, int threads)
{
	vc_render_options_default(ro);
	ro->threads = threads;
	ro->shadows = 1;
	memset(&ro->schedule, 0, sizeof ro->schedule);
	ro->schedule.inclusion = 2;
	ro->schedule.neighbour = 2;
	ro->schedule.interpolate = 2;
}

static void framebuffer(vc_framebuffer *fb, result *r)
{
	memset(fb, 0, sizeof *fb);
	fb->width = W;
	fb->height = H;
	fb->rgba = r->rgba;
	fb->depth = r->depth;
	fb->normal = r->normal;
	fb->id = r->id;
}

static int same_bytes(const bytes *a, const bytes *b)
{
	return a->n == b->n && memcmp(a->p, b->p, a->n) == 0;
}

/* Asserts that r matches the reference. */
static void check_same(const result *r, const result *ref, long n)
{
	if (memcmp(r->rgba, ref->rgba, sizeof r->rgba) != 0 ||
	    memcmp(r->depth, ref->depth, sizeof r->depth) != 0 ||
	    memcmp(r->normal, ref->normal, sizeof r->normal) != 0 ||
	    memcmp(r->id, ref->id, sizeof r->id) != 0)
		fail_msg("allocation %ld: the framebuffer differs from the reference", n);
	if (!same_bytes(&r->png8, &ref->png8) || !same_bytes(&r->png16, &ref->png16) ||
	    !same_bytes(&r->exr, &ref->exr))
		fail_msg("allocation %ld: a written file differs from the reference", n);
}

/* A failed stage must say VC_ERR_NOMEM, and only after a failure was
 * injected. */
static void check_failure(vc_status st, int stage, long n)
{
	if (st != VC_ERR_NOMEM)
		fail_msg("allocation %ld: %s returned %d (%s), not VC_ERR_NOMEM",
		         n, stage_name[stage], (int)st, vc_status_str(st));
	if (injected == 0)
		fail_msg("allocation %ld: %s failed with no failed allocation",
		         n, stage_name[stage]);
}

/* After vc_scene_destroy: every block of the scene hook was freed, each
 * with its own size. */
static void check_hook(long n)
{
	if (size_mismatches)
		fail_msg("allocation %ld: %ld calls of the scene hook with a wrong "
		         "osize", n, size_mismatches);
	if (nblocks != 0 || scene_live != 0)
		fail_msg("allocation %ld: %d blocks (%ld bytes) of the scene hook "
		         "leak", n, nblocks, scene_live);
}

/* One write through a sink; on failure the writer is retried with the
 * allocators working and must then succeed. */
static int write_stage(int stage, const vc_framebuffer *fb, bytes *out,
                       long n)
{
	vc_status st;
	for (int attempt = 0; attempt < 2; attempt++) {
		out->n = 0;
		if (stage == ST_EXR)
			st = vc_write_exr_to(to_bytes, out, fb, 0);
		else
			st = vc_write_png_to(to_bytes, out, fb,
			                     stage == ST_PNG16 ? VC_PNG_16BIT : 0);
		if (st == VC_OK)
			return attempt == 0;
		check_failure(st, stage, n);
		armed = 0;
	}
	fail_msg("allocation %ld: %s fails with working allocators", n,
	         stage_name[stage]);
	return 0;
}

/* Runs the pipeline with allocation n failing (and, with fail_after, all
 * later ones); returns the stage that failed first, ST_DONE if none did.
 * Whatever failed is retried with working allocators, so that r ends up
 * complete; it is compared with ref when ref is given. */
static int run(long n, int after, int threads, result *r, const result *ref)
{
	int failed = ST_DONE;
	fail_at = n;
	fail_after = after;
	counted = 0;
	injected = 0;
	scene_live = 0;
	nblocks = 0;
	size_mismatches = 0;
	memset(r->rgba, 0, sizeof r->rgba);
	result_free(r);

	armed = 1;
	vc_scene *s = vc_scene_new_with_allocator(scene_alloc, NULL);
	if (!s) {
		armed = 0;
		if (injected == 0)
			fail_msg("allocation %ld: no scene, yet nothing failed", n);
		return ST_NEW;
	}
	FILE *f = fmemopen((void *)scene_text, sizeof scene_text - 1, "r");
	assert_non_null(f);
	vc_status st = vc_scene_parse_file(s, f, "alloc.scn");
	fclose(f);
	if (st != VC_OK) {
		armed = 0;
		check_failure(st, ST_PARSE, n);
		const vc_error *e = vc_scene_error(s);
		if (e->status != VC_ERR_NOMEM || !e->message[0])
			fail_msg("allocation %ld: the scene's error is %d '%s'", n,
			         (int)e->status, e->message);
		vc_scene_destroy(s);
		check_hook(n);
		return ST_PARSE;
	}

	vc_render_options ro;
	render_options(&ro, threads);
	vc_framebuffer fb;
	framebuffer(&fb, r);
	vc_stats stats;
	st = vc_render(s, &ro, &fb, &stats);
	if (st != VC_OK) {
		check_failure(st, ST_RENDER, n);
		failed = ST_RENDER;
		armed = 0;  /* the scene must still render */
		st = vc_render(s, &ro, &fb, &stats);
		if (st != VC_OK)
			fail_msg("allocation %ld: a render after a failed one: %s", n,
			         vc_status_str(st));
	}
	if (!write_stage(ST_PNG8, &fb, &r->png8, n) && failed == ST_DONE)
		failed = ST_PNG8;
	if (!write_stage(ST_PNG16, &fb, &r->png16, n) && failed == ST_DONE)
		failed = ST_PNG16;
	if (!write_stage(ST_EXR, &fb, &r->exr, n) && failed == ST_DONE)
		failed = ST_EXR;
	vc_scene_destroy(s);
	armed = 0;
	check_hook(n);
	if (ref)
		check_same(r, ref, n);
	return failed;
}

static result *new_result(void)
{
	result *r = __real_calloc(1, sizeof *r);
	assert_non_null(r);
	return r;
}

static void free_result(result *r)
{
	result_free(r);
	free(r);
}

/* Fails allocation n (alone, or with every later one) for every n from 1
 * until the pipeline makes fewer than n allocations. */
static void every_allocation(int after, int threads)
{
	result *ref = new_result(), *r = new_result();
	assert_int_equal(run(0, 0, threads, ref, NULL), ST_DONE);
	long total = counted;
	assert_true(total > 50);  /* the hooks see the pipeline */

	long at[NSTAGES] = { 0 }, absorbed = 0, n;
	for (n = 1; n <= total; n++) {
		int stage = run(n, after, threads, r, ref);
		if (injected == 0)
			fail_msg("allocation %ld of %ld was never made", n, total);
		if (stage == ST_DONE)
			absorbed++;
		at[stage]++;
	}
	/* one beyond the last: nothing fails, everything as the reference */
	assert_int_equal(run(n, after, threads, r, ref), ST_DONE);
	assert_int_equal(injected, 0);
	print_message("%ld allocations (%s, %d thread%s); failures met in "
	              "scene %ld, parse %ld, render %ld, png8 %ld, png16 %ld, "
	              "exr %ld; absorbed with the same result %ld\n", total,
	              after ? "each and all after it" : "each alone", threads,
	              threads == 1 ? "" : "s", at[ST_NEW], at[ST_PARSE],
	              at[ST_RENDER], at[ST_PNG8], at[ST_PNG16], at[ST_EXR],
	              absorbed);
	/* each stage that allocates must have been made to fail */
	assert_true(at[ST_NEW] >= 1);
	assert_true(at[ST_PARSE] >= 1);
	assert_true(at[ST_RENDER] >= 1);
	assert_true(at[ST_PNG8] >= 1 && at[ST_PNG16] >= 1 && at[ST_EXR] >= 1);
	free_result(ref);
	free_result(r);
}

static void test_each_allocation_fails(void **state)
{
	(void)state;
	every_allocation(0, 1);
}

static void test_all_allocations_fail_from_n(void **state)
{
	(void)state;
	every_allocation(1, 2);
}

int main(void)
{
	/* The OpenEXR core allocates through these from now on. */
	exr_set_default_memory_routines(exr_alloc, free);
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_each_allocation_fails),
		cmocka_unit_test(test_all_allocations_fail_from_n),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
