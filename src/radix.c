/*
 * radix.c - a least-significant-digit radix sort of (key, item) pairs:
 * n log n comparison sorts of a million keys were a twentieth of a
 * compile (merge.c's sweep order, compile.c's balanced trees).
 */
#include <string.h>

#include "radix.h"

/* Below this many entries an insertion sort costs less than one pass
 * over the counts. */
#define RADIX_SMALL 64

static void insertion_sort(radix_entry *e, size_t n)
{
	for (size_t i = 1; i < n; i++) {
		radix_entry x = e[i];
		size_t j = i;
		for (; j > 0 && e[j - 1].h > x.h; j--)
			e[j] = e[j - 1];
		e[j] = x;
	}
}

bool radix_sort(const vc_scene *s, radix_entry *e, size_t n)
{
	if (n <= RADIX_SMALL) {
		insertion_sort(e, n);
		return true;
	}
	/* digits of 8 bits while the counts would outweigh the entries */
	int bits = n < 65536 ? 8 : 16, passes = 64 / bits;
	size_t nd = (size_t)1 << bits, mask = nd - 1;
	radix_entry *tmp = vc__alloc(s, sizeof(radix_entry) * n);
	size_t *cnt = vc__alloc(s, sizeof(size_t) * nd);
	if (!tmp || !cnt) {
		vc__free(s, tmp, sizeof(radix_entry) * n);
		vc__free(s, cnt, sizeof(size_t) * nd);
		return false;
	}
	radix_entry *from = e, *to = tmp;
	for (int pass = 0; pass < passes; pass++) {
		int shift = bits * pass;
		memset(cnt, 0, sizeof(size_t) * nd);
		for (size_t i = 0; i < n; i++)
			cnt[(from[i].h >> shift) & mask]++;
		/* a digit every key shares moves nothing: the low bits of
		 * doubles with short mantissas (whole coordinates), mostly */
		if (cnt[(from[0].h >> shift) & mask] == n)
			continue;
		size_t sum = 0;
		for (size_t d = 0; d < nd; d++) {
			size_t c = cnt[d];
			cnt[d] = sum;
			sum += c;
		}
		for (size_t i = 0; i < n; i++)
			to[cnt[(from[i].h >> shift) & mask]++] = from[i];
		radix_entry *t = from;
		from = to;
		to = t;
	}
	/* an odd number of passes moved: the result is in tmp */
	if (from != e)
		memcpy(e, from, sizeof(radix_entry) * n);
	vc__free(s, tmp, sizeof(radix_entry) * n);
	vc__free(s, cnt, sizeof(size_t) * nd);
	return true;
}

uint64_t radix_key(double x)
{
	uint64_t b;
	x += 0.0;  /* -0 + 0 is +0 */
	memcpy(&b, &x, sizeof b);
	return b >> 63 ? ~b : b | (UINT64_C(1) << 63);
}
