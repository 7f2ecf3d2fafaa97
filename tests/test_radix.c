/*
 * test_radix.c - the radix sort (radix.c) against a stable comparison
 * sort, its keys against the order of doubles, and the balanced trees
 * compile.c builds on it against their definition: a group of n bounded
 * operands split at its median, the lower n / 2 in the order of (centre
 * on the axis of the centres' longest extent, node) on the left.
 */
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "radix.h"
#include "testutil.h"

/* ---- the sort ------------------------------------------------------------ */

static int by_key_then_item(const void *pa, const void *pb)
{
	const radix_entry *a = pa, *b = pb;
	if (a->h != b->h)
		return a->h < b->h ? -1 : 1;
	return a->item < b->item ? -1 : a->item > b->item;
}

static void test_sort_stable(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	uint64_t seed = 0x5eed;
	/* by insertion (up to 64), by bytes, and by 16 bits from 65536 */
	for (int round = 0; round < 48; round++) {
		size_t n = round < 4 ? (size_t)round :
		           round < 12 ? 60 + (size_t)round :
		           round < 44 ? 1 + (size_t)(3000 * tu_rand(&seed)) :
		           65536 + (size_t)(20000 * tu_rand(&seed));
		radix_entry *e = malloc(sizeof *e * (n ? n : 1));
		radix_entry *want = malloc(sizeof *want * (n ? n : 1));
		assert_true(e && want);
		/* keys from few values in chosen digits, so that some passes
		 * see one digit everywhere and others many ties */
		int kind = round % 4;
		for (size_t i = 0; i < n; i++) {
			uint64_t r = (uint64_t)(16 * tu_rand(&seed));
			uint64_t h = kind == 0 ? r << 48 : kind == 1 ? r << 16 | 7 :
			             kind == 2 ? (uint64_t)(tu_rand(&seed) * 0x1p63) * 2 + (r & 1) :
			             r * 0x0001000100010001u;
			e[i].h = h;
			e[i].item = (int32_t)i;
		}
		memcpy(want, e, sizeof *e * n);
		/* items ascending: sorting by (key, item) is the stable order */
		qsort(want, n, sizeof *want, by_key_then_item);
		assert_true(radix_sort(s, e, n));
		for (size_t i = 0; i < n; i++) {
			assert_true(e[i].h == want[i].h);
			assert_int_equal(e[i].item, want[i].item);
		}
		free(e);
		free(want);
	}
	vc_scene_destroy(s);
}

static void test_keys_ordered(void **state)
{
	(void)state;
	const double v[] = { -INFINITY, -1e300, -2.5, -1, -0x1p-1074, -0.0, 0.0,
	                     0x1p-1074, 0x1p-1022, 1e-300, 0.5, 1, 3, 1e300,
	                     INFINITY };
	size_t n = sizeof v / sizeof v[0];
	for (size_t i = 0; i < n; i++)
		for (size_t j = 0; j < n; j++) {
			uint64_t a = radix_key(v[i]), b = radix_key(v[j]);
			assert_int_equal(v[i] < v[j], a < b);
			assert_int_equal(v[i] == v[j], a == b);
		}
}

/* ---- balanced trees ------------------------------------------------------ */

/* The leaf nodes under node i, appended to out (post-order numbering:
 * every node below i is smaller). */
static void leaves_under(const vc_scene *s, int32_t i, int32_t *out,
                         int32_t *n)
{
	const node *nd = &s->nodes[i];
	if (nd->op == N_LEAF) {
		out[(*n)++] = i;
		return;
	}
	leaves_under(s, nd->left, out, n);
	leaves_under(s, nd->right, out, n);
}

static int g_axis;
static const vc_scene *g_scene;

static int by_centre_then_node(const void *pa, const void *pb)
{
	int32_t a = *(const int32_t *)pa, b = *(const int32_t *)pb;
	double ca = g_scene->nodes[a].env.c[g_axis];
	double cb = g_scene->nodes[b].env.c[g_axis];
	if (ca != cb)
		return ca < cb ? -1 : 1;
	return a < b ? -1 : a > b;
}

static int cmp_i32(const void *pa, const void *pb)
{
	int32_t a = *(const int32_t *)pa, b = *(const int32_t *)pb;
	return a < b ? -1 : a > b;
}

/* Every union node of s splits its leaves as the definition says; how
 * many were checked. */
static int check_balanced(const vc_scene *s)
{
	int checked = 0;
	int32_t n = s->nnodes;
	int32_t *all = malloc(sizeof(int32_t) * (size_t)n);
	int32_t *left = malloc(sizeof(int32_t) * (size_t)n);
	assert_true(all && left);
	g_scene = s;
	for (int32_t i = 0; i < n; i++) {
		if (s->nodes[i].op != N_UNION)
			continue;
		int32_t m = 0, nl = 0;
		leaves_under(s, i, all, &m);
		leaves_under(s, s->nodes[i].left, left, &nl);
		double lo[3], hi[3];
		for (int k = 0; k < 3; k++)
			lo[k] = hi[k] = s->nodes[all[0]].env.c[k];
		for (int32_t j = 1; j < m; j++)
			for (int k = 0; k < 3; k++) {
				double c = s->nodes[all[j]].env.c[k];
				lo[k] = c < lo[k] ? c : lo[k];
				hi[k] = c > hi[k] ? c : hi[k];
			}
		g_axis = 0;
		for (int k = 1; k < 3; k++)
			if (hi[k] - lo[k] > hi[g_axis] - lo[g_axis])
				g_axis = k;
		qsort(all, (size_t)m, sizeof(int32_t), by_centre_then_node);
		assert_int_equal(nl, m / 2);
		qsort(all, (size_t)nl, sizeof(int32_t), cmp_i32);
		qsort(left, (size_t)nl, sizeof(int32_t), cmp_i32);
		for (int32_t j = 0; j < nl; j++)
			assert_int_equal(all[j], left[j]);
		checked++;
	}
	free(all);
	free(left);
	return checked;
}

static void test_balanced_trees(void **state)
{
	(void)state;
	uint64_t seed = 0xba1a;
	int checked = 0;
	for (int round = 0; round < 12; round++) {
		int count = 1 + (int)(400 * tu_rand(&seed));
		/* coordinates from a few values: ties on every axis, equal
		 * extents, whole columns of one centre */
		int levels = 1 + round % 4;
		size_t cap = 64 + 80 * (size_t)count, len = 0;
		char *text = malloc(cap);
		assert_non_null(text);
		len += (size_t)snprintf(text + len, cap - len, "object union {\n");
		for (int i = 0; i < count; i++) {
			int c[3];
			for (int k = 0; k < 3; k++)
				c[k] = (int)(levels * tu_rand(&seed)) * (round % 3 == k ? 0 : 3);
			len += (size_t)snprintf(text + len, cap - len,
			                        "sphere { center %d %d %d radius %.3g }\n",
			                        c[0], c[1], c[2],
			                        0.5 + tu_rand(&seed));
		}
		len += (size_t)snprintf(text + len, cap - len, "}\n");
		vc_scene *s = vc_scene_new();
		assert_non_null(s);
		assert_int_equal(vc_scene_parse(s, text, len, "balanced"), VC_OK);
		checked += check_balanced(s);
		vc_scene_destroy(s);
		free(text);
	}
	assert_true(checked > 1000);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_sort_stable),
		cmocka_unit_test(test_keys_ordered),
		cmocka_unit_test(test_balanced_trees),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
