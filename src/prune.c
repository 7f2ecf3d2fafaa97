/*
 * prune.c - per-region pruning of the CSG tree (in the spirit of Keeter's
 * per-tile pruning of implicit surfaces, applied to rays).
 *
 * Footprints.  Every primitive gets a convex box around it, inflated well
 * beyond the rounding of its half-space tests: the parallelepiped of its
 * own planes for a box, its local frame's box for a sphere, cylinder or
 * cone, and the cube around its envelope sphere.  Where the box lies in
 * front of the eye, the central projection of its corners bounds every ray
 * that can meet the primitive; a ray outside that rectangle (by a margin of
 * a hundredth of a pixel) misses it, so at every point of such a ray the
 * primitive classifies as outside.  A node's rectangle follows from its
 * children's (union: their bounding box; intersection: their overlap;
 * difference: the left one's).  Replacing by the empty set the nodes a
 * region's rays cannot meet then changes no answer of the inclusion test
 * and no candidate that could win, for any ray of the region: the pruned
 * tree is exact, not an approximation.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cert.h"
#include "quadric.h"
#include "vec.h"


/* Scenes of up to this many primitives keep each one's box (192 bytes)
 * for the block certificates. */
#define PRUNE_BOX_CACHE 65536


static bool rect_empty(const prune_rect *a)
{
	return a->x0 > a->x1 || a->y0 > a->y1;
}

static prune_rect rect_meet(prune_rect a, const prune_rect *b)
{
	a.x0 = fmax(a.x0, b->x0);
	a.y0 = fmax(a.y0, b->y0);
	a.x1 = fmin(a.x1, b->x1);
	a.y1 = fmin(a.y1, b->y1);
	return a;
}

static prune_rect rect_join(prune_rect a, const prune_rect *b)
{
	if (rect_empty(&a))
		return *b;
	if (rect_empty(b))
		return a;
	a.x0 = fmin(a.x0, b->x0);
	a.y0 = fmin(a.y0, b->y0);
	a.x1 = fmax(a.x1, b->x1);
	a.y1 = fmax(a.y1, b->y1);
	return a;
}

/* NaN-safe: a rectangle with NaN in it meets everything. */
static bool rect_meets(const prune_rect *a, const prune_rect *r)
{
	return !(a->x1 < r->x0 || a->x0 > r->x1 || a->y1 < r->y0 || a->y0 > r->y1);
}

/* The pixel rectangle of the rays that may meet the convex hull of pts. */
static prune_rect project(const cam_basis *c, const double (*pts)[3], int n)
{
	prune_rect r = nothing;
	for (int i = 0; i < n; i++) {
		double v[3];
		v3_sub(v, pts[i], c->eye);
		double z = v3_dot(v, c->w), len = v3_len(v);
		/* a corner beside or behind the eye: rays in every direction */
		if (!(z > 1e-9 * len) || !isfinite(z))
			return whole;
		double sx = v3_dot(v, c->u) / z, sy = v3_dot(v, c->v) / z;
		double px = (sx / c->sx + 1) * c->width / 2 - 0.5;
		double py = (1 - sy / c->sy) * c->height / 2 - 0.5;
		r.x0 = fmin(r.x0, px);
		r.x1 = fmax(r.x1, px);
		r.y0 = fmin(r.y0, py);
		r.y1 = fmax(r.y1, py);
	}
	/* the rounding of the pixel rays and of the projection itself */
	double mx = 0.01 + 1e-9 * (fabs(r.x0) + fabs(r.x1));
	double my = 0.01 + 1e-9 * (fabs(r.y0) + fabs(r.y1));
	r.x0 -= mx;
	r.x1 += mx;
	r.y0 -= my;
	r.y1 += my;
	if (!isfinite(r.x0 + r.x1 + r.y0 + r.y1))
		return whole;
	return r;
}

/* The 8 corners of the local box lo..hi mapped to the world by inv. */
static void box_corners(const double inv[12], const double lo[3],
                        const double hi[3], double out[8][3])
{
	for (int k = 0; k < 8; k++) {
		double q[3] = { k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1],
		                k & 4 ? hi[2] : lo[2] };
		m34_point(out[k], inv, q);
	}
}

/* A bound on the norm of a sphere's or cylinder's local map (the rows
 * that its f reads): the largest eigenvalue of their Gram matrix, exact
 * for two rows, by Gershgorin for three. */
static double op_norm(const surface *sf)
{
	const double *m = sf->m;
	int rows = sf->kind == SURF_CYLINDER ? 2 : 3;
	double g[3][3];
	for (int i = 0; i < rows; i++)
		for (int j = 0; j < rows; j++)
			g[i][j] = m[4 * i] * m[4 * j] + m[4 * i + 1] * m[4 * j + 1] +
			          m[4 * i + 2] * m[4 * j + 2];
	double lam = 0;
	if (rows == 2) {
		double h = 0.5 * (g[0][0] - g[1][1]);
		lam = 0.5 * (g[0][0] + g[1][1]) + sqrt(h * h + g[0][1] * g[0][1]);
	} else {
		for (int i = 0; i < 3; i++)
			lam = fmax(lam, fabs(g[i][0]) + fabs(g[i][1]) + fabs(g[i][2]));
	}
	return sqrt(lam) * (1 + 1e-9);
}

static double frobenius(const double m[12])
{
	double f = 0;
	for (int i = 0; i < 12; i++)
		if (i % 4 != 3)
			f += m[i] * m[i];
	return sqrt(f);
}

/* The half-space N.(p - at) <= D of ref, pushed out by margin, about the
 * point at (the surfaces' anchors keep their digits there). */
static void outer_plane(const vc_scene *s, const surfref *r, const double at[3],
                        double margin, double N[3], double *D)
{
	const surface *sf = &s->surf[r->surf];
	double k = r->sign > 0 ? 1 : -1, shift[3];
	v3_sub(shift, sf->o, at);
	v3_scale(N, sf->n, k);
	*D = k * (sf->rel[0] - v3_dot(sf->n, shift)) + margin;
}

/* The margin by which a primitive's box is inflated: far beyond the
 * rounding of any half-space test near it. */
static double world_margin(const vc_scene *s, const sphere_env *e,
                           const double at[3])
{
	return 4 * s->tol + 64 * DBL_EPSILON * (v3_dist(e->c, at) + e->r);
}

int prune_prim_box(const vc_scene *s, const prim *pr, const sphere_env *e,
                   double out[8][3])
{
	const surfref *refs = &s->refs[pr->first];
	if (pr->count < 1)
		return 0;
	const surface *q = &s->surf[refs[0].surf];
	const double *at = q->o;
	double margin = world_margin(s, e, at);
	if (pr->kind == B_BOX && pr->count == 6) {
		double N[6][3], D[6];
		for (int i = 0; i < 6; i++) {
			if (s->surf[refs[i].surf].kind != SURF_PLANE)
				return 0;
			outer_plane(s, &refs[i], at, margin, N[i], &D[i]);
		}
		for (int k = 0; k < 8; k++) {
			int a = k & 1, b = 2 + (k >> 1 & 1), c = 4 + (k >> 2 & 1);
			double bc[3], ca[3], ab[3];
			v3_cross(bc, N[b], N[c]);
			v3_cross(ca, N[c], N[a]);
			v3_cross(ab, N[a], N[b]);
			double det = v3_dot(N[a], bc);
			if (!(fabs(det) > 1e-6))
				return 0;
			for (int i = 0; i < 3; i++)
				out[k][i] = at[i] + (D[a] * bc[i] + D[b] * ca[i] +
				                     D[c] * ab[i]) / det;
		}
		return 8;
	}
	/* the anchored local map x -> L x + rel, x = p - at, and its inverse */
	double amap[12], inv[12];
	for (int i = 0; i < 3; i++) {
		for (int j = 0; j < 3; j++)
			amap[4 * i + j] = q->m[4 * i + j];
		amap[4 * i + 3] = q->rel[i];
	}
	if (q->kind == SURF_PLANE || !m34_invert(inv, amap))
		return 0;
	/* local rounding: the map's gain times the size of the coordinates */
	double mu = 1e-9 + 64 * DBL_EPSILON *
	            (frobenius(q->m) * (v3_dist(e->c, at) + e->r) +
	             v3_len(q->rel));
	if (!(mu < 1e-3))
		return 0;
	double lo[3], hi[3];
	int n = 0;
	if (pr->kind == B_SPHERE && pr->count == 1 && q->kind == SURF_SPHERE) {
		v3_set(lo, -1 - mu, -1 - mu, -1 - mu);
		v3_set(hi, 1 + mu, 1 + mu, 1 + mu);
		n = 8;
	} else if ((pr->kind == B_CYLINDER || pr->kind == B_CONE) &&
	           pr->count == 3 &&
	           (q->kind == SURF_CYLINDER || q->kind == SURF_CONE)) {
		/* the caps cut the local axis a + z b (about at) at z0, z1 */
		double a[3], b[3], z[2];
		double o0[3] = { 0, 0, 0 }, o1[3] = { 0, 0, 1 };
		m34_point(a, inv, o0);
		m34_point(b, inv, o1);
		v3_sub(b, b, a);
		for (int i = 0; i < 2; i++) {
			if (s->surf[refs[1 + i].surf].kind != SURF_PLANE)
				return 0;
			double N[3], D;
			outer_plane(s, &refs[1 + i], at, margin, N, &D);
			double nb = v3_dot(N, b);
			if (!(fabs(nb) > 1e-12 * v3_len(b)))
				return 0;
			z[i] = (D - v3_dot(N, a)) / nb;
		}
		double z0 = fmin(z[0], z[1]), z1 = fmax(z[0], z[1]);
		double rxy = q->kind == SURF_CYLINDER ? 1 : fmax(fabs(z0), fabs(z1));
		rxy = rxy * (1 + mu) + mu;
		v3_set(lo, -rxy, -rxy, z0 - mu * (1 + fabs(z0)));
		v3_set(hi, rxy, rxy, z1 + mu * (1 + fabs(z1)));
		if (!isfinite(lo[2] + hi[2] + rxy))
			return 0;
		n = 8;
	}
	if (n == 0)
		return 0;
	box_corners(inv, lo, hi, out);
	for (int k = 0; k < 8; k++)
		v3_add(out[k], out[k], at);
	return 8;
}

static prune_rect leaf_rect(const vc_scene *s, const cam_basis *c,
                            const node *nd, prune_ctx *pc)
{
	const sphere_env *e = &nd->env;
	if (e->r < 0)
		return nothing;
	if (!(e->r < INFINITY))
		return whole;
	double pts[8][3];
	double h = e->r + 2 * s->tol;
	for (int k = 0; k < 8; k++)
		v3_set(pts[k], e->c[0] + (k & 1 ? h : -h), e->c[1] + (k & 2 ? h : -h),
		       e->c[2] + (k & 4 ? h : -h));
	prune_rect r = project(c, (const double (*)[3])pts, 8);
	if (nd->op == N_LEAF &&
	    prune_prim_box(s, &s->prims[nd->left], e, pts) == 8) {
		prune_rect b = project(c, (const double (*)[3])pts, 8);
		r = rect_meet(r, &b);
		if (pc->box && pc->has_box) {
			memcpy(pc->box[nd->left], pts, sizeof pts);
			pc->has_box[nd->left] = 1;
		}
	}
	return r;
}


/* Per node, from the root down: whether with it in (CARVE_IN_OUT), or
 * out (CARVE_OUT_OUT), the tree is out, every leaf outside it being as
 * val says (NULL: unknown; val holds each node's three-valued membership
 * from its leaves'); so a node CARVE_IN_OUT carves.  Loose: whether it
 * may in a region's tree, where the other side of a union, or the right
 * of a difference, may be empty.  Post-order: parents come after their
 * children. */

static int32_t carve_flags(int op, int a, int b, int32_t f)
{
	int v = tri_op(op, a, b);
	return (v == TRI_IN && f & CARVE_IN_OUT) || (v == TRI_OUT && f & CARVE_OUT_OUT);
}

void prune_carving(const node *in, int32_t n, bool loose, const int8_t *val,
                   int32_t *flag)
{
	flag[n - 1] = CARVE_OUT_OUT;
	for (int32_t i = n - 1; i >= 0; i--) {
		const node *nd = &in[i];
		if (nd->op == N_LEAF)
			continue;
		int32_t f = flag[i];
		int op = nd->op;
		if (!val && !loose) {
			/* every other leaf unknown: a union is in where a child is,
			 * an intersection out where a child is, a difference out
			 * where its left is out or its right in */
			int32_t out = f & CARVE_OUT_OUT ? CARVE_IN_OUT : 0;
			flag[nd->left] = op == N_UNION ? f & CARVE_IN_OUT : f & CARVE_OUT_OUT;
			flag[nd->right] = op == N_UNION ? f & CARVE_IN_OUT :
			                  op == N_INTERSECTION ? f & CARVE_OUT_OUT : out;
			continue;
		}
		int vl = val ? val[nd->left] : TRI_UNKNOWN;
		int vr = val ? val[nd->right] : TRI_UNKNOWN;
		if (loose && op != N_INTERSECTION)
			vr = TRI_OUT;
		if (loose && op == N_UNION)
			vl = TRI_OUT;
		flag[nd->left] = (carve_flags(op, TRI_IN, vr, f) ? CARVE_IN_OUT : 0) |
		                 (carve_flags(op, TRI_OUT, vr, f) ? CARVE_OUT_OUT : 0);
		flag[nd->right] = (carve_flags(op, vl, TRI_IN, f) ? CARVE_IN_OUT : 0) |
		                  (carve_flags(op, vl, TRI_OUT, f) ? CARVE_OUT_OUT : 0);
	}
}

void prune_known_values(const node *in, int32_t n, const int32_t *leaf_out,
                        int8_t *val)
{
	for (int32_t i = 0; i < n; i++)
		val[i] = (int8_t)(in[i].op != N_LEAF ?
		         tri_op(in[i].op, val[in[i].left], val[in[i].right]) :
		         leaf_out[i] ? TRI_OUT : TRI_UNKNOWN);
}

bool prune_convex_ref(const vc_scene *s, const surfref *r)
{
	int k = s->surf[r->surf].kind;
	return k == SURF_PLANE ||
	       (r->sign > 0 && (k == SURF_SPHERE || k == SURF_CYLINDER));
}

/* pc->carver for pr, from pc->feye: CARVER_MAY when it is outside the
 * covering primitives and its half-spaces convex (planes, the insides of
 * spheres and cylinders), and CARVER_EYE too when it holds the eye inside
 * each by a margin. */
static uint8_t carver_bits(const vc_scene *s, const prune_ctx *pc,
                           const prim *pr, int32_t flags)
{
	/* a single plane the tree is out outside of, the eye outside it */
	const surfref *r0 = &s->refs[pr->first];
	uint8_t out = pr->count == 1 && flags & CARVE_OUT_OUT &&
	              s->surf[r0->surf].kind == SURF_PLANE &&
	              r0->sign * pc->feye[r0->surf] > CERT_TOL * s->tol ?
	              CARVER_OUT : 0;
	if (pr->positive || !(flags & CARVE_IN_OUT))
		return out;
	uint8_t bits = out | CARVER_MAY | CARVER_EYE;
	for (int32_t j = 0; j < pr->count; j++) {
		const surfref *r = &s->refs[pr->first + j];
		if (!prune_convex_ref(s, r))
			return out;
		if (!(r->sign * pc->feye[r->surf] < -CERT_TOL * s->tol * pc->gain[r->surf]))
			bits = out | CARVER_MAY;
	}
	return bits;
}

vc_status prune_setup(const vc_scene *s, const cam_basis *cam, prune_ctx *pc)
{
	pc->nnodes = s->nnodes;
	pc->nsurf = s->nsurf;
	pc->nprims = 0;
	pc->fp = vc__alloc(s, sizeof(prune_rect) * (size_t)s->nnodes);
	pc->gain = vc__alloc(s, sizeof(double) * (size_t)s->nsurf);
	pc->feye = vc__alloc(s, sizeof(double) * (size_t)s->nsurf);
	pc->lip = vc__alloc(s, sizeof(double) * (size_t)s->nsurf);
	pc->carver = vc__alloc(s, (size_t)s->nprims);
	pc->nprims = s->nprims;
	pc->box = NULL;
	pc->has_box = NULL;
	if (s->nprims <= PRUNE_BOX_CACHE) {
		pc->box = vc__alloc(s, sizeof *pc->box * (size_t)s->nprims);
		pc->has_box = vc__alloc(s, (size_t)s->nprims);
		if (pc->has_box)
			memset(pc->has_box, 0, (size_t)s->nprims);
	}
	if (!pc->fp || !pc->gain || !pc->feye || !pc->lip || !pc->carver ||
	    (s->nprims <= PRUNE_BOX_CACHE && (!pc->box || !pc->has_box))) {
		prune_free(s, pc);
		return VC_ERR_NOMEM;
	}
	for (int32_t i = 0; i < s->nsurf; i++) {
		pc->gain[i] = s->surf[i].kind == SURF_PLANE ? 1 : frobenius(s->surf[i].m);
		pc->lip[i] = s->surf[i].kind == SURF_PLANE ? 1 : op_norm(&s->surf[i]);
		pc->feye[i] = quad_eval(&s->surf[i], cam->eye);
	}
	/* a primitive may carve a region's tree where it lies, through
	 * intersections only, under a node that may carve there (a region's
	 * tree is the scene's with some parts empty) */
	pc->carvers = 0;
	memset(pc->carver, 0, (size_t)s->nprims);
	int32_t *flag = vc__alloc(s, sizeof(int32_t) * (size_t)s->nnodes);
	if (!flag) {
		prune_free(s, pc);
		return VC_ERR_NOMEM;
	}
	prune_carving(s->nodes, s->nnodes, true, NULL, flag);
	for (int32_t i = s->nnodes - 1; i >= 0; i--) {
		const node *nd = &s->nodes[i];
		if (nd->op == N_INTERSECTION && flag[i] & CARVE_IN_OUT) {
			flag[nd->left] |= CARVE_IN_OUT;
			flag[nd->right] |= CARVE_IN_OUT;
		} else if (nd->op == N_LEAF) {
			pc->carver[nd->left] |= carver_bits(s, pc, &s->prims[nd->left],
			                                    flag[i]);
			pc->carvers |= pc->carver[nd->left];
		}
	}
	vc__free(s, flag, sizeof(int32_t) * (size_t)s->nnodes);
	for (int32_t i = 0; i < s->nnodes; i++) {
		const node *nd = &s->nodes[i];
		prune_rect r = leaf_rect(s, cam, nd, pc);
		if (nd->op != N_LEAF) {
			const prune_rect *l = &pc->fp[nd->left], *rr = &pc->fp[nd->right];
			prune_rect k = nd->op == N_UNION ? rect_join(*l, rr) :
			               nd->op == N_INTERSECTION ? rect_meet(*l, rr) : *l;
			r = rect_meet(r, &k);
		}
		pc->fp[i] = r;
	}
	return VC_OK;
}

bool ptree_alloc(const vc_scene *s, ptree *t, int32_t cap)
{
	t->cap = cap;
	t->n = 0;
	t->nodes = vc__alloc(s, sizeof(node) * (size_t)cap);
	t->orig = vc__alloc(s, sizeof(int32_t) * (size_t)cap);
	return t->nodes && t->orig;
}

void ptree_free(const vc_scene *s, ptree *t)
{
	vc__free(s, t->nodes, sizeof(node) * (size_t)t->cap);
	vc__free(s, t->orig, sizeof(int32_t) * (size_t)t->cap);
	t->nodes = NULL;
	t->orig = NULL;
}

void prune_free(const vc_scene *s, prune_ctx *pc)
{
	vc__free(s, pc->fp, sizeof(prune_rect) * (size_t)pc->nnodes);
	vc__free(s, pc->gain, sizeof(double) * (size_t)pc->nsurf);
	vc__free(s, pc->feye, sizeof(double) * (size_t)pc->nsurf);
	vc__free(s, pc->lip, sizeof(double) * (size_t)pc->nsurf);
	vc__free(s, pc->carver, (size_t)pc->nprims);
	if (pc->has_box)
		vc__free(s, pc->has_box, (size_t)pc->nprims);
	if (pc->box)
		vc__free(s, pc->box, sizeof *pc->box * (size_t)pc->nprims);
	pc->box = NULL;
	pc->has_box = NULL;
	pc->fp = NULL;
	pc->gain = NULL;
	pc->feye = NULL;
	pc->lip = NULL;
	pc->carver = NULL;
}

/* What node i simplifies to, PRUNE_EMPTY, a node below it, or i itself,
 * from what its children simplify to. */
static int32_t simplify_node(const prune_ctx *pc, const node *in,
                             const int32_t *orig, int32_t i,
                             const prune_rect *r, const int32_t *rep)
{
	const node *nd = &in[i];
	if (!rect_meets(&pc->fp[orig ? orig[i] : i], r))
		return PRUNE_EMPTY;
	if (nd->op == N_LEAF)
		return i;
	int32_t a = rep[nd->left], b = rep[nd->right];
	switch (nd->op) {
	case N_UNION:
		return a < 0 ? b : b < 0 ? a : i;
	case N_INTERSECTION:
		return a < 0 || b < 0 ? PRUNE_EMPTY : i;
	default:
		return a < 0 ? PRUNE_EMPTY : b < 0 ? a : i;
	}
}

static int cmp_index(const void *a, const void *b)
{
	int32_t x = *(const int32_t *)a, y = *(const int32_t *)b;
	return (x > y) - (x < y);
}

/* Trees up to this size are simplified node by node; larger ones (the
 * scene's, for a tile) are walked from the root, past the subtrees the
 * region cannot meet, so a tile of a large scene costs what it sees. */
#define PRUNE_WALK_MIN 4096

/* The nodes of in worth looking at for region r, ascending (children
 * before parents), into vis; returns how many.  A subtree whose root r
 * cannot meet is listed by its root alone.  stack holds n. */
static int32_t visit_list(const prune_ctx *pc, const node *in,
                          const int32_t *orig, int32_t n, const prune_rect *r,
                          int32_t *vis, int32_t *stack)
{
	int32_t k = 0, sp = 0;
	if (n < PRUNE_WALK_MIN) {
		for (int32_t i = 0; i < n; i++)
			vis[k++] = i;
		return k;
	}
	stack[sp++] = n - 1;
	while (sp > 0) {
		int32_t i = stack[--sp];
		vis[k++] = i;
		if (in[i].op != N_LEAF && rect_meets(&pc->fp[orig ? orig[i] : i], r)) {
			stack[sp++] = in[i].left;
			stack[sp++] = in[i].right;
		}
	}
	qsort(vis, (size_t)k, sizeof *vis, cmp_index);
	return k;
}

void prune_tree(const prune_ctx *pc, const node *in, const int32_t *in_orig,
                int32_t n, const prune_rect *r, int32_t *scratch, ptree *out)
{
	int32_t *rep = scratch, *at = scratch + n, *vis = scratch + 2 * n;
	out->n = 0;
	if (n == 0)
		return;
	int32_t nv = visit_list(pc, in, in_orig, n, r, vis, at);
	for (int32_t k = 0; k < nv; k++)
		rep[vis[k]] = simplify_node(pc, in, in_orig, vis[k], r, rep);
	int32_t top = rep[n - 1];
	if (top < 0)
		return;
	/* mark what the simplified root reaches, top down */
	for (int32_t k = 0; k < nv; k++)
		at[vis[k]] = -1;
	at[top] = 0;
	for (int32_t k = nv - 1; k >= 0; k--) {
		int32_t i = vis[k];
		if (at[i] < 0 || in[i].op == N_LEAF || rep[i] != i)
			continue;
		at[rep[in[i].left]] = 0;
		at[rep[in[i].right]] = 0;
	}
	/* emit in post-order, children renumbered */
	for (int32_t k = 0; k < nv; k++) {
		int32_t i = vis[k];
		if (at[i] < 0)
			continue;
		node nd = in[i];
		if (nd.op != N_LEAF) {
			nd.left = at[rep[in[i].left]];
			nd.right = at[rep[in[i].right]];
		}
		at[i] = out->n;
		out->orig[out->n] = in_orig ? in_orig[i] : i;
		out->nodes[out->n++] = nd;
	}
}
