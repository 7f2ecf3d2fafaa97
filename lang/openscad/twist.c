/*
 * twist.c - a twisted linear extrusion of a convex polygon, as OpenSCAD
 * 2021.01 meshes it: in slices, each joining the polygon turned and
 * scaled as at its bottom to the same at its top, the quad between a
 * side at both ends split into two triangles along its shorter
 * diagonal.  A slice is built as the convex hull of its two ends less
 * the tetrahedra where that split folds a side inwards, exact planes
 * either way.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

/* The convex hull of the convex polygons A at za and B at zb (n points
 * each, counter-clockwise, x, y, z) into *out: its caps, and for each
 * side of either the plane through it and the vertex of the other that
 * lies farthest out along the side's normal (the plane through the side
 * that touches the other polygon), met in their box. */
static vc_status hull_between(osc_parser *P, const osc_node *nd,
                              const double *q, int n, vc_solid *out)
{
	vc_solid *kids = malloc((2 * (size_t)n + 3) * sizeof *kids);
	if (!kids)
		return osc_no_memory(P);
	int nk = 0;
	double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
	double c[3] = { 0, 0, 0 };
	for (int i = 0; i < 2 * n; i++)
		for (int k = 0; k < 3; k++) {
			lo[k] = fmin(lo[k], q[3 * i + k]), hi[k] = fmax(hi[k], q[3 * i + k]);
			c[k] += q[3 * i + k] / (2 * n);
		}
	if (P->ext.ni >= 0)
		for (int k = 0; k < 3; k++) {
			P->tbox.lo[k] = fmin(P->tbox.lo[k], lo[k]);
			P->tbox.hi[k] = fmax(P->tbox.hi[k], hi[k]);
		}
	vc_status st = osc_bound(P, nd, lo, hi, kids, &nk);  /* and the caps */
	for (int side = 0; side < 2 && st == VC_OK; side++) {
		const double *a = q + 3 * (size_t)(side * n), *b = q + 3 * (size_t)((1 - side) * n);
		for (int i = 0; i < n && st == VC_OK; i++) {
			const double *p0 = a + 3 * i, *p1 = a + 3 * ((i + 1) % n);
			const double ex = p1[0] - p0[0], ey = p1[1] - p0[1];
			if (ex == 0 && ey == 0)
				continue;
			int best = 0;
			for (int j = 1; j < n; j++)
				if (ey * b[3 * j] - ex * b[3 * j + 1] > ey * b[3 * best] - ex * b[3 * best + 1])
					best = j;
			const double *t = b + 3 * best;
			double u[3] = { p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2] };
			double w[3] = { t[0] - p0[0], t[1] - p0[1], t[2] - p0[2] };
			double nn[3] = { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
			                 u[0] * w[1] - u[1] * w[0] };
			const double len = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
			if (!(len > 0))
				continue;
			double d = (nn[0] * p0[0] + nn[1] * p0[1] + nn[2] * p0[2]) / len;
			for (int k = 0; k < 3; k++)
				nn[k] /= len;
			if (nn[0] * c[0] + nn[1] * c[1] + nn[2] * c[2] > d) {  /* face out */
				for (int k = 0; k < 3; k++)
					nn[k] = -nn[k];
				d = -d;
			}
			if ((st = vc_halfspace(P->scene, nn, d, &kids[nk])) != VC_OK)
				st = osc_relay(P, st, nd);
			nk++;
		}
	}
	if (st == VC_OK && (st = vc_csg_n(P->scene, VC_INTERSECTION, kids, (size_t)nk,
	                                  out)) != VC_OK)
		st = osc_relay(P, st, nd);
	free(kids);
	return st;
}

/* Whether the hull of a slice's two ends (n points each, bottom then
 * top, vertex i of the top the turned vertex i of the bottom) is
 * bounded by the quads between side i at both ends, each split along
 * one diagonal: the plane through each side at either end touches the
 * other end at one of that side's own two vertices. */
static int quads_bound_hull(const double *q, int n)
{
	for (int side = 0; side < 2; side++) {
		const double *a = q + 3 * (size_t)(side * n), *b = q + 3 * (size_t)((1 - side) * n);
		for (int i = 0; i < n; i++) {
			const int i1 = (i + 1) % n;
			const double ex = a[3 * i1] - a[3 * i], ey = a[3 * i1 + 1] - a[3 * i + 1];
			double best = -HUGE_VAL, own = -HUGE_VAL;
			for (int j = 0; j < n; j++) {
				const double o = ey * b[3 * j] - ex * b[3 * j + 1];
				best = fmax(best, o);
				if (j == i || j == i1)
					own = fmax(own, o);
			}
			if (own < best - 1e-12 * (fabs(best) + 1))
				return 0;
		}
	}
	return 1;
}

/* The tetrahedron of the points v[0..3] into *out, or NOTHING when it is
 * flat. */
static vc_status tetrahedron(osc_parser *P, const osc_node *nd,
                             const double v[4][3], vc_solid *out)
{
	static const int face[4][4] = { { 0, 1, 2, 3 }, { 0, 1, 3, 2 },
	                                { 0, 2, 3, 1 }, { 1, 2, 3, 0 } };
	vc_solid k[4];
	double scale = 0, nn[4][3], d[4];
	for (int f = 0; f < 4; f++) {
		const double *a = v[face[f][0]], *b = v[face[f][1]], *c = v[face[f][2]];
		const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
		const double w[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
		nn[f][0] = u[1] * w[2] - u[2] * w[1];
		nn[f][1] = u[2] * w[0] - u[0] * w[2];
		nn[f][2] = u[0] * w[1] - u[1] * w[0];
		const double len = sqrt(nn[f][0] * nn[f][0] + nn[f][1] * nn[f][1]
		                        + nn[f][2] * nn[f][2]);
		scale = fmax(scale, sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
		if (!(len > 0))
			return *out = NOTHING, VC_OK;
		for (int k3 = 0; k3 < 3; k3++)
			nn[f][k3] /= len;
		d[f] = nn[f][0] * a[0] + nn[f][1] * a[1] + nn[f][2] * a[2];
		const double *o = v[face[f][3]];
		double h = nn[f][0] * o[0] + nn[f][1] * o[1] + nn[f][2] * o[2] - d[f];
		if (fabs(h) <= 1e-9 * scale)
			return *out = NOTHING, VC_OK;
		if (h > 0) {  /* the fourth point inside */
			for (int k3 = 0; k3 < 3; k3++)
				nn[f][k3] = -nn[f][k3];
			d[f] = -d[f];
		}
	}
	vc_status st = VC_OK;
	for (int f = 0; f < 4 && st == VC_OK; f++)
		st = vc_halfspace(P->scene, nn[f], d[f], &k[f]);
	if (st == VC_OK)
		st = vc_csg_n(P->scene, VC_INTERSECTION, k, 4, out);
	return st == VC_OK ? VC_OK : osc_relay(P, st, nd);
}

/* Whether OpenSCAD splits the quad of a twisted side, prev and curr at
 * the bottom (p1, c1) and the top (p2, c2) in its outline's direction,
 * along p1 c2: along the shorter diagonal, the longer by more than 10
 * ppm of their mean, else by the direction of the twist and whether
 * the outline is a hole (facts of OpenSCAD 2021.01's extrusion). */
static int splits_first(const double *p1, const double *c1, const double *p2,
                        const double *c2, int hole, int back)
{
	const double l1 = hypot(p1[0] - c2[0], p1[1] - c2[1]);
	const double l2 = hypot(c1[0] - p2[0], c1[1] - p2[1]);
	if (2 * fabs(l1 - l2) * 1e5 > l1 + l2)
		return l1 < l2;
	return !(hole ^ back);
}

/* Which side of the plane through a, b, c the point p is on (the sign
 * of the triple product). */
static double side_of(const double *a, const double *b, const double *c,
                      const double *p)
{
	double u[3], w[3], x[3];
	for (int k = 0; k < 3; k++)
		u[k] = b[k] - a[k], w[k] = c[k] - a[k], x[k] = p[k] - a[k];
	return (u[1] * w[2] - u[2] * w[1]) * x[0] + (u[2] * w[0] - u[0] * w[2]) * x[1]
	     + (u[0] * w[1] - u[1] * w[0]) * x[2];
}

/* The slice between the ends in q (bottom then top, n points each) as
 * OpenSCAD meshes it, from the hull of the two ends: where OpenSCAD
 * splits a side's quad along the diagonal that folds inwards, the
 * tetrahedron between the two splits is taken away.  Only when every
 * fold still faces away from the slice's centre: a twist so steep that
 * a fold passes the centre makes a mesh that crosses itself, and its
 * preview draws the hull's outline; the hull is kept then.  only >= 0:
 * side only is OpenSCAD's, the others inner cuts (no fold). */
static vc_status fold_sides(osc_parser *P, const osc_node *nd, const double *q,
                            int n, int sides, int only, vc_solid *sl)
{
	const double *bot = q, *top = q + 3 * (size_t)n;
	double c[3] = { 0, 0, 0 };
	for (int i = 0; i < 2 * n; i++)
		for (int k = 0; k < 3; k++)
			c[k] += q[3 * i + k] / (2 * n);
	double (*tv)[4][3] = malloc((size_t)n * sizeof *tv);
	vc_solid *kids = malloc(((size_t)n + 1) * sizeof *kids);
	if (!tv || !kids) {
		free(tv);
		free(kids);
		return osc_no_memory(P);
	}
	int nt = 0, star = 1;
	for (int i = 0; i < n && star; i++) {
		if (only >= 0 && i != only)
			continue;
		int a = i, b = (i + 1) % n;
		if (sides & OSC_SIDES_TAKEN)  /* the outline runs the other way */
			a = b, b = i;
		const double *p1 = bot + 3 * a, *c1 = bot + 3 * b;
		const double *p2 = top + 3 * a, *c2 = top + 3 * b;
		const int first = splits_first(p1, c1, p2, c2, sides & OSC_SIDES_HOLE,
		                               P->ext.twist <= 0);
		/* the hull splits along p1 c2 when c2 lies outside the plane
		 * of p1, c1, p2 (the side the centre is not on) */
		const double s2 = side_of(p1, c1, p2, c2), sc = side_of(p1, c1, p2, c);
		if (s2 == 0 || sc == 0 || first == ((s2 > 0) != (sc > 0)))
			continue;  /* flat, or split as the hull is */
		const double *v[4] = { p1, c1, c2, p2 };
		for (int j = 0; j < 4; j++)
			memcpy(tv[nt][j], v[j], sizeof tv[nt][j]);
		nt++;
		/* the fold's two triangles, each with the quad's fourth point
		 * (outside the slice) and the centre on opposite sides */
		const double *f[2][4] = { { p1, c1, c2, p2 }, { p1, c2, p2, c1 } };
		const double *g[2][4] = { { p1, c1, p2, c2 }, { c1, c2, p2, p1 } };
		for (int t = 0; t < 2 && star; t++) {
			const double *const *h = first ? f[t] : g[t];
			star = (side_of(h[0], h[1], h[2], h[3]) > 0)
			    != (side_of(h[0], h[1], h[2], c) > 0);
		}
	}
	int nk = 0;
	kids[nk++] = *sl;
	vc_status st = VC_OK;
	for (int i = 0; i < nt && star && st == VC_OK; i++) {
		vc_solid t;
		if ((st = tetrahedron(P, nd, (const double (*)[3])tv[i], &t)) == VC_OK
		    && t != NOTHING)
			kids[nk++] = t;
	}
	if (st == VC_OK && nk > 1
	    && (st = vc_csg_n(P->scene, VC_DIFFERENCE, kids, (size_t)nk, sl)) != VC_OK)
		st = osc_relay(P, st, nd);
	free(tv);
	free(kids);
	return st;
}

/* A slice without twist whose ends' hull the quads do not bound (an
 * uneven scale turns the sides' normals past their neighbours', as on a
 * glyph's finely stepped curve): OpenSCAD's mesh is not convex there,
 * and is built as a fan of wedges, each the triangle of the ends' centre
 * and one side, swept as the slice sweeps it: the hull of its two ends
 * less the fold of that side.  Neighbouring hulls overlap on the quad
 * between them, the tetrahedron of which lies in both, so their union
 * is the mesh.  *done 0 (and nothing built) when a wedge's own quads do
 * not bound its hull either. */
/* Wedge i of the fan: the centres c[0], c[1] of the ends in q and side
 * i at either end, into w (the triangles c p_i p_i+1 at both ends). */
static void wedge(const double *q, int n, const double c[2][3], int i,
                  double w[18])
{
	for (int end = 0; end < 2; end++) {
		const double *e = q + 3 * (size_t)end * (size_t)n;
		memcpy(w + 9 * end, c[end], 3 * sizeof *w);
		memcpy(w + 9 * end + 3, e + 3 * i, 3 * sizeof *w);
		memcpy(w + 9 * end + 6, e + 3 * ((i + 1) % n), 3 * sizeof *w);
	}
}

static vc_status fan(osc_parser *P, const osc_node *nd, const double *q,
                     int n, int sides, int *done, vc_solid *out)
{
	double w[18], c[2][3] = { { 0, 0, 0 }, { 0, 0, 0 } };
	*done = 0;
	for (int end = 0; end < 2; end++)
		for (int i = 0; i < n; i++)
			for (int k = 0; k < 3; k++)
				c[end][k] += q[3 * ((size_t)end * (size_t)n + (size_t)i) + k] / n;
	for (int i = 0; i < n; i++) {
		wedge(q, n, (const double (*)[3])c, i, w);
		if (!quads_bound_hull(w, 3))
			return VC_OK;
	}
	vc_solid *kids = malloc((size_t)n * sizeof *kids);
	if (!kids)
		return osc_no_memory(P);
	vc_status st = VC_OK;
	int nk = 0;
	for (int i = 0; i < n && st == VC_OK; i++) {
		vc_solid s;
		wedge(q, n, (const double (*)[3])c, i, w);
		if ((st = hull_between(P, nd, w, 3, &s)) == VC_OK
		    && (st = fold_sides(P, nd, w, 3, sides, 1, &s)) == VC_OK)
			kids[nk++] = s;
	}
	if (st == VC_OK && (st = vc_csg_n(P->scene, VC_UNION, kids, (size_t)nk,
	                                  out)) != VC_OK)
		st = osc_relay(P, st, nd);
	free(kids);
	*done = st == VC_OK;
	return st;
}

/* A twisted extrusion, approximated as OpenSCAD approximates it, by
 * slices: each the convex hull of its bottom and top sections (the
 * polygon turned and scaled as at those heights) with OpenSCAD's inward
 * folds of its sides taken away, the slices joined. */
vc_status osc_twisted(osc_parser *P, const osc_node *nd, const double *pts,
                      int n, int sides, vc_solid *out)
{
	const osc_extrude *e = &P->ext;
	const int ns = e->slices;
	vc_solid *kids = malloc((size_t)ns * sizeof *kids);
	double *q = malloc(6 * (size_t)n * sizeof *q);
	vc_status st = kids && q ? VC_OK : osc_no_memory(P);
	int nk = 0;
	for (int k = 0; k < ns && st == VC_OK; k++) {
		for (int end = 0; end < 2; end++) {
			const double t = (double)(k + end) / ns;
			const double a = -e->twist * t, f = e->f0 + (e->f1 - e->f0) * t;
			const double g = e->f0 + (e->g1 - e->f0) * t;
			const double c = osc_cos_deg(a), s = osc_sin_deg(a);
			for (int i = 0; i < n; i++) {
				double *r = q + 3 * ((size_t)end * (size_t)n + (size_t)i);
				r[0] = f * (c * pts[2 * i] - s * pts[2 * i + 1]);
				r[1] = g * (s * pts[2 * i] + c * pts[2 * i + 1]);
				r[2] = e->z0 + (e->z1 - e->z0) * t;
			}
		}
		vc_solid sl;
		int done = 0;
		if (quads_bound_hull(q, n)) {
			if ((st = hull_between(P, nd, q, n, &sl)) == VC_OK)
				st = fold_sides(P, nd, q, n, sides, -1, &sl);
		} else {
			if (e->twist == 0)
				st = fan(P, nd, q, n, sides, &done, &sl);
			if (st == VC_OK && !done)
				st = hull_between(P, nd, q, n, &sl);
		}
		if (st == VC_OK)
			kids[nk++] = sl;
	}
	*out = NOTHING;
	if (st == VC_OK && nk == 1)
		*out = kids[0];
	else if (st == VC_OK && nk > 1
	         && (st = vc_csg_n(P->scene, VC_UNION, kids, (size_t)nk, out)) != VC_OK)
		st = osc_relay(P, st, nd);
	free(kids);
	free(q);
	return st;
}

