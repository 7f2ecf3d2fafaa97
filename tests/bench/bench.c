/*
 * bench.c - speed against error.  Renders scenes with schedule codes in
 * one process, times each render (the median of several, image writing
 * excluded), counts the work, and measures the error against the exact
 * renderer's image: the share of pixels whose surface ID differs, the
 * mean and largest colour error and the PSNR, on sRGB-encoded colour in
 * [0, 1] (what a viewer sees).
 *
 * usage: bench [-r runs] [-t threads] [-s WxH[,WxH...]] [-c codes]
 *              [-o results.csv] scene.scn...
 * codes: comma-separated, e.g. 000,600,222,auto (000 is always run first:
 * it is the reference).
 */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vecino.h"

#define MAX_CODES 64
#define MAX_SIZES 8
#define AUTO_LEVELS 5

typedef struct frame {
	vc_framebuffer fb;
} frame;

typedef struct result {
	double seconds;        /* median render time */
	vc_stats st;
	double wrong_pct, mean_err, max_err, psnr;
	int grade;
} result;

static int frame_alloc(frame *f, int w, int h)
{
	size_t n = (size_t)w * (size_t)h;
	memset(f, 0, sizeof *f);
	f->fb.width = w;
	f->fb.height = h;
	f->fb.rgba = malloc(sizeof(float) * 4 * n);
	f->fb.id = malloc(sizeof(int32_t) * n);
	return f->fb.rgba && f->fb.id;
}

static void frame_free(frame *f)
{
	free(f->fb.rgba);
	free(f->fb.id);
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

static int set_options(const char *code, vc_render_options *o, int threads)
{
	vc_render_options_default(o);
	o->threads = threads;
	if (!strcmp(code, "auto")) {
		o->schedule.inclusion = AUTO_LEVELS;
		o->policy = vc_policy_auto;
		return 1;
	}
	return vc_schedule_parse(code, &o->schedule) == VC_OK;
}

/* Median of runs renders; the last one's image and counters stay in f. */
static int timed_render(const vc_scene *s, const vc_render_options *o,
                        frame *f, int runs, result *r)
{
	double t[64];
	if (runs > 64)
		runs = 64;
	for (int i = 0; i < runs; i++) {
		if (vc_render(s, o, &f->fb, &r->st) != VC_OK)
			return 0;
		t[i] = r->st.seconds;
	}
	qsort(t, (size_t)runs, sizeof t[0], cmp_double);
	r->seconds = runs % 2 ? t[runs / 2] : 0.5 * (t[runs / 2 - 1] + t[runs / 2]);
	return 1;
}

static double srgb(float v)
{
	double x = v < 0 ? 0 : v > 1 ? 1 : v;
	return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1 / 2.4) - 0.055;
}

/* Grades in the spirit of the paper's 1-3 (judged there by eye): 1 when
 * at most 0.01% of pixels show a wrong surface and PSNR >= 40 dB; 2 when
 * at most 0.5% do and PSNR >= 30 dB; 3 otherwise. */
static int grade(double wrong_pct, double psnr)
{
	if (wrong_pct <= 0.01 && psnr >= 40)
		return 1;
	if (wrong_pct <= 0.5 && psnr >= 30)
		return 2;
	return 3;
}

static void compare(const frame *ref, const frame *f, result *r)
{
	size_t n = (size_t)ref->fb.width * (size_t)ref->fb.height, wrong = 0;
	double sum = 0, sq = 0, mx = 0;
	for (size_t i = 0; i < n; i++) {
		wrong += ref->fb.id[i] != f->fb.id[i];
		for (int k = 0; k < 3; k++) {
			double e = fabs(srgb(ref->fb.rgba[4 * i + k]) - srgb(f->fb.rgba[4 * i + k]));
			sum += e;
			sq += e * e;
			if (e > mx)
				mx = e;
		}
	}
	r->wrong_pct = 100.0 * (double)wrong / (double)n;
	r->mean_err = sum / (3.0 * (double)n);
	r->max_err = mx;
	double mse = sq / (3.0 * (double)n);
	r->psnr = mse > 0 ? 10 * log10(1 / mse) : INFINITY;
	r->grade = grade(r->wrong_pct, r->psnr);
}

static uint64_t background_traces(const vc_stats *st)
{
	uint64_t n = 0;
	for (int l = 0; l <= st->levels; l++)
		n += st->level[l].background_traces;
	return n;
}

/* A picture of the error: the image, with wrong-surface pixels in
 * magenta. */
static void write_diff(const char *dir, const char *scene, const char *code,
                       const frame *ref, const frame *f)
{
	size_t n = (size_t)ref->fb.width * (size_t)ref->fb.height;
	vc_framebuffer d = f->fb;
	d.rgba = malloc(sizeof(float) * 4 * n);
	d.id = NULL;
	if (!d.rgba)
		return;
	for (size_t i = 0; i < n; i++) {
		bool wrong = ref->fb.id[i] != f->fb.id[i];
		for (int k = 0; k < 4; k++)
			d.rgba[4 * i + k] = wrong ? (k == 1 ? 0.0f : 1.0f) : f->fb.rgba[4 * i + k];
	}
	char path[1024];
	snprintf(path, sizeof path, "%s/%s-%s-%dx%d.png", dir, scene, code,
	         ref->fb.width, ref->fb.height);
	vc_write_png(path, &d, 0);
	free(d.rgba);
}

static const char *base_name(const char *path)
{
	const char *b = strrchr(path, '/');
	return b ? b + 1 : path;
}

int main(int argc, char **argv)
{
	int runs = 3, threads = 0;
	const char *sizes_arg = "321x321", *codes_arg = "000,600,060,003,222,123,004,114,105,051,015,006,auto";
	const char *csv_path = NULL, *diff_dir = NULL;
	int i = 1;
	for (; i < argc && argv[i][0] == '-'; i += 2) {
		if (i + 1 >= argc) {
			fprintf(stderr, "bench: %s needs a value\n", argv[i]);
			return 2;
		}
		if (!strcmp(argv[i], "-r")) runs = atoi(argv[i + 1]);
		else if (!strcmp(argv[i], "-t")) threads = atoi(argv[i + 1]);
		else if (!strcmp(argv[i], "-s")) sizes_arg = argv[i + 1];
		else if (!strcmp(argv[i], "-c")) codes_arg = argv[i + 1];
		else if (!strcmp(argv[i], "-o")) csv_path = argv[i + 1];
		else if (!strcmp(argv[i], "-d")) diff_dir = argv[i + 1];
		else {
			fprintf(stderr, "bench: unknown option %s\n", argv[i]);
			return 2;
		}
	}
	if (i >= argc || runs < 1) {
		fprintf(stderr, "usage: bench [-r runs] [-t threads] [-s WxH,...] [-c codes] [-o csv] scene...\n");
		return 2;
	}
	char codes_buf[1024];
	char *codes[MAX_CODES];
	int ncodes = 0;
	snprintf(codes_buf, sizeof codes_buf, "%s", codes_arg);
	for (char *t = strtok(codes_buf, ","); t && ncodes < MAX_CODES; t = strtok(NULL, ","))
		if (strcmp(t, "000"))
			codes[ncodes++] = t;
	int sizes[MAX_SIZES][2], nsizes = 0;
	char sizes_buf[256];
	snprintf(sizes_buf, sizeof sizes_buf, "%s", sizes_arg);
	for (char *t = strtok(sizes_buf, ","); t && nsizes < MAX_SIZES; t = strtok(NULL, ","))
		if (sscanf(t, "%dx%d", &sizes[nsizes][0], &sizes[nsizes][1]) == 2)
			nsizes++;

	FILE *csv = csv_path ? fopen(csv_path, "w") : NULL;
	if (csv_path && !csv) {
		perror(csv_path);
		return 1;
	}
	const char *header = "scene,width,height,threads,code,seconds,time_pct,"
	                     "surface_per_px,inclusion_per_px,envelope_per_px,"
	                     "retraces,background_traces,wrong_pct,mean_err,max_err,psnr,grade\n";
	if (csv)
		fputs(header, csv);
	printf("%-14s %-9s %-5s %9s %7s %8s %8s %9s %8s %8s %7s %s\n", "scene", "size",
	       "code", "seconds", "time%", "surf/px", "incl/px", "retraces", "wrong%",
	       "maxerr", "psnr", "q");
	for (; i < argc; i++) {
		vc_scene *s = vc_scene_new();
		FILE *in = fopen(argv[i], "rb");
		if (!s || !in || vc_scene_parse_file(s, in, argv[i]) != VC_OK) {
			const vc_error *e = vc_scene_error(s);
			fprintf(stderr, "bench: %s: %s\n", argv[i], e ? e->message : "cannot open");
			return 1;
		}
		fclose(in);
		for (int z = 0; z < nsizes; z++) {
			int w = sizes[z][0], h = sizes[z][1];
			vc_set_image(s, w, h);
			frame ref, f;
			if (!frame_alloc(&ref, w, h) || !frame_alloc(&f, w, h)) {
				fprintf(stderr, "bench: out of memory\n");
				return 1;
			}
			for (int c = -1; c < ncodes; c++) {
				const char *code = c < 0 ? "000" : codes[c];
				vc_render_options o;
				if (!set_options(code, &o, threads)) {
					fprintf(stderr, "bench: bad code %s\n", code);
					return 2;
				}
				result r, *rr = &r;
				static result ref_r;
				if (c < 0)
					rr = &ref_r;
				if (!timed_render(s, &o, c < 0 ? &ref : &f, runs, rr)) {
					fprintf(stderr, "bench: %s %s: render failed\n", argv[i], code);
					return 1;
				}
				compare(&ref, c < 0 ? &ref : &f, rr);
				if (diff_dir && c >= 0)
					write_diff(diff_dir, base_name(argv[i]), code, &ref, &f);
				double px = (double)w * h;
				double pct = 100 * rr->seconds / ref_r.seconds;
				printf("%-14s %4dx%-4d %-5s %9.4f %6.1f%% %8.3f %8.3f %9llu %8.4f %8.4f %7.2f %d\n",
				       base_name(argv[i]), w, h, code, rr->seconds, pct,
				       rr->st.surface_tests / px, rr->st.inclusion_tests / px,
				       (unsigned long long)rr->st.retraces, rr->wrong_pct,
				       rr->max_err, rr->psnr, rr->grade);
				if (csv)
					fprintf(csv, "%s,%d,%d,%d,%s,%.6f,%.2f,%.4f,%.4f,%.4f,%llu,%llu,%.5f,%.6f,%.6f,%.3f,%d\n",
					        base_name(argv[i]), w, h, rr->st.threads, code,
					        rr->seconds, pct, rr->st.surface_tests / px,
					        rr->st.inclusion_tests / px, rr->st.envelope_tests / px,
					        (unsigned long long)rr->st.retraces,
					        (unsigned long long)background_traces(&rr->st),
					        rr->wrong_pct, rr->mean_err, rr->max_err,
					        rr->psnr, rr->grade);
			}
			frame_free(&ref);
			frame_free(&f);
		}
		vc_scene_destroy(s);
	}
	if (csv)
		fclose(csv);
	return 0;
}
