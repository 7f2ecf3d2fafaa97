/*
 * cert_block.c - the block certificate.
 *
 * The pixel certificate (cert_point.c), proved once for every ray of a rectangle of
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
 *    its envelope lying outside the cone around it.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cert.h"
#include "quadric.h"
#include "vec.h"



/* The hits of surf for the rays of the hull of d[0..4), at its first
 * root or (a sphere or cylinder, root 1) its second: vertices of a convex
 * set around them in v, and *sign as cert_entering_root gives it (-1 at a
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


int cert_clipped_part(const surface *sf, int sign, double need,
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
 * prune_carving() left it: CARVE_IN_OUT); those on plane surf (-1: none) may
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
			           cert_holds_hull(s, pc, pr, face, q, nq);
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
 * flag is prune_carving()'s with val. */
static bool part_kept_off(const vc_scene *s, const prune_ctx *pc,
                          const node *in, int32_t n, const int32_t *flag,
                          const int8_t *val, int32_t surf, const surface *sf,
                          int sign, const double (*p)[3], int np, double need)
{
	double q[CLIP_OUT][3];
	int nq = cert_clipped_part(sf, sign, need, p, np, q);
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
		const double (*box)[3] = cert_box(s, pc, pi, &li->env, bx);
		if (!(box && cert_box_apart(cq, nq, NULL, 0, box, need)) &&
		    !cert_plane_keeps_off(s, pc, pi, q[0], cq + 1, nq - 1, NULL, 0, need))
			return false;
	}
	return true;
}

/* Whether the hull of p[0..np) (the eye first, then the rays' points
 * before their hits on surf) is out of the solid in[0..n): a carving part
 * of planes (a primitive, or an intersection of them; prune_carving, the leaves
 * as val says) such that every positive leaf val leaves unknown is kept
 * off the hull's part outside each of the part's planes but surf (on
 * whose inside the eye lies, the hits on it), or the outside of a single
 * plane holding the eye, out of which the tree is out, such that they are
 * kept off the hull's part inside it (past a rib's cut-off part).  Then
 * whatever of those leaves the hull holds lies inside the part.  flag is
 * prune_carving()'s with val. */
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
 * with that leaf in (cert_out_with); the part outside one of its planes may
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
		if (in[i].op != N_LEAF || !cert_bounds_surface(s, &s->prims[in[i].left], surf))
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
		if (!prune_convex_ref(s, r))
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
			prune_carving(in, n, false, NULL, flag);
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
	int side = cert_tree_side(s, pc, in, n, mask, surf, cv, nv, qc, rho, need);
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
		if (!cert_out_with(in, n, leaf, mask, NULL)) {
			/* again with the leaves kept off the rays up to their hits out
			 * (a wall behind, a part beside) */
			int8_t val[CARVE_MAX];
			if (n > CARVE_MAX)
				return false;
			pyramid pf;
			cert_pyramid_of(o, cd, cv, nv, &pf);
			pf.far = fp_hits;
			for (int32_t i = 0; i < n; i++) {
				const node *nd = &in[i];
				mask[i] = nd->op == N_LEAF && s->prims[nd->left].positive &&
				          cert_pyramid_misses(s, pc, &s->prims[nd->left], &nd->env,
				                              o, cv, nv, &pf, need);
			}
			prune_known_values(in, n, mask, val);
			if (!cert_out_with(in, n, leaf, mask, val))
				return false;
		}
		pn = n0;
	}
	pyramid py;
	cert_pyramid_of(o, cd, pv, pn, &py);
	py.far = fp;
	/* missed: the pyramid inside a carving part; else a leaf the pyramid
	 * keeps off, or entered at the hit */
	int32_t flag[CARVE_MAX];
	int carve = CARVED_NONE;
	if (pc->carvers & (CARVER_EYE | CARVER_OUT) && n <= CARVE_MAX) {
		prune_carving(in, n, false, NULL, flag);
		carve = cert_carved_hull(s, pc, in, n, flag, root ? -1 : surf, pv, pn,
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
			mask[i] = entered || cert_pyramid_misses(s, pc, pr, &nd->env, o, pv, pn,
			                                         &py, need);
		}
	}
	if (!mask[n - 1]) {
		/* else the pyramid inside a carving part, the leaves kept off it
		 * out; or what it holds of the others inside one */
		int8_t val[CARVE_MAX];
		if (!pc->carvers || n > CARVE_MAX)
			return false;
		prune_known_values(in, n, mask, val);
		prune_carving(in, n, false, val, flag);
		if (carve != CARVED_NOT ||
		    cert_carved_hull(s, pc, in, n, flag, root ? -1 : surf, pv, pn,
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
