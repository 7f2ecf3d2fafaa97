/*
 * cert_light.c - the shadow certificate.
 *
 * The shadow rays of a certified block run from its hits, which lie in
 * the hull of hits->v, to a point light lp: within the pyramid from lp to
 * that hull.  Where the solid is on the convex side K of surf (a plane, or
 * the inside of a sphere or cylinder) and lp is clearly outside K, each
 * ray leaves K at its start, so a primitive inside K has no point on it
 * past the start's own root; every other positive primitive the pyramid
 * keeps off by need, as the eye's pyramid does.  Then the solid has no
 * boundary point on any of those rays: every pixel is lit, as csg_blocked
 * finds.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cert.h"
#include "quadric.h"
#include "vec.h"


/* Whether lp is outside K, the side hits->sign of surf, by a clear angle
 * from every hit (more than 5.7 degrees: then a shadow ray's own root of
 * surf is within rounding of its start, far inside csg_blocked's end
 * tolerance), and K is convex. */
#define LIT_COS 0.1

static bool light_leaves(const vc_scene *s, int32_t surf, const prune_hits *h,
                         const double lp[3], double need)
{
	const surface *sf = &s->surf[surf];
	if (sf->kind == SURF_PLANE) {
		double far = 0;
		for (int k = 0; k < h->nv; k++)
			far = dmax(far, v3_dist(lp, h->v[k]));
		return h->sign * quad_eval(sf, lp) >
		       LIT_COS * v3_len(sf->n) * far + need;
	}
	if ((sf->kind != SURF_SPHERE && sf->kind != SURF_CYLINDER) || h->sign < 0)
		return false;
	/* on the unit sphere (circle), x . (L - x) = x . L - 1 is linear in x:
	 * the hull's vertices bound it over the hits */
	double L[3], lo = INFINITY, wide = 0;
	quad_local(sf, lp, L);
	if (sf->kind == SURF_CYLINDER)
		L[2] = 0;
	for (int k = 0; k < h->nv; k++) {
		double x[3];
		quad_local(sf, h->v[k], x);
		if (sf->kind == SURF_CYLINDER)
			x[2] = 0;
		lo = dmin(lo, v3_dot(x, L) - 1);
		wide = dmax(wide, v3_dist(x, L));
	}
	return lo > LIT_COS * wide && isfinite(wide);
}

/* The pyramid from lp to the hull of hits->v: for a plane's quadrilateral
 * (corners in ring order) its four sides, for a quadric's slab only its
 * extent along the mean direction; its far plane is surf's plane. */
static void light_pyramid(const vc_scene *s, int32_t surf, const prune_hits *h,
                          const double lp[3], pyramid *py)
{
	double mean[3] = { 0, 0, 0 }, e[HULL_MAX][3];
	for (int k = 0; k < h->nv; k++) {
		v3_sub(e[k], h->v[k], lp);
		v3_add(mean, mean, e[k]);
	}
	v3_copy(py->axis, mean);
	v3_normalize(py->axis);
	cert_pyramid_extent(lp, (const double (*)[3])h->v, h->nv, py);
	py->apex = lp;
	py->nside = 0;
	const surface *sf = &s->surf[surf];
	if (sf->kind != SURF_PLANE) {
		py->far.slack = INFINITY;
		return;
	}
	if (h->nv == 4)
		cert_pyramid_sides((const double (*)[3])e, mean, py);
	v3_scale(py->far.n, sf->n, h->sign);
	v3_copy(py->far.p, h->v[0]);
	py->far.slack = 1e-12 * (v3_len(h->v[0]) + v3_dist(lp, h->v[0])) + s->tol;
}

/* What a shadow certificate asks of each leaf. */
typedef struct lit_query {
	const vc_scene *s;
	const prune_ctx *pc;
	int32_t surf;
	const prune_hits *h;
	const double *lp;
	const pyramid *py;   /* several hits: the pyramid to lp */
	double L[3], len;    /* one hit: the segment to lp */
	double need;
	/* NULL, or the hull of the rays' points outside a carving part's
	 * plane, which leaves are then asked about instead of the rays */
	const double (*part)[3];
	int npart;
} lit_query;

/* The rays' hull: the light, then the hits' hull; the count, into p. */
static int lit_points(const lit_query *lq, double (*p)[3])
{
	v3_copy(p[0], lq->lp);
	for (int k = 0; k < lq->h->nv; k++)
		v3_copy(p[k + 1], lq->h->v[k]);
	return lq->h->nv + 1;
}

/* Whether primitive pr keeps off the hull of q[0..nq), by its box or a
 * plane of it. */
static bool keeps_off_hull(const lit_query *lq, const prim *pr,
                           const sphere_env *env, const double (*q)[3],
                           int nq)
{
	double bx[8][3];
	const double (*box)[3] = cert_box(lq->s, lq->pc, pr, env, bx);
	return nq == 0 || (box && cert_box_apart(q, nq, NULL, 0, box, lq->need)) ||
	       cert_plane_keeps_off(lq->s, lq->pc, pr, q[0], q + 1, nq - 1, NULL, 0,
	                            lq->need);
}

/* Whether the shadow rays miss intersection nd of a half-space leaf and a
 * bounded one: the part of their hull inside the plane (grown by need)
 * kept off the other by its box or a plane of it (a rib's box where its
 * slanted plane cuts it away, above the plate beside it). */
static bool cut_missed(const lit_query *lq, const node *nd)
{
	const vc_scene *s = lq->s;
	const node *a = &s->nodes[nd->left], *b = &s->nodes[nd->right];
	if (a->op != N_LEAF || b->op != N_LEAF)
		return false;
	if (a->env.r < INFINITY) {
		const node *t = a;
		a = b;
		b = t;
	}
	const prim *half = &s->prims[a->left], *other = &s->prims[b->left];
	const surfref *r = &s->refs[half->first];
	if (lq->part || a->env.r < INFINITY || !(b->env.r < INFINITY) ||
	    half->count != 1 || s->surf[r->surf].kind != SURF_PLANE)
		return false;
	double p[HULL_MAX + 1][3], q[CLIP_OUT][3];
	int np = lit_points(lq, p);
	int nq = cert_clipped_part(&s->surf[r->surf], -r->sign, lq->need,
	                           (const double (*)[3])p, np, q);
	return keeps_off_hull(lq, other, &b->env, (const double (*)[3])q, nq);
}

/* The planes of node i when it is a convex part of planes (primitives of
 * planes, intersected), appended to pl[*n..CARVE_PLANES); false if not. */
#define CARVE_PLANES 8
static bool carver_planes(const vc_scene *s, int32_t i, surfref *pl, int *n)
{
	const node *nd = &s->nodes[i];
	if (nd->op == N_INTERSECTION)
		return carver_planes(s, nd->left, pl, n) &&
		       carver_planes(s, nd->right, pl, n);
	if (nd->op != N_LEAF)
		return false;
	const prim *pr = &s->prims[nd->left];
	for (int32_t j = 0; j < pr->count; j++) {
		const surfref *r = &s->refs[pr->first + j];
		if (*n == CARVE_PLANES || s->surf[r->surf].kind != SURF_PLANE)
			return false;
		pl[(*n)++] = *r;
	}
	return true;
}

static bool lit_missed(const lit_query *lq, int32_t i);

/* Whether the shadow rays (or the part of their hull lq holds) miss
 * difference nd whose right is a convex part of planes: the part of their
 * hull outside each of its planes kept off the left (a cut face lit
 * through the window that cut it; the hits' own plane is left out when
 * the rays leave it into the part), which may be carved in turn. */
static bool carve_missed(const lit_query *lq, const node *nd)
{
	const vc_scene *s = lq->s;
	surfref pl[CARVE_PLANES];
	int npl = 0;
	if ((lq->part && lq->npart > CLIP_IN) ||
	    !carver_planes(s, nd->right, pl, &npl))
		return false;
	/* the rays' hull, or the part of it a carver further up left */
	double rays[HULL_MAX + 1][3], q[CLIP_OUT][3];
	const double (*p)[3] = lq->part;
	int np = lq->npart;
	if (!p) {
		np = lit_points(lq, rays);
		p = (const double (*)[3])rays;
	}
	for (int j = 0; j < npl; j++) {
		if (pl[j].surf == lq->surf && pl[j].sign == -lq->h->sign)
			continue;
		lit_query part = *lq;
		part.npart = cert_clipped_part(&s->surf[pl[j].surf], pl[j].sign, lq->need,
		                               p, np, q);
		part.part = (const double (*)[3])q;
		if (part.npart > 0 && !lit_missed(&part, nd->left))
			return false;
	}
	return true;
}

/* Whether node i of the scene's tree has no point on the shadow rays
 * (tree_missed's rule), each operand asked only when the other leaves the
 * answer open: a difference's right never.  The recursion is as deep as
 * the tree, which PRUNE_LIT_MAX_NODES bounds. */
static bool lit_missed(const lit_query *lq, int32_t i)
{
	const vc_scene *s = lq->s;
	const node *nd = &s->nodes[i];
	if (nd->op == N_UNION)
		return lit_missed(lq, nd->left) && lit_missed(lq, nd->right);
	if (nd->op == N_INTERSECTION)
		return lit_missed(lq, nd->left) || lit_missed(lq, nd->right) ||
		       cut_missed(lq, nd);
	if (nd->op != N_LEAF)
		return lit_missed(lq, nd->left) || carve_missed(lq, nd);
	/* a half-space the pyramid misses misses its intersection too,
	 * covering or not (a rib's slanted cut); other leaves that do not
	 * cover the solid cannot keep it off */
	const prim *pr = &s->prims[nd->left];
	if (!pr->positive && nd->env.r < INFINITY)
		return false;
	const prune_hits *h = lq->h;
	for (int32_t j = 0; j < pr->count; j++) {
		const surfref *rf = &s->refs[pr->first + j];
		if (rf->surf == lq->surf && rf->sign == h->sign)
			return true;  /* inside K, which the rays leave at once */
	}
	if (lq->part)
		return keeps_off_hull(lq, pr, &nd->env, lq->part, lq->npart);
	const double (*v)[3] = (const double (*)[3])h->v;
	return h->nv == 1 ? cert_segment_misses(s, lq->pc, pr, &nd->env, v[0], false,
	                                        lq->L, lq->len, lq->need)
	                  : cert_pyramid_misses(s, lq->pc, pr, &nd->env, lq->lp, v,
	                                        h->nv, lq->py, lq->need);
}

bool prune_certify_lit(const vc_scene *s, const prune_ctx *pc, int32_t surf,
                       const prune_hits *h, const double lp[3])
{
	int32_t n = s->nnodes;
	double need = CERT_TOL * s->tol;
	if (n == 0 || n > PRUNE_LIT_MAX_NODES || h->nv == 0 ||
	    !light_leaves(s, surf, h, lp, need))
		return false;
	pyramid py;
	lit_query lq = { s, pc, surf, h, lp, &py, { 0, 0, 0 }, 0, need, NULL, 0 };
	if (h->nv == 1) {
		v3_sub(lq.L, lp, h->v[0]);
		lq.len = v3_normalize(lq.L);
	} else {
		light_pyramid(s, surf, h, lp, &py);
	}
	return lit_missed(&lq, n - 1);
}
