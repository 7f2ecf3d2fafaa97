/*
 * exr.c - OpenEXR writer through the OpenEXR C core API: one scanline
 * part, R G B A as half (or float), and Z (float), N.X N.Y N.Z (half) and
 * id (float) for the AOV buffers the framebuffer has; ZIP compression
 * unless the flags ask for another.
 *
 * The core encodes chunk by chunk, and chunks apart from each other: each
 * thread has its own encode pipeline and runs it on its own chunks, whose
 * bytes its write step only captures; the chunks are then handed to the
 * core in order, as a scanline part wants them.  Rows come in bands
 * (exr_rows()); a chunk a band leaves unfinished waits in a carry block
 * for the next band.
 *
 * The core writes the header first, then the chunks, and at exr_finish()
 * seeks back to fill in the chunk offset table between them: into a file
 * at its offsets, or, for a vc_write_fn sink, which cannot seek, into
 * memory, handed to the sink in order once the library is done with it.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <libdeflate.h>
#include <zlib.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
/* x86's F16C converts four floats to halves in one instruction, rounding
 * as exr_half() does (checked on all 2^32 floats); GCC and Clang compile
 * it for one function and tell at run time whether the processor has it. */
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#include <cpuid.h>
#include <immintrin.h>
#define EXR_F16C 1
#endif

/* openexr.h declares anonymous unions, which -Wpedantic rejects in C99;
 * the library's ABI is C11-compatible, so only the warning is silenced. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#include <openexr.h>
#pragma GCC diagnostic pop

#include "internal.h"
#include "threads.h"
#include "writer.h"

/* libdeflate's level for ZIP and ZIPS: renders are mostly flat, and
 * level 1 costs a third of the core's zlib at its default 6 for 1.2 times
 * the bytes (tests/bench/write.c, README's Dependencies). */
#define EXR_ZIP_LEVEL 1
#define EXR_RLE_PERCENT 99 /* sampled bytes in runs for Z_RLE instead */
#define EXR_TASK_LINES 16  /* lines a task encodes at least */
#define EXR_TASK_CHUNKS 16 /* ... in at most this many chunks */
/* A wave of tasks (run in parallel, then written in order) has up to
 * EXR_WAVE_TASKS a thread while their room stays within EXR_WAVE_BYTES,
 * and at least two a thread: a thread's share of several tasks evens out
 * chunks that cost little (runs, repeats) against those that cost much,
 * and fewer waves start fewer threads (a 1080-line ZIP picture: 5 waves
 * instead of 17). */
#define EXR_WAVE_TASKS 8
#define EXR_WAVE_BYTES ((size_t)16 << 20)

/* Our channels, in the order we add them.  The encoder lists the channels
 * sorted by name instead, so they are matched by name. */
enum { CH_R, CH_G, CH_B, CH_A, CH_Z, CH_NX, CH_NY, CH_NZ, CH_ID, CH_COUNT };

static const char *const exr_names[CH_COUNT] = {
	"R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "id"
};

/* The file being assembled in memory: buf[0, len).  A range the library
 * skipped (the offset table, until exr_finish() comes back to it) reads as
 * zeros. */
typedef struct exr_mem {
	uint8_t *buf;
	size_t len, cap;
} exr_mem;

/* Consecutive whole chunks, encoded by one thread. */
typedef struct exr_task {
	int y0, chunks;            /* first line, chunks */
	const vc_framebuffer *src; /* where its lines are: row y0 - base of src */
	int base;
	uint8_t *out;              /* the chunks' bytes, one after the other */
	size_t nout, cap;
	size_t size[EXR_TASK_CHUNKS];
	exr_result_t rv;
	int nomem;
	int stored;                /* the chunk's bytes are in out already */
} exr_task;

typedef struct exr_thread {
	exr_encode_pipeline_t enc;
	int started;               /* 1: enc initialised, 2: its routines
	                              chosen too */
	uint8_t *block;            /* one chunk of every channel, converted */
	exr_task *task;            /* the one it runs */
	const struct exr_impl *e;
	int map[CH_COUNT];         /* our channel of each encoder channel */
	exr_result_t (*pack)(exr_encode_pipeline_t *);  /* the core's */
	struct libdeflate_compressor *ld;  /* for ZIP and ZIPS */
	z_stream zs;               /* ... their chunks of runs (zlib, Z_RLE) */
	int zs_ready;
	uint8_t *zip;              /* ZIP's predicted bytes of a chunk */
	size_t nzip;               /* its size, a block's */
	uint8_t *seen;             /* the thread's last chunk, predicted: */
	size_t nseen;              /* its bytes (0: none yet), */
	uint8_t *seen_out;         /* what they compressed to, */
	size_t nseen_out, capseen; /* its bytes and room */
} exr_thread;

struct exr_impl {
	exr_context_t ctxt;
	int part;
	int32_t lpc;               /* lines a chunk */
	int width, height;
	int y;                     /* rows received */
	int has[CH_COUNT];
	exr_pixel_type_t type[CH_COUNT];
	size_t off[CH_COUNT];      /* of each channel's plane in a block */
	size_t block;              /* bytes of a block */
	int threads, ntask;
	exr_thread *th;
	exr_task *task;
	uint8_t *carry;            /* the unfinished chunk's lines so far */
	int carry_y0, carry_lines;
	out_file *of;              /* NULL: in memory */
	exr_mem mem;
	vc_write_fn write;
	void *ctx;
	int zip;                   /* ZIP or ZIPS compression */
	int f16c;                  /* R G B A half, by exr_halves4() */
	int nomem, io;             /* a write failed for want of memory, or
	                              of the file */
};

/* IEEE binary32 -> binary16, rounding to nearest, ties to even, with
 * overflow to infinity, gradual underflow to subnormals, and NaN kept a
 * (quiet) NaN.  Our own, so that the rounding is a tested property of
 * vecino rather than of whichever packer the installed core picks. */
static uint16_t exr_half(float f)
{
	uint32_t x, ax, sign;

	memcpy(&x, &f, sizeof x);
	sign = (x >> 16) & 0x8000u;
	ax = x & 0x7fffffffu;
	if (ax > 0x7f800000u)                      /* NaN */
		return (uint16_t)(sign | 0x7e00u | ((ax >> 13) & 0x3ffu));
	if (ax >= 0x477ff000u)                     /* >= 65520: infinity */
		return (uint16_t)(sign | 0x7c00u);
	if (ax >= 0x38800000u) {                   /* >= 2^-14: normal */
		/* Adding 0xfff plus the kept lowest bit rounds the 13 dropped
		 * bits to nearest even; a carry correctly bumps the exponent. */
		ax += 0x0fffu + ((ax >> 13) & 1u);
		return (uint16_t)(sign | ((ax - 0x38000000u) >> 13));
	} else {                                   /* subnormal or zero */
		uint32_t shift = 126u - (ax >> 23);    /* value = m >> shift */
		uint32_t m, q, rem, halfway;
		if (shift > 24u)                       /* < 2^-25 rounds to 0 */
			return (uint16_t)sign;
		m = (ax & 0x7fffffu) | 0x800000u;
		q = m >> shift;
		rem = m & ((1u << shift) - 1u);
		halfway = 1u << (shift - 1u);
		if (rem > halfway || (rem == halfway && (q & 1u)))
			q++;
		return (uint16_t)(sign | q);
	}
}

#ifdef EXR_F16C
/* Whether the processor has F16C and the system saves the AVX state its
 * VEX-encoded instructions use: CPUID's F16C, AVX and OSXSAVE bits and
 * XCR0's SSE and AVX bits (Clang's __builtin_cpu_supports has no
 * "f16c"). */
static int cpu_f16c(void)
{
	unsigned a, b, c, d, lo, hi;
	if (!__get_cpuid(1, &a, &b, &c, &d) || (c & 7u << 27) != 7u << 27)
		return 0;
	__asm__("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
	(void)hi;
	return (lo & 6) == 6;
}
#endif

#ifdef EXR_F16C
/* n pixels of rgba as four planes of halves, little-endian, at r, g, b
 * and a: four pixels at a time, transposed to a channel's four samples,
 * each four converted at once; the same halves as exr_half() gives. */
__attribute__((target("f16c")))
static void exr_halves4(const float *rgba, size_t n, uint8_t *r, uint8_t *g,
                        uint8_t *b, uint8_t *a)
{
	uint8_t *plane[4] = {r, g, b, a};
	size_t i = 0;
	for (; i + 4 <= n; i += 4, rgba += 16) {
		__m128 p0 = _mm_loadu_ps(rgba), p1 = _mm_loadu_ps(rgba + 4);
		__m128 p2 = _mm_loadu_ps(rgba + 8), p3 = _mm_loadu_ps(rgba + 12);
		_MM_TRANSPOSE4_PS(p0, p1, p2, p3);
		_mm_storel_epi64((__m128i *)(void *)(r + 2 * i),
		                 _mm_cvtps_ph(p0, _MM_FROUND_TO_NEAREST_INT));
		_mm_storel_epi64((__m128i *)(void *)(g + 2 * i),
		                 _mm_cvtps_ph(p1, _MM_FROUND_TO_NEAREST_INT));
		_mm_storel_epi64((__m128i *)(void *)(b + 2 * i),
		                 _mm_cvtps_ph(p2, _MM_FROUND_TO_NEAREST_INT));
		_mm_storel_epi64((__m128i *)(void *)(a + 2 * i),
		                 _mm_cvtps_ph(p3, _MM_FROUND_TO_NEAREST_INT));
	}
	for (; i < n; i++, rgba += 4)
		for (int c = 0; c < 4; c++) {
			uint16_t h = exr_half(rgba[c]);
			memcpy(plane[c] + 2 * i, &h, sizeof h);
		}
}
#endif

/* exr_write_func_ptr_t: into the file at offset, or into memory. */
static int64_t exr_io(exr_const_context_t ctxt, void *ud, const void *data,
                      uint64_t sz, uint64_t offset,
                      exr_stream_error_func_ptr_t error_cb)
{
	struct exr_impl *e = ud;
	exr_mem *m = &e->mem;
	size_t end;

	(void)ctxt;
	(void)error_cb;
	if (offset > SIZE_MAX || sz > SIZE_MAX - (size_t)offset ||
	    sz > INT64_MAX)
		return -1;
	if (e->of != NULL) {
		if (out_pwrite(e->of, data, (size_t)sz, offset) != 0) {
			e->io = 1;
			return -1;
		}
		return (int64_t)sz;
	}
	end = (size_t)offset + (size_t)sz;
	if (end > m->cap) {
		size_t cap = m->cap < 4096 ? 4096 : m->cap;
		uint8_t *grown;
		while (cap < end)
			cap = cap > SIZE_MAX / 2 ? end : cap * 2;
		grown = realloc(m->buf, cap);
		if (grown == NULL) {
			e->nomem = 1;
			return -1;
		}
		m->buf = grown;
		m->cap = cap;
	}
	if (offset > m->len)
		memset(m->buf + m->len, 0, (size_t)offset - m->len);
	if (sz > 0)
		memcpy(m->buf + offset, data, (size_t)sz);
	if (end > m->len)
		m->len = end;
	return (int64_t)sz;
}

/* The core's default handler prints to stderr; the library prints
 * nothing, and its status codes say enough. */
static void exr_quiet(exr_const_context_t ctxt, exr_result_t code,
                      const char *msg)
{
	(void)ctxt;
	(void)code;
	(void)msg;
}

static vc_status exr_status(exr_result_t rv, const struct exr_impl *e)
{
	if (rv == EXR_ERR_SUCCESS)
		return VC_OK;
	if (rv == EXR_ERR_OUT_OF_MEMORY || e->nomem)
		return VC_ERR_NOMEM;
	return VC_ERR_IO;
}

/* Bytes of one sample of a channel of type t in the file. */
static size_t exr_sample_size(exr_pixel_type_t t)
{
	return t == EXR_PIXEL_HALF ? 2 : 4;
}

/* The core's compression for our flags, and its lines a chunk (the
 * format fixes them: the check needs them before any context exists). */
static int exr_compression(unsigned flags, exr_compression_t *c, int *lpc)
{
	static const struct {
		exr_compression_t c;
		int lines;
	} map[] = {
		[VC_EXR_ZIP] = {EXR_COMPRESSION_ZIP, 16},
		[VC_EXR_NONE] = {EXR_COMPRESSION_NONE, 1},
		[VC_EXR_RLE] = {EXR_COMPRESSION_RLE, 1},
		[VC_EXR_ZIPS] = {EXR_COMPRESSION_ZIPS, 1},
		[VC_EXR_PIZ] = {EXR_COMPRESSION_PIZ, 32},
		[VC_EXR_DWAA] = {EXR_COMPRESSION_DWAA, 32},
	};
	unsigned k = (flags >> VC_EXR_COMPRESSION_SHIFT) & 0xffu;

	if (k >= sizeof map / sizeof map[0])
		return 0;
	*c = map[k].c;
	*lpc = map[k].lines;
	return 1;
}

/* Whether the installed core can encode c: DWAA came to the C core in
 * OpenEXR 3.1.8 (Debian 12 has 3.1.5, which fails every DWAA chunk). */
static int exr_can(exr_compression_t c)
{
	int maj = 0, min = 0, patch = 0;
	const char *extra = NULL;

	if (c != EXR_COMPRESSION_DWAA)
		return 1;
	exr_get_library_version(&maj, &min, &patch, &extra);
	return maj > 3 || (maj == 3 && (min > 1 || (min == 1 && patch >= 8)));
}

/* Whether fb has the buffer channel ch is made from. */
static int exr_has(const vc_framebuffer *fb, int ch)
{
	switch (ch) {
	case CH_Z: return fb->depth != NULL;
	case CH_NX: case CH_NY: case CH_NZ: return fb->normal != NULL;
	case CH_ID: return fb->id != NULL;
	default: return 1;
	}
}

static exr_pixel_type_t exr_type(int ch, unsigned flags)
{
	if (ch <= CH_A)
		return (flags & VC_EXR_FLOAT) ? EXR_PIXEL_FLOAT : EXR_PIXEL_HALF;
	return ch == CH_Z || ch == CH_ID ? EXR_PIXEL_FLOAT : EXR_PIXEL_HALF;
}

/* Whether fb fits scanline chunks of lpc lines: the core counts a line's
 * bytes of one channel in int32_t, and the file stores a chunk's size as
 * an int32_t (a chunk that cannot be shrunk is stored as it is). */
static vc_status exr_fits(const vc_framebuffer *fb, unsigned flags, int lpc)
{
	size_t line = 0, lines = (size_t)(fb->height < lpc ? fb->height : lpc);
	int ch;

	if (fb->width > INT32_MAX / 4)
		return VC_ERR_LIMIT;
	for (ch = 0; ch < CH_COUNT; ch++)
		if (exr_has(fb, ch))
			line += (size_t)fb->width *
			        exr_sample_size(exr_type(ch, flags));
	return line * lines > (size_t)INT32_MAX ? VC_ERR_LIMIT : VC_OK;
}

VC_API vc_status vc_write_exr_check(const vc_framebuffer *fb, unsigned flags)
{
	exr_compression_t c;
	int lpc = 16;

	if (fb == NULL || fb->rgba == NULL || fb->width <= 0 ||
	    fb->height <= 0 ||
	    (flags & ~(VC_EXR_FLOAT | VC_EXR_COMPRESSION_MASK)) != 0 ||
	    !exr_compression(flags, &c, &lpc))
		return VC_ERR_MISUSE;
	if (!exr_can(c))
		return VC_ERR_LIMIT;
	return exr_fits(fb, flags, lpc);
}

static int exr_chunk_lines(const struct exr_impl *e, int y0)
{
	return e->height - y0 < e->lpc ? e->height - y0 : e->lpc;
}

/* The chunks of a task at most (EXR_TASK_LINES). */
static int exr_task_chunks(const struct exr_impl *e)
{
	return EXR_TASK_LINES / e->lpc > 1 ? EXR_TASK_LINES / e->lpc : 1;
}

/* The room a task reserves for each of its chunks (exr_wave). */
static size_t exr_chunk_room(const struct exr_impl *e)
{
	return e->block + e->block / 10 + 65536;
}

/* n samples of channel ch from pixel first of src, in the channel's file
 * type, at dst. */
static void exr_samples(const struct exr_impl *e, int ch, uint8_t *dst,
                        const vc_framebuffer *src, size_t first, size_t n)
{
	uint16_t *h = (uint16_t *)(void *)dst;  /* halves: 2-byte aligned */
	size_t i;

	switch (ch) {
	case CH_R: case CH_G: case CH_B: case CH_A:
		if (e->type[ch] == EXR_PIXEL_HALF) {
			/* renders repeat values (the background, flat faces):
			 * a sample like the one before has its half */
			const float *v = src->rgba + 4 * first + ch;
			uint16_t lh = 0;
			for (i = 0; i < n; i++, v += 4) {
				if (i == 0 || memcmp(v, v - 4, sizeof *v) != 0)
					lh = exr_half(*v);
				h[i] = lh;
			}
		} else {
			/* a float may follow an odd count of halves in a
			 * packed line: stored bytewise */
			for (i = 0; i < n; i++)
				memcpy(dst + 4 * i, &src->rgba[(first + i) * 4 + (size_t)ch],
				       sizeof(float));
		}
		break;
	case CH_Z:
		memcpy(dst, src->depth + first, n * sizeof(float));
		break;
	case CH_NX: case CH_NY: case CH_NZ:
		for (i = 0; i < n; i++)
			h[i] = exr_half(src->normal[(first + i) * 3 +
			                            (size_t)(ch - CH_NX)]);
		break;
	case CH_ID:
		/* Exact for |id| < 2^24, as the header promises. */
		for (i = 0; i < n; i++) {
			float v = (float)src->id[first + i];
			memcpy(dst + 4 * i, &v, sizeof v);
		}
		break;
	default:
		break;
	}
}

/* Converts lines [row, row + n) of src into block's planes from line at
 * on. */
static void exr_fill(const struct exr_impl *e, uint8_t *block, int at,
                     const vc_framebuffer *src, int row, int n)
{
	size_t w = (size_t)e->width;

	for (int ch = 0; ch < CH_COUNT; ch++)
		if (e->has[ch])
			exr_samples(e, ch, block + e->off[ch] + (size_t)at * w *
			            exr_sample_size(e->type[ch]), src,
			            (size_t)row * w, (size_t)n * w);
}

static int exr_channel_index(const char *name)
{
	for (int ch = 0; ch < CH_COUNT; ch++)
		if (strcmp(name, exr_names[ch]) == 0)
			return ch;
	return -1;
}

/* Room for n more bytes in t's output; 0, or -1 (t->nomem set). */
static int exr_reserve(exr_task *t, size_t n)
{
	if (t->nout + n > t->cap) {
		size_t cap = t->cap * 2 > t->nout + n ? t->cap * 2 : t->nout + n;
		uint8_t *grown = realloc(t->out, cap);
		if (grown == NULL) {
			t->nomem = 1;
			return -1;
		}
		t->out = grown;
		t->cap = cap;
	}
	return 0;
}

/* The pipeline's write step: the chunk's bytes are kept, in order, to be
 * handed to the core once the chunks before them are. */
static exr_result_t exr_capture(exr_encode_pipeline_t *enc)
{
	exr_task *t = ((exr_thread *)enc->encoding_user_data)->task;
	size_t n = enc->compressed_bytes;

	if (t->stored) {
		t->stored = 0;
		return EXR_ERR_SUCCESS;
	}
	if (exr_reserve(t, n) != 0)
		return EXR_ERR_OUT_OF_MEMORY;
	memcpy(t->out + t->nout, enc->compressed_buffer, n);
	t->nout += n;
	return EXR_ERR_SUCCESS;
}

#ifndef __SSE2__
/* z[0, h) = the even bytes of src[0, 2h), z[h, 2h) the odd ones; eight
 * of each at a time from two 64-bit words on a little-endian host (the
 * bytes of a word being its values' from the least significant). */
static void exr_split(uint8_t *z, const uint8_t *src, size_t h)
{
	const uint64_t m8 = 0x00ff00ff00ff00ffu, m16 = 0x0000ffff0000ffffu;
	const uint16_t one = 1;
	uint8_t le;
	size_t i = 0;
	memcpy(&le, &one, 1);
	for (; le == 1 && i + 8 <= h; i += 8) {
		uint64_t x[2], e[2], o[2];
		memcpy(x, src + 2 * i, sizeof x);
		for (int k = 0; k < 2; k++) {
			e[k] = x[k] & m8;
			o[k] = x[k] >> 8 & m8;
			e[k] = (e[k] | e[k] >> 8) & m16;
			o[k] = (o[k] | o[k] >> 8) & m16;
			e[k] = (e[k] | e[k] >> 16) & 0xffffffffu;
			o[k] = (o[k] | o[k] >> 16) & 0xffffffffu;
		}
		e[0] |= e[1] << 32;
		o[0] |= o[1] << 32;
		memcpy(z + i, &e[0], 8);
		memcpy(z + h + i, &o[0], 8);
	}
	for (; i < h; i++) {
		z[i] = src[2 * i];
		z[h + i] = src[2 * i + 1];
	}
}

/* z[i] - z[i - 1] + 128 in place of z[i], for i from n - 1 down to 1:
 * eight at a time in a 64-bit word, whose bytes' differences cannot
 * borrow from each other (each minuend's top bit set, each subtrahend's
 * cleared, the true top bits put back after), so the word's byte order
 * does not matter.  With exr_split, a third of the byte loop's
 * instructions. */
static void exr_delta(uint8_t *z, size_t n)
{
	const uint64_t top = 0x8080808080808080u;
	size_t i = n;
	for (; i >= 9; i -= 8) {
		uint64_t a, b, d;
		memcpy(&a, z + i - 8, sizeof a);
		memcpy(&b, z + i - 9, sizeof b);
		/* + 128 flips each top bit: (a ^ ~b) & top becomes (a ^ b) & top */
		d = ((a | top) - (b & ~top)) ^ ((a ^ b) & top);
		memcpy(z + i - 8, &d, sizeof d);
	}
	for (; i > 1; i--)
		z[i - 1] = (uint8_t)(z[i - 1] - z[i - 2] + 128);
}

#endif

/* exr_split then exr_delta of src[0, 2h) into z[0, 2h), in one pass: each
 * even byte less the even one before it (the first less 128, so kept),
 * each odd byte less the odd one before it (the first less the last even
 * byte, which comes before it in z), plus 128.  With SSE2 sixteen of each
 * at a time (a quarter of the two passes' instructions); the passes
 * otherwise. */
static void exr_predict(uint8_t *z, const uint8_t *src, size_t h)
{
#ifdef __SSE2__
	const __m128i low = _mm_set1_epi16(0xff), bias = _mm_set1_epi8(-128);
	/* the byte before each half's first, in lane 15 */
	__m128i pe = _mm_slli_si128(bias, 15);
	__m128i po = _mm_slli_si128(_mm_cvtsi32_si128(src[2 * h - 2]), 15);
	size_t i = 0;
	for (; i + 16 <= h; i += 16) {
		__m128i a = _mm_loadu_si128((const __m128i *)(const void *)(src + 2 * i));
		__m128i b = _mm_loadu_si128((const __m128i *)(const void *)(src + 2 * i + 16));
		__m128i e = _mm_packus_epi16(_mm_and_si128(a, low), _mm_and_si128(b, low));
		__m128i o = _mm_packus_epi16(_mm_srli_epi16(a, 8), _mm_srli_epi16(b, 8));
		__m128i eb = _mm_or_si128(_mm_slli_si128(e, 1), _mm_srli_si128(pe, 15));
		__m128i ob = _mm_or_si128(_mm_slli_si128(o, 1), _mm_srli_si128(po, 15));
		_mm_storeu_si128((__m128i *)(void *)(z + i),
		                 _mm_add_epi8(_mm_sub_epi8(e, eb), bias));
		_mm_storeu_si128((__m128i *)(void *)(z + h + i),
		                 _mm_add_epi8(_mm_sub_epi8(o, ob), bias));
		pe = e;
		po = o;
	}
	uint8_t le = i ? src[2 * i - 2] : 128;
	uint8_t lo = i ? src[2 * i - 1] : src[2 * h - 2];
	for (; i < h; i++) {
		z[i] = (uint8_t)(src[2 * i] - le + 128);
		z[h + i] = (uint8_t)(src[2 * i + 1] - lo + 128);
		le = src[2 * i];
		lo = src[2 * i + 1];
	}
#else
	exr_split(z, src, h);
	exr_delta(z, 2 * h);
#endif
}

/* ZIP and ZIPS as the format defines them (a chunk's bytes split into
 * the even-numbered then the odd-numbered ones, each byte replaced by its
 * difference from the one before plus 128, then a zlib stream; stored
 * as they are when that is not smaller), by libdeflate or zlib's Z_RLE in
 * place of the core's zlib at level 6, whose byte loops and deflate cost
 * three times as much.  The bytes go straight into the thread's task. */
static exr_result_t exr_zip(exr_encode_pipeline_t *enc)
{
	exr_thread *th = enc->encoding_user_data;
	exr_task *t = th->task;
	const uint8_t *src = enc->packed_buffer;
	size_t n = (size_t)enc->packed_bytes, h = (n + 1) / 2, i;

	if (n > th->nzip)
		return EXR_ERR_INVALID_ARGUMENT;  /* more than a block: no chunk */
	uint8_t *z = th->zip;
	if (n % 2 == 0 && n > 0) {
		/* samples are 2 or 4 bytes: the even bytes are the low ones
		 * of little-endian 16-bit words, the odd the high ones; each
		 * byte then less the one before it, across the two halves */
		exr_predict(z, src, h);
	} else {
		/* no sample has an odd size: only an empty chunk */
		memcpy(z, src, n);
	}
	/* a chunk the same as the thread's last one (the background's
	 * lines) compresses to the same bytes: deflate is a function of
	 * its input, so they are copied instead of made again */
	if (n > 0 && n == th->nseen && memcmp(z, th->seen, n) == 0) {
		if (exr_reserve(t, th->nseen_out) != 0)
			return EXR_ERR_OUT_OF_MEMORY;
		memcpy(t->out + t->nout, th->seen_out, th->nseen_out);
		t->nout += th->nseen_out;
		t->stored = 1;
		enc->compressed_bytes = th->nseen_out;
		return EXR_ERR_SUCCESS;
	}
	size_t bound = libdeflate_zlib_compress_bound(th->ld, n);
	if (bound < deflateBound(&th->zs, (uLong)n) + 6)
		bound = deflateBound(&th->zs, (uLong)n) + 6;
	if (exr_reserve(t, bound) != 0)
		return EXR_ERR_OUT_OF_MEMORY;
	/* 0: it did not fit the bound, which cannot happen */
	/* a chunk nearly all runs (every 16th predicted byte sampled) goes
	 * to zlib's run-length deflate, which costs less than libdeflate's
	 * hashing of every position of a run and makes no more bytes */
	size_t got, flat = 0;
	for (i = 0; i < n; i += 16)
		flat += z[i] == 128;
	if (flat * 16 * 100 >= n * EXR_RLE_PERCENT &&
	    deflateReset(&th->zs) == Z_OK) {
		/* zlib's raw deflate inside the zlib stream's header and
		 * Adler-32 as zlib writes them (window 2^15, level flags 0 for
		 * Z_RLE): the sum is libdeflate's, for 1.6 to 2.4 M fewer
		 * instructions a 1080p picture, and the stream is the same
		 * bytes */
		uint8_t *o = t->out + t->nout;
		th->zs.next_in = z;
		th->zs.avail_in = (uInt)n;
		th->zs.next_out = o + 2;
		th->zs.avail_out = (uInt)(bound - 6);
		got = 0;
		if (deflate(&th->zs, Z_FINISH) == Z_STREAM_END) {
			uint32_t sum = libdeflate_adler32(1, z, n);
			got = bound - 6 - th->zs.avail_out;
			o[0] = 0x78;
			o[1] = 0x01;
			for (int k = 0; k < 4; k++)
				o[2 + got + (size_t)k] = (uint8_t)(sum >> (24 - 8 * k));
			got += 6;
		}
	} else {
		got = libdeflate_zlib_compress(th->ld, z, n, t->out + t->nout,
		                               bound);
	}
	if (got == 0 || got >= n) {
		memcpy(t->out + t->nout, src, n);
		got = n;
	}
	/* kept for the next chunk: the predicted bytes by swapping buffers,
	 * the compressed ones copied (when there is room for them) */
	th->nseen = 0;
	if (got > th->capseen) {
		uint8_t *grown = realloc(th->seen_out, got);
		if (grown != NULL) {
			th->seen_out = grown;
			th->capseen = got;
		}
	}
	if (got <= th->capseen) {
		memcpy(th->seen_out, t->out + t->nout, got);
		th->nseen_out = got;
		th->zip = th->seen;
		th->seen = z;
		th->nseen = n;
	}
	t->nout += got;
	t->stored = 1;
	enc->compressed_bytes = got;
	return EXR_ERR_SUCCESS;
}

/* The pipeline's pack step for lines straight from the caller's
 * buffers: each line's channels, in the encoder's (sorted) order,
 * converted into the chunk as the file stores it, skipping the planar
 * block and the core's generic copy out of it.  Little-endian hosts
 * only (the file is little-endian): exr_encode() checks. */
static exr_result_t exr_pack(exr_encode_pipeline_t *enc)
{
	exr_thread *th = enc->encoding_user_data;
	const struct exr_impl *e = th->e;
	const exr_task *t = th->task;
	uint8_t *out = enc->packed_buffer;
	size_t w = (size_t)e->width;

	for (int l = 0; l < enc->chunk.height; l++) {
		size_t first = (size_t)(enc->chunk.start_y + l - t->base) * w;
		uint8_t *at[CH_COUNT];
		for (int i = 0; i < enc->channel_count; i++) {
			int ch = th->map[i];
			at[ch] = out;
			out += w * exr_sample_size(e->type[ch]);
		}
#ifdef EXR_F16C
		if (e->f16c)
			exr_halves4(t->src->rgba + 4 * first, w, at[CH_R], at[CH_G],
			            at[CH_B], at[CH_A]);
#endif
		for (int i = 0; i < enc->channel_count; i++) {
			int ch = th->map[i];
			if (!e->f16c || ch > CH_A)
				exr_samples(e, ch, at[ch], t->src, first, w);
		}
	}
	enc->packed_bytes = (uint64_t)(out - (uint8_t *)enc->packed_buffer);
	return EXR_ERR_SUCCESS;
}

static int exr_little_endian(void)
{
	const uint16_t one = 1;
	uint8_t b;
	memcpy(&b, &one, 1);
	return b == 1;
}

/* Encodes one chunk at y0 whose lines are in th's block, or, when the
 * task has them in the caller's buffers, packed from there. */
static exr_result_t exr_encode(struct exr_impl *e, exr_thread *th,
                               exr_task *t, int y0)
{
	exr_chunk_info_t cinfo;
	exr_encode_pipeline_t *enc = &th->enc;
	exr_result_t rv;

	rv = exr_write_scanline_chunk_info(e->ctxt, e->part, y0, &cinfo);
	if (rv != EXR_ERR_SUCCESS)
		return rv;
	rv = th->started ? exr_encoding_update(e->ctxt, e->part, &cinfo, enc)
	                 : exr_encoding_initialize(e->ctxt, e->part, &cinfo, enc);
	if (rv != EXR_ERR_SUCCESS)
		return rv;
	if (!th->started)
		th->started = 1;
	for (int i = 0; i < enc->channel_count; i++) {
		exr_coding_channel_info_t *c = &enc->channels[i];
		int ch = exr_channel_index(c->channel_name);
		if (ch < 0)
			return EXR_ERR_INVALID_ARGUMENT;
		int32_t k = (int32_t)exr_sample_size(e->type[ch]);
		c->user_data_type = (uint16_t)e->type[ch];
		c->user_bytes_per_element = (int16_t)k;
		c->user_pixel_stride = k;
		c->user_line_stride = k * e->width;
		c->encode_from_ptr = th->block + e->off[ch];
		th->map[i] = ch;
	}
	if (th->started == 1) {
		rv = exr_encoding_choose_default_routines(e->ctxt, e->part, enc);
		if (rv != EXR_ERR_SUCCESS)
			return rv;
		/* no waiting for the chunks before: the order is kept here */
		enc->yield_until_ready_fn = NULL;
		enc->write_fn = exr_capture;
		if (th->ld != NULL)
			enc->compress_fn = exr_zip;
		th->pack = enc->convert_and_pack_fn;
		th->e = e;
		th->started = 2;
	}
	if (th->pack != NULL)
		enc->convert_and_pack_fn = t->src != NULL && exr_little_endian()
		                           ? exr_pack : th->pack;
	th->task = t;
	enc->encoding_user_data = th;
	return exr_encoding_run(e->ctxt, e->part, enc);
}

/* Runs a task on thread th: fills and encodes its chunks. */
static void exr_task_run(struct exr_impl *e, exr_thread *th, exr_task *t)
{
	int y = t->y0;

	t->rv = EXR_ERR_SUCCESS;
	for (int c = 0; c < t->chunks && t->rv == EXR_ERR_SUCCESS; c++) {
		int n = exr_chunk_lines(e, y);
		size_t before = t->nout;
		if (t->src == NULL)
			memcpy(th->block, e->carry, e->block);
		else if (!exr_little_endian())
			exr_fill(e, th->block, 0, t->src, y - t->base, n);
		t->rv = exr_encode(e, th, t, y);
		t->size[c] = t->nout - before;
		y += n;
	}
}

/* Hands a task's chunks to the core, in order. */
static exr_result_t exr_task_write(struct exr_impl *e, const exr_task *t)
{
	exr_result_t rv = t->rv;
	size_t at = 0;
	int y = t->y0;

	for (int c = 0; c < t->chunks && rv == EXR_ERR_SUCCESS; c++) {
		rv = exr_write_scanline_chunk(e->ctxt, e->part, y, t->out + at,
		                              t->size[c]);
		at += t->size[c];
		y += exr_chunk_lines(e, y);
	}
	return rv;
}

static void exr_task_on(void *ctx, int i, int thread)
{
	struct exr_impl *e = ctx;
	exr_task_run(e, &e->th[thread], &e->task[i]);
}

/* Runs n tasks, in parallel when there are several, and writes them. */
static exr_result_t exr_wave(struct exr_impl *e, int n)
{
	exr_result_t rv = EXR_ERR_SUCCESS;

	/* every task's room for its chunks, at the most the core gives a
	 * compressed chunk, so that the threads allocate nothing */
	for (int i = 0; i < n; i++)
		if (exr_reserve(&e->task[i], (size_t)e->task[i].chunks *
		                exr_chunk_room(e)) != 0)
			return EXR_ERR_OUT_OF_MEMORY;
	thr_run(e->threads, n, exr_task_on, e);
	for (int i = 0; i < n; i++) {
		if (rv == EXR_ERR_SUCCESS)
			rv = e->task[i].nomem ? EXR_ERR_OUT_OF_MEMORY
			                      : exr_task_write(e, &e->task[i]);
		e->task[i].nout = 0;
		e->task[i].nomem = 0;
	}
	return rv;
}

vc_status exr_rows(exr_state *s, const vc_framebuffer *rows)
{
	struct exr_impl *e = s->im;
	exr_result_t rv = EXR_ERR_SUCCESS;
	int n = rows->height, r = 0;
	int per = exr_task_chunks(e);

	if (n <= 0 || n > e->height - e->y || rows->width != e->width)
		return VC_ERR_MISUSE;
	if (e->carry_lines > 0) {
		int want = exr_chunk_lines(e, e->carry_y0) - e->carry_lines;
		int k = n < want ? n : want;
		exr_fill(e, e->carry, e->carry_lines, rows, 0, k);
		e->carry_lines += k;
		r = k;
		if (k == want) {
			exr_task *t = &e->task[0];
			t->y0 = e->carry_y0;
			t->chunks = 1;
			t->src = NULL;
			rv = exr_wave(e, 1);
			e->carry_lines = 0;
		}
	}
	while (r < n && rv == EXR_ERR_SUCCESS) {
		/* as many tasks of whole chunks as the rows left fill */
		int nt = 0, y = e->y + r;
		while (nt < e->ntask && y < e->y + n) {
			exr_task *t = &e->task[nt];
			t->y0 = y;
			t->chunks = 0;
			t->src = rows;
			t->base = e->y;
			while (t->chunks < per && y < e->y + n &&
			       y + exr_chunk_lines(e, y) <= e->y + n) {
				y += exr_chunk_lines(e, y);
				t->chunks++;
			}
			if (t->chunks == 0)
				break;
			nt++;
		}
		if (nt == 0) {
			/* less than a chunk: kept until the next band */
			e->carry_y0 = e->y + r;
			e->carry_lines = n - r;
			exr_fill(e, e->carry, 0, rows, r, n - r);
			break;
		}
		rv = exr_wave(e, nt);
		r = y - e->y;
	}
	if (rv != EXR_ERR_SUCCESS)
		return exr_status(rv, e);
	e->y += n;
	return VC_OK;
}

/* Adds the part and its channels and writes the header. */
static exr_result_t exr_setup(struct exr_impl *e, exr_compression_t comp)
{
	exr_result_t rv;

	rv = exr_add_part(e->ctxt, NULL, EXR_STORAGE_SCANLINE, &e->part);
	if (rv == EXR_ERR_SUCCESS)
		rv = exr_initialize_required_attr_simple(e->ctxt, e->part,
		                                         e->width, e->height,
		                                         comp);
	e->zip = comp == EXR_COMPRESSION_ZIP || comp == EXR_COMPRESSION_ZIPS;
	for (int ch = 0; ch < CH_COUNT && rv == EXR_ERR_SUCCESS; ch++)
		if (e->has[ch])
			rv = exr_add_channel(e->ctxt, e->part, exr_names[ch],
			                     e->type[ch],
			                     EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
	if (rv == EXR_ERR_SUCCESS)
		rv = exr_write_header(e->ctxt);
	if (rv == EXR_ERR_SUCCESS)
		rv = exr_get_scanlines_per_chunk(e->ctxt, e->part, &e->lpc);
	if (rv == EXR_ERR_SUCCESS && e->lpc <= 0)
		rv = EXR_ERR_INVALID_ARGUMENT;
	return rv;
}

/* The blocks, tasks and pipelines, once the chunk's lines are known. */
static vc_status exr_alloc(struct exr_impl *e)
{
	size_t lines = (size_t)(e->height < e->lpc ? e->height : e->lpc);

	e->block = 0;
	for (int ch = 0; ch < CH_COUNT; ch++) {
		e->off[ch] = e->block;
		if (e->has[ch]) {
			e->block += (size_t)e->width * lines *
			            exr_sample_size(e->type[ch]);
			/* each plane starts on a float's alignment */
			e->block = (e->block + 3) / 4 * 4;
		}
	}
#ifdef EXR_F16C
	e->f16c = e->type[CH_R] == EXR_PIXEL_HALF && cpu_f16c();
#endif
	e->threads = thr_writer();
	size_t room = (size_t)exr_task_chunks(e) * exr_chunk_room(e);
	e->ntask = EXR_WAVE_TASKS * e->threads;
	while (e->ntask > 2 * e->threads &&
	       (size_t)e->ntask * room > EXR_WAVE_BYTES)
		e->ntask--;
	e->th = calloc((size_t)e->threads, sizeof *e->th);
	e->task = calloc((size_t)e->ntask, sizeof *e->task);
	e->carry = malloc(e->block);
	if (e->th == NULL || e->task == NULL || e->carry == NULL)
		return VC_ERR_NOMEM;
	for (int i = 0; i < e->threads; i++) {
		exr_encode_pipeline_t init = EXR_ENCODE_PIPELINE_INITIALIZER;
		e->th[i].enc = init;
		/* all of a thread's memory at once: the same allocations
		 * whichever chunks it happens to take */
		e->th[i].block = malloc(e->block);
		if (e->zip) {
			e->th[i].ld = libdeflate_alloc_compressor(EXR_ZIP_LEVEL);
			e->th[i].zip = malloc(e->block);
			e->th[i].seen = malloc(e->block);
			e->th[i].nzip = e->block;
			e->th[i].zs_ready = deflateInit2(&e->th[i].zs, 1,
			                                 Z_DEFLATED, -15, 8,
			                                 Z_RLE) == Z_OK;
		}
		if (e->th[i].block == NULL ||
		    (e->zip && (e->th[i].ld == NULL || e->th[i].zip == NULL ||
		                e->th[i].seen == NULL ||
		                !e->th[i].zs_ready)))
			return VC_ERR_NOMEM;
	}
	return VC_OK;
}

vc_status exr_begin(exr_state *s, out_file *of, vc_write_fn write, void *ctx,
                    const vc_framebuffer *shape, unsigned flags)
{
	exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
	exr_compression_t comp = EXR_COMPRESSION_ZIP;
	struct exr_impl *e;
	exr_result_t rv;
	vc_status st;
	int lpc = 16;

	s->im = NULL;
	st = vc_write_exr_check(shape, flags);
	if (st != VC_OK)
		return st;
	(void)exr_compression(flags, &comp, &lpc);
	e = calloc(1, sizeof *e);
	if (e == NULL)
		return VC_ERR_NOMEM;
	s->im = e;
	e->of = of;
	e->write = write;
	e->ctx = ctx;
	e->width = shape->width;
	e->height = shape->height;
	for (int ch = 0; ch < CH_COUNT; ch++) {
		e->has[ch] = exr_has(shape, ch);
		e->type[ch] = exr_type(ch, flags);
	}
	init.error_handler_fn = exr_quiet;
	init.user_data = e;
	init.write_fn = exr_io;
	/* The name only labels the stream in messages; with write_fn set the
	 * core opens no file. */
	rv = exr_start_write(&e->ctxt, "vecino.exr", EXR_WRITE_FILE_DIRECTLY,
	                     &init);
	if (rv == EXR_ERR_SUCCESS)
		rv = exr_setup(e, comp);
	if (rv != EXR_ERR_SUCCESS)
		return exr_status(rv, e);
	/* Should the core chunk otherwise than the check assumed. */
	if (e->lpc != lpc && (st = exr_fits(shape, flags, e->lpc)) != VC_OK)
		return st;
	return exr_alloc(e);
}

vc_status exr_end(exr_state *s, int commit)
{
	struct exr_impl *e = s->im;
	vc_status st = VC_OK;

	if (e == NULL)
		return VC_ERR_NOMEM;
	/* the pipelines free through the context: before exr_finish */
	if (e->th != NULL)
		for (int i = 0; i < e->threads; i++) {
			if (e->th[i].started)
				(void)exr_encoding_destroy(e->ctxt, &e->th[i].enc);
			free(e->th[i].block);
			free(e->th[i].zip);
			free(e->th[i].seen);
			free(e->th[i].seen_out);
			libdeflate_free_compressor(e->th[i].ld);
			if (e->th[i].zs_ready)
				deflateEnd(&e->th[i].zs);
		}
	if (e->ctxt != NULL) {
		/* exr_finish writes the offset table, so it decides success
		 * too; without commit its writes go nowhere that stays. */
		exr_result_t rv = exr_finish(&e->ctxt);
		st = exr_status(rv, e);
	}
	if (commit && st == VC_OK && e->of == NULL &&
	    e->write(e->ctx, e->mem.buf, e->mem.len) != 0)
		st = VC_ERR_IO;
	if (e->task != NULL)
		for (int i = 0; i < e->ntask; i++)
			free(e->task[i].out);
	free(e->th);
	free(e->task);
	free(e->carry);
	free(e->mem.buf);
	free(e);
	s->im = NULL;
	return st;
}
