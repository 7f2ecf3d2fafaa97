/* aa.h - anti-aliasing by doubling below the pixel, and transparent
 * backgrounds: a pass over each tile after its doubling pyramid
 * (render.c runs it), one concern of its own so that the pyramid stays
 * the exact one-ray renderer. */
#ifndef VC_AA_H
#define VC_AA_H

#include <stdbool.h>

#include "internal.h"

/* What one render asks of the pass. */
typedef struct aa_params {
	int n;               /* at most n x n samples a pixel; 1: none */
	float threshold;     /* colour contrast, sRGB units, that subdivides */
	int filter;          /* VC_FILTER_BOX or VC_FILTER_TENT */
	bool uniform;        /* every pixel's n x n samples traced */
	bool strict;         /* only proved pixels keep their one ray */
	bool transparent;    /* background none: alpha is coverage */
} aa_params;

struct aa_scratch;
struct worker;
struct tile_job;

/* The anti-aliasing options of opt, checked: VC_ERR_RANGE for a count
 * that is not 0 or a power of two up to VC_AA_MAX, a threshold that is
 * negative or not finite, or no such filter. */
vc_status aa_setup(const vc_scene *s, const vc_render_options *opt,
                   aa_params *p);

/* Whether the pass has anything to do for p. */
bool aa_wanted(const aa_params *p);

/* How far a pixel's samples lie from its ray, at most, along x and y (0
 * without samples): what a tree or a proof for the pass must cover past
 * the pixels' rays. */
double aa_margin(const aa_params *p);

/* A thread's scratch for tiles of side tile, or NULL when memory is
 * short; the caller frees it with aa_scratch_free() (NULL: a no-op). */
struct aa_scratch *aa_scratch_new(const vc_scene *s, const aa_params *p,
                                  int tile);
void aa_scratch_free(const vc_scene *s, struct aa_scratch *a);

/* After dbl_tile() on the same tile: replaces the tile's rgba in job->fb
 * by the filtered samples (and, with a transparent background, alpha
 * by coverage); depth, normal and id stay those of the pixel's centre
 * ray.  Needs the worker's pyramid of the tile as dbl_tile() left it. */
void aa_tile(const struct tile_job *job, struct worker *wk, int x0, int y0,
             int w, int h);

/* The pass's counters: zeroed, and added into st. */
void aa_reset(struct aa_scratch *a);
void aa_stats_add(const struct aa_scratch *a, vc_stats *st);

#endif
