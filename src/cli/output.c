/*
 * output.c - where the picture goes: a file, or standard output when -o is
 * '-' or absent and standard output is no terminal; its format from
 * --format or the file's extension; and the write itself, which the
 * termination signals wait for.
 */
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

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
	return 0;
}

static int stdout_sink(void *ctx, const void *data, size_t len)
{
	(void)ctx;
	return fwrite(data, 1, len, stdout) == len ? 0 : -1;
}

static vc_status write_picture(const options *o, const vc_framebuffer *fb)
{
	unsigned flags = o->png16 ? VC_PNG_16BIT : 0;
	vc_status st;
	if (!strcmp(o->out, "-")) {
		st = o->format == FMT_EXR ? vc_write_exr_to(stdout_sink, NULL, fb, 0)
		                          : vc_write_png_to(stdout_sink, NULL, fb, flags);
		if (!st && fflush(stdout) != 0)
			st = VC_ERR_IO;
	} else {
		st = o->format == FMT_EXR ? vc_write_exr(o->out, fb, 0)
		                          : vc_write_png(o->out, fb, flags);
	}
	return st;
}

int cli_write(const options *o, const vc_framebuffer *fb, double *seconds)
{
	const char *shown = strcmp(o->out, "-") ? o->out : "<stdout>";
	struct timespec w0, w1;
	cli_hold_signals(1);
	if (cli_interrupted()) {
		cli_hold_signals(0);
		return cli_report_interrupt(NULL);
	}
	clock_gettime(CLOCK_MONOTONIC, &w0);
	vc_status st = write_picture(o, fb);
	clock_gettime(CLOCK_MONOTONIC, &w1);
	cli_hold_signals(0);  /* a signal held during the write arrives here */
	if (st) {
		fprintf(stderr, "vecino: cannot write '%s': %s\n", shown,
		        vc_status_str(st));
		return 1;
	}
	if (cli_interrupted())
		return cli_report_interrupt(shown);
	*seconds = (w1.tv_sec - w0.tv_sec) + 1e-9 * (w1.tv_nsec - w0.tv_nsec);
	return 0;
}
