/*
 * radix.c - a least-significant-digit radix sort of (key, item) pairs:
 * n log n comparison sorts of a million keys were a twentieth of a
 * compile (merge.c's sweep order, compile.c's balanced trees).
 */
#include <string.h>

#include "radix.h"

bool radix_sort(const vc_scene *s, radix_entry *e, size_t n)
{
	if (n == 0)
		return true;
	radix_entry *tmp = vc__alloc(s, sizeof(radix_entry) * n);
	size_t *cnt = vc__alloc(s, sizeof(size_t) * 65536);
	if (!tmp || !cnt) {
		vc__free(s, tmp, sizeof(radix_entry) * n);
		vc__free(s, cnt, sizeof(size_t) * 65536);
		return false;
	}
	radix_entry *from = e, *to = tmp;
	for (int pass = 0; pass < 4; pass++) {
		int shift = 16 * pass;
		memset(cnt, 0, sizeof(size_t) * 65536);
		for (size_t i = 0; i < n; i++)
			cnt[(from[i].h >> shift) & 0xffff]++;
		/* a digit every key shares moves nothing: the low bits of
		 * doubles with short mantissas (whole coordinates), mostly */
		if (cnt[(from[0].h >> shift) & 0xffff] == n)
			continue;
		size_t sum = 0;
		for (size_t d = 0; d < 65536; d++) {
			size_t c = cnt[d];
			cnt[d] = sum;
			sum += c;
		}
		for (size_t i = 0; i < n; i++)
			to[cnt[(from[i].h >> shift) & 0xffff]++] = from[i];
		radix_entry *t = from;
		from = to;
		to = t;
	}
	/* an odd number of passes moved: the result is in tmp */
	if (from != e)
		memcpy(e, from, sizeof(radix_entry) * n);
	vc__free(s, tmp, sizeof(radix_entry) * n);
	vc__free(s, cnt, sizeof(size_t) * 65536);
	return true;
}

uint64_t radix_key(double x)
{
	uint64_t b;
	x += 0.0;  /* -0 + 0 is +0 */
	memcpy(&b, &x, sizeof b);
	return b >> 63 ? ~b : b | (UINT64_C(1) << 63);
}
