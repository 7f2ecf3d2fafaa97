/*
 * test_default_alloc.c - the scene's default allocator (scene.c) on a
 * scene whose arrays grow past the size from which it asks for huge
 * pages: the compiled arrays are the same as through a plain realloc
 * hook, that hook gets every byte back with the old sizes the library
 * states, and on Linux each large array is one advised mapping (an advice
 * that split it would make realloc copy instead of remapping).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "testutil.h"

/* Spheres in a slanted lattice, enough that the surfaces (184 bytes
 * each) pass 8 MiB. */
#define SPHERES 60000

typedef struct held {
	size_t bytes;
} held;

/* realloc, counting the bytes held by the old sizes the library gives. */
static void *counting_alloc(void *ud, void *ptr, size_t osize, size_t nsize)
{
	held *h = ud;
	if (nsize == 0) {
		free(ptr);
		h->bytes -= osize;
		return NULL;
	}
	void *p = realloc(ptr, nsize);
	if (p)
		h->bytes = h->bytes - osize + nsize;
	return p;
}

static vc_scene *lattice(vc_scene *s)
{
	assert_non_null(s);
	vc_solid *kid = malloc(sizeof *kid * SPHERES);
	assert_non_null(kid);
	for (int i = 0; i < SPHERES; i++) {
		double c[3] = { 3.0 * (i % 40) + 0.25 * (i / 1600),
		                3.0 * (i / 40 % 40), 3.0 * (i / 1600) };
		assert_int_equal(vc_sphere(s, c, 1 + (i % 7) * 0.0625, &kid[i]),
		                 VC_OK);
	}
	vc_solid all;
	assert_int_equal(vc_csg_n(s, VC_UNION, kid, SPHERES, &all), VC_OK);
	free(kid);
	assert_int_equal(vc_object(s, all, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_OK);
	return s;
}

static void same_arrays(const vc_scene *a, const vc_scene *b)
{
	assert_int_equal(a->nsurf, b->nsurf);
	assert_int_equal(a->nrefs, b->nrefs);
	assert_int_equal(a->nprims, b->nprims);
	assert_int_equal(a->nnodes, b->nnodes);
	assert_true(a->nsurf >= SPHERES);
	for (int32_t i = 0; i < a->nsurf; i++) {
		const surface *x = &a->surf[i], *y = &b->surf[i];
		assert_int_equal(x->kind, y->kind);
		assert_memory_equal(x->n, y->n, sizeof x->n);
		assert_memory_equal(&x->d, &y->d, sizeof x->d);
		assert_memory_equal(x->m, y->m, sizeof x->m);
		assert_memory_equal(x->o, y->o, sizeof x->o);
		assert_memory_equal(x->rel, y->rel, sizeof x->rel);
	}
	for (int32_t i = 0; i < a->nrefs; i++) {
		assert_int_equal(a->refs[i].surf, b->refs[i].surf);
		assert_int_equal(a->refs[i].sign, b->refs[i].sign);
	}
	for (int32_t i = 0; i < a->nprims; i++) {
		assert_int_equal(a->prims[i].first, b->prims[i].first);
		assert_int_equal(a->prims[i].count, b->prims[i].count);
		assert_int_equal(a->prims[i].kind, b->prims[i].kind);
	}
	for (int32_t i = 0; i < a->nnodes; i++) {
		const node *x = &a->nodes[i], *y = &b->nodes[i];
		assert_int_equal(x->op, y->op);
		assert_int_equal(x->left, y->left);
		assert_int_equal(x->right, y->right);
		assert_memory_equal(x->env.c, y->env.c, sizeof x->env.c);
		assert_memory_equal(&x->env.r, &y->env.r, sizeof x->env.r);
	}
	assert_memory_equal(a->owner_first, b->owner_first,
	                    sizeof(int32_t) * ((size_t)a->nsurf + 1));
	assert_memory_equal(a->owners, b->owners,
	                    sizeof(int32_t) * (size_t)a->owner_first[a->nsurf]);
}

/* Linux: whether the mapping of /proc/self/smaps that holds [p, p + n)
 * carries the huge-page advice ("hg"): 1 if so, 0 if not or when no
 * single mapping holds the block, -1 when smaps cannot be read or the
 * block does not begin its mapping (an allocator, such as a sanitizer's,
 * that keeps large blocks in arenas: then malloc's own mapping is not
 * what is tested). */
static int advised_mapping(const void *p, size_t n)
{
	FILE *f = fopen("/proc/self/smaps", "r");
	if (!f)
		return -1;
	char line[512];
	int inside = 0, found = 0;
	uintptr_t a = (uintptr_t)p, b = a + n;
	while (fgets(line, sizeof line, f)) {
		unsigned long lo, hi;
		if (sscanf(line, "%lx-%lx ", &lo, &hi) == 2) {
			if (lo <= a && a < hi && a - lo >= 4096) {
				found = -1;  /* inside a larger arena */
				break;
			}
			inside = lo <= a && b <= hi;
			continue;
		}
		if (inside && strncmp(line, "VmFlags:", 8) == 0) {
			found = strstr(line, " hg") ? 1 : 2;
			break;
		}
	}
	fclose(f);
	return found == -1 ? -1 : found == 1;
}

static void test_default_matches_plain(void **state)
{
	(void)state;
	held h = { 0 };
	vc_scene *plain = lattice(vc_scene_new_with_allocator(counting_alloc, &h));
	vc_scene *dflt = lattice(vc_scene_new());
	same_arrays(dflt, plain);
	size_t bytes = sizeof(surface) * (size_t)dflt->nsurf;
	assert_true(bytes > ((size_t)8 << 20));
	int adv = advised_mapping(dflt->surf, bytes);
#ifdef __linux__
	FILE *thp = fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
	char mode[128] = "";
	if (thp) {
		if (!fgets(mode, sizeof mode, thp))
			mode[0] = 0;
		fclose(thp);
	}
	/* where the kernel offers huge pages the advice must be there, on
	 * one mapping that holds the whole array */
	if (adv >= 0 && thp && !strstr(mode, "[never]"))
		assert_int_equal(adv, 1);
#else
	(void)adv;
#endif
	vc_scene_destroy(dflt);
	vc_scene_destroy(plain);
	assert_int_equal(h.bytes, 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_default_matches_plain),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
