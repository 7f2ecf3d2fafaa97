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

#include "prune.h"
#include "quadric.h"
#include "vec.h"

/* Margins that keep a certified hit far from the rounding of every test
 * the exact trace makes near it: distances of 64 tolerances, faces met at
 * more than 0.6 degrees, quadric chords of more than 1% of their radius. */
#define CERT_TOL 64.0
#define CERT_COS 1e-2
#define CERT_CHORD 1e-2

/* Scenes of up to this many primitives keep each one's box (192 bytes)
 * for the block certificates. */
#define PRUNE_BOX_CACHE 65536

static const prune_rect whole = { -INFINITY, -INFINITY, INFINITY, INFINITY };
static const prune_rect nothing = { INFINITY, INFINITY, -INFINITY, -INFINITY };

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

/* Corners of a convex box around primitive pr; 0 when it has none. */
static int prim_box(const vc_scene *s, const prim *pr, const sphere_env *e,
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
	    prim_box(s, &s->prims[nd->left], e, pts) == 8) {
		prune_rect b = project(c, (const double (*)[3])pts, 8);
		r = rect_meet(r, &b);
		if (pc->box && pc->has_box) {
			memcpy(pc->box[nd->left], pts, sizeof pts);
			pc->has_box[nd->left] = 1;
		}
	}
	return r;
}

/* Three-valued membership: out, in, or too close to call. */
enum { TRI_OUT, TRI_IN, TRI_UNKNOWN };

static int tri_op(int op, int a, int b)
{
	if (op == N_DIFFERENCE)
		b = b == TRI_IN ? TRI_OUT : b == TRI_OUT ? TRI_IN : TRI_UNKNOWN;
	if (op == N_UNION) {
		if (a == TRI_IN || b == TRI_IN)
			return TRI_IN;
		return a == TRI_OUT && b == TRI_OUT ? TRI_OUT : TRI_UNKNOWN;
	}
	if (a == TRI_OUT || b == TRI_OUT)
		return TRI_OUT;
	return a == TRI_IN && b == TRI_IN ? TRI_IN : TRI_UNKNOWN;
}

/* Per node, from the root down: whether with it in (CARVE_IN_OUT), or
 * out (CARVE_OUT_OUT), the tree is out, every leaf outside it being as
 * val says (NULL: unknown; val holds each node's three-valued membership
 * from its leaves'); so a node CARVE_IN_OUT carves.  Loose: whether it
 * may in a region's tree, where the other side of a union, or the right
 * of a difference, may be empty.  Post-order: parents come after their
 * children. */
enum { CARVE_IN_OUT = 1, CARVE_OUT_OUT = 2, CARVE_HOLDS = 4 };

static int32_t carve_flags(int op, int a, int b, int32_t f)
{
	int v = tri_op(op, a, b);
	return (v == TRI_IN && f & CARVE_IN_OUT) || (v == TRI_OUT && f & CARVE_OUT_OUT);
}

static void carving(const node *in, int32_t n, bool loose, const int8_t *val,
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

/* val for carving, from each leaf's known membership (leaf_out[i] set:
 * out; else unknown). */
static void known_values(const node *in, int32_t n, const int32_t *leaf_out,
                         int8_t *val)
{
	for (int32_t i = 0; i < n; i++)
		val[i] = (int8_t)(in[i].op != N_LEAF ?
		         tri_op(in[i].op, val[in[i].left], val[in[i].right]) :
		         leaf_out[i] ? TRI_OUT : TRI_UNKNOWN);
}

/* Whether half-space r is convex: a plane, or the inside of a sphere or
 * cylinder (whose vertices then decide a hull). */
static bool convex_ref(const vc_scene *s, const surfref *r)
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
		if (!convex_ref(s, r))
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
	carving(s->nodes, s->nnodes, true, NULL, flag);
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

/* The entering root of guess surf: q and its t, when the ray meets surf
 * at a clear angle (a plane) or well inside its silhouette (a sphere or
 * cylinder: its first root, or with root 1 its second, the far wall of a
 * hole).  *sign is the side of surf the solid
 * must be on for the ray to enter it there: +1 f <= 0, -1 f >= 0. */
static bool entering_root(const vc_scene *s, csg_scratch *w, int32_t surf,
                          int root, const double o[3], const double d[3],
                          double q[3], double *t, int *sign)
{
	const surface *hs = &s->surf[surf];
	cand *c = w->cand;
	int32_t nc = csg_surface_cands(s, w, surf, o, d, s->tol, INFINITY, c, 0);
	if (hs->kind == SURF_PLANE) {
		double nd = v3_dot(hs->n, d);
		if (root || nc != 1 || !(fabs(nd) >= CERT_COS))
			return false;
		*sign = nd < 0 ? 1 : -1;
	} else if (hs->kind == SURF_SPHERE || hs->kind == SURF_CYLINDER) {
		if (nc != 2)
			return false;
		double dl[3];
		m34_vector(dl, hs->m, d);
		if (!(v3_len(dl) * (c[1].t - c[0].t) >= CERT_CHORD))
			return false;
		*sign = root ? -1 : 1;
	} else {
		return false;
	}
	*t = c[root].t;
	v3_madd(q, o, *t, d);
	return true;
}

static inline double dmin(double a, double b)
{
	return b < a ? b : a;
}

static inline double dmax(double a, double b)
{
	return b > a ? b : a;
}

static bool hull_outside(const vc_scene *s, const prune_ctx *pc, int32_t surf,
                         const double o[3], const double (*v)[3], int nv,
                         double need);

/* Primitive pr's inclusion mask (on surf, taken both ways) at every point
 * of the hull of v[0..nv), which lies within rho of q, when every other
 * half-space decides them by a margin, or one puts them out by a margin;
 * 4 when that is too close to call.  The ball decides it when f at q is
 * farther from 0 than f can change over it (ball_change); else a
 * plane decides the hull when it decides its vertices, a sphere or
 * cylinder when its vertices are inside. */
/* f of half-space sf at q (a cone's |L x|^2 - 2 z^2 in its frame), and
 * the bound a r + b r^2 on how much it changes within r of q: |n| r for a
 * plane, for |L x|^2 - 1 or the cone's l r (2 |L q| + l r), l the norm of
 * L. */
/* A cone's f at q, and q in its frame. */
static double cone_f(const surface *hs, const double q[3], double lq[3])
{
	quad_local(hs, q, lq);
	return lq[0] * lq[0] + lq[1] * lq[1] - lq[2] * lq[2];
}

static double ball_change(const vc_scene *s, const prune_ctx *pc, int32_t sf,
                          const double q[3], double *a, double *b)
{
	const surface *hs = &s->surf[sf];
	double f, len;
	if (hs->kind == SURF_PLANE) {
		*a = v3_len(hs->n);
		*b = 0;
		return quad_eval(hs, q);
	}
	if (hs->kind == SURF_CONE) {
		double lq[3];
		f = cone_f(hs, q, lq);
		len = v3_len(lq);
	} else {
		f = quad_eval(hs, q);
		len = sqrt(f > -1 ? f + 1 : 0);
	}
	double l = pc->lip[sf];
	*a = 2 * l * len;
	*b = l * l;
	return f;
}

/* ball_change's f alone, for a ball of radius 0. */
static double point_f(const vc_scene *s, int32_t sf, const double q[3])
{
	const surface *hs = &s->surf[sf];
	double lq[3];
	return hs->kind == SURF_CONE ? cone_f(hs, q, lq) : quad_eval(hs, q);
}

static unsigned hull_mask(const vc_scene *s, const prune_ctx *pc,
                          const prim *pr, int32_t surf, const double (*v)[3],
                          int nv, const double q[3], double rho, double need)
{
	unsigned mask = 3;
	bool unsure = false;
	for (int32_t j = 0; j < pr->count; j++) {
		const surfref *r = &s->refs[pr->first + j];
		if (r->surf == surf) {
			mask &= r->sign > 0 ? 1u : 2u;
			continue;
		}
		const surface *sf = &s->surf[r->surf];
		double g = pc->gain[r->surf], a = 0, b = 0;
		/* the ball first: one value decides most half-spaces (a cone's
		 * nothing else) */
		double f = rho > 0 ? ball_change(s, pc, r->surf, q, &a, &b) :
		           point_f(s, r->surf, q);
		bool decided = fabs(f) >= need * g + rho * (a + b * rho);
		bool plane = sf->kind == SURF_PLANE;
		if (!decided && plane) {
			f = quad_eval(sf, v[0]);
			decided = true;
			for (int k = 1; k < nv && decided; k++) {
				double fk = quad_eval(sf, v[k]);
				decided = (fk > 0) == (f > 0);
				f = fabs(fk) < fabs(f) ? fk : f;
			}
			decided = decided && fabs(f) >= need;
		} else if (!decided && sf->kind != SURF_CONE) {
			/* f is convex: inside at the vertices is inside the hull;
			 * outside, a tangent plane between them decides it */
			f = -INFINITY;
			for (int k = 0; k < nv; k++)
				f = dmax(f, quad_eval(sf, v[k]));
			decided = f <= -need * g;
			if (!decided && nv > 1 &&
			    hull_outside(s, pc, r->surf, v[0], v + 1, nv - 1, need)) {
				f = 1;
				decided = true;
			}
		}
		if (!decided)
			unsure = true;
		else if (r->sign * f > 0)
			return 0;
	}
	return unsure ? 4 : mask;
}

static bool bounds_surface(const vc_scene *s, const prim *pr, int32_t surf)
{
	for (int32_t j = 0; j < pr->count; j++)
		if (s->refs[pr->first + j].surf == surf)
			return true;
	return false;
}

/* The tree's mask (mask holds n) at every point of that hull, on surf:
 * the side of the solid, 1 or 2, when the points are on its boundary
 * there, else 0.  Far outside its envelope, a primitive is out whatever
 * its half-spaces say. */
static int tree_side(const vc_scene *s, const prune_ctx *pc, const node *in,
                     int32_t n, int32_t *mask, int32_t surf,
                     const double (*v)[3], int nv, const double q[3],
                     double rho, double need)
{
	for (int32_t i = 0; i < n; i++) {
		const node *nd = &in[i];
		if (nd->op == N_LEAF) {
			const prim *pr = &s->prims[nd->left];
			double dq[3], far = nd->env.r + 2 * need + rho;
			v3_sub(dq, q, nd->env.c);
			if (nd->env.r < INFINITY &&
			    (far < 0 || v3_dot(dq, dq) > far * far) &&
			    !bounds_surface(s, pr, surf)) {
				mask[i] = 0;
				continue;
			}
			unsigned m = hull_mask(s, pc, pr, surf, v, nv, q, rho, need);
			if (m == 4)
				return 0;
			mask[i] = (int32_t)m;
			continue;
		}
		unsigned a = (unsigned)mask[nd->left], b = (unsigned)mask[nd->right];
		mask[i] = (int32_t)(nd->op == N_UNION ? a | b :
		                    nd->op == N_INTERSECTION ? a & b : a & ~b & 3u);
	}
	int side = mask[n - 1];
	return side == 1 || side == 2 ? side : 0;
}

/* Whether the segment from o to o + tmax d (d of unit length) may meet
 * the sphere, inflated by two tolerances. */
static bool segment_meets(const vc_scene *s, const sphere_env *e,
                          const double o[3], const double d[3], double tmax)
{
	if (!(e->r < INFINITY))
		return true;
	double oc[3], perp[3];
	v3_sub(oc, e->c, o);
	double tc = v3_dot(oc, d);
	v3_madd(perp, oc, -tc, d);
	double r = e->r + 2 * s->tol;
	double h2 = r * r - v3_dot(perp, perp);
	if (h2 < 0)
		return false;
	double h = sqrt(h2);
	return tc + h >= 0 && tc - h <= tmax;
}


/* Cuts [*lo, *hi] to where f0 + t k <= c; what cannot be computed
 * leaves it as it is. */
static void clip_half_line(double f0, double k, double c, double *lo,
                           double *hi)
{
	if (!isfinite(f0) || !isfinite(k))
		return;
	if (k == 0) {
		if (f0 > c)
			*hi = -INFINITY;
		return;
	}
	double ts = (c - f0) / k;
	if (k > 0)
		*hi = dmin(*hi, ts);
	else
		*lo = dmax(*lo, ts);
}

/* The same for A t^2 + B t + C <= 0, A > 0. */
static void clip_quadratic(double A, double B, double C, double *lo,
                           double *hi)
{
	double disc = B * B - 4 * A * C;
	if (!isfinite(disc))
		return;
	if (disc < 0) {
		*hi = -INFINITY;
		return;
	}
	double q = -0.5 * (B + copysign(sqrt(disc), B));
	double r1 = q / A, r2 = q != 0 ? C / q : r1;
	*lo = dmax(*lo, dmin(r1, r2));
	*hi = dmin(*hi, dmax(r1, r2));
}

/* [*near0, *near1]: where the ray o + t d may be within need of convex
 * primitive pr (every plane, sphere and cylinder half-space of it within
 * need); outside it the ray is robustly outside.  Half-spaces that are not
 * convex along the ray (a cone, or a quadric bounding the solid on its
 * outside) are passed over, so it bounds a larger set. */
static void near_span(const vc_scene *s, const prune_ctx *pc, const prim *pr,
                      const double o[3], bool at_eye, const double d[3],
                      double need, double *near0, double *near1)
{
	*near0 = -INFINITY;
	*near1 = INFINITY;
	for (int32_t j = 0; j < pr->count; j++) {
		const surfref *r = &s->refs[pr->first + j];
		const surface *sf = &s->surf[r->surf];
		if (sf->kind == SURF_PLANE) {
			double f0 = r->sign * (at_eye ? pc->feye[r->surf] : quad_eval(sf, o));
			double k = r->sign * v3_dot(sf->n, d);
			clip_half_line(f0, k, need, near0, near1);
			continue;
		}
		if (r->sign < 0 || (sf->kind != SURF_SPHERE && sf->kind != SURF_CYLINDER))
			continue;
		double ol[3], dl[3];
		quad_local(sf, o, ol);
		m34_vector(dl, sf->m, d);
		if (sf->kind == SURF_CYLINDER)
			ol[2] = dl[2] = 0;
		double A = v3_dot(dl, dl), B = 2 * v3_dot(ol, dl);
		double C = v3_dot(ol, ol) - 1, g = need * pc->gain[r->surf];
		if (!(A > 0) || !isfinite(C)) {
			/* along the axis: f is constant */
			if (C > g)
				*near1 = -INFINITY;
			continue;
		}
		clip_quadratic(A, B, C - g, near0, near1);
	}
}

/* Whether the segment from o (the eye when at_eye) to o + t d (t =
 * INFINITY: the whole ray) stays, by a margin, outside primitive pr:
 * outside its envelope, or at every point outside one of its half-spaces
 * by more than need (its near span misses the segment). */
static bool segment_misses(const vc_scene *s, const prune_ctx *pc,
                           const prim *pr, const sphere_env *env,
                           const double o[3], bool at_eye, const double d[3],
                           double t, double need)
{
	if (!segment_meets(s, env, o, d, t))
		return true;
	double near0, near1;
	near_span(s, pc, pr, o, at_eye, d, need, &near0, &near1);
	return near0 > near1 || near1 < 0 || near0 > t;
}


/* Whether an inner node is missed, from its children's answers in miss:
 * a union missed by both sides, an intersection by one, a difference by
 * its left (the solid lies in the positive primitives). */
static int32_t tree_missed(const node *nd, const int32_t *miss)
{
	if (nd->op == N_UNION)
		return miss[nd->left] && miss[nd->right];
	if (nd->op == N_INTERSECTION)
		return miss[nd->left] || miss[nd->right];
	return miss[nd->left];
}

/* Trees up to this size are tried for carvers. */
#define CARVE_MAX 64

/* Whether primitive pr holds v[0..nv) inside each of its half-spaces by
 * need, but surf's, on which the v lie (a hit leaving pr there). */
static bool holds_hull(const vc_scene *s, const prune_ctx *pc, const prim *pr,
                       int32_t surf, const double (*v)[3], int nv)
{
	for (int32_t j = 0; j < pr->count; j++) {
		const surfref *r = &s->refs[pr->first + j];
		const surface *sf = &s->surf[r->surf];
		double lim = -CERT_TOL * s->tol * pc->gain[r->surf];
		for (int k = 0; k < nv && r->surf != surf; k++)
			if (!(r->sign * quad_eval(sf, v[k]) < lim))
				return false;
	}
	return true;
}

/* Whether v[0..nv) lie outside pr's one plane by need, but on surf. */
static bool outside_all(const vc_scene *s, const prune_ctx *pc,
                        const prim *pr, int32_t surf, const double (*v)[3],
                        int nv)
{
	const surfref *r = &s->refs[pr->first];
	double lim = CERT_TOL * s->tol * pc->gain[r->surf];
	for (int k = 0; k < nv && r->surf != surf; k++)
		if (!(r->sign * quad_eval(&s->surf[r->surf], v[k]) > lim))
			return false;
	return true;
}

/* Whether the hull of the eye o and v[0..nv) (the rays' points before
 * their hits on surf) lies, but for the v on surf, inside a carving part
 * of the tree by need: a primitive of planes and quadrics' insides outside
 * the covering ones, or an intersection of such, whose inside the tree
 * leaves out (carving, the leaves as val says).  Convex: its vertices
 * decide it.  CARVED_NONE when no such part holds the hull, CARVED_NOT
 * when one does but does not carve.  flag is carving()'s; n at most
 * CARVE_MAX. */
enum { CARVED_NONE, CARVED, CARVED_NOT };

static int carved_hull(const vc_scene *s, const prune_ctx *pc,
                       const node *in, int32_t n, const int32_t *flag,
                       int32_t surf, const double (*v)[3], int nv, uint8_t bits)
{
	int8_t holds[CARVE_MAX];
	bool held = false;
	for (int32_t i = 0; i < n; i++) {
		const node *nd = &in[i];
		holds[i] = 0;
		if (nd->op == N_LEAF) {
			const prim *pr = &s->prims[nd->left];
			holds[i] = (pc->carver[nd->left] & bits) == bits &&
			           holds_hull(s, pc, pr, surf, v, nv);
			/* or outside a single plane, out of which the tree is out
			 * (the cut-off part of a rib) */
			if (pc->carver[nd->left] & CARVER_OUT &&
			    outside_all(s, pc, pr, surf, v, nv)) {
				if (flag[i] & CARVE_OUT_OUT)
					return CARVED;
				held = true;
			}
		} else if (nd->op == N_INTERSECTION) {
			holds[i] = holds[nd->left] && holds[nd->right];
		}
		held |= holds[i];
		if (holds[i] && flag[i] & CARVE_IN_OUT)
			return CARVED;
	}
	return held ? CARVED_NOT : CARVED_NONE;
}

bool prune_certify(const vc_scene *s, const prune_ctx *pc, csg_scratch *w,
                   const node *in, int32_t n, int32_t *mask, int32_t surf,
                   const double o[3], const double d[3], csg_hit *hit)
{
	double q[3], t;
	int sign;
	if (n == 0 || !entering_root(s, w, surf, 0, o, d, q, &t, &sign))
		return false;
	double need = CERT_TOL * s->tol;
	int side = tree_side(s, pc, in, n, mask, surf, (const double (*)[3])q, 1, q,
	                     0, need);
	/* the ray enters the solid at q ... */
	if (!side || (side == 1) != (sign > 0))
		return false;
	/* ... and is out of it before: those primitives bounded by surf on
	 * the solid's side are entered at q, every other positive one must be
	 * missed on the way (where a sweep of the tree along the ray would be
	 * needed, the exact trace costs less), or the way lies in a carving
	 * part */
	bool clear = true, carve = pc->carvers & (CARVER_EYE | CARVER_OUT) &&
	                           n <= CARVE_MAX;
	const double (*cq)[3] = (const double (*)[3])q;
	int32_t flag[CARVE_MAX];
	for (int32_t i = 0; i < n; i++) {
		const node *nd = &in[i];
		mask[i] = 0;
		if (nd->op != N_LEAF || !s->prims[nd->left].positive)
			continue;
		const prim *pr = &s->prims[nd->left];
		bool entered = false;
		for (int32_t j = 0; j < pr->count; j++) {
			const surfref *rf = &s->refs[pr->first + j];
			entered |= rf->surf == surf && (rf->sign > 0) == (side == 1);
		}
		mask[i] = entered ||
		          segment_misses(s, pc, pr, &nd->env, o, true, d, t, need);
		if (mask[i] || !clear)
			continue;
		/* else the way in a carving part: first with every other leaf
		 * unknown; failing that, the other leaves go on to be asked */
		clear = false;
		if (!carve)
			return false;
		carving(in, n, false, NULL, flag);
		int c = carved_hull(s, pc, in, n, flag, surf, cq, 1, CARVER_EYE);
		if (c == CARVED)
			goto proved;
		if (c == CARVED_NONE)
			return false;
	}
	if (!clear) {
		/* ... then with those kept off it out */
		int8_t val[CARVE_MAX];
		known_values(in, n, mask, val);
		carving(in, n, false, val, flag);
		if (carved_hull(s, pc, in, n, flag, surf, cq, 1, CARVER_EYE) != CARVED)
			return false;
	}
proved:
	hit->t = t;
	hit->surf = surf;
	hit->side = (uint8_t)side;
	return true;
}

/* ---- the block certificate ----------------------------------------------
 *
 * The pixel certificate above, proved once for every ray of a rectangle of
 * pixels.  The rays through the rectangle's pixel centres are the cone of
 * the convex hull of its four corner directions (a pinhole camera's
 * directions are affine in the pixel coordinates), so each test becomes a
 * bound over that cone:
 *  - a plane is met at a clear angle by every ray when it is by the four
 *    corners (the directions that do form a convex cone), and the hits
 *    fill the quadrilateral of the corner hits;
 *  - a sphere or cylinder: along D in the hull, A = |M D|^2, B = 2 o'.M D
 *    and C = |o'|^2 - 1 give the entering root 2C / (-B + sqrt(B^2 - 4AC)),
 *    bounded by the corners' ranges of -B (linear) and of A (convex), and
 *    the chord by (min -B)^2 / max A - 4C; the hits lie in the hull of the
 *    corner directions scaled by the two bounds;
 *  - every other half-space must decide the ball around those hits by
 *    its margin plus what f can change over the ball (|n| r for a plane,
 *    g r (2 sqrt(f + 1) + g r) for a quadric of gain g);
 *  - each positive primitive not entered keeps the pyramid from the eye
 *    to the hits off, by a plane half-space holding at its vertices or by
 *    its envelope lying outside the cone around it. */

#define HULL_MAX 8


/* A plane beyond which a pyramid from the eye has no point: n faces the
 * eye, and every point x of the pyramid has n . (x - p) >= -slack. */
typedef struct far_plane {
	double n[3], p[3], slack;
} far_plane;

/* The hits of surf for the rays of the hull of d[0..4), at its first
 * root or (a sphere or cylinder, root 1) its second: vertices of a convex
 * set around them in v, and *sign as entering_root gives it (-1 at a
 * second root: the ray leaves the quadric, so the solid must be on
 * f >= 0 for the ray to enter it there). */
static int block_hits(const vc_scene *s, const prune_ctx *pc, int32_t surf,
                      int root, const double o[3], const double (*d)[3],
                      double (*v)[3], int *sign, far_plane *fp)
{
	const surface *hs = &s->surf[surf];
	if (hs->kind == SURF_PLANE) {
		if (root)
			return 0;
		double f0 = pc->feye[surf];
		int sg = 0;
		for (int k = 0; k < 4; k++) {
			double nd = v3_dot(hs->n, d[k]);
			if (!(fabs(nd) >= CERT_COS))
				return 0;
			int sk = nd < 0 ? 1 : -1;
			if (sg && sk != sg)
				return 0;
			sg = sk;
			double t = -f0 / nd;
			if (!(t > s->tol) || !isfinite(t))
				return 0;
			v3_madd(v[k], o, t, d[k]);
		}
		*sign = sg;
		v3_scale(fp->n, hs->n, f0 > 0 ? 1 : -1);
		v3_copy(fp->p, v[0]);
		fp->slack = 1e-12 * (v3_len(v[0]) + v3_dist(o, v[0])) + s->tol;
		return 4;
	}
	/* a cone's nappe is convex as a sphere's inside is: with the eye
	 * outside the cone, a ray into the nappe has no root before it (it
	 * would enter the other nappe and need a third to leave it), and
	 * leaves it at its second */
	bool cone = hs->kind == SURF_CONE;
	if (!cone && hs->kind != SURF_SPHERE && hs->kind != SURF_CYLINDER)
		return 0;
	bool cyl = hs->kind == SURF_CYLINDER;
	double ol[3], dl[4][3];
	quad_local(hs, o, ol);
	if (cyl)
		ol[2] = 0;
	double C = cone ? ol[0] * ol[0] + ol[1] * ol[1] - ol[2] * ol[2] :
	           v3_dot(ol, ol) - 1;
	if (!(C > 0) || !isfinite(C))
		return 0;
	/* facing the quadric (-B > 0) and a chord of CERT_CHORD or more: each
	 * holds on a convex cone of directions (a half-space; a circular
	 * cone for a sphere, a wedge for a cylinder), so the corners decide;
	 * a cone's corners enter at a clear angle instead (below) */
	for (int k = 0; k < 4 && !cone; k++) {
		m34_vector(dl[k], hs->m, d[k]);
		if (cyl)
			dl[k][2] = 0;
		double A = v3_dot(dl[k], dl[k]), nb = -2 * v3_dot(ol, dl[k]);
		double disc = nb * nb - 4 * A * C;
		if (!(nb > 0) || !(disc >= CERT_CHORD * CERT_CHORD * A) ||
		    !isfinite(disc))
			return 0;
	}
	/* the hits lie in K (inside surf), so on K's side of its tangent
	 * plane at the hit q of the middle ray, and past the hull of the
	 * corner hits, which lies in K, as seen from the hit's side: in the
	 * slab between that plane and its copy through the corner hit
	 * deepest below it */
	double dm[3], t[2], q[3], nu[3];
	for (int k = 0; k < 3; k++)
		dm[k] = d[0][k] + d[1][k] + d[2][k] + d[3][k];
	v3_normalize(dm);
	if (quad_roots(hs, o, dm, t) != 2 || !(t[0] > s->tol))
		return 0;
	v3_madd(q, o, t[root], dm);
	quad_gradient(hs, q, nu);
	if (!(v3_normalize(nu) > 0))
		return 0;
	double nappe[3] = { 0, 0, 0 };
	if (cone)
		quad_local(hs, q, nappe);
	double eye = v3_dot(nu, o) - v3_dot(nu, q), deep = 0;
	for (int k = 0; k < 4; k++) {
		double qk[3], lk[3], gk[3];
		if (quad_roots(hs, o, d[k], t) != 2 || !(t[0] > s->tol))
			return 0;
		v3_madd(qk, o, t[root], d[k]);
		if (cone) {
			/* quad_gradient's, from the local point once */
			quad_local(hs, qk, lk);
			double lg[3] = { 2 * lk[0], 2 * lk[1], -2 * lk[2] };
			m34_tvector(gk, hs->m, lg);
			double across = root ? v3_dot(gk, d[k]) : -v3_dot(gk, d[k]);
			if (!(lk[2] * nappe[2] > 0) ||
			    !(across >= CERT_COS * v3_len(gk)))
				return 0;
		}
		deep = dmax(deep, v3_dot(nu, q) - v3_dot(nu, qk));
	}
	/* room for rounding */
	double slack = s->tol + 1e-12 * (t[1] + v3_len(q));
	for (int k = 0; k < 4; k++) {
		/* f along a ray rises through the plane (nu . d > 0) where it
		 * leaves K */
		double nd = v3_dot(nu, d[k]);
		if (root ? !(eye < 0) || !(nd > 0) : !(eye > 0) || !(nd < 0))
			return 0;
		v3_madd(v[2 * k], o, (slack - eye) / nd, d[k]);
		v3_madd(v[2 * k + 1], o, (-deep - slack - eye) / nd, d[k]);
	}
	*sign = root ? -1 : 1;
	/* the pyramid from the eye ends in the slab: past its far side is
	 * nothing of it (at a second root, nu faces away from the eye) */
	v3_scale(fp->n, nu, root ? -1 : 1);
	v3_madd(fp->p, q, root ? deep + slack : -deep - slack, nu);
	fp->slack = slack;
	return 8;
}


/* The pyramid from the eye o to the hull of v[0..nv), all within the cone
 * of the corner rays d[0..4): its side planes through o (unit outward
 * normals; a side whose two rays coincide is left out) and the plane
 * across the cone's mean direction beyond every vertex. */
typedef struct pyramid {
	double side[4][3];
	int nside;
	double axis[3], near, reach;  /* its points' (x - o) . axis range */
	far_plane far;
	const double *apex;           /* o, or NULL: o is the eye */
} pyramid;

static void pyramid_extent(const double o[3], const double (*v)[3], int nv,
                           pyramid *py)
{
	py->near = 0;
	py->reach = 0;
	for (int k = 0; k < nv; k++) {
		double e[3];
		v3_sub(e, v[k], o);
		py->near = dmin(py->near, v3_dot(e, py->axis));
		py->reach = dmax(py->reach, v3_dot(e, py->axis));
	}
}

/* The side planes through the apex of the pyramid whose edges from it run
 * along e[0..4) (corners in image order), with unit outward normals; a
 * side whose two edges coincide is left out.  mean points inside. */
static void pyramid_sides(const double (*e)[3], const double mean[3],
                          pyramid *py)
{
	static const int ring[5] = { 0, 1, 3, 2, 0 };
	py->nside = 0;
	for (int k = 0; k < 4; k++) {
		double *nk = py->side[py->nside];
		v3_cross(nk, e[ring[k]], e[ring[k + 1]]);
		if (!(v3_normalize(nk) > 1e-12))
			continue;
		if (v3_dot(nk, mean) > 0)
			v3_scale(nk, nk, -1);
		py->nside++;
	}
}

static void pyramid_of(const double o[3], const double (*d)[3],
                       const double (*v)[3], int nv, pyramid *py)
{
	double mean[3] = { 0, 0, 0 };
	for (int k = 0; k < 4; k++)
		v3_add(mean, mean, d[k]);
	pyramid_sides(d, mean, py);
	v3_copy(py->axis, mean);
	v3_normalize(py->axis);
	pyramid_extent(o, v, nv, py);
	py->apex = NULL;
}

/* Whether the hull of the eye o and v[0..nv) lies outside sphere or
 * cylinder surf by need: mapped to the unit sphere (disc), the hull is
 * beyond the tangent plane (line) across one of a few directions, those
 * of its points and of their mean, at which f >= need * gain. */
static bool hull_outside(const vc_scene *s, const prune_ctx *pc, int32_t surf,
                         const double o[3], const double (*v)[3], int nv,
                         double need)
{
	const surface *sf = &s->surf[surf];
	double p[HULL_MAX + 1][3], mean[3] = { 0, 0, 0 };
	for (int k = 0; k <= nv; k++) {
		quad_local(sf, k < nv ? v[k] : o, p[k]);
		if (sf->kind == SURF_CYLINDER)
			p[k][2] = 0;
		v3_add(mean, mean, p[k]);
	}
	double floor_len = sqrt(1 + need * pc->gain[surf]);
	for (int c = 0; c <= 2 * nv + 1; c++) {
		/* the directions of the points, of their mean, and of the
		 * points of the edges to the eye nearest the axis */
		double u[3];
		if (c <= nv) {
			v3_copy(u, p[c]);
		} else if (c == nv + 1) {
			v3_copy(u, mean);
		} else {
			const double *a = p[c - nv - 2], *e = p[nv];
			double ae[3];
			v3_sub(ae, e, a);
			double l2 = v3_dot(ae, ae), t = l2 > 0 ? -v3_dot(a, ae) / l2 : 0;
			v3_madd(u, a, t < 0 ? 0 : t > 1 ? 1 : t, ae);
		}
		if (!(v3_normalize(u) > 0))
			continue;
		int k = 0;
		while (k <= nv && v3_dot(u, p[k]) > floor_len)
			k++;
		if (k > nv)
			return true;
	}
	return false;
}

/* Primitive pr's box (prim_box), from the cache when the scene is small
 * enough to keep one; NULL when it has none. */
static const double (*prune_box(const vc_scene *s, const prune_ctx *pc,
                                const prim *pr, const sphere_env *env,
                                double (*scratch)[3]))[3]
{
	if (pc->box) {
		int32_t i = (int32_t)(pr - s->prims);
		return pc->has_box[i] ? (const double (*)[3])pc->box[i] : NULL;
	}
	return prim_box(s, pr, env, scratch) == 8 ? (const double (*)[3])scratch
	                                          : NULL;
}

/* Whether one of pr's plane half-spaces holds off, by need, the apex (NULL:
 * the eye), the points v[0..nv) and the rays from the apex along d[0..nd)
 * (none goes towards it), and so everything convex they span. */
static bool plane_keeps_off(const vc_scene *s, const prune_ctx *pc,
                            const prim *pr, const double *apex,
                            const double (*v)[3], int nv,
                            const double (*d)[3], int nd, double need)
{
	for (int32_t j = 0; j < pr->count; j++) {
		const surfref *r = &s->refs[pr->first + j];
		const surface *sf = &s->surf[r->surf];
		if (sf->kind != SURF_PLANE)
			continue;
		double fa = apex ? quad_eval(sf, apex) : pc->feye[r->surf];
		if (!(r->sign * fa > need))
			continue;
		int k = 0;
		while (k < nv && r->sign * quad_eval(sf, v[k]) > need)
			k++;
		int l = 0;
		while (l < nd && r->sign * v3_dot(sf->n, d[l]) >= 0)
			l++;
		if (k == nv && l == nd)
			return true;
	}
	return false;
}

/* Whether the projections on axis a of points p[0..np) and of box[0..8)
 * are apart by need. */
static bool apart_on(const double a[3], const double (*p)[3], int np,
                     const double (*box)[3], double need)
{
	double l = v3_len(a);
	if (!(l > 1e-9))
		return false;
	double p0 = INFINITY, p1 = -INFINITY, b0 = INFINITY, b1 = -INFINITY;
	for (int k = 0; k < np; k++) {
		double x = v3_dot(a, p[k]);
		p0 = dmin(p0, x);
		p1 = dmax(p1, x);
	}
	for (int k = 0; k < 8; k++) {
		double x = v3_dot(a, box[k]);
		b0 = dmin(b0, x);
		b1 = dmax(b1, x);
	}
	/* room for the rounding of the projections */
	double slack = need * l + 1e-12 * (fabs(p0) + fabs(p1) + fabs(b0) + fabs(b1));
	return p1 + slack < b0 || b1 + slack < p0;
}

/* Whether the convex hull of p[0..np), whose edges run along
 * e[0..ne), and a primitive's box are apart by need: by the separating
 * axis test over the box's face normals and the cross products of its
 * edges with those (a subset of the polytope's edges only weakens it). */
static bool box_apart(const double (*p)[3], int np, const double (*e)[3],
                      int ne, const double (*box)[3], double need)
{
	double be[3][3];
	v3_sub(be[0], box[1], box[0]);
	v3_sub(be[1], box[2], box[0]);
	v3_sub(be[2], box[4], box[0]);
	for (int i = 0; i < 3; i++) {
		double a[3];
		v3_cross(a, be[(i + 1) % 3], be[(i + 2) % 3]);
		if (apart_on(a, p, np, box, need))
			return true;
	}
	for (int i = 0; i < 3; i++)
		for (int k = 0; k < ne; k++) {
			double a[3];
			v3_cross(a, be[i], e[k]);
			if (apart_on(a, p, np, box, need))
				return true;
		}
	return false;
}

/* Whether one of the spheres or cylinders bounding pr on its inside keeps
 * the hull of the eye o and v[0..nv) off by need (hull_outside). */
static bool quadric_keeps_off(const vc_scene *s, const prune_ctx *pc,
                              const prim *pr, const double o[3],
                              const double (*v)[3], int nv, double need)
{
	for (int32_t j = 0; j < pr->count; j++) {
		const surfref *r = &s->refs[pr->first + j];
		int kind = s->surf[r->surf].kind;
		if (r->sign > 0 && (kind == SURF_SPHERE || kind == SURF_CYLINDER) &&
		    hull_outside(s, pc, r->surf, o, v, nv, need))
			return true;
	}
	return false;
}

/* The envelope's centre about the eye o in oc, and its radius grown by
 * the margin and by room for the rounding of the planes' normals. */
static double env_reach(const vc_scene *s, const sphere_env *env,
                        const double o[3], double need, double oc[3])
{
	v3_sub(oc, env->c, o);
	return env->r + 2 * s->tol + need + 1e-9 * v3_len(oc);
}

/* The distance past which the rays along corners d[0..4) are beyond
 * the envelope of centre o + oc and radius R (its reach along the mean
 * direction axis, over the cosine of the widest corner), or -1 for
 * corners too wide of the axis. */
static double reach_along(const double (*d)[3], const double axis[3],
                          const double oc[3], double R)
{
	double cmin = 1;
	for (int k = 0; k < 4; k++)
		cmin = dmin(cmin, v3_dot(d[k], axis));
	return cmin > 0.5 ? (v3_len(oc) + R) / cmin : -1;
}

/* Whether the ball of centre o + oc and radius R lies outside one side
 * plane of py. */
static bool env_outside_side(const pyramid *py, const double oc[3], double R)
{
	for (int k = 0; k < py->nside; k++)
		if (v3_dot(oc, py->side[k]) > R)
			return true;
	return false;
}

/* Whether the eight corners of box lie outside one side plane of py (a
 * pyramid from o) by need. */
static bool box_outside_side(const pyramid *py, const double o[3],
                             const double (*box)[3], double need)
{
	for (int j = 0; j < py->nside; j++) {
		int k = 0;
		while (k < 8 && v3_dot(py->side[j], box[k]) - v3_dot(py->side[j], o) >
		                    need + 1e-12 * v3_dist(box[k], o))
			k++;
		if (k == 8)
			return true;
	}
	return false;
}

/* Whether the pyramid stays outside primitive pr by need: by a plane
 * half-space that holds at the eye and at the hull's vertices, by a
 * sphere or cylinder it bounds on its inside, or by its envelope lying
 * beyond one of the pyramid's planes. */
static bool pyramid_misses(const vc_scene *s, const prune_ctx *pc,
                           const prim *pr, const sphere_env *env,
                           const double o[3], const double (*v)[3], int nv,
                           const pyramid *py, double need)
{
	if (plane_keeps_off(s, pc, pr, py->apex, v, nv, NULL, 0, need))
		return true;
	if (quadric_keeps_off(s, pc, pr, o, v, nv, need))
		return true;
	if (!(env->r < INFINITY))
		return false;
	double scratch_box[8][3];
	const double (*box)[3] = prune_box(s, pc, pr, env, scratch_box);
	if (box) {
		/* the primitive's box behind the far plane, or outside a side */
		int k = 0;
		while (k < 8 && v3_dot(py->far.n, box[k]) - v3_dot(py->far.n, py->far.p) <
		                    -py->far.slack - need)
			k++;
		if (k == 8 || box_outside_side(py, o, box, need))
			return true;
		/* the polytope of the eye and the hull: its edges from the eye */
		double p[HULL_MAX + 1][3], e[HULL_MAX][3];
		for (int j = 0; j < nv; j++) {
			v3_copy(p[j], v[j]);
			v3_sub(e[j], v[j], o);
		}
		v3_copy(p[nv], o);
		if (box_apart((const double (*)[3])p, nv + 1, (const double (*)[3])e, nv,
		              box, need))
			return true;
	}
	double oc[3], R = env_reach(s, env, o, need, oc);
	double along = v3_dot(oc, py->axis);
	return along - R > py->reach || along + R < py->near ||
	       env_outside_side(py, oc, R);
}

/* csg_owner for every hit of the hull, from the tree's leaf masks: the
 * first of surf's primitives whose other half-spaces hold there (one
 * pruned away holds at none of the region's hits). */
static int32_t block_owner(const vc_scene *s, const node *in, int32_t n,
                           const int32_t *mask, int32_t surf)
{
	int32_t a = s->owner_first[surf], b = s->owner_first[surf + 1];
	/* a face of several materials is settled pixel by pixel (csg_owner) */
	if (b - a > 1 && csg_owners_mixed(s, surf))
		return -1;
	for (int32_t i = a; b - a > 1 && i < b; i++)
		for (int32_t j = 0; j < n; j++)
			if (in[j].op == N_LEAF && in[j].left == s->owners[i] && mask[j])
				return s->owners[i];
	return s->owners[a];
}

/* Whether the tree, with leaf in and the others as val says (NULL:
 * unknown), is out. */
static bool out_with(const node *in, int32_t n, int32_t leaf, int32_t *tri,
                     const int8_t *val)
{
	for (int32_t i = 0; i < n; i++)
		tri[i] = in[i].op != N_LEAF ? tri_op(in[i].op, tri[in[i].left], tri[in[i].right]) :
		         i == leaf ? TRI_IN : val ? val[i] : TRI_UNKNOWN;
	return tri[n - 1] == TRI_OUT;
}

/* Whether the rays from the eye o along corners d[0..4) keep off pr past
 * one of its planes, by need, that the corners cross at a clear angle (a
 * disc's cap, seen past its rim):
 *  - one that holds the eye and that every corner leaves: inside it the
 *    pyramid is the hull of the eye and the corners' exits;
 *  - one that the eye is outside of and that every corner enters, before
 *    distance T / cos along the mean direction (T > 0, the envelope's
 *    reach): inside it, up to there, the pyramid is the hull of the
 *    corners' entries and their points at T / cos;
 * which pr's box (the first only: for the second it costs more than it
 * settles), a sphere or cylinder it bounds on its inside, or another of
 * its planes keeps off. */
static bool cap_keeps_off(const vc_scene *s, const prune_ctx *pc,
                          const prim *pr, const double o[3],
                          const double (*d)[3], const double (*box)[3],
                          double T, double need)
{
	static const int ring[5] = { 0, 1, 3, 2, 0 };
	for (int32_t j = 0; j < pr->count; j++) {
		const surfref *r = &s->refs[pr->first + j];
		const surface *sf = &s->surf[r->surf];
		double fe = r->sign * pc->feye[r->surf];
		bool enter = fe > need;
		if (sf->kind != SURF_PLANE || !(enter ? T > 0 : fe < -need))
			continue;
		/* the crossings, and past the entries the far points */
		double v[8][3];
		int k = 0;
		for (; k < 4; k++) {
			double slope = r->sign * v3_dot(sf->n, d[k]);
			double t = (need - fe) / slope;
			if (enter ? !(slope <= -CERT_COS) || !(t < T) :
			            !(slope >= CERT_COS))
				break;
			v3_madd(v[k], o, t, d[k]);
			if (enter)
				v3_madd(v[4 + k], o, T, d[k]);
		}
		if (k < 4)
			continue;
		const double (*cv)[3] = (const double (*)[3])v;
		if (!enter && box) {
			v3_copy(v[4], o);
			double e[8][3];
			for (k = 0; k < 4; k++) {
				v3_copy(e[k], d[k]);
				v3_sub(e[4 + k], v[ring[k + 1]], v[ring[k]]);
			}
			if (box_apart(cv, 5, (const double (*)[3])e, 8, box, need))
				return true;
		}
		/* the apex: the eye, or the first entry */
		const double *apex = enter ? v[0] : o;
		const double (*pts)[3] = enter ? cv + 1 : cv;
		int np = enter ? 7 : 4;
		if (quadric_keeps_off(s, pc, pr, apex, pts, np, need) ||
		    plane_keeps_off(s, pc, pr, apex, pts, np, NULL, 0, need))
			return true;
	}
	return false;
}

/* Whether every ray of the infinite pyramid from the eye o through
 * corners d[0..4), whose side planes py holds, stays outside primitive pr
 * by need: by a plane half-space that holds at the eye and that no corner
 * direction goes towards, by its envelope or its box lying outside a side
 * or behind the eye, or by a sphere or cylinder it bounds on its inside. */
static bool cone_misses(const vc_scene *s, const prune_ctx *pc,
                        const prim *pr, const sphere_env *env,
                        const double o[3], const double (*d)[3],
                        const pyramid *py, double need)
{
	if (plane_keeps_off(s, pc, pr, NULL, NULL, 0, d, 4, need))
		return true;
	if (!(env->r < INFINITY))
		return false;
	double oc[3], R = env_reach(s, env, o, need, oc);
	if (v3_dot(oc, py->axis) < -R || env_outside_side(py, oc, R))
		return true;
	double scratch_box[8][3];
	const double (*box)[3] = prune_box(s, pc, pr, env, scratch_box);
	if (box && box_outside_side(py, o, box, need))
		return true;
	/* up to T the rays lie in the hull of the eye and the corners at T:
	 * what keeps that hull off keeps the rays off */
	double T = reach_along(d, py->axis, oc, R), v[5][3], e[8][3];
	if (!(T > 0))
		return false;
	for (int k = 0; k < 4; k++) {
		v3_madd(v[k], o, T, d[k]);
		v3_copy(e[k], d[k]);
	}
	v3_copy(v[4], o);
	static const int ring[5] = { 0, 1, 3, 2, 0 };
	for (int k = 0; k < 4; k++)
		v3_sub(e[4 + k], v[ring[k + 1]], v[ring[k]]);
	if (box && box_apart((const double (*)[3])v, 5, (const double (*)[3])e, 8,
	                     box, need))
		return true;
	return quadric_keeps_off(s, pc, pr, o, (const double (*)[3])v, 4, need);
}

/* The part of the pyramid from the eye o along corners d[0..4) between
 * two planes of pr, inflated by need: one the eye is outside of and each
 * corner enters, one it is inside of and each corner leaves, each corner
 * entering before it leaves; it holds all the pyramid has of pr, and it
 * is the hull of the eight crossings, into v.  False when pr has no such
 * pair. */
static bool slab_of(const vc_scene *s, const prune_ctx *pc, const prim *pr,
                    const double o[3], const double (*d)[3], double need,
                    double v[8][3])
{
	double tin[4], tout[4], bin = -INFINITY, bout = INFINITY;
	for (int32_t j = 0; j < pr->count; j++) {
		const surfref *r = &s->refs[pr->first + j];
		const surface *sf = &s->surf[r->surf];
		if (sf->kind != SURF_PLANE)
			continue;
		double fe = r->sign * pc->feye[r->surf], t[4], lo = INFINITY, hi = 0;
		bool entering = fe > need, ok = entering || fe < -need;
		for (int k = 0; k < 4 && ok; k++) {
			double slope = r->sign * v3_dot(sf->n, d[k]);
			ok = entering ? slope <= -CERT_COS : slope >= CERT_COS;
			t[k] = (need - fe) / slope;
			lo = dmin(lo, t[k]);
			hi = dmax(hi, t[k]);
		}
		if (!ok)
			continue;
		/* the latest entry, the earliest exit */
		if (entering && lo > bin) {
			bin = lo;
			memcpy(tin, t, sizeof t);
		} else if (!entering && hi < bout) {
			bout = hi;
			memcpy(tout, t, sizeof t);
		}
	}
	if (!(bin > -INFINITY && bout < INFINITY))
		return false;
	for (int k = 0; k < 4; k++) {
		if (!(tin[k] < tout[k]) || !isfinite(tout[k]))
			return false;
		v3_madd(v[k], o, tin[k], d[k]);
		v3_madd(v[4 + k], o, tout[k], d[k]);
	}
	return true;
}

bool prune_certify_block_miss(const vc_scene *s, const prune_ctx *pc,
                              const cam_basis *cam, const node *in, int32_t n,
                              int32_t *mask, const prune_rect *r)
{
	if (n == 0)
		return true;
	double o[3], d[4][3];
	for (int k = 0; k < 4; k++)
		cam_ray(cam, k & 1 ? r->x1 : r->x0, k & 2 ? r->y1 : r->y0, o, d[k]);
	const double (*cd)[3] = (const double (*)[3])d;
	pyramid py;
	pyramid_of(o, cd, NULL, 0, &py);
	double need = CERT_TOL * s->tol;
	for (int32_t i = 0; i < n; i++) {
		const node *nd = &in[i];
		if (nd->op != N_LEAF)
			mask[i] = tree_missed(nd, mask);
		else
			mask[i] = s->prims[nd->left].positive &&
			          cone_misses(s, pc, &s->prims[nd->left], &nd->env, o, cd,
			                      &py, need);
	}
	if (mask[n - 1])
		return true;
	/* else each positive primitive the pyramid meets, as far as it does
	 * (its slab), inside a carving part, the others out (background
	 * through a hole), or kept off past one of its caps */
	int8_t val[CARVE_MAX];
	int32_t flag[CARVE_MAX];
	if (n > CARVE_MAX)
		return false;
	known_values(in, n, mask, val);
	bool carve = pc->carvers & (CARVER_MAY | CARVER_OUT), flagged = false;
	for (int32_t i = 0; i < n; i++) {
		const node *nd = &in[i];
		const prim *pr = &s->prims[nd->left];
		double v[8][3], box[8][3];
		if (nd->op != N_LEAF || !pr->positive || val[i] == TRI_OUT)
			continue;
		if (carve && slab_of(s, pc, pr, o, cd, need, v)) {
			if (!flagged)
				carving(in, n, false, val, flag);
			flagged = true;
			if (carved_hull(s, pc, in, n, flag, -1, (const double (*)[3])v, 8,
			                CARVER_MAY) == CARVED)
				continue;
		}
		/* or kept off past a cap: beside a disc's rim, seen from inside
		 * its plane or from outside */
		double oc[3], R = env_reach(s, &nd->env, o, need, oc);
		double T = nd->env.r < INFINITY ? reach_along(cd, py.axis, oc, R) : -1;
		if (!cap_keeps_off(s, pc, pr, o, cd,
		                   prune_box(s, pc, pr, &nd->env, box), T, need))
			return false;
	}
	return true;
}

bool prune_certify_block(const vc_scene *s, const prune_ctx *pc,
                         const cam_basis *cam, const node *in, int32_t n,
                         int32_t *mask, int32_t surf, int root,
                         const prune_rect *r, uint8_t *side_out,
                         int32_t *owner)
{
	prune_hits hits;
	return prune_certify_block_hits(s, pc, cam, in, n, mask, surf, root, r,
	                                side_out, owner, &hits);
}

/* The most points clipped_part takes, and the most it gives. */
#define CLIP_IN (2 * HULL_MAX + 1)
#define CLIP_OUT (CLIP_IN + CLIP_IN * (CLIP_IN - 1) / 2)

/* Points whose hull is the part of the hull of p[0..np) where plane sf's
 * half-space sign is not held by need (its outside, grown inward by
 * need): the points there, and where each pair of them crosses that
 * depth; their count, into q. */
static int clipped_part(const surface *sf, int sign, double need,
                        const double (*p)[3], int np, double (*q)[3])
{
	double f[CLIP_IN];
	int nq = 0;
	for (int k = 0; k < np; k++) {
		f[k] = sign * quad_eval(sf, p[k]) + need;
		if (f[k] >= 0)
			v3_copy(q[nq++], p[k]);
	}
	for (int a = 0; a < np; a++)
		for (int b = a + 1; b < np; b++)
			if ((f[a] >= 0) != (f[b] >= 0)) {
				double e[3];
				v3_sub(e, p[b], p[a]);
				v3_madd(q[nq++], p[a], f[a] / (f[a] - f[b]), e);
			}
	return nq;
}

/* Whether q[0..nq) lie, by need, inside a convex carving part (flag as
 * carving() left it: CARVE_IN_OUT); those on plane surf (-1: none) may
 * lie on it where the part has it as a face with the eye inside (then
 * the rays' points before their hits on it are inside it too). */
static bool held_by_carver(const vc_scene *s, const prune_ctx *pc,
                           const node *in, int32_t n, const int32_t *flag,
                           int32_t surf, const double (*q)[3], int nq)
{
	int8_t holds[CARVE_MAX];
	for (int32_t k = 0; k < n; k++) {
		const node *nd = &in[k];
		if (nd->op == N_LEAF) {
			const prim *pr = &s->prims[nd->left];
			int32_t face = -1;
			for (int32_t j = 0; j < pr->count && surf >= 0; j++) {
				const surfref *r = &s->refs[pr->first + j];
				if (r->surf == surf && s->surf[surf].kind == SURF_PLANE &&
				    r->sign * pc->feye[surf] < -CERT_TOL * s->tol)
					face = surf;
			}
			holds[k] = (pc->carver[nd->left] & CARVER_MAY) &&
			           holds_hull(s, pc, pr, face, q, nq);
		} else {
			holds[k] = nd->op == N_INTERSECTION && holds[nd->left] &&
			           holds[nd->right];
		}
		if (holds[k] && flag[k] & CARVE_IN_OUT)
			return true;
	}
	return false;
}

/* Whether the part of the hull of p[0..np) outside half-space sign * f
 * <= 0 of sf (by need) is kept off, by its box or a plane of it, every
 * positive leaf val leaves unknown, or lies inside another carving part.
 * flag is carving()'s with val. */
static bool part_kept_off(const vc_scene *s, const prune_ctx *pc,
                          const node *in, int32_t n, const int32_t *flag,
                          const int8_t *val, int32_t surf, const surface *sf,
                          int sign, const double (*p)[3], int np, double need)
{
	double q[CLIP_OUT][3];
	int nq = clipped_part(sf, sign, need, p, np, q);
	const double (*cq)[3] = (const double (*)[3])q;
	/* that part inside another carving part (the bore the rays go on into
	 * past the window), or kept off */
	if (nq == 0 || held_by_carver(s, pc, in, n, flag, surf, cq, nq))
		return true;
	for (int32_t i = 0; i < n; i++) {
		const node *li = &in[i];
		if (li->op != N_LEAF || !s->prims[li->left].positive ||
		    val[i] != TRI_UNKNOWN)
			continue;
		const prim *pi = &s->prims[li->left];
		double bx[8][3];
		const double (*box)[3] = prune_box(s, pc, pi, &li->env, bx);
		if (!(box && box_apart(cq, nq, NULL, 0, box, need)) &&
		    !plane_keeps_off(s, pc, pi, q[0], cq + 1, nq - 1, NULL, 0, need))
			return false;
	}
	return true;
}

/* Whether the hull of p[0..np) (the eye first, then the rays' points
 * before their hits on surf) is out of the solid in[0..n): a carving part
 * of planes (a primitive, or an intersection of them; carving, the leaves
 * as val says) such that every positive leaf val leaves unknown is kept
 * off the hull's part outside each of the part's planes but surf (on
 * whose inside the eye lies, the hits on it), or the outside of a single
 * plane holding the eye, out of which the tree is out, such that they are
 * kept off the hull's part inside it (past a rib's cut-off part).  Then
 * whatever of those leaves the hull holds lies inside the part.  flag is
 * carving()'s with val. */
static bool carved_pyramid(const vc_scene *s, const prune_ctx *pc,
                           const node *in, int32_t n, const int32_t *flag,
                           const int8_t *val, int32_t surf,
                           const double (*p)[3], int np, double need)
{
	if (np > CLIP_IN || n > CARVE_MAX)
		return false;
	int32_t first[CARVE_MAX];
	int8_t flat[CARVE_MAX];
	for (int32_t c = 0; c < n; c++) {
		const node *nd = &in[c];
		if (nd->op == N_LEAF) {
			const prim *pr = &s->prims[nd->left];
			const surfref *r0 = &s->refs[pr->first];
			if (pc->carver[nd->left] & CARVER_OUT && flag[c] & CARVE_OUT_OUT &&
			    r0->surf != surf &&
			    part_kept_off(s, pc, in, n, flag, val, surf,
			                  &s->surf[r0->surf], -r0->sign, p, np, need))
				return true;
			first[c] = c;
			flat[c] = (pc->carver[nd->left] & CARVER_MAY) != 0;
			for (int32_t j = 0; j < pr->count && flat[c]; j++) {
				const surfref *r = &s->refs[pr->first + j];
				flat[c] = s->surf[r->surf].kind == SURF_PLANE &&
				          (r->surf != surf ||
				           r->sign * pc->feye[r->surf] < -need * pc->gain[r->surf]);
			}
		} else {
			first[c] = first[nd->left];
			flat[c] = nd->op == N_INTERSECTION && flat[nd->left] &&
			          flat[nd->right];
		}
		if (!flat[c] || !(flag[c] & CARVE_IN_OUT))
			continue;
		bool ok = true;
		for (int32_t l = first[c]; l <= c && ok; l++) {
			if (in[l].op != N_LEAF)
				continue;
			const prim *pl = &s->prims[in[l].left];
			for (int32_t j = 0; j < pl->count && ok; j++) {
				const surfref *r = &s->refs[pl->first + j];
				ok = r->surf == surf ||
				     part_kept_off(s, pc, in, n, flag, val, surf,
				                   &s->surf[r->surf], r->sign, p, np, need);
			}
		}
		if (ok)
			return true;
	}
	return false;
}

/* For a second root, the rays are out of the solid between the two
 * roots, the part of them inside K, which lies in the hull of v0[0..n0)
 * and v1[0..n1): where the one primitive bounded by surf holds it by need
 * in its other half-spaces (planes and the insides of spheres and
 * cylinders are convex, so their vertices decide), and the tree is out
 * with that leaf in (out_with); the part outside one of its planes may
 * lie inside another carving part instead (a bore going on into a round
 * end), or off every covering primitive (above a plate its bores cross).
 * Returns that leaf, or -1. */
#define CHORD_IN (2 * HULL_MAX)

static int32_t inside_leaf(const vc_scene *s, const prune_ctx *pc,
                           const node *in, int32_t n, int32_t surf,
                           const double (*v0)[3], int n0,
                           const double (*v1)[3], int n1)
{
	int32_t leaf = -1;
	for (int32_t i = 0; i < n; i++) {
		if (in[i].op != N_LEAF || !bounds_surface(s, &s->prims[in[i].left], surf))
			continue;
		if (leaf >= 0)
			return -1;
		leaf = i;
	}
	if (leaf < 0 || n0 + n1 > CHORD_IN)
		return -1;
	double u[CHORD_IN][3];
	memcpy(u, v0, sizeof(double) * 3 * (size_t)n0);
	memcpy(u + n0, v1, sizeof(double) * 3 * (size_t)n1);
	int nu = n0 + n1;
	const prim *pr = &s->prims[in[leaf].left];
	int32_t flag[CARVE_MAX];
	int8_t val[CARVE_MAX];
	bool flagged = false;
	for (int32_t j = 0; j < pr->count; j++) {
		const surfref *r = &s->refs[pr->first + j];
		const surface *sf = &s->surf[r->surf];
		if (r->surf == surf)
			continue;
		if (!convex_ref(s, r))
			return -1;
		double lim = -CERT_TOL * s->tol * pc->gain[r->surf];
		int k = 0;
		while (k < nu && r->sign * quad_eval(sf, u[k]) < lim)
			k++;
		if (k == nu)
			continue;
		if (sf->kind != SURF_PLANE || n > CARVE_MAX)
			return -1;
		if (!flagged) {
			carving(in, n, false, NULL, flag);
			memset(val, TRI_UNKNOWN, (size_t)n);
			flagged = true;
		}
		if (!part_kept_off(s, pc, in, n, flag, val, -1, sf, r->sign,
		                   (const double (*)[3])u, nu, CERT_TOL * s->tol))
			return -1;
	}
	return leaf;
}

bool prune_certify_block_hits(const vc_scene *s, const prune_ctx *pc,
                              const cam_basis *cam, const node *in, int32_t n,
                              int32_t *mask, int32_t surf, int root,
                              const prune_rect *r, uint8_t *side_out,
                              int32_t *owner, prune_hits *hits)
{
	if (n == 0)
		return false;
	double o[3], d[4][3], v[HULL_MAX][3], v0[HULL_MAX][3];
	for (int k = 0; k < 4; k++)
		cam_ray(cam, k & 1 ? r->x1 : r->x0, k & 2 ? r->y1 : r->y0, o, d[k]);
	const double (*cd)[3] = (const double (*)[3])d;
	far_plane fp;
	int sign, nv = block_hits(s, pc, surf, root, o, cd, v, &sign, &fp);
	if (!nv)
		return false;
	const double (*cv)[3] = (const double (*)[3])v;
	double qc[3] = { 0, 0, 0 }, rho = 0;
	for (int k = 0; k < nv; k++)
		v3_madd(qc, qc, 1.0 / nv, v[k]);
	for (int k = 0; k < nv; k++)
		rho = dmax(rho, v3_dist(qc, v[k]));
	double need = CERT_TOL * s->tol;
	/* the ray enters the solid at its hit ... */
	int side = tree_side(s, pc, in, n, mask, surf, cv, nv, qc, rho, need);
	if (!side || (side == 1) != (sign > 0))
		return false;
	*owner = block_owner(s, in, n, mask, surf);
	/* ... and is out of it before: at a second root, out inside K, and
	 * before K's first root as a first root is before its hit: the
	 * pyramid from the eye to those (pv) keeps off every positive
	 * primitive but those entered at the hit */
	const double (*pv)[3] = cv;
	int pn = nv;
	far_plane fp_hits = fp;
	if (root) {
		int s0, n0 = block_hits(s, pc, surf, 0, o, cd, v0, &s0, &fp);
		pv = (const double (*)[3])v0;
		if (!n0)
			return false;
		int32_t leaf = inside_leaf(s, pc, in, n, surf, pv, n0, cv, nv);
		if (leaf < 0)
			return false;
		if (!out_with(in, n, leaf, mask, NULL)) {
			/* again with the leaves kept off the rays up to their hits out
			 * (a wall behind, a part beside) */
			int8_t val[CARVE_MAX];
			if (n > CARVE_MAX)
				return false;
			pyramid pf;
			pyramid_of(o, cd, cv, nv, &pf);
			pf.far = fp_hits;
			for (int32_t i = 0; i < n; i++) {
				const node *nd = &in[i];
				mask[i] = nd->op == N_LEAF && s->prims[nd->left].positive &&
				          pyramid_misses(s, pc, &s->prims[nd->left], &nd->env,
				                         o, cv, nv, &pf, need);
			}
			known_values(in, n, mask, val);
			if (!out_with(in, n, leaf, mask, val))
				return false;
		}
		pn = n0;
	}
	pyramid py;
	pyramid_of(o, cd, pv, pn, &py);
	py.far = fp;
	/* missed: the pyramid inside a carving part; else a leaf the pyramid
	 * keeps off, or entered at the hit */
	int32_t flag[CARVE_MAX];
	int carve = CARVED_NONE;
	if (pc->carvers & (CARVER_EYE | CARVER_OUT) && n <= CARVE_MAX) {
		carving(in, n, false, NULL, flag);
		carve = carved_hull(s, pc, in, n, flag, root ? -1 : surf, pv, pn,
		                    CARVER_EYE);
		if (carve == CARVED)
			goto proved;
	}
	for (int32_t i = 0; i < n; i++) {
		const node *nd = &in[i];
		if (nd->op != N_LEAF)
			mask[i] = tree_missed(nd, mask);
		else if (!s->prims[nd->left].positive)
			mask[i] = 0;
		else {
			const prim *pr = &s->prims[nd->left];
			bool entered = false;
			for (int32_t j = 0; j < pr->count && !entered && !root; j++) {
				const surfref *rf = &s->refs[pr->first + j];
				entered = rf->surf == surf && (rf->sign > 0) == (side == 1);
			}
			mask[i] = entered || pyramid_misses(s, pc, pr, &nd->env, o, pv, pn,
			                                    &py, need);
		}
	}
	if (!mask[n - 1]) {
		/* else the pyramid inside a carving part, the leaves kept off it
		 * out; or what it holds of the others inside one */
		int8_t val[CARVE_MAX];
		if (!pc->carvers || n > CARVE_MAX)
			return false;
		known_values(in, n, mask, val);
		carving(in, n, false, val, flag);
		if (carve != CARVED_NOT ||
		    carved_hull(s, pc, in, n, flag, root ? -1 : surf, pv, pn,
		                CARVER_EYE) != CARVED) {
			double h[CLIP_IN][3];
			if (pn + 1 > CLIP_IN)
				return false;
			v3_copy(h[0], o);
			memcpy(h[1], pv, sizeof(double) * 3 * (size_t)pn);
			if (!carved_pyramid(s, pc, in, n, flag, val, root ? -1 : surf,
			                    (const double (*)[3])h, pn + 1, need))
				return false;
		}
	}
proved:
	*side_out = (uint8_t)side;
	memcpy(hits->v, v, sizeof(double) * 3 * (size_t)nv);
	hits->nv = root ? 0 : nv;
	hits->sign = sign;
	return true;
}

/* ---- the shadow certificate ---------------------------------------------
 *
 * The shadow rays of a certified block run from its hits, which lie in
 * the hull of hits->v, to a point light lp: within the pyramid from lp to
 * that hull.  Where the solid is on the convex side K of surf (a plane, or
 * the inside of a sphere or cylinder) and lp is clearly outside K, each
 * ray leaves K at its start, so a primitive inside K has no point on it
 * past the start's own root; every other positive primitive the pyramid
 * keeps off by need, as the eye's pyramid does.  Then the solid has no
 * boundary point on any of those rays: every pixel is lit, as csg_blocked
 * finds. */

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
	pyramid_extent(lp, (const double (*)[3])h->v, h->nv, py);
	py->apex = lp;
	py->nside = 0;
	const surface *sf = &s->surf[surf];
	if (sf->kind != SURF_PLANE) {
		py->far.slack = INFINITY;
		return;
	}
	if (h->nv == 4)
		pyramid_sides((const double (*)[3])e, mean, py);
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
	const double (*box)[3] = prune_box(lq->s, lq->pc, pr, env, bx);
	return nq == 0 || (box && box_apart(q, nq, NULL, 0, box, lq->need)) ||
	       plane_keeps_off(lq->s, lq->pc, pr, q[0], q + 1, nq - 1, NULL, 0,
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
	int nq = clipped_part(&s->surf[r->surf], -r->sign, lq->need,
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
		part.npart = clipped_part(&s->surf[pl[j].surf], pl[j].sign, lq->need,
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
	return h->nv == 1 ? segment_misses(s, lq->pc, pr, &nd->env, v[0], false,
	                                   lq->L, lq->len, lq->need)
	                  : pyramid_misses(s, lq->pc, pr, &nd->env, lq->lp, v,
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

/* ---- the dark certificate -----------------------------------------------
 *
 * A shadow ray is blocked when the solid has a boundary point strictly
 * inside csg_blocked's window.  A root q of a guess surface, met at a
 * clear angle, well inside the window and not the start's own root, is
 * one when every other half-space of the tree decides q by a margin and
 * the solid lies on one side of the surface only: the spans have an end
 * there too (quad_span's roots are quad_roots', bit for bit), and nothing
 * else changes within the margin around it. */
/* How far from q the sign of f stays that of f(q), by ball_change's
 * bound (the r at which a r + b r^2 uses up f's margin); negative when
 * f(q) is too close to call. */
static double decided_within(const vc_scene *s, const prune_ctx *pc,
                             int32_t sf, const double q[3], double need,
                             double *f)
{
	double a, b;
	*f = ball_change(s, pc, sf, q, &a, &b);
	double slack = fabs(*f) - need * pc->gain[sf];
	if (!(slack >= 0))
		return -1;
	return b == 0 ? slack / a : (sqrt(a * a + 4 * b * slack) - a) / (2 * b);
}

/* Primitive pr's mask at q (hull_mask's, on surf taken both ways) and in
 * *rad how far from q it holds; 4 when a half-space is too close to
 * call. */
static unsigned prim_mask_within(const vc_scene *s, const prune_ctx *pc,
                                 const prim *pr, int32_t surf,
                                 const double q[3], double need, double *rad)
{
	unsigned mask = 3;
	bool unsure = false;
	double r = INFINITY;
	for (int32_t j = 0; j < pr->count; j++) {
		const surfref *rf = &s->refs[pr->first + j];
		if (rf->surf == surf) {
			mask &= rf->sign > 0 ? 1u : 2u;
			continue;
		}
		double f, within = decided_within(s, pc, rf->surf, q, need, &f);
		if (within < 0) {
			unsure = true;
		} else if (rf->sign * f > 0) {
			*rad = within;
			return 0;
		} else {
			r = dmin(r, within);
		}
	}
	*rad = r;
	return unsure ? 4 : mask;
}

/* tree_side's mask of node i at the point q alone, and in *rad how far
 * from q it holds (on surf); each operand is asked only when the other
 * leaves the result open (an operand nobody asks may be too close to
 * call); 4 when one asked is.  The recursion is as deep as the tree,
 * which PRUNE_LIT_MAX_NODES bounds. */
static unsigned point_side(const vc_scene *s, const prune_ctx *pc,
                           const node *in, int32_t i, int32_t surf,
                           const double q[3], double need, double *rad)
{
	const node *nd = &in[i];
	if (nd->op == N_LEAF) {
		const prim *pr = &s->prims[nd->left];
		double room = nd->env.r < INFINITY ?
		              v3_dist(q, nd->env.c) - nd->env.r - 2 * need : -1;
		if (room > 0 && !bounds_surface(s, pr, surf)) {
			*rad = room;
			return 0;
		}
		return prim_mask_within(s, pc, pr, surf, q, need, rad);
	}
	double ra, rb;
	unsigned a = point_side(s, pc, in, nd->left, surf, q, need, &ra);
	*rad = ra;
	if (a == 4 || (nd->op == N_UNION ? a == 3 : a == 0))
		return a;
	unsigned b = point_side(s, pc, in, nd->right, surf, q, need, &rb);
	*rad = dmin(ra, rb);
	if (b == 4)
		return 4;
	return nd->op == N_UNION ? a | b : nd->op == N_INTERSECTION ? a & b :
	       a & ~b & 3u;
}

bool prune_certify_dark(const vc_scene *s, const prune_ctx *pc, int32_t occ,
                        int32_t from, const double p[3], const double L[3],
                        double dist, prune_ball *ball)
{
	const surface *hs = &s->surf[occ];
	int32_t n = s->nnodes;
	double t[2];
	int nr = n > 0 && n <= PRUNE_LIT_MAX_NODES ? quad_roots(hs, p, L, t) : 0;
	double need = CERT_TOL * s->tol;
	double edge = csg_segment_tend(s, p, dist) + need;
	int own = occ == from ? (nr == 2 && fabs(t[1]) < fabs(t[0]) ? 1 : 0) : -1;
	for (int i = 0; i < nr; i++) {
		if (i == own || !(t[i] > edge && t[i] < dist - edge))
			continue;
		/* crossed at a clear angle: a simple root, the solid's side
		 * changing there */
		double q[3], g[3], rad;
		v3_madd(q, p, t[i], L);
		quad_gradient(hs, q, g);
		if (!(fabs(v3_dot(g, L)) >= CERT_COS * v3_len(g)))
			continue;
		/* within a ball the tree was decided over before */
		if (ball->surf == occ && v3_dist(q, ball->c) <= ball->r)
			return true;
		unsigned side = point_side(s, pc, s->nodes, n - 1, occ, q, need, &rad);
		if (side == 1 || side == 2) {
			ball->surf = occ;
			v3_copy(ball->c, q);
			ball->r = rad;
			return true;
		}
	}
	return false;
}
