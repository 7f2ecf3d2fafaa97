/*
 * csg.c - the exact algorithm of PAPER.md sections 2-3: rays against
 * surfaces, points against the CSG tree, both pruned by the envelopes.
 * Tree walks are loops over explicit stacks sized by the tree's depth, so
 * deep trees cost no C stack.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csg.h"
#include "quadric.h"
#include "vec.h"

struct csg_frame {
	int32_t node;
	uint8_t phase;   /* 0: left pending, 1: right pending */
	uint8_t left;    /* the left child's mask */
};

vc_status csg_scratch_init(const vc_scene *s, csg_scratch *w)
{
	memset(w, 0, sizeof *w);
	size_t depth = (size_t)s->depth;
	w->cand = vc__alloc(s, sizeof(cand) * 2 * (size_t)s->nsurf);
	w->stack = vc__alloc(s, sizeof(int32_t) * (depth + 2 + (size_t)s->nprims));
	w->frames = vc__alloc(s, sizeof(struct csg_frame) * (depth + 1));
	w->stamp = vc__alloc(s, sizeof(uint32_t) * (size_t)s->nsurf);
	w->cand_at = vc__alloc(s, sizeof(int32_t) * (size_t)s->nsurf);
	if (!w->cand || !w->stack || !w->frames || !w->stamp || !w->cand_at) {
		csg_scratch_free(s, w);
		return VC_ERR_NOMEM;
	}
	memset(w->stamp, 0, sizeof(uint32_t) * (size_t)s->nsurf);
	csg_use_tree(s, w, NULL, 0);
	if (span_scratch_init(s, &w->span) != VC_OK) {
		csg_scratch_free(s, w);
		return VC_ERR_NOMEM;
	}
	return VC_OK;
}

void csg_use_tree(const vc_scene *s, csg_scratch *w, const node *nodes,
                  int32_t root)
{
	w->nodes = nodes ? nodes : s->nodes;
	w->root = nodes ? root : s->nnodes - 1;
}

void csg_scratch_free(const vc_scene *s, csg_scratch *w)
{
	size_t depth = (size_t)s->depth;
	vc__free(s, w->cand, sizeof(cand) * 2 * (size_t)s->nsurf);
	vc__free(s, w->stack, sizeof(int32_t) * (depth + 2 + (size_t)s->nprims));
	vc__free(s, w->frames, sizeof(struct csg_frame) * (depth + 1));
	vc__free(s, w->stamp, sizeof(uint32_t) * (size_t)s->nsurf);
	vc__free(s, w->cand_at, sizeof(int32_t) * (size_t)s->nsurf);
	span_scratch_free(s, &w->span);
	memset(w, 0, sizeof *w);
}

/* A new stamp for the next ray; the stamps are reset when it wraps. */
static void next_ray(const vc_scene *s, csg_scratch *w)
{
	if (++w->ray == 0) {
		memset(w->stamp, 0, sizeof(uint32_t) * (size_t)s->nsurf);
		w->ray = 1;
	}
}

static bool point_in_env(const vc_scene *s, csg_scratch *w, const node *n,
                         const double p[3])
{
	if (n->env.r == INFINITY)
		return true;
	if (n->env.r < 0)
		return false;
	w->count.envelope_tests++;
	double r = n->env.r + s->tol, q[3];
	v3_sub(q, p, n->env.c);
	return v3_dot(q, q) <= r * r;
}

/* Whether the ray meets the envelope somewhere in [tmin, tmax]; d is of
 * unit length. */
static bool ray_in_env(const vc_scene *s, csg_scratch *w, const node *n,
                       const double o[3], const double d[3], double tmin,
                       double tmax)
{
	if (n->env.r < INFINITY)
		w->count.envelope_tests++;
	return span_env_meets(&n->env, s->tol, o, d, tmin, tmax);
}

static unsigned prim_classify(const vc_scene *s, const prim *pr,
                              const double p[3], int32_t on)
{
	unsigned mask = 3;
	for (int32_t k = 0; k < pr->count && mask; k++) {
		const surfref *r = &s->refs[pr->first + k];
		if (r->surf == on) {
			mask &= r->sign > 0 ? 1u : 2u;
		} else {
			double f = quad_eval(&s->surf[r->surf], p);
			if (!(r->sign > 0 ? f <= 0 : f >= 0))
				mask = 0;
		}
	}
	return mask;
}

/* Every material, for classify's only: VC_NO_MATERIAL (-1) is one too,
 * the default grey's. */
#define ANY_MATERIAL INT32_MIN

/* With only a material, the primitives of the others count as empty. */
static unsigned classify(const vc_scene *s, csg_scratch *w, const node *nodes,
                         int32_t root, const double p[3], int32_t on,
                         int32_t only)
{
	struct csg_frame *st = w->frames;
	int32_t sp = 0, n = root;
	unsigned val;
	w->count.inclusion_tests++;
	for (;;) {
		const node *nd = &nodes[n];
		if (!point_in_env(s, w, nd, p)) {
			val = 0;
		} else if (nd->op == N_LEAF) {
			const prim *pr = &s->prims[nd->left];
			val = only == ANY_MATERIAL || pr->material == only ?
			      prim_classify(s, pr, p, on) : 0;
		} else {
			st[sp].node = n;
			st[sp].phase = 0;
			sp++;
			n = nd->left;
			continue;
		}
		/* hand val up until a frame needs its right child */
		for (;;) {
			if (sp == 0)
				return val;
			struct csg_frame *f = &st[sp - 1];
			const node *pn = &nodes[f->node];
			if (f->phase == 0) {
				/* short cuts: nothing on the right can change these */
				if ((pn->op == N_UNION && val == 3) ||
				    (pn->op != N_UNION && val == 0)) {
					sp--;
					continue;
				}
				f->left = (uint8_t)val;
				f->phase = 1;
				n = pn->right;
				break;
			}
			unsigned l = f->left;
			if (pn->op == N_UNION)
				val = l | val;
			else if (pn->op == N_INTERSECTION)
				val = l & val;
			else
				val = l & ~val & 3u;
			sp--;
		}
	}
}

unsigned csg_classify(const vc_scene *s, csg_scratch *w, const double p[3],
                      int32_t on)
{
	return classify(s, w, w->nodes, w->root, p, on, ANY_MATERIAL);
}

int32_t csg_surface_cands(const vc_scene *s, csg_scratch *w, int32_t surf,
                          const double o[3], const double d[3], double tmin,
                          double tmax, cand *cands, int32_t n)
{
	double t[2];
	int shape;
	w->count.surface_tests++;
	int k = span_quad(s, &w->span, surf, o, d, t, &shape);
	for (int i = 0; i < k; i++) {
		/* a tangent ray's double root is one point */
		if (i == 1 && t[1] == t[0])
			break;
		if (t[i] > tmin && t[i] < tmax) {
			cands[n].t = t[i];
			cands[n].surf = surf;
			n++;
		}
	}
	return n;
}

static int cmp_cand(const void *x, const void *y)
{
	const cand *a = x, *b = y;
	if (a->t != b->t)
		return a->t < b->t ? -1 : 1;
	return (a->surf > b->surf) - (a->surf < b->surf);
}

void csg_sort_cands(cand *c, int32_t n)
{
	if (n > 24) {
		qsort(c, (size_t)n, sizeof *c, cmp_cand);
		return;
	}
	for (int32_t i = 1; i < n; i++) {
		cand x = c[i];
		int32_t j = i;
		while (j > 0 && cmp_cand(&x, &c[j - 1]) < 0) {
			c[j] = c[j - 1];
			j--;
		}
		c[j] = x;
	}
}

bool csg_resolve(const vc_scene *s, csg_scratch *w, const double o[3],
                 const double d[3], cand *cands, int32_t n, csg_hit *hit)
{
	csg_sort_cands(cands, n);
	for (int32_t i = 0; i < n; i++) {
		double p[3];
		v3_madd(p, o, cands[i].t, d);
		unsigned m = csg_classify(s, w, p, cands[i].surf);
		if (m == 1 || m == 2) {
			hit->t = cands[i].t;
			hit->surf = cands[i].surf;
			hit->side = (uint8_t)m;
			return true;
		}
	}
	return false;
}

/* Whether primitive pr bounds surface surf with the solid on side. */
static bool bounds_on_side(const vc_scene *s, const prim *pr, int32_t surf,
                           unsigned side)
{
	for (int32_t k = 0; k < pr->count; k++) {
		const surfref *r = &s->refs[pr->first + k];
		if (r->surf == surf && (r->sign > 0) == (side == 1))
			return true;
	}
	return false;
}

/* Intersects the surfaces of leaf pr not yet stamped for this ray,
 * noting where each one's roots start in w->cand. */
static int32_t leaf_cands(const vc_scene *s, csg_scratch *w, const prim *pr,
                          const double o[3], const double d[3], double tmin,
                          double tmax, int32_t n)
{
	for (int32_t k = 0; k < pr->count; k++) {
		int32_t sf = s->refs[pr->first + k].surf;
		if (w->stamp[sf] == w->ray)
			continue;
		w->stamp[sf] = w->ray;
		w->cand_at[sf] = n;
		n = csg_surface_cands(s, w, sf, o, d, tmin, tmax, w->cand, n);
	}
	return n;
}

/* Whether the ray meets leaf pr: a root of one of its surfaces, gathered
 * for this ray by whichever leaf came first, on pr's closure.  Surfaces
 * stamped before gathering began (known ones) have no roots noted and
 * are passed over: their roots were judged already. */
static bool leaf_met(const vc_scene *s, csg_scratch *w, const prim *pr,
                     const double o[3], const double d[3], int32_t n)
{
	for (int32_t k = 0; k < pr->count; k++) {
		int32_t sf = s->refs[pr->first + k].surf;
		int32_t at = w->cand_at[sf];
		if (at < 0)
			continue;
		for (int32_t i = at; i < n && w->cand[i].surf == sf; i++) {
			double p[3];
			v3_madd(p, o, w->cand[i].t, d);
			if (prim_classify(s, pr, p, sf) != 0)
				return true;
		}
	}
	return false;
}

/* Gathers into w->cand the roots in (tmin, tmax) of every leaf whose
 * envelope the ray meets, but the leaves bounding front's surface on the
 * solid's side (front may be NULL) and surfaces already stamped for this
 * ray.  The solid lies inside the union of its positive primitives, so
 * unless the ray starts inside one (origin_in_positive), leaves under the
 * right side of a difference are tried only once the ray is seen to meet
 * a positive primitive (a root on its closure); when it meets none, false:
 * the ray misses the solid there. */
static bool gather(const vc_scene *s, csg_scratch *w, const double o[3],
                   const double d[3], double tmin, double tmax,
                   const csg_hit *front, bool origin_in_positive, int32_t *count)
{
	int32_t sp = 0, n = 0, nneg = 0;
	int32_t *neg = w->stack + s->depth + 2;
	bool entered = origin_in_positive;
	w->stack[sp++] = w->root;
	while (sp > 0) {
		const node *nd = &w->nodes[w->stack[--sp]];
		if (!ray_in_env(s, w, nd, o, d, tmin, tmax))
			continue;
		if (nd->op != N_LEAF) {
			w->stack[sp++] = nd->right;
			w->stack[sp++] = nd->left;
			continue;
		}
		const prim *pr = &s->prims[nd->left];
		if (front && bounds_on_side(s, pr, front->surf, front->side))
			continue;
		if (!pr->positive) {
			neg[nneg++] = nd->left;
			continue;
		}
		n = leaf_cands(s, w, pr, o, d, tmin, tmax, n);
		if (!entered)
			entered = leaf_met(s, w, pr, o, d, n);
	}
	*count = n;
	if (!entered)
		return false;
	for (int32_t i = 0; i < nneg; i++)
		n = leaf_cands(s, w, &s->prims[neg[i]], o, d, tmin, tmax, n);
	*count = n;
	return true;
}

bool csg_first_hit_primary(const vc_scene *s, csg_scratch *w, const double o[3],
                           const double d[3], double tmin, double tmax,
                           bool origin_in_positive, csg_hit *hit)
{
	int32_t n;
	if (w->span.iv) {
		span_tally tally = { &w->count.envelope_tests,
		                     &w->count.surface_tests };
		w->count.inclusion_tests++;
		int k = span_first_hit(s, &w->span, &tally, w->nodes, w->root, o, d,
		                       tmin, tmax, -1, 0, &hit->t, &hit->surf,
		                       &hit->side);
		if (k >= 0)
			return k;
	}
	next_ray(s, w);
	if (!gather(s, w, o, d, tmin, tmax, NULL, origin_in_positive, &n))
		return false;
	return csg_resolve(s, w, o, d, w->cand, n, hit);
}

bool csg_first_hit(const vc_scene *s, csg_scratch *w, const double o[3],
                   const double d[3], double tmin, double tmax, csg_hit *hit)
{
	return csg_first_hit_primary(s, w, o, d, tmin, tmax, true, hit);
}

bool csg_first_hit_unknown(const vc_scene *s, csg_scratch *w, const double o[3],
                           const double d[3], double tmin, const csg_hit *front,
                           const int32_t *known, int nknown,
                           bool eye_in_positive, csg_hit *hit)
{
	int32_t n;
	next_ray(s, w);
	for (int i = 0; i < nknown; i++) {
		w->stamp[known[i]] = w->ray;
		w->cand_at[known[i]] = -1;
	}
	if (!gather(s, w, o, d, tmin, front->t, front, eye_in_positive, &n))
		return false;
	return csg_resolve(s, w, o, d, w->cand, n, hit);
}

/* Whether sphere e meets the cone: the angle from the axis to the centre
 * is at most the half-angle plus the sphere's angular radius. */
static bool env_meets_cone(const vc_scene *s, csg_scratch *w, const node *n,
                           const double apex[3], const double axis[3],
                           double cos_half)
{
	if (n->env.r == INFINITY)
		return true;
	if (n->env.r < 0)
		return false;
	w->count.envelope_tests++;
	double v[3];
	v3_sub(v, n->env.c, apex);
	double dist = v3_len(v), r = n->env.r + s->tol;
	if (dist <= r)
		return true;
	double cos_t = v3_dot(v, axis) / dist;
	double th = acos(fmax(-1.0, fmin(1.0, cos_t)));
	double half = acos(fmax(-1.0, fmin(1.0, cos_half)));
	/* a little slack for the rounding of both angles */
	return th <= half + asin(r / dist) + 1e-9;
}

bool csg_cone_meets(const vc_scene *s, csg_scratch *w, const double apex[3],
                    const double axis[3], double cos_half)
{
	int32_t sp = 0;
	w->stack[sp++] = s->nnodes - 1;
	while (sp > 0) {
		const node *nd = &s->nodes[w->stack[--sp]];
		if (!env_meets_cone(s, w, nd, apex, axis, cos_half))
			continue;
		if (nd->op == N_LEAF)
			return true;
		w->stack[sp++] = nd->right;
		w->stack[sp++] = nd->left;
	}
	return false;
}

bool csg_in_positive(const vc_scene *s, const double p[3])
{
	for (int32_t i = 0; i < s->nprims; i++)
		if (s->prims[i].positive && prim_classify(s, &s->prims[i], p, -1))
			return true;
	return false;
}

/* The tolerance of a segment from p to distance tmax (csg_blocked's):
 * the coincidence tolerance plus the rounding of the world coordinates
 * its ends are given in. */
double csg_segment_tend(const vc_scene *s, const double p[3], double tmax)
{
	double ext = fmax(fabs(p[0]), fmax(fabs(p[1]), fabs(p[2])));
	if (tmax < INFINITY)
		ext += tmax;
	return s->tol + 8 * DBL_EPSILON * ext;
}

/* Which of a segment's roots of from, its starting surface, is its start
 * p itself: the one nearest 0. */
static int own_root(int nr, const double t[2])
{
	return nr == 2 && fabs(t[1]) < fabs(t[0]) ? 1 : 0;
}

/* A segment's window for spans, strictly between tend and tmax - tend and
 * but p's own root of from, into b; it counts one inclusion test and one
 * surface test (into *tests, which tally then carries). */
static void segment_window(const vc_scene *s, csg_scratch *w,
                           const double p[3], const double d[3], double tend,
                           double tmax, int32_t from, uint64_t *tests,
                           csg_bounds *b, span_tally *tally)
{
	double t[2];
	int nr = quad_roots(&s->surf[from], p, d, t);
	b->skip_t = nr > 0 ? t[own_root(nr, t)] : 0;
	b->skip_surf = nr > 0 ? from : -1;
	b->tmin = tend;
	b->tmax = tmax - tend;
	tally->envelope_tests = &w->count.envelope_tests;
	tally->surface_tests = tests;
	(*tests)++;
	w->count.inclusion_tests++;
}

/* A segment's first boundary point by spans on tree nodes[..root], in
 * segment_window's window; -1 when the spans cannot tell (the caller asks
 * the inclusion tests).  Its surface tests go to *tests. */
static int segment_span(const vc_scene *s, csg_scratch *w, const node *nodes,
                        int32_t root, const double p[3], const double d[3],
                        double tend, double tmax, int32_t from,
                        uint64_t *tests, csg_hit *hit)
{
	if (!w->span.iv)
		return -1;
	csg_bounds b;
	span_tally tally;
	segment_window(s, w, p, d, tend, tmax, from, tests, &b, &tally);
	return span_first_hit(s, &w->span, &tally, nodes, root, p, d, b.tmin,
	                      b.tmax, b.skip_surf, b.skip_t, &hit->t, &hit->surf,
	                      &hit->side);
}

bool csg_segment_bounds_in(const vc_scene *s, csg_scratch *w,
                           const node *nodes, int32_t root, const double p[3],
                           const double d[3], double tmax, int32_t from,
                           uint64_t *tests, csg_bounds *b)
{
	if (!w->span.iv)
		return false;
	span_tally tally;
	segment_window(s, w, p, d, csg_segment_tend(s, p, tmax), tmax, from, tests, b,
	               &tally);
	b->n = span_list(s, &w->span, &tally, nodes, root, p, d, b->tmin, b->tmax,
	                 &b->iv);
	return b->n >= 0;
}

bool csg_blocked(const vc_scene *s, csg_scratch *w, const double p[3],
                 const double d[3], double tmax, int32_t from)
{
	return csg_blocked_in(s, w, s->nodes, s->nnodes - 1, p, d, tmax, from);
}

bool csg_blocked_in(const vc_scene *s, csg_scratch *w, const node *nodes,
                    int32_t root, const double p[3], const double d[3],
                    double tmax, int32_t from)
{
	/* Both ends alike: a root within tend of p is p's own point, one
	 * within tend of the light the light's own (a light on a solid's
	 * surface touches it there, and its root rounds to either side of
	 * tmax): neither counts.  tend is the tolerance plus the rounding of
	 * the world coordinates the segment's ends are given in. */
	double tend = csg_segment_tend(s, p, tmax);
	csg_hit hit;
	int k = segment_span(s, w, nodes, root, p, d, tend, tmax, from,
	                     &w->count.shadow_surface_tests, &hit);
	if (k > 0)
		w->blocker = hit.surf;
	if (k >= 0)
		return k;
	int32_t sp = 0;
	next_ray(s, w);
	w->stack[sp++] = s->nnodes - 1;
	while (sp > 0) {
		const node *nd = &s->nodes[w->stack[--sp]];
		if (!ray_in_env(s, w, nd, p, d, 0, tmax))
			continue;
		if (nd->op != N_LEAF) {
			w->stack[sp++] = nd->right;
			w->stack[sp++] = nd->left;
			continue;
		}
		const prim *pr = &s->prims[nd->left];
		for (int32_t k = 0; k < pr->count; k++) {
			int32_t sf = s->refs[pr->first + k].surf;
			if (w->stamp[sf] == w->ray)
				continue;
			w->stamp[sf] = w->ray;
			double t[2];
			w->count.shadow_surface_tests++;
			int nr = quad_roots(&s->surf[sf], p, d, t);
			int skip = -1;
			if (sf == from && nr > 0)  /* the root at p itself */
				skip = own_root(nr, t);
			for (int i = 0; i < nr; i++) {
				if (i == skip || !(t[i] > tend && t[i] < tmax - tend))
					continue;
				double q[3];
				v3_madd(q, p, t[i], d);
				unsigned m = classify(s, w, s->nodes, s->nnodes - 1, q, sf,
				                      ANY_MATERIAL);
				if (m == 1 || m == 2) {
					w->blocker = sf;
					return true;
				}
			}
		}
	}
	return false;
}

bool csg_first_hit_from(const vc_scene *s, csg_scratch *w, const double p[3],
                        const double d[3], double tmax, int32_t from,
                        uint64_t *tests_into, csg_hit *hit)
{
	return csg_first_hit_from_in(s, w, s->nodes, s->nnodes - 1, p, d, tmax,
	                             from, tests_into, hit);
}

bool csg_first_hit_from_in(const vc_scene *s, csg_scratch *w,
                           const node *nodes, int32_t root, const double p[3],
                           const double d[3], double tmax, int32_t from,
                           uint64_t *tests_into, csg_hit *hit)
{
	double tend = csg_segment_tend(s, p, tmax);
	int k = segment_span(s, w, nodes, root, p, d, tend, tmax, from,
	                     tests_into, hit);
	if (k >= 0)
		return k;
	const node *keep = w->nodes;
	int32_t keep_root = w->root;
	uint64_t tests = w->count.surface_tests;
	csg_use_tree(s, w, NULL, 0);
	next_ray(s, w);
	/* from's roots are judged here, not by gather: of those, the one
	 * nearest p is p itself (csg_blocked's rule) */
	w->stamp[from] = w->ray;
	w->cand_at[from] = -1;
	int32_t n;
	gather(s, w, p, d, tend, tmax - tend, NULL, true, &n);
	double t[2];
	w->count.surface_tests++;
	int nr = quad_roots(&s->surf[from], p, d, t);
	int skip = own_root(nr, t);
	for (int i = 0; i < nr; i++)
		if (i != skip && t[i] > tend && t[i] < tmax - tend &&
		    !(i == 1 && t[1] == t[0])) {
			w->cand[n].t = t[i];
			w->cand[n].surf = from;
			n++;
		}
	bool found = csg_resolve(s, w, p, d, w->cand, n, hit);
	w->nodes = keep;
	w->root = keep_root;
	*tests_into += w->count.surface_tests - tests;
	w->count.surface_tests = tests;
	return found;
}

bool csg_owners_mixed(const vc_scene *s, int32_t surf)
{
	int32_t a = s->owner_first[surf], b = s->owner_first[surf + 1];
	for (int32_t i = a + 1; i < b; i++)
		if (s->prims[s->owners[i]].material != s->prims[s->owners[a]].material)
			return true;
	return false;
}

int32_t csg_owner(const vc_scene *s, csg_scratch *w, const csg_hit *hit,
                  const double p[3])
{
	int32_t a = s->owner_first[hit->surf], b = s->owner_first[hit->surf + 1];
	if (b - a <= 1)
		return s->owners[a];
	/* a face merged from solids of several materials is the one whose
	 * solid alone has p on its boundary: a primitive's own half-spaces
	 * may hold far beyond its solid (a slab that an intersection cuts) */
	bool mixed = csg_owners_mixed(s, hit->surf);
	int32_t first = -1;
	for (int32_t i = a; i < b; i++) {
		const prim *pr = &s->prims[s->owners[i]];
		if (!prim_classify(s, pr, p, hit->surf))
			continue;
		if (!mixed)
			return s->owners[i];
		if (first < 0)
			first = s->owners[i];
		unsigned m = classify(s, w, s->nodes, s->nnodes - 1, p, hit->surf,
		                      pr->material);
		if (m == 1 || m == 2)
			return s->owners[i];
	}
	return first >= 0 ? first : s->owners[a];
}

void csg_normal(const vc_scene *s, const csg_hit *hit, const double p[3],
                double n[3])
{
	const surface *sf = &s->surf[hit->surf];
	quad_gradient(sf, p, n);
	if (sf->kind == SURF_CONE) {
		/* Within the tolerance of the apex the gradient vanishes (a ray
		 * down the axis gets exactly 0) or points where rounding puts
		 * it: take the axis there, out of the apex, away from the nappe
		 * z' >= 0 that cone primitives use; it lies in the cone of
		 * outward normals at the apex. */
		const double *m = sf->m;
		double q[3], k2 = 0;
		quad_local(sf, p, q);
		for (int i = 0; i < 12; i++)
			k2 += i % 4 == 3 ? 0 : m[i] * m[i];
		if (v3_dot(q, q) <= s->tol * s->tol * k2)
			v3_set(n, -m[8], -m[9], -m[10]);
	}
	v3_normalize(n);
	if (hit->side == 2)
		v3_scale(n, n, -1);
}
