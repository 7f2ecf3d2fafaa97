/*
 * test_dfjoin.c - raw deflate streams reopened and joined (dfjoin.c):
 * pieces compressed by libdeflate at levels that make stored, fixed and
 * dynamic Huffman blocks, every piece but the last reopened, joined and
 * inflated by zlib as one stream, give back the pieces' bytes in order;
 * a cut or damaged stream is refused.
 */
#include <libdeflate.h>
#include <zlib.h>

#include "dfjoin.h"
#include "testutil.h"

/* n bytes of kind: 0 random (stored blocks), 1 runs with noise, 2 text
 * like (dynamic blocks), 3 a handful (one fixed block). */
static void fill(uint8_t *b, size_t n, int kind, uint64_t *seed)
{
	for (size_t i = 0; i < n; i++) {
		double u = tu_rand(seed);
		if (kind == 0)
			b[i] = (uint8_t)(256 * u);
		else if (kind == 1)
			b[i] = u < 0.02 ? (uint8_t)(256 * tu_rand(seed))
			                : (uint8_t)(i / 1000);
		else
			b[i] = (uint8_t)("abcdefgh  ,.\n"[(int)(13 * u)]);
	}
}

/* Compresses the pieces, joins them and inflates the whole. */
static void join_and_check(const size_t *len, int npieces, int level,
                           uint64_t *seed)
{
	struct libdeflate_compressor *c = libdeflate_alloc_compressor(level);
	assert_non_null(c);
	size_t total = 0, cap = 0;
	for (int i = 0; i < npieces; i++) {
		total += len[i];
		cap += libdeflate_deflate_compress_bound(c, len[i]) + DFJOIN_EXTRA;
	}
	uint8_t *raw = malloc(total + 1), *z = malloc(cap), *back = malloc(total + 1);
	assert_true(raw && z && back);
	size_t at = 0, nz = 0;
	for (int i = 0; i < npieces; i++) {
		int kind = len[i] < 16 ? 3 : (int)((unsigned)(i + level) % 3);
		fill(raw + at, len[i], kind, seed);
		size_t room = libdeflate_deflate_compress_bound(c, len[i]);
		size_t k = libdeflate_deflate_compress(c, raw + at, len[i],
		                                       z + nz, room);
		assert_true(k > 0);
		if (i + 1 < npieces) {
			size_t r = dfjoin_reopen(z + nz, k);
			assert_true(r > 0 && r <= k + DFJOIN_EXTRA);
			k = r;
		}
		at += len[i];
		nz += k;
	}
	z_stream zs;
	memset(&zs, 0, sizeof zs);
	assert_int_equal(inflateInit2(&zs, -15), Z_OK);
	zs.next_in = z;
	zs.avail_in = (uInt)nz;
	zs.next_out = back;
	zs.avail_out = (uInt)(total + 1);
	assert_int_equal(inflate(&zs, Z_FINISH), Z_STREAM_END);
	assert_int_equal(zs.total_out, total);
	assert_int_equal(zs.avail_in, 0);  /* the stream ends where the last piece does */
	assert_memory_equal(back, raw, total);
	inflateEnd(&zs);
	libdeflate_free_compressor(c);
	free(raw);
	free(z);
	free(back);
}

static void test_join_levels(void **state)
{
	(void)state;
	uint64_t seed = 0x5eed1234;
	static const size_t sizes[][4] = {
		{70000, 123457, 1, 4096},
		{0, 5, 300000, 17},
		{1 << 20, 65536, 65535, 3},
	};
	static const int levels[] = {0, 1, 6, 12};
	for (size_t l = 0; l < sizeof levels / sizeof levels[0]; l++)
		for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++)
			join_and_check(sizes[k], 4, levels[l], &seed);
}

/* A stream cut short, or with a block type 3, is not a stream. */
static void test_refuses(void **state)
{
	(void)state;
	uint64_t seed = 99;
	size_t n = 50000;
	uint8_t *raw = malloc(n), *z = malloc(2 * n + 64);
	assert_true(raw && z);
	fill(raw, n, 2, &seed);
	struct libdeflate_compressor *c = libdeflate_alloc_compressor(6);
	size_t k = libdeflate_deflate_compress(c, raw, n, z, 2 * n);
	assert_true(k > 10);
	assert_int_equal(dfjoin_reopen(z, k / 2), 0);
	assert_int_equal(dfjoin_reopen(z, 1), 0);
	z[0] |= 6;  /* BTYPE 11 */
	assert_int_equal(dfjoin_reopen(z, k), 0);
	libdeflate_free_compressor(c);
	free(raw);
	free(z);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_join_levels),
		cmocka_unit_test(test_refuses),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
