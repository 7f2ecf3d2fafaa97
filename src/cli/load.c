/*
 * load.c - the scene: read from a file or standard input by the parser its
 * extension or --input-format names, then -W, -H and the camera options
 * applied over what the scene says.
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"

static int report_scene_error(const vc_scene *s, vc_status st)
{
	const vc_error *e = vc_scene_error(s);
	if (e && e->line > 0)
		fprintf(stderr, "%s:%d:%d: %s\n", e->file, e->line, e->col, e->message);
	else
		fprintf(stderr, "vecino: %s\n",
		        e && e->message[0] ? e->message : vc_status_str(st));
	return 1;
}

static vc_status apply_camera(vc_scene *s, const options *o)
{
	if (!(o->have_eye || o->have_target || o->have_up || o->have_fov))
		return VC_OK;
	vc_info in;
	vc_scene_info(s, &in);
	return vc_set_camera(s, o->have_eye ? o->eye : in.eye,
	                     o->have_target ? o->target : in.target,
	                     o->have_up ? o->up : in.up,
	                     o->have_fov ? o->fov : in.fov);
}

/* --background over the scene's; --light added to the scene's lights
 * (a model without lights then has those instead of the light at the
 * eye). */
static vc_status apply_lights(vc_scene *s, const options *o)
{
	vc_status st = VC_OK;
	if (o->have_background)
		st = vc_set_background(s, o->background);
	for (int i = 0; i < o->nlights && st == VC_OK; i++)
		st = vc_add_light(s, o->light[i], o->light[i] + 3);
	return st;
}

/* -W and -H, each over the scene's own when given. */
static vc_status apply_size(vc_scene *s, const options *o)
{
	if (!(o->width || o->height))
		return VC_OK;
	vc_info info;
	vc_scene_info(s, &info);
	return vc_set_image(s, o->width ? o->width : info.width,
	                    o->height ? o->height : info.height);
}

/* The OpenSCAD reader's warnings, as the errors are printed. */
static void print_warning(void *ctx, const char *file, int line, int col,
                          const char *message)
{
	(void)ctx;
	fprintf(stderr, "%s:%d:%d: warning: %s\n", file, line, col, message);
}

int cli_open_scene(const options *o, FILE **in, const char **name)
{
	*name = "<stdin>";
	*in = stdin;
	if (o->scene && strcmp(o->scene, "-") != 0) {
		*name = o->scene;
		*in = fopen(o->scene, "rb");
		if (!*in) {
			fprintf(stderr, "vecino: cannot open '%s': %s\n", o->scene, strerror(errno));
			return 1;
		}
	}
	/* A directory opens, then fails at the first read: say so by name. */
	struct stat sb;
	if (fstat(fileno(*in), &sb) == 0 && S_ISDIR(sb.st_mode)) {
		fprintf(stderr, "vecino: cannot read '%s': %s\n", *name, strerror(EISDIR));
		if (*in != stdin)
			fclose(*in);
		*in = NULL;
		return 1;
	}
	return 0;
}

/* The parser o asks for, and its options. */
static int scene_input(const options *o, int quiet, vc_openscad_options *oo)
{
	int input = o->input;
	if (input == IN_AUTO)
		input = o->scene && cli_ends_with(o->scene, ".csg") ? IN_OPENSCAD : IN_SCN;
	vc_openscad_options_default(oo);
	oo->skip_unsupported = o->skip_unsupported;
	oo->facets = o->facets;
	oo->look = o->look;
	oo->has_floor = o->have_floor;
	memcpy(oo->floor, o->floor, sizeof oo->floor);
	oo->optics = o->have_optics ? &o->optics : NULL;
	oo->warn = quiet ? NULL : print_warning;
	return input;
}

/* --floor is for an OpenSCAD model, which the reader compiles with it:
 * a scene file states its own floor, as an object. */
static int floor_refused(const options *o, int input, int quiet)
{
	if (!o->have_floor || input == IN_OPENSCAD)
		return 0;
	if (!quiet)
		fprintf(stderr, "vecino: --floor is for OpenSCAD models; a scene "
		        "file states its floor as an object, such as 'object plane "
		        "{ normal 0 0 1  offset Z }'\n");
	return 1;
}

/* After the parse (status st): the overrides, and the error, if any,
 * printed unless quiet.  On 0, *out is s; otherwise s is destroyed. */
static int settle_scene(const options *o, vc_scene *s, vc_status st, int quiet,
                        vc_scene **out)
{
	if (!st)
		st = apply_size(s, o);
	if (!st)
		st = apply_lights(s, o);
	if (!st)
		st = apply_camera(s, o);
	if (st) {
		int rc = quiet ? 1 : report_scene_error(s, st);
		vc_scene_destroy(s);
		return rc;
	}
	*out = s;
	return 0;
}

int cli_load_scene(const options *o, vc_scene **out)
{
	*out = NULL;
	vc_scene *s = vc_scene_new();
	if (!s) {
		fprintf(stderr, "vecino: out of memory\n");
		return 1;
	}
	const char *name;
	FILE *in;
	if (cli_open_scene(o, &in, &name) != 0) {
		vc_scene_destroy(s);
		return 1;
	}
	vc_openscad_options oo;
	int input = scene_input(o, 0, &oo);
	if (floor_refused(o, input, 0)) {
		if (in != stdin)
			fclose(in);
		vc_scene_destroy(s);
		return 2;
	}
	errno = 0;
	vc_status st = input == IN_OPENSCAD ? vc_scene_parse_openscad_file_v2(s, in, name, &oo)
	                                    : vc_scene_parse_file(s, in, name);
	int read_err = st == VC_ERR_IO && ferror(in) ? errno : 0;
	if (in != stdin)
		fclose(in);
	if (read_err) {
		fprintf(stderr, "vecino: cannot read '%s': %s\n", name, strerror(read_err));
		vc_scene_destroy(s);
		return 1;
	}
	return settle_scene(o, s, st, 0, out);
}

int cli_scene_from_text(const options *o, const char *text, size_t len,
                        const char *name, int quiet, vc_scene **out)
{
	*out = NULL;
	vc_scene *s = vc_scene_new();
	if (!s) {
		if (!quiet)
			fprintf(stderr, "vecino: out of memory\n");
		return 1;
	}
	vc_openscad_options oo;
	int input = scene_input(o, quiet, &oo);
	if (floor_refused(o, input, quiet)) {
		vc_scene_destroy(s);
		return quiet ? 1 : 2;
	}
	vc_status st = input == IN_OPENSCAD
	               ? vc_scene_parse_openscad_v2(s, text, len, name, &oo)
	               : vc_scene_parse(s, text, len, name);
	return settle_scene(o, s, st, quiet, out);
}
