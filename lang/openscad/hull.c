/*
 * hull.c - hull(), minkowski() and offset(): each is built at once from
 * the leaves of its subtree (primitives under unions, moves and colours),
 * gathered without recursion as points, balls (true spheres and circles)
 * and upright cylinders, and made into the exact solid when there is one
 * (polytope.c): a convex polyhedron or polygon of planes, a capsule, a
 * hull or sum grown by a ball or a disc (rounded boxes), a convex shape
 * offset (any other shape is offset from its outline, offset.c).  What
 * has no exact solid here is refused.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

/* The leaves of a subtree, in its node's frame (2D: the extrusion's). */
typedef struct leaves {
	double *pt; size_t npt, ptsize;        /* dim doubles each */
	double *ball; size_t nball, ballsize;  /* centre (dim) and radius */
	double *cyl; size_t ncyl, cylsize;     /* x, y, z0, z1, r */
	int nleaf;
	int convex;                            /* every leaf is convex */
	const char *bad;                       /* what cannot be taken */
} leaves;

typedef struct lframe {
	int32_t ni;
	double m[12];
} lframe;

static void leaves_free(leaves *L)
{
	free(L->pt);
	free(L->ball);
	free(L->cyl);
}

static void apply(const double m[12], const double p[3], double out[3])
{
	for (int i = 0; i < 3; i++)
		out[i] = m[4 * i] * p[0] + m[4 * i + 1] * p[1] + m[4 * i + 2] * p[2]
		       + m[4 * i + 3];
}

/* The point p of the leaf's frame, carried by m, appended (dim doubles). */
static int put(leaves *L, const double m[12], const double p[3], int dim)
{
	double q[3];
	if (!lex_grow((void **)&L->pt, &L->ptsize, (L->npt + 1) * (size_t)dim,
	              sizeof *L->pt))
		return 0;
	apply(m, p, q);
	memcpy(L->pt + L->npt * (size_t)dim, q, (size_t)dim * sizeof *q);
	L->npt++;
	return 1;
}

/* The scale s of m's linear part (its first dim columns) when it is a
 * similarity (a rotation, mirror and uniform scale), else 0. */
static double similarity(const double m[12], int dim)
{
	double g[3][3] = { { 0 } };
	for (int i = 0; i < dim; i++)
		for (int j = 0; j < dim; j++) {
			g[i][j] = 0;
			for (int k = 0; k < dim; k++)
				g[i][j] += m[4 * k + i] * m[4 * k + j];
		}
	const double s2 = g[0][0];
	for (int i = 0; i < dim; i++)
		for (int j = 0; j < dim; j++)
			if (fabs(g[i][j] - (i == j ? s2 : 0)) > 1e-9 * s2)
				return 0;
	return sqrt(s2);
}

static int put_ball(leaves *L, const double m[12], double r, int dim)
{
	const double s = similarity(m, dim), o[3] = { 0, 0, 0 };
	if (!(s > 0)) {
		L->bad = "of a round solid scaled unevenly";
		return 1;
	}
	if (!lex_grow((void **)&L->ball, &L->ballsize, (L->nball + 1) * 4,
	              sizeof *L->ball))
		return 0;
	double *b = L->ball + 4 * L->nball++;
	apply(m, o, b);
	b[dim] = r * s;
	return 1;
}

/* An upright cylinder: m only turns about z and moves. */
static int put_cyl(leaves *L, const double m[12], double z0, double z1,
                   double r)
{
	if (!(fabs(m[2]) + fabs(m[6]) + fabs(m[8]) + fabs(m[9]) == 0
	      && m[10] == 1 && fabs(similarity(m, 2) - 1) < 1e-12)) {
		L->bad = "of a cylinder that is not upright";
		return 1;
	}
	if (!lex_grow((void **)&L->cyl, &L->cylsize, (L->ncyl + 1) * 5,
	              sizeof *L->cyl))
		return 0;
	double *c = L->cyl + 5 * L->ncyl++;
	c[0] = m[3], c[1] = m[7], c[2] = z0 + m[11], c[3] = z1 + m[11], c[4] = r;
	return 1;
}

/* A primitive leaf nd under m: its points, ball or cylinder.  0 when
 * memory is short; *st for an argument's error. */
static int leaf(osc_parser *P, const osc_node *nd, const double m[12],
                int dim, leaves *L, vc_status *st)
{
	const int kind = osc_construct(nd);
	double lo[3], hi[3], r, z0, z1, r1, r2;
	int n;
	L->nleaf++;
	if ((dim == 2) != (kind == K_CIRCLE || kind == K_SQUARE || kind == K_POLYGON)) {
		L->bad = dim == 2 ? "of a 3D object" : "of a 2D object";
		return 1;
	}
	switch (kind) {
	case K_CUBE:
		if ((*st = osc_cube_args(P, nd, lo, hi)) != VC_OK)
			return 1;
		for (int k = 0; k < 8; k++) {
			const double c[3] = { k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1],
			                      k & 4 ? hi[2] : lo[2] };
			if (!put(L, m, c, 3))
				return 0;
		}
		return 1;
	case K_SPHERE:
	case K_CIRCLE:
		if ((*st = osc_get_radius(P, nd, &r)) != VC_OK)
			return 1;
		if (!osc_polygonal(P, nd, r, &n) && !(dim == 2 && P->ext.kind == K_ROTATE_EXTRUDE))
			return put_ball(L, m, r, dim);
		{
			const size_t count = kind == K_SPHERE ? (size_t)((n + 1) / 2) * (size_t)n
			                                      : (size_t)n;
			double *v = malloc(3 * count * sizeof *v);
			if (!v)
				return 0;
			if (kind == K_SPHERE)
				osc_sphere_points(r, n, v);
			else
				for (int j = 0; j < n; j++) {
					v[3 * j] = r * osc_cos_deg(360.0 * j / n);
					v[3 * j + 1] = r * osc_sin_deg(360.0 * j / n);
					v[3 * j + 2] = 0;
				}
			int ok = 1;
			for (size_t j = 0; j < count && ok; j++)
				ok = put(L, m, v + 3 * j, dim);
			free(v);
			return ok;
		}
	case K_CYLINDER:
		if ((*st = osc_cylinder_args(P, nd, &z0, &z1, &r1, &r2)) != VC_OK)
			return 1;
		if (!osc_polygonal(P, nd, fmax(r1, r2), &n)) {
			if (r1 == r2)
				return put_cyl(L, m, z0, z1, r1);
			L->bad = "of a cone";
			return 1;
		}
		for (int j = 0; j < 2 * n; j++) {
			const double rr = j < n ? r1 : r2;
			const double c[3] = { rr * osc_cos_deg(360.0 * j / n),
			                      rr * osc_sin_deg(360.0 * j / n), j < n ? z0 : z1 };
			if (!put(L, m, c, 3))
				return 0;
		}
		return 1;
	case K_SQUARE:
		if ((*st = osc_square_args(P, nd, lo, hi)) != VC_OK)
			return 1;
		for (int k = 0; k < 4; k++) {
			const double c[3] = { k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], 0 };
			if (!put(L, m, c, 2))
				return 0;
		}
		return 1;
	default: {  /* polygon: its points; convex when its hull holds them all */
		int32_t v[OSC_MAXPARAM];
		if ((*st = osc_bind(P, nd, &(const osc_params){ { "points", "paths",
		                    "convexity" }, 3 }, v)) != VC_OK)
			return 1;
		const osc_value *pv = v[0] >= 0 ? &P->val[v[0]] : NULL;
		if (!pv || pv->kind != V_VECTOR) {
			*st = osc_error(P, VC_ERR_SYNTAX, nd->line, nd->col,
			                "polygon: 'points' must be a vector of [x, y]");
			return 1;
		}
		const size_t base = L->npt;
		int32_t e = pv->first;
		for (int32_t i = 0; i < pv->n; i++, e = P->val[e].next) {
			double c[3] = { 0, 0, 0 };
			if (!osc_get_numbers(P, e, 2, c)) {
				*st = osc_bad_value(P, VC_ERR_SYNTAX, e, nd,
				                    "each point must be [x, y]");
				return 1;
			}
			if (!put(L, m, c, 2))
				return 0;
		}
		double *q = L->pt + 2 * base;
		const int32_t cnt = osc_dedupe_points(q, (int32_t)(L->npt - base), 2);
		int32_t *h = malloc(((size_t)cnt + 1) * sizeof *h);
		if (!h)
			return 0;
		const int32_t hn = osc_hull2d(q, cnt, h);
		/* and in the hull's order, one way or the other (points in
		 * convex position taken out of order cross themselves) */
		int along = hn == cnt && hn > 0, back = along;
		for (int32_t k = 0, at = 0; (along || back) && k < hn; k++) {
			if (k == 0)
				while (h[at] != 0)
					at++;
			along &= h[(at + k) % hn] == k;
			back &= h[(at - k + hn) % hn] == k;
		}
		free(h);
		if (hn < 0)
			return 0;
		L->convex &= (along || back) && v[1] < 0;
		L->npt = base + (size_t)cnt;
		return 1;
	}
	}
}

/* The leaves of the children of node ni, each carried by the matrices
 * above it to m0's frame.  The subtree waits on a heap stack.  0 when
 * memory is short; *st for an argument's error; L->bad for what the
 * caller cannot take. */
static int gather(osc_parser *P, int32_t first, const double m0[12], int dim,
                  leaves *L, vc_status *st)
{
	lframe *stack = NULL;
	size_t n = 0, size = 0;
	int ok = 1;
	*st = VC_OK;
	L->convex = 1;
	for (int32_t ci = first; ci >= 0 && ok; ci = P->node[ci].next) {
		if (P->node[ci].mods & (MOD_DISABLE | MOD_BACKGROUND))
			continue;
		if (!(ok = lex_grow((void **)&stack, &size, n + 1, sizeof *stack)))
			break;
		stack[n].ni = ci;
		memcpy(stack[n].m, m0, sizeof stack[n].m);
		n++;
	}
	while (ok && n > 0 && *st == VC_OK && !L->bad) {
		const lframe f = stack[--n];
		const osc_node *nd = &P->node[f.ni];
		double m[12];
		memcpy(m, f.m, sizeof m);
		switch (osc_construct(nd)) {
		case K_MULTMATRIX: {
			double mm[12];
			if ((*st = osc_get_matrix(P, nd, mm)) != VC_OK)
				break;
			osc_mat_mul(m, f.m, mm);
		}
			/* fall through */
		case K_UNION: case K_COLOR: case K_RENDER: case K_HULL:
			for (int32_t ci = nd->child; ci >= 0 && ok; ci = P->node[ci].next) {
				if (P->node[ci].mods & (MOD_DISABLE | MOD_BACKGROUND))
					continue;
				if (!(ok = lex_grow((void **)&stack, &size, n + 1, sizeof *stack)))
					break;
				stack[n].ni = ci;
				memcpy(stack[n].m, m, sizeof m);
				n++;
			}
			break;
		case K_CUBE: case K_SPHERE: case K_CYLINDER:
		case K_CIRCLE: case K_SQUARE: case K_POLYGON:
			ok = leaf(P, nd, m, dim, L, st);
			break;
		case K_POLYHEDRON: case K_IMPORT: {
			double *p;
			size_t np;
			int cvx, refused;
			if (dim == 2) {
				L->bad = "of a 3D object";
				break;
			}
			if ((*st = osc_mesh_points(P, f.ni, &p, &np, &cvx, &refused)) != VC_OK
			    || refused) {
				L->bad = refused ? "of an outline vecino does not read" : NULL;
				break;
			}
			L->nleaf++;
			L->convex &= cvx;
			for (size_t i = 0; i < np && ok; i++)
				ok = put(L, m, p + 3 * i, 3);
			free(p);
			break;
		}
		default:
			L->bad = "of a construct other than primitives, unions and moves";
			break;
		}
	}
	free(stack);
	return ok;
}

/* Whether the balls all have the radius of the first. */
static int equal_radii(const leaves *L, int dim)
{
	for (size_t i = 1; i < L->nball; i++)
		if (fabs(L->ball[4 * i + dim] - L->ball[dim]) > 1e-12 * L->ball[dim])
			return 0;
	return 1;
}

/* The balls' centres as points (replacing the points). */
static int centres(leaves *L, int dim)
{
	L->npt = 0;
	for (size_t i = 0; i < L->nball; i++) {
		if (!lex_grow((void **)&L->pt, &L->ptsize, (L->npt + 1) * (size_t)dim,
		              sizeof *L->pt))
			return 0;
		memcpy(L->pt + L->npt * (size_t)dim, L->ball + 4 * i,
		       (size_t)dim * sizeof *L->pt);
		L->npt++;
	}
	return 1;
}

/* hull(): points make their convex hull; balls of one radius the hull of
 * their centres grown by it, two balls their capsule; upright cylinders
 * of one radius and height the prism of their centres' rounded hull. */
static vc_status make_hull(osc_parser *P, int32_t ni, leaves *L, int dim,
                           vc_solid *out)
{
	const osc_node *nd = &P->node[ni];
	const int mixed = (L->npt > 0) + (L->nball > 0) + (L->ncyl > 0) > 1;
	*out = NOTHING;
	if (mixed)
		return osc_refuse(P, ni, "of round and flat solids together");
	if (L->ncyl > 0) {
		for (size_t i = 1; i < L->ncyl; i++)
			if (L->cyl[5 * i + 2] != L->cyl[2] || L->cyl[5 * i + 3] != L->cyl[3]
			    || L->cyl[5 * i + 4] != L->cyl[4])
				return osc_refuse(P, ni, "of cylinders of different sizes");
		/* the rounded polygon of the centres, swept over the height */
		L->npt = 0;
		for (size_t i = 0; i < L->ncyl; i++) {
			const double c[3] = { L->cyl[5 * i], L->cyl[5 * i + 1], 0 };
			static const double id[12] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
			if (!put(L, id, c, 2))
				return osc_no_memory(P);
		}
		const osc_extrude saved = P->ext;
		const osc_extrude e = { ni, K_LINEAR_EXTRUDE, L->cyl[2], L->cyl[3], 1, 1,
		                        1, 360, 0, 1, 0, 0, 0 };
		P->ext = e;
		vc_status st = osc_rounded_shape(P, nd, L->pt, (int32_t)L->npt,
		                                 L->cyl[4], out);
		P->ext = saved;
		return st;
	}
	if (L->nball > 0) {
		const double *b = L->ball;
		if (L->nball == 2 && !equal_radii(L, dim))
			return dim == 3 ? osc_capsule(P, nd, b, b[3], b + 4, b[7], out)
			                : osc_capsule_shape(P, nd, b, b[2], b + 4, b[6], out);
		if (!equal_radii(L, dim))
			return osc_refuse(P, ni, "of spheres or circles of different radii");
		const double r = b[dim];
		if (!centres(L, dim))
			return osc_no_memory(P);
		return dim == 3 ? osc_rounded_solid(P, nd, L->pt, (int32_t)L->npt, r, out)
		                : osc_rounded_shape(P, nd, L->pt, (int32_t)L->npt, r, out);
	}
	return dim == 3 ? osc_convex_solid(P, nd, L->pt, (int32_t)L->npt, out)
	                : osc_convex_shape(P, nd, L->pt, (int32_t)L->npt, out);
}

/* minkowski() of two children: points and a ball, the hull grown by it;
 * points and points, the hull of every sum; two balls, one ball. */
static vc_status make_minkowski(osc_parser *P, int32_t ni, leaves *A,
                                leaves *B, int dim, vc_solid *out)
{
	const osc_node *nd = &P->node[ni];
	*out = NOTHING;
	if (A->ncyl && !B->ncyl) {
		leaves *t = A;
		A = B, B = t;
	}
	if (dim == 3 && B->ncyl == 1 && B->nleaf == 1 && !B->npt && !B->nball
	    && !A->ncyl && !A->nball && A->npt && A->convex && A->nleaf == 1) {
		/* an upright cylinder: A swept along its axis (its two ends'
		 * centres added to every point), grown by its disc */
		const double *c = B->cyl;
		double *q = malloc(2 * A->npt * 3 * sizeof *q);
		if (!q)
			return osc_no_memory(P);
		for (size_t i = 0; i < A->npt; i++)
			for (int e = 0; e < 2; e++) {
				double *o = q + 3 * (2 * i + (size_t)e);
				o[0] = A->pt[3 * i] + c[0], o[1] = A->pt[3 * i + 1] + c[1];
				o[2] = A->pt[3 * i + 2] + c[2 + e];
			}
		vc_status st = osc_disc_grown_solid(P, nd, q, (int32_t)(2 * A->npt),
		                                    c[4], out);
		free(q);
		return st;
	}
	if (A->ncyl || B->ncyl || (A->npt && A->nball) || (B->npt && B->nball)
	    || A->nball > 1 || B->nball > 1 || !A->convex || !B->convex
	    || A->nleaf > 1 || B->nleaf > 1)
		return osc_refuse(P, ni, "other than of a convex solid and a sphere, "
		                  "convex solid or upright cylinder");
	if (A->nball && !B->nball) {
		leaves *t = A;
		A = B, B = t;
	}
	if (B->nball && A->nball) {
		const double r = A->ball[dim] + B->ball[dim];
		double c[4];
		for (int i = 0; i < dim; i++)
			c[i] = A->ball[i] + B->ball[i];
		return dim == 3 ? osc_capsule(P, nd, c, r, c, r, out)
		                : osc_capsule_shape(P, nd, c, r, c, r, out);
	}
	if (B->nball) {
		/* the hull of A moved by the ball's centre, grown */
		for (size_t i = 0; i < A->npt; i++)
			for (int k = 0; k < dim; k++)
				A->pt[i * (size_t)dim + (size_t)k] += B->ball[k];
		return dim == 3 ? osc_rounded_solid(P, nd, A->pt, (int32_t)A->npt,
		                                    B->ball[3], out)
		                : osc_rounded_shape(P, nd, A->pt, (int32_t)A->npt,
		                                    B->ball[2], out);
	}
	const int32_t na = osc_dedupe_points(A->pt, (int32_t)A->npt, dim);
	const int32_t nb = osc_dedupe_points(B->pt, (int32_t)B->npt, dim);
	double *sum = malloc((size_t)na * (size_t)nb * (size_t)dim * sizeof *sum + 1);
	if (!sum)
		return osc_no_memory(P);
	for (int32_t i = 0; i < na; i++)
		for (int32_t j = 0; j < nb; j++)
			for (int k = 0; k < dim; k++)
				sum[((size_t)i * (size_t)nb + (size_t)j) * (size_t)dim + (size_t)k]
				    = A->pt[(size_t)i * (size_t)dim + (size_t)k]
				    + B->pt[(size_t)j * (size_t)dim + (size_t)k];
	vc_status st = dim == 3 ? osc_convex_solid(P, nd, sum, na * nb, out)
	                        : osc_convex_shape(P, nd, sum, na * nb, out);
	free(sum);
	return st;
}

/* The convex polygon q (n points, counter-clockwise) cut by the
 * half-plane a x + b y <= c, into out (room for n + 1); its count. */
static int clip(const double *q, int n, double a, double b, double c,
                double *out)
{
	int m = 0;
	for (int i = 0; i < n; i++) {
		const double *p0 = q + 2 * i, *p1 = q + 2 * ((i + 1) % n);
		const double e0 = a * p0[0] + b * p0[1] - c, e1 = a * p1[0] + b * p1[1] - c;
		if (e0 <= 0)
			out[2 * m] = p0[0], out[2 * m + 1] = p0[1], m++;
		if ((e0 < 0 && e1 > 0) || (e0 > 0 && e1 < 0)) {
			const double t = e0 / (e0 - e1);
			out[2 * m] = p0[0] + t * (p1[0] - p0[0]);
			out[2 * m + 1] = p0[1] + t * (p1[1] - p0[1]);
			m++;
		}
	}
	return m;
}

/* offset(r = d > 0) of the convex polygon of the leaves L where the
 * facets rule makes OpenSCAD's arcs polygons (n fragments for radius d):
 * the corners as OpenSCAD's offset (Clipper's round joins) makes them,
 * into one convex polygon.  Its arc tolerance d (1 - cos(180 / n)), at
 * most d / 4, gives a turn of s = pi / acos(1 - tolerance / d) steps; a
 * corner turning by a has max(round(s a / 2 pi), 1) of them, its points
 * d from the corner along the normal of the side before it turned by 0,
 * 2 pi / s, ..., and then along the normal of the side after it. */
static vc_status clipper_rounded(osc_parser *P, const osc_node *nd,
                                 const leaves *L, double d, int n,
                                 vc_solid *out, double lo[3], double hi[3])
{
	const double pi = 3.14159265358979323846;
	const double steps = osc_round_steps(n, d);
	const double rot = 2 * pi / steps, per_rad = steps / (pi * 2);
	int32_t np = osc_dedupe_points(L->pt, (int32_t)L->npt, 2);
	int32_t *h = malloc(((size_t)np + 1) * sizeof *h);
	const int32_t hn = h ? osc_hull2d(L->pt, np, h) : -1;
	/* each corner turns by less than pi: fewer than steps / 2 + 2 points */
	const size_t per = (size_t)(steps / 2) + 2;
	double *q = hn >= 3 ? malloc(2 * per * (size_t)hn * sizeof *q) : NULL;
	vc_status st = VC_OK;
	*out = NOTHING;
	if (hn < 0 || (hn >= 3 && !q)) {
		free(h);
		return osc_no_memory(P);
	}
	int m = 0;
	for (int32_t i = 0; i < hn && hn >= 3; i++) {
		const double *a = L->pt + 2 * h[(i + hn - 1) % hn], *c = L->pt + 2 * h[i];
		const double *b = L->pt + 2 * h[(i + 1) % hn];
		double kx = c[1] - a[1], ky = a[0] - c[0], jx = b[1] - c[1], jy = c[0] - b[0];
		const double lk = sqrt(kx * kx + ky * ky), lj = sqrt(jx * jx + jy * jy);
		kx /= lk, ky /= lk, jx /= lj, jy /= lj;
		const double turn = atan2(kx * jy - ky * jx, kx * jx + ky * jy);
		const int k = (int)fmax(round(per_rad * fabs(turn)), 1);
		for (int t = 0; t < k && (size_t)t + 1 < per; t++) {
			const double cr = cos(rot * t), sr = sin(rot * t);
			q[2 * m] = c[0] + d * (kx * cr - ky * sr);
			q[2 * m + 1] = c[1] + d * (kx * sr + ky * cr);
			m++;
		}
		q[2 * m] = c[0] + d * jx, q[2 * m + 1] = c[1] + d * jy;
		m++;
	}
	for (int i = 0; i < 2 && m >= 3; i++) {
		lo[i] = HUGE_VAL, hi[i] = -HUGE_VAL;
		for (int k = 0; k < m; k++)
			lo[i] = fmin(lo[i], q[2 * k + i]), hi[i] = fmax(hi[i], q[2 * k + i]);
	}
	if (m >= 3)
		st = osc_convex_shape(P, nd, q, m, out);
	free(h), free(q);
	return st;
}

/* offset(r | delta, chamfer) of one convex shape: a disc grows or
 * shrinks; a polygon grown by r is rounded, by delta mitred (chamfer: its
 * corners cut delta beyond them), and shrunk by either has its sides
 * moved in.  lo, hi: the box of the leaves grown by r or delta, made the
 * shape's own where it is not (shrunk, mitred corners reach further). */
static vc_status make_offset(osc_parser *P, int32_t ni, leaves *L,
                             vc_solid *out, double lo[3], double hi[3])
{
	const osc_node *nd = &P->node[ni];
	double d;
	int join, nf;
	vc_status st;
	*out = NOTHING;
	if ((st = osc_offset_args(P, nd, &d, &join, &nf)) != VC_OK)
		return st;
	const int round = join == OSC_J_ROUND, chamfer = join == OSC_J_SQUARE;
	if (L->nball) {
		for (int i = 0; i < 2; i++)
			lo[i] = L->ball[i] - (L->ball[2] + d), hi[i] = L->ball[i] + (L->ball[2] + d);
		return L->ball[2] + d > 0
		       ? osc_capsule_shape(P, nd, L->ball, L->ball[2] + d, L->ball,
		                           L->ball[2] + d, out)
		       : VC_OK;
	}
	int n;
	if (round && d > 0 && osc_polygonal(P, nd, d, &n))
		return clipper_rounded(P, nd, L, d, n, out, lo, hi);
	if (round && d > 0)
		return osc_rounded_shape(P, nd, L->pt, (int32_t)L->npt, d, out);
	/* the hull, then its sides moved by d: a box cut by each */
	int32_t np = osc_dedupe_points(L->pt, (int32_t)L->npt, 2);
	int32_t *h = malloc(((size_t)np + 1) * sizeof *h);
	double *q = malloc(2 * (3 * (size_t)np + 8) * sizeof *q);
	double *w = malloc(2 * (3 * (size_t)np + 8) * sizeof *w);
	const int32_t hn = h && q && w ? osc_hull2d(L->pt, np, h) : -1;
	if (hn < 0) {
		free(h), free(q), free(w);
		return osc_no_memory(P);
	}
	double big = 1;
	for (int32_t i = 0; i < np; i++)
		big = fmax(big, fmax(fabs(L->pt[2 * i]), fabs(L->pt[2 * i + 1])));
	/* and past the longest mitre: d sqrt(2 / (1 + cos)) from its corner,
	 * for the angle between the sides' normals */
	double reach = fabs(d);
	for (int32_t i = 0; i < hn && d > 0; i++) {
		const double *a = L->pt + 2 * h[(i + hn - 1) % hn], *c = L->pt + 2 * h[i];
		const double *b = L->pt + 2 * h[(i + 1) % hn];
		const double ux = c[1] - a[1], uy = a[0] - c[0], wx = b[1] - c[1], wy = c[0] - b[0];
		const double r = 1 + (ux * wx + uy * wy) / (hypot(ux, uy) * hypot(wx, wy));
		reach = fmax(reach, d * sqrt(2 / fmax(r, 2e-12)));
	}
	big = 4 * (big + reach);
	double box[8] = { -big, -big, big, -big, big, big, -big, big };
	memcpy(q, box, sizeof box);
	int m = 4;
	for (int32_t i = 0; i < hn && m > 0; i++) {
		const double *a = L->pt + 2 * h[i], *b = L->pt + 2 * h[(i + 1) % hn];
		double nx = b[1] - a[1], ny = a[0] - b[0];
		const double len = sqrt(nx * nx + ny * ny);
		nx /= len, ny /= len;
		m = clip(q, m, nx, ny, nx * a[0] + ny * a[1] + d, w);
		memcpy(q, w, 2 * (size_t)m * sizeof *q);
	}
	for (int32_t i = 0; chamfer && d > 0 && i < hn && m > 0; i++) {
		/* the corner at h[i] cut square to its bisector, d beyond it */
		const double *p0 = L->pt + 2 * h[(i + hn - 1) % hn], *c = L->pt + 2 * h[i];
		const double *p1 = L->pt + 2 * h[(i + 1) % hn];
		double n0x = c[1] - p0[1], n0y = p0[0] - c[0], n1x = p1[1] - c[1], n1y = c[0] - p1[0];
		const double l0 = sqrt(n0x * n0x + n0y * n0y), l1 = sqrt(n1x * n1x + n1y * n1y);
		double bx = n0x / l0 + n1x / l1, by = n0y / l0 + n1y / l1;
		const double lb = sqrt(bx * bx + by * by);
		bx /= lb, by /= lb;
		m = clip(q, m, bx, by, bx * c[0] + by * c[1] + d, w);
		memcpy(q, w, 2 * (size_t)m * sizeof *q);
	}
	if (m >= 3)
		st = osc_convex_shape(P, nd, q, m, out);
	for (int i = 0; i < 2 && m >= 3; i++) {
		lo[i] = HUGE_VAL, hi[i] = -HUGE_VAL;
		for (int k = 0; k < m; k++)
			lo[i] = fmin(lo[i], q[2 * k + i]), hi[i] = fmax(hi[i], q[2 * k + i]);
	}
	free(h), free(q), free(w);
	return st;
}

static void leaves_box(const leaves *L, int dim, double lo[3], double hi[3])
{
	for (int i = 0; i < 3; i++)
		lo[i] = HUGE_VAL, hi[i] = -HUGE_VAL;
	for (size_t i = 0; i < L->npt; i++)
		for (int k = 0; k < dim; k++) {
			lo[k] = fmin(lo[k], L->pt[i * (size_t)dim + (size_t)k]);
			hi[k] = fmax(hi[k], L->pt[i * (size_t)dim + (size_t)k]);
		}
	for (size_t i = 0; i < L->nball; i++)
		for (int k = 0; k < dim; k++) {
			lo[k] = fmin(lo[k], L->ball[4 * i + (size_t)k] - L->ball[4 * i + (size_t)dim]);
			hi[k] = fmax(hi[k], L->ball[4 * i + (size_t)k] + L->ball[4 * i + (size_t)dim]);
		}
	for (size_t i = 0; i < L->ncyl; i++) {
		const double *c = L->cyl + 5 * i;
		lo[0] = fmin(lo[0], c[0] - c[4]), hi[0] = fmax(hi[0], c[0] + c[4]);
		lo[1] = fmin(lo[1], c[1] - c[4]), hi[1] = fmax(hi[1], c[1] + c[4]);
		lo[2] = fmin(lo[2], c[2]), hi[2] = fmax(hi[2], c[3]);
	}
	if (dim == 2)
		lo[2] = hi[2] = 0;
}

/* hull, minkowski or offset at node ni: its leaves gathered in its frame
 * (in 2D, the extrusion's, where the shapes are built), the solid made,
 * and its box (that of its leaves; a sum's, that of the sums). */
vc_status osc_build_hull(osc_parser *P, int32_t ni)
{
	static const double id[12] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
	const osc_node *nd = &P->node[ni];
	const int kind = osc_construct(nd);
	const int dim = P->ext.ni >= 0 ? 2 : 3;
	const double *m0 = dim == 2 ? osc_world(P) : id;
	leaves L[2];
	vc_status st = VC_OK, ast = VC_OK;
	memset(L, 0, sizeof L);
	P->has = 0;
	P->result = NOTHING;
	osc_box_empty(&P->resbox);
	int ok = 1, nsets = 1;
	if (kind == K_MINKOWSKI) {
		/* its two children, apart */
		int32_t kids[2], nk = 0;
		for (int32_t ci = nd->child; ci >= 0; ci = P->node[ci].next)
			if (!(P->node[ci].mods & (MOD_DISABLE | MOD_BACKGROUND))) {
				if (nk < 2)
					kids[nk] = ci;
				nk++;
			}
		if (nk == 0)
			goto done;
		if (nk > 2) {
			st = osc_refuse(P, ni, "of more than two children");
			goto done;
		}
		nsets = nk;
		for (int s = 0; s < nsets && ok && ast == VC_OK; s++) {
			const int32_t save = P->node[kids[s]].next;
			P->node[kids[s]].next = -1;  /* that child alone */
			ok = gather(P, kids[s], m0, dim, &L[s], &ast);
			P->node[kids[s]].next = save;
			if (osc_construct(&P->node[kids[s]]) == K_HULL)
				L[s].nleaf = 1, L[s].convex = 1;  /* one convex solid */
		}
	} else {
		ok = gather(P, nd->child, m0, dim, &L[0], &ast);
	}
	if (!ok) {
		st = osc_no_memory(P);
		goto done;
	}
	if ((st = ast) != VC_OK)
		goto done;
	if (kind == K_OFFSET && (L[0].bad || L[0].nleaf > 1 || L[0].ncyl || !L[0].convex
	                         || !(similarity(m0, 2) > 0))) {
		/* not one convex polygon or circle, or one the frame above
		 * scales unevenly (OpenSCAD offsets in the node's own frame):
		 * from its outline */
		leaves_free(&L[0]);
		return osc_build_offset(P, ni);
	}
	if (L[0].bad || (nsets == 2 && L[1].bad)) {
		st = osc_refuse(P, ni, L[0].bad ? L[0].bad : L[1].bad);
		goto done;
	}
	if (L[0].npt + L[0].nball + L[0].ncyl == 0)
		goto done;  /* nothing under it */
	double lo[3], hi[3], lo2[3], hi2[3];
	leaves_box(&L[0], dim, lo, hi);
	if (nsets == 2) {
		leaves_box(&L[1], dim, lo2, hi2);
		for (int i = 0; i < dim; i++)
			lo[i] += lo2[i], hi[i] += hi2[i];
	}
	if (kind == K_OFFSET) {
		/* grown by at most its r or delta */
		double d;
		int join, nf;
		if ((st = osc_offset_args(P, nd, &d, &join, &nf)) != VC_OK)
			goto done;
		const double g = fmax(0, d);
		for (int i = 0; i < 2; i++)
			lo[i] -= g, hi[i] += g;
	}
	vc_solid s = NOTHING;
	const size_t nref = P->nrefused;
	if (!P->ghost) {
		if (kind == K_HULL || nsets == 1)
			st = kind == K_OFFSET ? make_offset(P, ni, &L[0], &s, lo, hi)
			                      : make_hull(P, ni, &L[0], dim, &s);
		else
			st = make_minkowski(P, ni, &L[0], &L[1], dim, &s);
	}
	if (st != VC_OK || P->nrefused != nref || (!P->ghost && s == NOTHING))
		goto done;
	P->has = 1;
	P->result = s;
	if (dim == 3) {
		osc_frame_box(P, lo, hi, &P->resbox);
	} else {
		for (int i = 0; i < 3; i++)
			P->resbox.lo[i] = lo[i], P->resbox.hi[i] = hi[i];
	}
done:
	leaves_free(&L[0]);
	leaves_free(&L[1]);
	return st;
}
