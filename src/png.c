/*
 * png.c - PNG writer, encoded here rather than through libpng: the one
 * zlib stream is cut into pieces of rows that are filtered and deflated
 * independently on several threads (libdeflate, a stream each) and
 * joined, every piece but the last reopened after its final block
 * (dfjoin.c) and the Adler-32 sums combined, so that a picture can also
 * be written band by band while the rest of it renders (png_rows()).
 *
 * What renders look like decides the settings: large flat backgrounds and
 * smooth shading, where the Up filter turns most bytes to zeros.  Measured
 * on the paper objects at 1920x1080 (callgrind, one thread) against
 * libpng's defaults (adaptive filters, zlib level 6): libdeflate's level
 * 6 takes about half of zlib's instructions at level 6 for 0.99 to 1.11
 * times libpng's bytes; its levels 1 to 4 save little more and give up to
 * 1.6 times the bytes (decaucho), past the 1.3 allowed.  The chunks are
 * those libpng's simplified API writes: sRGB for 8-bit sRGB, gAMA 1.0
 * and cHRM for 16-bit linear.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <libdeflate.h>
#include <png.h>
#include <zlib.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "dfjoin.h"
#include "internal.h"
#include "outfile.h"
#include "threads.h"
#include "writer.h"

#define PNG_LEVEL 6                 /* libdeflate's: see the top comment */
#define PNG_PIECE_BYTES (256 << 10) /* raw bytes a piece has at least */
#define PNG_PIECE_MAX (16 << 20)   /* ... and at most, rows allowing */
#define PNG_IDAT_MAX (1u << 30)     /* bytes in one IDAT chunk at most */

/* [0, 1]; NaN becomes 0 so that a bad sample cannot make a bad code. */
static double png_clamp01(float v)
{
	if (!(v > 0.0f))
		return 0.0;
	if (v >= 1.0f)
		return 1.0;
	return (double)v;
}

/* The sRGB transfer function (IEC 61966-2-1), linear -> encoded. */
static double png_srgb_encode(double v)
{
	if (v <= 0.0031308)
		return 12.92 * v;
	return 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

static uint8_t png_code8(double v)
{
	return (uint8_t)(v * 255.0 + 0.5);
}

static uint16_t png_code16(double v)
{
	return (uint16_t)(v * 65535.0 + 0.5);
}

static uint8_t png_srgb8(float v)
{
	return png_code8(png_srgb_encode(png_clamp01(v)));
}

static uint32_t png_bits(float v)
{
	uint32_t b;
	memcpy(&b, &v, sizeof b);
	return b;
}

/* step[c] is the least float whose sRGB code is above c, found by
 * bisection over the bit patterns of the floats in [0, 1] (ordered as
 * their patterns are), so that the tables give exactly the code the
 * formula gives.  bucket[k] is the code of the least float whose bit
 * pattern shifted by PNG_BUCKET_SHIFT is k: a float's code is then its
 * bucket's, plus the steps past it, of which there is at most one. */
#define PNG_BUCKET_SHIFT 15
#define PNG_BUCKETS ((0x3f800000u >> PNG_BUCKET_SHIFT) + 1)

struct png_srgb {
	float step[255];
	uint8_t bucket[PNG_BUCKETS];
};

static void png_srgb_tables(struct png_srgb *t)
{
	for (int c = 0; c < 255; c++) {
		uint32_t lo = 0, hi = 0x3f800000u;  /* 0.0f .. 1.0f */
		while (lo < hi) {
			uint32_t mid = lo + (hi - lo) / 2;
			float v;
			memcpy(&v, &mid, sizeof v);
			if (png_srgb8(v) > c)
				hi = mid;
			else
				lo = mid + 1;
		}
		memcpy(&t->step[c], &lo, sizeof t->step[c]);
	}
	int code = 0;
	for (uint32_t k = 0; k < PNG_BUCKETS; k++) {
		uint32_t b = k << PNG_BUCKET_SHIFT;
		while (code < 255 && png_bits(t->step[code]) <= b)
			code++;
		t->bucket[k] = (uint8_t)code;
	}
}

static uint8_t png_srgb_lookup(const struct png_srgb *t, float v)
{
	if (!(v > 0))
		return 0;  /* also NaN */
	if (v >= 1)
		return 255;
	int code = t->bucket[png_bits(v) >> PNG_BUCKET_SHIFT];
	while (code < 255 && t->step[code] <= v)
		code++;
	return (uint8_t)code;
}

/* Channel c of the pixel px as PNG stores it: the framebuffer holds
 * colour premultiplied by alpha (vecino.h), PNG straight alpha; alpha 1
 * (every opaque picture) is left alone, bit for bit. */
static float png_straight(const float *px, int c)
{
	float a = px[3];
	if (c == 3 || !(a < 1))
		return px[c];
	return a > 0 ? px[c] / a : 0;
}

/* One row of n pixels in the file's layout.  8-bit: colour sRGB-encoded,
 * alpha straight and linear.  16-bit: linear, straight alpha, big-endian. */
static void png_convert(const png_state *p, uint8_t *dst, const float *src,
                        size_t n)
{
	if (!p->bits16) {
		for (size_t i = 0; i < n; i++, src += 4, dst += 4) {
			/* renders repeat pixels (the background, flat faces):
			 * a pixel like the one before has its codes */
			if (i > 0 && memcmp(src, src - 4, 4 * sizeof *src) == 0) {
				memcpy(dst, dst - 4, 4);
				continue;
			}
			for (int c = 0; c < 3; c++)
				dst[c] = png_srgb_lookup(p->srgb, png_straight(src, c));
			dst[3] = png_code8(png_clamp01(src[3]));
		}
		return;
	}
	for (size_t i = 0; i < n; i++, src += 4, dst += 8)
		for (int c = 0; c < 4; c++) {
			uint16_t v = png_code16(png_clamp01(png_straight(src, c)));
			dst[2 * c] = (uint8_t)(v >> 8);
			dst[2 * c + 1] = (uint8_t)v;
		}
}

/* A piece of the zlib stream: rows [y0, y0 + rows) of the picture, from
 * the caller's floats or already filtered (the open piece of a band). */
typedef struct png_piece {
	const float *rgba;     /* its first row; NULL: raw holds it filtered */
	const float *above;    /* the row above it, NULL at the top ... */
	const uint8_t *above8; /* ... or that row as in the file */
	const uint8_t *raw;
	int rows, last;        /* last: the stream ends with it */
	uint8_t *z;            /* its deflated bytes, cap of them at most */
	size_t nz, cap;
	uint32_t adler;        /* of its filtered bytes */
	size_t nraw;
	int err;               /* VC_OK or a vc_status */
} png_piece;

/* A thread's scratch: a piece's filtered rows, and two rows as they are
 * in the file, the one above and the current one. */
typedef struct png_scratch {
	uint8_t *buf, *prev, *cur;
} png_scratch;

/* The Up filter, d[i] = c[i] - u[i] for i < n: sixteen bytes at a time
 * with SSE2, else (and after) eight at a time in a 64-bit word, whose
 * bytes' differences cannot borrow from each other (each minuend's top
 * bit set, each subtrahend's cleared, the true top bits put back after),
 * so the word's byte order does not matter. */
static void png_up(uint8_t *d, const uint8_t *c, const uint8_t *u, size_t n)
{
	const uint64_t top = 0x8080808080808080u;
	size_t i = 0;
#ifdef __SSE2__
	for (; i + 16 <= n; i += 16) {
		__m128i a = _mm_loadu_si128((const __m128i *)(const void *)(c + i));
		__m128i b = _mm_loadu_si128((const __m128i *)(const void *)(u + i));
		_mm_storeu_si128((__m128i *)(void *)(d + i), _mm_sub_epi8(a, b));
	}
#endif
	for (; i + 8 <= n; i += 8) {
		uint64_t a, b, r;
		memcpy(&a, c + i, sizeof a);
		memcpy(&b, u + i, sizeof b);
		r = ((a | top) - (b & ~top)) ^ ((a ^ ~b) & top);
		memcpy(d + i, &r, sizeof r);
	}
	for (; i < n; i++)
		d[i] = (uint8_t)(c[i] - u[i]);
}

/* rows rows from rgba into out, each its filter byte (Up) and its bytes
 * filtered against the row above, which *prev holds and, after, the last
 * of these rows (*cur is scratch). */
static void png_filter(const png_state *p, uint8_t *out, const float *rgba,
                       int rows, uint8_t **prev, uint8_t **cur)
{
	size_t rb = p->rowbytes;
	for (int r = 0; r < rows; r++, out += rb + 1) {
		uint8_t *t = *cur;
		png_convert(p, t, rgba + (size_t)r * 4 * (size_t)p->width,
		            (size_t)p->width);
		out[0] = 2;  /* Up */
		png_up(out + 1, t, *prev, rb);
		*cur = *prev;
		*prev = t;
	}
}

/* Filters (Up) and deflates one piece, with compressor ld; thread-safe.
 * Its memory is allocated before, on the calling thread, so that nothing
 * here can fail for want of it. */
static void png_piece_run(const png_state *p, png_piece *pc, png_scratch *sc,
                          struct libdeflate_compressor *ld)
{
	size_t rb = p->rowbytes, line = rb + 1;
	const uint8_t *raw = pc->raw;

	pc->nraw = line * (size_t)pc->rows;
	if (pc->rgba != NULL) {
		uint8_t *prev = sc->prev, *cur = sc->cur;
		if (pc->above != NULL)
			png_convert(p, prev, pc->above, (size_t)p->width);
		else if (pc->above8 != NULL)
			memcpy(prev, pc->above8, rb);
		else
			memset(prev, 0, rb);  /* the filter's row above the first */
		png_filter(p, sc->buf, pc->rgba, pc->rows, &prev, &cur);
		raw = sc->buf;
	}
	pc->adler = libdeflate_adler32(1, raw, pc->nraw);
	pc->nz = libdeflate_deflate_compress(ld, raw, pc->nraw, pc->z,
	                                     pc->cap - DFJOIN_EXTRA);
	if (pc->nz > 0 && !pc->last)
		pc->nz = dfjoin_reopen(pc->z, pc->nz);
	/* neither fails on a buffer of the bound's size: an internal error */
	pc->err = pc->nz > 0 ? VC_OK : VC_ERR_IO;
}

typedef struct png_wave {
	const png_state *p;
	png_piece *pc;
	png_scratch *sc;  /* one a thread */
} png_wave;

static void png_piece_task(void *ctx, int i, int thread)
{
	png_wave *w = ctx;
	png_piece_run(w->p, &w->pc[i], &w->sc[thread], w->p->ld[thread]);
}

static void png_put32(uint8_t *b, uint32_t v)
{
	b[0] = (uint8_t)(v >> 24);
	b[1] = (uint8_t)(v >> 16);
	b[2] = (uint8_t)(v >> 8);
	b[3] = (uint8_t)v;
}

/* Writes one chunk: length, type, data, CRC of type and data. */
static vc_status png_chunk(png_state *p, const char type[4],
                           const uint8_t *data, size_t len)
{
	uint8_t head[8], tail[4];
	uLong crc = crc32(0L, Z_NULL, 0);

	png_put32(head, (uint32_t)len);
	memcpy(head + 4, type, 4);
	crc = crc32(crc, head + 4, 4);
	if (len > 0)
		crc = crc32(crc, data, (uInt)len);
	png_put32(tail, (uint32_t)crc);
	if (p->write(p->ctx, head, 8) != 0 ||
	    (len > 0 && p->write(p->ctx, data, len) != 0) ||
	    p->write(p->ctx, tail, 4) != 0)
		return VC_ERR_IO;
	return VC_OK;
}

/* The IDAT bytes of one piece, cut to chunks no larger than PNG_IDAT_MAX.
 * The zlib stream is what the IDAT chunks hold one after the other: its
 * two-byte header (deflate, 32 KiB window) goes in an IDAT of its own
 * before the first piece, its Adler-32 in one after the last. */
static vc_status png_emit(png_state *p, const png_piece *pc)
{
	static const uint8_t head[2] = {0x78, 0x01};
	vc_status st = VC_OK;

	if (!p->started) {
		st = png_chunk(p, "IDAT", head, sizeof head);
		p->started = 1;
	}
	p->adler = adler32_combine(p->adler, pc->adler, (z_off_t)pc->nraw);
	for (size_t off = 0; off < pc->nz && st == VC_OK; ) {
		size_t n = pc->nz - off > PNG_IDAT_MAX ? PNG_IDAT_MAX
		                                       : pc->nz - off;
		st = png_chunk(p, "IDAT", pc->z + off, n);
		off += n;
	}
	if (st == VC_OK && pc->last) {
		uint8_t a[4];
		png_put32(a, (uint32_t)p->adler);
		st = png_chunk(p, "IDAT", a, 4);
		if (st == VC_OK)
			st = png_chunk(p, "IEND", NULL, 0);
	}
	return st;
}

/* Rows a piece: at least PNG_PIECE_BYTES, enough pieces for every thread
 * (four each), none so large that a few of them fill the memory.  From
 * the picture's size and the threads alone, so that a picture given band
 * by band is cut where it is cut when given whole, into the same bytes. */
static int png_per(const png_state *p)
{
	size_t wide = p->rowbytes + 1;
	int quarter = 4 * p->threads;
	int per = (int)((PNG_PIECE_BYTES + wide - 1) / wide);
	int most = (int)(PNG_PIECE_MAX / wide) > 1 ? (int)(PNG_PIECE_MAX / wide) : 1;
	if (per < (p->height + quarter - 1) / quarter)
		per = (p->height + quarter - 1) / quarter;
	return per < most ? per : most;
}

VC_API vc_status vc_write_png_check(const vc_framebuffer *fb, unsigned flags)
{
	if (fb == NULL || fb->rgba == NULL || fb->width <= 0 ||
	    fb->height <= 0 || (flags & ~VC_PNG_16BIT) != 0)
		return VC_ERR_MISUSE;
	/* libpng's default "user limits" make readers refuse larger
	 * images; say so as a limit rather than write what few can read. */
	if (fb->width > VC_PNG_MAX_SIDE || fb->height > VC_PNG_MAX_SIDE ||
	    fb->width > PNG_USER_WIDTH_MAX || fb->height > PNG_USER_HEIGHT_MAX)
		return VC_ERR_LIMIT;
	/* 8 bytes a pixel at most, with room for deflate's worst-case
	 * growth: refuse what size_t cannot count. */
	if ((size_t)fb->width * (size_t)fb->height > SIZE_MAX / 16)
		return VC_ERR_NOMEM;
	return VC_OK;
}

vc_status png_begin(png_state *p, vc_write_fn write, void *ctx,
                    const vc_framebuffer *shape, unsigned flags)
{
	static const uint8_t sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
	/* cHRM of the sRGB primaries and D65 white, times 100000 */
	static const uint32_t chrm[8] = {31270, 32900, 64000, 33000,
	                                 30000, 60000, 15000, 6000};
	uint8_t ihdr[13], b[32];
	vc_status st;

	memset(p, 0, sizeof *p);
	st = vc_write_png_check(shape, flags);
	if (st != VC_OK)
		return st;
	p->write = write;
	p->ctx = ctx;
	p->width = shape->width;
	p->height = shape->height;
	p->bits16 = (flags & VC_PNG_16BIT) != 0;
	p->rowbytes = (size_t)p->width * (p->bits16 ? 8 : 4);
	p->adler = adler32(0L, Z_NULL, 0);
	p->threads = thr_writer();
	p->per = png_per(p);
	p->ld = calloc((size_t)p->threads, sizeof *p->ld);
	p->last = calloc(p->rowbytes, 1);  /* zeros: the row above the top */
	p->cur = malloc(p->rowbytes);
	if (p->ld == NULL || p->last == NULL || p->cur == NULL)
		return VC_ERR_NOMEM;
	for (int i = 0; i < p->threads; i++)
		if ((p->ld[i] = libdeflate_alloc_compressor(PNG_LEVEL)) == NULL)
			return VC_ERR_NOMEM;
	if (!p->bits16) {
		p->srgb = malloc(sizeof *p->srgb);
		if (p->srgb == NULL)
			return VC_ERR_NOMEM;
		png_srgb_tables(p->srgb);
	}
	png_put32(ihdr, (uint32_t)p->width);
	png_put32(ihdr + 4, (uint32_t)p->height);
	ihdr[8] = p->bits16 ? 16 : 8;
	ihdr[9] = 6;  /* RGBA */
	ihdr[10] = ihdr[11] = ihdr[12] = 0;  /* deflate, filters, no interlace */
	st = write(ctx, sig, sizeof sig) != 0 ? VC_ERR_IO : VC_OK;
	if (st == VC_OK)
		st = png_chunk(p, "IHDR", ihdr, sizeof ihdr);
	if (st == VC_OK && !p->bits16) {
		b[0] = 0;  /* perceptual intent, as libpng writes it */
		st = png_chunk(p, "sRGB", b, 1);
	} else if (st == VC_OK) {
		png_put32(b, 100000);  /* gamma 1.0: linear */
		st = png_chunk(p, "gAMA", b, 4);
		for (int i = 0; i < 8; i++)
			png_put32(b + 4 * i, chrm[i]);
		if (st == VC_OK)
			st = png_chunk(p, "cHRM", b, 32);
	}
	if (st != VC_OK)
		png_end(p);
	return st;
}

/* The bytes a piece of n filtered bytes may take, reopened. */
static size_t png_bound(const png_state *p, size_t n)
{
	return libdeflate_deflate_compress_bound(p->ld[0], n) + DFJOIN_EXTRA;
}

/* Rows [y, ...) of the piece that holds picture row y, as many as are
 * left in it. */
static int png_left_in_piece(const png_state *p, int y)
{
	int end = (y / p->per + 1) * p->per;
	return (end < p->height ? end : p->height) - y;
}

/* Deflates pieces pc[0 .. npc) a wave at a time on the writer's threads
 * and writes them in order. */
static vc_status png_pieces(png_state *p, png_piece *pc, int npc)
{
	int wave = npc < p->threads * 2 ? npc : p->threads * 2;
	int threads = p->threads < wave ? p->threads : wave;
	size_t wide = p->rowbytes + 1, most = 0, most_rgba = 0;
	vc_status st = VC_OK;

	for (int i = 0; i < npc; i++) {
		size_t n = wide * (size_t)pc[i].rows;
		most = n > most ? n : most;
		if (pc[i].rgba != NULL && n > most_rgba)
			most_rgba = n;  /* filtered in the scratch */
	}
	uint8_t **z = calloc((size_t)wave, sizeof *z);
	png_scratch *sc = calloc((size_t)threads, sizeof *sc);
	if (z == NULL || sc == NULL)
		st = VC_ERR_NOMEM;
	size_t cap = png_bound(p, most);
	for (int i = 0; st == VC_OK && i < wave; i++)
		if ((z[i] = malloc(cap)) == NULL)
			st = VC_ERR_NOMEM;
	for (int i = 0; st == VC_OK && most_rgba > 0 && i < threads; i++) {
		sc[i].buf = malloc(most_rgba);
		sc[i].prev = malloc(p->rowbytes);
		sc[i].cur = malloc(p->rowbytes);
		if (!sc[i].buf || !sc[i].prev || !sc[i].cur)
			st = VC_ERR_NOMEM;
	}
	for (int first = 0; first < npc && st == VC_OK; first += wave) {
		int n = npc - first < wave ? npc - first : wave;
		for (int i = 0; i < n; i++) {
			pc[first + i].z = z[i];
			pc[first + i].cap = cap;
		}
		png_wave wv = {p, pc + first, sc};
		thr_run(threads, n, png_piece_task, &wv);
		for (int i = 0; i < n && st == VC_OK; i++) {
			st = (vc_status)pc[first + i].err;
			if (st == VC_OK)
				st = png_emit(p, &pc[first + i]);
		}
	}
	for (int i = 0; z != NULL && i < wave; i++)
		free(z[i]);
	for (int i = 0; sc != NULL && i < threads; i++) {
		free(sc[i].buf);
		free(sc[i].prev);
		free(sc[i].cur);
	}
	free(z);
	free(sc);
	return st;
}

/* rows rows from rgba, the first picture row p->y + p->npend, into the
 * open piece, filtered against p->last, which ends as the last of them. */
static vc_status png_pend(png_state *p, const float *rgba, int rows)
{
	size_t wide = p->rowbytes + 1;
	int most = p->per < p->height ? p->per : p->height;
	if (p->pend == NULL &&
	    (p->pend = malloc(wide * (size_t)most)) == NULL)
		return VC_ERR_NOMEM;
	png_filter(p, p->pend + wide * (size_t)p->npend, rgba, rows, &p->last,
	           &p->cur);
	p->npend += rows;
	return VC_OK;
}

vc_status png_rows(png_state *p, const float *rgba, int rows)
{
	size_t w4 = 4 * (size_t)p->width;
	vc_status st = VC_OK;
	int r = 0;

	/* p->y counts the rows deflated; those of the open piece follow */
	if (rows <= 0 || rows > p->height - p->y - p->npend)
		return VC_ERR_MISUSE;
	int y = p->y + p->npend;
	/* the open piece, or a piece this call does not finish: filtered
	 * into the state */
	if (p->npend > 0 || rows < png_left_in_piece(p, y)) {
		int left = png_left_in_piece(p, y);
		r = rows < left ? rows : left;
		st = png_pend(p, rgba, r);
		if (st != VC_OK || r < left)
			return st;
	}
	/* the pieces that end in this call: the finished open one, then
	 * those wholly here */
	int npc = r > 0;
	for (int k = r; k < rows && png_left_in_piece(p, y + k) <= rows - k;
	     k += png_left_in_piece(p, y + k))
		npc++;
	png_piece *pc = calloc((size_t)npc, sizeof *pc);
	if (pc == NULL)
		return VC_ERR_NOMEM;
	int i = 0;
	if (r > 0) {
		pc[i].raw = p->pend;
		pc[i].rows = p->npend;
		pc[i].last = y + r == p->height;
		i++;
	}
	for (; i < npc; i++) {
		pc[i].rgba = rgba + (size_t)r * w4;
		pc[i].above = r > 0 ? pc[i].rgba - w4 : NULL;
		pc[i].above8 = r == 0 && y > 0 ? p->last : NULL;
		pc[i].rows = png_left_in_piece(p, y + r);
		pc[i].last = y + r + pc[i].rows == p->height;
		r += pc[i].rows;
	}
	st = png_pieces(p, pc, npc);
	free(pc);
	if (st != VC_OK)
		return st;
	p->y = y + r;
	p->npend = 0;
	/* the row above the next one, which the rest of this call or the
	 * next call begins with (r > 0: a piece ended here) */
	if (p->y < p->height)
		png_convert(p, p->last, rgba + (size_t)(r - 1) * w4,
		            (size_t)p->width);
	if (r < rows)
		return png_pend(p, rgba + (size_t)r * w4, rows - r);
	return VC_OK;
}

void png_end(png_state *p)
{
	for (int i = 0; p->ld != NULL && i < p->threads; i++)
		libdeflate_free_compressor(p->ld[i]);
	free(p->ld);
	p->ld = NULL;
	free(p->srgb);
	free(p->last);
	free(p->cur);
	free(p->pend);
	p->srgb = NULL;
	p->last = p->cur = p->pend = NULL;
}
