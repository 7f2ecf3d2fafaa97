/*
 * exr.c - OpenEXR writer through the OpenEXR C core API: one scanline part,
 * ZIP compression, R G B A as half, and Z (float), N.X N.Y N.Z (half) and
 * id (float) for the AOV buffers the framebuffer has.
 *
 * The core writes the header first, then the chunks, and at exr_finish()
 * seeks back to fill in the chunk offset table between them.  A vc_write_fn
 * sink cannot seek, so the file is assembled in memory, keyed by offset,
 * and handed to the sink in order once the library is done with it.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* openexr.h declares anonymous unions, which -Wpedantic rejects in C99;
 * the library's ABI is C11-compatible, so only the warning is silenced. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#include <openexr.h>
#pragma GCC diagnostic pop

#include "internal.h"
#include "outfile.h"

/* Scanlines in a chunk of a ZIP-compressed part, as the EXR format has
 * them; vc_write_exr_check() counts on it before any context exists. */
#define EXR_ZIP_LINES 16

/* Our channels, in the order we add them.  The encoder lists the channels
 * sorted by name instead, so they are matched by name. */
enum { CH_R, CH_G, CH_B, CH_A, CH_Z, CH_NX, CH_NY, CH_NZ, CH_ID, CH_COUNT };

static const struct exr_chan {
	const char *name;
	exr_pixel_type_t type;
} exr_chans[CH_COUNT] = {
	{"R", EXR_PIXEL_HALF}, {"G", EXR_PIXEL_HALF}, {"B", EXR_PIXEL_HALF},
	{"A", EXR_PIXEL_HALF}, {"Z", EXR_PIXEL_FLOAT},
	{"N.X", EXR_PIXEL_HALF}, {"N.Y", EXR_PIXEL_HALF},
	{"N.Z", EXR_PIXEL_HALF}, {"id", EXR_PIXEL_FLOAT},
};

/* The file being assembled: buf[0, len).  A range the library skipped (the
 * offset table, until exr_finish() comes back to it) reads as zeros. */
typedef struct exr_mem {
	uint8_t *buf;
	size_t len, cap;
	int nomem;  /* a write failed for want of memory */
} exr_mem;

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

/* exr_write_func_ptr_t into an exr_mem. */
static int64_t exr_mem_write(exr_const_context_t ctxt, void *ud,
                             const void *data, uint64_t sz, uint64_t offset,
                             exr_stream_error_func_ptr_t error_cb)
{
	exr_mem *m = ud;
	size_t end;

	(void)ctxt;
	(void)error_cb;
	if (offset > SIZE_MAX || sz > SIZE_MAX - (size_t)offset ||
	    sz > INT64_MAX)
		return -1;
	end = (size_t)offset + (size_t)sz;
	if (end > m->cap) {
		size_t cap = m->cap < 4096 ? 4096 : m->cap;
		uint8_t *grown;
		while (cap < end)
			cap = cap > SIZE_MAX / 2 ? end : cap * 2;
		grown = realloc(m->buf, cap);
		if (grown == NULL) {
			m->nomem = 1;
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

static vc_status exr_status(exr_result_t rv, const exr_mem *m)
{
	if (rv == EXR_ERR_SUCCESS)
		return VC_OK;
	if (rv == EXR_ERR_OUT_OF_MEMORY || m->nomem)
		return VC_ERR_NOMEM;
	return VC_ERR_IO;
}

/* Bytes of one sample of a channel of type t in the file. */
static size_t exr_sample_size(exr_pixel_type_t t)
{
	return t == EXR_PIXEL_HALF ? 2 : 4;
}

/* Converts the lines [y0, y0 + lines) of channel ch into the planar scratch
 * block dst (lines * width samples of the channel's file type). */
static void exr_fill(void *dst, int ch, const vc_framebuffer *fb, int y0,
                     int lines)
{
	size_t w = (size_t)fb->width;
	size_t first = (size_t)y0 * w, n = (size_t)lines * w, i;
	uint16_t *h = dst;
	float *f = dst;

	switch (ch) {
	case CH_R: case CH_G: case CH_B: case CH_A:
		for (i = 0; i < n; i++)
			h[i] = exr_half(fb->rgba[(first + i) * 4 + (size_t)ch]);
		break;
	case CH_NX: case CH_NY: case CH_NZ:
		for (i = 0; i < n; i++)
			h[i] = exr_half(fb->normal[(first + i) * 3 +
			                           (size_t)(ch - CH_NX)]);
		break;
	case CH_ID:
		/* Exact for |id| < 2^24, as the header promises. */
		for (i = 0; i < n; i++)
			f[i] = (float)fb->id[first + i];
		break;
	default:
		break;
	}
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

static int exr_channel_index(const char *name)
{
	int ch;

	for (ch = 0; ch < CH_COUNT; ch++)
		if (strcmp(name, exr_chans[ch].name) == 0)
			return ch;
	return -1;
}

/* Adds the part and its channels and writes the header. */
static exr_result_t exr_setup(exr_context_t ctxt, const vc_framebuffer *fb,
                              int *part)
{
	exr_result_t rv;
	int ch;

	rv = exr_add_part(ctxt, NULL, EXR_STORAGE_SCANLINE, part);
	if (rv == EXR_ERR_SUCCESS)
		rv = exr_initialize_required_attr_simple(ctxt, *part, fb->width,
		                                         fb->height,
		                                         EXR_COMPRESSION_ZIP);
	for (ch = 0; ch < CH_COUNT && rv == EXR_ERR_SUCCESS; ch++)
		if (exr_has(fb, ch))
			rv = exr_add_channel(ctxt, *part, exr_chans[ch].name,
			                     exr_chans[ch].type,
			                     EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
	if (rv == EXR_ERR_SUCCESS)
		rv = exr_write_header(ctxt);
	return rv;
}

/* Encodes every chunk of the part.  scratch holds, for each channel we
 * convert, one chunk of it at offset off[ch]. */
static exr_result_t exr_chunks(exr_context_t ctxt, int part,
                               const vc_framebuffer *fb, int32_t lpc,
                               uint8_t *scratch, const size_t *off)
{
	exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
	exr_result_t rv = EXR_ERR_SUCCESS;
	int started = 0, y, i;
	int32_t stride;

	for (y = 0; y < fb->height && rv == EXR_ERR_SUCCESS; y += lpc) {
		exr_chunk_info_t cinfo;
		int lines = fb->height - y < lpc ? fb->height - y : lpc;

		rv = exr_write_scanline_chunk_info(ctxt, part, y, &cinfo);
		if (rv != EXR_ERR_SUCCESS)
			break;
		if (started) {
			rv = exr_encoding_update(ctxt, part, &cinfo, &enc);
		} else {
			rv = exr_encoding_initialize(ctxt, part, &cinfo, &enc);
			started = rv == EXR_ERR_SUCCESS;
		}
		if (rv != EXR_ERR_SUCCESS)
			break;
		for (i = 0; i < enc.channel_count; i++) {
			exr_coding_channel_info_t *c = &enc.channels[i];
			int ch = exr_channel_index(c->channel_name);
			if (ch < 0) {
				rv = EXR_ERR_INVALID_ARGUMENT;
				break;
			}
			stride = (int32_t)exr_sample_size(exr_chans[ch].type);
			c->user_data_type = (uint16_t)exr_chans[ch].type;
			c->user_bytes_per_element = (int16_t)stride;
			c->user_pixel_stride = stride;
			c->user_line_stride = stride * fb->width;
			if (ch == CH_Z) {
				/* Float to float: straight from the caller's buffer. */
				c->encode_from_ptr = (const uint8_t *)
					(fb->depth + (size_t)y * (size_t)fb->width);
			} else {
				exr_fill(scratch + off[ch], ch, fb, y, lines);
				c->encode_from_ptr = scratch + off[ch];
			}
		}
		if (rv == EXR_ERR_SUCCESS && started == 1) {
			rv = exr_encoding_choose_default_routines(ctxt, part, &enc);
			started = 2;
		}
		if (rv == EXR_ERR_SUCCESS)
			rv = exr_encoding_run(ctxt, part, &enc);
	}
	if (started) {
		exr_result_t drv = exr_encoding_destroy(ctxt, &enc);
		if (rv == EXR_ERR_SUCCESS)
			rv = drv;
	}
	return rv;
}

/* Whether fb fits scanline chunks of lpc lines: the core counts a line's
 * bytes of one channel in int32_t, and the file stores a chunk's size as
 * an int32_t (a chunk that ZIP cannot shrink is stored as it is). */
static vc_status exr_fits(const vc_framebuffer *fb, int32_t lpc)
{
	size_t line = 0, lines = (size_t)(fb->height < lpc ? fb->height : lpc);
	int ch;

	if (fb->width > INT32_MAX / 4)
		return VC_ERR_LIMIT;
	for (ch = 0; ch < CH_COUNT; ch++)
		if (exr_has(fb, ch))
			line += (size_t)fb->width * exr_sample_size(exr_chans[ch].type);
	return line * lines > (size_t)INT32_MAX ? VC_ERR_LIMIT : VC_OK;
}

VC_API vc_status vc_write_exr_check(const vc_framebuffer *fb, unsigned flags)
{
	if (fb == NULL || fb->rgba == NULL || fb->width <= 0 ||
	    fb->height <= 0 || flags != 0)
		return VC_ERR_MISUSE;
	return exr_fits(fb, EXR_ZIP_LINES);
}

VC_API vc_status vc_write_exr_to(vc_write_fn write, void *ctx,
                                 const vc_framebuffer *fb, unsigned flags)
{
	exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
	exr_context_t ctxt = NULL;
	exr_mem mem = {NULL, 0, 0, 0};
	exr_result_t rv, frv;
	uint8_t *scratch = NULL;
	size_t off[CH_COUNT], total = 0;
	int32_t lpc = 0;
	int part = 0, ch;
	vc_status st, limit = VC_OK;

	if (write == NULL)
		return VC_ERR_MISUSE;
	st = vc_write_exr_check(fb, flags);
	if (st != VC_OK)
		return st;

	init.error_handler_fn = exr_quiet;
	init.user_data = &mem;
	init.write_fn = exr_mem_write;
	/* The name only labels the stream in messages; with write_fn set the
	 * core opens no file. */
	rv = exr_start_write(&ctxt, "vecino.exr", EXR_WRITE_FILE_DIRECTLY,
	                     &init);
	if (rv == EXR_ERR_SUCCESS)
		rv = exr_setup(ctxt, fb, &part);
	if (rv == EXR_ERR_SUCCESS)
		rv = exr_get_scanlines_per_chunk(ctxt, part, &lpc);
	if (rv == EXR_ERR_SUCCESS && lpc <= 0)
		rv = EXR_ERR_INVALID_ARGUMENT;
	/* Should the core chunk otherwise than the check assumed. */
	if (rv == EXR_ERR_SUCCESS && lpc != EXR_ZIP_LINES)
		limit = exr_fits(fb, lpc);
	if (rv == EXR_ERR_SUCCESS && limit == VC_OK) {
		/* One chunk of each converted channel, as large as the largest
		 * chunk really is (a picture lower than lpc lines has one
		 * short chunk), at the channel's own sample size; each block
		 * starts on a float's alignment. */
		size_t lines = (size_t)(fb->height < lpc ? fb->height : lpc);
		for (ch = 0; ch < CH_COUNT; ch++) {
			off[ch] = total;
			if (exr_has(fb, ch) && ch != CH_Z) {
				total += (size_t)fb->width * lines *
				         exr_sample_size(exr_chans[ch].type);
				total = (total + sizeof(float) - 1) /
				        sizeof(float) * sizeof(float);
			}
		}
		scratch = malloc(total);
		if (scratch == NULL)
			rv = EXR_ERR_OUT_OF_MEMORY;
	}
	if (rv == EXR_ERR_SUCCESS && limit == VC_OK)
		rv = exr_chunks(ctxt, part, fb, lpc, scratch, off);
	/* exr_finish writes the offset table, so it decides success too. */
	frv = exr_finish(&ctxt);
	if (rv == EXR_ERR_SUCCESS)
		rv = frv;
	st = limit != VC_OK ? limit : exr_status(rv, &mem);
	if (st == VC_OK && write(ctx, mem.buf, mem.len) != 0)
		st = VC_ERR_IO;
	free(scratch);
	free(mem.buf);
	return st;
}

VC_API vc_status vc_write_exr(const char *path, const vc_framebuffer *fb,
                              unsigned flags)
{
	out_file of;
	vc_status st;

	/* Check the arguments and the size before creating anything on
	 * disk. */
	if (path == NULL || path[0] == '\0')
		return VC_ERR_MISUSE;
	st = vc_write_exr_check(fb, flags);
	if (st != VC_OK)
		return st;
	st = out_open(&of, path);
	if (st != VC_OK)
		return st;
	st = vc_write_exr_to(out_write, &of, fb, flags);
	return out_finish(&of, st);
}
