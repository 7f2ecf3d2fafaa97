/*
 * compile.c - from the builder's records to the flat arrays the renderer
 * reads: every object's solid is expanded with its transforms and
 * materials pushed down to the primitives; same-operation chains are
 * flattened and rebuilt as balanced trees split by position (so 10,000
 * spheres in one union form a hierarchy of envelopes); coincident surfaces
 * are merged (merge.c); defaults are filled in.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "compile.h"
#include "envelope.h"
#include "merge.h"
#include "quadric.h"
#include "radix.h"
#include "vec.h"

/* An expanded tree node, before flattening. */
typedef struct enode {
	uint8_t op;           /* enum node_op */
	int32_t a, b;         /* children, or a = prim for N_LEAF */
} enode;

typedef struct expand_item {
	int32_t bn;           /* builder node */
	int32_t xf;           /* index into the matrix list, -1 = identity */
	int32_t mat;
	int32_t dst;          /* enode to fill */
} expand_item;

typedef struct build {
	vc_scene *s;
	enode *en;        int32_t nen, capen;
	expand_item *stk; int32_t nstk, capstk;
	double *xf;       int32_t nxf, capxf;   /* 12 doubles per matrix */
	surface *rawsurf; int32_t nraw, capraw;
	surfref *refs;    int32_t capref;
	prim *prims;      int32_t capprim;
	sphere_env *penv; int32_t cappenv;
	node *nodes;      int32_t capnodes;
	double origin[3];     /* of the frame compiled in, in the world */
	int32_t root_xf;      /* the world -> frame map in xf, or -1: none */
} build;

/* the test inline: a call for every element appended was 2% of a large
 * scene's compile */
#define GROW(b, arr, cap, need) \
	((need) <= (b)->cap || \
	 vc__grow((b)->s, (void **)&(b)->arr, &(b)->cap, (need), sizeof *(b)->arr))

static vc_status nomem(build *b)
{
	return vc_scene_fail(b->s, VC_ERR_NOMEM, NULL, 0, 0, "out of memory");
}

/* ---- primitives --------------------------------------------------------- */

static vc_status add_ref(build *b, const surface *sf, int32_t pi)
{
	vc_scene *s = b->s;
	if (!GROW(b, rawsurf, capraw, b->nraw + 1) ||
	    !GROW(b, refs, capref, s->nrefs + 1))
		return nomem(b);
	b->rawsurf[b->nraw] = *sf;
	surface *r = &b->rawsurf[b->nraw];
	quad_anchor(r, b->origin);
	/* every number finite: x * 0 is 0 for those, NaN for the others
	 * (one sum, not a test and a branch per number) */
	double z = r->d * 0;
	for (int i = 0; i < 3; i++)
		z += r->n[i] * 0 + r->o[i] * 0 + r->rel[i] * 0;
	double lin = 0;
	for (int i = 0; i < 12; i++) {
		double a = fabs(r->m[i]);
		z += a * 0;
		if (i % 4 != 3 && a > lin)
			lin = a;
	}
	/* the roots square the local direction: a quadric thinner than about
	 * 1e-150 would overflow them */
	bool ok = z == 0 && (r->kind == SURF_PLANE || lin <= 1e150);
	if (!ok)
		return vc_scene_fail(s, VC_ERR_RANGE, NULL, 0, 0,
		                     "a primitive is too large or too thin for a "
		                     "double once transformed");
	s->declared[sf->kind]++;
	b->refs[s->nrefs].surf = b->nraw++;
	b->refs[s->nrefs].sign = 1;
	s->nrefs++;
	b->prims[pi].count++;
	return VC_OK;
}

/* The map p -> L (p - af) of the compiled frame into primitive space about
 * the primitive's anchor point qa, af = M qa being its image in the frame
 * and L the linear part of inv = M^-1: the primitive's coordinates minus
 * those of qa.  Maps built on it see only differences of nearby points,
 * never the large coordinates of a primitive far from the origin, which
 * would cancel. */
static void anchored_inv(double out[12], const double inv[12],
                         const double af[3])
{
	double t[3];
	memcpy(out, inv, sizeof(double) * 12);
	out[3] = out[7] = out[11] = 0;
	m34_vector(t, out, af);
	out[3] = -t[0];
	out[7] = -t[1];
	out[11] = -t[2];
}

/* The half-space a.(q - qa) + beta <= 0 in primitive space, ainv the
 * anchored map of qa. */
static vc_status add_plane(build *b, int32_t pi, double ax, double ay,
                           double az, double beta, const double ainv[12])
{
	double a[3] = { ax, ay, az };
	surface sf;
	quad_plane_from_local(&sf, a, beta, ainv);
	return add_ref(b, &sf, pi);
}

/* The caps -w.(q - f) <= 0 and w.(q - f) - len <= 0; ainv anchored at f. */
static vc_status add_axial_caps(build *b, int32_t pi, const double w[3],
                                double len, const double ainv[12])
{
	vc_status st = add_plane(b, pi, -w[0], -w[1], -w[2], 0, ainv);
	if (st)
		return st;
	return add_plane(b, pi, w[0], w[1], w[2], -len, ainv);
}

/* An orthonormal frame u, v around the unit axis w. */
static void axis_frame(const double w[3], double u[3], double v[3])
{
	double t[3] = { 1, 0, 0 };
	if (fabs(w[0]) > 0.6)
		v3_set(t, 0, 1, 0);
	v3_cross(u, t, w);
	v3_normalize(u);
	v3_cross(v, w, u);
}

/* Builds the map with rows ku, kv, kw (already scaled) from primitive
 * space about the axis' start, plus kz0 added to the third coordinate,
 * composed after ainv (the frame -> primitive space anchored there). */
static void axial_map(double out[12], const double ku[3], const double kv[3],
                      const double kw[3], double kz0, const double ainv[12])
{
	double k[12] = {
		ku[0], ku[1], ku[2], 0,
		kv[0], kv[1], kv[2], 0,
		kw[0], kw[1], kw[2], kz0,
	};
	m34_mul(out, k, ainv);
}

static vc_status make_prim(build *b, const bnode *bn, const double *m,
                           int32_t mat, int32_t *out)
{
	vc_scene *s = b->s;
	double id[12], inv[12], ainv[12], af[3];
	if (!m) {
		/* untransformed: the identity is its own inverse (anchored_inv
		 * reads only the linear part) */
		m34_identity(id);
		m = id;
		memcpy(inv, id, sizeof inv);
	}
	for (int i = 0; i < 12 && m != id; i++)
		if (!isfinite(m[i]))
			return vc_scene_fail(s, VC_ERR_RANGE, NULL, 0, 0,
			                     "transforms overflow: their product is "
			                     "beyond the range of a double");
	if (m != id && !m34_invert(inv, m))
		return vc_scene_fail(s, VC_ERR_RANGE, NULL, 0, 0,
		                     "transform is singular (zero scale?)");
	if (!GROW(b, prims, capprim, s->nprims + 1) ||
	    !GROW(b, penv, cappenv, s->nprims + 1))
		return nomem(b);
	int32_t pi = s->nprims++;
	prim *p = &b->prims[pi];
	p->first = s->nrefs;
	p->count = 0;
	p->material = mat;
	p->kind = bn->kind;
	sphere_env *env = &b->penv[pi];
	const double *q = &s->bparam[bn->p];
	vc_status st = VC_OK;
	surface sf;

	switch (bn->kind) {
	case B_SPHERE: {
		/* (1/r) (q - centre), anchored at the centre */
		m34_point(af, m, q);
		anchored_inv(ainv, inv, af);
		double k[12] = { 1 / q[3], 0, 0, 0,  0, 1 / q[3], 0, 0,
		                 0, 0, 1 / q[3], 0 };
		double w2l[12];
		m34_mul(w2l, k, ainv);
		quad_make(&sf, SURF_SPHERE, w2l);
		st = add_ref(b, &sf, pi);
		v3_copy(env->c, af);
		/* m34_norm2 of the identity, without its rotations */
		env->r = q[3] * (m == id ? 1 + 1e-12 : m34_norm2(m));
		break;
	}
	case B_CYLINDER:
	case B_CONE: {
		const double *f = q, *t = q + 3;
		double w[3], u[3], v[3];
		v3_sub(w, t, f);
		double len = v3_normalize(w);
		axis_frame(w, u, v);
		double r0 = q[6], r1 = bn->kind == B_CONE ? q[7] : q[6];
		double ku[3], kv[3], kw[3], w2l[12];
		m34_point(af, m, f);
		anchored_inv(ainv, inv, af);
		if (bn->kind == B_CYLINDER) {
			v3_scale(ku, u, 1 / r0);
			v3_scale(kv, v, 1 / r0);
			v3_scale(kw, w, 1 / len);
			axial_map(w2l, ku, kv, kw, 0, ainv);
			quad_make(&sf, SURF_CYLINDER, w2l);
		} else {
			/* z' = r0 + (r1 - r0) s / len: the radius at axial
			 * distance s, so the cone is x'^2 + y'^2 = z'^2 */
			v3_scale(kw, w, (r1 - r0) / len);
			axial_map(w2l, u, v, kw, r0, ainv);
			quad_make(&sf, SURF_CONE, w2l);
		}
		st = add_ref(b, &sf, pi);
		if (!st)
			st = add_axial_caps(b, pi, w, len, ainv);
		double e0[3], e1[3], a0[3], b0[3], a1[3], b1[3];
		v3_copy(e0, af);
		m34_point(e1, m, t);
		m34_vector(a0, m, u); m34_vector(b0, m, v);
		v3_scale(a1, a0, r1); v3_scale(b1, b0, r1);
		v3_scale(a0, a0, r0); v3_scale(b0, b0, r0);
		*env = env_two_ellipses(e0, a0, b0, e1, a1, b1);
		break;
	}
	case B_BOX: {
		/* the faces about the centre: lo_i - c_i <= q_i - c_i <= hi_i - c_i */
		double c[3] = { (q[0] + q[3]) / 2, (q[1] + q[4]) / 2, (q[2] + q[5]) / 2 };
		m34_point(af, m, c);
		anchored_inv(ainv, inv, af);
		for (int i = 0; i < 3 && !st; i++) {
			double ax[3] = { 0, 0, 0 };
			ax[i] = 1;
			st = add_plane(b, pi, -ax[0], -ax[1], -ax[2], q[i] - c[i], ainv);
			if (!st)
				st = add_plane(b, pi, ax[0], ax[1], ax[2], c[i] - q[3 + i],
				               ainv);
		}
		v3_copy(env->c, af);
		env->r = 0;
		for (int i = 0; i < 8; i++) {
			double k[3] = { q[(i & 1) ? 3 : 0], q[(i & 2) ? 4 : 1],
			                q[(i & 4) ? 5 : 2] }, wk[3];
			m34_point(wk, m, k);
			env->r = fmax(env->r, v3_dist(wk, env->c));
		}
		break;
	}
	default: { /* B_HALFSPACE: n.q - d <= 0, about its point nearest 0 */
		double qa[3];
		v3_scale(qa, q, q[3] / v3_dot(q, q));
		m34_point(af, m, qa);
		anchored_inv(ainv, inv, af);
		st = add_plane(b, pi, q[0], q[1], q[2], v3_dot(q, qa) - q[3], ainv);
		v3_set(env->c, 0, 0, 0);
		env->r = INFINITY;
		break;
	}
	}
	/* a bounded primitive's envelope must be a number within the scene's
	 * extent; overflow would make it look unbounded */
	if (!st && bn->kind != B_HALFSPACE &&
	    !(v3_finite(env->c) && env->r >= 0 &&
	      v3_len(env->c) + env->r <= VC_SCENE_EXTENT))
		st = vc_scene_fail(s, VC_ERR_RANGE, NULL, 0, 0,
		                   "scene too large: its bounded solids must lie "
		                   "within 1e100 of the origin");
	*out = pi;
	return st;
}

/* ---- expansion: builder DAG -> tree with primitives --------------------- */

static vc_status new_enode(build *b, int32_t *out)
{
	if (!GROW(b, en, capen, b->nen + 1))
		return nomem(b);
	memset(&b->en[b->nen], 0, sizeof(enode));
	*out = b->nen++;
	return VC_OK;
}

static vc_status push_item(build *b, int32_t bn, int32_t xf, int32_t mat,
                           int32_t dst)
{
	if (!GROW(b, stk, capstk, b->nstk + 1))
		return nomem(b);
	expand_item it = { bn, xf, mat, dst };
	b->stk[b->nstk++] = it;
	return VC_OK;
}

/* Expands one solid iteratively (chains may be 10,000 deep) into the enode
 * at dst. */
static vc_status expand(build *b, int32_t solid, int32_t mat, int32_t dst)
{
	vc_scene *s = b->s;
	vc_status st = push_item(b, solid, b->root_xf, mat, dst);
	while (!st && b->nstk > 0) {
		expand_item it = b->stk[--b->nstk];
		const bnode *bn = &s->bn[it.bn];
		switch (bn->kind) {
		case B_XFORM: {
			if (!GROW(b, xf, capxf, (b->nxf + 1) * 12))
				return nomem(b);
			double *m = &b->xf[b->nxf * 12];
			if (it.xf < 0)
				memcpy(m, &s->bparam[bn->p], sizeof(double) * 12);
			else
				m34_mul(m, &b->xf[it.xf * 12], &s->bparam[bn->p]);
			st = push_item(b, bn->a, b->nxf++, it.mat, it.dst);
			break;
		}
		case B_PAINT:
			st = push_item(b, bn->a, it.xf, bn->material, it.dst);
			break;
		case B_CSG: {
			int32_t l, r;
			if ((st = new_enode(b, &l)) || (st = new_enode(b, &r)))
				break;
			enode *e = &b->en[it.dst];
			e->op = bn->op == VC_UNION ? N_UNION :
			        bn->op == VC_INTERSECTION ? N_INTERSECTION : N_DIFFERENCE;
			e->a = l;
			e->b = r;
			s->csg_nodes++;
			if (!(st = push_item(b, bn->b, it.xf, it.mat, r)))
				st = push_item(b, bn->a, it.xf, it.mat, l);
			break;
		}
		default: {
			int32_t pi = -1;
			st = make_prim(b, bn, it.xf < 0 ? NULL : &b->xf[it.xf * 12],
			               it.mat, &pi);
			b->en[it.dst].op = N_LEAF;
			b->en[it.dst].a = pi;
			break;
		}
		}
	}
	return st;
}

/* ---- emission: flattened, balanced, post-order --------------------------- */

static vc_status emit_node(build *b, uint8_t op, int32_t l, int32_t r,
                           sphere_env env, int32_t *out)
{
	vc_scene *s = b->s;
	if (!GROW(b, nodes, capnodes, s->nnodes + 1))
		return nomem(b);
	node *n = &b->nodes[s->nnodes];
	n->op = op;
	n->left = l;
	n->right = r;
	n->env = env;
	*out = s->nnodes++;
	return VC_OK;
}

static sphere_env combine(uint8_t op, sphere_env a, sphere_env b)
{
	if (op == N_UNION)
		return env_union(a, b);
	if (op == N_INTERSECTION)
		return env_intersection(a, b);
	return a;
}

/* A group's bounded operands being balanced: their nodes by position,
 * and for each axis the positions in the order of (envelope centre on
 * that axis, node), each range that balance splits kept in that order
 * by stable partitions.  A median is then a place in a list, and the
 * extent of a range its first and last: a selection and a pass for the
 * extent at every level were a sixth of compiling a million spheres. */
typedef struct balancer {
	build *b;
	uint8_t op;
	const int32_t *id;    /* position -> node */
	int32_t *ord[3];
	int32_t *tmp;         /* scratch for a partition */
	uint8_t *right;       /* per position: on the right of the split */
} balancer;

static double centre(const balancer *B, int32_t pos, int axis)
{
	return B->b->nodes[B->id[pos]].env.c[axis];
}

/* A balanced tree of B's operation over the positions ord[*][lo, lo + n),
 * split at the median of the longest extent of their envelope centres
 * (the first axis of the longest): the lower half in the order of
 * (centre, node) on the left. */
static vc_status balance(balancer *B, int32_t lo, int32_t n, int32_t *out)
{
	if (n == 1) {
		*out = B->id[B->ord[0][lo]];
		return VC_OK;
	}
	int axis = 0;
	double ext[3];
	for (int k = 0; k < 3; k++)
		ext[k] = centre(B, B->ord[k][lo + n - 1], k) -
		         centre(B, B->ord[k][lo], k);
	for (int k = 1; k < 3; k++)
		if (ext[k] > ext[axis])
			axis = k;
	int32_t h = n / 2, l, r;
	const int32_t *oa = B->ord[axis] + lo;
	for (int32_t i = 0; i < n; i++)
		B->right[oa[i]] = i >= h;
	for (int k = 0; k < 3; k++) {
		if (k == axis)
			continue;
		/* stable: the left ones in place, the right ones after */
		int32_t *o = B->ord[k] + lo, nl = 0, nr = 0;
		for (int32_t i = 0; i < n; i++) {
			int32_t p = o[i];
			if (B->right[p])
				B->tmp[nr++] = p;
			else
				o[nl++] = p;
		}
		memcpy(o + nl, B->tmp, sizeof(int32_t) * (size_t)nr);
	}
	vc_status st = balance(B, lo, h, &l);
	if (!st)
		st = balance(B, lo + h, n - h, &r);
	if (!st)
		st = emit_node(B->b, B->op, l, r,
		               combine(B->op, B->b->nodes[l].env,
		                       B->b->nodes[r].env), out);
	return st;
}

/* The balanced tree of operation op over the nodes id[0..n), in *out:
 * each axis sorted once, ties in the order of the nodes. */
static vc_status balance_nodes(build *b, uint8_t op, const int32_t *id,
                               int32_t n, int32_t *out)
{
	vc_scene *s = b->s;
	size_t nz = (size_t)n;
	balancer B = { b, op, id, { NULL, NULL, NULL }, NULL, NULL };
	radix_entry *e = vc__alloc(s, sizeof(radix_entry) * nz);
	vc_status st = VC_OK;
	bool sorted = true;   /* the nodes come in emission order */
	for (int32_t i = 1; i < n; i++)
		sorted = sorted && id[i - 1] < id[i];
	for (int k = 0; k < 3 && e; k++) {
		B.ord[k] = vc__alloc(s, sizeof(int32_t) * nz);
		if (!B.ord[k])
			break;
		for (int32_t i = 0; i < n; i++) {
			/* ties by node: the positions in the nodes' order */
			e[i].h = sorted ? 0 : (uint64_t)id[i];
			e[i].item = i;
		}
		if (!sorted && !radix_sort(s, e, nz))
			break;
		for (int32_t i = 0; i < n; i++)
			e[i].h = radix_key(centre(&B, e[i].item, k));
		if (!radix_sort(s, e, nz)) {
			vc__free(s, B.ord[k], sizeof(int32_t) * nz);
			B.ord[k] = NULL;
			break;
		}
		for (int32_t i = 0; i < n; i++)
			B.ord[k][i] = e[i].item;
	}
	vc__free(s, e, sizeof(radix_entry) * nz);
	B.tmp = vc__alloc(s, sizeof(int32_t) * nz);
	B.right = vc__alloc(s, nz);
	if (B.ord[0] && B.ord[1] && B.ord[2] && B.tmp && B.right)
		st = balance(&B, 0, n, out);
	else
		st = nomem(b);
	for (int k = 0; k < 3; k++)
		vc__free(s, B.ord[k], sizeof(int32_t) * nz);
	vc__free(s, B.tmp, sizeof(int32_t) * nz);
	vc__free(s, B.right, nz);
	return st;
}

/* A growable int32_t list in scene memory. */
typedef struct ilist {
	int32_t *v;
	int32_t n, cap;
} ilist;

static bool ilist_push(vc_scene *s, ilist *l, int32_t x)
{
	if (l->n >= l->cap &&
	    !vc__grow(s, (void **)&l->v, &l->cap, l->n + 1, sizeof(int32_t)))
		return false;
	l->v[l->n++] = x;
	return true;
}

static void ilist_free(vc_scene *s, ilist *l)
{
	vc__free(s, l->v, sizeof(int32_t) * (size_t)l->cap);
}

/* Appends to terms the operands of the maximal same-op group under roots,
 * left to right, found with an explicit stack. */
static vc_status flatten(build *b, uint8_t op, const int32_t *roots,
                         int32_t nroots, ilist *terms)
{
	vc_scene *s = b->s;
	ilist stack = { 0 };
	vc_status st = VC_OK;
	for (int32_t i = nroots - 1; i >= 0 && !st; i--)
		if (!ilist_push(s, &stack, roots[i]))
			st = nomem(b);
	while (!st && stack.n > 0) {
		int32_t e = stack.v[--stack.n];
		if (b->en[e].op == op) {
			if (!ilist_push(s, &stack, b->en[e].b) ||
			    !ilist_push(s, &stack, b->en[e].a))
				st = nomem(b);
		} else if (!ilist_push(s, terms, e)) {
			st = nomem(b);
		}
	}
	ilist_free(s, &stack);
	return st;
}

/* An operation being emitted: a same-op group whose operands are emitted
 * one after the other, or a difference A - (B u C u ...), whose minuend is
 * emitted before the group of its subtrahends. */
typedef struct eframe {
	bool diff;
	uint8_t op;        /* a group's operation */
	int32_t next;      /* group: the next operand; difference: 0, then 1
	                      once the minuend is emitted */
	int32_t left;      /* difference: the minuend's node */
	ilist terms;       /* group: operands; difference: subtrahends */
	ilist bounded, unbounded;  /* group: the emitted operands */
} eframe;

static void eframe_free(vc_scene *s, eframe *f)
{
	ilist_free(s, &f->terms);
	ilist_free(s, &f->bounded);
	ilist_free(s, &f->unbounded);
}

/* Combines a group's emitted operands: bounded ones in a balanced tree,
 * unbounded ones folded on top. */
static vc_status finish_group(build *b, eframe *f, int32_t *out)
{
	vc_status st = VC_OK;
	int32_t acc = -1;
	if (f->bounded.n > 0)
		st = balance_nodes(b, f->op, f->bounded.v, f->bounded.n, &acc);
	for (int32_t i = 0; i < f->unbounded.n && !st; i++) {
		int32_t u = f->unbounded.v[i];
		if (acc < 0)
			acc = u;
		else
			st = emit_node(b, f->op, acc, u,
			               combine(f->op, b->nodes[acc].env, b->nodes[u].env),
			               &acc);
	}
	*out = acc;
	return st;
}

/* Pushes a frame for the group of operation op under roots. */
static vc_status push_group(build *b, eframe **fr, int32_t *nfr, int32_t *cap,
                            uint8_t op, const int32_t *roots, int32_t nroots)
{
	if (!vc__grow(b->s, (void **)fr, cap, *nfr + 1, sizeof(eframe)))
		return nomem(b);
	eframe *f = &(*fr)[(*nfr)++];
	memset(f, 0, sizeof *f);
	f->op = op;
	return flatten(b, op, roots, nroots, &f->terms);
}

/* Emits the group of operation op under roots, returning the final node
 * index.  Nodes come out in post-order: every operand of a group, left to
 * right, before the group's own nodes; a difference's minuend, then its
 * subtrahends, then the difference.  The walk keeps its frames in scene
 * memory, so neither chains nor alternating operations 20,000 deep cost
 * C stack. */
static vc_status emit_group(build *b, uint8_t op, const int32_t *roots,
                            int32_t nroots, int32_t *out)
{
	vc_scene *s = b->s;
	eframe *fr = NULL;
	int32_t nfr = 0, cap = 0, result = -1, pending = -1;
	bool have = false;  /* result is a finished operand of the top frame */
	vc_status st = push_group(b, &fr, &nfr, &cap, op, roots, nroots);
	while (!st) {
		if (pending >= 0) {
			/* start an operand: a leaf, a difference or another group */
			int32_t e = pending;
			const enode *en = &b->en[e];
			pending = -1;
			if (en->op == N_LEAF) {
				st = emit_node(b, N_LEAF, en->a, -1, b->penv[en->a], &result);
				have = true;
			} else if (en->op != N_DIFFERENCE) {
				st = push_group(b, &fr, &nfr, &cap, en->op, &e, 1);
			} else if (!vc__grow(s, (void **)&fr, &cap, nfr + 1, sizeof(eframe))) {
				st = nomem(b);
			} else {
				/* ((A - B) - C) - D = A - (B u C u D), subtrahends in
				 * the order written: innermost first */
				eframe *f = &fr[nfr++];
				memset(f, 0, sizeof *f);
				f->diff = true;
				while (!st && b->en[e].op == N_DIFFERENCE) {
					if (!ilist_push(s, &f->terms, b->en[e].b))
						st = nomem(b);
					e = b->en[e].a;
				}
				for (int32_t i = 0, j = f->terms.n - 1; i < j; i++, j--) {
					int32_t t = f->terms.v[i];
					f->terms.v[i] = f->terms.v[j];
					f->terms.v[j] = t;
				}
				pending = e;
			}
			continue;
		}
		eframe *f = &fr[nfr - 1];
		if (f->diff && have) {
			have = false;
			if (f->next == 0) {
				/* the minuend is done: now the union of the subtrahends */
				f->left = result;
				f->next = 1;
				ilist subs = f->terms;
				st = push_group(b, &fr, &nfr, &cap, N_UNION, subs.v, subs.n);
			} else {
				st = emit_node(b, N_DIFFERENCE, f->left, result,
				               b->nodes[f->left].env, &result);
				eframe_free(s, f);
				nfr--;
				have = true;
			}
			continue;
		}
		if (have) {
			have = false;
			ilist *to = b->nodes[result].env.r == INFINITY ? &f->unbounded
			                                               : &f->bounded;
			if (!ilist_push(s, to, result))
				st = nomem(b);
			continue;
		}
		if (f->next < f->terms.n) {
			pending = f->terms.v[f->next++];
			continue;
		}
		st = finish_group(b, f, &result);
		eframe_free(s, f);
		nfr--;
		if (nfr == 0)
			break;
		have = true;
	}
	while (nfr > 0)
		eframe_free(s, &fr[--nfr]);
	vc__free(s, fr, sizeof(eframe) * (size_t)cap);
	*out = result;
	return st;
}

/* ---- the whole compile --------------------------------------------------- */

/* Expands every object into roots[i]. */
static vc_status expand_objects(build *b, int32_t *roots)
{
	vc_status st = VC_OK;
	for (int32_t i = 0; i < b->s->nobj && !st; i++) {
		if (!(st = new_enode(b, &roots[i])))
			st = expand(b, b->s->obj[i].solid, b->s->obj[i].material,
			            roots[i]);
	}
	return st;
}

/* Forgets an expansion, keeping the memory for the next. */
static void reset_expansion(build *b)
{
	vc_scene *s = b->s;
	b->nen = b->nstk = b->nxf = b->nraw = 0;
	s->nrefs = s->nprims = 0;
	memset(s->declared, 0, sizeof s->declared);
	s->csg_nodes = 0;
}

/* The envelope of the bounded primitives (in the frame); the unit sphere
 * when there are none. */
static sphere_env bounded_part(const build *b)
{
	sphere_env bounds = { { 0, 0, 0 }, -1 };
	for (int32_t i = 0; i < b->s->nprims; i++)
		if (env_bounded(&b->penv[i]))
			bounds = env_union(bounds, b->penv[i]);
	if (bounds.r < 0) {
		v3_set(bounds.c, 0, 0, 0);
		bounds.r = 1;
	}
	if (bounds.r == 0)
		bounds.r = 1e-300;
	return bounds;
}

/* Whether a scene of envelope e (in the world) stands so far from the
 * world origin for its size that it is compiled in a frame of its own,
 * and that frame's origin: e's centre rounded to a multiple of a power of
 * two below e's radius, so that nearby coordinates minus the origin are
 * exact.  Within 16 radii of the origin, the world is the frame: the
 * coordinates lose at most 4 bits there. */
static bool far_frame(sphere_env e, double origin[3])
{
	v3_set(origin, 0, 0, 0);
	double c = fmax(fabs(e.c[0]), fmax(fabs(e.c[1]), fabs(e.c[2])));
	if (!(e.r > 0 && e.r < INFINITY && isfinite(c)) || c <= 16 * e.r)
		return false;
	int k = ilogb(e.r) - 2;
	for (int i = 0; i < 3; i++)
		origin[i] = ldexp(nearbyint(ldexp(e.c[i], -k)), k);
	return true;
}

/* Envelope e of the frame moved to the world, grown by the rounding of its
 * centre's coordinates there. */
static sphere_env to_world(sphere_env e, const double origin[3])
{
	if (!env_bounded(&e) || (origin[0] == 0 && origin[1] == 0 &&
	                         origin[2] == 0))
		return e;
	v3_add(e.c, e.c, origin);
	double c = fmax(fabs(e.c[0]), fmax(fabs(e.c[1]), fabs(e.c[2])));
	e.r += 4 * DBL_EPSILON * c;
	return e;
}

static void default_camera(vc_scene *s)
{
	if (s->cam.set)
		return;
	double dir[3] = { 1, -1.5, 1 }, up[3] = { 0, 0, 1 };
	v3_normalize(dir);
	double fov = 40;
	double aspect = (double)s->width / s->height;
	double half = fov / 2 * (3.14159265358979323846 / 180);
	/* the narrower of the two fields of view must hold the sphere */
	double hfov = atan(tan(half) * aspect);
	double dist = 1.05 * s->bounds.r / sin(fmin(half, hfov));
	double eye[3];
	v3_madd(eye, s->bounds.c, dist, dir);
	v3_copy(s->cam.eye, eye);
	v3_copy(s->cam.target, s->bounds.c);
	v3_copy(s->cam.up, up);
	s->cam.fov = fov;
}

/* Marks the covering primitives, whose union holds the solid: both sides
 * of a union, the smaller side of an intersection (X n Y lies in either),
 * the left side of a difference.  A top-down walk with an explicit stack
 * (the tree may be deep). */
static vc_status mark_covering(vc_scene *s)
{
	int32_t *stack = vc__alloc(s, sizeof(int32_t) * (size_t)s->nnodes);
	uint8_t *cover = vc__alloc(s, (size_t)s->nnodes);
	if (!stack || !cover) {
		vc__free(s, stack, sizeof(int32_t) * (size_t)s->nnodes);
		vc__free(s, cover, (size_t)s->nnodes);
		return vc_scene_fail(s, VC_ERR_NOMEM, NULL, 0, 0, "out of memory");
	}
	int32_t sp = 0;
	stack[sp++] = s->nnodes - 1;
	cover[s->nnodes - 1] = 1;
	while (sp > 0) {
		int32_t i = stack[--sp];
		const node *n = &s->nodes[i];
		if (n->op == N_LEAF) {
			s->prims[n->left].positive = cover[i];
			continue;
		}
		uint8_t l = cover[i], r = cover[i];
		if (n->op == N_DIFFERENCE) {
			r = 0;
		} else if (n->op == N_INTERSECTION) {
			/* keep the side with the smaller envelope (bounded wins) */
			if (s->nodes[n->left].env.r <= s->nodes[n->right].env.r)
				r = 0;
			else
				l = 0;
		}
		cover[n->left] = l;
		cover[n->right] = r;
		stack[sp++] = n->left;
		stack[sp++] = n->right;
	}
	vc__free(s, stack, sizeof(int32_t) * (size_t)s->nnodes);
	vc__free(s, cover, (size_t)s->nnodes);
	return VC_OK;
}

static void compute_depth(vc_scene *s)
{
	int32_t *d = vc__alloc(s, sizeof(int32_t) * (size_t)s->nnodes);
	int32_t best = 0;
	for (int32_t i = 0; i < s->nnodes; i++) {
		const node *n = &s->nodes[i];
		int32_t v = 1;
		if (d && n->op != N_LEAF) {
			int32_t l = d[n->left], r = d[n->right];
			v = 1 + (l > r ? l : r);
		}
		if (d)
			d[i] = v;
		if (v > best)
			best = v;
	}
	/* without scratch memory, fall back to a safe bound */
	s->depth = d ? best : s->nnodes;
	vc__free(s, d, sizeof(int32_t) * (size_t)s->nnodes);
}

vc_status vc__compile(vc_scene *s)
{
	build b;
	memset(&b, 0, sizeof b);
	b.s = s;
	memset(s->declared, 0, sizeof s->declared);
	s->csg_nodes = 0;
	vc_status st = VC_OK;

	/* the scene is the union of its objects; expanded in the world, then,
	 * when it lies far from the world origin for its size, once more in
	 * a frame centred on it */
	int32_t *roots = vc__alloc(s, sizeof(int32_t) * (size_t)s->nobj);
	b.root_xf = -1;
	if (!roots)
		st = nomem(&b);
	if (!st)
		st = expand_objects(&b, roots);
	sphere_env bounds = bounded_part(&b);
	if (!st && far_frame(bounds, b.origin)) {
		reset_expansion(&b);
		if (!GROW(&b, xf, capxf, 12)) {
			st = nomem(&b);
		} else {
			double *m = b.xf;
			m34_identity(m);
			m[3] = -b.origin[0];
			m[7] = -b.origin[1];
			m[11] = -b.origin[2];
			b.nxf = 1;
			b.root_xf = 0;
			st = expand_objects(&b, roots);
			bounds = bounded_part(&b);
		}
	}
	s->refs = b.refs;
	s->prims = b.prims;
	int32_t root = -1;
	if (!st)
		st = emit_group(&b, N_UNION, roots, s->nobj, &root);
	vc__free(s, roots, sizeof(int32_t) * (size_t)s->nobj);
	s->nodes = b.nodes;
	if (!st && root != s->nnodes - 1)
		st = vc_scene_fail(s, VC_ERR_MISUSE, NULL, 0, 0, "internal: root is not last");

	/* The tolerance, relative to the bounded part's size and to its
	 * distance from the frame's origin (both in the frame): the same for
	 * a scene wherever it stands in the world. */
	v3_copy(s->origin, b.origin);
	s->tol = 1e-9 * bounds.r + 256 * DBL_EPSILON * (v3_len(bounds.c) + bounds.r);
	s->bounds = to_world(bounds, b.origin);
	/* Farther out, the default camera would stand at infinity and the
	 * squares of coordinates overflow. */
	if (!st && !(v3_len(s->bounds.c) + s->bounds.r <= VC_SCENE_EXTENT))
		st = vc_scene_fail(s, VC_ERR_RANGE, NULL, 0, 0,
		                   "scene too large: its bounded solids must lie "
		                   "within 1e100 of the origin");

	if (!st)
		st = merge_surfaces(s, &b.rawsurf, b.nraw, b.capraw, b.penv);
	/* the renderer takes envelopes in the world */
	for (int32_t i = 0; i < s->nnodes && !st; i++)
		s->nodes[i].env = to_world(s->nodes[i].env, b.origin);

	vc__free(s, b.en, sizeof(enode) * (size_t)b.capen);
	vc__free(s, b.stk, sizeof(expand_item) * (size_t)b.capstk);
	vc__free(s, b.xf, sizeof(double) * (size_t)b.capxf);
	vc__free(s, b.rawsurf, sizeof(surface) * (size_t)b.capraw);
	vc__free(s, b.penv, sizeof(sphere_env) * (size_t)b.cappenv);
	/* the scene frees its arrays by their counts: shrink them to fit, or
	 * on failure free them here by their capacities */
	if (!st) {
		void *p = vc__realloc(s, s->refs, sizeof(surfref) * (size_t)b.capref,
		                      sizeof(surfref) * (size_t)s->nrefs);
		if (p) { s->refs = p; b.capref = s->nrefs; } else st = nomem(&b);
	}
	if (!st) {
		void *p = vc__realloc(s, s->prims, sizeof(prim) * (size_t)b.capprim,
		                      sizeof(prim) * (size_t)s->nprims);
		if (p) { s->prims = p; b.capprim = s->nprims; } else st = nomem(&b);
	}
	if (!st) {
		void *p = vc__realloc(s, s->nodes, sizeof(node) * (size_t)b.capnodes,
		                      sizeof(node) * (size_t)s->nnodes);
		if (p) { s->nodes = p; b.capnodes = s->nnodes; } else st = nomem(&b);
	}
	if (st) {
		/* the owner index is sized by nrefs and nsurf: free it while
		 * they still hold */
		vc__free(s, s->owners, sizeof(int32_t) * (size_t)s->nrefs);
		vc__free(s, s->owner_first, sizeof(int32_t) * ((size_t)s->nsurf + 1));
		s->owners = NULL; s->owner_first = NULL;
		vc__free(s, s->refs, sizeof(surfref) * (size_t)b.capref);
		vc__free(s, s->prims, sizeof(prim) * (size_t)b.capprim);
		vc__free(s, s->nodes, sizeof(node) * (size_t)b.capnodes);
		s->refs = NULL; s->prims = NULL; s->nodes = NULL;
		s->nrefs = s->nprims = s->nnodes = 0;
	}
	if (!st)
		st = mark_covering(s);
	if (!st) {
		compute_depth(s);
		default_camera(s);
	}
	return st;
}
