/*
 * aa_miss.c - every ray through a small image rectangle misses the solid,
 * proved by branch and bound (aa_miss.h).
 *
 * The pyramid.  The rays through rectangle r are those from the eye o
 * along the quadrilateral spanned by its four corner directions.  Scaled
 * to D_k = d_k / (d_k . a), a the corners' mean direction, those lie in
 * one plane, and every point of the pyramid is o + s D(u, v): s the
 * distance along a, D the bilinear blend of the D_k, (u, v) in [0, 1]^2.
 * A piece [s0, s1] x [u0, u1] x [v0, v1] is a frustum, and over it a
 * linear function of the point ranges exactly over its corners: a
 * plane's f is f(o) + s (n . D), and each coordinate of a sphere's,
 * cylinder's or cone's local point is q(o) + s (L D), products of an
 * interval of s by one of D's.  The quadric's f, a sum of squares of
 * those coordinates, is bounded by interval arithmetic.
 *
 * The proof.  A half-space holds on a piece when its f is below minus
 * the certificates' margin there (64 tolerances; times the local map's
 * gain for a quadric, as in prune.c), fails when above it; a leaf fails
 * when one of its half-spaces does or the piece is off its envelope, and
 * holds when all hold; the tree combines these three-valued.  Where the
 * tree fails on every piece, no point of any ray is within the margin of
 * a boundary point the trace could find: each root the trace computes
 * lies on a surface undecided there, and with any value of those the tree
 * is out on both sides of it.  Pieces it does not fail on are split
 * along s, or across r when they are wider than long, and the pyramid
 * beyond the envelopes the solid lies in (the union's of its positive
 * leaves, a difference's left side's, the overlap of an intersection's)
 * is never looked at.
 */
#include <math.h>
#include <string.h>

#include "aa_miss.h"
#include "quadric.h"
#include "vec.h"

/* The certificates' margin in tolerances (prune.c's CERT_TOL). */
#define MISS_TOL 64.0
/* The largest tree tried, and the half-spaces of its leaves at most. */
#define MISS_NODES 64
#define MISS_REFS 256
/* Pieces evaluated at most; splits across r at most; the pieces waiting. */
#define MISS_PIECES 96
#define MISS_DEPTH 2
#define MISS_STACK 64
/* A piece undecided across all splits and this much shorter than it is
 * wide holds a boundary the rays cross or pass too near: not proved. */
#define MISS_THIN 0.25

enum { T_OUT, T_IN, T_UNKNOWN };

/* One half-space of a leaf: its values at the eye and the slopes along
 * the corner directions, and their ranges over the part of r at each
 * depth of the splits across it. */
typedef struct mref {
	uint8_t kind;
	int8_t sign;
	double margin;
	double e[3];          /* plane: sign f(o); quadric: q(o) */
	double g[MISS_DEPTH + 1][4][3];  /* at the part's corners: plane
	                                    sign n . D; quadric L D */
	double lo[MISS_DEPTH + 1][3], hi[MISS_DEPTH + 1][3];
} mref;

struct aa_miss {
	mref ref[MISS_REFS];
	int32_t first[MISS_NODES], count[MISS_NODES];  /* a leaf's refs */
	double slo[MISS_NODES], shi[MISS_NODES];       /* its envelope's s */
	const node *in;
	int32_t n;
	double wu, wv;        /* the widest spans of D across u and across v */
	int pieces;
};

struct aa_miss *aa_miss_new(const vc_scene *s)
{
	struct aa_miss *m = vc__alloc(s, sizeof *m);
	if (m)
		memset(m, 0, sizeof *m);
	return m;
}

void aa_miss_free(const vc_scene *s, struct aa_miss *m)
{
	if (m)
		vc__free(s, m, sizeof *m);
}

static int tri(int op, int a, int b)
{
	if (op == N_DIFFERENCE)
		b = b == T_UNKNOWN ? b : b == T_IN ? T_OUT : T_IN;
	if (op == N_UNION)
		return a == T_IN || b == T_IN ? T_IN :
		       a == T_OUT && b == T_OUT ? T_OUT : T_UNKNOWN;
	return a == T_OUT || b == T_OUT ? T_OUT :
	       a == T_IN && b == T_IN ? T_IN : T_UNKNOWN;
}

static double dmin(double a, double b)
{
	return a < b ? a : b;
}

static double dmax(double a, double b)
{
	return a > b ? a : b;
}

/* Component c of the slopes, bilinear over the part, at (iu, iv) / 2 of
 * it: a corner, the middle of a side (the mean of its ends) or the
 * centre (the mean of all four). */
static double grid_at(const double (*g)[3], int c, int iu, int iv)
{
	double r0 = iu == 0 ? g[0][c] : iu == 2 ? g[1][c] : 0.5 * (g[0][c] + g[1][c]);
	double r1 = iu == 0 ? g[2][c] : iu == 2 ? g[3][c] : 0.5 * (g[2][c] + g[3][c]);
	return iv == 0 ? r0 : iv == 2 ? r1 : 0.5 * (r0 + r1);
}

/* The slopes at depth dl, over quarter q of the part at dl - 1 (q < 0:
 * the whole of r, at depth 0), and their ranges. */
static void set_part(struct aa_miss *m, int dl, int q, int32_t nref)
{
	for (int32_t i = 0; i < nref; i++) {
		mref *f = &m->ref[i];
		int nc = f->kind == SURF_PLANE ? 1 : 3;
		for (int c = 0; c < nc; c++) {
			double lo = INFINITY, hi = -INFINITY;
			for (int k = 0; k < 4; k++) {
				double x = f->g[0][k][c];
				if (q >= 0)
					x = f->g[dl][k][c] =
					        grid_at((const double (*)[3])f->g[dl - 1], c,
					                (q & 1) + (k & 1), (q >> 1) + (k >> 1));
				lo = dmin(lo, x);
				hi = dmax(hi, x);
			}
			f->lo[dl][c] = lo;
			f->hi[dl][c] = hi;
		}
	}
}

/* e + s g over s in [a, b] (0 <= a) and g in [lo, hi]. */
static void affine(double e, double lo, double hi, double a, double b,
                   double *rlo, double *rhi)
{
	*rlo = e + (lo >= 0 ? a * lo : b * lo);
	*rhi = e + (hi >= 0 ? b * hi : a * hi);
}

/* Half-space f's value on the piece [a, b] at depth dl. */
static int ref_value(const mref *f, int dl, double a, double b)
{
	double lo, hi, slack;
	if (f->kind == SURF_PLANE) {
		affine(f->e[0], f->lo[dl][0], f->hi[dl][0], a, b, &lo, &hi);
		slack = f->margin + 1e-12 * (fabs(f->e[0]) +
		                             b * dmax(fabs(f->lo[dl][0]),
		                                      fabs(f->hi[dl][0])));
	} else {
		double sl[3], sh[3];
		for (int c = 0; c < 3; c++) {
			double ql, qh;
			affine(f->e[c], f->lo[dl][c], f->hi[dl][c], a, b, &ql, &qh);
			sl[c] = ql > 0 ? ql * ql : qh < 0 ? qh * qh : 0;
			sh[c] = dmax(ql * ql, qh * qh);
		}
		if (f->kind == SURF_SPHERE) {
			lo = sl[0] + sl[1] + sl[2] - 1;
			hi = sh[0] + sh[1] + sh[2] - 1;
		} else if (f->kind == SURF_CYLINDER) {
			lo = sl[0] + sl[1] - 1;
			hi = sh[0] + sh[1] - 1;
		} else {
			lo = sl[0] + sl[1] - sh[2];
			hi = sh[0] + sh[1] - sl[2];
		}
		if (f->sign < 0) {
			double t = lo;
			lo = -hi;
			hi = -t;
		}
		slack = f->margin + 1e-12 * (sh[0] + sh[1] + sh[2] + 1);
	}
	/* NaN decides nothing */
	if (lo > slack)
		return T_OUT;
	return hi < -slack ? T_IN : T_UNKNOWN;
}

/* Leaf i's value on the piece [a, b] at depth dl. */
static int leaf_value(const struct aa_miss *m, int32_t i, int dl, double a,
                      double b)
{
	if (!(m->slo[i] <= b && a <= m->shi[i]))
		return T_OUT;
	int v = T_IN;
	for (int32_t j = 0; j < m->count[i]; j++) {
		int rv = ref_value(&m->ref[m->first[i] + j], dl, a, b);
		if (rv == T_OUT)
			return T_OUT;
		if (rv == T_UNKNOWN)
			v = T_UNKNOWN;
	}
	return v;
}

/* Node i's value on the piece [a, b] at depth dl, from the top down: an
 * intersection or difference whose left side is out is out without its
 * right side. */
static int tree_value(const struct aa_miss *m, int32_t i, int dl, double a,
                      double b)
{
	const node *nd = &m->in[i];
	if (nd->op == N_LEAF)
		return leaf_value(m, i, dl, a, b);
	int l = tree_value(m, nd->left, dl, a, b);
	if (l == T_OUT && nd->op != N_UNION)
		return T_OUT;
	if (l == T_IN && nd->op == N_UNION)
		return T_IN;
	return tri(nd->op, l, tree_value(m, nd->right, dl, a, b));
}

/* Whether the tree is out on every piece of [u0, u1] x [v0, v1] between
 * s0 and s1, the slopes' ranges over it set at depth dl. */
static bool prove_part(struct aa_miss *m, int32_t nref, int dl, double u0,
                       double u1, double v0, double v1, double s0, double s1)
{
	double st[MISS_STACK][2];
	int top = 0;
	st[top][0] = s0;
	st[top++][1] = s1;
	while (top > 0) {
		top--;
		double a = st[top][0], b = st[top][1];
		if (++m->pieces > MISS_PIECES)
			return false;
		int v = tree_value(m, m->n - 1, dl, a, b);
		if (v == T_OUT)
			continue;
		if (v == T_IN)
			return false;
		double wide = b * fmax(m->wu * (u1 - u0), m->wv * (v1 - v0));
		if (dl < MISS_DEPTH && !(b - a > wide)) {
			/* wider than long: the four quarters of the part */
			double um = 0.5 * (u0 + u1), vm = 0.5 * (v0 + v1);
			for (int q = 0; q < 4; q++) {
				double qu0 = q & 1 ? um : u0, qu1 = q & 1 ? u1 : um;
				double qv0 = q & 2 ? vm : v0, qv1 = q & 2 ? v1 : vm;
				set_part(m, dl + 1, q, nref);
				if (!prove_part(m, nref, dl + 1, qu0, qu1, qv0, qv1, a, b))
					return false;
			}
			continue;
		}
		/* as long as wide and still undecided: an edge the rays cross */
		if (top + 2 > MISS_STACK || b - a < MISS_THIN * wide)
			return false;
		double mid = 0.5 * (a + b);
		st[top][0] = mid;
		st[top++][1] = b;
		st[top][0] = a;
		st[top++][1] = mid;
	}
	return true;
}

/* The half-spaces of leaf i (primitive pr) from the eye o along the
 * scaled corner directions D, into m->ref from *nref. */
static bool add_refs(struct aa_miss *m, const vc_scene *s,
                     const prune_ctx *pc, int32_t i, const prim *pr,
                     const double o[3], const double (*D)[3], double need,
                     int32_t *nref)
{
	if (*nref + pr->count > MISS_REFS)
		return false;
	m->first[i] = *nref;
	m->count[i] = pr->count;
	for (int32_t j = 0; j < pr->count; j++) {
		const surfref *r = &s->refs[pr->first + j];
		const surface *sf = &s->surf[r->surf];
		mref *f = &m->ref[(*nref)++];
		f->kind = sf->kind;
		f->sign = (int8_t)(r->sign > 0 ? 1 : -1);
		if (sf->kind == SURF_PLANE) {
			f->margin = need;
			v3_set(f->e, f->sign * pc->feye[r->surf], 0, 0);
			for (int k = 0; k < 4; k++)
				v3_set(f->g[0][k], f->sign * v3_dot(sf->n, D[k]), 0, 0);
		} else {
			f->margin = need * pc->gain[r->surf];
			quad_local(sf, o, f->e);
			for (int k = 0; k < 4; k++)
				m34_vector(f->g[0][k], sf->m, D[k]);
		}
		/* the ranges' minima and maxima would pass a NaN over */
		bool finite = isfinite(f->e[0]) && isfinite(f->e[1]) &&
		              isfinite(f->e[2]) && isfinite(f->margin);
		for (int k = 0; k < 4; k++)
			finite = finite && v3_finite(f->g[0][k]);
		if (!finite)
			return false;
	}
	return true;
}

/* Node i's span of s: where the pyramid may hold its solid, by its
 * envelope (a leaf's also off the pyramid's sides) and its children's. */
static void node_span(struct aa_miss *m, const vc_scene *s, int32_t i,
                      const double o[3], const double a[3],
                      const double (*side)[3], double need)
{
	const node *nd = &m->in[i];
	double lo = 0, hi = INFINITY;
	if (nd->op != N_LEAF) {
		double l0 = m->slo[nd->left], h0 = m->shi[nd->left];
		double l1 = m->slo[nd->right], h1 = m->shi[nd->right];
		if (nd->op == N_DIFFERENCE) {
			lo = l0;
			hi = h0;
		} else if (nd->op == N_INTERSECTION) {
			lo = fmax(l0, l1);
			hi = fmin(h0, h1);
		} else if (l0 > h0) {
			lo = l1;
			hi = h1;
		} else if (l1 > h1) {
			lo = l0;
			hi = h0;
		} else {
			lo = fmin(l0, l1);
			hi = fmax(h0, h1);
		}
	}
	const sphere_env *e = &nd->env;
	if (e->r < 0) {
		lo = INFINITY;
		hi = -INFINITY;
	} else if (e->r < INFINITY) {
		double oc[3];
		v3_sub(oc, e->c, o);
		double R = e->r + 2 * s->tol + need + 1e-9 * v3_len(oc);
		double along = v3_dot(oc, a);
		lo = fmax(lo, along - R);
		hi = fmin(hi, along + R);
		for (int k = 0; k < 4 && nd->op == N_LEAF; k++)
			if (v3_dot(oc, side[k]) > R)
				hi = -INFINITY;
	}
	m->slo[i] = lo;
	m->shi[i] = hi;
}

bool aa_miss_proved(struct aa_miss *m, const vc_scene *s,
                    const prune_ctx *pc, const cam_basis *cam,
                    const node *in, int32_t n, const prune_rect *r)
{
	m->pieces = 0;
	if (n == 0)
		return true;
	if (n > MISS_NODES)
		return false;
	double o[3], d[4][3], D[4][3], a[3] = { 0, 0, 0 };
	for (int k = 0; k < 4; k++) {
		cam_ray(cam, k & 1 ? r->x1 : r->x0, k & 2 ? r->y1 : r->y0, o, d[k]);
		v3_add(a, a, d[k]);
	}
	if (!(v3_normalize(a) > 0))
		return false;
	for (int k = 0; k < 4; k++) {
		double c = v3_dot(d[k], a);
		if (!(c > 0.5))
			return false;
		v3_scale(D[k], d[k], 1 / c);
	}
	/* the pyramid's side planes through o, outward */
	static const int ring[5] = { 0, 1, 3, 2, 0 };
	double side[4][3];
	for (int k = 0; k < 4; k++) {
		v3_cross(side[k], D[ring[k]], D[ring[k + 1]]);
		if (!(v3_normalize(side[k]) > 1e-12))
			v3_set(side[k], 0, 0, 0);
		else if (v3_dot(side[k], a) > 0)
			v3_scale(side[k], side[k], -1);
	}
	double e0[3], e1[3], e2[3], e3[3];
	v3_sub(e0, D[1], D[0]);
	v3_sub(e1, D[3], D[2]);
	v3_sub(e2, D[2], D[0]);
	v3_sub(e3, D[3], D[1]);
	m->wu = fmax(v3_len(e0), v3_len(e1));
	m->wv = fmax(v3_len(e2), v3_len(e3));
	m->in = in;
	m->n = n;
	double need = MISS_TOL * s->tol;
	int32_t nref = 0;
	for (int32_t i = 0; i < n; i++) {
		if (in[i].op == N_LEAF &&
		    !add_refs(m, s, pc, i, &s->prims[in[i].left], o,
		              (const double (*)[3])D, need, &nref))
			return false;
		node_span(m, s, i, o, a, (const double (*)[3])side, need);
	}
	double s0 = fmax(m->slo[n - 1], 0), s1 = m->shi[n - 1];
	if (s0 > s1)
		return true;
	if (!(s1 < INFINITY))
		return false;
	set_part(m, 0, -1, nref);
	return prove_part(m, nref, 0, 0, 1, 0, 1, s0, s1);
}
