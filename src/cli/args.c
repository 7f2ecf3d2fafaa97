/*
 * args.c - the command line: getopt_long over the options of vecino(1)
 * into an options struct, the usage text, and the usage errors (exit 2).
 */
#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"

enum {
	OPT_FORMAT = 256, OPT_SHADOWS, OPT_NO_SHADOWS, OPT_AOV, OPT_INFO,
	OPT_STATS, OPT_THREADS, OPT_TILE, OPT_HELP, OPT_VERSION, OPT_PNG16,
	OPT_EYE, OPT_TARGET, OPT_UP, OPT_FOV, OPT_SCHEDULE,
	OPT_INPUT_FORMAT, OPT_SWEEPS, OPT_INTERPOLATION, OPT_AA, OPT_AA_THRESHOLD,
	OPT_AA_FILTER, OPT_AA_UNIFORM, OPT_AA_STRICT, OPT_TRANSPARENT, OPT_SKIP_UNSUPPORTED,
	OPT_FACETS, OPT_EXR_COMPRESSION, OPT_EXR_FLOAT, OPT_FRAMES, OPT_ORBIT,
	OPT_HEADLIGHT, OPT_STREAM, OPT_NO_STREAM, OPT_LOOK, OPT_BACKGROUND, OPT_LIGHT, OPT_FLOOR,
	OPT_MATERIAL
};

static const char usage_text[] =
"usage: vecino [options] [scene.scn | model.csg | -]\n"
"Ray-traces a CSG scene exactly; reads standard input when the scene is\n"
"'-' or absent.  A .csg file is OpenSCAD's CSG export.\n"
"\n"
"  -o, --output FILE    write the picture to FILE ('-': standard output)\n"
"  -W, --width N        image width, overriding the scene's\n"
"  -H, --height N       image height, overriding the scene's\n"
"      --format FMT     png or exr (default: from FILE's extension); scn or\n"
"                       openscad: the same as --input-format FMT\n"
"      --input-format F scn or openscad (default: openscad for a .csg\n"
"                       scene, scn otherwise, and for standard input)\n"
"      --skip-unsupported  OpenSCAD: render what vecino can, listing each\n"
"                       construct left out (default: refuse the model)\n"
"      --facets F       OpenSCAD's circles: auto (polygons when $fn asks for\n"
"                       at most 12 sides), exact (true circles) or openscad\n"
"                       (its polygons always)\n"
"      --png16          16-bit linear PNG instead of 8-bit sRGB\n"
"      --aov LIST       extra EXR channels: z, normal, id (comma-separated)\n"
"      --exr-compression C\n"
"                       none, rle, zips, zip (the default), piz or dwaa\n"
"      --exr-float      EXR colour as 32-bit float instead of half\n"
"      --shadows        cast shadows, whatever the scene says\n"
"      --no-shadows     cast no shadows, whatever the scene says\n"
"      --eye X,Y,Z      camera position, overriding the scene's\n"
"      --target X,Y,Z   point looked at\n"
"      --up X,Y,Z       camera up direction\n"
"      --fov DEG        vertical field of view in degrees\n"
"      --frames N       N pictures from one compiled scene, named by the\n"
"                       output's %d or %0Nd (from 0): a turntable with\n"
"      --orbit DEG      the camera turned DEG degrees in all (N steps)\n"
"                       about the up axis through the target\n"
"      --headlight      the scene's lights turn with the camera\n"
"      --look L         OpenSCAD: vecino (grey) or openscad (its preview's\n"
"                       yellow, green cut faces, background)\n"
"      --material M     OpenSCAD: optics for every material, as vecino(5)'s\n"
"                       words: 'reflection 0.3 0.3 0.3 fresnel ior 1.5'\n"
"      --background R,G,B  background colour (linear), over the scene's;\n"
"                       none: transparent, as --transparent\n"
"      --transparent    no background: alpha is the covered fraction of\n"
"                       each pixel (straight in PNG, premultiplied in EXR)\n"
"      --light X,Y,Z[,R,G,B]  a light (up to 8), added to the scene's\n"
"      --floor Z[,R,G,B]  OpenSCAD: a floor, everything below z = Z, of\n"
"                       that colour (linear; grey 0.8 without one)\n"
"      --stream         write the picture band by band as it renders\n"
"                       (the default)\n"
"      --no-stream      render the picture whole, then write it\n"
"      --schedule S     successive doubling: 'auto' (the default) is exact\n"
"                       doubling, the same picture as 000 (every pixel\n"
"                       traced) faster; XYZ[W] is the paper's X levels of\n"
"                       neighbourhood + inclusion, Y of neighbourhood, Z of\n"
"                       interpolation, W of adaptive interpolation (after\n"
"                       the X levels), which may lose small features;\n"
"                       'adaptive' picks 2002 or 3001 per tile\n"
"      --sweeps N       after a lossy schedule, N correction sweeps that\n"
"                       re-trace pixels standing out from their neighbours\n"
"      --interpolation linear|quadratic\n"
"                       the degree of colour interpolation (default linear)\n"
"";

/* The rest of the help: ISO C99 promises string literals of 4095 bytes
 * only. */
static const char usage_text2[] =
"      --aa N           anti-aliasing: up to N x N samples (N 1, 2, 4, 8 or\n"
"                       16) in the pixels an edge, a shadow or a contrast\n"
"                       crosses, none lost there that a uniform N x N grid\n"
"                       sees (default 1: one ray per pixel)\n"
"      --aa-threshold T colour contrast (sRGB, 0 to 1) between neighbours\n"
"                       on one surface that subdivides (default 0.1)\n"
"      --aa-filter F    box (the default: the pixel's mean) or tent\n"
"                       (support 2 x 2 pixels)\n"
"      --aa-uniform     every pixel's N x N samples traced (a reference)\n"
"      --aa-strict      only pixels proved uniform keep their one ray\n"
"      --threads N      render with N threads (default: all cores)\n"
"      --tile N         tile side in pixels (default 64, or 2^levels)\n"
"      --info           print the scene's counts and exit\n"
"      --stats[=FMT]    print work counters and times on standard error,\n"
"                       as text (the default) or json\n"
"  -q, --quiet          draw no progress bar (drawn only when standard\n"
"                       error is a terminal)\n"
"  -h, --help           print this help and exit\n"
"      --version        print the version and exit\n"
"\n"
"Exit status: 0 success, 1 scene or I/O error, 2 usage error.\n";

/* stdout's buffer for the help: all of it, stdout's own being smaller */
static char help_buf[sizeof usage_text + sizeof usage_text2];

int cli_usage_error(const char *fmt, const char *arg)
{
	fprintf(stderr, "vecino: ");
	fprintf(stderr, fmt, arg);
	fprintf(stderr, "\nTry 'vecino --help' for more information.\n");
	return EXIT_USAGE;
}

/* Whether s is a number as vecino(1) writes one: an optional sign, then
 * digits with an optional fraction (or a fraction alone), then an
 * optional exponent; no blanks, no hexadecimal, no inf or nan.  With
 * integer, digits alone. */
static int is_decimal(const char *s, int integer)
{
	const char *p = s;
	int digits = 0;
	if (!integer && (*p == '+' || *p == '-'))
		p++;
	for (; isdigit((unsigned char)*p); p++)
		digits++;
	if (integer)
		return digits > 0 && *p == '\0';
	if (*p == '.')
		for (p++; isdigit((unsigned char)*p); p++)
			digits++;
	if (digits == 0)
		return 0;
	if (*p == 'e' || *p == 'E') {
		p++;
		if (*p == '+' || *p == '-')
			p++;
		if (!isdigit((unsigned char)*p))
			return 0;
		while (isdigit((unsigned char)*p))
			p++;
	}
	return *p == '\0';
}

static int parse_int(const char *s, int lo, int hi, int *out)
{
	char *end;
	if (!is_decimal(s, 1))
		return 0;
	errno = 0;
	long v = strtol(s, &end, 10);
	if (errno || end == s || *end || v < lo || v > hi)
		return 0;
	*out = (int)v;
	return 1;
}

static int parse_double(const char *s, double *out)
{
	char *end;
	if (!is_decimal(s, 0))
		return 0;
	errno = 0;
	double v = strtod(s, &end);
	if (errno || end == s || *end || !isfinite(v))
		return 0;
	*out = v;
	return 1;
}

/* Splits a copy of s in buf at every comma into at most max fields, an
 * empty one included ("1,,2" has three, "" one); returns their count, or
 * -1 when s does not fit buf or has more fields. */
static int split_fields(const char *s, char *buf, size_t size, char **field,
                        int max)
{
	int n = 0;
	if (strlen(s) >= size)
		return -1;
	strcpy(buf, s);
	for (char *p = buf;; ) {
		char *comma = strchr(p, ',');
		if (n == max)
			return -1;
		field[n++] = p;
		if (!comma)
			return n;
		*comma = '\0';
		p = comma + 1;
	}
}

static int parse_vec3(const char *s, double v[3])
{
	char buf[256], *field[3];
	if (split_fields(s, buf, sizeof buf, field, 3) != 3)
		return 0;
	for (int i = 0; i < 3; i++)
		if (!parse_double(field[i], &v[i]))
			return 0;
	return 1;
}

/* k numbers, then optionally a colour R,G,B (grey g without one): into
 * v[0..k+3).  A light's X,Y,Z[,R,G,B], a floor's Z[,R,G,B]. */
static int parse_with_colour(const char *s, double *v, int k, double g)
{
	char buf[256], *field[6];
	int n = split_fields(s, buf, sizeof buf, field, k + 3);
	if (n != k && n != k + 3)
		return 0;
	v[k] = v[k + 1] = v[k + 2] = g;
	for (int i = 0; i < n; i++)
		if (!parse_double(field[i], &v[i]))
			return 0;
	return 1;
}

static int parse_aov(const char *list, options *o)
{
	char buf[256], *field[sizeof buf / 2];
	int n = split_fields(list, buf, sizeof buf, field, (int)(sizeof field / sizeof field[0]));
	for (int i = 0; i < n; i++) {
		const char *t = field[i];
		if (!strcmp(t, "z") || !strcmp(t, "depth"))
			o->aov_z = 1;
		else if (!strcmp(t, "normal") || !strcmp(t, "n"))
			o->aov_normal = 1;
		else if (!strcmp(t, "id"))
			o->aov_id = 1;
		else
			return 0;  /* an empty item too */
	}
	return n > 0;
}

/* --exr-compression's names, indexed by vc_write_exr's codes
 * (VC_EXR_ZIP is 0, then NONE, RLE, ZIPS, PIZ, DWAA). */
static int parse_exr_compression(const char *s, options *o)
{
	static const char *const names[] = {
		"zip", "none", "rle", "zips", "piz", "dwaa"
	};
	for (int i = 0; i < (int)(sizeof names / sizeof names[0]); i++)
		if (!strcmp(s, names[i])) {
			o->exr_flags = (o->exr_flags & ~VC_EXR_COMPRESSION_MASK) |
			               VC_EXR_COMPRESSION(i);
			return 1;
		}
	return 0;
}

/* scn or openscad, the parser --input-format (or --format) names. */
static int parse_input(const char *s, options *o)
{
	if (!strcmp(s, "scn"))
		o->input = IN_SCN;
	else if (!strcmp(s, "openscad"))
		o->input = IN_OPENSCAD;
	else
		return 0;
	return 1;
}

int cli_parse_args(int argc, char **argv, options *o)
{
	static const struct option longopts[] = {
		{ "output", required_argument, NULL, 'o' },
		{ "width", required_argument, NULL, 'W' },
		{ "height", required_argument, NULL, 'H' },
		{ "format", required_argument, NULL, OPT_FORMAT },
		{ "input-format", required_argument, NULL, OPT_INPUT_FORMAT },
		{ "png16", no_argument, NULL, OPT_PNG16 },
		{ "skip-unsupported", no_argument, NULL, OPT_SKIP_UNSUPPORTED },
		{ "facets", required_argument, NULL, OPT_FACETS },
		{ "look", required_argument, NULL, OPT_LOOK },
		{ "background", required_argument, NULL, OPT_BACKGROUND },
		{ "material", required_argument, NULL, OPT_MATERIAL },
		{ "light", required_argument, NULL, OPT_LIGHT },
		{ "floor", required_argument, NULL, OPT_FLOOR },
		{ "aov", required_argument, NULL, OPT_AOV },
		{ "exr-compression", required_argument, NULL, OPT_EXR_COMPRESSION },
		{ "exr-float", no_argument, NULL, OPT_EXR_FLOAT },
		{ "frames", required_argument, NULL, OPT_FRAMES },
		{ "orbit", required_argument, NULL, OPT_ORBIT },
		{ "headlight", no_argument, NULL, OPT_HEADLIGHT },
		{ "stream", no_argument, NULL, OPT_STREAM },
		{ "no-stream", no_argument, NULL, OPT_NO_STREAM },
		{ "shadows", no_argument, NULL, OPT_SHADOWS },
		{ "no-shadows", no_argument, NULL, OPT_NO_SHADOWS },
		{ "eye", required_argument, NULL, OPT_EYE },
		{ "target", required_argument, NULL, OPT_TARGET },
		{ "up", required_argument, NULL, OPT_UP },
		{ "fov", required_argument, NULL, OPT_FOV },
		{ "schedule", required_argument, NULL, OPT_SCHEDULE },
		{ "sweeps", required_argument, NULL, OPT_SWEEPS },
		{ "aa", required_argument, NULL, OPT_AA },
		{ "aa-threshold", required_argument, NULL, OPT_AA_THRESHOLD },
		{ "aa-filter", required_argument, NULL, OPT_AA_FILTER },
		{ "aa-uniform", no_argument, NULL, OPT_AA_UNIFORM },
		{ "aa-strict", no_argument, NULL, OPT_AA_STRICT },
		{ "transparent", no_argument, NULL, OPT_TRANSPARENT },
		{ "interpolation", required_argument, NULL, OPT_INTERPOLATION },
		{ "threads", required_argument, NULL, OPT_THREADS },
		{ "tile", required_argument, NULL, OPT_TILE },
		{ "info", no_argument, NULL, OPT_INFO },
		{ "stats", optional_argument, NULL, OPT_STATS },
		{ "quiet", no_argument, NULL, 'q' },
		{ "help", no_argument, NULL, 'h' },
		{ "version", no_argument, NULL, OPT_VERSION },
		{ NULL, 0, NULL, 0 }
	};
	int c;
	memset(o, 0, sizeof *o);
	o->shadows = -1;
	o->schedule = vc_schedule_default();
	o->aa = 1;
	o->aa_threshold = VC_AA_THRESHOLD;
	o->transparent = -1;
	opterr = 0;
	while ((c = getopt_long(argc, argv, ":o:W:H:hq", longopts, NULL)) != -1) {
		switch (c) {
		case 'o':
			if (!*optarg)
				return cli_usage_error("%s", "empty output file name (give -o - for standard output)");
			o->out = optarg;
			break;
		case 'W':
			if (!parse_int(optarg, 1, 1 << 20, &o->width))
				return cli_usage_error("bad width '%s'", optarg);
			break;
		case 'H':
			if (!parse_int(optarg, 1, 1 << 20, &o->height))
				return cli_usage_error("bad height '%s'", optarg);
			break;
		case OPT_FORMAT:  /* png and exr are written, scn and openscad read */
			if (!strcmp(optarg, "png"))
				o->format = FMT_PNG;
			else if (!strcmp(optarg, "exr"))
				o->format = FMT_EXR;
			else if (!parse_input(optarg, o))
				return cli_usage_error("unknown format '%s' (png, exr, scn or openscad)", optarg);
			break;
		case OPT_INPUT_FORMAT:
			if (!parse_input(optarg, o))
				return cli_usage_error("unknown input format '%s' (scn or openscad)", optarg);
			break;
		case OPT_PNG16: o->png16 = 1; break;
		case OPT_SKIP_UNSUPPORTED: o->skip_unsupported = 1; break;
		case OPT_FACETS:
			if (!strcmp(optarg, "auto"))
				o->facets = VC_FACETS_AUTO;
			else if (!strcmp(optarg, "exact"))
				o->facets = VC_FACETS_EXACT;
			else if (!strcmp(optarg, "openscad"))
				o->facets = VC_FACETS_OPENSCAD;
			else
				return cli_usage_error("unknown facets '%s' (auto, exact or openscad)", optarg);
			break;
		case OPT_AOV:
			if (!parse_aov(optarg, o))
				return cli_usage_error("bad AOV list '%s' (z, normal, id)", optarg);
			break;
		case OPT_EXR_COMPRESSION:
			if (!parse_exr_compression(optarg, o))
				return cli_usage_error("unknown EXR compression '%s' (none, rle, zips, zip, piz or dwaa)", optarg);
			o->exr_opts = 1;
			break;
		case OPT_EXR_FLOAT:
			o->exr_flags |= VC_EXR_FLOAT;
			o->exr_opts = 1;
			break;
		case OPT_FRAMES:
			if (!parse_int(optarg, 1, 1000000, &o->frames))
				return cli_usage_error("bad frame count '%s' (1 to 1000000)", optarg);
			break;
		case OPT_ORBIT:
			if (!parse_double(optarg, &o->orbit) || fabs(o->orbit) > 1e6)
				return cli_usage_error("bad --orbit '%s' (degrees)", optarg);
			break;
		case OPT_HEADLIGHT: o->headlight = 1; break;
		case OPT_LOOK:
			if (strcmp(optarg, "vecino") && strcmp(optarg, "openscad"))
				return cli_usage_error("unknown look '%s' (vecino or openscad)", optarg);
			o->look = strcmp(optarg, "openscad") ? VC_LOOK_VECINO : VC_LOOK_OPENSCAD;
			break;
		case OPT_MATERIAL:
			if (!cli_parse_material(optarg, &o->optics))
				return cli_usage_error("--material needs material keywords "
				                       "such as 'reflection 0.5 0.5 0.5 fresnel "
				                       "ior 1.5', not '%s'", optarg);
			o->have_optics = 1;
			break;
		case OPT_BACKGROUND:
			if (!strcmp(optarg, "none")) {
				o->transparent = 1;
				break;
			}
			if (!parse_vec3(optarg, o->background))
				return cli_usage_error("--background needs R,G,B or none, not '%s'", optarg);
			o->have_background = 1;
			o->transparent = 0;
			break;
		case OPT_TRANSPARENT:
			o->transparent = 1;
			break;
		case OPT_LIGHT:
			if (o->nlights == 8 || !parse_with_colour(optarg, o->light[o->nlights], 3, 1))
				return cli_usage_error("--light needs X,Y,Z or X,Y,Z,R,G,B (at most 8), not '%s'", optarg);
			o->nlights++;
			break;
		case OPT_FLOOR:
			if (!parse_with_colour(optarg, o->floor, 1, 0.8))
				return cli_usage_error("--floor needs Z or Z,R,G,B, not '%s'", optarg);
			o->have_floor = 1;
			break;
		case OPT_STREAM: o->stream = 1; break;
		case OPT_NO_STREAM: o->stream = -1; break;
		case OPT_SHADOWS: o->shadows = 1; break;
		case OPT_NO_SHADOWS: o->shadows = 0; break;
		case OPT_EYE:
			if (!parse_vec3(optarg, o->eye))
				return cli_usage_error("bad --eye '%s' (X,Y,Z)", optarg);
			o->have_eye = 1;
			break;
		case OPT_TARGET:
			if (!parse_vec3(optarg, o->target))
				return cli_usage_error("bad --target '%s' (X,Y,Z)", optarg);
			o->have_target = 1;
			break;
		case OPT_UP:
			if (!parse_vec3(optarg, o->up))
				return cli_usage_error("bad --up '%s' (X,Y,Z)", optarg);
			o->have_up = 1;
			break;
		case OPT_FOV:
			if (!parse_double(optarg, &o->fov) || !(o->fov > 0 && o->fov < 180))
				return cli_usage_error("bad --fov '%s' (degrees in (0, 180))", optarg);
			o->have_fov = 1;
			break;
		case OPT_SCHEDULE:
			if (!strcmp(optarg, "adaptive")) {
				vc_schedule a = { VC_AUTO_LEVELS, 0, 0, 0, 0 };
				o->auto_schedule = 1;
				o->schedule = a;
			} else if (vc_schedule_parse(optarg, &o->schedule) != VC_OK) {
				return cli_usage_error("bad schedule '%s': 'auto', 'adaptive', or digits xyz or xyzw adding up to at most 10", optarg);
			} else {
				o->auto_schedule = 0;
			}
			break;
		case OPT_THREADS:
			if (!parse_int(optarg, 1, 1024, &o->threads))
				return cli_usage_error("bad thread count '%s'", optarg);
			break;
		case OPT_TILE:
			if (!parse_int(optarg, 1, 1 << 16, &o->tile))
				return cli_usage_error("bad tile size '%s'", optarg);
			break;
		case OPT_SWEEPS:
			if (!parse_int(optarg, 0, 16, &o->sweeps))
				return cli_usage_error("bad sweep count '%s' (0 to 16)", optarg);
			break;
		case OPT_AA:
			if (!parse_int(optarg, 1, VC_AA_MAX, &o->aa) ||
			    (o->aa & (o->aa - 1)) != 0)
				return cli_usage_error("bad anti-aliasing '%s' (1, 2, 4, 8 or 16)", optarg);
			break;
		case OPT_AA_THRESHOLD:
			if (!parse_double(optarg, &o->aa_threshold) ||
			    !(o->aa_threshold >= 0 && o->aa_threshold <= 1))
				return cli_usage_error("bad anti-aliasing threshold '%s' (0 to 1)", optarg);
			break;
		case OPT_AA_FILTER:
			if (!strcmp(optarg, "box"))
				o->aa_filter = VC_FILTER_BOX;
			else if (!strcmp(optarg, "tent"))
				o->aa_filter = VC_FILTER_TENT;
			else
				return cli_usage_error("bad filter '%s' (box or tent)", optarg);
			break;
		case OPT_AA_UNIFORM:
			o->aa_uniform = 1;
			break;
		case OPT_AA_STRICT:
			o->aa_strict = 1;
			break;
		case OPT_INTERPOLATION:
			if (!strcmp(optarg, "linear"))
				o->quadratic = 0;
			else if (!strcmp(optarg, "quadratic"))
				o->quadratic = 1;
			else
				return cli_usage_error("bad interpolation '%s' (linear or quadratic)", optarg);
			break;
		case OPT_INFO: o->info = 1; break;
		case OPT_STATS:
			if (!optarg || !strcmp(optarg, "text"))
				o->stats = STATS_TEXT;
			else if (!strcmp(optarg, "json"))
				o->stats = STATS_JSON;
			else
				return cli_usage_error("unknown --stats format '%s' (text or json)", optarg);
			break;
		case 'q': o->quiet = 1; break;
		case 'h':
			/* the whole help in stdout's buffer, so that a failed
			 * write shows at the flush, with its errno */
			setvbuf(stdout, help_buf, _IOFBF, sizeof help_buf);
			fputs(usage_text, stdout);
			fputs(usage_text2, stdout);
			return 0;
		case OPT_VERSION: printf("vecino %s\n", VC_VERSION); return 0;
		case ':': return cli_usage_error("option '%s' needs a value", argv[optind - 1]);
		default: return cli_usage_error("unknown option '%s'", argv[optind - 1]);
		}
	}
	if (optind < argc)
		o->scene = argv[optind++];
	if (optind < argc)
		return cli_usage_error("more than one scene given ('%s')", argv[optind]);
	if (o->frames > 0 && !o->info) {
		int k = o->out ? cli_check_pattern(o->out) : 0;
		if (k < 0)
			return cli_usage_error("bad output pattern '%s': one %%d or %%0Nd (N up to 3 digits), and %%%% for a percent sign", o->out);
		if (k == 0 && o->frames > 1)
			return cli_usage_error("%s", "--frames needs an output name with %d or %0Nd, as in -o frame_%04d.png");
	}
	if ((o->orbit != 0 || o->headlight) && o->frames == 0)
		return cli_usage_error("%s", "--orbit and --headlight need --frames");
	if (o->aov_z + o->aov_normal + o->aov_id && o->format == FMT_PNG)
		return cli_usage_error("%s", "AOVs need the exr format");
	/* the exact doubling's levels fit themselves to the tile */
	int levels = vc_schedule_levels(&o->schedule) - o->schedule.certified;
	if (o->tile && levels > 0 && (1 << (levels - 1)) >= o->tile) {
		char msg[64];
		snprintf(msg, sizeof msg, "%d", 1 << (levels - 1));
		return cli_usage_error("a schedule of that many levels needs tiles larger than %s pixels", msg);
	}
	return -1;
}

int cli_ends_with(const char *s, const char *suffix)
{
	size_t n = strlen(s), k = strlen(suffix);
	return n >= k && strcasecmp(s + n - k, suffix) == 0;
}
