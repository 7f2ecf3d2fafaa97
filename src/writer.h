/* writer.h - the image writers' internals: a format's state between its
 * begin, its bands of rows and its end (png.c, exr.c), and the vc_writer
 * that holds one of them with its destination (writer.c). */
#ifndef VC_WRITER_H
#define VC_WRITER_H

#include <stddef.h>
#include <stdint.h>

#include "outfile.h"
#include "vecino.h"

/* ---- png.c --------------------------------------------------------------- */

struct png_srgb;
struct libdeflate_compressor;

typedef struct png_state {
	vc_write_fn write;
	void *ctx;
	int width, height, bits16;
	int threads;            /* to deflate on */
	int y;                  /* rows written */
	int started;            /* the zlib header is out */
	size_t rowbytes;        /* of a row in the file, without its filter byte */
	unsigned long adler;    /* of the filtered bytes so far */
	int per;                /* rows a piece, from the top: the same pieces
	                           however the rows come, so the same bytes */
	uint8_t *last, *cur;    /* the last row received, as in the file (zeros
	                           above the top), and a row of scratch */
	uint8_t *pend;          /* the open piece's filtered rows, when a band
	                           ends inside a piece */
	int npend;              /* rows in it */
	struct png_srgb *srgb;  /* the 8-bit sRGB tables; NULL for 16-bit */
	struct libdeflate_compressor **ld;  /* one a thread */
} png_state;

/* Checks shape and flags as vc_write_png_check() does, and writes the
 * signature and the chunks before the pixels.  Whatever it returns, end
 * with png_end(). */
vc_status png_begin(png_state *p, vc_write_fn write, void *ctx,
                    const vc_framebuffer *shape, unsigned flags);

/* The next rows rows of the picture, from rgba (4 floats a pixel, the
 * picture's width a row); the last call ends the file.  Rows that end
 * inside a piece wait in the state, filtered, for the rest of it. */
vc_status png_rows(png_state *p, const float *rgba, int rows);

/* Frees what p holds (writes nothing). */
void png_end(png_state *p);

/* ---- exr.c --------------------------------------------------------------- */

struct exr_impl;

typedef struct exr_state {
	struct exr_impl *im;
} exr_state;

/* Starts an OpenEXR file of shape's size and channels.  With of, chunks
 * are written into its file at their offsets (it must be seekable);
 * otherwise the file is kept in memory and handed to write at exr_end().
 * Whatever it returns, end with exr_end(). */
vc_status exr_begin(exr_state *e, out_file *of, vc_write_fn write, void *ctx,
                    const vc_framebuffer *shape, unsigned flags);

/* The next rows->height rows, rows' buffers pointing at the first. */
vc_status exr_rows(exr_state *e, const vc_framebuffer *rows);

/* With commit (every row given, no error), finishes the file and, in
 * memory, hands it to the sink; frees everything either way. */
vc_status exr_end(exr_state *e, int commit);

#endif
