/*
 * cert_point.c - the certificates of one ray, by one root and the tree's
 * half-spaces at it: that a pixel's ray first hits a surface its
 * neighbours saw (prune_certify), and that a shadow ray is blocked
 * (prune_certify_dark).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cert.h"
#include "quadric.h"
#include "vec.h"

bool cert_entering_root(const vc_scene *s, csg_scratch *w, int32_t surf,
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

bool cert_hull_outside(const vc_scene *s, const prune_ctx *pc, int32_t surf,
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
			    cert_hull_outside(s, pc, r->surf, v[0], v + 1, nv - 1, need)) {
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

bool cert_bounds_surface(const vc_scene *s, const prim *pr, int32_t surf)
{
	for (int32_t j = 0; j < pr->count; j++)
		if (s->refs[pr->first + j].surf == surf)
			return true;
	return false;
}

int cert_tree_side(const vc_scene *s, const prune_ctx *pc, const node *in,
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
			    !cert_bounds_surface(s, pr, surf)) {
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

bool cert_segment_misses(const vc_scene *s, const prune_ctx *pc,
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




bool cert_holds_hull(const vc_scene *s, const prune_ctx *pc, const prim *pr,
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


int cert_carved_hull(const vc_scene *s, const prune_ctx *pc,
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
			           cert_holds_hull(s, pc, pr, surf, v, nv);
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
	if (n == 0 || !cert_entering_root(s, w, surf, 0, o, d, q, &t, &sign))
		return false;
	double need = CERT_TOL * s->tol;
	int side = cert_tree_side(s, pc, in, n, mask, surf, (const double (*)[3])q, 1, q,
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
		          cert_segment_misses(s, pc, pr, &nd->env, o, true, d, t, need);
		if (mask[i] || !clear)
			continue;
		/* else the way in a carving part: first with every other leaf
		 * unknown; failing that, the other leaves go on to be asked */
		clear = false;
		if (!carve)
			return false;
		prune_carving(in, n, false, NULL, flag);
		int c = cert_carved_hull(s, pc, in, n, flag, surf, cq, 1, CARVER_EYE);
		if (c == CARVED)
			goto proved;
		if (c == CARVED_NONE)
			return false;
	}
	if (!clear) {
		/* ... then with those kept off it out */
		int8_t val[CARVE_MAX];
		prune_known_values(in, n, mask, val);
		prune_carving(in, n, false, val, flag);
		if (cert_carved_hull(s, pc, in, n, flag, surf, cq, 1, CARVER_EYE) != CARVED)
			return false;
	}
proved:
	hit->t = t;
	hit->surf = surf;
	hit->side = (uint8_t)side;
	return true;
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

/* cert_tree_side's mask of node i at the point q alone, and in *rad how far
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
		if (room > 0 && !cert_bounds_surface(s, pr, surf)) {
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
