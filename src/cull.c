/*
 * cull.c - shadow and secondary segments on the scene's tree pruned to
 * what they can meet.  The primary rays' pruned trees (prune.c) answer
 * only for their regions' pixels; a reflected, refracted or shadow ray
 * goes anywhere, and on the whole tree its spans took the roots of every
 * leaf whose bounding sphere it crossed: a floor slab's sphere holds most
 * of a scene, and every ray leaving the floor starts inside it.  Testing
 * every leaf's box per ray, through a hierarchy, cost as much as it saved
 * on these small trees (span.c's sphere tests are cheap): only the leaves
 * whose boxes are far tighter than their spheres are worth a test (with
 * reflected and refracted rays, every bounded leaf), and with few of them
 * the pruned trees are made once, one per set of those missed, so that
 * a ray pays for a few box tests and nothing else.
 */
#include <math.h>
#include <string.h>

#include "cull.h"
#include "quadric.h"
#include "vec.h"

/* The leaves tested in a scene without reflection or transmission. */
#define CULL_FEW 6

/* The most nodes the trees of one render may take. */
#define CULL_NODES ((int64_t)1 << 18)

/* The margin boxes get beyond rounding: prim_box's. */
static double margin_at(const vc_scene *s, const double c[3], double r)
{
	double ext = fmax(fabs(c[0]), fmax(fabs(c[1]), fabs(c[2])));
	return 4 * s->tol + 64 * DBL_EPSILON * (ext + r);
}

/* Primitive pr's box from the pruning's, with a margin; false for none. */
static bool prim_aabb(const vc_scene *s, const prune_ctx *pc, int32_t pr,
                      double b[2][3])
{
	if (!pc || !pc->has_box || pr >= pc->nprims || !pc->has_box[pr])
		return false;
	const double (*c)[3] = (const double (*)[3])pc->box[pr];
	v3_copy(b[0], c[0]);
	v3_copy(b[1], c[0]);
	for (int k = 1; k < 8; k++)
		for (int i = 0; i < 3; i++) {
			b[0][i] = fmin(b[0][i], c[k][i]);
			b[1][i] = fmax(b[1][i], c[k][i]);
		}
	double mid[3], r = 0;
	for (int i = 0; i < 3; i++) {
		mid[i] = 0.5 * (b[0][i] + b[1][i]);
		r = fmax(r, b[1][i] - b[0][i]);
	}
	double m = margin_at(s, mid, r);
	for (int i = 0; i < 3; i++) {
		b[0][i] -= m;
		b[1][i] += m;
	}
	return isfinite(b[0][0] + b[0][1] + b[0][2] + b[1][0] + b[1][1] + b[1][2]);
}

/* What testing leaf nd's box saves: the mean area a random ray sees of its
 * sphere but not of its box (a convex body's mean projection is a quarter
 * of its surface); 0 when not worth a test.  With optics (reflected and
 * refracted rays) every bounded leaf is worth one, those whose box saves
 * nothing (a ball's) the least positive double.  Unbounded leaves have no
 * box (a half-space would be culled only for rays leaving it at their
 * start, too seldom to pay for the test). */
static double worth(const vc_scene *s, const prune_ctx *pc, const node *nd,
                    bool optics, double b[2][3])
{
	if (!(nd->env.r >= 0 && nd->env.r < INFINITY) ||
	    !prim_aabb(s, pc, nd->left, b))
		return 0;
	double e[3];
	for (int i = 0; i < 3; i++)
		e[i] = b[1][i] - b[0][i];
	double sphere = 3.14159265358979323846 * nd->env.r * nd->env.r;
	double box = (e[0] * e[1] + e[1] * e[2] + e[2] * e[0]) / 2;
	/* Secondary rays, a few per pixel, repay 2^12 trees: each leaf tested,
	 * even a ball, which a ray leaving its surface outwards drops
	 * (leaves_left), the paper objects' walk a sixth to a quarter fewer
	 * instructions than with the loosest few.  Shadow rays alone, most
	 * of them saved by proofs, do not (empaque: 5 % more in all); for
	 * them a cube's box, saving a third of its sphere, is not enough. */
	if (optics)
		return sphere - box > 0 ? sphere - box : DBL_MIN;
	return sphere - box > 0.4 * sphere ? sphere - box : 0;
}

/* The tree without the leaves of set miss (bit k: the k-th tested), into
 * out from 0, post-order; returns its root, -1 when empty.  map holds a
 * node's index in out per scene node. */
static int32_t make_tree(const vc_scene *s, const cull *c,
                         const int32_t *leaf, unsigned miss, node *out,
                         int32_t *map, int32_t *count)
{
	int32_t n = 0;
	for (int32_t i = 0; i < s->nnodes; i++) {
		const node *nd = &s->nodes[i];
		int32_t v = -1;
		if (nd->op == N_LEAF) {
			int b = c->bit[nd->left];
			if (b < 0 || !(miss >> b & 1) || leaf[b] != i)
				v = n++;
		} else {
			int32_t l = map[nd->left], r = map[nd->right];
			if (nd->op == N_UNION)
				v = l < 0 ? r : r < 0 ? l : n++;
			else if (nd->op == N_INTERSECTION)
				v = l < 0 || r < 0 ? -1 : n++;
			else
				v = l < 0 ? -1 : r < 0 ? l : n++;
			/* A u 0 = A - 0 = A, A n 0 = 0 - B = 0: only a new node is
			 * written */
			if (v >= 0 && v != l && v != r) {
				out[v] = *nd;
				out[v].left = l;
				out[v].right = r;
			}
		}
		if (nd->op == N_LEAF && v >= 0)
			out[v] = *nd;
		map[i] = v;
	}
	*count = n;
	return s->nnodes > 0 ? map[s->nnodes - 1] : -1;
}

void cull_free(const vc_scene *s, cull *c)
{
	vc__free(s, c->bit, sizeof(int8_t) * (size_t)c->nprims);
	vc__free(s, c->nodes, sizeof(node) * (size_t)c->cap);
	vc__free(s, c->first, sizeof(int32_t) << c->n);
	vc__free(s, c->root, sizeof(int32_t) << c->n);
	vc__free(s, c->leave_first, sizeof(int32_t) * ((size_t)c->nsurf + 1));
	vc__free(s, c->leave_bit, sizeof(int8_t) * (size_t)c->nleave);
	vc__free(s, c->leave_sign, sizeof(int8_t) * (size_t)c->nleave);
	memset(c, 0, sizeof *c);
}

/* For leaves_left: each surface's tested leaves, from their primitives'
 * references, without looking through the owners and references per
 * segment. */
static vc_status leave_table(const vc_scene *s, cull *c)
{
	c->nsurf = s->nsurf;
	c->leave_first = vc__alloc(s, sizeof(int32_t) * ((size_t)s->nsurf + 1));
	if (!c->leave_first)
		return VC_ERR_NOMEM;
	memset(c->leave_first, 0, sizeof(int32_t) * ((size_t)s->nsurf + 1));
	for (int32_t i = 0; i < s->nprims; i++)
		for (int32_t k = 0; c->bit[i] >= 0 && k < s->prims[i].count; k++)
			c->leave_first[s->refs[s->prims[i].first + k].surf + 1]++;
	for (int32_t i = 0; i < s->nsurf; i++)
		c->leave_first[i + 1] += c->leave_first[i];
	c->nleave = c->leave_first[s->nsurf];
	if (c->nleave == 0)
		return VC_OK;
	c->leave_bit = vc__alloc(s, sizeof(int8_t) * (size_t)c->nleave);
	c->leave_sign = vc__alloc(s, sizeof(int8_t) * (size_t)c->nleave);
	if (!c->leave_bit || !c->leave_sign)
		return VC_ERR_NOMEM;
	/* filled forwards, leave_first[i] moving to where surface i ends,
	 * which is where surface i + 1 starts; then back one place */
	for (int32_t i = 0; i < s->nprims; i++)
		for (int32_t k = 0; c->bit[i] >= 0 && k < s->prims[i].count; k++) {
			const surfref *r = &s->refs[s->prims[i].first + k];
			int32_t at = c->leave_first[r->surf]++;
			c->leave_bit[at] = c->bit[i];
			c->leave_sign[at] = (int8_t)(r->sign > 0 ? 1 : -1);
		}
	for (int32_t i = s->nsurf; i > 0; i--)
		c->leave_first[i] = c->leave_first[i - 1];
	c->leave_first[0] = 0;
	return VC_OK;
}

vc_status cull_build(const vc_scene *s, const prune_ctx *pc, cull *c)
{
	memset(c, 0, sizeof *c);
	c->nprims = s->nprims;
	c->bit = vc__alloc(s, sizeof(int8_t) * (size_t)s->nprims);
	int32_t *map = vc__alloc(s, sizeof(int32_t) * (size_t)s->nnodes);
	if (!c->bit || !map)
		goto nomem;
	memset(c->bit, -1, sizeof(int8_t) * (size_t)s->nprims);
	/* the leaves most worth a test, by insertion: as many as CULL_MAX, and
	 * as the trees' nodes allow */
	bool optics = false;
	for (int32_t i = 0; i < s->nprims; i++) {
		int32_t mi = s->prims[i].material;
		optics |= mi >= 0 && (s->mat[mi].optics & (MAT_REFLECT | MAT_TRANSMIT));
	}
	int most = optics ? CULL_MAX : CULL_FEW;
	int kmax = 0;
	while (kmax < most && ((int64_t)s->nnodes << (kmax + 1)) <= CULL_NODES)
		kmax++;
	int32_t leaf[CULL_MAX];
	double gain[CULL_MAX];
	for (int32_t i = 0; i < s->nnodes; i++) {
		const node *nd = &s->nodes[i];
		double b[2][3];
		double g = nd->op == N_LEAF ? worth(s, pc, nd, optics, b) : 0;
		if (!(g > 0) || kmax == 0 || (c->n == kmax && !(g > gain[kmax - 1])))
			continue;
		int k = c->n < kmax ? c->n++ : kmax - 1;
		for (; k > 0 && g > gain[k - 1]; k--) {
			gain[k] = gain[k - 1];
			leaf[k] = leaf[k - 1];
			memcpy(c->box[k], c->box[k - 1], sizeof c->box[k]);
		}
		gain[k] = g;
		leaf[k] = i;
		memcpy(c->box[k], b, sizeof b);
	}
	for (int k = 0; k < c->n; k++) {
		c->bit[s->nodes[leaf[k]].left] = (int8_t)k;
		for (int i = 0; i < 3; i++) {
			c->lo[i][k] = c->box[k][0][i];
			c->hi[i][k] = c->box[k][1][i];
		}
	}
	if (c->n > 0 && leave_table(s, c))
		goto nomem;
	if (c->n == 0) {  /* nothing to test: no trees */
		vc__free(s, map, sizeof(int32_t) * (size_t)s->nnodes);
		return VC_OK;
	}
	size_t sets = (size_t)1 << c->n;
	c->cap = (int32_t)sets * s->nnodes;
	c->nodes = vc__alloc(s, sizeof(node) * (size_t)c->cap);
	c->first = vc__alloc(s, sizeof(int32_t) * sets);
	c->root = vc__alloc(s, sizeof(int32_t) * sets);
	if (!c->nodes || !c->first || !c->root)
		goto nomem;
	int32_t at = 0;
	for (size_t m = 0; m < sets; m++) {
		int32_t used;
		c->first[m] = at;
		c->root[m] = make_tree(s, c, leaf, (unsigned)m, c->nodes + at, map,
		                       &used);
		at += used;
	}
	/* most trees are far smaller than the scene's: keep what they use */
	node *fit = at > 0 ? vc__realloc(s, c->nodes, sizeof(node) * (size_t)c->cap,
	                                 sizeof(node) * (size_t)at) : NULL;
	if (fit) {
		c->nodes = fit;
		c->cap = at;
	}
	vc__free(s, map, sizeof(int32_t) * (size_t)s->nnodes);
	return VC_OK;
nomem:
	vc__free(s, map, sizeof(int32_t) * (size_t)s->nnodes);
	cull_free(s, c);
	return VC_ERR_NOMEM;
}

/* lane[] below is written out for twelve */
typedef char cull_lanes_are_twelve[CULL_MAX == 12 ? 1 : -1];

/* The n boxes of lo, hi (by axis) that the segment p + t d, 0 <= t <=
 * tmax, misses, as bits, inv holding d's reciprocals, in a loop w wide
 * (w a constant where it is inlined; lanes past n are zeros, computed and
 * dropped).  Box by box, its three slabs written out, so that the loop
 * over the boxes vectorises with each box's entry and exit in registers,
 * and the bits gathered in 64-bit lanes for the same reason (botella in
 * glass: 276 instructions a segment, about 420 slab by slab over every
 * box with the entries and exits in memory).  Where d has a zero
 * component its reciprocal is infinite, and a bound through p gives a
 * NaN, which the comparisons pass over: the box counts as met. */
static inline unsigned missed_of(const double (*lo)[CULL_MAX],
                                 const double (*hi)[CULL_MAX], int n, int w,
                                 const double p[3], const double inv[3],
                                 double tmax)
{
	static const uint64_t lane[CULL_MAX] = {  /* 1 << k */
		1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048
	};
	/* each slab's bound met first along d, and last */
	const double *a[3], *z[3];
	for (int i = 0; i < 3; i++) {
		a[i] = inv[i] < 0 ? hi[i] : lo[i];
		z[i] = inv[i] < 0 ? lo[i] : hi[i];
	}
	uint64_t miss = 0;
	for (int k = 0; k < w; k++) {
		double t0 = (a[0][k] - p[0]) * inv[0], t1 = (z[0][k] - p[0]) * inv[0];
		t0 = t0 > 0 ? t0 : 0;
		t1 = t1 < tmax ? t1 : tmax;
		double ta = (a[1][k] - p[1]) * inv[1], tz = (z[1][k] - p[1]) * inv[1];
		t0 = ta > t0 ? ta : t0;
		t1 = tz < t1 ? tz : t1;
		ta = (a[2][k] - p[2]) * inv[2];
		tz = (z[2][k] - p[2]) * inv[2];
		t0 = ta > t0 ? ta : t0;
		t1 = tz < t1 ? tz : t1;
		miss |= t0 <= t1 ? 0 : lane[k];
	}
	return (unsigned)miss & ((1u << n) - 1);
}

/* Every box at once, in a loop of a constant width as near the number
 * of boxes as the vector lanes allow (six or fewer: a scene without
 * optics). */
unsigned cull_boxes_missed(const cull *c, const double p[3], const double d[3],
                           double tmax)
{
	const double inv[3] = { 1 / d[0], 1 / d[1], 1 / d[2] };
	if (c->n > 10)
		return missed_of(c->lo, c->hi, c->n, CULL_MAX, p, inv, tmax);
	if (c->n > 8)
		return missed_of(c->lo, c->hi, c->n, 10, p, inv, tmax);
	if (c->n > CULL_FEW)
		return missed_of(c->lo, c->hi, c->n, 8, p, inv, tmax);
	return missed_of(c->lo, c->hi, c->n, CULL_FEW, p, inv, tmax);
}

/* Whether the half-space of sign (surfref's) of a surface whose f <= 0
 * lies along the ray as shape between roots t[0] <= t[1] (quad_span's)
 * has no point beyond h. */
static bool ends_by(int shape, const double t[2], int32_t sign, double h)
{
	if (sign > 0)
		return shape == QS_NONE || (shape == QS_BELOW && t[0] <= h) ||
		       (shape == QS_BETWEEN && t[1] <= h);
	/* f >= 0: the closure of the complement */
	return shape == QS_ALL || (shape == QS_ABOVE && t[0] <= h) ||
	       (shape == QS_OUTSIDE && t[1] <= h);
}

/* The tested leaves bounded by surface from whose half-space the ray from
 * p leaves for good at p, added to miss: by quad_span's roots, those
 * span.c takes, the half-space ends within the coincidence tolerance,
 * before the segment's start, so the leaf is empty along it. */
static unsigned leaves_left(const vc_scene *s, const cull *c,
                            const double p[3], const double d[3],
                            int32_t from, unsigned miss)
{
	bool rooted = false;
	double t[2];
	int shape = QS_UNDEFINED;
	for (int32_t i = c->leave_first[from]; i < c->leave_first[from + 1]; i++) {
		int b = c->leave_bit[i];
		if (miss >> b & 1)
			continue;
		if (!rooted) {
			quad_span(&s->surf[from], p, d, t, &shape);
			rooted = true;
		}
		if (ends_by(shape, t, c->leave_sign[i], s->tol))
			miss |= 1u << b;
	}
	return miss;
}

const node *cull_tree(const vc_scene *s, const cull *c, const double p[3],
                      const double d[3], double tmax, int32_t from,
                      int32_t *root)
{
	unsigned miss = 0;
	if (c->n > 0) {
		miss = cull_boxes_missed(c, p, d, tmax);
		if (from >= 0)
			miss = leaves_left(s, c, p, d, from, miss);
	}
	*root = c->root[miss];
	return c->nodes + c->first[miss];
}

bool cull_first_hit_from(const vc_scene *s, const cull *c, csg_scratch *w,
                         const double p[3], const double d[3], double tmax,
                         int32_t from, uint64_t *tests_into, csg_hit *hit)
{
	if (!c)
		return csg_first_hit_from(s, w, p, d, tmax, from, tests_into, hit);
	int32_t root;
	const node *t = cull_tree(s, c, p, d, tmax, from, &root);
	return root >= 0 && csg_first_hit_from_in(s, w, t, root, p, d, tmax, from,
	                                          tests_into, hit);
}

bool cull_blocked(const vc_scene *s, const cull *c, csg_scratch *w,
                  const double p[3], const double d[3], double tmax,
                  int32_t from)
{
	if (!c)
		return csg_blocked(s, w, p, d, tmax, from);
	int32_t root;
	const node *t = cull_tree(s, c, p, d, tmax, from, &root);
	return root >= 0 && csg_blocked_in(s, w, t, root, p, d, tmax, from);
}

bool cull_segment_bounds(const vc_scene *s, const cull *c, csg_scratch *w,
                         const double p[3], const double d[3], double tmax,
                         int32_t from, uint64_t *tests, csg_bounds *b)
{
	int32_t root = s->nnodes - 1;
	const node *t = c ? cull_tree(s, c, p, d, tmax, from, &root) : s->nodes;
	if (root < 0) {
		b->n = 0;
		return true;
	}
	return csg_segment_bounds_in(s, w, t, root, p, d, tmax, from, tests, b);
}
