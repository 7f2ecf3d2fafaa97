/*
 * bench.c - speed against error (the paper's Table 2, made repeatable).
 *
 * For every scene, image size and thread count it renders the exact
 * image (schedule 000) and then every schedule code, all in one process:
 * the time is the median of several renders (image writing excluded; the
 * PNG encoding is timed apart), the work is counted (ray-surface
 * intersections and inclusion tests per pixel, exact re-traces), and the
 * error is measured against the 000 image: the share of pixels whose
 * surface ID differs, the mean and largest colour error and the PSNR,
 * on sRGB-encoded colour in [0, 1] (what a viewer sees).  A growth study
 * renders generated families of 10 to 10,000 primitives.
 *
 * usage: bench [-r runs] [-t threads,...] [-s WxH,...] [-c codes]
 *              [-g growth-size] [-n max-growth] [-d outdir] scene.scn...
 * Writes outdir/results.csv, outdir/results.md, outdir/speed_error.dat.
 *        bench -T tile,... [-r runs] [-s WxH] [-c codes] scene.scn...
 * measures the tile sizes instead and prints a markdown table.
 */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <omp.h>

#include "vecino.h"

#define MAX_CODES 32
#define MAX_SIZES 4
#define MAX_THREADS 4
#define MAX_ROWS 4096

typedef struct row {
	char scene[64];
	int w, h, threads;
	char code[16];
	double seconds, write_seconds, pct;
	double surf_px, shadow_px, incl_px, env_px;
	uint64_t retraces, background_traces, occluded;
	double wrong_pct, mean_err, max_err, psnr;
	int grade;
} row;

static row rows[MAX_ROWS];
static int nrows;

typedef struct frame {
	vc_framebuffer fb;
} frame;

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

static double now(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

static double median(double *t, int n)
{
	qsort(t, (size_t)n, sizeof t[0], cmp_double);
	return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

static int tile_side;  /* 0: the default */

/* A code is a schedule ("000", "222", "auto", "adaptive") followed by
 * the paper's future work as letters: 'q' second-degree interpolation,
 * 's' one correction sweep. */
static int set_options(const char *spec, vc_render_options *o, int threads)
{
	vc_render_options_default(o);
	o->threads = threads;
	o->tile = tile_side;
	char code[16];
	snprintf(code, sizeof code, "%s", spec);
	for (size_t n = strlen(code); n > 0 && (code[n - 1] == 'q' || code[n - 1] == 's');
	     n--) {
		if (code[n - 1] == 'q')
			o->quadratic = 1;
		else
			o->sweeps = 1;
		code[n - 1] = 0;
	}
	if (!strcmp(code, "adaptive")) {
		vc_schedule a = { VC_AUTO_LEVELS, 0, 0, 0, 0 };
		o->schedule = a;
		o->policy = vc_policy_auto;
		return 1;
	}
	return vc_schedule_parse(code, &o->schedule) == VC_OK;
}

static int count_sink(void *ctx, const void *data, size_t len)
{
	(void)data;
	*(size_t *)ctx += len;
	return 0;
}

static double srgb(float v)
{
	double x = v < 0 ? 0 : v > 1 ? 1 : v;
	return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1 / 2.4) - 0.055;
}

/* The paper judged quality 1-3 by eye; here: 1 when at most 0.01% of the
 * pixels show a wrong surface and PSNR >= 40 dB, 2 when at most 0.5% do
 * and PSNR >= 30 dB, 3 otherwise. */
static int grade(double wrong_pct, double psnr)
{
	if (wrong_pct <= 0.01 && psnr >= 40)
		return 1;
	if (wrong_pct <= 0.5 && psnr >= 30)
		return 2;
	return 3;
}

static void compare(const frame *ref, const frame *f, row *r)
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

/* Renders code runs times into f and fills r (but the error). */
static int measure(const vc_scene *s, const char *name, const char *code,
                   int threads, int runs, frame *f, row *r)
{
	vc_render_options o;
	if (!set_options(code, &o, threads))
		return 0;
	double t[64];
	vc_stats st;
	if (runs > 64)
		runs = 64;
	/* one render untimed: the first touches fresh pages */
	if (vc_render(s, &o, &f->fb, &st) != VC_OK)
		return 0;
	for (int i = 0; i < runs; i++) {
		if (vc_render(s, &o, &f->fb, &st) != VC_OK)
			return 0;
		t[i] = st.seconds;
	}
	memset(r, 0, sizeof *r);
	snprintf(r->scene, sizeof r->scene, "%s", name);
	snprintf(r->code, sizeof r->code, "%s", code);
	r->w = f->fb.width;
	r->h = f->fb.height;
	r->threads = st.threads;
	r->seconds = median(t, runs);
	double px = (double)r->w * r->h;
	r->surf_px = st.surface_tests / px;
	r->shadow_px = st.shadow_surface_tests / px;
	r->incl_px = st.inclusion_tests / px;
	r->env_px = st.envelope_tests / px;
	r->retraces = st.retraces;
	for (int l = 0; l <= st.levels; l++) {
		r->background_traces += st.level[l].background_traces;
		r->occluded += st.level[l].occluded;
	}
	/* PNG encoding, timed apart */
	size_t bytes = 0;
	double w0 = now();
	vc_write_png_to(count_sink, &bytes, &f->fb, 0);
	r->write_seconds = now() - w0;
	return 1;
}

static row *add_row(const row *r)
{
	if (nrows >= MAX_ROWS)
		return NULL;
	rows[nrows] = *r;
	return &rows[nrows++];
}

static const char *base_name(const char *path)
{
	const char *b = strrchr(path, '/');
	b = b ? b + 1 : path;
	static char buf[64];
	snprintf(buf, sizeof buf, "%s", b);
	char *dot = strrchr(buf, '.');
	if (dot)
		*dot = 0;
	return buf;
}

/* ---- the floor ------------------------------------------------------------ */

/* What any ray tracer pays per pixel at the least, in the same run, size,
 * threads, tiles and buffers as the renders: the pixel's ray (the camera
 * mapping of vecino(5)), one ray-sphere intersection (a sphere around the
 * scene's bounds), the normal, ambient + Lambert from the scene's first
 * light, and the stores of the colour, depth and surface ID a render
 * makes.  Returns the median seconds of runs, after one warm-up. */
static double floor_seconds(const vc_scene *s, frame *f, int threads, int runs)
{
	vc_info in;
	if (vc_scene_info(s, &in) != VC_OK)
		return -1;
	int W = f->fb.width, H = f->fb.height, tile = 64;
	double w[3], u[3], v[3];
	for (int k = 0; k < 3; k++)
		w[k] = in.target[k] - in.eye[k];
	double lw = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
	for (int k = 0; k < 3; k++)
		w[k] /= lw;
	u[0] = w[1] * in.up[2] - w[2] * in.up[1];
	u[1] = w[2] * in.up[0] - w[0] * in.up[2];
	u[2] = w[0] * in.up[1] - w[1] * in.up[0];
	double lu = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
	for (int k = 0; k < 3; k++)
		u[k] /= lu;
	v[0] = u[1] * w[2] - u[2] * w[1];
	v[1] = u[2] * w[0] - u[0] * w[2];
	v[2] = u[0] * w[1] - u[1] * w[0];
	double hy = tan(in.fov * 3.14159265358979323846 / 360), hx = hy * W / H;
	const double *c = in.center;
	double r = in.radius / 2, light[3] = { in.eye[0], in.eye[1], in.eye[2] };
	int ntx = (W + tile - 1) / tile, nty = (H + tile - 1) / tile;
	double t[64];
	if (runs > 63)
		runs = 63;
	for (int run = 0; run <= runs; run++) {
		double t0 = omp_get_wtime();
#pragma omp parallel for schedule(dynamic) num_threads(threads > 0 ? threads : omp_get_max_threads())
		for (int tt = 0; tt < ntx * nty; tt++) {
			int x0 = tt % ntx * tile, y0 = tt / ntx * tile;
			for (int y = y0; y < y0 + tile && y < H; y++)
				for (int x = x0; x < x0 + tile && x < W; x++) {
					double sx = (2 * (x + 0.5) / W - 1) * hx;
					double sy = (1 - 2 * (y + 0.5) / H) * hy;
					double d[3], oc[3];
					for (int k = 0; k < 3; k++)
						d[k] = w[k] + sx * u[k] + sy * v[k];
					double ld = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
					for (int k = 0; k < 3; k++) {
						d[k] /= ld;
						oc[k] = in.eye[k] - c[k];
					}
					double b = oc[0] * d[0] + oc[1] * d[1] + oc[2] * d[2];
					double cc = oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2] - r * r;
					double disc = b * b - cc;
					size_t i = (size_t)y * W + x;
					float *px = &f->fb.rgba[4 * i];
					if (disc < 0) {
						px[0] = px[1] = px[2] = 0;
						px[3] = 1;
						f->fb.id[i] = -1;
						continue;
					}
					double th = -b - sqrt(disc), p[3], n[3], L[3];
					for (int k = 0; k < 3; k++) {
						p[k] = in.eye[k] + th * d[k];
						n[k] = (p[k] - c[k]) / r;
						L[k] = light[k] - p[k];
					}
					double ll = sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
					double ndl = (n[0] * L[0] + n[1] * L[1] + n[2] * L[2]) / ll;
					float g = (float)(0.2 + 0.8 * (ndl > 0 ? ndl : 0));
					px[0] = 0.8f * g;
					px[1] = 0.8f * g;
					px[2] = 0.8f * g;
					px[3] = 1;
					f->fb.id[i] = 0;
				}
		}
		if (run > 0)
			t[run - 1] = omp_get_wtime() - t0;
	}
	return median(t, runs);
}

/* One scene at one size and thread count: 000, then every code. */
static int bench_scene(vc_scene *s, const char *name, int w, int h, int threads,
                       char **codes, int ncodes, int runs)
{
	frame ref, f;
	if (vc_set_image(s, w, h) != VC_OK || !frame_alloc(&ref, w, h) ||
	    !frame_alloc(&f, w, h)) {
		fprintf(stderr, "bench: %s: cannot set up %dx%d\n", name, w, h);
		return 0;
	}
	row r;
	if (!measure(s, name, "000", threads, runs, &ref, &r))
		return 0;
	compare(&ref, &ref, &r);
	r.pct = 100;
	double t000 = r.seconds;
	add_row(&r);
	fprintf(stderr, "  %-10s %4dx%-4d t%d 000  %8.4fs\n", name, w, h, threads, r.seconds);
	row fl;
	memset(&fl, 0, sizeof fl);
	snprintf(fl.scene, sizeof fl.scene, "%s", name);
	snprintf(fl.code, sizeof fl.code, "floor");
	fl.w = w;
	fl.h = h;
	fl.threads = r.threads;
	fl.seconds = floor_seconds(s, &f, threads, runs);
	fl.pct = 100 * fl.seconds / t000;
	fl.wrong_pct = -1;
	add_row(&fl);
	fprintf(stderr, "  %-10s %4dx%-4d t%d floor %7.4fs\n", name, w, h, threads, fl.seconds);
	for (int c = 0; c < ncodes; c++) {
		if (!measure(s, name, codes[c], threads, runs, &f, &r)) {
			fprintf(stderr, "bench: %s %s: render failed\n", name, codes[c]);
			return 0;
		}
		compare(&ref, &f, &r);
		r.pct = 100 * r.seconds / t000;
		add_row(&r);
	}
	frame_free(&ref);
	frame_free(&f);
	return 1;
}

/* ---- the growth families -------------------------------------------------- */

/* A plate with a grid of about n holes (the nearest square), or a cloud
 * of n spheres. */
static vc_scene *family(int kind, int n)
{
	vc_scene *s = vc_scene_new();
	int side = (int)lround(sqrt((double)n));
	double pitch = 1.0, r = 0.3;
	vc_solid *kids = malloc(sizeof(vc_solid) * ((size_t)side * side + (size_t)n + 1));
	if (!s || !kids)
		return NULL;
	int k = 0;
	if (kind == 0) {
		double lo[3] = { -0.5, -0.5, 0 }, hi[3] = { side - 0.5, side - 0.5, 0.3 };
		vc_box(s, lo, hi, &kids[k++]);
		for (int y = 0; y < side; y++)
			for (int x = 0; x < side; x++) {
				double a[3] = { x * pitch, y * pitch, -1 }, b[3] = { x * pitch, y * pitch, 1 };
				vc_cylinder(s, a, b, r, &kids[k++]);
			}
		vc_solid plate;
		vc_csg_n(s, VC_DIFFERENCE, kids, (size_t)k, &plate);
		vc_object(s, plate, VC_NO_MATERIAL);
	} else {
		/* a deterministic cloud in a cube whose volume grows with n */
		uint64_t st = 88172645463325252ull;
		double extent = cbrt((double)n) * 1.5;
		for (int i = 0; i < n; i++) {
			double c[3];
			for (int j = 0; j < 3; j++) {
				st ^= st << 13; st ^= st >> 7; st ^= st << 17;
				c[j] = extent * (double)(st >> 11) * 0x1.0p-53;
			}
			vc_sphere(s, c, 0.5, &kids[k++]);
		}
		vc_solid cloud;
		vc_csg_n(s, VC_UNION, kids, (size_t)k, &cloud);
		vc_object(s, cloud, VC_NO_MATERIAL);
	}
	free(kids);
	if (vc_scene_compile(s) != VC_OK) {
		vc_scene_destroy(s);
		return NULL;
	}
	return s;
}

/* ---- reports ------------------------------------------------------------ */

static const row *find_row(const char *scene, int w, int h, int threads,
                           const char *code)
{
	for (int i = 0; i < nrows; i++)
		if (!strcmp(rows[i].scene, scene) && rows[i].w == w && rows[i].h == h &&
		    rows[i].threads == threads && !strcmp(rows[i].code, code))
			return &rows[i];
	return NULL;
}

/* The fastest schedule with at most 0.01% wrong-surface pixels. */
static const row *best_row(const char *scene, int w, int h, int threads)
{
	const row *best = NULL;
	for (int i = 0; i < nrows; i++) {
		const row *r = &rows[i];
		if (strcmp(r->scene, scene) || r->w != w || r->h != h ||
		    r->threads != threads || r->wrong_pct > 0.01 || r->wrong_pct < 0)
			continue;
		if (!best || r->seconds < best->seconds)
			best = r;
	}
	return best;
}

static void write_csv(const char *path)
{
	FILE *f = fopen(path, "w");
	if (!f) {
		perror(path);
		return;
	}
	fprintf(f, "scene,width,height,threads,code,seconds,write_seconds,time_pct,"
	           "surface_per_px,shadow_surface_per_px,inclusion_per_px,envelope_per_px,"
	           "retraces,background_traces,occluded,wrong_pct,mean_err,max_err,psnr,grade\n");
	for (int i = 0; i < nrows; i++) {
		const row *r = &rows[i];
		fprintf(f, "%s,%d,%d,%d,%s,%.6f,%.6f,%.2f,%.4f,%.4f,%.4f,%.4f,%llu,%llu,%llu,"
		           "%.5f,%.6f,%.6f,%.3f,%d\n",
		        r->scene, r->w, r->h, r->threads, r->code, r->seconds,
		        r->write_seconds, r->pct, r->surf_px, r->shadow_px, r->incl_px,
		        r->env_px, (unsigned long long)r->retraces,
		        (unsigned long long)r->background_traces,
		        (unsigned long long)r->occluded, r->wrong_pct, r->mean_err,
		        r->max_err, r->psnr, r->grade);
	}
	fclose(f);
}

typedef struct plan {
	char **scenes;
	int nscenes;
	char **codes;
	int ncodes;
	int sizes[MAX_SIZES][2], nsizes;
	int threads[MAX_THREADS], nthreads;
	int runs;
	int growth_w, growth_h, growth_max;
} plan;

static int top_threads(const plan *p)
{
	int t = 1;
	for (int i = 0; i < p->nthreads; i++)
		if (p->threads[i] > t)
			t = p->threads[i];
	return t;
}

static void table2(FILE *f, const plan *p, int w, int h, int threads)
{
	fprintf(f, "\n### %dx%d, %d thread%s: seconds, %% of 000, grade\n\n| code |",
	        w, h, threads, threads == 1 ? "" : "s");
	for (int i = 0; i < p->nscenes; i++)
		fprintf(f, " %s |", base_name(p->scenes[i]));
	fprintf(f, "\n|---|");
	for (int i = 0; i < p->nscenes; i++)
		fprintf(f, "---|");
	fprintf(f, "\n");
	for (int c = -1; c < p->ncodes; c++) {
		const char *code = c < 0 ? "000" : p->codes[c];
		fprintf(f, "| %s |", code);
		for (int i = 0; i < p->nscenes; i++) {
			const row *r = find_row(base_name(p->scenes[i]), w, h, threads, code);
			if (r)
				fprintf(f, " %.3f %.1f%% q%d |", r->seconds, r->pct, r->grade);
			else
				fprintf(f, " - |");
		}
		fprintf(f, "\n");
	}
}

static void details(FILE *f, const plan *p, int w, int h, int threads)
{
	fprintf(f, "\n### %dx%d, %d thread%s: work and error per schedule\n\n"
	           "| scene | code | seconds | %% of 000 | write s | surf/px | shadow surf/px | incl/px | "
	           "re-traces | bg traces | occluded | wrong %% | mean err | max err | PSNR dB | q |\n"
	           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
	        w, h, threads, threads == 1 ? "" : "s");
	for (int i = 0; i < nrows; i++) {
		const row *r = &rows[i];
		if (r->w != w || r->h != h || r->threads != threads)
			continue;
		bool scene_of_plan = false;
		for (int k = 0; k < p->nscenes; k++)
			scene_of_plan |= !strcmp(r->scene, base_name(p->scenes[k]));
		if (!scene_of_plan)
			continue;
		fprintf(f, "| %s | %s | %.4f | %.1f | %.4f | %.3f | %.3f | %.3f | %llu | %llu | %llu | "
		           "%.4f | %.5f | %.3f | %.2f | %d |\n",
		        r->scene, r->code, r->seconds, r->pct, r->write_seconds, r->surf_px,
		        r->shadow_px, r->incl_px, (unsigned long long)r->retraces,
		        (unsigned long long)r->background_traces,
		        (unsigned long long)r->occluded, r->wrong_pct, r->mean_err,
		        r->max_err, r->psnr, r->grade);
	}
}

static void scaling(FILE *f, const plan *p)
{
	if (p->nthreads < 2)
		return;
	int t1 = p->threads[0], tn = top_threads(p);
	fprintf(f, "\n## Thread scaling\n\nSpeed-up = T(%d) / T(%d); parallel efficiency = "
	           "speed-up x %d / %d.  For 000 and for the best schedule at %d threads.\n\n"
	           "| scene | size | code | T(%d) s | T(%d) s | speed-up | efficiency |\n"
	           "|---|---|---|---|---|---|---|\n", t1, tn, t1, tn, tn, t1, tn);
	for (int z = 0; z < p->nsizes; z++)
		for (int i = 0; i < p->nscenes; i++) {
			const char *sc = base_name(p->scenes[i]);
			int w = p->sizes[z][0], h = p->sizes[z][1];
			const row *b = best_row(sc, w, h, tn);
			const char *codes[2] = { "000", b ? b->code : "auto" };
			int ncodes = strcmp(codes[1], "000") ? 2 : 1;
			for (int c = 0; c < ncodes; c++) {
				const row *a = find_row(sc, w, h, t1, codes[c]);
				const row *n = find_row(sc, w, h, tn, codes[c]);
				if (!a || !n)
					continue;
				double su = a->seconds / n->seconds;
				fprintf(f, "| %s | %dx%d | %s | %.4f | %.4f | %.2f | %.0f%% |\n", sc, w, h,
				        codes[c], a->seconds, n->seconds, su, 100 * su * t1 / tn);
			}
		}
}

static void targets(FILE *f, const plan *p)
{
	int tn = top_threads(p);
	fprintf(f, "\n## Targets at 1920x1080\n\nA schedule with <= 0.01%% wrong-surface pixels "
	           "running in <= 10%% of the 000 time with <= 2 ray-surface intersections per "
	           "pixel (primary rays).\n\n| scene | best schedule | wrong %% | %% of 000 | "
	           "surf/px | time target | work target |\n|---|---|---|---|---|---|---|\n");
	for (int i = 0; i < p->nscenes; i++) {
		const char *sc = base_name(p->scenes[i]);
		const row *b = best_row(sc, 1920, 1080, tn);
		if (!find_row(sc, 1920, 1080, tn, "000"))
			continue;
		/* the best is 000 itself when nothing else is accurate enough */
		if (!b) {
			fprintf(f, "| %s | none | - | - | - | missed | missed |\n", sc);
			continue;
		}
		char tt[64], wt[64];
		if (b->pct <= 10)
			snprintf(tt, sizeof tt, "met");
		else
			snprintf(tt, sizeof tt, "missed by %.1f points", b->pct - 10);
		if (b->surf_px <= 2)
			snprintf(wt, sizeof wt, "met");
		else
			snprintf(wt, sizeof wt, "missed by %.2f", b->surf_px - 2);
		fprintf(f, "| %s | %s | %.4f | %.1f | %.3f | %s | %s |\n", sc, b->code,
		        b->wrong_pct, b->pct, b->surf_px, tt, wt);
	}
}

static void growth_table(FILE *f, const plan *p, int tn)
{
	if (p->growth_max <= 0)
		return;
	fprintf(f, "\n## Growth with scene size (%dx%d, %d threads)\n\n"
	           "Best = the fastest schedule with <= 0.01%% wrong-surface pixels.\n\n"
	           "| family | N | 000 s | 000 surf/px | best | best s | best surf/px | best %% of 000 |\n"
	           "|---|---|---|---|---|---|---|---|\n", p->growth_w, p->growth_h, tn);
	for (int kind = 0; kind < 2; kind++)
		for (int n = 10; n <= p->growth_max; n *= 10) {
			char name[64];
			snprintf(name, sizeof name, "%s-%d", kind ? "spheres" : "plate", n);
			const row *e = find_row(name, p->growth_w, p->growth_h, tn, "000");
			const row *b = best_row(name, p->growth_w, p->growth_h, tn);
			if (!e)
				continue;
			fprintf(f, "| %s | %d | %.4f | %.3f | %s | %.4f | %.3f | %.1f |\n",
			        kind ? "cloud of spheres" : "plate with holes", n, e->seconds,
			        e->surf_px, b ? b->code : "-", b ? b->seconds : 0,
			        b ? b->surf_px : 0, b ? b->pct : 0);
		}
}

/* The exact default against the floor (one ray-sphere, Lambert and the
 * store per pixel) and against 000, at every size and the top thread
 * count; wrong = pixels whose surface ID differs from 000's. */
static void floor_table(FILE *f, const plan *p, int tn)
{
	fprintf(f, "\n## The exact default against the floor\n\n"
	           "| scene | size | floor s | 000 s | auto s | auto / floor | "
	           "000 / auto | auto wrong %% |\n|---|---|---|---|---|---|---|---|\n");
	for (int z = 0; z < p->nsizes; z++)
		for (int k = 0; k < p->nscenes; k++) {
			const char *sc = base_name(p->scenes[k]);
			int w = p->sizes[z][0], h = p->sizes[z][1];
			const row *fl = find_row(sc, w, h, tn, "floor");
			const row *ex = find_row(sc, w, h, tn, "000");
			const row *au = find_row(sc, w, h, tn, "auto");
			if (!fl || !ex || !au)
				continue;
			fprintf(f, "| %s | %dx%d | %.4f | %.4f | %.4f | %.2f | %.2f | %.4f |\n",
			        sc, w, h, fl->seconds, ex->seconds, au->seconds,
			        au->seconds / fl->seconds, ex->seconds / au->seconds,
			        au->wrong_pct);
		}
}

static void write_md(const char *path, const plan *p)
{
	FILE *f = fopen(path, "w");
	if (!f) {
		perror(path);
		return;
	}
	int tn = top_threads(p);
	fprintf(f, "# Speed against error\n\nGenerated by `tests/bench/bench` (`make bench`). "
	           "Times are medians of %d renders in one process, image writing excluded "
	           "(PNG encoding is the `write s` column). Error is against the 000 image: "
	           "wrong %% = pixels whose surface ID differs; colour errors on sRGB values "
	           "in [0, 1]. Grades: q1 <= 0.01%% wrong and PSNR >= 40 dB; q2 <= 0.5%% "
	           "and >= 30 dB; q3 otherwise.\n\n## Table 2\n", p->runs);
	for (int z = 0; z < p->nsizes; z++)
		table2(f, p, p->sizes[z][0], p->sizes[z][1], tn);
	floor_table(f, p, tn);
	targets(f, p);
	scaling(f, p);
	growth_table(f, p, tn);
	fprintf(f, "\n## Details\n");
	for (int z = 0; z < p->nsizes; z++)
		details(f, p, p->sizes[z][0], p->sizes[z][1], tn);
	fclose(f);
}

/* Time (%% of 000) against wrong-surface pixels (%%) at the largest size,
 * one data block per scene, and the gnuplot script that draws it. */
static void write_plot(const char *dir, const plan *p)
{
	char dat[1024], gp[1024];
	snprintf(dat, sizeof dat, "%s/speed_error.dat", dir);
	snprintf(gp, sizeof gp, "%s/speed_error.gp", dir);
	FILE *f = fopen(dat, "w"), *g = fopen(gp, "w");
	if (!f || !g) {
		perror(dir);
		if (f)
			fclose(f);
		if (g)
			fclose(g);
		return;
	}
	int tn = top_threads(p);
	int w = p->sizes[p->nsizes - 1][0], h = p->sizes[p->nsizes - 1][1];
	fprintf(g, "# generated by tests/bench/bench: gnuplot %s\n"
	           "set terminal pngcairo size 900,600 noenhanced\n"
	           "set output '%s/speed_error.png'\n"
	           "set title 'vecino: speed against error, %dx%d, %d threads'\n"
	           "set xlabel 'render time, %% of schedule 000'\n"
	           "set ylabel 'pixels with a wrong surface, %% (0 drawn at 0.0001)'\n"
	           "set logscale y\nset yrange [0.00005:100]\nset xrange [0:*]\n"
	           "set key outside right\nset grid\n"
	           "plot", gp, dir, w, h, tn);
	for (int i = 0; i < p->nscenes; i++) {
		const char *sc = base_name(p->scenes[i]);
		fprintf(f, "# %s\n", sc);
		for (int k = 0; k < nrows; k++) {
			const row *r = &rows[k];
			/* the floor is not a schedule: it has no error to plot */
			if (!strcmp(r->scene, sc) && r->w == w && r->h == h &&
			    r->threads == tn && r->wrong_pct >= 0)
				fprintf(f, "%.4f %.5f %s\n", r->pct,
				        r->wrong_pct > 0.0001 ? r->wrong_pct : 0.0001, r->code);
		}
		fprintf(f, "\n\n");
		fprintf(g, "%s '%s' index %d using 1:2 with points pt %d ps 1.3 title '%s'",
		        i ? ", \\\n    " : " ", dat, i, 5 + i % 9, sc);
	}
	fprintf(g, "\n");
	fclose(f);
	fclose(g);
}

static int split(char *s, char **out, int max)
{
	int n = 0;
	for (char *t = strtok(s, ","); t && n < max; t = strtok(NULL, ","))
		out[n++] = t;
	return n;
}

/* Render time and work of each code at each tile side, summed over the
 * scenes, at the first size and the first thread count. */
static int tile_study(const plan *p, char *tiles_arg)
{
	char *parts[16];
	int nt = split(tiles_arg, parts, 16), w = p->sizes[0][0], h = p->sizes[0][1];
	printf("| schedule | tile | seconds (sum over scenes) | surf/px (mean) | incl/px (mean) |\n"
	       "|---|---|---|---|---|\n");
	for (int c = -1; c < p->ncodes; c++) {
		const char *code = c < 0 ? "000" : p->codes[c];
		for (int t = 0; t < nt; t++) {
			tile_side = atoi(parts[t]);
			double secs = 0, surf = 0, incl = 0;
			for (int k = 0; k < p->nscenes; k++) {
				vc_scene *s = vc_scene_new();
				FILE *in = fopen(p->scenes[k], "rb");
				frame f;
				row r;
				if (!s || !in || vc_scene_parse_file(s, in, p->scenes[k]) != VC_OK ||
				    vc_set_image(s, w, h) != VC_OK || !frame_alloc(&f, w, h) ||
				    !measure(s, p->scenes[k], code, p->threads[0], p->runs, &f, &r)) {
					fprintf(stderr, "bench: %s %s tile %d failed\n", p->scenes[k], code, tile_side);
					return 1;
				}
				fclose(in);
				secs += r.seconds;
				surf += r.surf_px / p->nscenes;
				incl += r.incl_px / p->nscenes;
				frame_free(&f);
				vc_scene_destroy(s);
			}
			printf("| %s | %d | %.4f | %.3f | %.3f |\n", code, tile_side, secs, surf, incl);
		}
	}
	return 0;
}

int main(int argc, char **argv)
{
	plan p;
	memset(&p, 0, sizeof p);
	p.runs = 3;
	char codes_buf[512] = "auto,600,060,003,222,123,004,114,105,051,015,006,2002,3001,"
	                      "adaptive,006q,004q,222s,006s,006qs,2002s";
	char sizes_buf[128] = "321x321,1920x1080", threads_buf[64] = "0";
	const char *outdir = "tests/bench";
	p.growth_w = 640;
	p.growth_h = 360;
	char tiles_buf[128] = "";
	int i = 1;
	for (; i < argc && argv[i][0] == '-'; i += 2) {
		if (i + 1 >= argc) {
			fprintf(stderr, "bench: %s needs a value\n", argv[i]);
			return 2;
		}
		const char *v = argv[i + 1];
		if (!strcmp(argv[i], "-r")) p.runs = atoi(v);
		else if (!strcmp(argv[i], "-t")) snprintf(threads_buf, sizeof threads_buf, "%s", v);
		else if (!strcmp(argv[i], "-s")) snprintf(sizes_buf, sizeof sizes_buf, "%s", v);
		else if (!strcmp(argv[i], "-c")) snprintf(codes_buf, sizeof codes_buf, "%s", v);
		else if (!strcmp(argv[i], "-d")) outdir = v;
		else if (!strcmp(argv[i], "-n")) p.growth_max = atoi(v);
		else if (!strcmp(argv[i], "-T")) snprintf(tiles_buf, sizeof tiles_buf, "%s", v);
		else if (!strcmp(argv[i], "-g")) {
			if (sscanf(v, "%dx%d", &p.growth_w, &p.growth_h) != 2)
				return 2;
		} else {
			fprintf(stderr, "bench: unknown option %s\n", argv[i]);
			return 2;
		}
	}
	if (p.runs < 1 || p.runs > 64) {
		fprintf(stderr, "bench: -r takes 1 to 64\n");
		return 2;
	}
	p.scenes = argv + i;
	p.nscenes = argc - i;
	char *codes[MAX_CODES];
	p.codes = codes;
	p.ncodes = split(codes_buf, codes, MAX_CODES);
	char *parts[8];
	int np = split(sizes_buf, parts, MAX_SIZES);
	for (int k = 0; k < np; k++)
		if (sscanf(parts[k], "%dx%d", &p.sizes[p.nsizes][0], &p.sizes[p.nsizes][1]) == 2)
			p.nsizes++;
	np = split(threads_buf, parts, MAX_THREADS);
	for (int k = 0; k < np; k++)
		p.threads[p.nthreads++] = atoi(parts[k]);
	if (p.nsizes == 0 || p.nthreads == 0) {
		fprintf(stderr, "usage: bench [-r runs] [-t threads,...] [-s WxH,...] [-c codes] "
		                "[-g WxH] [-n max-growth] [-d outdir] scene...\n");
		return 2;
	}

	if (tiles_buf[0])
		return tile_study(&p, tiles_buf);
	for (int k = 0; k < p.nscenes; k++) {
		vc_scene *s = vc_scene_new();
		FILE *in = fopen(p.scenes[k], "rb");
		if (!s || !in || vc_scene_parse_file(s, in, p.scenes[k]) != VC_OK) {
			const vc_error *e = vc_scene_error(s);
			fprintf(stderr, "bench: %s: %s\n", p.scenes[k], in && e ? e->message : "cannot open");
			return 1;
		}
		fclose(in);
		for (int t = 0; t < p.nthreads; t++)
			for (int z = 0; z < p.nsizes; z++)
				if (!bench_scene(s, base_name(p.scenes[k]), p.sizes[z][0], p.sizes[z][1],
				                 p.threads[t], codes, p.ncodes, p.runs))
					return 1;
		vc_scene_destroy(s);
	}
	/* thread 0 means the default: record what it really was */
	for (int t = 0; t < p.nthreads; t++)
		if (p.threads[t] == 0 && nrows > 0)
			p.threads[t] = rows[nrows - 1].threads;
	for (int kind = 0; kind < 2 && p.growth_max > 0; kind++)
		for (int n = 10; n <= p.growth_max; n *= 10) {
			vc_scene *s = family(kind, n);
			char name[64];
			snprintf(name, sizeof name, "%s-%d", kind ? "spheres" : "plate", n);
			if (!s || !bench_scene(s, name, p.growth_w, p.growth_h, top_threads(&p),
			                       codes, p.ncodes, 1))
				return 1;
			vc_scene_destroy(s);
		}

	char path[1024];
	snprintf(path, sizeof path, "%s/results.csv", outdir);
	write_csv(path);
	snprintf(path, sizeof path, "%s/results.md", outdir);
	write_md(path, &p);
	write_plot(outdir, &p);
	return 0;
}
