/*
 * write.c - the image writers and the whole run, old and new in one
 * process (issue 11, items 1 and 4).
 *
 * For every scene it renders the picture once (the default schedule),
 * then times each writer into memory, as the median of runs: the writers
 * of commit 361ec01 (libpng's simplified API; the OpenEXR core on one
 * thread at its default ZIP level), compiled from that commit beside the
 * library under other names (the Makefile's bench-write target), against
 * today's, for PNG and for every EXR compression.  It reports
 * milliseconds per megapixel and bytes per pixel.  Then the end-to-end
 * run: `vecino scene -o file.png` as a process (parse, compile, render,
 * write, exit), against the render alone, in this process.
 *
 * usage: write [-r runs] [-s WxH] [-v vecino] [-o dir] scene.scn...
 * Prints two markdown tables.  -o dir is where the end-to-end run writes.
 */
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "vecino.h"

extern char **environ;

/* The old writers, renamed (see the top comment). */
vc_status old_write_png_to(vc_write_fn write, void *ctx,
                           const vc_framebuffer *fb, unsigned flags);
vc_status old_write_exr_to(vc_write_fn write, void *ctx,
                           const vc_framebuffer *fb, unsigned flags);

#define MAX_RUNS 64

typedef struct sink {
	unsigned char *buf;
	size_t len, cap;
} sink;

static int to_memory(void *ctx, const void *data, size_t len)
{
	sink *s = ctx;
	if (s->len + len > s->cap) {
		size_t cap = s->cap * 2 > s->len + len ? s->cap * 2 : s->len + len;
		unsigned char *b = realloc(s->buf, cap);
		if (b == NULL)
			return 1;
		s->buf = b;
		s->cap = cap;
	}
	memcpy(s->buf + s->len, data, len);
	s->len += len;
	return 0;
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
	qsort(t, (size_t)n, sizeof *t, cmp_double);
	return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

typedef vc_status (*writer_fn)(vc_write_fn, void *, const vc_framebuffer *,
                               unsigned);

/* Median seconds of runs writes into memory; *bytes gets the file's size. */
static double time_write(writer_fn fn, const vc_framebuffer *fb,
                         unsigned flags, int runs, size_t *bytes)
{
	double t[MAX_RUNS];
	sink s = {NULL, 0, 0};
	for (int r = 0; r < runs; r++) {
		s.len = 0;
		double t0 = now();
		if (fn(to_memory, &s, fb, flags) != VC_OK) {
			fprintf(stderr, "write: a writer failed\n");
			exit(1);
		}
		t[r] = now() - t0;
	}
	*bytes = s.len;
	free(s.buf);
	return median(t, runs);
}

/* Wall seconds of one run of argv as a process. */
static double seconds_of(struct timeval t)
{
	return (double)t.tv_sec + 1e-6 * (double)t.tv_usec;
}

/* The process's wall seconds; *cpu gets its user and system seconds and
 * *faults its minor page faults (the growth of RUSAGE_CHILDREN), which a
 * loaded machine changes far less than the wall time. */
static double time_process(char **argv, double *cpu, long *faults)
{
	pid_t pid;
	int status;
	struct rusage r0, r1;
	getrusage(RUSAGE_CHILDREN, &r0);
	double t0 = now();
	if (posix_spawn(&pid, argv[0], NULL, NULL, argv, environ) != 0 ||
	    waitpid(pid, &status, 0) != pid || !WIFEXITED(status) ||
	    WEXITSTATUS(status) != 0) {
		fprintf(stderr, "write: '%s' failed\n", argv[0]);
		exit(1);
	}
	double t = now() - t0;
	getrusage(RUSAGE_CHILDREN, &r1);
	*cpu = seconds_of(r1.ru_utime) - seconds_of(r0.ru_utime) +
	       seconds_of(r1.ru_stime) - seconds_of(r0.ru_stime);
	*faults = r1.ru_minflt - r0.ru_minflt;
	return t;
}

static const struct {
	const char *name;
	unsigned flags;
} exr_kinds[] = {
	{"zip", VC_EXR_COMPRESSION(VC_EXR_ZIP)},
	{"none", VC_EXR_COMPRESSION(VC_EXR_NONE)},
	{"rle", VC_EXR_COMPRESSION(VC_EXR_RLE)},
	{"zips", VC_EXR_COMPRESSION(VC_EXR_ZIPS)},
	{"piz", VC_EXR_COMPRESSION(VC_EXR_PIZ)},
	{"dwaa", VC_EXR_COMPRESSION(VC_EXR_DWAA)},
	{"zip float", VC_EXR_COMPRESSION(VC_EXR_ZIP) | VC_EXR_FLOAT},
};
#define NKINDS (sizeof exr_kinds / sizeof exr_kinds[0])

static const char *base_name(const char *path, char *buf, size_t size)
{
	const char *b = strrchr(path, '/');
	b = b ? b + 1 : path;
	snprintf(buf, size, "%s", b);
	char *dot = strrchr(buf, '.');
	if (dot)
		*dot = '\0';
	return buf;
}

int main(int argc, char **argv)
{
	int runs = 5, w = 1920, h = 1080, c;
	const char *vecino = "build/vecino", *dir = "/tmp";
	while ((c = getopt(argc, argv, "r:s:v:o:")) != -1) {
		switch (c) {
		case 'r': runs = atoi(optarg); break;
		case 's': if (sscanf(optarg, "%dx%d", &w, &h) != 2) return 2; break;
		case 'v': vecino = optarg; break;
		case 'o': dir = optarg; break;
		default: return 2;
		}
	}
	if (runs < 1 || runs > MAX_RUNS || w < 1 || h < 1 || optind >= argc) {
		fprintf(stderr, "usage: write [-r runs] [-s WxH] [-v vecino] "
		        "[-o dir] scene.scn...\n");
		return 2;
	}
	double mpx = (double)w * h / 1e6, px = (double)w * h;
	size_t n = (size_t)w * (size_t)h;
	vc_framebuffer fb = {w, h, malloc(sizeof(float) * 4 * n), NULL, NULL,
	                     NULL};
	if (fb.rgba == NULL)
		return 1;

	printf("Writers at %dx%d, median of %d, into memory: ms per "
	       "megapixel, bytes per pixel; old = commit 361ec01.\n\n", w, h,
	       runs);
	printf("| scene | png old ms/MP | png new ms/MP | speed-up | png old "
	       "B/px | png new B/px | size ratio |");
	for (size_t k = 0; k < NKINDS; k++)
		printf(" exr %s ms/MP, B/px |", exr_kinds[k].name);
	printf("\n|---|---|---|---|---|---|---|");
	for (size_t k = 0; k < NKINDS; k++)
		printf("---|");
	printf("\n");

	double e2e_s[64], render_s[64];
	int nscenes = 0;
	for (int i = optind; i < argc && nscenes < 64; i++, nscenes++) {
		char name[64];
		FILE *f = fopen(argv[i], "rb");
		vc_scene *s = vc_scene_new();
		if (f == NULL || s == NULL ||
		    vc_scene_parse_file(s, f, argv[i]) != VC_OK ||
		    vc_set_image(s, w, h) != VC_OK) {
			fprintf(stderr, "write: cannot load '%s'\n", argv[i]);
			return 1;
		}
		fclose(f);
		vc_render_options ro;
		vc_render_options_default(&ro);
		double t[MAX_RUNS];
		for (int r = 0; r < runs; r++) {
			vc_stats st;
			if (vc_render(s, &ro, &fb, &st) != VC_OK)
				return 1;
			t[r] = st.seconds;
		}
		render_s[nscenes] = median(t, runs);
		vc_scene_destroy(s);

		size_t old_b, new_b, b;
		double old_t = time_write(old_write_png_to, &fb, 0, runs, &old_b);
		double new_t = time_write(vc_write_png_to, &fb, 0, runs, &new_b);
		printf("| %s | %.1f | %.1f | %.1f | %.4f | %.4f | %.2f |",
		       base_name(argv[i], name, sizeof name), 1e3 * old_t / mpx,
		       1e3 * new_t / mpx, old_t / new_t, (double)old_b / px,
		       (double)new_b / px, (double)new_b / (double)old_b);
		double ot = time_write(old_write_exr_to, &fb, 0, runs, &b);
		for (size_t k = 0; k < NKINDS; k++) {
			size_t kb;
			if (vc_write_exr_check(&fb, exr_kinds[k].flags) != VC_OK) {
				printf(" n/a |");  /* DWAA on a core before 3.1.8 */
				continue;
			}
			double kt = time_write(vc_write_exr_to, &fb,
			                       exr_kinds[k].flags, runs, &kb);
			if (k == 0)
				printf(" old %.1f, %.3f; new %.1f, %.3f (%.1fx) |",
				       1e3 * ot / mpx, (double)b / px,
				       1e3 * kt / mpx, (double)kb / px, ot / kt);
			else
				printf(" %.1f, %.3f |", 1e3 * kt / mpx,
				       (double)kb / px);
		}
		printf("\n");
		fflush(stdout);
	}

	printf("\nEnd to end at %dx%d: `vecino -q scene -o %s/e2e.png` as a "
	       "process (median of %d) against the render alone; the "
	       "process's user + system seconds and minor page faults.\n\n",
	       w, h, dir, runs);
	printf("| scene | render s | end-to-end s | ratio | end-to-end CPU s "
	       "| minor faults |\n|---|---|---|---|---|---|\n");
	for (int i = 0; i < nscenes; i++) {
		char name[64], sw[16], sh[16], out[512];
		snprintf(sw, sizeof sw, "%d", w);
		snprintf(sh, sizeof sh, "%d", h);
		snprintf(out, sizeof out, "%s/e2e.png", dir);
		char *args[] = {(char *)vecino, "-q", "-W", sw, "-H", sh,
		                argv[optind + i], "-o", out, NULL};
		double t[MAX_RUNS], cpu[MAX_RUNS], fl[MAX_RUNS];
		for (int r = 0; r < runs; r++) {
			long f;
			t[r] = time_process(args, &cpu[r], &f);
			fl[r] = (double)f;
		}
		e2e_s[i] = median(t, runs);
		printf("| %s | %.4f | %.4f | %.2f | %.4f | %.0f |\n",
		       base_name(argv[optind + i], name, sizeof name),
		       render_s[i], e2e_s[i], e2e_s[i] / render_s[i],
		       median(cpu, runs), median(fl, runs));
	}
	free(fb.rgba);
	return 0;
}
