/*
 * png.c - PNG writer.  Converts the linear float RGBA of a framebuffer to
 * the 8-bit sRGB or 16-bit linear layout of libpng's simplified API and lets
 * libpng encode it into memory, then hands the bytes to the sink.  The
 * simplified API keeps libpng's setjmp/longjmp error handling inside
 * libpng, so no error can jump over our own clean-up.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <png.h>

#include "internal.h"
#include "outfile.h"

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

/* step[c] is the least float whose sRGB code is above c, found by
 * bisection over the bit patterns of the floats in [0, 1] (ordered as
 * their patterns are), so that the table gives exactly the code the
 * formula gives, at 8 comparisons a channel instead of a pow(). */
static void png_srgb_steps(float step[255])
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
		memcpy(&step[c], &lo, sizeof step[c]);
	}
}

static uint8_t png_srgb_lookup(const float step[255], float v)
{
	if (!(v > 0))
		return 0;  /* also NaN */
	int lo = 0, hi = 255;  /* the code is the number of steps <= v */
	while (lo < hi) {
		int mid = (lo + hi) / 2;
		if (step[mid] <= v)
			lo = mid + 1;
		else
			hi = mid;
	}
	return (uint8_t)lo;
}

/* 8-bit: colour sRGB-encoded, alpha straight (not premultiplied) and
 * linear, which is what PNG_FORMAT_RGBA means. */
static void png_fill8(uint8_t *dst, const float *src, size_t n)
{
	size_t i;
	int c;
	float step[255];

	png_srgb_steps(step);
	for (i = 0; i < n; i++, src += 4, dst += 4) {
		for (c = 0; c < 3; c++)
			dst[c] = png_srgb_lookup(step, src[c]);
		dst[3] = png_code8(png_clamp01(src[3]));
	}
}

/* 16-bit: PNG_FORMAT_LINEAR_RGB_ALPHA takes linear colour premultiplied by
 * alpha; libpng divides the alpha out again when it writes the file. */
static void png_fill16(uint16_t *dst, const float *src, size_t n)
{
	size_t i;
	int c;

	for (i = 0; i < n; i++, src += 4, dst += 4) {
		double a = png_clamp01(src[3]);
		for (c = 0; c < 3; c++)
			dst[c] = png_code16(png_clamp01(src[c]) * a);
		dst[3] = png_code16(a);
	}
}

VC_API vc_status vc_write_png_check(const vc_framebuffer *fb, unsigned flags)
{
	if (fb == NULL || fb->rgba == NULL || fb->width <= 0 ||
	    fb->height <= 0 || (flags & ~VC_PNG_16BIT) != 0)
		return VC_ERR_MISUSE;
	/* libpng's default "user limits" refuse larger images in png_set_IHDR;
	 * say so as a limit rather than as a failed write. */
	if (fb->width > VC_PNG_MAX_SIDE || fb->height > VC_PNG_MAX_SIDE ||
	    fb->width > PNG_USER_WIDTH_MAX || fb->height > PNG_USER_HEIGHT_MAX)
		return VC_ERR_LIMIT;
	/* 8 bytes a pixel at most, with room for PNG's worst-case growth
	 * (see PNG_IMAGE_PNG_SIZE_MAX): refuse what size_t cannot count. */
	if ((size_t)fb->width * (size_t)fb->height > SIZE_MAX / 16)
		return VC_ERR_NOMEM;
	return VC_OK;
}

VC_API vc_status vc_write_png_to(vc_write_fn write, void *ctx,
                                 const vc_framebuffer *fb, unsigned flags)
{
	png_image image;
	size_t npix, bytes, cap;
	png_alloc_size_t used;
	void *pixels, *out;
	int bits16, ok;
	vc_status st;

	if (write == NULL)
		return VC_ERR_MISUSE;
	st = vc_write_png_check(fb, flags);
	if (st != VC_OK)
		return st;
	bits16 = (flags & VC_PNG_16BIT) != 0;
	npix = (size_t)fb->width * (size_t)fb->height;
	bytes = npix * (bits16 ? 8 : 4);
	pixels = malloc(bytes);
	if (pixels == NULL)
		return VC_ERR_NOMEM;
	if (bits16)
		png_fill16(pixels, fb->rgba, npix);
	else
		png_fill8(pixels, fb->rgba, npix);

	memset(&image, 0, sizeof image);
	image.version = PNG_IMAGE_VERSION;
	image.width = (png_uint_32)fb->width;
	image.height = (png_uint_32)fb->height;
	image.format = bits16 ? PNG_FORMAT_LINEAR_RGB_ALPHA : PNG_FORMAT_RGBA;

	/* One pass into a buffer that cannot be too small; should zlib
	 * still need more, libpng reports the size and we try once more. */
	cap = PNG_IMAGE_PNG_SIZE_MAX(image);
	out = NULL;
	st = VC_ERR_IO;
	for (int attempt = 0; attempt < 2; attempt++) {
		void *grown = realloc(out, cap);
		if (grown == NULL) {
			st = VC_ERR_NOMEM;
			break;
		}
		out = grown;
		used = cap;
		ok = png_image_write_to_memory(&image, out, &used, 0, pixels,
		                               0, NULL);
		png_image_free(&image);
		if (ok) {
			st = write(ctx, out, (size_t)used) == 0 ? VC_OK
			                                        : VC_ERR_IO;
			break;
		}
		if (used <= cap)
			break;  /* a real error, not a short buffer */
		cap = used;
		image.warning_or_error = 0;
		image.message[0] = '\0';
	}
	free(out);
	free(pixels);
	return st;
}

VC_API vc_status vc_write_png(const char *path, const vc_framebuffer *fb,
                              unsigned flags)
{
	out_file of;
	vc_status st;

	/* Check the arguments and the size before creating anything on
	 * disk. */
	if (path == NULL || path[0] == '\0')
		return VC_ERR_MISUSE;
	st = vc_write_png_check(fb, flags);
	if (st != VC_OK)
		return st;
	st = out_open(&of, path);
	if (st != VC_OK)
		return st;
	st = vc_write_png_to(out_write, &of, fb, flags);
	return out_finish(&of, st);
}
