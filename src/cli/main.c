/*
 * main.c - the vecino command: scene text in (a file or standard input),
 * a picture out (a file or standard output).  The only program that knows
 * every stage; it is not part of the library (cli.h lists its files).
 *
 * Exit status: 0 success, 1 scene or I/O error, 2 usage, 128 + the
 * signal's number when a termination signal interrupted it.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"

/* Renders the loaded scene and writes the picture, then the --stats; a
 * size that the writer cannot take is refused before anything else.
 * With --frames, the frames one after the other from the one compiled
 * scene, into the same buffers. */
static int render_and_write(vc_scene *s, const options *o,
                            const vc_info *info)
{
	vc_framebuffer fb;
	vc_stats stats;
	cli_rig rig;
	double write_s = 0;
	int frames = o->frames > 0 ? o->frames : 1;
	int rc = cli_check_output(o, info->width, info->height);
	if (rc)
		return rc;
	if (o->frames > 0 && (rc = cli_frames_init(s, info, &rig)) != 0)
		return rc;
	int streamed = cli_streamed(o, info->width, info->height);
	memset(&fb, 0, sizeof fb);
	if (!streamed)
		rc = cli_alloc_frame(o, info->width, info->height, &fb);
	for (int f = 0; f < frames && !rc; f++) {
		options fo = *o;
		char name[4096];
		if (o->frames > 0) {
			if (cli_frame_name(o->out, f, name, sizeof name) != 0) {
				fprintf(stderr, "vecino: the name of frame %d is too "
				        "long\n", f);
				rc = 1;
				break;
			}
			fo.out = name;
			rc = cli_frames_set(s, o, &rig, f);
		}
		if (!rc && streamed)
			rc = cli_render_stream(s, &fo, info->width, info->height,
			                       &stats, &write_s);
		if (!rc && !streamed)
			rc = cli_render(s, &fo, &fb, NULL, NULL, &stats);
		if (!rc && !streamed)
			rc = cli_write(&fo, &fb, &write_s);
		if (!rc)
			cli_print_stats(&fo, &stats, info->width, info->height,
			                write_s);
	}
	cli_free_frame(&fb);
	return rc;
}

int main(int argc, char **argv)
{
	options o;
	int rc = cli_parse_args(argc, argv, &o);
	if (rc >= 0)
		return cli_flush_stdout(rc);  /* --help, --version, or a usage error */
	/* the output is settled before any work is done */
	if (!o.info && (rc = cli_choose_output(&o)) != 0)
		return rc;
	cli_catch_signals();
	vc_scene *s;
	if ((rc = cli_load_scene(&o, &s)) != 0)
		return rc;
	vc_info info;
	vc_scene_info(s, &info);
	if (o.info) {
		cli_print_info(&info);
		rc = cli_flush_stdout(0);
	} else
		rc = render_and_write(s, &o, &info);
	vc_scene_destroy(s);
	return rc;
}
