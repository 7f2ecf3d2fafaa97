/*
 * doubling.c - successive doubling within one tile (PAPER.md sections
 * 4-8).
 *
 * Lattice.  With k levels (x + y + z + w of the schedule), the coarse
 * points of a w x h tile are the columns C(2^k) = { multiples of 2^k
 * below w } u { w - 1 } times the rows R(2^k) likewise: the last row and
 * column are always coarse, so any size works.  Halving the stride from
 * 2h to h adds the columns N(h) = { odd multiples of h } \ { w - 1 } (and
 * rows likewise); then
 *   step 1 computes N_c(h) x N_r(h) from the four diagonal neighbours,
 *   step 2 computes N_c(h) x R(2h) and C(2h) x N_r(h) from the four cross
 *          neighbours,
 * where a neighbour coordinate past the last row or column is clamped to
 * it, and a neighbour not computed by an earlier step is left out (at the
 * tile's border, or beside the clamped last row).  Every pixel is computed
 * exactly once, always with its own final pixel ray.
 *
 * Entering: vecindad-inclusion accepts its first boundary candidate only
 * if the ray enters the solid there (leaves it, when the eye is inside a
 * solid); otherwise it re-traces.  The paper accepts any boundary point,
 * which on a convex solid can take the far side of a surface that a
 * neighbour saw from the front; with the rule, a convex solid comes out
 * exact.
 *
 * The guard: once vecindad-inclusion has its point, it looks through the
 * envelopes for a solid no neighbour saw in front of it
 * (csg_first_hit_unknown), which settles the paper's pathological case
 * (Fig. 13-14) at the price of envelope tests and, near other solids, a
 * few surface tests.
 *
 * Background neighbourhoods, a rule the paper does not give: when every
 * neighbour missed, vecindad-inclusion traces the point exactly (it costs
 * envelope tests only when nothing is there, and it cannot skip a small
 * solid); vecindad and interpolation take background.
 *
 * Adaptive interpolation, vecino's fourth algorithm: a point whose
 * neighbours agree on surface, side and lit lights is interpolated, any
 * other is computed by vecindad-inclusion; all-background neighbourhoods
 * are interpolated only at the last levels (see uniform()).  It loses
 * what lies wholly between the points of its first level, as
 * interpolation does, and nothing else.
 *
 * Empty tiles: a tile whose cone of rays meets no leaf envelope is
 * background without a ray, whatever the schedule.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aa_miss.h"
#include "secondary.h"
#include "tile.h"
#include "vec.h"

#define GEN_NONE 0xFF

static void put_pixel(const vc_framebuffer *fb, size_t i, const float rgb[3],
                      double depth, const double n[3], int32_t id)
{
	float *px = &fb->rgba[4 * i];
	px[0] = rgb[0];
	px[1] = rgb[1];
	px[2] = rgb[2];
	px[3] = 1.0f;
	/* A hit farther than a float reaches keeps a finite depth: +inf
	 * means a miss. */
	if (fb->depth)
		fb->depth[i] = id >= 0 && depth > FLT_MAX ? FLT_MAX : (float)depth;
	if (fb->normal) {
		fb->normal[3 * i] = (float)n[0];
		fb->normal[3 * i + 1] = (float)n[1];
		fb->normal[3 * i + 2] = (float)n[2];
	}
	if (fb->id)
		fb->id[i] = id;
}

/* put_pixel's background, for the n pixels from i on. */
static void put_background(const vc_framebuffer *fb, size_t i, int n,
                           const float rgb[3])
{
	float *px = &fb->rgba[4 * i], *depth = fb->depth, *normal = fb->normal;
	int32_t *id = fb->id;
	for (int k = 0; k < n; k++) {
		px[4 * k] = rgb[0];
		px[4 * k + 1] = rgb[1];
		px[4 * k + 2] = rgb[2];
		px[4 * k + 3] = 1.0f;
	}
	for (int k = 0; k < n && depth; k++)
		depth[i + (size_t)k] = INFINITY;
	if (normal)
		memset(&normal[3 * i], 0, sizeof(float) * 3 * (size_t)n);
	for (int k = 0; k < n && id; k++)
		id[i + (size_t)k] = -1;
}

/* Where a point of the tile lives: in the tile's arrays and in fb. */
typedef struct where {
	int li;        /* index in the tile */
	size_t gi;     /* index in the image */
	int x, y;      /* image coordinates */
} where;

/* Background for the n points of a row from tile index li and image
 * index gi on. */
static void store_misses(const tile_job *job, worker *wk, int li, size_t gi,
                         int n)
{
	put_background(job->fb, gi, n, job->s->background);
	for (int k = li; k < li + n; k++) {
		wk->id[k] = -1;
		wk->lit[k] = 0;
		if (wk->sec)
			wk->sec[k] = 0;
	}
	memset(wk->side + li, 0, (size_t)n);
}

static void store_miss(const tile_job *job, worker *wk, const where *at)
{
	store_misses(job, wk, at->li, at->gi, 1);
}

/* Stores a hit whose point p and outward normal n are known, on a face of
 * primitive owner (-1: not known), which the lights in known reach
 * (shade_owned). */
static void store_hit_at(const tile_job *job, worker *wk, const where *at,
                         const double p[3], const double n[3],
                         const double d[3], const csg_hit *hit, int32_t owner,
                         uint32_t known)
{
	float rgb[3];
	if (owner < 0)
		owner = csg_owner(job->s, &wk->w, hit, p);
	wk->lit[at->li] = shade_owned(job->s, &wk->w, &wk->shade, hit, owner,
	                              known, p, n, d, rgb);
	/* reflective and transparent materials: secondary rays, per pixel
	 * whatever settled its hit, so exact doubling stays exact */
	if (wk->sec)
		wk->sec[at->li] = sec_add(job->s, &wk->w, &wk->shade, hit, owner, p,
		                          n, d, rgb);
	put_pixel(job->fb, at->gi, rgb, hit->t, n, hit->surf);
	wk->id[at->li] = hit->surf;
	wk->side[at->li] = hit->side;
}

static void store_hit(const tile_job *job, worker *wk, const where *at,
                      const double o[3], const double d[3], const csg_hit *hit,
                      int32_t owner, uint32_t known)
{
	double p[3], n[3];
	v3_madd(p, o, hit->t, d);
	csg_normal(job->s, hit, p, n);
	store_hit_at(job, wk, at, p, n, d, hit, owner, known);
}

/* The heavy algorithm for one point, on the tree of its region (set by
 * use_region). */
static void trace_exact(const tile_job *job, worker *wk, const where *at,
                        const double o[3], const double d[3])
{
	csg_hit hit;
	if (csg_first_hit_primary(job->s, &wk->w, o, d, job->s->tol, INFINITY,
	                          job->eye_in_positive, &hit))
		store_hit(job, wk, at, o, d, &hit, -1, 0);
	else
		store_miss(job, wk, at);
	wk->exact[at->li] = 1;
}

/* The distinct surfaces among the neighbours, with the side each was hit
 * from; returns how many. */
static int neighbour_surfaces(const worker *wk, const int *nb, int nn,
                              int32_t surf[4], uint8_t side[4])
{
	int ns = 0;
	for (int i = 0; i < nn; i++) {
		int32_t id = wk->id[nb[i]];
		if (id < 0)
			continue;
		int j = 0;
		while (j < ns && surf[j] != id)
			j++;
		if (j == ns) {
			surf[ns] = id;
			side[ns] = wk->side[nb[i]];
			ns++;
		}
	}
	return ns;
}

/* vecindad-inclusion and vecindad (section 8). */
static void trace_neighbours(const tile_job *job, worker *wk, const where *at,
                             const int *nb, int nn, bool inclusion,
                             vc_level_stats *ls)
{
	const vc_scene *s = job->s;
	double o[3], d[3];
	cam_ray(&job->cam, at->x, at->y, o, d);
	wk->rays++;
	int32_t surf[4];
	uint8_t side[4];
	int ns = neighbour_surfaces(wk, nb, nn, surf, side);
	if (ns == 0) {
		if (inclusion) {
			ls->background_traces++;
			trace_exact(job, wk, at, o, d);
		} else {
			store_miss(job, wk, at);
		}
		return;
	}
	cand *c = wk->w.cand;
	int32_t n = 0;
	for (int i = 0; i < ns; i++)
		n = csg_surface_cands(s, &wk->w, surf[i], o, d, s->tol, INFINITY, c, n);
	csg_hit hit;
	if (inclusion) {
		/* Seen from outside every solid, the first boundary point is
		 * where the ray enters one (from inside, where it leaves): a
		 * first boundary candidate that does the opposite shows that
		 * the true first hit is on a surface no neighbour saw. */
		if (csg_resolve(s, &wk->w, o, d, c, n, &hit)) {
			/* a solid nobody saw, in front of the hit? */
			csg_hit nearer;
			if (csg_first_hit_unknown(s, &wk->w, o, d, s->tol, &hit, surf,
			                          ns, job->eye_in_positive, &nearer)) {
				ls->occluded++;
				hit = nearer;
			}
			double p[3], nr[3];
			v3_madd(p, o, hit.t, d);
			csg_normal(s, &hit, p, nr);
			if ((v3_dot(nr, d) < 0) != job->eye_inside) {
				store_hit_at(job, wk, at, p, nr, d, &hit, -1, 0);
				return;
			}
		}
		/* an accident (section 7, 2.4) */
		ls->retraces++;
		trace_exact(job, wk, at, o, d);
		return;
	}
	/* the nearest point whose normal, oriented as the neighbour saw its
	 * surface, faces the viewer (faces away from an eye inside the
	 * solid, whose rays first leave it) */
	csg_sort_cands(c, n);
	for (int32_t i = 0; i < n; i++) {
		int k = 0;
		while (surf[k] != c[i].surf)
			k++;
		hit.t = c[i].t;
		hit.surf = c[i].surf;
		hit.side = side[k];
		double p[3], g[3];
		v3_madd(p, o, hit.t, d);
		csg_normal(s, &hit, p, g);
		if ((v3_dot(g, d) < 0) != job->eye_inside) {
			store_hit_at(job, wk, at, p, g, d, &hit, -1, 0);
			return;
		}
	}
	store_miss(job, wk, at);
}

/* interpolacion: no ray.  Colour is the mean of the neighbours'; the
 * surface ID is the most common among them (the first on a tie), and
 * depth and normal are averaged over the neighbours that share it. */
static void interpolate(const tile_job *job, worker *wk, const where *at,
                        const int *nb, const size_t *gnb, int nn)
{
	const vc_framebuffer *fb = job->fb;
	int best = 0, best_count = 0;
	for (int i = 0; i < nn; i++) {
		int count = 0;
		for (int j = 0; j < nn; j++)
			count += wk->id[nb[j]] == wk->id[nb[i]];
		if (count > best_count) {
			best = i;
			best_count = count;
		}
	}
	int32_t id = wk->id[nb[best]];
	float rgb[3] = { 0, 0, 0 };
	double depth = 0, n[3] = { 0, 0, 0 };
	for (int i = 0; i < nn; i++) {
		const float *px = &fb->rgba[4 * gnb[i]];
		for (int k = 0; k < 3; k++)
			rgb[k] += px[k] / (float)nn;
		if (wk->id[nb[i]] != id)
			continue;
		if (fb->depth)
			depth += fb->depth[gnb[i]] / best_count;
		if (fb->normal)
			for (int k = 0; k < 3; k++)
				n[k] += fb->normal[3 * gnb[i] + k];
	}
	if (id < 0)
		depth = INFINITY;
	else
		v3_normalize(n);
	put_pixel(fb, at->gi, rgb, depth, n, id);
	wk->id[at->li] = id;
	wk->side[at->li] = wk->side[nb[best]];
	wk->lit[at->li] = wk->lit[nb[best]];
	if (wk->sec)
		wk->sec[at->li] = wk->sec[nb[best]];
}

/* Adaptive interpolation: interpolate where every neighbour saw the same
 * surface from the same side with the same lights, trace with the
 * neighbourhood and inclusion where they disagree.  Where every neighbour
 * missed, interpolate background only when the neighbours are at most
 * ADAPTIVE_BG_SPACING pixels away (a solid hidden between them is then a
 * sliver), and trace farther apart. */
#ifndef ADAPTIVE_BG_SPACING
#define ADAPTIVE_BG_SPACING 2
#endif
/* The rule of reflective and transparent pixels: colour is interpolated
 * only between neighbours whose first secondary rays saw the same
 * surfaces (sec_add's key; always, in a scene that casts none). */
static bool same_seen(const worker *wk, const int *nb, int nn)
{
	if (!wk->sec)
		return true;
	for (int i = 1; i < nn; i++)
		if (wk->sec[nb[i]] != wk->sec[nb[0]])
			return false;
	return true;
}

static bool uniform(const worker *wk, const int *nb, int nn, int h)
{
	if (nn < 2 || (wk->id[nb[0]] < 0 && h > ADAPTIVE_BG_SPACING))
		return false;
	for (int i = 1; i < nn; i++)
		if (wk->id[nb[i]] != wk->id[nb[0]] || wk->side[nb[i]] != wk->side[nb[0]] ||
		    wk->lit[nb[i]] != wk->lit[nb[0]])
			return false;
	return same_seen(wk, nb, nn);
}

static void snapshot(const worker *wk, vc_level_stats *t)
{
	t->surface_tests = wk->w.count.surface_tests;
	t->inclusion_tests = wk->w.count.inclusion_tests;
	t->envelope_tests = wk->w.count.envelope_tests;
	t->shadow_rays = wk->shade.shadow_rays;
}

static void add_since(const worker *wk, const vc_level_stats *t0,
                      vc_level_stats *ls)
{
	ls->surface_tests += wk->w.count.surface_tests - t0->surface_tests;
	ls->inclusion_tests += wk->w.count.inclusion_tests - t0->inclusion_tests;
	ls->envelope_tests += wk->w.count.envelope_tests - t0->envelope_tests;
	ls->shadow_rays += wk->shade.shadow_rays - t0->shadow_rays;
}

/* The tile being built and the step in progress. */
typedef struct pyramid {
	const tile_job *job;
	worker *wk;
	int x0, y0, w, h;
	int alg;              /* VC_ALG_* of the current level */
	int spacing;          /* its neighbours are this many pixels away */
	uint8_t step;         /* gen value written by the current step */
	vc_level_stats *ls;
	int lit_try, lit_ok;  /* one-pixel shadow proofs tried, and proved */
} pyramid;

/* Whether the caller's stop flag is raised: read once a row, so that a
 * stop need not wait for the tile. */
static bool stopped(const pyramid *py)
{
	return py->job->stop && *py->job->stop;
}

static void count_tree(worker *wk, int k, int32_t n)
{
	wk->prune_regions[k]++;
	wk->prune_nodes[k] += (uint64_t)n;
	if ((uint64_t)n > wk->prune_max[k])
		wk->prune_max[k] = (uint64_t)n;
	wk->prune_single[k] += n == 1;
	wk->prune_empty[k] += n == 0;
}

/* Prunes parent's tree for region r into the pool at *used, or, when the
 * pool is full, lets the region walk parent's. */
static void prune_into(const tile_job *job, worker *wk, const node *pn,
                       const int32_t *po, int32_t pnn, const prune_rect *r,
                       int32_t *used, sub_tree *out)
{
	if (wk->pool.cap - *used < pnn) {
		out->nodes = pn;
		out->orig = po;
		out->n = pnn;
		return;
	}
	ptree t = { wk->pool.nodes + *used, wk->pool.orig + *used, 0,
	            wk->pool.cap - *used };
	prune_tree(job->prune, pn, po, pnn, r, wk->pscratch, &t);
	*used += t.n;
	out->nodes = t.nodes;
	out->orig = t.orig;
	out->n = t.n;
}

/* The pruned tree of the block holding tile point (x, y), pruned from its
 * sub-tile's when a point first asks for it: the blocks of a sub-tile
 * its proof settles whole never do. */
static sub_tree *region_of(const pyramid *py, int x, int y)
{
	worker *wk = py->wk;
	int bx = x / BLOCK * BLOCK, by = y / BLOCK * BLOCK;
	sub_tree *b = &wk->blk[by / BLOCK * ((py->w + BLOCK - 1) / BLOCK) +
	                       bx / BLOCK];
	if (b->n < 0) {
		const sub_tree *p = &wk->sub[by / SUB_TILE *
		                             ((py->w + SUB_TILE - 1) / SUB_TILE) +
		                             bx / SUB_TILE];
		int x0 = py->x0 + bx, y0 = py->y0 + by;
		double m = tile_margin(py->job);
		prune_rect q = { x0 - m, y0 - m,
		                 fmin(x0 + BLOCK - 1, py->x0 + py->w - 1) + m,
		                 fmin(y0 + BLOCK - 1, py->y0 + py->h - 1) + m };
		prune_into(py->job, wk, p->nodes, p->orig, p->n, &q, &wk->pool_used, b);
		count_tree(wk, 2, b->n);
	}
	return b;
}

/* Points the primary queries at t; false when t is empty (every ray of
 * the region misses). */
static bool use_region(const pyramid *py, const sub_tree *t)
{
	if (t->n == 0)
		return false;
	csg_use_tree(py->job->s, &py->wk->w, t->nodes, t->n - 1);
	return true;
}

/* Where tile point (x, y) lives. */
static where locate(const pyramid *py, int x, int y)
{
	where at;
	at.x = py->x0 + x;
	at.y = py->y0 + y;
	at.li = y * py->w + x;
	at.gi = tile_pixel(py->job, at.x, at.y);
	return at;
}

/* A point whose block's pruned tree is empty: background, no ray. */
static void miss_pruned(pyramid *py, const where *at)
{
	py->ls->pruned_background++;
	store_miss(py->job, py->wk, at);
	py->wk->exact[at->li] = 1;
}

/* The heavy algorithm for a point, on its block's tree. */
static void trace_point(pyramid *py, const where *at)
{
	if (!use_region(py, region_of(py, at->x - py->x0, at->y - py->y0))) {
		miss_pruned(py, at);
		return;
	}
	double o[3], d[3];
	cam_ray(&py->job->cam, at->x, at->y, o, d);
	py->wk->rays++;
	trace_exact(py->job, py->wk, at, o, d);
}

/* The neighbours of a point: tile indices and image indices. */
typedef struct hood {
	int nb[4], nn;
	size_t gnb[4];
} hood;

/* The largest block tree the certificate tries, and the tries after
 * which a sub-tile where it succeeds less than one time in three stops. */
#define CERTIFY_MAX_NODES 64
#define CERTIFY_TRIAL 16
/* 4 x 4 block proofs stop in a tile where fewer than one in this many
 * of the first CERTIFY_TRIAL or more succeeded */
#define CERTIFY_BLOCK_RATIO 10

/* The lights every shadow ray from the hits in the hull hits reaches, bit
 * k for light k (prune_certify_lit). */
static uint32_t lit_hull(pyramid *py, int32_t surf, const prune_hits *hits)
{
	worker *wk = py->wk;
	const shade_ctx *c = &wk->shade;
	if (!c->shadows || c->transparent || hits->nv == 0)
		return 0;
	uint32_t lit = 0;
	for (int32_t k = 0; k < c->nlights && k < 32; k++) {
		wk->lit_tests++;
		if (prune_certify_lit(py->job->s, py->job->prune, surf, hits,
		                      c->lights[k].pos))
			lit |= 1u << k;
	}
	return lit;
}

/* shade.h's dark proof, for worker ctx. */
static bool dark_proof(void *ctx, int32_t k, int32_t occ, int32_t from,
                       const double p[3], const double L[3], double dist)
{
	worker *wk = ctx;
	wk->dark_tests++;
	return prune_certify_dark(wk->job->s, wk->job->prune, occ, from, p, L,
	                          dist, &wk->dark_ball[k]);
}

/* The one-pixel shadow proofs a tile tries before it keeps to those that
 * succeed at least one time in LIT_RATIO (a choice of work only). */
#define LIT_TRIAL 32
#define LIT_RATIO 3

/* The same for one pixel's hit p, exact or certified. */
static uint32_t lit_point(pyramid *py, const csg_hit *hit, const double p[3])
{
	const shade_ctx *c = &py->wk->shade;
	if (!c->shadows || c->transparent ||
	    (py->lit_try >= LIT_TRIAL && py->lit_ok * LIT_RATIO < py->lit_try))
		return 0;
	prune_hits h;
	v3_copy(h.v[0], p);
	h.nv = 1;
	h.sign = hit->side == 1 ? 1 : -1;
	uint32_t lit = lit_hull(py, hit->surf, &h);
	py->lit_try++;
	py->lit_ok += lit != 0;
	return lit;
}

/* store_hit for a point of an exact-doubling level, with the lights
 * proved to reach it. */
static void store_proved(pyramid *py, const where *at, const double o[3],
                         const double d[3], const csg_hit *hit)
{
	double p[3];
	v3_madd(p, o, hit->t, d);
	store_hit(py->job, py->wk, at, o, d, hit, -1, lit_point(py, hit, p));
}

/* The certificate for one point of an exact-doubling level on its
 * block's tree rt, whose ray o + t d is cast: one of its neighbours'
 * surfaces with one root and a few half-space tests.  True when it holds
 * and the point is stored.  Only the proofs tried count in sub-tile si's
 * tries, which decide whether it goes on paying for them: a point beside
 * the background, or beside far walls, has none to try. */
static bool certify_point(pyramid *py, const hood *hd, const where *at,
                          const sub_tree *rt, int si, const double o[3],
                          const double d[3])
{
	worker *wk = py->wk;
	const tile_job *job = py->job;
	const vc_scene *s = job->s;
	int32_t surf[4];
	uint8_t side[4];
	int ns = neighbour_surfaces(wk, hd->nb, hd->nn, surf, side);
	for (int i = 0; i < ns; i++) {
		/* a sphere, cylinder or cone with the solid outside it is seen
		 * at its far wall, which a point's proof costs more than its
		 * trace (the blocks' proofs take it) */
		if (s->surf[surf[i]].kind != SURF_PLANE && side[i] == 2)
			continue;
		csg_hit hit;
		wk->cert_try[si]++;
		py->ls->certify_tests++;
		if (prune_certify(s, job->prune, &wk->w, rt->nodes, rt->n,
		                  wk->pscratch, surf[i], o, d, &hit)) {
			wk->cert_ok[si]++;
			store_proved(py, at, o, d, &hit);
			return true;
		}
	}
	return false;
}

/* A point of an exact-doubling level, on its block's tree: background
 * without a ray where that is empty; else the certificate (prune.h)
 * confirms one of its neighbours' surfaces with one root and a few
 * half-space tests, or, beside a neighbour that missed, that the ray
 * misses; else the point is traced exactly. */
static void compute_exact(pyramid *py, const hood *hd, const where *at)
{
	worker *wk = py->wk;
	const tile_job *job = py->job;
	const vc_scene *s = job->s;
	const sub_tree *rt = region_of(py, at->x - py->x0, at->y - py->y0);
	if (rt->n == 0) {
		miss_pruned(py, at);
		return;
	}
	double o[3], d[3];
	cam_ray(&job->cam, at->x, at->y, o, d);
	wk->rays++;
	/* where the certificate keeps failing (cones, edges everywhere), the
	 * sub-tile stops paying for it: a choice of work, never of result */
	int sx = (at->x - py->x0) / SUB_TILE, sy = (at->y - py->y0) / SUB_TILE;
	int si = sy * ((py->w + SUB_TILE - 1) / SUB_TILE) + sx;
	bool worth = wk->cert_try[si] < CERTIFY_TRIAL ||
	             wk->cert_ok[si] * 3 >= wk->cert_try[si];
	if (job->certify && worth && rt->n <= CERTIFY_MAX_NODES &&
	    certify_point(py, hd, at, rt, si, o, d)) {
		py->ls->certified++;
		wk->exact[at->li] = 1;
		return;
	}
	use_region(py, rt);
	csg_hit hit;
	if (csg_first_hit_primary(s, &wk->w, o, d, s->tol, INFINITY,
	                          job->eye_in_positive, &hit))
		store_proved(py, at, o, d, &hit);
	else
		store_miss(job, wk, at);
	wk->exact[at->li] = 1;
}

/* Second-degree interpolation of colour (the paper's future work): along
 * each axis through the point whose four lattice points at -3, -1, +1 and
 * +3 times the offset lie in the tile, were computed before and show the
 * interpolated surface, the mean of the parabolas through the three on
 * either side, (-a' + 9 a + 9 b - b') / 16; the mean over such axes
 * replaces the linear colour. */
static void quadratic_colour(const pyramid *py, int x, int y, const int dx[4],
                             const int dy[4], const where *at)
{
	const worker *wk = py->wk;
	const vc_framebuffer *fb = py->job->fb;
	int32_t id = wk->id[at->li];
	float acc[3] = { 0, 0, 0 };
	int axes = 0;
	for (int i = 0; i < 2; i++) {
		static const int mult[4] = { -3, -1, 1, 3 };
		const float *c[4];
		bool ok = true;
		for (int k = 0; k < 4 && ok; k++) {
			/* -3 and -1 along direction i, +1 and +3 along 3 - i */
			int dir = k < 2 ? i : 3 - i, m = mult[k] < 0 ? -mult[k] : mult[k];
			int px = x + m * dx[dir], py_ = y + m * dy[dir];
			if (px < 0 || py_ < 0 || px >= py->w || py_ >= py->h) {
				ok = false;
				break;
			}
			int li = py_ * py->w + px;
			ok = wk->gen[li] < py->step && wk->id[li] == id;
			c[k] = &fb->rgba[4 * tile_pixel(py->job, py->x0 + px,
			                                py->y0 + py_)];
		}
		if (!ok)
			continue;
		for (int ch = 0; ch < 3; ch++)
			acc[ch] += (-c[0][ch] + 9 * c[1][ch] + 9 * c[2][ch] - c[3][ch]) / 16;
		axes++;
	}
	if (!axes)
		return;
	float *px = &fb->rgba[4 * at->gi];
	for (int ch = 0; ch < 3; ch++) {
		float v = acc[ch] / (float)axes;
		px[ch] = v > 0 ? (v < VC_COLOR_MAX ? v : VC_COLOR_MAX) : 0;
	}
}

static NOINLINE void compute_new(pyramid *py, int x, int y, const int dx[4],
                                  const int dy[4])
{
	worker *wk = py->wk;
	const tile_job *job = py->job;
	hood hd;
	hd.nn = 0;
	for (int i = 0; i < 4; i++) {
		int nx = x + dx[i], ny = y + dy[i];
		if (nx < 0 || ny < 0)
			continue;
		if (nx >= py->w)
			nx = py->w - 1;
		if (ny >= py->h)
			ny = py->h - 1;
		int li = ny * py->w + nx;
		if (wk->gen[li] >= py->step)
			continue;
		hd.nb[hd.nn] = li;
		hd.gnb[hd.nn] = tile_pixel(job, py->x0 + nx, py->y0 + ny);
		hd.nn++;
	}
	const int *nb = hd.nb;
	int nn = hd.nn;
	where at = locate(py, x, y);
	wk->gen[at.li] = py->step;
	wk->exact[at.li] = 0;
	if (py->alg == VC_ALG_CERTIFIED) {
		compute_exact(py, &hd, &at);
		return;
	}
	bool interp = py->alg == VC_ALG_INTERPOLATE;
	if (interp && !same_seen(wk, nb, nn)) {
		interp = false;
		wk->optics_traced++;
	}
	if (interp ||
	    (py->alg == VC_ALG_ADAPTIVE && uniform(wk, nb, nn, py->spacing))) {
		interpolate(job, wk, &at, nb, hd.gnb, nn);
		if (job->quadratic)
			quadratic_colour(py, x, y, dx, dy, &at);
		return;
	}
	/* vecindad-inclusion walks the region's tree, which answers as the
	 * scene's does for the region's rays; vecindad walks no tree */
	if (py->alg != VC_ALG_NEIGHBOUR &&
	    !use_region(py, region_of(py, x, y))) {
		miss_pruned(py, &at);
		return;
	}
	if (py->alg == VC_ALG_ADAPTIVE)
		py->ls->adaptive_traced++;
	trace_neighbours(job, wk, &at, nb, nn, py->alg != VC_ALG_NEIGHBOUR,
	                 py->ls);
}

/* A point of the level: most were settled by their block's certificate
 * before the levels, which only counts them, in the loop. */
static ALWAYS_INLINE void compute(pyramid *py, int x, int y, const int dx[4],
                                  const int dy[4])
{
	const worker *wk = py->wk;
	py->ls->points[py->alg]++;
	int li = y * py->w + x;
	if (wk->gen[li] != GEN_NONE) {
		py->ls->certified++;
		py->ls->block_certified++;
		py->ls->block_background += wk->id[li] < 0;
		return;
	}
	compute_new(py, x, y, dx, dy);
}

/* Whether coordinate c of an axis of length n is in C(s), s a power of
 * two (every stride is). */
static bool on_lattice(int c, int n, int s)
{
	return (c & (s - 1)) == 0 || c == n - 1;
}

/* One halving, from stride 2h to h. */
static void double_level(pyramid *py, int h)
{
	static const int diag_x[4] = { -1, 1, -1, 1 }, diag_y[4] = { -1, -1, 1, 1 };
	static const int cross_x[4] = { 0, -1, 1, 0 }, cross_y[4] = { -1, 0, 0, 1 };
	int dx[4], dy[4];
	int w = py->w, hh = py->h;
	py->spacing = h;
	for (int i = 0; i < 4; i++) {
		dx[i] = diag_x[i] * h;
		dy[i] = diag_y[i] * h;
	}
	/* step 1: centres of the 2x2 blocks */
	for (int y = h; y < hh - 1; y += 2 * h) {
		if (stopped(py))
			return;
		for (int x = h; x < w - 1; x += 2 * h)
			compute(py, x, y, dx, dy);
	}
	py->step++;
	for (int i = 0; i < 4; i++) {
		dx[i] = cross_x[i] * h;
		dy[i] = cross_y[i] * h;
	}
	/* step 2: the rest of the new points, row by row */
	for (int y = 0; y < hh; y++) {
		bool row_new = (y & (2 * h - 1)) == h && y != hh - 1;
		bool row_old = on_lattice(y, hh, 2 * h);
		if (!row_new && !row_old)
			continue;
		if (stopped(py))
			return;
		if (row_old) {
			/* new columns on an old row */
			for (int x = h; x < w - 1; x += 2 * h)
				compute(py, x, y, dx, dy);
		} else {
			/* old columns on a new row */
			for (int x = 0; x < w - 1; x += 2 * h)
				compute(py, x, y, dx, dy);
			compute(py, w - 1, y, dx, dy);
		}
	}
	py->step++;
}

static int cmp_i32(const void *a, const void *b)
{
	int32_t x = *(const int32_t *)a, y = *(const int32_t *)b;
	return (x > y) - (x < y);
}

/* Traces the coarse lattice exactly and describes it for a policy. */
static void coarse_level(pyramid *py, int stride, vc_tile_view *view)
{
	const tile_job *job = py->job;
	worker *wk = py->wk;
	int n = 0;
	for (int y = 0; y < py->h; y++) {
		if (!on_lattice(y, py->h, stride))
			continue;
		if (stopped(py))
			return;  /* view unset: dbl_tile() stops too */
		for (int x = 0; x < py->w; x++) {
			if (!on_lattice(x, py->w, stride))
				continue;
			where at = locate(py, x, y);
			wk->gen[at.li] = 0;
			trace_point(py, &at);
			py->ls->points[VC_ALG_EXACT]++;
			n++;
		}
	}
	memset(view, 0, sizeof *view);
	view->x = py->x0;
	view->y = py->y0;
	view->width = py->w;
	view->height = py->h;
	view->points = n;
	if (!job->policy)
		return;
	/* distinct surfaces: sort a copy of the coarse IDs */
	int32_t *ids = wk->scratch;
	int m = 0;
	for (int y = 0; y < py->h; y++)
		for (int x = 0; x < py->w; x++)
			if (wk->gen[y * py->w + x] == 0)
				ids[m++] = wk->id[y * py->w + x];
	qsort(ids, (size_t)m, sizeof *ids, cmp_i32);
	for (int i = 0; i < m; i++) {
		if (ids[i] < 0)
			view->background++;
		else if (i == 0 || ids[i] != ids[i - 1])
			view->surfaces++;
	}
}

/* The block certificates (prune.h), before the levels of a schedule that
 * is exact doubling throughout: each sub-tile, then each 4 x 4 block of a
 * sub-tile that fails, tries the surfaces its coarse points saw, or, when
 * they all missed, that all its rays miss; where one holds, every point
 * of the rectangle takes that surface's root on its own ray, with no
 * inclusion test, or background without a ray.  The levels then skip
 * those points and use them as neighbours. */

/* The distinct surfaces, with the side each was hit from, of the coarse
 * points of the square [x, x + n]^2 (clipped to the tile); at most 4. */
static int coarse_surfaces(const pyramid *py, int x0, int y0, int n,
                           int32_t out[4], uint8_t side[4])
{
	const worker *wk = py->wk;
	int ns = 0, x1 = x0 + n < py->w ? x0 + n : py->w - 1;
	int y1 = y0 + n < py->h ? y0 + n : py->h - 1;
	for (int y = y0; y <= y1; y++)
		for (int x = x0; x <= x1; x++) {
			int li = y * py->w + x;
			int32_t id = wk->id[li];
			if (wk->gen[li] != 0 || id < 0)
				continue;
			int j = 0;
			while (j < ns && (out[j] != id || side[j] != wk->side[li]))
				j++;
			if (j == ns && ns < 4) {
				out[ns] = id;
				side[ns++] = wk->side[li];
			}
		}
	return ns;
}

/* Fills the points of [x0, x1] x [y0, y1] not computed yet with surf's
 * root number root; a point whose ray finds another count of roots (it
 * cannot, but the levels are there) is left to the levels. */
static void fill_block(pyramid *py, int x0, int y0, int x1, int y1,
                       int32_t surf, int root, uint8_t side, int32_t owner,
                       const prune_hits *hits)
{
	worker *wk = py->wk;
	const tile_job *job = py->job;
	const vc_scene *s = job->s;
	const surface *sf = &s->surf[surf];
	uint32_t lit = lit_hull(py, surf, hits);
	bool plane = sf->kind == SURF_PLANE;
	/* a plane's root is quad_roots' quotient, whose numerator the eye
	 * fixes, and its normal csg_normal's, which nothing changes */
	double num = 0, nrm[3];
	if (plane) {
		double x[3];
		v3_sub(x, job->cam.eye, sf->o);
		num = sf->rel[0] - v3_dot(sf->n, x);
		csg_hit h = { 0, surf, side };
		csg_normal(s, &h, job->cam.eye, nrm);
	}
	/* a row's rays, then their roots, then their stores: no point's
	 * divisions and roots wait for the one before it */
	double o[3], d[SUB_TILE][3], t[SUB_TILE];
	int xs[SUB_TILE];
	for (int y = y0; y <= y1; y++)
		for (int x = x0; x <= x1;) {
			int m = 0;
			for (; x <= x1 && m < SUB_TILE; x++) {
				if (wk->gen[y * py->w + x] != GEN_NONE)
					continue;
				cam_ray(&job->cam, py->x0 + x, py->y0 + y, o, d[m]);
				xs[m++] = x;
			}
			wk->rays += (uint64_t)m;
			for (int i = 0; i < m; i++) {
				if (plane) {
					double den = v3_dot(sf->n, d[i]);
					t[i] = den != 0 ? num / den : NAN;
					continue;
				}
				cand *c = wk->w.cand;
				t[i] = csg_surface_cands(s, &wk->w, surf, o, d[i], s->tol,
				                         INFINITY, c, 0) == 2 ? c[root].t : NAN;
			}
			if (plane)
				wk->w.count.surface_tests += (uint64_t)m;
			for (int i = 0; i < m; i++) {
				where at = locate(py, xs[i], y);
				csg_hit hit = { t[i], surf, side };
				if (plane) {
					if (!(hit.t > s->tol && hit.t < INFINITY))
						continue;
					double p[3];
					v3_madd(p, o, hit.t, d[i]);
					store_hit_at(job, wk, &at, p, nrm, d[i], &hit, owner, lit);
				} else {
					if (isnan(hit.t))
						continue;
					store_hit(job, wk, &at, o, d[i], &hit, owner, lit);
				}
				wk->exact[at.li] = 1;
				wk->gen[at.li] = 0;
			}
		}
}

/* A square's rectangle for its block proof: its pixels' rays, and with
 * anti-aliasing the samples around them (its trees are pruned as
 * wide). */
static prune_rect widened(const pyramid *py, int x0, int y0, int x1, int y1,
                          double m)
{
	prune_rect r = { py->x0 + x0 - m, py->y0 + y0 - m, py->x0 + x1 + m,
	                 py->y0 + y1 + m };
	return r;
}

/* Keeps a square's proof for the anti-aliasing pass (surf -1: all
 * miss). */
static void keep_proof(sub_tree *t, int32_t surf, int root, uint8_t side,
                       int32_t owner)
{
	t->proved = true;
	t->surf = surf;
	t->root = (uint8_t)root;
	t->side = side;
	t->owner = owner;
}

/* The proof over the samples' footprint first; where it fails (a thin
 * solid between the pixels' rays and the samples'), over the rays
 * alone, which is all the pyramid needs. */
static bool certify_rect(pyramid *py, sub_tree *t, int x0, int y0,
                         int x1, int y1, const int32_t *cs, const uint8_t *cside,
                         int nc)
{
	const tile_job *job = py->job;
	if (t->n == 0 || t->n > CERTIFY_MAX_NODES)
		return false;
	double m = tile_margin(job);
	for (int wide = m > 0; wide >= 0; wide--) {
		prune_rect r = widened(py, x0, y0, x1, y1, wide ? m : 0);
		for (int i = 0; i < nc; i++) {
			/* a sphere or cylinder seen with the solid outside it: its
			 * far wall, as a hole's */
			int root = job->s->surf[cs[i]].kind != SURF_PLANE && cside[i] == 2;
			uint8_t side;
			int32_t owner;
			prune_hits hits;
			py->ls->block_tests++;
			if (prune_certify_block_hits(job->s, job->prune, &job->cam,
			                             t->nodes, t->n, py->wk->pscratch, cs[i],
			                             root, &r, &side, &owner, &hits)) {
				fill_block(py, x0, y0, x1, y1, cs[i], root, side, owner, &hits);
				if (wide)
					keep_proof(t, cs[i], root, side, owner);
				return true;
			}
		}
	}
	return false;
}

/* The same for a rectangle whose rays all miss: background without a
 * ray (an empty tree is left to the levels, which pay nothing for it).
 * Beside a quadric's silhouette, where no plane, envelope or box keeps
 * the rays off, the proof by pieces of the rays' pyramid follows it. */
static bool certify_miss_rect(pyramid *py, sub_tree *t, int x0, int y0,
                              int x1, int y1)
{
	const tile_job *job = py->job;
	worker *wk = py->wk;
	if (t->n == 0 || t->n > CERTIFY_MAX_NODES)
		return false;
	double m = tile_margin(job);
	int wide = m > 0;
	for (;; wide--) {
		prune_rect r = widened(py, x0, y0, x1, y1, wide ? m : 0);
		py->ls->block_tests++;
		if (prune_certify_block_miss(job->s, job->prune, &job->cam, t->nodes,
		                             t->n, wk->pscratch, &r) ||
		    aa_miss_proved(wk->miss, job->s, job->prune, &job->cam, t->nodes,
		                   t->n, &r))
			break;
		if (!wide)
			return false;
	}
	if (wide)
		keep_proof(t, -1, 0, 0, -1);
	/* store_miss over each run of a row not computed yet */
	for (int y = y0; y <= y1; y++)
		for (int x = x0; x <= x1;) {
			int li = y * py->w + x, n = 0;
			while (x + n <= x1 && wk->gen[li + n] == GEN_NONE)
				n++;
			if (n == 0) {
				x++;
				continue;
			}
			store_misses(job, wk, li, tile_pixel(job, py->x0 + x, py->y0 + y), n);
			memset(wk->exact + li, 1, (size_t)n);
			memset(wk->gen + li, 0, (size_t)n);
			x += n;
		}
	return true;
}

/* A square's proof: one of the coarse points' surfaces, or, when they all
 * missed, background (where they saw something, a square that is not one
 * face is an edge, seldom all background). */
static bool settle(pyramid *py, sub_tree *t, int x0, int y0, int x1,
                   int y1, const int32_t *cs, const uint8_t *cside, int nc)
{
	return nc ? certify_rect(py, t, x0, y0, x1, y1, cs, cside, nc)
	          : certify_miss_rect(py, t, x0, y0, x1, y1);
}

static void certify_blocks(pyramid *py)
{
	const worker *wk = py->wk;
	int ks = (py->w + SUB_TILE - 1) / SUB_TILE;
	for (int sy = 0; sy < py->h; sy += SUB_TILE)
		for (int sx = 0; sx < py->w; sx += SUB_TILE) {
			int32_t cs[4];
			uint8_t cside[4];
			int nc = coarse_surfaces(py, sx, sy, SUB_TILE, cs, cside);
			int ex = sx + SUB_TILE < py->w ? sx + SUB_TILE - 1 : py->w - 1;
			int ey = sy + SUB_TILE < py->h ? sy + SUB_TILE - 1 : py->h - 1;
			settle(py, &wk->sub[sy / SUB_TILE * ks + sx / SUB_TILE], sx, sy, ex,
			       ey, cs, cside, nc);
		}
}

/* Once the lattice of stride BLOCK is traced, each 4 x 4 block not
 * settled yet whose four lattice corners saw one surface from one side
 * (or all missed) tries that proof on its own pruned tree: blocks across
 * an edge, where a proof would fail, are not tried. */
static void certify_corner_blocks(pyramid *py)
{
	const worker *wk = py->wk;
	int tried = 0, ok = 0;
	for (int by = 0; by < py->h; by += BLOCK)
		for (int bx = 0; bx < py->w; bx += BLOCK) {
			int x1 = bx + BLOCK < py->w ? bx + BLOCK : py->w - 1;
			int y1 = by + BLOCK < py->h ? by + BLOCK : py->h - 1;
			if (x1 == bx || y1 == by ||
			    wk->gen[(by + 1) * py->w + bx + 1] != GEN_NONE)
				continue;
			const int li[4] = { by * py->w + bx, by * py->w + x1,
			                    y1 * py->w + bx, y1 * py->w + x1 };
			int32_t id = wk->id[li[0]];
			uint8_t side = wk->side[li[0]];
			bool same = true;
			for (int k = 1; k < 4 && same; k++)
				same = wk->id[li[k]] == id && (id < 0 || wk->side[li[k]] == side);
			if (!same)
				continue;
			/* where the proofs keep failing (walls behind windows, where
			 * the corners agree and the proof cannot follow), the tile
			 * stops paying for them: a choice of work, never of result */
			if (tried >= CERTIFY_TRIAL && ok * CERTIFY_BLOCK_RATIO < tried)
				return;
			int ex = bx + BLOCK - 1 < py->w ? bx + BLOCK - 1 : py->w - 1;
			int ey = by + BLOCK - 1 < py->h ? by + BLOCK - 1 : py->h - 1;
			tried++;
			ok += settle(py, region_of(py, bx, by), bx, by, ex, ey, &id, &side,
			             id >= 0);
		}
}

/* Prunes the scene's tree for the tile and the tile's for each 16 x 16
 * sub-tile; the sub-tiles' for each 4 x 4 block, whose trees the tile's
 * primary rays walk, follow in region_of.  False when the tile's tree is
 * empty. */
static bool prune_tile(const tile_job *job, worker *wk, int x0, int y0, int w,
                       int h)
{
	const vc_scene *s = job->s;
	double m = tile_margin(job);
	prune_rect r = { x0 - m, y0 - m, x0 + w - 1 + m, y0 + h - 1 + m };
	prune_tree(job->prune, s->nodes, NULL, s->nnodes, &r, wk->pscratch,
	           &wk->ttree);
	const ptree *t = &wk->ttree;
	count_tree(wk, 0, t->n);
	if (t->n == 0)
		return false;
	memset(wk->cert_try, 0, sizeof(uint32_t) * (size_t)wk->nsub_cap);
	memset(wk->cert_ok, 0, sizeof(uint32_t) * (size_t)wk->nsub_cap);
	wk->pool_used = 0;
	int ks = (w + SUB_TILE - 1) / SUB_TILE, kb = (w + BLOCK - 1) / BLOCK;
	for (int j = 0; j < ks * ((h + SUB_TILE - 1) / SUB_TILE); j++) {
		int sx = x0 + j % ks * SUB_TILE, sy = y0 + j / ks * SUB_TILE;
		prune_rect q = { sx - m, sy - m, fmin(sx + SUB_TILE - 1, x0 + w - 1) + m,
		                 fmin(sy + SUB_TILE - 1, y0 + h - 1) + m };
		prune_into(job, wk, t->nodes, t->orig, t->n, &q, &wk->pool_used,
		           &wk->sub[j]);
		wk->sub[j].proved = false;
		count_tree(wk, 1, wk->sub[j].n);
	}
	/* the blocks' when first asked for (region_of) */
	for (int j = 0; j < kb * ((h + BLOCK - 1) / BLOCK); j++) {
		wk->blk[j].n = -1;
		wk->blk[j].proved = false;
	}
	return true;
}

/* Whether the pixel at tile point (x, y) stands out from its cross
 * neighbours: no neighbour shows its surface, or its colour is more than
 * SWEEP_JUMP from their mean in a channel. */
#define SWEEP_JUMP 0.05f
static bool stands_out(const pyramid *py, int x, int y)
{
	static const int ox[4] = { 0, -1, 1, 0 }, oy[4] = { -1, 0, 0, 1 };
	const worker *wk = py->wk;
	const vc_framebuffer *fb = py->job->fb;
	int li = y * py->w + x, n = 0;
	bool shared = false;
	float mean[3] = { 0, 0, 0 };
	for (int k = 0; k < 4; k++) {
		int nx = x + ox[k], ny = y + oy[k];
		if (nx < 0 || ny < 0 || nx >= py->w || ny >= py->h)
			continue;
		int lj = ny * py->w + nx;
		shared |= wk->id[lj] == wk->id[li];
		const float *c = &fb->rgba[4 * tile_pixel(py->job, py->x0 + nx,
		                                          py->y0 + ny)];
		for (int ch = 0; ch < 3; ch++)
			mean[ch] += c[ch];
		n++;
	}
	if (n == 0)
		return false;
	if (!shared)
		return true;
	const float *c = &fb->rgba[4 * tile_pixel(py->job, py->x0 + x,
	                                          py->y0 + y)];
	for (int ch = 0; ch < 3; ch++)
		if (fabsf(c[ch] - mean[ch] / (float)n) > SWEEP_JUMP)
			return true;
	return false;
}

/* The correction sweeps (the paper's future work): each pass traces
 * exactly the pixels not already exact that stand out. */
static void sweep(pyramid *py)
{
	const tile_job *job = py->job;
	worker *wk = py->wk;
	for (int pass = 0; pass < job->sweeps; pass++) {
		uint64_t found = 0;
		for (int y = 0; y < py->h && !stopped(py); y++)
			for (int x = 0; x < py->w; x++) {
				where at = locate(py, x, y);
				if (wk->exact[at.li] || !stands_out(py, x, y))
					continue;
				found++;
				py->ls->sweep_retraces++;
				trace_point(py, &at);
			}
		if (!found)
			break;
	}
}

bool dbl_tile(const tile_job *job, worker *wk, int x0, int y0, int w, int h)
{
	if (!prune_tile(job, wk, x0, y0, w, h)) {
		for (int y = 0; y < h; y++)
			put_background(job->fb, tile_pixel(job, x0, y0 + y), w,
			               job->s->background);
		wk->level[0].points[VC_ALG_EXACT] += (uint64_t)w * (uint64_t)h;
		wk->level[0].empty_tiles++;
		return true;
	}
	vc_schedule sc = job->schedule;
	int k = vc_schedule_levels(&sc);
	bool certify = job->certify && sc.certified == k && !job->policy;
	/* the exact doubling's hits prove their shadows too (a choice of
	 * work: 000, the reference, casts every shadow ray) */
	wk->job = job;
	wk->shade.dark = certify ? dark_proof : NULL;
	wk->shade.dark_ctx = wk;
	/* guesses start afresh in each tile: its work is the same whichever
	 * thread renders it, after whichever tile */
	for (int i = 0; i < SHADE_GUESSES; i++) {
		wk->shade.occluder[i] = -1;
		wk->dark_ball[i].surf = -1;
	}
	memset(wk->gen, GEN_NONE, (size_t)w * (size_t)h);
	pyramid py = { job, wk, x0, y0, w, h, VC_ALG_EXACT, 0, 1, &wk->level[0], 0, 0 };
	vc_level_stats t0;
	snapshot(wk, &t0);
	vc_tile_view view;
	coarse_level(&py, 1 << k, &view);
	if (stopped(&py))
		return false;
	if (certify)
		certify_blocks(&py);
	add_since(wk, &t0, &wk->level[0]);
	if (job->policy) {
		view.levels = k;
		vc_schedule p = job->policy(job->policy_ctx, &view);
		if (p.inclusion >= 0 && p.neighbour >= 0 && p.interpolate >= 0 &&
		    p.adaptive >= 0 && p.certified >= 0 &&
		    vc_schedule_levels(&p) == k)
			sc = p;
	}
	for (int l = 1; l <= k; l++) {
		int c = sc.certified, i = c + sc.inclusion, a = i + sc.adaptive;
		py.alg = l <= c ? VC_ALG_CERTIFIED :
		         l <= i ? VC_ALG_INCLUSION :
		         l <= a ? VC_ALG_ADAPTIVE :
		         l <= a + sc.neighbour ? VC_ALG_NEIGHBOUR :
		         VC_ALG_INTERPOLATE;
		py.ls = &wk->level[l];
		snapshot(wk, &t0);
		if (certify && (1 << (k - l)) == BLOCK / 2)
			certify_corner_blocks(&py);
		double_level(&py, 1 << (k - l));
		if (l == k && job->sweeps)
			sweep(&py);
		add_since(wk, &t0, py.ls);
		if (stopped(&py))
			return false;
	}
	return true;
}
