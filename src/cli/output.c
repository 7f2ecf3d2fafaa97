/*
 * output.c - where the picture goes: a file, or standard output when -o is
 * '-' or absent and standard output is no terminal, or when the file named
 * is standard output itself; its format from --format or the file's
 * extension; and the write itself, which the termination signals wait
 * for.  A failed write is reported with its reason (errno).
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

/* Whether path names this process's standard output (/dev/stdout,
 * /proc/self/fd/1, or the very file standard output goes to): then the
 * picture goes through standard output as for '-', so that a shell's
 * '>>' appends it and a pipe stays a pipe. */
static int names_stdout(const char *path)
{
	struct stat a, b;
	return stat(path, &a) == 0 && fstat(STDOUT_FILENO, &b) == 0 &&
	       a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

int cli_choose_output(options *o)
{
	if (!o->out) {
		if (isatty(STDOUT_FILENO))
			return cli_usage_error("%s", "no output: give -o FILE (or -o - for standard output)");
		o->out = "-";
	}
	if (o->format == FMT_AUTO) {
		if (!strcmp(o->out, "-") || cli_ends_with(o->out, ".png"))
			o->format = FMT_PNG;
		else if (cli_ends_with(o->out, ".exr"))
			o->format = FMT_EXR;
		else
			return cli_usage_error("cannot tell the format of '%s': use --format png|exr", o->out);
	}
	if (o->format == FMT_PNG && (o->aov_z || o->aov_normal || o->aov_id))
		return cli_usage_error("%s", "AOVs need the exr format");
	if (o->format == FMT_PNG && o->exr_opts)
		return cli_usage_error("%s", "--exr-compression and --exr-float need the exr format");
	o->to_stdout = !strcmp(o->out, "-") || names_stdout(o->out);
	return 0;
}

vc_framebuffer cli_shape(const options *o, int w, int h)
{
	/* placeholders that stand for the buffers: no pixel is read */
	static float px[4];
	static int32_t id;
	const vc_framebuffer shape = {
		w, h, px, o->aov_z ? px : NULL, o->aov_normal ? px : NULL,
		o->aov_id ? &id : NULL
	};
	return shape;
}

int cli_check_output(const options *o, int w, int h)
{
	const vc_framebuffer shape = cli_shape(o, w, h);
	unsigned flags = o->png16 ? VC_PNG_16BIT : 0;
	vc_status st = o->format == FMT_EXR ? vc_write_exr_check(&shape, o->exr_flags)
	                                    : vc_write_png_check(&shape, flags);
	int dwaa = (o->exr_flags & VC_EXR_COMPRESSION_MASK) ==
	           VC_EXR_COMPRESSION(VC_EXR_DWAA);
	if (st == VC_ERR_LIMIT && o->format == FMT_EXR && dwaa &&
	    vc_write_exr_check(&(vc_framebuffer){1, 1, shape.rgba, NULL, NULL,
	                                         NULL},
	                       o->exr_flags) == VC_ERR_LIMIT)
		fprintf(stderr, "vecino: this OpenEXR library cannot write DWAA "
		        "(its C core has it from version 3.1.8 on)\n");
	else if (st == VC_ERR_LIMIT && o->format == FMT_EXR)
		fprintf(stderr, "vecino: a %dx%d picture cannot be written as "
		        "OpenEXR: a chunk of its lines (16 at most) would pass "
		        "the format's 2 GiB\n", w, h);
	else if (st == VC_ERR_LIMIT)
		fprintf(stderr, "vecino: a %dx%d picture cannot be written as "
		        "PNG: libpng takes at most %d pixels a side\n", w, h,
		        VC_PNG_MAX_SIDE);
	else if (st)
		fprintf(stderr, "vecino: cannot write a %dx%d picture: %s\n", w, h,
		        vc_status_str(st));
	return st ? 1 : 0;
}

/* A vc_write_fn onto standard output; ctx is an int that gets errno. */
static int stdout_sink(void *ctx, const void *data, size_t len)
{
	if (fwrite(data, 1, len, stdout) == len)
		return 0;
	*(int *)ctx = errno;
	return -1;
}

/* Writes the picture; *err gets the reason of a VC_ERR_IO (0: none known). */
static vc_status write_picture(const options *o, const vc_framebuffer *fb,
                               int *err)
{
	unsigned flags = o->png16 ? VC_PNG_16BIT : 0;
	vc_status st;
	*err = 0;
	if (o->to_stdout) {
		st = o->format == FMT_EXR ? vc_write_exr_to(stdout_sink, err, fb, o->exr_flags)
		                          : vc_write_png_to(stdout_sink, err, fb, flags);
		if (!st && fflush(stdout) != 0) {
			*err = errno;
			st = VC_ERR_IO;
		}
	} else {
		errno = 0;
		st = o->format == FMT_EXR ? vc_write_exr(o->out, fb, o->exr_flags)
		                          : vc_write_png(o->out, fb, flags);
		*err = errno;  /* the path forms leave the reason there */
	}
	return st;
}

int cli_write(const options *o, const vc_framebuffer *fb, double *seconds)
{
	const char *shown = strcmp(o->out, "-") ? o->out : "<stdout>";
	struct timespec w0, w1;
	int err;
	cli_hold_signals(1);
	if (cli_interrupted()) {
		cli_hold_signals(0);
		return cli_report_interrupt(NULL);
	}
	clock_gettime(CLOCK_MONOTONIC, &w0);
	vc_status st = write_picture(o, fb, &err);
	clock_gettime(CLOCK_MONOTONIC, &w1);
	cli_hold_signals(0);  /* a signal held during the write arrives here */
	if (st) {
		fprintf(stderr, "vecino: cannot write '%s': %s\n", shown,
		        st == VC_ERR_IO && err ? strerror(err) : vc_status_str(st));
		return 1;
	}
	if (cli_interrupted())
		return cli_report_interrupt(shown);
	*seconds = (w1.tv_sec - w0.tv_sec) + 1e-9 * (w1.tv_nsec - w0.tv_nsec);
	return 0;
}

int cli_streamed(const options *o, int w, int h)
{
	(void)w;
	(void)h;
	/* both writers keep only what a file's next bytes need (a PNG's
	 * piece of rows, an OpenEXR chunk), and give the same bytes band by
	 * band as whole: the float picture stays a band of tiles */
	return o->stream >= 0;
}

int cli_stream_rows(void *ctx, const vc_framebuffer *rows, int y)
{
	cli_stream *c = ctx;
	(void)y;
	errno = 0;
	c->st = vc_writer_rows(c->w, rows);
	c->err = errno;
	return c->st != VC_OK;
}

int cli_stream_open(const options *o, int w, int h, cli_stream *c)
{
	const char *shown = strcmp(o->out, "-") ? o->out : "<stdout>";
	const vc_framebuffer shape = cli_shape(o, w, h);
	int format = o->format == FMT_EXR ? VC_FORMAT_EXR : VC_FORMAT_PNG;
	unsigned flags = o->format == FMT_EXR ? o->exr_flags
	                                      : o->png16 ? VC_PNG_16BIT : 0;
	memset(c, 0, sizeof *c);
	errno = 0;
	vc_status st = o->to_stdout
	               ? vc_writer_open_to(&c->w, stdout_sink, &c->sink_err,
	                                   format, &shape, flags)
	               : vc_writer_open(&c->w, o->out, format, &shape, flags);
	int err = o->to_stdout ? c->sink_err : errno;
	if (st) {
		fprintf(stderr, "vecino: cannot write '%s': %s\n", shown,
		        st == VC_ERR_IO && err ? strerror(err) : vc_status_str(st));
		return 1;
	}
	return 0;
}

int cli_stream_close(const options *o, cli_stream *c, double *seconds)
{
	const char *shown = strcmp(o->out, "-") ? o->out : "<stdout>";
	struct timespec w0, w1;
	int err = 0;
	cli_hold_signals(1);
	clock_gettime(CLOCK_MONOTONIC, &w0);
	errno = 0;
	vc_status st = c->st;
	if (st) {
		vc_writer_abort(c->w);
		err = o->to_stdout ? c->sink_err : c->err;
	} else {
		st = vc_writer_close(c->w);
		err = o->to_stdout ? c->sink_err : errno;
	}
	c->w = NULL;
	if (!st && o->to_stdout && fflush(stdout) != 0) {
		err = errno;
		st = VC_ERR_IO;
	}
	clock_gettime(CLOCK_MONOTONIC, &w1);
	cli_hold_signals(0);
	if (st) {
		fprintf(stderr, "vecino: cannot write '%s': %s\n", shown,
		        st == VC_ERR_IO && err ? strerror(err) : vc_status_str(st));
		return 1;
	}
	if (cli_interrupted())
		return cli_report_interrupt(shown);
	*seconds = (w1.tv_sec - w0.tv_sec) + 1e-9 * (w1.tv_nsec - w0.tv_nsec);
	return 0;
}

int cli_render_stream(const vc_scene *s, const options *o, int w, int h,
                      vc_stats *stats, double *seconds)
{
	const vc_framebuffer shape = cli_shape(o, w, h);
	cli_stream c;
	/* from the temporary file on, a signal must not end the run at once,
	 * which would leave the file: it stops the render, then the abort
	 * removes the file */
	cli_defer_signals();
	if (cli_stream_open(o, w, h, &c) != 0)
		return cli_interrupted() ? cli_report_interrupt(NULL) : 1;
	int rc = cli_render(s, o, &shape, cli_stream_rows, &c, stats);
	if (rc) {
		vc_writer_abort(c.w);
		return rc;
	}
	return cli_stream_close(o, &c, seconds);
}
