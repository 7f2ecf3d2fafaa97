/*
 * cert_pyramid.c - the pyramid of a rectangle's rays from the eye (or of
 * shadow rays from a light), what keeps a primitive off it (a plane, a
 * sphere or cylinder it bounds, its envelope, its box), and the proof that
 * every ray of a rectangle misses the solid (prune_certify_block_miss).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cert.h"
#include "quadric.h"
#include "vec.h"

void cert_pyramid_extent(const double o[3], const double (*v)[3], int nv,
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

void cert_pyramid_sides(const double (*e)[3], const double mean[3],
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

void cert_pyramid_of(const double o[3], const double (*d)[3],
                     const double (*v)[3], int nv, pyramid *py)
{
	double mean[3] = { 0, 0, 0 };
	for (int k = 0; k < 4; k++)
		v3_add(mean, mean, d[k]);
	cert_pyramid_sides(d, mean, py);
	v3_copy(py->axis, mean);
	v3_normalize(py->axis);
	cert_pyramid_extent(o, v, nv, py);
	py->apex = NULL;
}

prim_corners cert_box(const vc_scene *s, const prune_ctx *pc, const prim *pr,
                     const sphere_env *env, double (*scratch)[3])
{
	if (pc->box) {
		int32_t i = (int32_t)(pr - s->prims);
		return pc->has_box[i] ? (prim_corners)pc->box[i] : NULL;
	}
	return prune_prim_box(s, pr, env, scratch) == 8 ? (prim_corners)scratch
	                                          : NULL;
}

bool cert_plane_keeps_off(const vc_scene *s, const prune_ctx *pc,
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

bool cert_box_apart(const double (*p)[3], int np, const double (*e)[3],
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
 * the hull of the eye o and v[0..nv) off by need (cert_hull_outside). */
static bool quadric_keeps_off(const vc_scene *s, const prune_ctx *pc,
                              const prim *pr, const double o[3],
                              const double (*v)[3], int nv, double need)
{
	for (int32_t j = 0; j < pr->count; j++) {
		const surfref *r = &s->refs[pr->first + j];
		int kind = s->surf[r->surf].kind;
		if (r->sign > 0 && (kind == SURF_SPHERE || kind == SURF_CYLINDER) &&
		    cert_hull_outside(s, pc, r->surf, o, v, nv, need))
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

bool cert_pyramid_misses(const vc_scene *s, const prune_ctx *pc,
                         const prim *pr, const sphere_env *env,
                         const double o[3], const double (*v)[3], int nv,
                         const pyramid *py, double need)
{
	if (cert_plane_keeps_off(s, pc, pr, py->apex, v, nv, NULL, 0, need))
		return true;
	if (quadric_keeps_off(s, pc, pr, o, v, nv, need))
		return true;
	if (!(env->r < INFINITY))
		return false;
	double scratch_box[8][3];
	const double (*box)[3] = cert_box(s, pc, pr, env, scratch_box);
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
		if (cert_box_apart((const double (*)[3])p, nv + 1, (const double (*)[3])e, nv,
		                   box, need))
			return true;
	}
	double oc[3], R = env_reach(s, env, o, need, oc);
	double along = v3_dot(oc, py->axis);
	return along - R > py->reach || along + R < py->near ||
	       env_outside_side(py, oc, R);
}

bool cert_out_with(const node *in, int32_t n, int32_t leaf, int32_t *tri,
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
			if (cert_box_apart(cv, 5, (const double (*)[3])e, 8, box, need))
				return true;
		}
		/* the apex: the eye, or the first entry */
		const double *apex = enter ? v[0] : o;
		const double (*pts)[3] = enter ? cv + 1 : cv;
		int np = enter ? 7 : 4;
		if (quadric_keeps_off(s, pc, pr, apex, pts, np, need) ||
		    cert_plane_keeps_off(s, pc, pr, apex, pts, np, NULL, 0, need))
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
	if (cert_plane_keeps_off(s, pc, pr, NULL, NULL, 0, d, 4, need))
		return true;
	if (!(env->r < INFINITY))
		return false;
	double oc[3], R = env_reach(s, env, o, need, oc);
	if (v3_dot(oc, py->axis) < -R || env_outside_side(py, oc, R))
		return true;
	double scratch_box[8][3];
	const double (*box)[3] = cert_box(s, pc, pr, env, scratch_box);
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
	if (box && cert_box_apart((const double (*)[3])v, 5, (const double (*)[3])e, 8,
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
	cert_pyramid_of(o, cd, NULL, 0, &py);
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
	prune_known_values(in, n, mask, val);
	bool carve = pc->carvers & (CARVER_MAY | CARVER_OUT), flagged = false;
	for (int32_t i = 0; i < n; i++) {
		const node *nd = &in[i];
		const prim *pr = &s->prims[nd->left];
		double v[8][3], box[8][3];
		if (nd->op != N_LEAF || !pr->positive || val[i] == TRI_OUT)
			continue;
		if (carve && slab_of(s, pc, pr, o, cd, need, v)) {
			if (!flagged)
				prune_carving(in, n, false, val, flag);
			flagged = true;
			if (cert_carved_hull(s, pc, in, n, flag, -1, (const double (*)[3])v, 8,
			                     CARVER_MAY) == CARVED)
				continue;
		}
		/* or kept off past a cap: beside a disc's rim, seen from inside
		 * its plane or from outside */
		double oc[3], R = env_reach(s, &nd->env, o, need, oc);
		double T = nd->env.r < INFINITY ? reach_along(cd, py.axis, oc, R) : -1;
		if (!cap_keeps_off(s, pc, pr, o, cd,
		                   cert_box(s, pc, pr, &nd->env, box), T, need))
			return false;
	}
	return true;
}
