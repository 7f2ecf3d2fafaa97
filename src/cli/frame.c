/*
 * frame.c - the picture in memory: its pixel buffers, and the render into
 * them with the progress bar drawn between tiles.
 */
/* madvise and MADV_HUGEPAGE are not POSIX: the CLI is not the library */
#define _DEFAULT_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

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
	/* Fault the pages in now, as a whole picture's are all written: the
	 * render's clock then times tracing, not the kernel clearing the
	 * picture's pages (the command's wall time keeps both) */
#ifdef MADV_POPULATE_WRITE
	if (madvise(p, rounded, MADV_POPULATE_WRITE) != 0)
#endif
		memset(p, 0, rounded);
	return p;
}

int cli_alloc_frame(const options *o, int w, int h, vc_framebuffer *fb)
{
	size_t npx = (size_t)w * (size_t)h;
	memset(fb, 0, sizeof *fb);
	fb->width = w;
	fb->height = h;
	/* Over-committed memory would let malloc succeed and the render die
	 * later: refuse a framebuffer (with about 16 bytes a pixel for the
	 * encoder) larger than the machine's memory before allocating it. */
	size_t per_px = sizeof(float) * 4 + 16 + (o->aov_z ? sizeof(float) : 0) +
	                (o->aov_normal ? 3 * sizeof(float) : 0) +
	                (o->aov_id ? sizeof(int32_t) : 0);
	double need = (double)npx * (double)per_px;
	long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
	if (pages > 0 && page > 0 && need > (double)pages * (double)page) {
		fprintf(stderr, "vecino: a %dx%d image needs about %.1f GiB, more "
		        "than the %.1f GiB of memory here\n", w, h,
		        need / 1073741824.0,
		        (double)pages * (double)page / 1073741824.0);
		return 1;
	}
	fb->rgba = alloc_pixels(sizeof(float) * 4 * npx);
	if (o->aov_z)
		fb->depth = alloc_pixels(sizeof(float) * npx);
	if (o->aov_normal)
		fb->normal = alloc_pixels(sizeof(float) * 3 * npx);
	if (o->aov_id)
		fb->id = alloc_pixels(sizeof(int32_t) * npx);
	if (!fb->rgba || (o->aov_z && !fb->depth) || (o->aov_normal && !fb->normal) ||
	    (o->aov_id && !fb->id)) {
		fprintf(stderr, "vecino: out of memory for a %dx%d image\n", w, h);
		return 1;
	}
	return 0;
}

void cli_free_frame(vc_framebuffer *fb)
{
	free(fb->rgba);
	free(fb->depth);
	free(fb->normal);
	free(fb->id);
	memset(fb, 0, sizeof *fb);
}

/* ---- the progress bar -------------------------------------------------- */

/* A line on standard error, redrawn in place ("\r") at most every
 * BAR_PERIOD seconds, and wiped when the render ends, so that nothing of
 * it stays on the terminal.  It uses no terminal escape sequences. */
enum { BAR_CELLS = 20 };
#define BAR_PERIOD 0.1

void cli_bar_start(cli_bar *p, const options *o)
{
	memset(p, 0, sizeof *p);
	p->bar = !o->quiet && isatty(STDERR_FILENO);
	p->last = -1;
	clock_gettime(CLOCK_MONOTONIC, &p->start);
}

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
void cli_bar_draw(cli_bar *p, long done, long total)
{
	if (!p->bar)
		return;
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
void cli_bar_clear(cli_bar *p)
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
	cli_bar_draw(ctx, done, total);
	return 0;
}

/* The progress callback of the render: stops it once a signal has come
 * (a non-zero return cancels), and otherwise leaves the call to
 * on_progress. */
static int check_interrupt(void *ctx, long done, long total)
{
	if (cli_interrupted())
		return 1;
	return on_progress(ctx, done, total);
}

void cli_render_options(const options *o, vc_render_options *ro)
{
	vc_render_options_default(ro);
	ro->threads = o->threads;
	ro->shadows = o->shadows;
	ro->tile = o->tile;
	ro->schedule = o->schedule;
	ro->sweeps = o->sweeps;
	ro->quadratic = o->quadratic;
	ro->aa = o->aa;
	ro->aa_threshold = o->aa_threshold;
	ro->aa_filter = o->aa_filter;
	ro->aa_uniform = o->aa_uniform;
	ro->aa_strict = o->aa_strict;
	ro->transparent = o->transparent;
	if (o->auto_schedule)
		ro->policy = vc_policy_auto;
}

int cli_render(const vc_scene *s, const options *o, const vc_framebuffer *fb,
               vc_rows_fn rows, void *rows_ctx, vc_stats *stats)
{
	vc_render_options ro;
	cli_render_options(o, &ro);
	cli_bar pr;
	cli_bar_start(&pr, o);
	ro.progress = check_interrupt;
	ro.stop = cli_interrupt_flag();  /* and within a tile, row by row */
	cli_defer_signals();  /* from here a signal stops the render, row by row */
	ro.progress_ctx = &pr;
	vc_status st = rows ? vc_render_rows(s, &ro, fb, rows, rows_ctx, stats)
	                    : vc_render(s, &ro, fb, stats);
	cli_bar_clear(&pr);
	if (cli_interrupted())
		return cli_report_interrupt(NULL);
	if (st == VC_ERR_CANCELLED && rows)
		return 0;  /* rows stopped it: its caller says why */
	if (st == VC_ERR_NOMEM && rows) {
		/* streamed, the picture is reserved whole in the address space */
		fprintf(stderr, "vecino: out of memory for a %dx%d image\n",
		        fb->width, fb->height);
		return 1;
	}
	if (st) {
		fprintf(stderr, "vecino: render failed: %s\n", vc_status_str(st));
		return 1;
	}
	return 0;
}
