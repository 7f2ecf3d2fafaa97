/*
 * aa.c - anti-aliasing by doubling below the pixel (vecino(1), --aa).
 *
 * Samples.  With --aa N, pixel (x, y) has the N x N sample positions
 * x - 1/2 + (i + 1/2) / N (and likewise in y), i = 0 .. N - 1, in the
 * coordinates of cam_ray(), where the pixel's own ray is at (x, y).
 *
 * Which pixels keep their one ray.  A pixel keeps it when a certificate
 * (prune.h) proves that every ray of the closed square of its samples,
 * [x - h, x + h]^2 with h = 1/2 - 1/(2N), hits one surface from one side
 * with nothing in front, or misses everything (a pinhole camera's
 * directions are affine in the image, so the four corner rays decide the
 * whole square; a wider square is not needed for nothing the N x N grid
 * sees to be lost, and fails beside more edges), and its eight
 * neighbours on that surface agree with it on lit lights, on what
 * secondary rays saw, and on colour within the threshold.  A miss the
 * certificate cannot prove is tried by branch and bound (aa_miss.h),
 * on a rectangle of pixels, or a pixel's square of more than 4 x 4
 * samples (on fewer, the traces it would spare cost about as much);
 * background beside a hit tries neither before its square's corner
 * samples miss (its square mostly holds that edge).  The proofs
 * are tried on the tile's 16 x 16 squares, then 4 x 4, then per pixel,
 * each on its own pruned tree, so a face costs one proof, not one per
 * pixel (a square's tree and proof are the pyramid's where it pruned and
 * proved that square over its samples' footprint, tile_margin()); a
 * background pixel's proof first tries the lone background after it in
 * its 4 x 4 square with it, at about one pixel's price.  Where the
 * certificate cannot follow a face, the rule
 * decides instead: a surface pixel whose eight neighbours all hit its
 * surface from its side, with its lights, secondary rays and colour,
 * keeps its ray, unless a primitive of an object (a material) none of
 * those nine rays hit can meet its square (a thin pole standing in front
 * of the face).  That is not a proof: a sliver of an object they saw can
 * hide in such a pixel; --aa-strict keeps only proved pixels.  Unproved
 * background is always subdivided.
 *
 * Doubling below the pixel.  Any other pixel is a square of N x N
 * samples, solved as the pyramid solves a tile: its four corner samples
 * are traced exactly; where they show one surface from one side (or all
 * miss) a certificate over the square's sample rectangle is tried; a
 * proved square whose corners also agree on lights, secondary rays and
 * colour takes its other samples' colours bilinearly from its corners,
 * without rays; a proved square that does not computes each sample on
 * the proved surface (one root, no inclusion test); any other square is
 * split in four, down to single samples.  So every sample of the uniform
 * N x N grid in a subdivided pixel is traced, or lies in a square proved
 * to hold one surface: no solid, hole or sliver there that the grid
 * would see is lost (nor anywhere with --aa-strict).  Shading
 * inside a proved square is decided by its corners, so a shadow narrower
 * than the square's corners' spacing can be lost there (documented).
 *
 * The neighbours of a tile's border pixels lie in other tiles, which
 * other threads render: the pass traces its own one-pixel ring around
 * the tile (the apron), so that every decision depends on the tile's
 * place alone and the bytes on no thread count.
 *
 * Filters.  Box: the mean of the pixel's samples.  Tent: weights
 * (1 - |dx|)(1 - |dy|) over the samples within one pixel of the centre
 * (support 2 x 2 pixels), a pixel that kept one ray counting as N x N
 * samples of its colour.
 */
#include <math.h>
#include <string.h>

#include "aa.h"
#include "aa_miss.h"
#include "secondary.h"
#include "tile.h"
#include "vec.h"

/* The largest tree a proof is tried on, as for the pyramid's, and the
 * nodes of the pool of pruned trees at most. */
#define AA_PROOF_MAX_NODES 64
#define AA_POOL_MAX (1 << 18)

/* A square's state in the sample grid. */
enum { S_NONE, S_RAY, S_LERP };

typedef struct sample {
	float rgb[3], a;
	int32_t id;
	uint8_t side, state;
	uint32_t lit;
	uint64_t sec;
} sample;

/* What a proof settled: a surface with its root, side and owner, or a
 * miss (surf -1). */
typedef struct proof {
	int32_t surf, owner;
	uint8_t side, root;
} proof;

/* One ray's result, for the ring and the tile's own pixels. */
typedef struct onepx {
	float rgb[3], srgb[3];
	int32_t id;
	uint8_t side, valid, proved;
	uint8_t traced;      /* a ring pixel's ray is traced when needed */
	uint8_t encoded;     /* srgb holds rgb encoded (when needed) */
	uint8_t kept;        /* a box-filtered pixel keeps its one ray: emit
	                        takes its colour (nothing accumulated) */
	uint32_t lit;
	uint64_t sec;
	proof pf;
} onepx;

struct aa_scratch {
	aa_params p;
	int cap_side;          /* the region's side: tile + 2 */
	onepx *px;             /* the region, row-major */
	float *out;            /* per region pixel: box rgba, or 9 tent rgba */
	sample *grid;          /* one pixel's N x N samples */
	float wt[3][VC_AA_MAX];/* tent weight of sample i seen from offset o */
	float wsum[3];         /* their sums over i */
	ptree ttree, pool;     /* the ring-wide tile tree; a sub-tile's and a
	                          block's trees */
	ptree pxtree;          /* one pixel's tree, for the guard */
	uint64_t subdivided, samples, traced, interpolated, proofs, proved;
	uint64_t apron;
};

/* The anti-aliasing options of opt, checked: VC_ERR_RANGE for a count
 * that is not 0 or a power of two up to VC_AA_MAX, a threshold that is
 * negative or not finite, or no such filter. */
vc_status aa_setup(const vc_scene *s, const vc_render_options *opt,
                          aa_params *p)
{
	int n = opt->aa <= 1 ? 1 : opt->aa;
	if (opt->aa < 0 || n > VC_AA_MAX || (n & (n - 1)) != 0 ||
	    !(opt->aa_threshold >= 0) || !isfinite(opt->aa_threshold) ||
	    (opt->aa_filter != VC_FILTER_BOX && opt->aa_filter != VC_FILTER_TENT))
		return VC_ERR_RANGE;
	p->n = n;
	p->threshold = (float)opt->aa_threshold;
	p->filter = opt->aa_filter;
	p->uniform = opt->aa_uniform != 0;
	p->strict = opt->aa_strict != 0;
	p->transparent = opt->transparent < 0 ? s->transparent
	                                      : opt->transparent != 0;
	return VC_OK;
}

bool aa_wanted(const aa_params *p)
{
	return p->n > 1 || p->transparent;
}

double aa_margin(const aa_params *p)
{
	return p->n > 1 ? 0.5 - 0.5 / p->n : 0;
}

static size_t out_floats(const aa_params *p)
{
	return p->filter == VC_FILTER_TENT ? 36 : 4;
}

void aa_scratch_free(const vc_scene *s, struct aa_scratch *a)
{
	if (!a)
		return;
	size_t np = (size_t)a->cap_side * (size_t)a->cap_side;
	vc__free(s, a->px, sizeof(onepx) * np);
	vc__free(s, a->out, sizeof(float) * out_floats(&a->p) * np);
	vc__free(s, a->grid, sizeof(sample) * (size_t)a->p.n * (size_t)a->p.n);
	ptree_free(s, &a->ttree);
	ptree_free(s, &a->pool);
	ptree_free(s, &a->pxtree);
	vc__free(s, a, sizeof *a);
}

struct aa_scratch *aa_scratch_new(const vc_scene *s, const aa_params *p,
                                  int tile)
{
	struct aa_scratch *a = vc__alloc(s, sizeof *a);
	if (!a)
		return NULL;
	memset(a, 0, sizeof *a);
	a->p = *p;
	a->cap_side = tile + 2;
	size_t np = (size_t)a->cap_side * (size_t)a->cap_side;
	a->px = vc__alloc(s, sizeof(onepx) * np);
	a->out = vc__alloc(s, sizeof(float) * out_floats(p) * np);
	a->grid = vc__alloc(s, sizeof(sample) * (size_t)p->n * (size_t)p->n);
	/* a sub-tile's tree and one block's at a time, each at most the
	 * tile's, within reason (a region that does not fit walks its
	 * parent's tree, as the pyramid's do) */
	int32_t pool = s->nnodes < AA_POOL_MAX / 2 ? 2 * s->nnodes : AA_POOL_MAX;
	/* the guard's pixel tree: a larger tree than that walks on, and its
	 * pixels are subdivided */
	int32_t px = s->nnodes < AA_POOL_MAX ? s->nnodes : AA_POOL_MAX;
	bool ok = ptree_alloc(s, &a->ttree, s->nnodes) &&
	          ptree_alloc(s, &a->pool, pool > 0 ? pool : 1) &&
	          ptree_alloc(s, &a->pxtree, px > 0 ? px : 1);
	if (!ok || !a->px || !a->out || !a->grid) {
		aa_scratch_free(s, a);
		return NULL;
	}
	/* tent weights: sample i of a pixel at offset o - 1 from the
	 * filtered pixel's centre */
	for (int o = 0; o < 3; o++) {
		a->wsum[o] = 0;
		for (int i = 0; i < p->n; i++) {
			double dx = (i + 0.5) / p->n - 0.5 + (o - 1);
			double w = 1 - fabs(dx);
			a->wt[o][i] = w > 0 ? (float)w : 0;
			a->wsum[o] += a->wt[o][i];
		}
	}
	return a;
}

void aa_reset(struct aa_scratch *a)
{
	if (!a)
		return;
	a->subdivided = a->samples = a->traced = a->interpolated = 0;
	a->proofs = a->proved = a->apron = 0;
}

void aa_stats_add(const struct aa_scratch *a, vc_stats *st)
{
	if (!a)
		return;
	st->aa_subdivided += a->subdivided;
	st->aa_samples += a->samples;
	st->aa_traced += a->traced;
	st->aa_interpolated += a->interpolated;
	st->aa_proofs += a->proofs;
	st->aa_proved += a->proved;
	st->aa_apron += a->apron;
}

/* sRGB encoding of linear v, for the contrast test (0 to 1). */
static float srgb(float v)
{
	if (!(v > 0))
		return 0;
	if (v >= 1)
		return 1;
	return v <= 0.0031308f ? 12.92f * v
	                       : 1.055f * powf(v, 1 / 2.4f) - 0.055f;
}

static bool contrast(const float a[3], const float b[3], float thr)
{
	for (int c = 0; c < 3; c++)
		if (fabsf(a[c] - b[c]) > thr)
			return true;
	return false;
}

/* Whether linear colours a and b are surely within thr of each other in
 * sRGB, without encoding them: the encoding's slope is at most 12.92, so
 * 13 |a - b| (with room for powf's rounding) bounds their distance. */
static bool surely_near(const float a[3], const float b[3], float thr)
{
	for (int c = 0; c < 3; c++)
		if (!(13.0f * fabsf(a[c] - b[c]) <= thr - 1e-5f))
			return false;
	return true;
}

/* Proofs that keep failing (faces or background the certificate cannot
 * follow) stop being paid for: a sub-tile tries a kind of proof
 * BUDGET_TRIAL times, then only while at least one in BUDGET_RATIO of its
 * tries proved (a pixel's miss proof, about twice a surface proof's
 * price on the paper objects, one in BUDGET_MISS; a run of pixels proved
 * at once counts each).  A choice of work, never of result: what is not
 * proved is traced. */
#define BUDGET_TRIAL 16
#define BUDGET_RATIO 4
#define BUDGET_MISS 2
typedef struct budget {
	int tried, ok;
} budget;

static bool worth(const budget *b, int ratio)
{
	return b->tried < BUDGET_TRIAL || b->ok * ratio >= b->tried;
}

/* The tile being worked on. */
typedef struct pass {
	const tile_job *job;
	worker *wk;
	struct aa_scratch *a;
	int x0, y0, w, h;      /* the tile */
	int rw;                /* the region's row: w + 2 */
	const node *tn;        /* the tree the current pixel's rays walk */
	const int32_t *to;
	int32_t tnn;
	budget alone[2];       /* the current sub-tile's pixel proofs: of
	                          misses, of surfaces */
	budget square[2];      /* and its sample squares' */
	bool failed;           /* the current pixel's own proof was tried on
	                          its surface and side, and failed */
	int bx1, by1;          /* the current block's last pixel */
} pass;

static onepx *region(const pass *ps, int x, int y)
{
	return &ps->a->px[(size_t)(y + 1) * (size_t)ps->rw + (size_t)(x + 1)];
}

/* Shades a hit of the ray o + t d into rgb; returns the lit lights and,
 * through sec, what its secondary rays saw. */
static uint32_t shade_sample(const pass *ps, const double o[3],
                             const double d[3], const csg_hit *hit,
                             int32_t owner, float rgb[3], uint64_t *sec)
{
	const vc_scene *s = ps->job->s;
	worker *wk = ps->wk;
	double p[3], n[3];
	v3_madd(p, o, hit->t, d);
	csg_normal(s, hit, p, n);
	if (owner < 0)
		owner = csg_owner(s, &wk->w, hit, p);
	uint32_t lit = shade_owned(s, &wk->w, &wk->shade, hit, owner, 0, p, n, d,
	                           rgb);
	*sec = wk->shade.optics ? sec_add(s, &wk->w, &wk->shade, hit, owner, p,
	                                  n, d, rgb)
	                        : 0;
	return lit;
}

/* The exact trace of the ray at image point (x, y) on the current tree. */
static bool trace(const pass *ps, double x, double y, float rgb[3],
                  csg_hit *hit, uint32_t *lit, uint64_t *sec)
{
	const tile_job *job = ps->job;
	const vc_scene *s = job->s;
	double o[3], d[3];
	cam_ray(&job->cam, x, y, o, d);
	ps->wk->rays++;
	if (ps->tnn == 0)
		return false;
	csg_use_tree(s, &ps->wk->w, ps->tn, ps->tnn - 1);
	if (!csg_first_hit_primary(s, &ps->wk->w, o, d, s->tol, INFINITY,
	                           job->eye_in_positive, hit))
		return false;
	*lit = shade_sample(ps, o, d, hit, -1, rgb, sec);
	return true;
}

/* Proves the rectangle r one surface (guess surf, side) or all miss
 * (surf < 0) on the current tree; fills *pf on success.  A miss the
 * certificate cannot prove is tried by pieces only where pieces (a part
 * of a pixel's square costs that proof about what the traces it spares
 * cost). */
static bool prove(pass *ps, const prune_rect *r, int32_t surf, uint8_t side,
                  bool pieces, proof *pf)
{
	const tile_job *job = ps->job;
	const vc_scene *s = job->s;
	if (ps->tnn == 0) {
		/* every ray of the region misses */
		pf->surf = -1;
		return surf < 0;
	}
	if (!job->certify || ps->tnn > AA_PROOF_MAX_NODES)
		return false;
	ps->a->proofs++;
	if (surf < 0) {
		pf->surf = -1;
		return prune_certify_block_miss(s, job->prune, &job->cam, ps->tn,
		                                ps->tnn, ps->wk->pscratch, r) ||
		       (pieces &&
		        aa_miss_proved(ps->wk->miss, s, job->prune, &job->cam, ps->tn,
		                       ps->tnn, r));
	}
	/* a sphere or cylinder seen with the solid outside it: its far wall */
	int root = s->surf[surf].kind != SURF_PLANE && side == 2;
	uint8_t got;
	int32_t owner;
	if (!prune_certify_block(s, job->prune, &job->cam, ps->tn, ps->tnn,
	                         ps->wk->pscratch, surf, root, r, &got, &owner))
		return false;
	pf->surf = surf;
	pf->side = got;
	pf->root = (uint8_t)root;
	pf->owner = owner;
	return true;
}

/* The closed rectangle of the samples of pixels [x0, x1] x [y0, y1] of
 * the tile (their centres' rays too): what a proof must settle, for
 * nothing the N x N grid sees to be lost, is no wider. */
static prune_rect footprint(const pass *ps, int x0, int y0, int x1, int y1)
{
	double m = aa_margin(&ps->a->p);
	prune_rect r = { ps->x0 + x0 - m, ps->y0 + y0 - m, ps->x0 + x1 + m,
	                 ps->y0 + y1 + m };
	return r;
}

/* Prunes the tree of [x0, x1] x [y0, y1]'s footprint from parent's into
 * the pool from node base, and makes it current (where the pool is too
 * small, parent's stays current). */
static void use_pruned(pass *ps, const node *pn, const int32_t *po,
                       int32_t pnn, int32_t base, int x0, int y0, int x1,
                       int y1)
{
	struct aa_scratch *a = ps->a;
	ps->tn = pn;
	ps->to = po;
	ps->tnn = pnn;
	if (pnn == 0 || a->pool.cap - base < pnn)
		return;
	ptree t = { a->pool.nodes + base, a->pool.orig + base, 0, pnn };
	prune_rect r = footprint(ps, x0, y0, x1, y1);
	prune_tree(ps->job->prune, pn, po, pnn, &r, ps->wk->pscratch, &t);
	ps->tn = t.nodes;
	ps->to = t.orig;
	ps->tnn = t.n;
}

/* ---- one pixel's samples ----------------------------------------------- */

typedef struct pixel_job {
	pass *ps;
	double x, y;          /* the pixel's image coordinates */
	int n;
	const float *bg;      /* a miss's colour */
	float miss_a;         /* and alpha */
} pixel_job;

static double pos(int i, int n)
{
	return (i + 0.5) / n - 0.5;
}

static void set_miss(const pixel_job *pj, sample *sm)
{
	for (int c = 0; c < 3; c++)
		sm->rgb[c] = pj->bg[c];
	sm->a = pj->miss_a;
	sm->id = -1;
	sm->side = 0;
	sm->lit = 0;
	sm->sec = 0;
}

/* Sample (i, j): on the proved surface of pf (NULL: traced exactly). */
static void eval(pixel_job *pj, int i, int j, const proof *pf)
{
	pass *ps = pj->ps;
	struct aa_scratch *a = ps->a;
	sample *sm = &a->grid[j * pj->n + i];
	if (sm->state != S_NONE)
		return;
	sm->state = S_RAY;
	double x = pj->x + pos(i, pj->n), y = pj->y + pos(j, pj->n);
	if (pf && pf->surf < 0) {
		/* proved background: no ray */
		a->interpolated++;
		sm->state = S_LERP;
		set_miss(pj, sm);
		return;
	}
	a->samples++;
	csg_hit hit;
	if (pf) {
		const vc_scene *s = ps->job->s;
		double o[3], d[3];
		cam_ray(&ps->job->cam, x, y, o, d);
		ps->wk->rays++;
		cand *c = ps->wk->w.cand;
		int32_t nc = csg_surface_cands(s, &ps->wk->w, pf->surf, o, d, s->tol,
		                               INFINITY, c, 0);
		bool plane = s->surf[pf->surf].kind == SURF_PLANE;
		if (plane ? nc >= 1 : nc == 2) {
			hit.t = c[pf->root].t;
			hit.surf = pf->surf;
			hit.side = pf->side;
			sm->lit = shade_sample(ps, o, d, &hit, pf->owner, sm->rgb,
			                       &sm->sec);
			sm->a = 1;
			sm->id = hit.surf;
			sm->side = hit.side;
			return;
		}
		/* the proof says it cannot happen; trace it all the same */
		ps->wk->rays--;
	}
	a->traced++;
	if (trace(ps, x, y, sm->rgb, &hit, &sm->lit, &sm->sec)) {
		sm->a = 1;
		sm->id = hit.surf;
		sm->side = hit.side;
	} else {
		set_miss(pj, sm);
	}
}

static bool same_shading(const pixel_job *pj, const sample *k[4])
{
	float thr = pj->ps->a->p.threshold;
	bool near = true;
	for (int q = 1; q < 4; q++) {
		if (k[q]->id != k[0]->id || k[q]->side != k[0]->side ||
		    k[q]->lit != k[0]->lit || k[q]->sec != k[0]->sec)
			return false;
		for (int r = 0; r < q; r++)
			near = near && surely_near(k[q]->rgb, k[r]->rgb, thr);
	}
	if (near)
		return true;
	float e[4][3];
	for (int q = 0; q < 4; q++)
		for (int c = 0; c < 3; c++)
			e[q][c] = srgb(k[q]->rgb[c]);
	for (int q = 1; q < 4; q++)
		for (int r = 0; r < q; r++)
			if (contrast(e[q], e[r], thr))
				return false;
	return true;
}

/* A pixel's square of samples is tried by pieces only past this side:
 * at --aa 4 the branch and bound (about 40,000 instructions on ansi)
 * costs what the 12 traces it would spare cost, and fails one time in
 * six; at --aa 8 it spares 60. */
#define PIECES_MIN_SIDE 4

/* The square of m x m samples from (i0, j0); pf: a proof that holds for
 * it (NULL: none yet). */
static void solve(pixel_job *pj, int i0, int j0, int m, const proof *pf)
{
	pass *ps = pj->ps;
	struct aa_scratch *a = ps->a;
	int n = pj->n, i1 = i0 + m - 1, j1 = j0 + m - 1;
	eval(pj, i0, j0, pf);
	eval(pj, i1, j0, pf);
	eval(pj, i0, j1, pf);
	eval(pj, i1, j1, pf);
	if (m <= 2)
		return;
	const sample *k[4] = { &a->grid[j0 * n + i0], &a->grid[j0 * n + i1],
	                       &a->grid[j1 * n + i0], &a->grid[j1 * n + i1] };
	proof own;
	if (!pf && !a->p.uniform) {
		bool one = true;
		for (int q = 1; q < 4; q++)
			one = one && k[q]->id == k[0]->id &&
			      (k[0]->id < 0 || k[q]->side == k[0]->side);
		prune_rect r = { pj->x + pos(i0, n), pj->y + pos(j0, n),
		                 pj->x + pos(i1, n), pj->y + pos(j1, n) };
		budget *b = &ps->square[k[0]->id >= 0];
		/* the whole pixel's square on the surface its own proof failed
		 * on, on the same tree, fails again */
		const onepx *p = region(ps, (int)pj->x - ps->x0, (int)pj->y - ps->y0);
		one = one && !(m == n && ps->failed && k[0]->id == p->id &&
		               (p->id < 0 || k[0]->side == p->side));
		if (one && (ps->tnn == 0 || worth(b, BUDGET_RATIO))) {
			b->tried += ps->tnn > 0;
			if (prove(ps, &r, k[0]->id, k[0]->side,
			          m == n && m > PIECES_MIN_SIDE, &own)) {
				pf = &own;
				b->ok += ps->tnn > 0;
			}
		}
	}
	if (pf && same_shading(pj, k)) {
		for (int j = j0; j <= j1; j++)
			for (int i = i0; i <= i1; i++) {
				sample *sm = &a->grid[j * n + i];
				if (sm->state != S_NONE)
					continue;
				float u = (float)(i - i0) / (float)(m - 1);
				float v = (float)(j - j0) / (float)(m - 1);
				for (int c = 0; c < 3; c++)
					sm->rgb[c] = (1 - v) * ((1 - u) * k[0]->rgb[c] +
					                        u * k[1]->rgb[c]) +
					             v * ((1 - u) * k[2]->rgb[c] +
					                  u * k[3]->rgb[c]);
				sm->a = k[0]->a;
				sm->id = k[0]->id;
				sm->side = k[0]->side;
				sm->lit = k[0]->lit;
				sm->sec = k[0]->sec;
				sm->state = S_LERP;
				a->interpolated++;
			}
		return;
	}
	int h = m / 2;
	solve(pj, i0, j0, h, pf);
	solve(pj, i0 + h, j0, h, pf);
	solve(pj, i0, j0 + h, h, pf);
	solve(pj, i0 + h, j0 + h, h, pf);
}

/* The filter's sums for the region pixel at tile point (x, y), from its
 * samples (grid NULL: its one colour one for all of them). */
static void accumulate(pass *ps, int x, int y, const sample *grid,
                       const float one[4])
{
	struct aa_scratch *a = ps->a;
	int n = a->p.n;
	size_t ri = (size_t)(y + 1) * (size_t)ps->rw + (size_t)(x + 1);
	bool tent = a->p.filter == VC_FILTER_TENT;
	float *out = &a->out[ri * (tent ? 36 : 4)];
	if (!tent) {
		if (!grid) {
			memcpy(out, one, 4 * sizeof *out);
			return;
		}
		double acc[4] = { 0, 0, 0, 0 };
		for (int k = 0; k < n * n; k++) {
			for (int c = 0; c < 3; c++)
				acc[c] += grid[k].rgb[c];
			acc[3] += grid[k].a;
		}
		for (int c = 0; c < 4; c++)
			out[c] = (float)(acc[c] / (n * n));
		return;
	}
	/* for each pixel at offset (ox, oy) - 1 from this one, what this
	 * one's samples give it */
	for (int oy = 0; oy < 3; oy++)
		for (int ox = 0; ox < 3; ox++) {
			float *o = &out[4 * (oy * 3 + ox)];
			if (!grid) {
				float w = a->wsum[2 - ox] * a->wsum[2 - oy];
				for (int c = 0; c < 4; c++)
					o[c] = one[c] * w;
				continue;
			}
			double acc[4] = { 0, 0, 0, 0 };
			for (int j = 0; j < n; j++) {
				float wy = a->wt[2 - oy][j];
				if (wy == 0)
					continue;
				for (int i = 0; i < n; i++) {
					float w = wy * a->wt[2 - ox][i];
					const sample *sm = &grid[j * n + i];
					for (int c = 0; c < 3; c++)
						acc[c] += w * sm->rgb[c];
					acc[3] += w * sm->a;
				}
			}
			for (int c = 0; c < 4; c++)
				o[c] = (float)acc[c];
		}
}

/* The one-ray colour and alpha of a region pixel. */
static void one_colour(const pass *ps, const onepx *p, float one[4])
{
	bool clear = ps->a->p.transparent && p->id < 0;
	for (int c = 0; c < 3; c++)
		one[c] = clear ? 0 : p->rgb[c];
	one[3] = clear ? 0 : 1;
}

/* Region pixel (x, y) keeps its one ray: under the box filter emit
 * reads it as it is, under the tent its neighbours' sums get it. */
static void keep_ray(pass *ps, int x, int y)
{
	onepx *p = region(ps, x, y);
	if (ps->a->p.filter != VC_FILTER_TENT) {
		p->kept = 1;
		return;
	}
	float one[4];
	one_colour(ps, p, one);
	accumulate(ps, x, y, NULL, one);
}

static onepx *region_traced(pass *ps, int x, int y);

/* p's colour sRGB-encoded, for the contrast test, the first time it is
 * asked for (most pixels never are). */
static const float *encoded(onepx *p)
{
	if (!p->encoded)
		for (int c = 0; c < 3; c++)
			p->srgb[c] = srgb(p->rgb[c]);
	p->encoded = 1;
	return p->srgb;
}

/* Whether region pixel q's ray hit a surface bounding a primitive of
 * material m. */
static bool saw_material(const vc_scene *s, const onepx *q, int32_t m)
{
	if (!q->valid || !q->traced || q->id < 0)
		return false;
	for (int32_t i = s->owner_first[q->id]; i < s->owner_first[q->id + 1];
	     i++)
		if (s->prims[s->owners[i]].material == m)
			return true;
	return false;
}

/* The guard of an unproved pixel that its neighbours call uniform:
 * whether each primitive that can meet the rays of region pixel
 * (x, y)'s square (its tree pruned to the square) is of a material, an
 * object, that the ray of the pixel or of a neighbour hit.  Another
 * object none of them saw (a pole thinner than the rays' spacing in
 * front of a face) subdivides the pixel; a solid of an object they saw
 * may still hide in the square (documented; --aa-strict). */
static bool seen_all(pass *ps, int x, int y)
{
	const vc_scene *s = ps->job->s;
	struct aa_scratch *a = ps->a;
	if (ps->tnn == 0)
		return true;
	if (ps->tnn > a->pxtree.cap)
		return false;
	prune_rect r = footprint(ps, x, y, x, y);
	ptree t = { a->pxtree.nodes, a->pxtree.orig, 0, a->pxtree.cap };
	prune_tree(ps->job->prune, ps->tn, ps->to, ps->tnn, &r, ps->wk->pscratch,
	           &t);
	int32_t last = -1;     /* the material last found seen */
	for (int32_t i = 0; i < t.n; i++) {
		if (t.nodes[i].op != N_LEAF)
			continue;
		int32_t m = s->prims[t.nodes[i].left].material;
		bool any = m == last;
		for (int dy = -1; dy <= 1 && !any; dy++)
			for (int dx = -1; dx <= 1 && !any; dx++) {
				int nx = x + dx, ny = y + dy;
				any = nx >= -1 && ny >= -1 && nx <= ps->w && ny <= ps->h &&
				      saw_material(s, region(ps, nx, ny), m);
			}
		if (!any)
			return false;
		last = m;
	}
	return true;
}

/* Whether region pixel (x, y) keeps its one ray.  Proved background is
 * all background, whatever its neighbours.  A proved surface pixel keeps
 * it when its neighbours on that surface agree with it on lights,
 * secondary rays and colour; an unproved one (a face the certificate
 * cannot follow) when all its neighbours do, the guard above holds, and
 * --aa-strict is off.  Unproved background is subdivided: a solid
 * thinner than the rays' spacing would hide there. */
static bool keeps(pass *ps, int x, int y)
{
	onepx *p = region(ps, x, y);
	if (ps->a->p.uniform || (!p->proved && (ps->a->p.strict || p->id < 0)))
		return false;
	if (p->proved && p->id < 0)
		return true;
	/* the tile's neighbours first: the ring's rays are traced only when
	 * they still decide (a pixel off the tile's border has none) */
	static const int8_t ndx[8] = { -1, 0, 1, -1, 1, -1, 0, 1 };
	static const int8_t ndy[8] = { -1, -1, -1, 0, 0, 1, 1, 1 };
	bool inner = x > 0 && y > 0 && x < ps->w - 1 && y < ps->h - 1;
	for (int pass_ring = 0; pass_ring < (inner ? 1 : 2); pass_ring++)
		for (int k = 0; k < 8; k++) {
			int nx = x + ndx[k], ny = y + ndy[k];
			bool ring = nx < 0 || ny < 0 || nx >= ps->w || ny >= ps->h;
			if (ring != (pass_ring == 1))
				continue;
			if (nx < -1 || ny < -1 || nx > ps->w || ny > ps->h) {
				/* beyond a ring pixel's region: unknown */
				if (p->proved)
					continue;
				return false;
			}
			onepx *q = region(ps, nx, ny);
			if (!q->valid)
				continue;
			if (ring)
				q = region_traced(ps, nx, ny);
			if (q->id != p->id || q->side != p->side) {
				/* a proved square holds one surface whatever its
				 * neighbours; an unproved one may hold the edge
				 * between them */
				if (p->proved)
					continue;
				return false;
			}
			if (q->lit != p->lit || q->sec != p->sec ||
			    (!surely_near(q->rgb, p->rgb, ps->a->p.threshold) &&
			     contrast(encoded(q), encoded(p), ps->a->p.threshold)))
				return false;
		}
	if (!p->proved && !seen_all(ps, x, y))
		return false;
	return true;
}

/* Whether every pixel of the tile's block [x0, x1] x [y0, y1] keeps its
 * ray, decided for the block at once: each proved background, or each
 * proved on one surface and side, and every pixel of the block and its ring on that surface and
 * side with the same lights and secondary rays, and colours in a range
 * within the threshold.  Then keeps() says yes for each pixel
 * (it asks no more of the neighbours it compares, and skips the others);
 * false leaves the pixels to keeps(). */
static bool block_keeps(pass *ps, int x0, int y0, int x1, int y1)
{
	const onepx *f = region(ps, x0, y0);
	if (ps->a->p.uniform || !f->proved)
		return false;
	if (f->id < 0) {
		/* proved background keeps its ray whatever its neighbours */
		for (int y = y0; y <= y1; y++)
			for (int x = x0; x <= x1; x++)
				if (!region(ps, x, y)->proved || region(ps, x, y)->id >= 0)
					return false;
		return true;
	}
	float lo[3], hi[3];
	memcpy(lo, f->rgb, sizeof lo);
	memcpy(hi, f->rgb, sizeof hi);
	/* the block's own pixels and its ring's inside the tile first, then
	 * the ring's outside it, traced only when the rest agree */
	for (int outer = 0; outer < 2; outer++)
		for (int y = y0 - 1; y <= y1 + 1; y++)
			for (int x = x0 - 1; x <= x1 + 1; x++) {
				bool ring = x < 0 || y < 0 || x >= ps->w || y >= ps->h;
				if (ring != (outer == 1))
					continue;
				bool own = x >= x0 && x <= x1 && y >= y0 && y <= y1;
				const onepx *q = region(ps, x, y);
				if (!q->valid)
					continue;
				if (ring)
					q = region_traced(ps, x, y);
				if (own && (!q->proved || q->pf.surf != f->pf.surf))
					return false;
				if (q->id != f->id || q->side != f->side) {
					if (own)
						return false;
					continue;
				}
				if (q->lit != f->lit || q->sec != f->sec)
					return false;
				for (int c = 0; c < 3; c++) {
					lo[c] = q->rgb[c] < lo[c] ? q->rgb[c] : lo[c];
					hi[c] = q->rgb[c] > hi[c] ? q->rgb[c] : hi[c];
				}
			}
	float thr = ps->a->p.threshold;
	if (surely_near(lo, hi, thr))
		return true;
	/* the encoding is monotonic: no two colours within [lo, hi] are
	 * further apart in sRGB than its ends (with room for powf's
	 * rounding) */
	for (int c = 0; c < 3; c++)
		if (!(srgb(hi[c]) - srgb(lo[c]) <= thr - 1e-5f))
			return false;
	return true;
}

/* Tries to prove the tile pixels [x0, x1] x [y0, y1] (clipped) one
 * surface, when their rays all saw it, on the current tree; known: the
 * pyramid's proof of that square over the same footprint on the same
 * tree, when it found one (the same certificate: the same answer). */
static bool prove_pixels(pass *ps, int x0, int y0, int x1, int y1,
                         const sub_tree *known)
{
	const onepx *f = region(ps, x0, y0);
	for (int y = y0; y <= y1; y++)
		for (int x = x0; x <= x1; x++) {
			const onepx *q = region(ps, x, y);
			if (q->proved || !q->valid || q->id != f->id ||
			    (f->id >= 0 && q->side != f->side))
				return false;
		}
	prune_rect r = footprint(ps, x0, y0, x1, y1);
	proof pf;
	if (known && known->proved) {
		pf.surf = known->surf;
		pf.side = known->side;
		pf.root = known->root;
		pf.owner = known->owner;
	} else if (!prove(ps, &r, f->id, f->side, true, &pf)) {
		return false;
	}
	for (int y = y0; y <= y1; y++)
		for (int x = x0; x <= x1; x++) {
			onepx *q = region(ps, x, y);
			q->proved = 1;
			q->pf = pf;
			ps->a->proved++;
		}
	return true;
}

/* Whether a ray of a neighbour of region pixel (x, y) traced so far hit
 * something. */
static bool beside_hit(const pass *ps, int x, int y)
{
	for (int dy = -1; dy <= 1; dy++)
		for (int dx = -1; dx <= 1; dx++) {
			int nx = x + dx, ny = y + dy;
			if (nx < -1 || ny < -1 || nx > ps->w || ny > ps->h)
				continue;
			const onepx *q = region(ps, nx, ny);
			if (q->valid && q->traced && q->id >= 0)
				return true;
		}
	return false;
}

/* Whether region pixel (x, y) is background that a run of pixels'
 * miss proof may take: unproved, and no ray beside it hit. */
static bool lone_miss(const pass *ps, int x, int y)
{
	const onepx *q = region(ps, x, y);
	return q->valid && !q->proved && q->id < 0 && !beside_hit(ps, x, y);
}

/* The pixels from (x, y) to the right and down, within the block, that a
 * pixel's miss proof can take with it: the widest such run of its row,
 * and the rows below it while they hold that run too.  One proof over
 * them costs about what one pixel's does. */
static void lone_misses(const pass *ps, int x, int y, int *x1, int *y1)
{
	*x1 = x;
	while (*x1 < ps->bx1 && lone_miss(ps, *x1 + 1, y))
		++*x1;
	for (*y1 = y; *y1 < ps->by1; ++*y1)
		for (int i = x; i <= *x1; i++)
			if (!lone_miss(ps, i, *y1 + 1))
				return;
}

/* A pixel's own proof, on its own ray's surface: where an edge crosses
 * the pixel it fails, beside one it is what spares the pixel its
 * samples (within the sub-tile's budget: an unproved pixel takes all its
 * samples).  Background takes the lone background after it along. */
static void prove_alone(pass *ps, int x, int y)
{
	if (region(ps, x, y)->proved || ps->a->p.uniform)
		return;
	int k = region(ps, x, y)->id >= 0;
	/* background beside a hit: its square mostly holds that edge, and
	 * the miss proofs pay for most of their work before they fail; the
	 * square's proof waits for its corner samples to miss (solve) */
	if (!k && beside_hit(ps, x, y))
		return;
	if (!worth(&ps->alone[k], k ? BUDGET_RATIO : BUDGET_MISS))
		return;
	budget *b = &ps->alone[k];
	int x1 = x, y1 = y;
	if (!k)
		lone_misses(ps, x, y, &x1, &y1);
	bool ok = false;
	if (x1 > x || y1 > y) {
		b->tried++;
		ok = prove_pixels(ps, x, y, x1, y1, NULL);
		b->ok += ok ? (x1 - x + 1) * (y1 - y + 1) : 0;
	}
	if (!ok) {
		b->tried++;
		ok = prove_pixels(ps, x, y, x, y, NULL);
		b->ok += ok;
	}
	ps->failed = !ok;
}

/* Decides and computes region pixel (x, y) on the current tree. */
static void do_pixel(pass *ps, int x, int y)
{
	struct aa_scratch *a = ps->a;
	onepx *p = region(ps, x, y);
	ps->failed = false;
	bool keep = keeps(ps, x, y);
	if (!keep && !p->proved) {
		/* a proof spares a pixel beside an edge its samples, and gives
		 * those of one it does not spare their surface */
		prove_alone(ps, x, y);
		keep = p->proved && keeps(ps, x, y);
	}
	if (keep) {
		keep_ray(ps, x, y);
		return;
	}
	a->subdivided++;
	int n = a->p.n;
	memset(a->grid, 0, sizeof(sample) * (size_t)n * (size_t)n);
	static const float none[3] = { 0, 0, 0 };
	pixel_job pj = { ps, ps->x0 + x, ps->y0 + y, n,
	                 a->p.transparent ? none : ps->job->s->background,
	                 a->p.transparent ? 0.0f : 1.0f };
	solve(&pj, 0, 0, n, p->proved ? &p->pf : NULL);
	accumulate(ps, x, y, a->grid, NULL);
}

/* A ring pixel's ray, traced the first time it is asked for (on the
 * ring-wide tree): beside proved background and unproved pixels nobody
 * asks. */
static onepx *region_traced(pass *ps, int x, int y)
{
	onepx *p = region(ps, x, y);
	if (!p->valid || p->traced)
		return p;
	const node *tn = ps->tn;
	const int32_t *to = ps->to;
	int32_t tnn = ps->tnn;
	ps->tn = ps->a->ttree.nodes;
	ps->to = ps->a->ttree.orig;
	ps->tnn = ps->a->ttree.n;
	csg_hit hit;
	ps->a->apron++;
	if (trace(ps, ps->x0 + x, ps->y0 + y, p->rgb, &hit, &p->lit, &p->sec)) {
		p->id = hit.surf;
		p->side = hit.side;
	} else {
		memcpy(p->rgb, ps->job->s->background, sizeof p->rgb);
		p->id = -1;
		p->side = 0;
		p->lit = 0;
		p->sec = 0;
	}
	p->traced = 1;
	ps->tn = tn;
	ps->to = to;
	ps->tnn = tnn;
	return p;
}

/* The one-ray results of the tile (the pyramid's) and of its ring. */
static void gather(pass *ps)
{
	const tile_job *job = ps->job;
	const worker *wk = ps->wk;
	/* an empty tile tree: dbl_tile wrote background without filling its
	 * pyramid */
	bool empty = wk->ttree.n == 0;
	for (int y = -1; y <= ps->h; y++)
		for (int x = -1; x <= ps->w; x++) {
			onepx *p = region(ps, x, y);
			int gx = ps->x0 + x, gy = ps->y0 + y;
			memset(p, 0, sizeof *p);
			p->valid = gx >= 0 && gy >= 0 && gx < job->s->width &&
			           gy < job->s->height;
			if (!p->valid)
				continue;
			bool inside = x >= 0 && y >= 0 && x < ps->w && y < ps->h;
			p->traced = inside;
			if (!inside)
				continue;
			if (empty) {
				memcpy(p->rgb, job->s->background, sizeof p->rgb);
				p->id = -1;
			} else {
				int li = y * ps->w + x;
				memcpy(p->rgb, &job->fb->rgba[4 * tile_pixel(job, gx, gy)],
				       sizeof p->rgb);
				p->id = wk->id[li];
				p->side = wk->side[li];
				p->lit = wk->lit[li];
				p->sec = wk->sec ? wk->sec[li] : 0;
			}
		}
}

/* The filtered colour of tile pixel (x, y) into fb. */
static void emit(const pass *ps, int x, int y)
{
	const struct aa_scratch *a = ps->a;
	float v[4] = { 0, 0, 0, 0 };
	if (a->p.filter != VC_FILTER_TENT) {
		const onepx *p = region(ps, x, y);
		if (p->kept)
			one_colour(ps, p, v);
		else
			memcpy(v, &a->out[4 * ((size_t)(y + 1) * (size_t)ps->rw +
			                       (size_t)(x + 1))],
			       sizeof v);
	} else {
		double acc[4] = { 0, 0, 0, 0 }, wsum = 0;
		for (int oy = 0; oy < 3; oy++)
			for (int ox = 0; ox < 3; ox++) {
				int qx = x + ox - 1, qy = y + oy - 1;
				if (!region(ps, qx, qy)->valid)
					continue;
				/* q sees this pixel at offset -(ox - 1): its slot
				 * (2 - ox, 2 - oy) */
				size_t ri = (size_t)(qy + 1) * (size_t)ps->rw + (size_t)(qx + 1);
				const float *o = &a->out[ri * 36 + 4 * ((2 - oy) * 3 + (2 - ox))];
				for (int c = 0; c < 4; c++)
					acc[c] += o[c];
				wsum += (double)a->wsum[2 - ox] * a->wsum[2 - oy];
			}
		for (int c = 0; c < 4; c++)
			v[c] = (float)(acc[c] / wsum);
	}
	float *px = &ps->job->fb->rgba[4 * tile_pixel(ps->job, ps->x0 + x,
	                                             ps->y0 + y)];
	for (int c = 0; c < 3; c++)
		px[c] = v[c] > 0 ? (v[c] < VC_COLOR_MAX ? v[c] : VC_COLOR_MAX) : 0;
	px[3] = v[3] > 0 ? (v[3] < 1 ? v[3] : 1) : 0;
}

/* The pyramid's tree and proof of its square of side k at tile point
 * (x, y) (its sub-tiles' or its blocks', t), pruned and proved over the
 * footprint of the square's samples: NULL where the pyramid's reach
 * falls short of them, or it pruned no tree for the tile (an empty
 * tree), or none for that block (n < 0). */
static const sub_tree *pyramid_square(const pass *ps, const sub_tree *t, int k,
                                      int x, int y)
{
	double m = tile_margin(ps->job);
	if (ps->wk->ttree.n == 0 || m == 0 || m != aa_margin(&ps->a->p))
		return NULL;
	const sub_tree *q = &t[y / k * ((ps->w + k - 1) / k) + x / k];
	return q->n >= 0 ? q : NULL;
}

/* Makes the pyramid's tree of a square current when it has one (the
 * tree pruned as aa's would be), else prunes one (use_pruned). */
static void use_square(pass *ps, const sub_tree *q, const node *pn,
                       const int32_t *po, int32_t pnn, int32_t base, int x0,
                       int y0, int x1, int y1)
{
	if (!q) {
		use_pruned(ps, pn, po, pnn, base, x0, y0, x1, y1);
		return;
	}
	ps->tn = q->nodes;
	ps->to = q->orig;
	ps->tnn = q->n;
}

/* Each 16 x 16 sub-tile, then each 4 x 4 block of it, then each pixel:
 * the proofs, then the pixels' samples, on the block's tree. */
static void tile_pixels(pass *ps)
{
	struct aa_scratch *a = ps->a;
	for (int sy = 0; sy < ps->h; sy += SUB_TILE)
		for (int sx = 0; sx < ps->w; sx += SUB_TILE) {
			int ex = sx + SUB_TILE < ps->w ? sx + SUB_TILE - 1 : ps->w - 1;
			int ey = sy + SUB_TILE < ps->h ? sy + SUB_TILE - 1 : ps->h - 1;
			const sub_tree *sq = pyramid_square(ps, ps->wk->sub, SUB_TILE, sx,
			                                    sy);
			use_square(ps, sq, a->ttree.nodes, a->ttree.orig, a->ttree.n, 0,
			           sx, sy, ex, ey);
			const node *sn = ps->tn;
			const int32_t *so = ps->to;
			int32_t snn = ps->tnn;
			memset(ps->alone, 0, sizeof ps->alone);
			memset(ps->square, 0, sizeof ps->square);
			if (!a->p.uniform)
				prove_pixels(ps, sx, sy, ex, ey, sq);
			for (int by = sy; by <= ey; by += BLOCK)
				for (int bx = sx; bx <= ex; bx += BLOCK) {
					int fx = bx + BLOCK - 1 < ex ? bx + BLOCK - 1 : ex;
					int fy = by + BLOCK - 1 < ey ? by + BLOCK - 1 : ey;
					/* after the sub-tile's tree when it is in the pool */
					int32_t base = sn == a->pool.nodes ? snn : 0;
					ps->bx1 = fx;
					ps->by1 = fy;
					const sub_tree *bq = pyramid_square(ps, ps->wk->blk, BLOCK,
					                                    bx, by);
					use_square(ps, bq, sn, so, snn, base, bx, by, fx, fy);
					if (!a->p.uniform && !region(ps, bx, by)->proved)
						prove_pixels(ps, bx, by, fx, fy, bq);
					bool all = block_keeps(ps, bx, by, fx, fy);
					for (int y = by; y <= fy; y++)
						for (int x = bx; x <= fx; x++) {
							if (all)
								keep_ray(ps, x, y);
							else
								do_pixel(ps, x, y);
						}
				}
		}
}

/* The ring's pixels, for the tent filter, on the ring-wide tree. */
static void ring_pixels(pass *ps)
{
	ps->tn = ps->a->ttree.nodes;
	ps->to = ps->a->ttree.orig;
	ps->tnn = ps->a->ttree.n;
	memset(ps->alone, 0, sizeof ps->alone);
	memset(ps->square, 0, sizeof ps->square);
	for (int y = -1; y <= ps->h; y++)
		for (int x = -1; x <= ps->w; x++) {
			bool inside = x >= 0 && y >= 0 && x < ps->w && y < ps->h;
			if (inside || !region_traced(ps, x, y)->valid)
				continue;
			ps->bx1 = x;
			ps->by1 = y;
			do_pixel(ps, x, y);
		}
}

/* With a transparent background and no samples: misses get alpha 0. */
static void clear_misses(const pass *ps)
{
	for (int y = 0; y < ps->h; y++)
		for (int x = 0; x < ps->w; x++)
			if (region(ps, x, y)->id < 0) {
				float *px = &ps->job->fb->rgba[4 * tile_pixel(
				        ps->job, ps->x0 + x, ps->y0 + y)];
				px[0] = px[1] = px[2] = px[3] = 0;
			}
}

void aa_tile(const tile_job *job, worker *wk, int x0, int y0, int w, int h)
{
	struct aa_scratch *a = wk->aa;
	if (!a)
		return;
	pass ps = { job, wk, a, x0, y0, w, h, w + 2, NULL, NULL, 0, { { 0, 0 } },
	            { { 0, 0 } }, false, 0, 0 };
	/* the tree of every ray of the tile's pixels and of its ring */
	prune_rect r = { x0 - 1.5, y0 - 1.5, x0 + w + 0.5, y0 + h + 0.5 };
	prune_tree(job->prune, job->s->nodes, NULL, job->s->nnodes, &r,
	           wk->pscratch, &a->ttree);
	ps.tn = a->ttree.nodes;
	ps.to = a->ttree.orig;
	ps.tnn = a->ttree.n;
	gather(&ps);
	if (a->p.n <= 1) {
		clear_misses(&ps);
	} else {
		tile_pixels(&ps);
		if (a->p.filter == VC_FILTER_TENT)
			ring_pixels(&ps);
		for (int y = 0; y < h; y++)
			for (int x = 0; x < w; x++)
				emit(&ps, x, y);
	}
	csg_use_tree(job->s, &wk->w, NULL, 0);
}
