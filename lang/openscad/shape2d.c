/*
 * shape2d.c - the 2D shapes inside an extrusion: circle, square and
 * polygon, carried to the extrusion's frame and made into regions of
 * convex polygons, which extrude.c sweeps into solids.
 *
 * A simple polygon that is not convex is its convex hull minus its
 * pockets (the regions between the hull and the polygon), each pocket a
 * simple polygon treated the same way: the convex hull difference tree.
 * Every convex piece is exact, the pieces never overlap inside a union
 * (so no face hides inside the solid), and the tree is built with
 * arrays, without recursion.  A polygon of several paths is filled by
 * the even-odd rule, as OpenSCAD fills it, for paths that do not cross:
 * a path inside an odd number of others is a hole.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

/* A node of a path's convex hull difference tree: its polygon and its
 * hull (offsets of x, y pairs in P->pt), the pockets under it. */
typedef struct osc_piece {
	size_t off, hoff;
	int32_t n, hn;
	int32_t parent;
	int32_t kfirst, nkids;
	vc_solid solid;
} osc_piece;

static const osc_params params_square = { { "size", "center" }, 2 };
static const osc_params params_polygon = {
	{ "points", "paths", "convexity" }, 3
};

/* Room for n more points on P->pt; false when memory is short. */
static int room(osc_parser *P, size_t n)
{
	return lex_grow((void **)&P->pt, &P->ptsize, 2 * (P->npt + n),
	                sizeof *P->pt);
}

/* x, y carried by the world matrix (the extrusion's frame), appended. */
static void put(osc_parser *P, double x, double y)
{
	const double *w = osc_world(P);
	P->pt[2 * P->npt] = w[0] * x + w[1] * y + w[3];
	P->pt[2 * P->npt + 1] = w[4] * x + w[5] * y + w[7];
	P->npt++;
}

static double cross(const double *o, const double *a, const double *b)
{
	return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

static double area2(const double *p, int32_t n)
{
	double s = 0;
	for (int32_t i = 0; i < n; i++)
		s += cross(p, p + 2 * i, p + 2 * ((i + 1) % n));
	return s;
}

/* The n points at p reversed. */
static void reverse(double *p, int32_t n)
{
	for (int32_t i = 0, j = n - 1; i < j; i++, j--) {
		double x = p[2 * i], y = p[2 * i + 1];
		p[2 * i] = p[2 * j], p[2 * i + 1] = p[2 * j + 1];
		p[2 * j] = x, p[2 * j + 1] = y;
	}
}

/* Drops repeated points (the last against the first too); the count
 * left. */
static int32_t dedupe(double *p, int32_t n)
{
	int32_t m = 0;
	for (int32_t i = 0; i < n; i++) {
		if (m > 0 && p[2 * i] == p[2 * (m - 1)] && p[2 * i + 1] == p[2 * (m - 1) + 1])
			continue;
		p[2 * m] = p[2 * i], p[2 * m + 1] = p[2 * i + 1];
		m++;
	}
	while (m > 1 && p[0] == p[2 * (m - 1)] && p[1] == p[2 * (m - 1) + 1])
		m--;
	return m;
}

static int before(const double *p, int32_t i, int32_t j)
{
	return p[2 * i] < p[2 * j] || (p[2 * i] == p[2 * j] && p[2 * i + 1] < p[2 * j + 1]);
}

/* idx[0 .. n - 1] sorted by x, then y, of p (bottom-up merge sort, tmp
 * as large). */
static void sort_points(const double *p, int32_t *idx, int32_t *tmp, int32_t n)
{
	for (int32_t w = 1; w < n; w *= 2) {
		for (int32_t lo = 0; lo < n; lo += 2 * w) {
			int32_t mid = lo + w < n ? lo + w : n;
			int32_t hi = lo + 2 * w < n ? lo + 2 * w : n;
			int32_t a = lo, b = mid, k = lo;
			while (a < mid || b < hi)
				tmp[k++] = b >= hi || (a < mid && !before(p, idx[b], idx[a]))
				         ? idx[a++] : idx[b++];
		}
		memcpy(idx, tmp, (size_t)n * sizeof *idx);
	}
}

/* Andrew's monotone chain. */
int32_t osc_hull2d(const double *p, int32_t n, int32_t *hull)
{
	int32_t *idx = malloc(4 * (size_t)n * sizeof *idx);
	if (!idx)
		return -1;
	int32_t *tmp = idx + n, *h = idx + 2 * n, k = 0;
	for (int32_t i = 0; i < n; i++)
		idx[i] = i;
	sort_points(p, idx, tmp, n);
	double ext = 0;
	for (int32_t i = 0; i < n; i++)
		ext = fmax(ext, fmax(fabs(p[2 * i]), fabs(p[2 * i + 1])));
	const double eps = 1e-12 * ext * ext;
	/* the lower chain left to right, then the upper one back */
	for (int32_t s = 0; s < n; s++) {
		while (k >= 2 && cross(p + 2 * h[k - 2], p + 2 * h[k - 1],
		                       p + 2 * idx[s]) <= eps)
			k--;
		h[k++] = idx[s];
	}
	for (int32_t s = n - 2, t = k + 1; s >= 0; s--) {
		while (k >= t && cross(p + 2 * h[k - 2], p + 2 * h[k - 1],
		                       p + 2 * idx[s]) <= eps)
			k--;
		h[k++] = idx[s];
	}
	if (n > 1)
		k--;  /* the first point again */
	memcpy(hull, h, (size_t)k * sizeof *hull);
	free(idx);
	return k;
}

/* osc_hull2d() for a polygon: positions in increasing order, which for
 * a counter-clockwise simple polygon is the hull's own order; 0 when the
 * hull has no area. */
static int32_t hull_of(const double *p, int32_t n, int32_t *hull)
{
	int32_t m = osc_hull2d(p, n, hull);
	if (m < 3)
		return m < 0 ? m : 0;
	/* increasing positions: an insertion sort of a few indices */
	for (int32_t i = 1; i < m; i++)
		for (int32_t j = i; j > 0 && hull[j - 1] > hull[j]; j--) {
			int32_t t = hull[j];
			hull[j] = hull[j - 1], hull[j - 1] = t;
		}
	return m;
}

static vc_status add_piece(osc_parser *P, size_t off, int32_t n, int32_t parent)
{
	if (!lex_grow((void **)&P->piece, &P->piecesize, P->npiece + 1,
	              sizeof *P->piece))
		return osc_no_memory(P);
	osc_piece pc = { off, 0, n, 0, parent, 0, 0, NOTHING };
	P->piece[P->npiece++] = pc;
	return VC_OK;
}

/* The region of the simple counter-clockwise polygon of n points at
 * P->pt + 2 off into *out (NOTHING when it has no area): its convex hull
 * difference tree, grown breadth first on P->piece (a node's pockets
 * side by side), then built from the leaves up.  hole: the polygon is a
 * hole of the region (for the sides of a twist). */
static vc_status path_solid(osc_parser *P, const osc_node *nd, size_t off,
                            int32_t n, int hole, vc_solid *out)
{
	const size_t base = P->npiece;
	vc_status st = add_piece(P, off, n, -1);
	for (size_t q = base; st == VC_OK && q < P->npiece; q++) {
		osc_piece pc = P->piece[q];
		int32_t *hull = malloc((size_t)pc.n * sizeof *hull);
		if (!hull || !room(P, (size_t)pc.n)) {
			free(hull);
			return osc_no_memory(P);
		}
		const int32_t hn = hull_of(P->pt + 2 * pc.off, pc.n, hull);
		if (hn < 0) {
			free(hull);
			return osc_no_memory(P);
		}
		pc.hoff = P->npt;
		pc.hn = hn;
		for (int32_t i = 0; i < hn; i++) {
			P->pt[2 * P->npt] = P->pt[2 * (pc.off + (size_t)hull[i])];
			P->pt[2 * P->npt + 1] = P->pt[2 * (pc.off + (size_t)hull[i]) + 1];
			P->npt++;
		}
		pc.kfirst = (int32_t)P->npiece;
		for (int32_t i = 0; i < hn && st == VC_OK; i++) {
			const int32_t a = hull[i], b = i + 1 < hn ? hull[i + 1] : hull[0] + pc.n;
			if (b - a < 2)
				continue;  /* a hull edge of the polygon */
			/* the pocket: the chain a .. b and the hull edge back */
			const int32_t m = b - a + 1;
			if (!room(P, (size_t)m)) {
				st = osc_no_memory(P);
				break;
			}
			const size_t poff = P->npt;
			for (int32_t j = a; j <= b; j++) {
				const size_t s = pc.off + (size_t)(j % pc.n);
				P->pt[2 * P->npt] = P->pt[2 * s];
				P->pt[2 * P->npt + 1] = P->pt[2 * s + 1];
				P->npt++;
			}
			double *pp = P->pt + 2 * poff;
			double ar = area2(pp, m);
			const double *h0 = P->pt + 2 * pc.hoff;
			double ext = 0;
			for (int32_t j = 0; j < hn; j++)
				ext = fmax(ext, fmax(fabs(h0[2 * j]), fabs(h0[2 * j + 1])));
			if (fabs(ar) <= 1e-12 * ext * ext) {
				P->npt = poff;  /* no area: the polygon runs along the hull */
				continue;
			}
			if (ar < 0)
				reverse(pp, m);
			st = add_piece(P, poff, m, (int32_t)q);
		}
		free(hull);
		pc.nkids = (int32_t)P->npiece - pc.kfirst;
		P->piece[q] = pc;
	}
	/* the leaves first: each node is its hull minus its pockets */
	for (size_t q = P->npiece; st == VC_OK && q-- > base;) {
		osc_piece *pc = &P->piece[q];
		if (pc->hn < 3)
			continue;
		/* a pocket at an odd depth is taken away from the region */
		int depth = 0;
		for (int32_t up = pc->parent; up >= 0; up = P->piece[up].parent)
			depth++;
		const int sides = (hole ? OSC_SIDES_HOLE : 0)
		                | ((depth + hole) % 2 ? OSC_SIDES_TAKEN : 0);
		vc_solid s;
		st = osc_sweep_convex(P, nd, P->pt + 2 * pc->hoff, pc->hn, sides, &s);
		if (st != VC_OK)
			break;
		size_t nk = 1;
		vc_solid *kids = malloc(((size_t)pc->nkids + 1) * sizeof *kids);
		if (!kids) {
			st = osc_no_memory(P);
			break;
		}
		kids[0] = s;
		for (int32_t k = 0; k < pc->nkids; k++)
			if (P->piece[pc->kfirst + k].solid != NOTHING)
				kids[nk++] = P->piece[pc->kfirst + k].solid;
		if (nk > 1 && (st = vc_csg_n(P->scene, VC_DIFFERENCE, kids, nk,
		                             &s)) != VC_OK)
			st = osc_relay(P, st, nd);
		free(kids);
		P->piece[q].solid = s;
	}
	*out = st == VC_OK ? P->piece[base].solid : NOTHING;
	P->npiece = base;
	return st;
}

/* Whether the point q is inside the polygon of n points at p (crossing
 * number). */
static int inside(const double *p, int32_t n, const double *q)
{
	int in = 0;
	for (int32_t i = 0, j = n - 1; i < n; j = i++) {
		const double *a = p + 2 * i, *b = p + 2 * j;
		if ((a[1] > q[1]) != (b[1] > q[1])
		    && q[0] < (b[0] - a[0]) * (q[1] - a[1]) / (b[1] - a[1]) + a[0])
			in = !in;
	}
	return in;
}

/* A path: its points at P->pt + 2 off, how many paths of its group
 * hold it, and the group (a glyph of a text; paths of different groups
 * are united, not filled together; a group's paths are consecutive). */
typedef struct path {
	size_t off;
	int32_t n;
	int depth;
	vc_solid solid;
	int32_t group;
	int mid;  /* probed at its first side's middle, not its first point */
} path;

/* The point of path pa that the others' insides are tested at: its
 * first point, or where its loops may touch others' at their corners
 * (the loops of an outline), the middle of its first side, which no
 * other loop's side passes through. */
static void probe(const osc_parser *P, const path *pa, double q[2])
{
	const double *p = P->pt + 2 * pa->off;
	q[0] = pa->mid ? (p[0] + p[2]) / 2 : p[0];
	q[1] = pa->mid ? (p[1] + p[3]) / 2 : p[1];
}

/* Where the run of paths of path i's group, which starts at i, ends. */
static int32_t group_end(const path *pa, int32_t npath, int32_t i)
{
	int32_t e = i + 1;
	while (e < npath && pa[e].group == pa[i].group)
		e++;
	return e;
}

/* The region of npath paths (counter-clockwise, deduplicated, each
 * with area) filled even-odd within each group: the union of each path
 * at an even depth minus the paths of its group one deeper inside it. */
static vc_status region_solid(osc_parser *P, const osc_node *nd, path *pa,
                              int32_t npath, vc_solid *out)
{
	vc_status st = VC_OK;
	/* a group's paths come one after another: each path is compared
	 * with its own group's, from g0 to g1 */
	int32_t g0 = 0, g1 = 0;
	double q[2];
	for (int32_t i = 0; i < npath; i++) {
		if (i >= g1)
			g0 = i, g1 = group_end(pa, npath, i);
		pa[i].depth = 0;
		probe(P, &pa[i], q);
		for (int32_t j = g0; j < g1; j++)
			if (j != i && inside(P->pt + 2 * pa[j].off, pa[j].n, q))
				pa[i].depth++;
	}
	for (int32_t i = 0; i < npath && st == VC_OK; i++)
		st = path_solid(P, nd, pa[i].off, pa[i].n, pa[i].depth % 2, &pa[i].solid);
	vc_solid *kids = malloc(((size_t)npath + 1) * sizeof *kids);
	vc_solid *outer = malloc(((size_t)npath + 1) * sizeof *outer);
	size_t nouter = 0;
	if (st == VC_OK && (!kids || !outer))
		st = osc_no_memory(P);
	g0 = g1 = 0;
	for (int32_t i = 0; i < npath && st == VC_OK; i++) {
		if (i >= g1)
			g0 = i, g1 = group_end(pa, npath, i);
		if (pa[i].depth % 2 || pa[i].solid == NOTHING)
			continue;
		size_t nk = 0;
		kids[nk++] = pa[i].solid;
		for (int32_t j = g0; j < g1; j++) {
			probe(P, &pa[j], q);
			if (pa[j].depth == pa[i].depth + 1 && pa[j].solid != NOTHING
			    && inside(P->pt + 2 * pa[i].off, pa[i].n, q))
				kids[nk++] = pa[j].solid;
		}
		vc_solid s = kids[0];
		if (nk > 1 && (st = vc_csg_n(P->scene, VC_DIFFERENCE, kids, nk, &s)) != VC_OK)
			st = osc_relay(P, st, nd);
		outer[nouter++] = s;
	}
	*out = NOTHING;
	if (st == VC_OK && nouter == 1)
		*out = outer[0];
	else if (st == VC_OK && nouter > 1
	         && (st = vc_csg_n(P->scene, VC_UNION, outer, nouter, out)) != VC_OK)
		st = osc_relay(P, st, nd);
	free(kids);
	free(outer);
	return st;
}

/* The last path appended (from off to P->npt) deduplicated. */
static void dedupe_path(osc_parser *P, path *pa)
{
	pa->n = 0;
	if (P->npt > pa->off)  /* a path of no points may have no array */
		pa->n = dedupe(P->pt + 2 * pa->off, (int32_t)(P->npt - pa->off));
	P->npt = pa->off + (size_t)pa->n;
}

/* Path pa made counter-clockwise; false when it has no area. */
static int orient_path(osc_parser *P, path *pa)
{
	if (pa->n < 3)
		return 0;
	double *p = P->pt + 2 * pa->off;
	double ar = area2(p, pa->n);
	if (!(fabs(ar) > 0) || !isfinite(ar))
		return 0;
	if (ar < 0)
		reverse(p, pa->n);
	return 1;
}

/* The last path appended made ready: deduplicated, counter-clockwise;
 * false (and dropped) when it has no area. */
static int close_path(osc_parser *P, path *pa)
{
	dedupe_path(P, pa);
	if (!orient_path(P, pa)) {
		P->npt = pa->off;
		return 0;
	}
	return 1;
}

/* A side of a path for the crossing test: its ends in P->pt, its x
 * extent. */
typedef struct side {
	double x0, x1;
	size_t a, b;
} side;

static int by_x0(const void *u, const void *v)
{
	const side *p = u, *q = v;
	return (p->x0 > q->x0) - (p->x0 < q->x0);
}

/* Whether two of the npath paths' sides, of one path or of two, cross
 * at a point inside both (touching and running along each other are
 * not crossing): the even-odd fill of such paths is not the depth of
 * each path among the others.  Sides sorted by their least x, each
 * tested against those that start before it ends.  -1: no memory. */
static int paths_cross(const osc_parser *P, const path *pa, int32_t npath)
{
	size_t ns = 0;
	for (int32_t k = 0; k < npath; k++)
		ns += (size_t)pa[k].n;
	side *sd = malloc((ns + 1) * sizeof *sd);
	if (!sd)
		return -1;
	double ext = 0;
	ns = 0;
	for (int32_t k = 0; k < npath; k++)
		for (int32_t i = 0; i < pa[k].n; i++) {
			const size_t a = pa[k].off + (size_t)i;
			const size_t b = pa[k].off + (size_t)((i + 1) % pa[k].n);
			const double xa = P->pt[2 * a], xb = P->pt[2 * b];
			sd[ns++] = (side){ fmin(xa, xb), fmax(xa, xb), a, b };
			ext = fmax(ext, fmax(fabs(xa), fabs(P->pt[2 * a + 1])));
		}
	qsort(sd, ns, sizeof *sd, by_x0);
	const double eps = 1e-12 * ext * ext;
	int found = 0;
	for (size_t i = 0; i < ns && !found; i++)
		for (size_t j = i + 1; j < ns && sd[j].x0 <= sd[i].x1 && !found; j++) {
			const double *a = P->pt + 2 * sd[i].a, *b = P->pt + 2 * sd[i].b;
			const double *c = P->pt + 2 * sd[j].a, *d = P->pt + 2 * sd[j].b;
			const double o1 = cross(a, b, c), o2 = cross(a, b, d);
			const double o3 = cross(c, d, a), o4 = cross(c, d, b);
			found = ((o1 > eps && o2 < -eps) || (o1 < -eps && o2 > eps))
			     && ((o3 > eps && o4 < -eps) || (o3 < -eps && o4 > eps));
		}
	free(sd);
	return found;
}

/* The *got paths pa (appended at base) replaced by the loops bounding
 * their even-odd fill, as OpenSCAD fills a polygon() whatever comes
 * next (Clipper's union, even-odd, at the leaf): loops that do not
 * cross, though they may touch at corners. */
static vc_status outline_paths(osc_parser *P, const osc_node *nd, size_t base,
                               path **pa, int32_t *got)
{
	osc_region r, out;
	memset(&r, 0, sizeof r);
	memset(&out, 0, sizeof out);
	int ok = 1;
	for (int32_t k = 0; k < *got && ok; k++)
		ok = osc_region_add_loop(&r, P->pt + 2 * (*pa)[k].off, (*pa)[k].n);
	if (ok)
		ok = osc_region_bool(&r, 1, OSC_R_UNION, &out);  /* out freed if not 1 */
	osc_region_free(&r);
	if (ok < 0)
		return osc_refuse(P, (int32_t)(nd - P->node), "whose paths cross "
		                  "into an outline vecino cannot trace");
	path *np = ok ? malloc(((size_t)out.nloops + 1) * sizeof *np) : NULL;
	if (!np || !room(P, out.npt)) {
		free(np);
		osc_region_free(&out);
		return osc_no_memory(P);
	}
	/* the loops in the paths' place, already in the extrusion's frame */
	P->npt = base;
	const double *xy = out.xy;
	for (int32_t l = 0; l < out.nloops; xy += 2 * out.count[l++]) {
		np[l] = (path){ P->npt, out.count[l], 0, NOTHING, 0, 1 };
		memcpy(P->pt + 2 * P->npt, xy, 2 * (size_t)out.count[l] * sizeof *xy);
		P->npt += (size_t)out.count[l];
	}
	free(*pa);
	*pa = np;
	*got = out.nloops;
	osc_region_free(&out);
	return VC_OK;
}

/* The shape's result: solid s (NOTHING: none) with the box lo..hi of its
 * own frame. */
static void shape_result(osc_parser *P, vc_solid s, const double lo[2],
                         const double hi[2])
{
	const double l3[3] = { lo[0], lo[1], 0 }, h3[3] = { hi[0], hi[1], 0 };
	P->has = s != NOTHING || P->ghost;
	P->result = P->ghost ? NOTHING : s;
	osc_frame_box(P, l3, h3, &P->resbox);
	if (!P->has)
		osc_box_empty(&P->resbox);
}

/* A convex polygon of n points just appended at off, swept. */
static vc_status convex_result(osc_parser *P, const osc_node *nd, size_t off,
                               const double lo[2], const double hi[2])
{
	path pa = { off, 0, 0, NOTHING, 0, 0 };
	vc_solid s = NOTHING;
	vc_status st = VC_OK;
	if (!P->ghost && close_path(P, &pa))
		st = osc_sweep_convex(P, nd, P->pt + 2 * off, pa.n, 0, &s);
	P->npt = off;
	if (st == VC_OK)
		shape_result(P, s, lo, hi);
	return st;
}

/* circle(r = 1 | d): OpenSCAD's polygon where the facets rule or a
 * revolution wants it (a torus is its polygon revolved, in OpenSCAD
 * too), the true disc otherwise. */
static vc_status build_circle(osc_parser *P, const osc_node *nd)
{
	double r;
	vc_status st;
	if ((st = osc_get_radius(P, nd, &r)) != VC_OK)
		return st;
	int n;
	int poly = osc_polygonal(P, nd, r, &n) || P->ext.kind == K_ROTATE_EXTRUDE;
	double ext[4];
	osc_circle_extremes(n, ext);
	const double lo[2] = { r * ext[0], r * ext[2] }, hi[2] = { r * ext[1], r * ext[3] };
	if (!poly) {
		const double *w = osc_world(P);
		const double m[6] = { w[0], w[1], w[3], w[4], w[5], w[7] };
		vc_solid s = NOTHING;
		if (!P->ghost && (st = osc_sweep_disc(P, nd, r, m, &s)) != VC_OK)
			return st;
		shape_result(P, s, lo, hi);
		return VC_OK;
	}
	if (!room(P, (size_t)n))
		return osc_no_memory(P);
	const size_t off = P->npt;
	double *unit = malloc(2 * (size_t)n * sizeof *unit);
	if (!unit)
		return osc_no_memory(P);
	osc_circle_points(n, unit);
	for (int j = 0; j < n; j++)
		put(P, r * unit[2 * j], r * unit[2 * j + 1]);
	free(unit);
	return convex_result(P, nd, off, lo, hi);
}

NOINLINE vc_status osc_square_args(osc_parser *P, const osc_node *nd,
                                   double lo[2], double hi[2])
{
	int32_t v[OSC_MAXPARAM];
	double size[2] = { 1, 1 };
	int center = 0;
	vc_status st;
	if ((st = osc_bind(P, nd, &params_square, v)) != VC_OK
	    || (st = osc_get_bool(P, nd, "center", v[1], &center)) != VC_OK)
		return st;
	if ((st = osc_get_sizes(P, nd, v[0], 2, size,
	                        "'size' must be a number or [x, y]")) != VC_OK)
		return st;
	if (!(size[0] > 0 && size[1] > 0))
		return osc_error(P, VC_ERR_RANGE, nd->line, nd->col,
		                 "square: size must be > 0 on both axes");
	lo[0] = center ? -size[0] / 2 : 0, lo[1] = center ? -size[1] / 2 : 0;
	hi[0] = lo[0] + size[0], hi[1] = lo[1] + size[1];
	return VC_OK;
}

/* square(size = 1 | [x, y], center = false). */
static vc_status build_square(osc_parser *P, const osc_node *nd)
{
	double lo[2], hi[2];
	vc_status st;
	if ((st = osc_square_args(P, nd, lo, hi)) != VC_OK)
		return st;
	if (!room(P, 4))
		return osc_no_memory(P);
	const size_t off = P->npt;
	put(P, lo[0], lo[1]);
	put(P, hi[0], lo[1]);
	put(P, hi[0], hi[1]);
	put(P, lo[0], hi[1]);
	return convex_result(P, nd, off, lo, hi);
}

/* The point [x, y] at value e, into xy; false when it is not one. */
static int point_at(const osc_parser *P, int32_t e, double xy[2])
{
	return osc_get_numbers(P, e, 2, xy);
}

vc_status osc_path_index(osc_parser *P, const osc_node *nd, int32_t *ie,
                         int32_t npts, int32_t *j)
{
	const osc_value *x = &P->val[*ie];
	if (x->kind != V_NUMBER || !(x->num >= 0 && x->num < npts)
	    || x->num != floor(x->num))
		return osc_bad_value(P, VC_ERR_RANGE, *ie, nd,
		                     "a path index must be a point's");
	*j = (int32_t)x->num;
	*ie = x->next;
	return VC_OK;
}

/* polygon(points, paths = undef, convexity): one path through every
 * point, or each path of indices; filled even-odd. */
static vc_status build_polygon(osc_parser *P, const osc_node *nd)
{
	int32_t v[OSC_MAXPARAM];
	vc_status st;
	if ((st = osc_bind(P, nd, &params_polygon, v)) != VC_OK)
		return st;
	const osc_value *pv = v[0] >= 0 ? &P->val[v[0]] : NULL;
	if (!pv || pv->kind != V_VECTOR)
		return v[0] >= 0 ? osc_bad_value(P, VC_ERR_SYNTAX, v[0], nd,
		                                 "'points' must be a vector of [x, y]")
		                 : osc_error(P, VC_ERR_SYNTAX, nd->line, nd->col,
		                             "polygon: 'points' is missing");
	/* the points, and their box */
	double *xy = malloc(2 * ((size_t)pv->n + 1) * sizeof *xy);
	if (!xy)
		return osc_no_memory(P);
	double lo[2] = { HUGE_VAL, HUGE_VAL }, hi[2] = { -HUGE_VAL, -HUGE_VAL };
	int32_t e = pv->first;
	for (int32_t i = 0; i < pv->n; i++, e = P->val[e].next) {
		if (!point_at(P, e, xy + 2 * i)) {
			free(xy);
			return osc_bad_value(P, VC_ERR_SYNTAX, e, nd,
			                     "each point must be [x, y]");
		}
		for (int k = 0; k < 2; k++) {
			lo[k] = fmin(lo[k], xy[2 * i + k]);
			hi[k] = fmax(hi[k], xy[2 * i + k]);
		}
	}
	const osc_value *hv = v[1] >= 0 ? &P->val[v[1]] : NULL;
	const int32_t npath = hv ? hv->n : 1;
	path *pa = malloc(((size_t)npath + 1) * sizeof *pa);
	if (!pa || (hv && hv->kind != V_VECTOR)) {
		free(xy);
		free(pa);
		return pa ? osc_bad_value(P, VC_ERR_SYNTAX, v[1], nd,
		                          "'paths' must be a vector of index vectors")
		          : osc_no_memory(P);
	}
	int32_t got = 0;
	int32_t pe = hv ? hv->first : -1;
	const size_t base = P->npt;
	for (int32_t k = 0; k < npath && st == VC_OK; k++) {
		const osc_value *iv = hv ? &P->val[pe] : NULL;
		const int32_t n = iv ? iv->n : pv->n;
		if (iv && iv->kind != V_VECTOR) {
			st = osc_bad_value(P, VC_ERR_SYNTAX, pe, nd,
			                   "each path must be a vector of indices");
			break;
		}
		if (!room(P, (size_t)n)) {
			st = osc_no_memory(P);
			break;
		}
		pa[got].off = P->npt;
		pa[got].group = 0;
		pa[got].mid = 0;
		int32_t ie = iv ? iv->first : -1;
		for (int32_t i = 0; i < n; i++) {
			int32_t j = i;
			if (iv && (st = osc_path_index(P, nd, &ie, pv->n, &j)) != VC_OK)
				break;
			put(P, xy[2 * j], xy[2 * j + 1]);
		}
		if (st == VC_OK)
			dedupe_path(P, &pa[got++]);
		if (hv)
			pe = P->val[pe].next;
	}
	/* paths that cross: the outline of their even-odd fill instead;
	 * then those with area, filled */
	const int crossed = st == VC_OK ? paths_cross(P, pa, got) : 0;
	if (crossed < 0)
		st = osc_no_memory(P);
	else if (crossed)
		st = outline_paths(P, nd, base, &pa, &got);
	int32_t kept = 0;
	for (int32_t k = 0; k < got; k++)
		if (orient_path(P, &pa[k]))
			pa[kept++] = pa[k];
	got = kept;
	vc_solid s = NOTHING;
	if (st == VC_OK && got > 0 && !P->ghost)
		st = region_solid(P, nd, pa, got, &s);
	P->npt = base;
	free(xy);
	free(pa);
	if (st != VC_OK)
		return st;
	if (!(lo[0] <= hi[0]))
		lo[0] = lo[1] = hi[0] = hi[1] = 0;
	shape_result(P, got > 0 ? s : NOTHING, lo, hi);
	if (got == 0)
		P->has = 0, osc_box_empty(&P->resbox);
	return VC_OK;
}

/* Closed loops of points in the node's own 2D frame (count[k] points
 * each, one after the other in xy) as a shape filled even-odd, the
 * node's result; its box is lo..hi of that frame. */
vc_status osc_loops_shape(osc_parser *P, const osc_node *nd, const double *xy,
                          const int32_t *count, const int32_t *group,
                          int32_t nloops, const double lo[2], const double hi[2])
{
	path *pa = malloc(((size_t)nloops + 1) * sizeof *pa);
	if (!pa)
		return osc_no_memory(P);
	const size_t base = P->npt;
	int32_t got = 0;
	vc_status st = VC_OK;
	for (int32_t k = 0; k < nloops; k++) {
		if (!room(P, (size_t)count[k])) {
			st = osc_no_memory(P);
			break;
		}
		pa[got].off = P->npt;
		pa[got].group = group ? group[k] : 0;
		pa[got].mid = 0;
		for (int32_t i = 0; i < count[k]; i++, xy += 2)
			put(P, xy[0], xy[1]);
		got += close_path(P, &pa[got]);
	}
	vc_solid s = NOTHING;
	if (st == VC_OK && got > 0 && !P->ghost)
		st = region_solid(P, nd, pa, got, &s);
	P->npt = base;
	free(pa);
	if (st != VC_OK)
		return st;
	shape_result(P, got > 0 ? s : NOTHING, lo, hi);
	if (got == 0)
		P->has = 0, osc_box_empty(&P->resbox);
	return VC_OK;
}

vc_status osc_build_shape(osc_parser *P, int32_t ni)
{
	const osc_node *nd = &P->node[ni];
	switch (osc_construct(nd)) {
	case K_CIRCLE: return build_circle(P, nd);
	case K_SQUARE: return build_square(P, nd);
	case K_IMPORT: return osc_build_dxf(P, nd);
	case K_TEXT:   return osc_build_text(P, ni);
	case K_PROJECTION: return osc_build_projection(P, ni);
	default:       return build_polygon(P, nd);
	}
}
