/*
 * render.c - the OpenMP driver: the image is split into square tiles, each
 * an independent sub-image with its own doubling pyramid (PAPER.md
 * section 9), handed out dynamically to the threads.  Every thread owns
 * its scratch, allocated once before the parallel region; counters are
 * per thread and summed at the end, so they are the same at any thread
 * count, and so is every output byte.
 */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <omp.h>

#include "aa_miss.h"
#include "threads.h"
#include "tile.h"
#include "vec.h"
#include "vpic.h"

#define DEFAULT_TILE 64

VC_API void vc_render_options_default(vc_render_options *opt)
{
	if (!opt)
		return;
	memset(opt, 0, sizeof *opt);
	opt->shadows = -1;
	opt->schedule = vc_schedule_default();
	opt->aa = 1;
	opt->aa_threshold = VC_AA_THRESHOLD;
	opt->transparent = -1;
}

/* The pool of sub-tile and block trees: many times the scene's tree,
 * within reason; a region that does not fit walks its parent's tree. */
static int32_t pool_cap(const vc_scene *s)
{
	int64_t c = 64 * (int64_t)s->nnodes + 256;
	return c > (1 << 18) ? 1 << 18 : (int32_t)c;
}

static size_t region_count(int tile, int side)
{
	size_t k = ((size_t)tile + (size_t)side - 1) / (size_t)side;
	return k * k;
}

static void free_worker(const vc_scene *s, worker *wk)
{
	ptree_free(s, &wk->ttree);
	ptree_free(s, &wk->pool);
	vc__free(s, wk->sub, sizeof(sub_tree) * (size_t)wk->nsub_cap);
	vc__free(s, wk->blk, sizeof(sub_tree) * (size_t)wk->nblk_cap);
	vc__free(s, wk->cert_try, sizeof(uint32_t) * (size_t)wk->nsub_cap);
	vc__free(s, wk->cert_ok, sizeof(uint32_t) * (size_t)wk->nsub_cap);
	vc__free(s, wk->pscratch, sizeof(int32_t) * 3 * (size_t)s->nnodes);
	aa_miss_free(s, wk->miss);
	csg_scratch_free(s, &wk->w);
	vc__free(s, wk->id, sizeof(int32_t) * wk->cap);
	vc__free(s, wk->scratch, sizeof(int32_t) * wk->cap);
	vc__free(s, wk->lit, sizeof(uint32_t) * wk->cap);
	vc__free(s, wk->side, wk->cap);
	vc__free(s, wk->gen, wk->cap);
	vc__free(s, wk->exact, wk->cap);
	vc__free(s, wk->sec, sizeof(uint64_t) * wk->cap);
	aa_scratch_free(s, wk->aa);
}

/* Frees the first ready of n workers and their array; returns st. */
static vc_status free_workers(const vc_scene *s, worker *wk, int ready, int n,
                              vc_status st)
{
	for (int i = 0; i < ready; i++)
		free_worker(s, &wk[i]);
	vc__free(s, wk, sizeof(worker) * (size_t)n);
	return st;
}

static vc_status init_worker(const vc_scene *s, worker *wk, int tile,
                             bool shadows)
{
	memset(wk, 0, sizeof *wk);
	vc_status st = csg_scratch_init(s, &wk->w);
	if (st)
		return st;
	shade_setup(s, shadows, &wk->shade);
	wk->cap = (size_t)tile * (size_t)tile;
	wk->id = vc__alloc(s, sizeof(int32_t) * wk->cap);
	wk->scratch = vc__alloc(s, sizeof(int32_t) * wk->cap);
	wk->lit = vc__alloc(s, sizeof(uint32_t) * wk->cap);
	wk->side = vc__alloc(s, wk->cap);
	wk->gen = vc__alloc(s, wk->cap);
	wk->exact = vc__alloc(s, wk->cap);
	wk->nsub_cap = (int32_t)region_count(tile, SUB_TILE);
	wk->nblk_cap = (int32_t)region_count(tile, BLOCK);
	wk->blk = vc__alloc(s, sizeof(sub_tree) * (size_t)wk->nblk_cap);
	wk->cert_try = vc__alloc(s, sizeof(uint32_t) * (size_t)wk->nsub_cap);
	wk->cert_ok = vc__alloc(s, sizeof(uint32_t) * (size_t)wk->nsub_cap);
	/* what secondary rays saw, only where some material casts them */
	if (wk->shade.optics &&
	    !(wk->sec = vc__alloc(s, sizeof(uint64_t) * wk->cap))) {
		free_worker(s, wk);
		return VC_ERR_NOMEM;
	}

	wk->sub = vc__alloc(s, sizeof(sub_tree) * (size_t)wk->nsub_cap);
	wk->pscratch = vc__alloc(s, sizeof(int32_t) * 3 * (size_t)s->nnodes);
	wk->miss = aa_miss_new(s);
	bool trees = ptree_alloc(s, &wk->ttree, s->nnodes) &&
	             ptree_alloc(s, &wk->pool, pool_cap(s));
	if (!wk->id || !wk->scratch || !wk->lit || !wk->side || !wk->gen ||
	    !wk->exact ||
	    !wk->sub || !wk->blk || !wk->cert_try || !wk->cert_ok ||
	    !wk->pscratch || !wk->miss || !trees) {
		free_worker(s, wk);
		return VC_ERR_NOMEM;
	}
	return VC_OK;
}

/* Adds one level's counters. */
static void add_level(vc_level_stats *b, const vc_level_stats *a)
{
	for (int k = 0; k < VC_ALG_COUNT; k++)
		b->points[k] += a->points[k];
	b->surface_tests += a->surface_tests;
	b->inclusion_tests += a->inclusion_tests;
	b->envelope_tests += a->envelope_tests;
	b->retraces += a->retraces;
	b->background_traces += a->background_traces;
	b->occluded += a->occluded;
	b->adaptive_traced += a->adaptive_traced;
	b->empty_tiles += a->empty_tiles;
	b->shadow_rays += a->shadow_rays;
	b->certified += a->certified;
	b->certify_tests += a->certify_tests;
	b->pruned_background += a->pruned_background;
	b->sweep_retraces += a->sweep_retraces;
	b->block_tests += a->block_tests;
	b->block_certified += a->block_certified;
	b->block_background += a->block_background;
}

static void add_prune(vc_prune_stats *b, const vc_prune_stats *a)
{
	b->regions += a->regions;
	b->nodes += a->nodes;
	b->single += a->single;
	b->empty += a->empty;
	if (a->max_nodes > b->max_nodes)
		b->max_nodes = a->max_nodes;
}

/* The optical model's counters, and the AOV buffers fb asked for. */
static void sum_optics(const worker *wk, int n, const vc_framebuffer *fb,
                       vc_stats *st)
{
	for (int i = 0; i < n; i++) {
		const shade_ctx *c = &wk[i].shade;
		st->reflection_rays += c->secondary[SEC_REFLECT];
		st->refraction_rays += c->secondary[SEC_REFRACT];
		st->internal_reflection_rays += c->secondary[SEC_INTERNAL];
		st->shadow_transmissions += c->shadow_transmissions;
		st->secondary_surface_tests += wk[i].w.count.secondary_surface_tests;
		st->optics_traced += wk[i].optics_traced;
	}
	st->secondary_rays = st->reflection_rays + st->refraction_rays +
	                     st->internal_reflection_rays;
	st->aov_buffers = (uint64_t)(fb->depth != NULL) + (fb->normal != NULL) +
	                  (fb->id != NULL);
}

static void sum_stats(const worker *wk, int n, int levels, vc_stats *st)
{
	for (int i = 0; i < n; i++) {
		st->rays += wk[i].rays;
		st->shadow_rays += wk[i].shade.shadow_rays;
		st->shadow_certified += wk[i].shade.shadow_certified;
		st->lit_tests += wk[i].lit_tests;
		st->shadow_dark += wk[i].shade.shadow_dark;
		st->dark_tests += wk[i].dark_tests;
		st->envelope_tests += wk[i].w.count.envelope_tests;
		st->surface_tests += wk[i].w.count.surface_tests;
		st->shadow_surface_tests += wk[i].w.count.shadow_surface_tests;
		st->inclusion_tests += wk[i].w.count.inclusion_tests;
		for (int l = 0; l <= levels; l++) {
			add_level(&st->level[l], &wk[i].level[l]);
			st->retraces += wk[i].level[l].retraces;
		}
		vc_prune_stats *ps[3] = { &st->prune_tile, &st->prune_sub,
		                          &st->prune_block };
		for (int k = 0; k < 3; k++) {
			vc_prune_stats p = {
				wk[i].prune_regions[k], wk[i].prune_nodes[k],
				wk[i].prune_max[k], wk[i].prune_single[k],
				wk[i].prune_empty[k]
			};
			add_prune(ps[k], &p);
		}
	}
}

/* A streamed render's way out: the bands of tile rows, each handed to fn
 * once all its tiles are done and every band above it is out. */
typedef struct band_out {
	vc_rows_fn fn;
	void *ctx;
	vpic *vp;
	omp_lock_t lock; /* one hand-out at a time */
	int32_t *left;  /* tiles still to render, per band */
	uint8_t *done;  /* per band: all its tiles rendered */
	int next;       /* the first band not yet handed out */
	int stopped;    /* fn asked to stop: no band goes out after that */
} band_out;

/* Called by the thread that rendered band row's last tile: hands out, in
 * order, every band that is now complete, one call at a time (under
 * out->lock), and gives their memory back; the other threads render on
 * meanwhile.  Returns non-zero when fn asked to stop. */
static int band_finished(band_out *out, const vc_framebuffer *fb, int tile,
                         int nty, int row)
{
	int stop;
	/* a lock of its own, not a named critical section (which would
	 * export a symbol) nor the progress callback's */
	omp_set_lock(&out->lock);
	{
		/* a thread that finishes a band after fn asked to stop, its
		 * tile begun before the stop was seen, hands out nothing */
		stop = out->stopped;
		out->done[row] = 1;
		while (!stop && out->next < nty && out->done[out->next]) {
			int y0 = out->next * tile;
			int h = fb->height - y0 < tile ? fb->height - y0 : tile;
			size_t at = (size_t)y0 * (size_t)fb->width;
			vc_framebuffer band = {
				fb->width, h, fb->rgba + 4 * at,
				fb->depth ? fb->depth + at : NULL,
				fb->normal ? fb->normal + 3 * at : NULL,
				fb->id ? fb->id + at : NULL
			};
			stop = out->fn(out->ctx, &band, y0) != 0;
			out->next++;
			vpic_release(out->vp, at + (size_t)h * (size_t)fb->width);
		}
		out->stopped = stop;
	}
	omp_unset_lock(&out->lock);
	return stop;
}

/* One render's state, made once and used for any number of rectangles
 * of tiles: the checked options, the workers, the job, the pruning. */
struct vc_tiles {
	const vc_scene *s;
	worker *wk;
	int threads;
	int levels;
	int ntx, nty;               /* the grid of tiles */
	int (*progress)(void *ctx, long done, long total);
	void *progress_ctx;
	tile_job job;
	prune_ctx pc;
	cull culling;               /* of shadow and secondary rays' trees */
	vc_framebuffer shape;       /* the picture's size; job.fb points here
	                               between calls */
};

static void tiles_free(vc_tiles *t)
{
	prune_free(t->s, &t->pc);
	cull_free(t->s, &t->culling);
	free_workers(t->s, t->wk, t->threads, t->threads, VC_OK);
}

/* The pruning of shadow and secondary rays' trees, when the render casts
 * such rays and some leaf is worth a test.  On failure it frees the
 * pruning of primary rays and the workers, as tiles_setup does. */
static vc_status cull_setup(const vc_scene *s, vc_tiles *t)
{
	if (s->nnodes == 0 || !(t->wk[0].shade.shadows || t->wk[0].shade.optics))
		return VC_OK;
	vc_status st = cull_build(s, &t->pc, &t->culling);
	if (st) {
		prune_free(s, &t->pc);
		return free_workers(s, t->wk, t->threads, t->threads, st);
	}
	for (int i = 0; i < t->threads && t->culling.n > 0; i++)
		t->wk[i].shade.culling = &t->culling;
	return VC_OK;
}

/* Checks opt against s (a picture of s's size) and makes what every tile
 * of the render needs.  On VC_OK t is to be freed with tiles_free(). */
static vc_status tiles_setup(const vc_scene *s, const vc_render_options *opt,
                             vc_tiles *t)
{
	vc_render_options def;
	if (!opt) {
		vc_render_options_default(&def);
		opt = &def;
	}
	if (!s || !s->compiled)
		return VC_ERR_MISUSE;
	memset(t, 0, sizeof *t);
	t->s = s;
	vc_schedule fit = opt->schedule;
	const vc_schedule *sc = &fit;
	if (sc->inclusion < 0 || sc->neighbour < 0 || sc->interpolate < 0 ||
	    sc->adaptive < 0 || sc->certified < 0)
		return VC_ERR_RANGE;
	int levels = vc_schedule_levels(sc);
	if (levels > VC_MAX_LEVELS)
		return VC_ERR_RANGE;
	int tile = opt->tile;
	if (tile <= 0)
		tile = (1 << levels) > DEFAULT_TILE ? 1 << levels : DEFAULT_TILE;
	/* scratch is sized by the tile: no larger than the image needs */
	int side = s->width > s->height ? s->width : s->height;
	if (side < 1 << levels)
		side = 1 << levels;
	if (tile > side)
		tile = side;
	/* the first doubling must create points: stride 2^(levels-1) < tile;
	 * the exact doubling, exact at any depth, gives up levels to fit */
	while (fit.certified > 0 && levels > 0 && (1 << (levels - 1)) >= tile) {
		fit.certified--;
		levels--;
	}
	if (levels > 0 && (1 << (levels - 1)) >= tile)
		return VC_ERR_RANGE;
	/* Negative counts and more than VC_THREAD_LIMIT are refused; the rest
	 * (and OpenMP's default, which OMP_NUM_THREADS may make anything) are
	 * cut to what the system can start now (threads.c), so that libgomp
	 * never ends the process for want of a thread. */
	if (opt->threads < 0 || opt->threads > VC_THREAD_LIMIT)
		return VC_ERR_RANGE;
	int threads = opt->threads > 0 ? opt->threads : omp_get_max_threads();
	threads = thr_startable(threads < VC_THREAD_LIMIT ? threads
	                                                  : VC_THREAD_LIMIT);
	bool shadows = opt->shadows < 0 ? s->shadows : opt->shadows != 0;
	aa_params aa;
	vc_status ast = aa_setup(s, opt, &aa);
	if (ast)
		return ast;

	worker *wk = vc__alloc(s, sizeof(worker) * (size_t)threads);
	if (!wk)
		return VC_ERR_NOMEM;
	int ready = 0;
	vc_status st = VC_OK;
	for (; ready < threads; ready++)
		if ((st = init_worker(s, &wk[ready], tile, shadows)))
			break;
	if (st)
		return free_workers(s, wk, ready, threads, st);
	for (int i = 0; i < threads && aa_wanted(&aa) && !st; i++)
		if (!(wk[i].aa = aa_scratch_new(s, &aa, tile)))
			st = VC_ERR_NOMEM;
	if (st)
		return free_workers(s, wk, threads, threads, st);

	t->wk = wk;
	t->threads = threads;
	t->levels = levels;
	t->progress = opt->progress;
	t->progress_ctx = opt->progress_ctx;
	t->shape.width = s->width;
	t->shape.height = s->height;
	tile_job *job = &t->job;
	job->s = s;
	job->fb = &t->shape;
	cam_setup(s, s->width, s->height, &job->cam);
	for (int i = 0; i < threads; i++)
		span_set_eye(s, &wk[i].w.span, job->cam.eye);
	job->schedule = *sc;
	job->policy = opt->policy;
	job->policy_ctx = opt->policy_ctx;
	job->stop = opt->stop;
	job->tile = tile;
	job->eye_inside = csg_classify(s, &wk[0].w, job->cam.eye, -1) == 3;
	memset(&wk[0].w.count, 0, sizeof wk[0].w.count);
	job->eye_in_positive = csg_in_positive(s, job->cam.eye);
	if ((st = prune_setup(s, &job->cam, &t->pc)))
		return free_workers(s, wk, threads, threads, st);
	job->prune = &t->pc;
	if ((st = cull_setup(s, t)))
		return st;
	/* the certificate reasons about rays entering a primitive from
	 * outside: not for an eye inside one */
	job->certify = sc->certified > 0 && !job->eye_in_positive &&
	               !job->eye_inside;
	job->sweeps = opt->sweeps > 0 ? opt->sweeps : 0;
	job->quadratic = opt->quadratic != 0;
	job->aa = aa;
	t->ntx = (s->width + tile - 1) / tile;
	t->nty = (s->height + tile - 1) / tile;
	return VC_OK;
}

/* Zeroes the workers' counters, so that a call counts its own work. */
static void reset_counts(vc_tiles *t)
{
	for (int i = 0; i < t->threads; i++) {
		worker *w = &t->wk[i];
		w->rays = 0;
		w->shade.shadow_rays = 0;
		w->shade.shadow_certified = 0;
		w->shade.shadow_transmissions = 0;
		w->lit_tests = 0;
		w->shade.shadow_dark = 0;
		w->dark_tests = 0;
		memset(w->shade.secondary, 0, sizeof w->shade.secondary);
		w->optics_traced = 0;
		memset(&w->w.count, 0, sizeof w->w.count);
		memset(w->level, 0, sizeof w->level);
		memset(w->prune_nodes, 0, sizeof w->prune_nodes);
		memset(w->prune_regions, 0, sizeof w->prune_regions);
		memset(w->prune_single, 0, sizeof w->prune_single);
		memset(w->prune_empty, 0, sizeof w->prune_empty);
		memset(w->prune_max, 0, sizeof w->prune_max);
		aa_reset(w->aa);
	}
}

/* Renders the cols x rows tiles from tile (tx, ty) into fb, whose first
 * pixel is image pixel (fx, fy), in parallel; with out, the bands of tile
 * rows are handed out as they complete.  VC_ERR_CANCELLED when the
 * progress callback or out asked to stop. */
static vc_status run_tiles(vc_tiles *t, const vc_framebuffer *fb, int fx,
                           int fy, int tx, int ty, int cols, int rows,
                           band_out *out, vc_stats *stats)
{
	const vc_scene *s = t->s;
	tile_job *job = &t->job;
	int tile = job->tile, threads = t->threads;
	int nty = t->nty;
	long ntiles = (long)cols * rows;
	vc_status st = VC_OK;
	job->fb = fb;
	job->fb_x = fx;
	job->fb_y = fy;
	reset_counts(t);
	double t0 = omp_get_wtime();
	if (out) {
		out->left = vc__alloc(s, sizeof(int32_t) * (size_t)nty);
		out->done = vc__alloc(s, (size_t)nty);
		if (!out->left || !out->done) {
			st = VC_ERR_NOMEM;
			goto done;
		}
		for (int r = 0; r < nty; r++) {
			out->left[r] = t->ntx;
			out->done[r] = 0;
		}
	}
	int used = 1, cancel = 0;
	long ndone = 0;
#pragma omp parallel num_threads(threads)
	{
		worker *me = &t->wk[omp_get_thread_num()];
#pragma omp single
		used = omp_get_num_threads();
#pragma omp for schedule(dynamic)
		for (long i = 0; i < ntiles; i++) {
			int stop;
#pragma omp atomic read
			stop = cancel;
			if (stop || (job->stop && *job->stop)) {
#pragma omp atomic write
				cancel = 1;
				continue;  /* an OpenMP loop cannot break */
			}
			int x0 = (tx + (int)(i % cols)) * tile;
			int y0 = (ty + (int)(i / cols)) * tile;
			int w = x0 + tile < s->width ? tile : s->width - x0;
			int h = y0 + tile < s->height ? tile : s->height - y0;
			if (!dbl_tile(job, me, x0, y0, w, h)) {
#pragma omp atomic write
				cancel = 1;
				continue;  /* stopped part way: no band, no progress */
			}
			aa_tile(job, me, x0, y0, w, h);
			if (out) {
				int row = ty + (int)(i / cols), left;
				/* seq_cst: the last of a band's threads to finish
				 * sees every pixel the others wrote into it */
#pragma omp atomic capture seq_cst
				left = --out->left[row];
				if (left == 0 && band_finished(out, fb, tile, nty, row)) {
#pragma omp atomic write
					cancel = 1;
				}
			}
			if (t->progress) {
#pragma omp critical
				{
					ndone++;
					if (t->progress(t->progress_ctx, ndone, ntiles)) {
#pragma omp atomic write
						cancel = 1;
					}
				}
			}
		}
	}
	double t1 = omp_get_wtime();

	if (stats) {
		memset(stats, 0, sizeof *stats);
		stats->pixels = (uint64_t)fb->width * (uint64_t)fb->height;
		sum_stats(t->wk, threads, t->levels, stats);
		sum_optics(t->wk, threads, fb, stats);
		stats->seconds = t1 - t0;
		stats->threads = used;
		stats->tile = tile;
		stats->levels = t->levels;
		stats->aa = job->aa.n;
		for (int i = 0; i < threads; i++)
			aa_stats_add(t->wk[i].aa, stats);
	}
	st = cancel ? VC_ERR_CANCELLED : VC_OK;
done:
	if (out) {
		vc__free(s, out->left, sizeof(int32_t) * (size_t)nty);
		vc__free(s, out->done, (size_t)nty);
	}
	job->fb = &t->shape;
	return st;
}

/* The whole picture into fb (with out: streamed). */
static vc_status render(const vc_scene *s, const vc_render_options *opt,
                        const vc_framebuffer *fb, vc_stats *stats,
                        band_out *out)
{
	if (!s || !s->compiled || !fb || !fb->rgba)
		return VC_ERR_MISUSE;
	if (fb->width != s->width || fb->height != s->height)
		return VC_ERR_MISUSE;
	vc_tiles t;
	vc_status st = tiles_setup(s, opt, &t);
	if (st)
		return st;
	st = run_tiles(&t, fb, 0, 0, 0, 0, t.ntx, t.nty, out, stats);
	tiles_free(&t);
	return st;
}

VC_API vc_status vc_render(const vc_scene *s, const vc_render_options *opt,
                           const vc_framebuffer *fb, vc_stats *stats)
{
	return render(s, opt, fb, stats, NULL);
}

VC_API vc_status vc_render_rows(const vc_scene *s,
                                const vc_render_options *opt,
                                const vc_framebuffer *shape, vc_rows_fn fn,
                                void *ctx, vc_stats *stats)
{
	vpic vp;
	vc_framebuffer fb;
	band_out out;

	if (!s || !shape || !shape->rgba || !fn)
		return VC_ERR_MISUSE;
	if (shape->width != s->width || shape->height != s->height)
		return VC_ERR_MISUSE;
	vc_status st = vpic_map(&vp, shape, &fb);
	if (st)
		return st;
	memset(&out, 0, sizeof out);
	out.fn = fn;
	out.ctx = ctx;
	out.vp = &vp;
	omp_init_lock(&out.lock);
	st = render(s, opt, &fb, stats, &out);
	omp_destroy_lock(&out.lock);
	vpic_unmap(&vp);
	return st;
}

/* ---- a picture rendered a rectangle at a time -------------------------- */

VC_API vc_status vc_tiles_new(vc_tiles **out, const vc_scene *s,
                              const vc_render_options *opt)
{
	if (!out)
		return VC_ERR_MISUSE;
	*out = NULL;
	if (!s || !s->compiled)
		return VC_ERR_MISUSE;
	vc_tiles *t = vc__alloc(s, sizeof *t);
	if (!t)
		return VC_ERR_NOMEM;
	vc_status st = tiles_setup(s, opt, t);
	if (st) {
		vc__free(s, t, sizeof *t);
		return st;
	}
	*out = t;
	return VC_OK;
}

VC_API void vc_tiles_grid(const vc_tiles *t, int *side, int *columns,
                          int *rows)
{
	if (side)
		*side = t ? t->job.tile : 0;
	if (columns)
		*columns = t ? t->ntx : 0;
	if (rows)
		*rows = t ? t->nty : 0;
}

VC_API vc_status vc_tiles_render(vc_tiles *t, int x, int y,
                                 const vc_framebuffer *fb, vc_stats *stats)
{
	if (!t || !fb || !fb->rgba)
		return VC_ERR_MISUSE;
	const vc_scene *s = t->s;
	int tile = t->job.tile;
	/* whole tiles of the grid, or those cut by the picture's edges */
	if (x < 0 || y < 0 || x >= s->width || y >= s->height ||
	    x % tile != 0 || y % tile != 0 || fb->width <= 0 || fb->height <= 0 ||
	    fb->width > s->width - x || fb->height > s->height - y ||
	    (fb->width % tile != 0 && x + fb->width != s->width) ||
	    (fb->height % tile != 0 && y + fb->height != s->height))
		return VC_ERR_RANGE;
	int cols = (fb->width + tile - 1) / tile;
	int rows = (fb->height + tile - 1) / tile;
	return run_tiles(t, fb, x, y, x / tile, y / tile, cols, rows, NULL,
	                 stats);
}

VC_API void vc_tiles_destroy(vc_tiles *t)
{
	if (!t)
		return;
	const vc_scene *s = t->s;
	tiles_free(t);
	vc__free(s, t, sizeof *t);
}

VC_API void vc_stats_add(vc_stats *sum, const vc_stats *part)
{
	if (!sum || !part)
		return;
	sum->pixels += part->pixels;
	sum->rays += part->rays;
	sum->shadow_rays += part->shadow_rays;
	sum->shadow_certified += part->shadow_certified;
	sum->lit_tests += part->lit_tests;
	sum->shadow_dark += part->shadow_dark;
	sum->dark_tests += part->dark_tests;
	sum->envelope_tests += part->envelope_tests;
	sum->surface_tests += part->surface_tests;
	sum->shadow_surface_tests += part->shadow_surface_tests;
	sum->inclusion_tests += part->inclusion_tests;
	sum->retraces += part->retraces;
	sum->seconds += part->seconds;
	if (part->threads > sum->threads)
		sum->threads = part->threads;
	if (part->tile > sum->tile)
		sum->tile = part->tile;
	if (part->levels > sum->levels)
		sum->levels = part->levels;
	for (int l = 0; l <= VC_MAX_LEVELS; l++)
		add_level(&sum->level[l], &part->level[l]);
	add_prune(&sum->prune_tile, &part->prune_tile);
	add_prune(&sum->prune_sub, &part->prune_sub);
	add_prune(&sum->prune_block, &part->prune_block);
	sum->secondary_rays += part->secondary_rays;
	sum->reflection_rays += part->reflection_rays;
	sum->refraction_rays += part->refraction_rays;
	sum->internal_reflection_rays += part->internal_reflection_rays;
	sum->secondary_surface_tests += part->secondary_surface_tests;
	sum->shadow_transmissions += part->shadow_transmissions;
	sum->optics_traced += part->optics_traced;
	if (part->aov_buffers > sum->aov_buffers)
		sum->aov_buffers = part->aov_buffers;
	if (part->aa > sum->aa)
		sum->aa = part->aa;
	sum->aa_subdivided += part->aa_subdivided;
	sum->aa_samples += part->aa_samples;
	sum->aa_traced += part->aa_traced;
	sum->aa_interpolated += part->aa_interpolated;
	sum->aa_proofs += part->aa_proofs;
	sum->aa_proved += part->aa_proved;
	sum->aa_apron += part->aa_apron;
}
