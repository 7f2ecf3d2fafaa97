/*
 * writer.c - vc_writer: a picture written band by band, top to bottom,
 * in PNG (png.c) or OpenEXR (exr.c), to a sink or to a path.  The path
 * form writes a temporary file renamed over the destination at
 * vc_writer_close() only when every row is in and every byte is out
 * (outfile.c).  The whole-picture writers, vc_write_png() and the others,
 * are one band of this.
 */
#include <stdlib.h>

#include "internal.h"
#include "writer.h"

struct vc_writer {
	int format;
	int width, height, y;  /* y: rows received */
	int aov_z, aov_normal, aov_id;
	int path;              /* through of */
	out_file of;
	png_state png;
	exr_state exr;
	vc_status failed;      /* the first error, returned ever after */
};

static vc_status writer_check(int format, const vc_framebuffer *shape,
                              unsigned flags)
{
	if (format == VC_FORMAT_PNG)
		return vc_write_png_check(shape, flags);
	if (format == VC_FORMAT_EXR)
		return vc_write_exr_check(shape, flags);
	return VC_ERR_MISUSE;
}

/* Opens w's format on its sink, or with w->path on its file. */
static vc_status writer_begin(vc_writer *w, vc_write_fn write, void *ctx,
                              const vc_framebuffer *shape, unsigned flags)
{
	w->width = shape->width;
	w->height = shape->height;
	w->aov_z = shape->depth != NULL;
	w->aov_normal = shape->normal != NULL;
	w->aov_id = shape->id != NULL;
	if (w->format == VC_FORMAT_PNG)
		return png_begin(&w->png, write, ctx, shape, flags);
	/* a file that can seek takes the chunks where they go; a sink or a
	 * device gets the file from memory at the end */
	return exr_begin(&w->exr, w->path && !w->of.direct ? &w->of : NULL,
	                 write, ctx, shape, flags);
}

/* Ends w's format (committing when st is VC_OK and every row is in) and
 * its file, and frees w; returns the status of the whole write. */
static vc_status writer_end(vc_writer *w, vc_status st)
{
	if (st == VC_OK && w->y < w->height)
		st = VC_ERR_MISUSE;
	if (w->format == VC_FORMAT_PNG) {
		png_end(&w->png);
	} else {
		vc_status e = exr_end(&w->exr, st == VC_OK);
		if (st == VC_OK)
			st = e;
	}
	if (w->path)
		st = out_finish(&w->of, st);
	free(w);
	return st;
}

static vc_status writer_open(vc_writer **out, const char *path,
                             vc_write_fn write, void *ctx, int format,
                             const vc_framebuffer *shape, unsigned flags)
{
	vc_writer *w;
	vc_status st;

	if (out == NULL)
		return VC_ERR_MISUSE;
	*out = NULL;
	/* Check the arguments and the size before creating anything on
	 * disk. */
	st = writer_check(format, shape, flags);
	if (st != VC_OK)
		return st;
	w = calloc(1, sizeof *w);
	if (w == NULL)
		return VC_ERR_NOMEM;
	w->format = format;
	if (path != NULL) {
		st = out_open(&w->of, path);
		if (st != VC_OK) {
			free(w);
			return st;
		}
		w->path = 1;
		write = out_write;
		ctx = &w->of;
	}
	st = writer_begin(w, write, ctx, shape, flags);
	if (st != VC_OK)
		return writer_end(w, st);
	*out = w;
	return VC_OK;
}

VC_API vc_status vc_writer_open(vc_writer **out, const char *path,
                                int format, const vc_framebuffer *shape,
                                unsigned flags)
{
	if (path == NULL || path[0] == '\0') {
		if (out != NULL)
			*out = NULL;
		return VC_ERR_MISUSE;
	}
	return writer_open(out, path, NULL, NULL, format, shape, flags);
}

VC_API vc_status vc_writer_open_to(vc_writer **out, vc_write_fn write,
                                   void *ctx, int format,
                                   const vc_framebuffer *shape,
                                   unsigned flags)
{
	if (write == NULL) {
		if (out != NULL)
			*out = NULL;
		return VC_ERR_MISUSE;
	}
	return writer_open(out, NULL, write, ctx, format, shape, flags);
}

VC_API vc_status vc_writer_rows(vc_writer *w, const vc_framebuffer *rows)
{
	vc_status st;

	if (w == NULL)
		return VC_ERR_MISUSE;
	if (w->failed != VC_OK)
		return w->failed;
	if (rows == NULL || rows->rgba == NULL || rows->width != w->width ||
	    rows->height <= 0 || rows->height > w->height - w->y ||
	    (w->format == VC_FORMAT_EXR &&
	     ((w->aov_z && rows->depth == NULL) ||
	      (w->aov_normal && rows->normal == NULL) ||
	      (w->aov_id && rows->id == NULL))))
		return VC_ERR_MISUSE;  /* not an error of the file: it goes on */
	if (w->format == VC_FORMAT_PNG)
		st = png_rows(&w->png, rows->rgba, rows->height);
	else
		st = exr_rows(&w->exr, rows);
	if (st != VC_OK)
		w->failed = st;
	else
		w->y += rows->height;
	return st;
}

VC_API vc_status vc_writer_close(vc_writer *w)
{
	if (w == NULL)
		return VC_OK;
	return writer_end(w, w->failed);
}

VC_API void vc_writer_abort(vc_writer *w)
{
	if (w != NULL)
		(void)writer_end(w, VC_ERR_CANCELLED);
}

/* fb written whole: one band.  With path, the path form, else the sink. */
static vc_status writer_whole(const char *path, vc_write_fn write, void *ctx,
                              int format, const vc_framebuffer *fb,
                              unsigned flags)
{
	vc_writer *w;
	vc_status st = path != NULL
	               ? vc_writer_open(&w, path, format, fb, flags)
	               : vc_writer_open_to(&w, write, ctx, format, fb, flags);

	if (st != VC_OK)
		return st;
	st = vc_writer_rows(w, fb);
	return writer_end(w, st);
}

VC_API vc_status vc_write_png(const char *path, const vc_framebuffer *fb,
                              unsigned flags)
{
	if (path == NULL)
		return VC_ERR_MISUSE;
	return writer_whole(path, NULL, NULL, VC_FORMAT_PNG, fb, flags);
}

VC_API vc_status vc_write_png_to(vc_write_fn write, void *ctx,
                                 const vc_framebuffer *fb, unsigned flags)
{
	if (write == NULL)
		return VC_ERR_MISUSE;
	return writer_whole(NULL, write, ctx, VC_FORMAT_PNG, fb, flags);
}

VC_API vc_status vc_write_exr(const char *path, const vc_framebuffer *fb,
                              unsigned flags)
{
	if (path == NULL)
		return VC_ERR_MISUSE;
	return writer_whole(path, NULL, NULL, VC_FORMAT_EXR, fb, flags);
}

VC_API vc_status vc_write_exr_to(vc_write_fn write, void *ctx,
                                 const vc_framebuffer *fb, unsigned flags)
{
	if (write == NULL)
		return VC_ERR_MISUSE;
	return writer_whole(NULL, write, ctx, VC_FORMAT_EXR, fb, flags);
}
