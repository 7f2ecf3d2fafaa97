/* tile.h - what a thread needs to render tiles: shared by the driver
 * (render.c) and the doubling pyramid (doubling.c). */
#ifndef VC_TILE_H
#define VC_TILE_H

#include "aa.h"
#include "camera.h"
#include "csg.h"
#include "prune.h"
#include "shade.h"

/* Sides of the squares that get pruned trees of their own: sub-tiles, and
 * within them the blocks whose trees the rays walk. */
#define SUB_TILE 16
#define BLOCK 4

/* A sub-tile's pruned tree: a view into the tile's or the pool's nodes;
 * and, when the anti-aliasing pass will want it, the pyramid's block
 * proof of its square, over the footprint of its pixels' samples
 * (aa_margin()): proved, with the surface (-1: all miss), its root, side
 * and owner, as prune_certify_block gives them. */
typedef struct sub_tree {
	const node *nodes;
	const int32_t *orig;
	int32_t n;
	bool proved;
	uint8_t side, root;
	int32_t surf, owner;
} sub_tree;

/* Per-thread state, allocated once per render. */
typedef struct worker {
	csg_scratch w;
	shade_ctx shade;
	uint64_t rays;
	vc_level_stats level[VC_MAX_LEVELS + 1];
	/* the tile's pyramid: surface ID, the side of the solid at the hit,
	 * and the step that computed each point; tile * tile entries */
	int32_t *id, *scratch;
	uint32_t *lit;       /* the lights reaching each point (shade_hit) */
	uint8_t *side, *gen;
	uint8_t *exact;      /* whether each point holds the exact hit */
	uint64_t *sec;       /* what each point's first secondary rays saw
	                        (sec_add); NULL when the scene casts none */
	uint64_t optics_traced; /* interpolation points traced instead, for
	                           what their neighbours' secondary rays saw */
	uint64_t lit_tests;     /* shadow certificates tried */
	uint64_t dark_tests;    /* dark certificates tried (shade.h's dark) */
	const struct tile_job *job;  /* the render's, for shade's dark proof */
	prune_ball dark_ball[SHADE_GUESSES];  /* per light, its last proof's */
	size_t cap;
	/* pruning: the tile's tree, its sub-tiles' trees in a pool, and the
	 * scratch of prune_tree */
	ptree ttree, pool;
	int32_t pool_used;   /* the pool's nodes taken in this tile */
	sub_tree *sub, *blk;
	int32_t nsub_cap, nblk_cap;
	/* per sub-tile: pixels the certificate was tried on, and confirmed */
	uint32_t *cert_try, *cert_ok;
	int32_t *pscratch;
	struct aa_miss *miss;   /* the miss proof by pieces' (aa_miss.h) */
	uint64_t prune_nodes[3], prune_regions[3], prune_single[3];
	uint64_t prune_empty[3];
	uint64_t prune_max[3];
	struct aa_scratch *aa;  /* the anti-aliasing pass's (aa.h), or NULL */
} worker;

/* One render's read-only inputs. */
typedef struct tile_job {
	const vc_scene *s;
	const vc_framebuffer *fb;
	int fb_x, fb_y;       /* the image pixel at fb's first: 0, 0 for the
	                         whole picture, else a rectangle's corner */
	cam_basis cam;
	vc_schedule schedule;
	vc_policy_fn policy;
	void *policy_ctx;
	int tile;
	bool eye_inside;      /* whether the eye is inside the solid */
	bool eye_in_positive; /* ... or inside one of its positive primitives */
	const prune_ctx *prune;
	bool certify;         /* exact doubling may take neighbours' faces */
	int sweeps;           /* correction sweeps after the levels */
	bool quadratic;       /* second-degree colour interpolation */
	aa_params aa;         /* the pass after the pyramid (aa.h) */
	const volatile sig_atomic_t *stop;  /* vc_render_options.stop */
} tile_job;

/* How far past a square's pixels' rays the pyramid's trees and block
 * proofs reach: as far as its anti-aliasing samples (aa_margin()), when
 * the pyramid proves blocks and the pass below the pixel will want its
 * proofs, so that it takes them as its own. */
static inline double tile_margin(const tile_job *job)
{
	return job->certify && !job->policy && !job->aa.uniform
	               ? aa_margin(&job->aa)
	               : 0;
}

/* Where image pixel (x, y) is in job->fb. */
static inline size_t tile_pixel(const tile_job *job, int x, int y)
{
	return (size_t)(y - job->fb_y) * (size_t)job->fb->width +
	       (size_t)(x - job->fb_x);
}

/* Renders the tile at (x0, y0) of size w x h with its own doubling
 * pyramid; false when job->stop was raised part way (the tile partly
 * written, its pyramid not fit for aa_tile()). */
bool dbl_tile(const tile_job *job, worker *wk, int x0, int y0, int w, int h);

#endif
