/*
 * render.c - the OpenMP driver: the image is split into square tiles, each
 * an independent sub-image (PAPER.md section 9), handed out dynamically to
 * the threads.  Every thread owns its scratch, allocated once before the
 * parallel region; counters are per thread and summed at the end, so they
 * are the same at any thread count.
 */
#include <math.h>
#include <string.h>

#include <omp.h>

#include "camera.h"
#include "csg.h"
#include "shade.h"
#include "vec.h"

#define DEFAULT_TILE 32

typedef struct worker {
	csg_scratch w;
	shade_ctx shade;
	uint64_t rays;
} worker;

VC_API void vc_render_options_default(vc_render_options *opt)
{
	if (!opt)
		return;
	opt->threads = 0;
	opt->shadows = -1;
	opt->tile = 0;
}

static void put_pixel(const vc_framebuffer *fb, size_t i, const float rgb[3],
                      double depth, const double n[3], int32_t id)
{
	float *px = &fb->rgba[4 * i];
	px[0] = rgb[0];
	px[1] = rgb[1];
	px[2] = rgb[2];
	px[3] = 1.0f;
	if (fb->depth)
		fb->depth[i] = (float)depth;
	if (fb->normal) {
		fb->normal[3 * i] = (float)n[0];
		fb->normal[3 * i + 1] = (float)n[1];
		fb->normal[3 * i + 2] = (float)n[2];
	}
	if (fb->id)
		fb->id[i] = id;
}

/* Traces one pixel exactly and stores what fb asks for. */
static void trace_pixel(const vc_scene *s, worker *wk, const cam_basis *cam,
                        const vc_framebuffer *fb, int x, int y)
{
	double o[3], d[3];
	cam_ray(cam, x, y, o, d);
	wk->rays++;
	csg_hit hit;
	size_t i = (size_t)y * (size_t)fb->width + (size_t)x;
	if (!csg_first_hit(s, &wk->w, o, d, s->tol, INFINITY, &hit)) {
		static const double zero[3] = { 0, 0, 0 };
		put_pixel(fb, i, s->background, INFINITY, zero, -1);
		return;
	}
	double p[3], n[3];
	float rgb[3];
	v3_madd(p, o, hit.t, d);
	csg_normal(s, &hit, p, n);
	shade_hit(s, &wk->w, &wk->shade, &hit, p, n, d, rgb);
	put_pixel(fb, i, rgb, hit.t, n, hit.surf);
}

VC_API vc_status vc_render(const vc_scene *s, const vc_render_options *opt,
                           const vc_framebuffer *fb, vc_stats *stats)
{
	vc_render_options def;
	if (!opt) {
		vc_render_options_default(&def);
		opt = &def;
	}
	if (!s || !s->compiled || !fb || !fb->rgba)
		return VC_ERR_MISUSE;
	if (fb->width != s->width || fb->height != s->height)
		return VC_ERR_MISUSE;
	int threads = opt->threads > 0 ? opt->threads : omp_get_max_threads();
	int tile = opt->tile > 0 ? opt->tile : DEFAULT_TILE;
	bool shadows = opt->shadows < 0 ? s->shadows : opt->shadows != 0;

	worker *wk = vc__alloc(s, sizeof(worker) * (size_t)threads);
	if (!wk)
		return VC_ERR_NOMEM;
	int ready = 0;
	vc_status st = VC_OK;
	for (; ready < threads; ready++) {
		memset(&wk[ready], 0, sizeof(worker));
		if ((st = csg_scratch_init(s, &wk[ready].w)))
			break;
		shade_setup(s, shadows, &wk[ready].shade);
	}
	if (st) {
		for (int i = 0; i < ready; i++)
			csg_scratch_free(s, &wk[i].w);
		vc__free(s, wk, sizeof(worker) * (size_t)threads);
		return st;
	}

	cam_basis cam;
	cam_setup(s, fb->width, fb->height, &cam);
	int ntx = (fb->width + tile - 1) / tile;
	int nty = (fb->height + tile - 1) / tile;
	long ntiles = (long)ntx * nty;
	int used = 1;
	double t0 = omp_get_wtime();
#pragma omp parallel num_threads(threads)
	{
		worker *me = &wk[omp_get_thread_num()];
#pragma omp single
		used = omp_get_num_threads();
#pragma omp for schedule(dynamic)
		for (long t = 0; t < ntiles; t++) {
			int x0 = (int)(t % ntx) * tile, y0 = (int)(t / ntx) * tile;
			int x1 = x0 + tile < fb->width ? x0 + tile : fb->width;
			int y1 = y0 + tile < fb->height ? y0 + tile : fb->height;
			for (int y = y0; y < y1; y++)
				for (int x = x0; x < x1; x++)
					trace_pixel(s, me, &cam, fb, x, y);
		}
	}
	double t1 = omp_get_wtime();

	if (stats) {
		memset(stats, 0, sizeof *stats);
		stats->pixels = (uint64_t)fb->width * (uint64_t)fb->height;
		for (int i = 0; i < threads; i++) {
			stats->rays += wk[i].rays;
			stats->shadow_rays += wk[i].shade.shadow_rays;
			stats->envelope_tests += wk[i].w.count.envelope_tests;
			stats->surface_tests += wk[i].w.count.surface_tests;
			stats->inclusion_tests += wk[i].w.count.inclusion_tests;
		}
		stats->seconds = t1 - t0;
		stats->threads = used;
	}
	for (int i = 0; i < threads; i++)
		csg_scratch_free(s, &wk[i].w);
	vc__free(s, wk, sizeof(worker) * (size_t)threads);
	return VC_OK;
}
