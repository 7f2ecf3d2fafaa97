/*
 * cli.c - the vecino command: scene text in (a file or standard input),
 * a picture out (a file or standard output).  The only file that knows
 * every stage; it is not part of the library.
 *
 * Exit status: 0 success, 1 scene or I/O error, 2 usage, 128 + the
 * signal's number when SIGINT or SIGTERM interrupted it.
 */
/* madvise and MADV_HUGEPAGE are not POSIX: the CLI is not the library */
#define _DEFAULT_SOURCE
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include "vecino.h"

enum { EXIT_USAGE = 2 };
enum { STATS_NONE, STATS_TEXT, STATS_JSON };
enum { FMT_AUTO, FMT_PNG, FMT_EXR };
enum { IN_AUTO, IN_SCN, IN_OPENSCAD };  /* the scene parser */
enum {
	OPT_FORMAT = 256, OPT_SHADOWS, OPT_NO_SHADOWS, OPT_AOV, OPT_INFO,
	OPT_STATS, OPT_THREADS, OPT_TILE, OPT_HELP, OPT_VERSION, OPT_PNG16,
	OPT_EYE, OPT_TARGET, OPT_UP, OPT_FOV, OPT_SCHEDULE,
	OPT_INPUT_FORMAT
};



typedef struct options {
	const char *scene;      /* path, or NULL / "-" for standard input */
	const char *out;
	int format;
	int input;              /* IN_AUTO: from the scene's extension */
	int width, height;
	int shadows;            /* -1 as the scene says */
	int aov_z, aov_normal, aov_id;
	int info, stats, png16;  /* stats: STATS_NONE, _TEXT or _JSON */
	int quiet;              /* no progress bar */
	int threads, tile;
	vc_schedule schedule;
	int auto_schedule;
	double eye[3], target[3], up[3], fov;
	int have_eye, have_target, have_up, have_fov;
} options;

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
"      --png16          16-bit linear PNG instead of 8-bit sRGB\n"
"      --aov LIST       extra EXR channels: z, normal, id (comma-separated)\n"
"      --shadows        cast shadows, whatever the scene says\n"
"      --no-shadows     cast no shadows, whatever the scene says\n"
"      --eye X,Y,Z      camera position, overriding the scene's\n"
"      --target X,Y,Z   point looked at\n"
"      --up X,Y,Z       camera up direction\n"
"      --fov DEG        vertical field of view in degrees\n"
"      --schedule XYZ[W] successive doubling: X levels of neighbourhood +\n"
"                       inclusion, Y of neighbourhood, Z of interpolation,\n"
"                       W of adaptive interpolation (after the X levels)\n"
"                       (default 000: every pixel exact); 'auto' picks\n"
"                       each tile's from its coarse level\n"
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

static int usage_error(const char *fmt, const char *arg)
{
	fprintf(stderr, "vecino: ");
	fprintf(stderr, fmt, arg);
	fprintf(stderr, "\nTry 'vecino --help' for more information.\n");
	return EXIT_USAGE;
}

static int parse_int(const char *s, int lo, int hi, int *out)
{
	char *end;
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
	errno = 0;
	double v = strtod(s, &end);
	if (errno || end == s || *end || !isfinite(v))
		return 0;
	*out = v;
	return 1;
}

static int parse_vec3(const char *s, double v[3])
{
	char buf[256];
	if (strlen(s) >= sizeof buf)
		return 0;
	strcpy(buf, s);
	char *save = NULL, *tok = strtok_r(buf, ",", &save);
	for (int i = 0; i < 3; i++) {
		if (!tok || !parse_double(tok, &v[i]))
			return 0;
		tok = strtok_r(NULL, ",", &save);
	}
	return tok == NULL;
}

static int parse_aov(const char *list, options *o)
{
	char buf[256];
	if (strlen(list) >= sizeof buf)
		return 0;
	strcpy(buf, list);
	char *save = NULL;
	for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
		if (!strcmp(t, "z") || !strcmp(t, "depth"))
			o->aov_z = 1;
		else if (!strcmp(t, "normal") || !strcmp(t, "n"))
			o->aov_normal = 1;
		else if (!strcmp(t, "id"))
			o->aov_id = 1;
		else
			return 0;
	}
	return 1;
}

/* Returns -1 to go on, or an exit status. */
static int parse_args(int argc, char **argv, options *o)
{
	static const struct option longopts[] = {
		{ "output", required_argument, NULL, 'o' },
		{ "width", required_argument, NULL, 'W' },
		{ "height", required_argument, NULL, 'H' },
		{ "format", required_argument, NULL, OPT_FORMAT },
		{ "input-format", required_argument, NULL, OPT_INPUT_FORMAT },
		{ "png16", no_argument, NULL, OPT_PNG16 },
		{ "aov", required_argument, NULL, OPT_AOV },
		{ "shadows", no_argument, NULL, OPT_SHADOWS },
		{ "no-shadows", no_argument, NULL, OPT_NO_SHADOWS },
		{ "eye", required_argument, NULL, OPT_EYE },
		{ "target", required_argument, NULL, OPT_TARGET },
		{ "up", required_argument, NULL, OPT_UP },
		{ "fov", required_argument, NULL, OPT_FOV },
		{ "schedule", required_argument, NULL, OPT_SCHEDULE },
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
	opterr = 0;
	while ((c = getopt_long(argc, argv, ":o:W:H:hq", longopts, NULL)) != -1) {
		switch (c) {
		case 'o': o->out = optarg; break;
		case 'W':
			if (!parse_int(optarg, 1, 1 << 20, &o->width))
				return usage_error("bad width '%s'", optarg);
			break;
		case 'H':
			if (!parse_int(optarg, 1, 1 << 20, &o->height))
				return usage_error("bad height '%s'", optarg);
			break;
		case OPT_FORMAT:  /* png and exr are written, scn and openscad read */
			if (!strcmp(optarg, "png"))
				o->format = FMT_PNG;
			else if (!strcmp(optarg, "exr"))
				o->format = FMT_EXR;
			else if (!strcmp(optarg, "scn"))
				o->input = IN_SCN;
			else if (!strcmp(optarg, "openscad"))
				o->input = IN_OPENSCAD;
			else
				return usage_error("unknown format '%s' (png, exr, scn or openscad)", optarg);
			break;
		case OPT_INPUT_FORMAT:
			if (!strcmp(optarg, "scn"))
				o->input = IN_SCN;
			else if (!strcmp(optarg, "openscad"))
				o->input = IN_OPENSCAD;
			else
				return usage_error("unknown input format '%s' (scn or openscad)", optarg);
			break;
		case OPT_PNG16: o->png16 = 1; break;
		case OPT_AOV:
			if (!parse_aov(optarg, o))
				return usage_error("bad AOV list '%s' (z, normal, id)", optarg);
			break;
		case OPT_SHADOWS: o->shadows = 1; break;
		case OPT_NO_SHADOWS: o->shadows = 0; break;
		case OPT_EYE:
			if (!parse_vec3(optarg, o->eye))
				return usage_error("bad --eye '%s' (X,Y,Z)", optarg);
			o->have_eye = 1;
			break;
		case OPT_TARGET:
			if (!parse_vec3(optarg, o->target))
				return usage_error("bad --target '%s' (X,Y,Z)", optarg);
			o->have_target = 1;
			break;
		case OPT_UP:
			if (!parse_vec3(optarg, o->up))
				return usage_error("bad --up '%s' (X,Y,Z)", optarg);
			o->have_up = 1;
			break;
		case OPT_FOV:
			if (!parse_double(optarg, &o->fov) || !(o->fov > 0 && o->fov < 180))
				return usage_error("bad --fov '%s' (degrees in (0, 180))", optarg);
			o->have_fov = 1;
			break;
		case OPT_SCHEDULE:
			if (!strcmp(optarg, "auto")) {
				o->auto_schedule = 1;
				o->schedule.inclusion = VC_AUTO_LEVELS;
				o->schedule.neighbour = o->schedule.interpolate = 0;
				o->schedule.adaptive = 0;
			} else if (vc_schedule_parse(optarg, &o->schedule) != VC_OK) {
				return usage_error("bad schedule '%s': digits xyz or xyzw adding up to at most 10, or 'auto'", optarg);
			} else {
				o->auto_schedule = 0;
			}
			break;
		case OPT_THREADS:
			if (!parse_int(optarg, 1, 1024, &o->threads))
				return usage_error("bad thread count '%s'", optarg);
			break;
		case OPT_TILE:
			if (!parse_int(optarg, 1, 1 << 16, &o->tile))
				return usage_error("bad tile size '%s'", optarg);
			break;
		case OPT_INFO: o->info = 1; break;
		case OPT_STATS:
			if (!optarg || !strcmp(optarg, "text"))
				o->stats = STATS_TEXT;
			else if (!strcmp(optarg, "json"))
				o->stats = STATS_JSON;
			else
				return usage_error("unknown --stats format '%s' (text or json)", optarg);
			break;
		case 'q': o->quiet = 1; break;
		case 'h': fputs(usage_text, stdout); return 0;
		case OPT_VERSION: printf("vecino %s\n", VC_VERSION); return 0;
		case ':': return usage_error("option '%s' needs a value", argv[optind - 1]);
		default: return usage_error("unknown option '%s'", argv[optind - 1]);
		}
	}
	if (optind < argc)
		o->scene = argv[optind++];
	if (optind < argc)
		return usage_error("more than one scene given ('%s')", argv[optind]);
	if (o->aov_z + o->aov_normal + o->aov_id && o->format == FMT_PNG)
		return usage_error("%s", "AOVs need the exr format");
	int levels = vc_schedule_levels(&o->schedule);
	if (o->tile && levels > 0 && (1 << (levels - 1)) >= o->tile) {
		char msg[64];
		snprintf(msg, sizeof msg, "%d", 1 << (levels - 1));
		return usage_error("a schedule of that many levels needs tiles larger than %s pixels", msg);
	}
	return -1;
}

static int ends_with(const char *s, const char *suffix)
{
	size_t n = strlen(s), k = strlen(suffix);
	return n >= k && strcasecmp(s + n - k, suffix) == 0;
}

/* A pixel buffer.  A large one is aligned to and advised as huge pages
 * where the kernel offers them: on a virtual machine, first-touch page
 * faults on a 4 KiB-paged 1920x1080 float image cost more than tracing
 * it with doubling. */
static void *alloc_pixels(size_t bytes)
{
	const size_t huge = (size_t)2 << 20;
	void *p = NULL;
	if (bytes < huge)
		return malloc(bytes);
	size_t rounded = (bytes + huge - 1) / huge * huge;
	if (posix_memalign(&p, huge, rounded) != 0)
		return NULL;
#ifdef MADV_HUGEPAGE
	madvise(p, rounded, MADV_HUGEPAGE);
#endif
	return p;
}

static int stdout_sink(void *ctx, const void *data, size_t len)
{
	(void)ctx;
	return fwrite(data, 1, len, stdout) == len ? 0 : -1;
}

static void print_info(const vc_info *in)
{
	printf("primitives %lld\n", (long long)in->primitives);
	printf("surfaces %lld\n", (long long)in->surfaces);
	printf("planes %lld\n", (long long)in->planes);
	printf("spheres %lld\n", (long long)in->spheres);
	printf("cylinders %lld\n", (long long)in->cylinders);
	printf("cones %lld\n", (long long)in->cones);
	printf("distinct_surfaces %lld\n", (long long)in->distinct_surfaces);
	printf("csg_nodes %lld\n", (long long)in->csg_nodes);
	printf("tree_depth %lld\n", (long long)in->depth);
	printf("objects %lld\n", (long long)in->objects);
	printf("lights %lld\n", (long long)in->lights);
	printf("materials %lld\n", (long long)in->materials);
	printf("image %d %d\n", in->width, in->height);
	printf("eye %.9g %.9g %.9g\n", in->eye[0], in->eye[1], in->eye[2]);
	printf("target %.9g %.9g %.9g\n", in->target[0], in->target[1], in->target[2]);
	printf("up %.9g %.9g %.9g\n", in->up[0], in->up[1], in->up[2]);
	printf("fov %.9g\n", in->fov);
	printf("bounds %.9g %.9g %.9g %.9g\n", in->center[0], in->center[1],
	       in->center[2], in->radius);
	printf("tolerance %.3g\n", in->tolerance);
}

static const char *alg_name[VC_ALG_COUNT] = { "exact", "incl", "neigh", "interp", "adapt" };

static void print_stats(const vc_stats *st, int w, int h, double write_s)
{
	double px = (double)st->pixels;
	fprintf(stderr, "vecino: %dx%d, %d thread%s, tile %d, %d doubling level%s\n",
	        w, h, st->threads, st->threads == 1 ? "" : "s", st->tile,
	        st->levels, st->levels == 1 ? "" : "s");
	fprintf(stderr, "  render seconds    %.4f\n", st->seconds);
	fprintf(stderr, "  write seconds     %.4f\n", write_s);
	fprintf(stderr, "  pixels            %llu\n", (unsigned long long)st->pixels);
	fprintf(stderr, "  primary rays      %llu\n", (unsigned long long)st->rays);
	fprintf(stderr, "  shadow rays       %llu\n", (unsigned long long)st->shadow_rays);
	fprintf(stderr, "  envelope tests    %llu (%.2f per pixel)\n",
	        (unsigned long long)st->envelope_tests, st->envelope_tests / px);
	fprintf(stderr, "  surface tests     %llu (%.2f per pixel)\n",
	        (unsigned long long)st->surface_tests, st->surface_tests / px);
	fprintf(stderr, "  shadow surface    %llu (%.2f per pixel)\n",
	        (unsigned long long)st->shadow_surface_tests, st->shadow_surface_tests / px);
	fprintf(stderr, "  inclusion tests   %llu (%.2f per pixel)\n",
	        (unsigned long long)st->inclusion_tests, st->inclusion_tests / px);
	fprintf(stderr, "  exact re-traces   %llu\n", (unsigned long long)st->retraces);
	if (st->levels == 0)
		return;
	fprintf(stderr, "  level stride %8s %8s %8s %8s %8s %10s %10s %8s %8s %7s\n",
	        alg_name[0], alg_name[1], alg_name[2], alg_name[3], alg_name[4],
	        "surface", "inclusion", "retrace", "bgtrace", "surf/pt");
	for (int l = 0; l <= st->levels; l++) {
		const vc_level_stats *ls = &st->level[l];
		uint64_t pts = 0;
		for (int k = 0; k < VC_ALG_COUNT; k++)
			pts += ls->points[k];
		fprintf(stderr, "  %5d %6d %8llu %8llu %8llu %8llu %8llu %10llu %10llu %8llu %8llu %7.2f\n",
		        l, 1 << (st->levels - l),
		        (unsigned long long)ls->points[0], (unsigned long long)ls->points[1],
		        (unsigned long long)ls->points[2], (unsigned long long)ls->points[3],
		        (unsigned long long)ls->points[4],
		        (unsigned long long)ls->surface_tests,
		        (unsigned long long)ls->inclusion_tests,
		        (unsigned long long)ls->retraces,
		        (unsigned long long)ls->background_traces,
		        pts ? (double)ls->surface_tests / (double)pts : 0.0);
	}
}

/* The uint64_t counters of vc_stats and of vc_level_stats (beside its
 * points[]) by name, for the JSON report: a field added to vecino.h is
 * one line here (tests/test_cli_extra.sh checks that none is missing). */
typedef struct counter {
	const char *name;
	size_t offset;
} counter;
#define COUNTER(type, field) { #field, offsetof(type, field) }

static const counter stats_counter[] = {
	COUNTER(vc_stats, pixels),
	COUNTER(vc_stats, rays),
	COUNTER(vc_stats, shadow_rays),
	COUNTER(vc_stats, envelope_tests),
	COUNTER(vc_stats, surface_tests),
	COUNTER(vc_stats, shadow_surface_tests),
	COUNTER(vc_stats, inclusion_tests),
	COUNTER(vc_stats, retraces),
};

static const counter level_counter[] = {
	COUNTER(vc_level_stats, surface_tests),
	COUNTER(vc_level_stats, inclusion_tests),
	COUNTER(vc_level_stats, envelope_tests),
	COUNTER(vc_level_stats, retraces),
	COUNTER(vc_level_stats, background_traces),
	COUNTER(vc_level_stats, occluded),
	COUNTER(vc_level_stats, adaptive_traced),
	COUNTER(vc_level_stats, empty_tiles),
	COUNTER(vc_level_stats, shadow_rays),
};

/* The keys of points[]: the VC_ALG_ constants in lower case, one each
 * (the typedef fails to compile when an algorithm is added or removed). */
static const char *const json_alg[] = {
	"exact", "inclusion", "neighbour", "interpolate", "adaptive"
};
typedef char json_alg_is_complete[
	sizeof json_alg / sizeof json_alg[0] == VC_ALG_COUNT ? 1 : -1];

static void print_counters(const void *base, const counter *c, size_t n)
{
	for (size_t i = 0; i < n; i++) {
		uint64_t v;
		memcpy(&v, (const char *)base + c[i].offset, sizeof v);
		fprintf(stderr, ",\"%s\":%llu", c[i].name, (unsigned long long)v);
	}
}

/* One JSON object on one line: every field of vc_stats under its name,
 * the image size and the write time beside them; "level" holds one
 * object per level of vc_stats.level, from the coarse lattice (0) on. */
static void print_stats_json(const vc_stats *st, int w, int h, double write_s)
{
	fprintf(stderr, "{\"width\":%d,\"height\":%d,\"threads\":%d,\"tile\":%d,"
	        "\"levels\":%d,\"seconds\":%.6f,\"write_seconds\":%.6f",
	        w, h, st->threads, st->tile, st->levels, st->seconds, write_s);
	print_counters(st, stats_counter, sizeof stats_counter / sizeof stats_counter[0]);
	fprintf(stderr, ",\"level\":[");
	for (int l = 0; l <= st->levels && l <= VC_MAX_LEVELS; l++) {
		const vc_level_stats *ls = &st->level[l];
		fprintf(stderr, "%s{\"level\":%d,\"stride\":%d,\"points\":{",
		        l ? "," : "", l, 1 << (st->levels - l));
		for (int k = 0; k < VC_ALG_COUNT; k++)
			fprintf(stderr, "%s\"%s\":%llu", k ? "," : "", json_alg[k],
			        (unsigned long long)ls->points[k]);
		fputc('}', stderr);
		print_counters(ls, level_counter, sizeof level_counter / sizeof level_counter[0]);
		fputc('}', stderr);
	}
	fprintf(stderr, "]}\n");
}

/* ---- the progress bar -------------------------------------------------- */

/* A line on standard error, redrawn in place ("\r") at most every
 * BAR_PERIOD seconds, and wiped when the render ends, so that nothing of
 * it stays on the terminal.  It uses no terminal escape sequences. */
enum { BAR_CELLS = 20 };
#define BAR_PERIOD 0.1

typedef struct progress {
	int bar;                /* draw it: stderr is a terminal, no --quiet */
	struct timespec start;  /* of the render */
	double last;            /* seconds from start to the last redraw; < 0
	                           before the first */
	int shown;              /* characters of the line now on the terminal */
} progress;

static double seconds_since(const struct timespec *t0)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)(t.tv_sec - t0->tv_sec) + 1e-9 * (double)(t.tv_nsec - t0->tv_nsec);
}

/* "m:ss", or "h:mm:ss" from an hour on. */
static void format_duration(char *buf, size_t size, double seconds)
{
	long s = seconds > 0 && seconds < 1e9 ? (long)(seconds + 0.5) : 0;
	if (s >= 3600)
		snprintf(buf, size, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
	else
		snprintf(buf, size, "%ld:%02ld", s / 60, s % 60);
}

/* Redraws the bar for done of total tiles, unless the last redraw is less
 * than BAR_PERIOD old; the last tile is always drawn. */
static void bar_draw(progress *p, long done, long total)
{
	double now = seconds_since(&p->start);
	if (done < total && p->last >= 0 && now - p->last < BAR_PERIOD)
		return;
	p->last = now;

	char cells[BAR_CELLS + 1], elapsed[24], left[24], line[160];
	int full = total > 0 ? (int)((double)BAR_CELLS * (double)done / (double)total) : 0;
	for (int i = 0; i < BAR_CELLS; i++)
		cells[i] = i < full ? '#' : '.';
	cells[BAR_CELLS] = '\0';
	format_duration(elapsed, sizeof elapsed, now);
	/* the remaining tiles at the mean time of those done so far */
	format_duration(left, sizeof left,
	                done > 0 ? now * (double)(total - done) / (double)done : 0);
	int n = snprintf(line, sizeof line, "[%s] %3d%% %ld/%ld tiles, %s elapsed, ~%s left",
	                 cells, total > 0 ? (int)(100 * done / total) : 100, done,
	                 total, elapsed, left);
	if (n < 0)
		return;
	if (n >= (int)sizeof line)
		n = (int)sizeof line - 1;
	/* blanks over what is left of a longer previous line */
	fprintf(stderr, "\r%s%*s", line, p->shown > n ? p->shown - n : 0, "");
	if (n > p->shown)
		p->shown = n;
}

/* Wipes the bar off its line, leaving the cursor at the line's start. */
static void bar_clear(progress *p)
{
	if (p->shown > 0)
		fprintf(stderr, "\r%*s\r", p->shown, "");
	p->shown = 0;
}

/* The render's progress callback (vc_render_options.progress), called
 * after each finished tile, one call at a time: the one place where the
 * CLI acts between tiles, set for every render (bar or not).  Draws the
 * bar; returning non-zero cancels the render with VC_ERR_CANCELLED, so
 * this is where a request to stop (an interrupt) is to be answered. */
static int on_progress(void *ctx, long done, long total)
{
	progress *p = ctx;
	if (p->bar)
		bar_draw(p, done, total);
	return 0;
}

/* ---- interruption ------------------------------------------------------ */

/* SIGINT or SIGTERM, once one has come; 0 before. */
static volatile sig_atomic_t interrupted;

/* Set when the render begins.  Before, vecino only reads, parses and
 * compiles, which cannot stop half way, and has nothing open for writing:
 * a signal ends it at once.  From then on a signal only sets interrupted,
 * which the render polls between tiles and the write waits for. */
static volatile sig_atomic_t deferred;

static void on_signal(int sig)
{
	static const char on_int[] = "vecino: interrupted by SIGINT; nothing written\n";
	static const char on_term[] = "vecino: interrupted by SIGTERM; nothing written\n";
	interrupted = sig;
	if (deferred)
		return;
	/* write() and _exit() are async-signal-safe; stdio is not */
	ssize_t w = sig == SIGINT ? write(STDERR_FILENO, on_int, sizeof on_int - 1)
	                          : write(STDERR_FILENO, on_term, sizeof on_term - 1);
	(void)w;
	_exit(128 + sig);
}

/* Catches SIGINT and SIGTERM, so that a render stops between tiles and
 * nothing is written; the signals stay ignored when they were ignored at
 * start (a background job of a script). */
static void catch_signals(void)
{
	static const int sigs[] = { SIGINT, SIGTERM };
	for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
		struct sigaction sa, old;
		if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
			continue;
		memset(&sa, 0, sizeof sa);
		sa.sa_handler = on_signal;
		sigemptyset(&sa.sa_mask);
		sigaction(sigs[i], &sa, NULL);
	}
}

/* Holds (hold != 0) or releases SIGINT and SIGTERM in this thread: held
 * while the picture is written, so that the write ends whole or never
 * begins and no system call of it fails with EINTR. */
static void hold_signals(int hold)
{
	sigset_t set;
	sigemptyset(&set);
	sigaddset(&set, SIGINT);
	sigaddset(&set, SIGTERM);
	pthread_sigmask(hold ? SIG_BLOCK : SIG_UNBLOCK, &set, NULL);
}

/* The message and exit status of an interrupted run. */
static int report_interrupt(const char *written)
{
	const char *name = interrupted == SIGINT ? "SIGINT" : "SIGTERM";
	if (written)
		fprintf(stderr, "vecino: interrupted by %s after '%s' was written\n",
		        name, written);
	else
		fprintf(stderr, "vecino: interrupted by %s; nothing written\n", name);
	return 128 + interrupted;
}

/* The progress callback of the render: stops it once a signal has come
 * (a non-zero return cancels), and otherwise leaves the call to
 * on_progress. */
static int check_interrupt(void *ctx, long done, long total)
{
	if (interrupted)
		return 1;
	return on_progress(ctx, done, total);
}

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

static int apply_camera(vc_scene *s, const options *o)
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

int main(int argc, char **argv)
{
	options o;
	memset(&o, 0, sizeof o);
	o.shadows = -1;
	int rc = parse_args(argc, argv, &o);
	if (rc >= 0)
		return rc;

	/* decide the output before doing any work */
	int format = o.format;
	if (!o.info) {
		if (!o.out) {
			if (isatty(STDOUT_FILENO))
				return usage_error("%s", "no output: give -o FILE (or -o - for standard output)");
			o.out = "-";
		}
		if (format == FMT_AUTO) {
			if (!strcmp(o.out, "-") || ends_with(o.out, ".png"))
				format = FMT_PNG;
			else if (ends_with(o.out, ".exr"))
				format = FMT_EXR;
			else
				return usage_error("cannot tell the format of '%s': use --format png|exr", o.out);
		}
		if (format == FMT_PNG && (o.aov_z || o.aov_normal || o.aov_id))
			return usage_error("%s", "AOVs need the exr format");
	}

	catch_signals();
	vc_scene *s = vc_scene_new();
	if (!s) {
		fprintf(stderr, "vecino: out of memory\n");
		return 1;
	}
	const char *name = "<stdin>";
	FILE *in = stdin;
	if (o.scene && strcmp(o.scene, "-") != 0) {
		name = o.scene;
		in = fopen(o.scene, "rb");
		if (!in) {
			fprintf(stderr, "vecino: cannot open '%s': %s\n", o.scene, strerror(errno));
			vc_scene_destroy(s);
			return 1;
		}
	}
	int input = o.input;
	if (input == IN_AUTO)
		input = o.scene && ends_with(o.scene, ".csg") ? IN_OPENSCAD : IN_SCN;
	vc_status st = input == IN_OPENSCAD ? vc_scene_parse_openscad_file(s, in, name)
	                                    : vc_scene_parse_file(s, in, name);
	if (in != stdin)
		fclose(in);
	if (!st && (o.width || o.height)) {
		vc_info info;
		vc_scene_info(s, &info);
		st = vc_set_image(s, o.width ? o.width : info.width,
		                  o.height ? o.height : info.height);
	}
	if (!st)
		st = apply_camera(s, &o);
	if (st) {
		rc = report_scene_error(s, st);
		vc_scene_destroy(s);
		return rc;
	}

	vc_info info;
	vc_scene_info(s, &info);
	if (o.info) {
		print_info(&info);
		vc_scene_destroy(s);
		return 0;
	}

	size_t npx = (size_t)info.width * (size_t)info.height;
	vc_framebuffer fb;
	memset(&fb, 0, sizeof fb);
	fb.width = info.width;
	fb.height = info.height;
	/* Over-committed memory would let malloc succeed and the render die
	 * later: refuse a framebuffer (with about 16 bytes a pixel for the
	 * encoder) larger than the machine's memory before allocating it. */
	size_t per_px = sizeof(float) * 4 + 16 + (o.aov_z ? sizeof(float) : 0) +
	                (o.aov_normal ? 3 * sizeof(float) : 0) +
	                (o.aov_id ? sizeof(int32_t) : 0);
	double need = (double)npx * (double)per_px;
	long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
	if (pages > 0 && page > 0 && need > (double)pages * (double)page) {
		fprintf(stderr, "vecino: a %dx%d image needs about %.1f GiB, more "
		        "than the %.1f GiB of memory here\n", info.width, info.height,
		        need / 1073741824.0,
		        (double)pages * (double)page / 1073741824.0);
		rc = 1;
		goto done;
	}
	fb.rgba = alloc_pixels(sizeof(float) * 4 * npx);
	if (o.aov_z)
		fb.depth = alloc_pixels(sizeof(float) * npx);
	if (o.aov_normal)
		fb.normal = alloc_pixels(sizeof(float) * 3 * npx);
	if (o.aov_id)
		fb.id = alloc_pixels(sizeof(int32_t) * npx);
	rc = 0;
	if (!fb.rgba || (o.aov_z && !fb.depth) || (o.aov_normal && !fb.normal) ||
	    (o.aov_id && !fb.id)) {
		fprintf(stderr, "vecino: out of memory for a %dx%d image\n",
		        info.width, info.height);
		rc = 1;
		goto done;
	}

	vc_render_options ro;
	vc_render_options_default(&ro);
	ro.threads = o.threads;
	ro.shadows = o.shadows;
	ro.tile = o.tile;
	ro.schedule = o.schedule;
	if (o.auto_schedule)
		ro.policy = vc_policy_auto;
	progress pr;
	memset(&pr, 0, sizeof pr);
	pr.bar = !o.quiet && isatty(STDERR_FILENO);
	pr.last = -1;
	clock_gettime(CLOCK_MONOTONIC, &pr.start);
	ro.progress = check_interrupt;
	deferred = 1;  /* from here a signal stops the render between tiles */
	ro.progress_ctx = &pr;
	vc_stats stats;
	st = vc_render(s, &ro, &fb, &stats);
	bar_clear(&pr);
	if (interrupted) {
		rc = report_interrupt(NULL);
		goto done;
	}
	if (st) {
		fprintf(stderr, "vecino: render failed: %s\n", vc_status_str(st));
		rc = 1;
		goto done;
	}

	struct timespec w0, w1;
	hold_signals(1);
	if (interrupted) {
		hold_signals(0);
		rc = report_interrupt(NULL);
		goto done;
	}
	clock_gettime(CLOCK_MONOTONIC, &w0);
	unsigned flags = o.png16 ? VC_PNG_16BIT : 0;
	if (!strcmp(o.out, "-")) {
		st = format == FMT_EXR ? vc_write_exr_to(stdout_sink, NULL, &fb, 0)
		                       : vc_write_png_to(stdout_sink, NULL, &fb, flags);
		if (!st && fflush(stdout) != 0)
			st = VC_ERR_IO;
	} else {
		st = format == FMT_EXR ? vc_write_exr(o.out, &fb, 0)
		                       : vc_write_png(o.out, &fb, flags);
	}
	clock_gettime(CLOCK_MONOTONIC, &w1);
	hold_signals(0);  /* a signal held during the write arrives here */
	if (st) {
		fprintf(stderr, "vecino: cannot write '%s': %s\n",
		        strcmp(o.out, "-") ? o.out : "<stdout>", vc_status_str(st));
		rc = 1;
		goto done;
	}
	if (interrupted) {
		rc = report_interrupt(strcmp(o.out, "-") ? o.out : "<stdout>");
		goto done;
	}
	double write_s = (w1.tv_sec - w0.tv_sec) + 1e-9 * (w1.tv_nsec - w0.tv_nsec);
	if (o.stats == STATS_TEXT)
		print_stats(&stats, info.width, info.height, write_s);
	else if (o.stats == STATS_JSON)
		print_stats_json(&stats, info.width, info.height, write_s);
done:
	free(fb.rgba);
	free(fb.depth);
	free(fb.normal);
	free(fb.id);
	vc_scene_destroy(s);
	return rc;
}
