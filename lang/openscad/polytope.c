/*
 * polytope.c - convex solids from points, exactly: the convex hull of a
 * point set as the intersection of its face planes, the same hull grown
 * by a ball (the Minkowski sum: the hull, a slab over each face, a
 * cylinder along each edge, a sphere at each vertex), and a capsule (two
 * balls and the cone tangent to both).  In 2D, inside an extrusion, the
 * same with a disc: the polygon, a strip along each side, a disc at each
 * corner.
 *
 * The pieces of a grown hull overlap, so that no face of one lies inside
 * the union on another's face: each slab reaches half the radius inside
 * the hull.  Every point of the slab is within the radius of the face,
 * so it stays inside the sum.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

/* A face of a hull: its plane n . p <= d and its vertices, counter-
 * clockwise about n (offsets into the face's share of an index array). */
typedef struct face {
	double n[3], d;
	int32_t first, count;
} face;

typedef struct polytope {
	const double *p;      /* the points, 3 doubles each */
	int32_t np;
	face *f; int32_t nf;
	int32_t *loop;        /* the faces' vertices */
	int flat;             /* all the points on one plane */
} polytope;

/* The solids being gathered for one union or intersection. */
typedef struct solids {
	vc_solid *s;
	size_t n, size;
} solids;

static vc_status add(osc_parser *P, solids *k, vc_solid s)
{
	if (!lex_grow((void **)&k->s, &k->size, k->n + 1, sizeof *k->s))
		return osc_no_memory(P);
	k->s[k->n++] = s;
	return VC_OK;
}

/* The solids combined by op into *out (NOTHING when there are none);
 * frees them. */
static vc_status combine(osc_parser *P, const osc_node *nd, solids *k,
                         vc_op op, vc_status st, vc_solid *out)
{
	*out = NOTHING;
	if (st == VC_OK && k->n == 1)
		*out = k->s[0];
	else if (st == VC_OK && k->n > 1
	         && (st = vc_csg_n(P->scene, op, k->s, k->n, out)) != VC_OK)
		st = osc_relay(P, st, nd);
	free(k->s);
	k->s = NULL;
	k->n = k->size = 0;
	return st;
}

static void sub3(double r[3], const double a[3], const double b[3])
{
	r[0] = a[0] - b[0], r[1] = a[1] - b[1], r[2] = a[2] - b[2];
}

static void cross3(double r[3], const double a[3], const double b[3])
{
	r[0] = a[1] * b[2] - a[2] * b[1];
	r[1] = a[2] * b[0] - a[0] * b[2];
	r[2] = a[0] * b[1] - a[1] * b[0];
}

static double dot3(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static double extent(const double *p, int32_t n, int dim)
{
	double e = 0;
	for (int32_t i = 0; i < n * dim; i++)
		e = fmax(e, fabs(p[i]));
	return e;
}

/* Drops the points within eps of an earlier one; the count left. */
int32_t osc_dedupe_points(double *p, int32_t n, int dim)
{
	const double eps = 1e-12 * (1 + extent(p, n, dim));
	int32_t m = 0;
	for (int32_t i = 0; i < n; i++) {
		int32_t j = 0;
		for (; j < m; j++) {
			double d = 0;
			for (int k = 0; k < dim; k++)
				d = fmax(d, fabs(p[dim * i + k] - p[dim * j + k]));
			if (d <= eps)
				break;
		}
		if (j < m)
			continue;
		memmove(p + dim * m, p + dim * i, (size_t)dim * sizeof *p);
		m++;
	}
	return m;
}

/* The faces being gathered for a hull, and the scratch of one face. */
typedef struct gather {
	polytope *h;
	double eps;
	size_t fsize, lsize, nloop;
	double *flat2;       /* a face's points in its plane's basis */
	int32_t *on, *ord;   /* their indices, their hull's order */
} gather;

/* Whether no point is more than eps above the plane n . p = d. */
static int supports(const double *p, int32_t np, const double n[3], double d,
                    double eps)
{
	for (int32_t q = 0; q < np; q++)
		if (dot3(n, p + 3 * q) - d > eps)
			return 0;
	return 1;
}

/* Adds the face on the plane nn . p <= d (nn a unit vector, every point
 * on that side) unless the hull has it: the points within eps of the
 * plane, in order about nn; u is a direction in the plane.  *at is the
 * face's index. */
static vc_status add_face(osc_parser *P, gather *g, const double nn[3],
                          double d, const double u[3], int32_t *at)
{
	polytope *h = g->h;
	const double *p = h->p;
	int32_t f = 0;
	for (; f < h->nf; f++)
		if (fabs(h->f[f].n[0] - nn[0]) < 1e-9 && fabs(h->f[f].n[1] - nn[1]) < 1e-9
		    && fabs(h->f[f].n[2] - nn[2]) < 1e-9 && fabs(h->f[f].d - d) <= g->eps)
			break;
	*at = f;
	if (f < h->nf)
		return VC_OK;  /* found already */
	/* its points, in the plane's basis (a, b = n x a) */
	double a[3], b[3];
	memcpy(a, u, sizeof a);
	const double la = sqrt(dot3(a, a));
	for (int c = 0; c < 3; c++)
		a[c] /= la;
	cross3(b, nn, a);
	int32_t m = 0, above = 0, below = 0;
	for (int32_t q = 0; q < h->np; q++) {
		const double e = dot3(nn, p + 3 * q) - d;
		above += e > g->eps, below += e < -g->eps;
		if (fabs(e) <= g->eps) {
			g->on[m] = q;
			g->flat2[2 * m] = dot3(a, p + 3 * q);
			g->flat2[2 * m + 1] = dot3(b, p + 3 * q);
			m++;
		}
	}
	h->flat |= above == 0 && below == 0;
	const int32_t hn = osc_hull2d(g->flat2, m, g->ord);
	if (hn < 0 || !lex_grow((void **)&h->f, &g->fsize, (size_t)h->nf + 1, sizeof *h->f)
	    || !lex_grow((void **)&h->loop, &g->lsize, g->nloop + (size_t)hn,
	                 sizeof *h->loop))
		return osc_no_memory(P);
	face fc = { { nn[0], nn[1], nn[2] }, d, (int32_t)g->nloop, hn };
	for (int32_t c = 0; c < hn; c++)
		h->loop[g->nloop++] = g->on[g->ord[c]];
	h->f[h->nf++] = fc;
	return VC_OK;
}

/* Every plane through three of the points with all of them on one side,
 * each once: cubic in the points, for the few of a flat or otherwise
 * awkward set. */
static vc_status faces_by_triples(osc_parser *P, gather *g)
{
	const double *p = g->h->p;
	const int32_t np = g->h->np;
	const double eps = g->eps;
	vc_status st = VC_OK;
	for (int32_t i = 0; i < np && st == VC_OK; i++)
	for (int32_t j = i + 1; j < np && st == VC_OK; j++)
	for (int32_t k = j + 1; k < np && st == VC_OK; k++) {
		double u[3], v[3], n[3];
		sub3(u, p + 3 * j, p + 3 * i);
		sub3(v, p + 3 * k, p + 3 * i);
		cross3(n, u, v);
		const double len = sqrt(dot3(n, n));
		if (!(len > eps * (sqrt(dot3(u, u)) + sqrt(dot3(v, v)))))
			continue;  /* collinear */
		for (int a = 0; a < 3; a++)
			n[a] /= len;
		const double d = dot3(n, p + 3 * i);
		for (int side = 0; side < 2 && st == VC_OK; side++) {
			const double sg = side ? -1 : 1;
			const double nn[3] = { sg * n[0], sg * n[1], sg * n[2] };
			int32_t at;
			if (supports(p, np, nn, sg * d, eps))
				st = add_face(P, g, nn, sg * d, u, &at);
		}
	}
	return st;
}

/* The plane through the line a + t e, off the plane n . p = d (NULL: no
 * such plane), that has every point on one side: turning a plane about
 * the line, the last point it meets either way (one pass: seen from the
 * line, the points span less than a half turn).  0 when found. */
static int pivot(const double *p, int32_t np, const double a[3],
                 const double e[3], const double *n, double d, double eps,
                 double nout[3], double *dout)
{
	const double le = sqrt(dot3(e, e));
	for (int way = 0; way < 2; way++) {
		const double s = way ? -1 : 1, ee[3] = { s * e[0], s * e[1], s * e[2] };
		double best[3] = { 0, 0, 0 };
		int found = 0;
		for (int32_t q = 0; q < np; q++) {
			double w[3], c[3];
			if (n && fabs(dot3(n, p + 3 * q) - d) <= eps)
				continue;
			sub3(w, p + 3 * q, a);
			cross3(c, w, ee);
			const double lc = sqrt(dot3(c, c));
			if (!(lc > eps * le))
				continue;  /* on the line */
			if (!found || dot3(best, w) > eps * sqrt(dot3(best, best)))
				memcpy(best, c, sizeof best), found = 1;
		}
		if (!found)
			return 1;
		const double lb = sqrt(dot3(best, best));
		for (int c = 0; c < 3; c++)
			nout[c] = best[c] / lb;
		*dout = dot3(nout, a);
		for (int flip = 0; flip < 2; flip++) {
			if (supports(p, np, nout, *dout, eps))
				return 0;
			for (int c = 0; c < 3; c++)
				nout[c] = -nout[c];
			*dout = -*dout;
		}
	}
	return 1;
}

/* Gift wrapping: a first face found from the lowest point, then each
 * face's neighbour across each of its edges, found by pivot.  Linear in
 * the points for each face.  1 when the set is flat or numerically
 * awkward (a pivot finds no supporting plane). */
static int faces_by_wrapping(osc_parser *P, gather *g, vc_status *st)
{
	polytope *h = g->h;
	const double *p = h->p;
	const int32_t np = h->np;
	const double eps = g->eps;
	int32_t lo = 0;
	for (int32_t q = 1; q < np; q++)
		if (p[3 * q] < p[3 * lo] || (p[3 * q] == p[3 * lo] && (p[3 * q + 1] < p[3 * lo + 1]
		    || (p[3 * q + 1] == p[3 * lo + 1] && p[3 * q + 2] < p[3 * lo + 2]))))
			lo = q;
	const double *a = p + 3 * lo, up[3] = { 0, 0, 1 };
	double n[3], d;
	/* a plane through the vertical at the lowest point, then one about
	 * the line it holds: a face */
	if (pivot(p, np, a, up, NULL, 0, eps, n, &d))
		return 1;
	/* its farthest point from a: a face when another is off that line */
	int32_t far = lo, off = 0;
	double e[3];
	for (int32_t q = 0; q < np; q++) {
		double w[3];
		sub3(w, p + 3 * q, a);
		sub3(e, p + 3 * far, a);
		if (fabs(dot3(n, p + 3 * q) - d) <= eps && dot3(w, w) > dot3(e, e))
			far = q;
	}
	sub3(e, p + 3 * far, a);
	for (int32_t q = 0; q < np && !off; q++) {
		double w[3], c[3];
		sub3(w, p + 3 * q, a);
		cross3(c, w, e);
		off = fabs(dot3(n, p + 3 * q) - d) <= eps && sqrt(dot3(c, c)) > eps * sqrt(dot3(e, e));
	}
	if (far == lo || (!off && pivot(p, np, a, e, NULL, 0, eps, n, &d)))
		return 1;
	int32_t at;
	if ((*st = add_face(P, g, n, d, e, &at)) != VC_OK)
		return 0;
	for (int32_t f = 0; f < h->nf; f++) {
		if (h->f[f].count < 3)
			return 1;
		for (int32_t i = 0; i < h->f[f].count; i++) {
			const face fc = h->f[f];
			const double *u = p + 3 * h->loop[fc.first + i];
			const double *v = p + 3 * h->loop[fc.first + (i + 1) % fc.count];
			sub3(e, v, u);
			if (pivot(p, np, u, e, fc.n, fc.d, eps, n, &d))
				return 1;
			if ((*st = add_face(P, g, n, d, e, &at)) != VC_OK)
				return 0;
		}
	}
	return h->flat;
}

/* The faces of the convex hull of the np distinct points at p, each
 * once, its points in order about it.  A flat set has two faces, one
 * each way; a set on a line none.  Wrapped, or where that fails (a flat
 * set) found by triples, cubic in the points: OSC_MAXTRIPLES of them. */
static vc_status hull3(osc_parser *P, const osc_node *nd, const double *p,
                       int32_t np, polytope *h)
{
	memset(h, 0, sizeof *h);
	h->p = p;
	h->np = np;
	gather g = { h, 1e-9 * (1 + extent(p, np, 3)), 0, 0, 0, NULL, NULL, NULL };
	g.flat2 = malloc(2 * (size_t)np * sizeof *g.flat2);
	g.on = malloc(2 * (size_t)np * sizeof *g.on);
	if (!g.flat2 || !g.on) {
		free(g.flat2);
		free(g.on);
		return osc_no_memory(P);
	}
	g.ord = g.on + np;
	vc_status st = VC_OK;
	if (faces_by_wrapping(P, &g, &st) && st == VC_OK) {
		h->nf = 0, h->flat = 0, g.nloop = 0;
		st = np <= OSC_MAXTRIPLES ? faces_by_triples(P, &g)
		   : osc_refuse(P, (int32_t)(nd - P->node), "of more than "
		                OSC_STR(OSC_MAXTRIPLES) " distinct vertices, flat or "
		                "nearly so");
	}
	free(g.flat2);
	free(g.on);
	return st;
}

static void hull3_free(polytope *h)
{
	free(h->f);
	free(h->loop);
}

static vc_status halfspace(osc_parser *P, const osc_node *nd, const double n[3],
                           double d, solids *k)
{
	vc_solid s;
	vc_status st = vc_halfspace(P->scene, n, d, &s);
	return st != VC_OK ? osc_relay(P, st, nd) : add(P, k, s);
}

/* The box of n points grown by g. */
static void box_of(const double *p, int32_t n, double g, double lo[3],
                   double hi[3])
{
	for (int c = 0; c < 3; c++)
		lo[c] = HUGE_VAL, hi[c] = -HUGE_VAL;
	for (int32_t i = 0; i < n; i++)
		for (int c = 0; c < 3; c++)
			lo[c] = fmin(lo[c], p[3 * i + c] - g), hi[c] = fmax(hi[c], p[3 * i + c] + g);
}

/* The box that bounds an intersection of half-spaces, one of them. */
static vc_status bound(osc_parser *P, const osc_node *nd, const double lo[3],
                       const double hi[3], solids *k)
{
	vc_solid s;
	vc_status st = vc_box(P->scene, lo, hi, &s);
	return st != VC_OK ? osc_relay(P, st, nd) : add(P, k, s);
}

/* The hull's own solid: its faces' half-spaces met, within its box. */
static vc_status hull_solid(osc_parser *P, const osc_node *nd,
                            const polytope *h, vc_solid *out)
{
	solids k = { NULL, 0, 0 };
	double lo[3], hi[3];
	box_of(h->p, h->np, 0, lo, hi);
	vc_status st = bound(P, nd, lo, hi, &k);
	for (int32_t f = 0; f < h->nf && st == VC_OK; f++)
		st = halfspace(P, nd, h->f[f].n, h->f[f].d, &k);
	return combine(P, nd, &k, VC_INTERSECTION, st, out);
}

/* The convex hull of np points (3 doubles each; they are deduplicated in
 * place) as the intersection of its faces; NOTHING when flat. */
vc_status osc_convex_solid(osc_parser *P, const osc_node *nd, double *p,
                           int32_t np, vc_solid *out)
{
	polytope h;
	*out = NOTHING;
	np = osc_dedupe_points(p, np, 3);
	if (np > OSC_MAXHULL)
		return osc_refuse(P, (int32_t)(nd - P->node), "of more than "
		                  OSC_STR(OSC_MAXHULL) " distinct vertices");
	vc_status st = hull3(P, nd, p, np, &h);
	if (st == VC_OK && !h.flat && h.nf >= 4)
		st = hull_solid(P, nd, &h, out);
	hull3_free(&h);
	return st;
}

static vc_status ball(osc_parser *P, const osc_node *nd, const double c[3],
                      double r, solids *k)
{
	vc_solid s;
	vc_status st = vc_sphere(P->scene, c, r, &s);
	return st != VC_OK ? osc_relay(P, st, nd) : add(P, k, s);
}

/* The solid of revolution about the segment a-b, radii ra at a and rb
 * at b. */
static vc_status rod(osc_parser *P, const osc_node *nd, const double a[3],
                     const double b[3], double ra, double rb, solids *k)
{
	vc_solid s;
	vc_status st = ra == rb ? vc_cylinder(P->scene, a, b, ra, &s)
	                        : vc_cone(P->scene, a, b, ra, rb, &s);
	return st != VC_OK ? osc_relay(P, st, nd) : add(P, k, s);
}

/* Two balls and the cone tangent to both (a cylinder for equal radii);
 * the larger alone when it holds the other. */
vc_status osc_capsule(osc_parser *P, const osc_node *nd, const double c1[3],
                      double r1, const double c2[3], double r2, vc_solid *out)
{
	solids k = { NULL, 0, 0 };
	double u[3];
	sub3(u, c2, c1);
	const double d = sqrt(dot3(u, u));
	vc_status st;
	if (d <= fabs(r1 - r2)) {
		st = ball(P, nd, r1 >= r2 ? c1 : c2, fmax(r1, r2), &k);
		return combine(P, nd, &k, VC_UNION, st, out);
	}
	/* the cone touches each ball on the circle r sin(a) along the axis
	 * from its centre, of radius r cos(a), sin(a) = (r1 - r2) / d */
	const double sa = (r1 - r2) / d, ca = sqrt(1 - sa * sa);
	double a[3], b[3];
	for (int i = 0; i < 3; i++) {
		a[i] = c1[i] + r1 * sa * u[i] / d;
		b[i] = c2[i] + r2 * sa * u[i] / d;
	}
	if ((st = ball(P, nd, c1, r1, &k)) == VC_OK
	    && (st = ball(P, nd, c2, r2, &k)) == VC_OK)
		st = rod(P, nd, a, b, r1 * ca, r2 * ca, &k);
	return combine(P, nd, &k, VC_UNION, st, out);
}

/* The slab over face f swept along the unit direction u by r (its
 * normal for a ball, its horizontal normal for a disc): from half of it
 * inside the hull, bounded by the face's plane moved and by the planes
 * through its edges along u. */
static vc_status slab(osc_parser *P, const osc_node *nd,
                           const polytope *h, const face *f, const double u[3],
                           double r, solids *k)
{
	solids s = { NULL, 0, 0 };
	const double in[3] = { -f->n[0], -f->n[1], -f->n[2] };
	const double reach = r * dot3(f->n, u);
	double lo[3], hi[3], c[3] = { 0, 0, 0 };
	box_of(h->p, h->np, r, lo, hi);
	for (int32_t i = 0; i < f->count; i++)
		for (int j = 0; j < 3; j++)
			c[j] += h->p[3 * h->loop[f->first + i] + j] / f->count;
	vc_status st = bound(P, nd, lo, hi, &s);
	if (st == VC_OK)
		st = halfspace(P, nd, f->n, f->d + reach, &s);
	if (st == VC_OK)
		st = halfspace(P, nd, in, -(f->d - reach / 2), &s);
	for (int32_t i = 0; i < f->count && st == VC_OK; i++) {
		const double *a = h->p + 3 * h->loop[f->first + i];
		const double *b = h->p + 3 * h->loop[f->first + (i + 1) % f->count];
		double e[3], n[3];
		sub3(e, b, a);
		cross3(n, e, u);
		const double len = sqrt(dot3(n, n));
		const double sg = dot3(n, c) > dot3(n, a) ? -1 : 1;  /* outward */
		for (int j = 0; j < 3; j++)
			n[j] *= sg / len;
		st = halfspace(P, nd, n, dot3(n, a), &s);
	}
	vc_solid one;
	if ((st = combine(P, nd, &s, VC_INTERSECTION, st, &one)) != VC_OK)
		return st;
	return add(P, k, one);
}

/* The hull of the np points grown by a ball of radius r: a sphere for one
 * point, a capsule for points on a line, else the hull (when it has a
 * volume), the slabs over its faces, the cylinders along its edges and
 * the spheres at its vertices. */
vc_status osc_rounded_solid(osc_parser *P, const osc_node *nd, double *p,
                            int32_t np, double r, vc_solid *out)
{
	np = osc_dedupe_points(p, np, 3);
	*out = NOTHING;
	if (np > OSC_MAXHULL)
		return osc_refuse(P, (int32_t)(nd - P->node), "of more than "
		                  OSC_STR(OSC_MAXHULL) " distinct vertices");
	if (np == 1)
		return osc_capsule(P, nd, p, r, p, r, out);
	polytope h;
	vc_status st = hull3(P, nd, p, np, &h);
	solids k = { NULL, 0, 0 };
	if (st == VC_OK && h.nf == 0) {
		/* on a line: its two extreme points */
		int32_t lo = 0, hi = 0;
		double u[3];
		sub3(u, p + 3, p);
		for (int32_t i = 1; i < np; i++) {
			if (dot3(u, p + 3 * i) < dot3(u, p + 3 * lo))
				lo = i;
			if (dot3(u, p + 3 * i) > dot3(u, p + 3 * hi))
				hi = i;
		}
		hull3_free(&h);
		return osc_capsule(P, nd, p + 3 * lo, r, p + 3 * hi, r, out);
	}
	if (st == VC_OK && !h.flat) {
		vc_solid s;
		if ((st = hull_solid(P, nd, &h, &s)) == VC_OK)
			st = add(P, &k, s);
	}
	for (int32_t f = 0; f < h.nf && st == VC_OK; f++)
		st = slab(P, nd, &h, &h.f[f], h.f[f].n, r, &k);
	/* each edge once: where it runs from its lower vertex index */
	for (int32_t f = 0; f < h.nf && st == VC_OK; f++) {
		const face *fc = &h.f[f];
		for (int32_t i = 0; i < fc->count && st == VC_OK; i++) {
			const int32_t a = h.loop[fc->first + i];
			const int32_t b = h.loop[fc->first + (i + 1) % fc->count];
			if (a < b)
				st = rod(P, nd, p + 3 * a, p + 3 * b, r, r, &k);
		}
	}
	for (int32_t i = 0; i < np && st == VC_OK; i++)
		st = ball(P, nd, p + 3 * i, r, &k);
	hull3_free(&h);
	return combine(P, nd, &k, VC_UNION, st, out);
}

/* The hull of the np points grown by the horizontal disc of radius r
 * (a minkowski sum with an upright cylinder, its height already in the
 * points): each section z = c is the hull's section grown by the disc,
 * that is the section, a strip along each side (the slab of the face it
 * lies on, swept along the face's horizontal normal) and a disc at each
 * corner (where an edge crosses: the edge swept by the disc, a cylinder
 * sheared along it); horizontal faces and edges add nothing. */
vc_status osc_disc_grown_solid(osc_parser *P, const osc_node *nd, double *p,
                               int32_t np, double r, vc_solid *out)
{
	np = osc_dedupe_points(p, np, 3);
	*out = NOTHING;
	if (np > OSC_MAXHULL)
		return osc_refuse(P, (int32_t)(nd - P->node), "of more than "
		                  OSC_STR(OSC_MAXHULL) " distinct vertices");
	polytope h;
	vc_status st = hull3(P, nd, p, np, &h);
	solids k = { NULL, 0, 0 };
	if (st == VC_OK && !h.flat && h.nf >= 4) {
		vc_solid s;
		if ((st = hull_solid(P, nd, &h, &s)) == VC_OK)
			st = add(P, &k, s);
	}
	for (int32_t f = 0; f < h.nf && st == VC_OK; f++) {
		const double *n = h.f[f].n, l = sqrt(n[0] * n[0] + n[1] * n[1]);
		const double u[3] = { n[0] / l, n[1] / l, 0 };
		if (l > 1e-12)
			st = slab(P, nd, &h, &h.f[f], u, r, &k);
	}
	for (int32_t f = 0; f < h.nf && st == VC_OK; f++) {
		const face *fc = &h.f[f];
		for (int32_t i = 0; i < fc->count && st == VC_OK; i++) {
			const int32_t ia = h.loop[fc->first + i];
			const int32_t ib = h.loop[fc->first + (i + 1) % fc->count];
			const double *a = p + 3 * ia, *b = p + 3 * ib;
			const double dz = b[2] - a[2];
			if (ia > ib || fabs(dz) <= 1e-12 * (fabs(a[2]) + fabs(b[2]) + r))
				continue;  /* each edge once; a level one is flat */
			const double o[3] = { 0, 0, a[2] }, t[3] = { 0, 0, b[2] };
			const double kx = (b[0] - a[0]) / dz, ky = (b[1] - a[1]) / dz;
			const double m[12] = { 1, 0, kx, a[0] - kx * a[2],
			                       0, 1, ky, a[1] - ky * a[2], 0, 0, 1, 0 };
			vc_solid c, sh;
			if ((st = vc_cylinder(P->scene, o, t, r, &c)) != VC_OK
			    || (st = vc_transform(P->scene, c, m, &sh)) != VC_OK)
				st = osc_relay(P, st, nd);
			else
				st = add(P, &k, sh);
		}
	}
	hull3_free(&h);
	return combine(P, nd, &k, VC_UNION, st, out);
}

/* ---- 2D, inside an extrusion ---------------------------------------- */

static vc_status sweep(osc_parser *P, const osc_node *nd, double *q, int n,
                       solids *k)
{
	double ar = 0;
	for (int i = 0; i < n; i++) {
		const double *a = q + 2 * i, *b = q + 2 * ((i + 1) % n);
		ar += a[0] * b[1] - a[1] * b[0];
	}
	if (ar < 0)  /* counter-clockwise */
		for (int i = 0, j = n - 1; i < j; i++, j--) {
			double x = q[2 * i], y = q[2 * i + 1];
			q[2 * i] = q[2 * j], q[2 * i + 1] = q[2 * j + 1];
			q[2 * j] = x, q[2 * j + 1] = y;
		}
	vc_solid s;
	vc_status st = osc_sweep_convex(P, nd, q, n, 0, &s);
	return st != VC_OK || s == NOTHING ? st : add(P, k, s);
}

static vc_status disc(osc_parser *P, const osc_node *nd, const double c[2],
                      double r, solids *k)
{
	const double m[6] = { 1, 0, c[0], 0, 1, c[1] };
	vc_solid s;
	vc_status st = osc_sweep_disc(P, nd, r, m, &s);
	return st != VC_OK || s == NOTHING ? st : add(P, k, s);
}

/* The convex polygon of the hull of np 2D points, swept. */
vc_status osc_convex_shape(osc_parser *P, const osc_node *nd, double *p,
                           int32_t np, vc_solid *out)
{
	solids k = { NULL, 0, 0 };
	int32_t *hh = malloc(((size_t)np + 1) * sizeof *hh);
	double *q = malloc(2 * ((size_t)np + 1) * sizeof *q);
	vc_status st = VC_OK;
	int32_t m = hh && q ? osc_hull2d(p, np, hh) : -1;
	if (m < 0)
		st = osc_no_memory(P);
	for (int32_t i = 0; i < m; i++)
		q[2 * i] = p[2 * hh[i]], q[2 * i + 1] = p[2 * hh[i] + 1];
	if (st == VC_OK && m >= 3)
		st = sweep(P, nd, q, m, &k);
	free(hh);
	free(q);
	return combine(P, nd, &k, VC_UNION, st, out);
}

/* The hull of np 2D points grown by a disc of radius r (an offset by r,
 * the hull of equal circles): the polygon, a strip along each side from
 * r / 2 inside to r outside, a disc at each corner. */
vc_status osc_rounded_shape(osc_parser *P, const osc_node *nd, double *p,
                            int32_t np, double r, vc_solid *out)
{
	solids k = { NULL, 0, 0 };
	int32_t *hh = malloc(((size_t)np + 1) * sizeof *hh);
	vc_status st = VC_OK;
	np = osc_dedupe_points(p, np, 2);
	int32_t m = hh ? osc_hull2d(p, np, hh) : -1;
	if (m < 0)
		st = osc_no_memory(P);
	double *c = malloc(2 * ((size_t)m + 1) * sizeof *c);
	if (st == VC_OK && !c)
		st = osc_no_memory(P);
	for (int32_t i = 0; st == VC_OK && i < m; i++)
		c[2 * i] = p[2 * hh[i]], c[2 * i + 1] = p[2 * hh[i] + 1];
	vc_solid s = NOTHING;
	if (st == VC_OK && m >= 3 && (st = osc_convex_shape(P, nd, c, m, &s)) == VC_OK
	    && s != NOTHING)
		st = add(P, &k, s);
	for (int32_t i = 0; st == VC_OK && m >= 2 && i < m; i++) {
		const double *a = c + 2 * i, *b = c + 2 * ((i + 1) % m);
		if (m == 2 && i == 1)
			break;  /* a segment: one strip, both ways */
		double e[2] = { b[0] - a[0], b[1] - a[1] };
		const double len = sqrt(e[0] * e[0] + e[1] * e[1]);
		const double n[2] = { e[1] / len, -e[0] / len };  /* outward */
		const double lo = m == 2 ? -r : -r / 2;
		double q[8] = { a[0] + lo * n[0], a[1] + lo * n[1],
		                b[0] + lo * n[0], b[1] + lo * n[1],
		                b[0] + r * n[0], b[1] + r * n[1],
		                a[0] + r * n[0], a[1] + r * n[1] };
		st = sweep(P, nd, q, 4, &k);
	}
	for (int32_t i = 0; st == VC_OK && i < m; i++)
		st = disc(P, nd, c + 2 * i, r, &k);
	free(hh);
	free(c);
	return combine(P, nd, &k, VC_UNION, st, out);
}

/* Two discs and the strip tangent to both. */
vc_status osc_capsule_shape(osc_parser *P, const osc_node *nd,
                            const double c1[2], double r1, const double c2[2],
                            double r2, vc_solid *out)
{
	solids k = { NULL, 0, 0 };
	const double u[2] = { c2[0] - c1[0], c2[1] - c1[1] };
	const double d = sqrt(u[0] * u[0] + u[1] * u[1]);
	vc_status st;
	if (d <= fabs(r1 - r2)) {
		st = disc(P, nd, r1 >= r2 ? c1 : c2, fmax(r1, r2), &k);
		return combine(P, nd, &k, VC_UNION, st, out);
	}
	const double sa = (r1 - r2) / d, ca = sqrt(1 - sa * sa);
	const double ux = u[0] / d, uy = u[1] / d;
	/* the tangent lines' normals: sa u +- ca perp(u) */
	const double n1[2] = { sa * ux - ca * uy, sa * uy + ca * ux };
	const double n2[2] = { sa * ux + ca * uy, sa * uy - ca * ux };
	double q[8] = { c1[0] + r1 * n2[0], c1[1] + r1 * n2[1],
	                c2[0] + r2 * n2[0], c2[1] + r2 * n2[1],
	                c2[0] + r2 * n1[0], c2[1] + r2 * n1[1],
	                c1[0] + r1 * n1[0], c1[1] + r1 * n1[1] };
	if ((st = disc(P, nd, c1, r1, &k)) == VC_OK
	    && (st = disc(P, nd, c2, r2, &k)) == VC_OK)
		st = sweep(P, nd, q, 4, &k);
	return combine(P, nd, &k, VC_UNION, st, out);
}
