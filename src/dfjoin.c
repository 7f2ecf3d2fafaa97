/*
 * dfjoin.c - a raw deflate stream that ends, reopened (RFC 1951).
 *
 * A deflate stream ends with the block whose BFINAL bit is set, and that
 * block's place is known only by reading the stream: the lengths of
 * Huffman-coded blocks are in their symbols.  So the blocks are read as
 * an inflater reads them (canonical Huffman codes decoded a bit at a
 * time, the extra bits skipped), without the output, which costs a few
 * instructions per bit of the compressed stream: little beside the
 * compression of what is mostly flat pictures.
 */
#include <string.h>

#include "dfjoin.h"

#define DF_MAXBITS 15

typedef struct df_bits {
	const uint8_t *b;
	size_t nbits;    /* of the stream */
	size_t pos;      /* the next bit */
	int bad;         /* read past the end */
} df_bits;

/* The next n bits (n <= 16), the first the least significant. */
static unsigned df_get(df_bits *r, int n)
{
	unsigned v = 0;
	if (r->pos + (size_t)n > r->nbits) {
		r->bad = 1;
		r->pos = r->nbits;
		return 0;
	}
	for (int i = 0; i < n; i++, r->pos++)
		v |= (unsigned)(r->b[r->pos >> 3] >> (r->pos & 7) & 1) << i;
	return v;
}

/* A canonical Huffman code: how many codes of each length, and the
 * symbols in the order of their codes. */
typedef struct df_huff {
	uint16_t count[DF_MAXBITS + 1];
	uint16_t sym[288];
} df_huff;

/* The code of the lengths len[0, n); -1 when over-subscribed, else the
 * number of codes left unused (0 for a complete code). */
static int df_build(df_huff *h, const uint8_t *len, int n)
{
	uint16_t offs[DF_MAXBITS + 2];
	memset(h->count, 0, sizeof h->count);
	for (int i = 0; i < n; i++)
		h->count[len[i]]++;
	h->count[0] = 0;
	int left = 1;
	for (int l = 1; l <= DF_MAXBITS; l++) {
		left = 2 * left - h->count[l];
		if (left < 0)
			return -1;
	}
	offs[1] = 0;
	for (int l = 1; l <= DF_MAXBITS; l++)
		offs[l + 1] = (uint16_t)(offs[l] + h->count[l]);
	for (int i = 0; i < n; i++)
		if (len[i] != 0)
			h->sym[offs[len[i]]++] = (uint16_t)i;
	return left;
}

/* The next symbol of code h, or -1.  Codes are sent from their most
 * significant bit; those of one length are consecutive numbers, the
 * first of them twice the end of the codes one bit shorter. */
static int df_decode(df_bits *r, const df_huff *h)
{
	int code = 0, first = 0, index = 0;
	for (int l = 1; l <= DF_MAXBITS; l++) {
		code |= (int)df_get(r, 1);
		int count = h->count[l];
		if (code - first < count)
			return h->sym[index + code - first];
		index += count;
		first = (first + count) << 1;
		code <<= 1;
	}
	return -1;
}

/* Extra bits of the length codes 257..285 and of the distance codes. */
static const uint8_t df_lext[29] = {
	0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2,
	3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
static const uint8_t df_dext[30] = {
	0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6,
	7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};

/* A Huffman-coded block's symbols, up to its end-of-block; 0 or -1. */
static int df_codes(df_bits *r, const df_huff *lit, const df_huff *dist)
{
	for (;;) {
		int s = df_decode(r, lit);
		if (s < 0 || r->bad)
			return -1;
		if (s < 256)
			continue;
		if (s == 256)
			return 0;
		if (s - 257 >= 29)
			return -1;
		df_get(r, df_lext[s - 257]);
		int d = df_decode(r, dist);
		if (d < 0 || d >= 30)
			return -1;
		df_get(r, df_dext[d]);
	}
}

static int df_fixed(df_bits *r)
{
	uint8_t len[288 + 30];
	df_huff lit, dist;
	for (int i = 0; i < 288; i++)
		len[i] = i < 144 ? 8 : i < 256 ? 9 : i < 280 ? 7 : 8;
	for (int i = 0; i < 30; i++)
		len[288 + i] = 5;
	df_build(&lit, len, 288);
	df_build(&dist, len + 288, 30);
	return df_codes(r, &lit, &dist);
}

static int df_dynamic(df_bits *r)
{
	static const uint8_t order[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5,
	                                  11, 4, 12, 3, 13, 2, 14, 1, 15};
	uint8_t len[286 + 30];
	df_huff lc, lit, dist;
	int nlen = (int)df_get(r, 5) + 257, ndist = (int)df_get(r, 5) + 1;
	int ncode = (int)df_get(r, 4) + 4;
	if (nlen > 286 || ndist > 30)
		return -1;
	memset(len, 0, sizeof len);
	for (int i = 0; i < ncode; i++)
		len[order[i]] = (uint8_t)df_get(r, 3);
	if (df_build(&lc, len, 19) != 0)
		return -1;
	memset(len, 0, sizeof len);
	for (int i = 0; i < nlen + ndist; ) {
		int s = df_decode(r, &lc);
		if (s < 0 || r->bad)
			return -1;
		if (s < 16) {
			len[i++] = (uint8_t)s;
			continue;
		}
		int v = 0, rep;
		if (s == 16) {
			if (i == 0)
				return -1;
			v = len[i - 1];
			rep = 3 + (int)df_get(r, 2);
		} else if (s == 17) {
			rep = 3 + (int)df_get(r, 3);
		} else {
			rep = 11 + (int)df_get(r, 7);
		}
		if (i + rep > nlen + ndist)
			return -1;
		while (rep-- > 0)
			len[i++] = (uint8_t)v;
	}
	if (len[256] == 0 || df_build(&lit, len, nlen) < 0 ||
	    df_build(&dist, len + nlen, ndist) < 0)
		return -1;
	return df_codes(r, &lit, &dist);
}

size_t dfjoin_reopen(uint8_t *buf, size_t len)
{
	df_bits r = {buf, 8 * len, 0, 0};
	size_t head;
	unsigned final;
	do {
		head = r.pos;
		final = df_get(&r, 1);
		unsigned type = df_get(&r, 2);
		int ok;
		if (type == 0) {
			r.pos = (r.pos + 7) & ~(size_t)7;
			unsigned n = df_get(&r, 16), nn = df_get(&r, 16);
			ok = n == (~nn & 0xffffu) && r.pos + 8 * (size_t)n <= r.nbits;
			r.pos += 8 * (size_t)n;
		} else if (type == 1) {
			ok = df_fixed(&r) == 0;
		} else if (type == 2) {
			ok = df_dynamic(&r) == 0;
		} else {
			ok = 0;
		}
		if (!ok || r.bad)
			return 0;
	} while (!final);
	/* BFINAL off; then, from the end of the last block, the header of a
	 * stored block (BFINAL 0, type 00), zeros to the byte boundary, and
	 * its length 0 and that length's complement */
	size_t end = r.pos, stored = (end + 3 + 7) >> 3;
	buf[head >> 3] &= (uint8_t)~(1u << (head & 7));
	if (end & 7)
		buf[end >> 3] &= (uint8_t)((1u << (end & 7)) - 1);
	for (size_t i = (end + 7) >> 3; i < stored; i++)
		buf[i] = 0;
	buf[stored] = 0;
	buf[stored + 1] = 0;
	buf[stored + 2] = 0xff;
	buf[stored + 3] = 0xff;
	return stored + 4;
}
