/*
 * offset.c - offset() of any 2D shape, as OpenSCAD makes it: the union
 * of its children is an outline (region.c), and Clipper offsets that
 * outline.  Clipper's raw path runs along each side moved by delta,
 * joins the moved sides at a corner that turns away from the move (by
 * an arc of its steps, a mitre, or a square cut) and passes through the
 * corner itself where it turns towards it; the region it winds round
 * positively is the shape united with a strip along each side and each
 * join (delta > 0), or the shape less them (delta < 0).  That is what
 * is built here, from the same joins.  Circles are OpenSCAD's polygons
 * and round joins Clipper's steps whatever the facets rule: an outline
 * that is not one convex polygon has no exact solid otherwise.
 *
 * The subtree is walked without recursion: its nodes in post-order on
 * a list, then each made from the regions of its children on a stack.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

#define OFS_MAXSIDES 20000   /* sides of the pieces of one offset */

static const osc_params params_offset = { { "r", "delta", "chamfer" }, 1 };


/* A node of the walk, with the 2D map of its frame (x' = m0 x + m1 y +
 * m2, y' = m3 x + m4 y + m5) in the outermost offset's; kids: its
 * children on the list, after all of them. */
typedef struct wnode {
	int32_t ni;
	double m[6];
	int32_t kids;
	int done;            /* 0: to expand; 1: a branch, 2: a leaf, listed */
} wnode;

double osc_round_steps(int n, double d)
{
	const double pi = 3.14159265358979323846;
	/* cos(180 / n degrees) as OpenSCAD's cos_degrees folds it (a corner
	 * of 1.5 steps, $fn 6 at 90 degrees, turns on its last bit); the
	 * arc tolerance r (1 - cos), at most r / 4 */
	const double x = 180.0 / n;
	const double cx = x == 60 ? 0.5 : x > 45 ? sin((90.0 - x) * pi / 180.0)
	                : x == 45 ? sqrt(0.5) : x == 30 ? 0.86602540378443859659
	                : cos(x * pi / 180.0);
	const double tol = fmin(d * (1 - cx), d * 0.25);
	return pi / acos(1 - tol / d);
}

vc_status osc_offset_args(osc_parser *P, const osc_node *nd, double *d,
                             int *join, int *n)
{
	int32_t v[OSC_MAXPARAM];
	double r = 1, delta = 0;
	int chamfer = 0;
	vc_status st;
	if ((st = osc_bind(P, nd, &params_offset, v)) != VC_OK
	    || (st = osc_get_number(P, nd, "r", v[0], &r)) != VC_OK
	    || (st = osc_get_number(P, nd, "delta", v[1], &delta)) != VC_OK
	    || (st = osc_get_bool(P, nd, "chamfer", v[2], &chamfer)) != VC_OK)
		return st;
	const int round = v[0] >= 0 || v[1] < 0;
	*d = round ? r : delta;
	*join = round ? OSC_J_ROUND : chamfer ? OSC_J_SQUARE : OSC_J_MITER;
	*n = osc_fragments(P, nd, fabs(*d));
	if (!isfinite(*d))
		return osc_error(P, VC_ERR_RANGE, nd->line, nd->col,
		                 "offset: r and delta must be finite");
	return VC_OK;
}

static void map_point(const double m[6], const double p[2], double out[2])
{
	const double x = m[0] * p[0] + m[1] * p[1] + m[2];
	out[1] = m[3] * p[0] + m[4] * p[1] + m[5];
	out[0] = x;
}

/* A loop of n points, carried by m, appended to r. */
static int put_loop(osc_region *r, const double m[6], double *xy, int32_t n)
{
	for (int32_t i = 0; i < n; i++)
		map_point(m, xy + 2 * i, xy + 2 * i);
	return osc_region_add_loop(r, xy, n);
}

/* The outline of a region filled even-odd (one operand's union). */
static vc_status normalise(osc_parser *P, const osc_node *nd, osc_region *r)
{
	osc_region out;
	const int ok = osc_region_bool(r, 1, OSC_R_UNION, &out);
	osc_region_free(r);
	*r = out;
	if (ok == 0)
		return osc_no_memory(P);
	if (ok < 0)
		return osc_refuse(P, (int32_t)(nd - P->node), "of a shape whose "
		                  "outline vecino cannot trace");
	return VC_OK;
}

/* polygon(points, paths): its paths as loops. */
static vc_status polygon_loops(osc_parser *P, const osc_node *nd,
                               const double m[6], osc_region *r)
{
	int32_t v[OSC_MAXPARAM];
	vc_status st;
	if ((st = osc_bind(P, nd, &(const osc_params){ { "points", "paths",
	                   "convexity" }, 3 }, v)) != VC_OK)
		return st;
	const osc_value *pv = v[0] >= 0 ? &P->val[v[0]] : NULL;
	const osc_value *hv = v[1] >= 0 ? &P->val[v[1]] : NULL;
	if (!pv || pv->kind != V_VECTOR)
		return osc_error(P, VC_ERR_SYNTAX, nd->line, nd->col,
		                 "polygon: 'points' must be a vector of [x, y]");
	if (hv && hv->kind != V_VECTOR)
		return osc_bad_value(P, VC_ERR_SYNTAX, v[1], nd,
		                     "'paths' must be a vector of index vectors");
	double *xy = malloc(2 * ((size_t)pv->n + 1) * sizeof *xy);
	double *loop = malloc(2 * ((size_t)pv->n + 1) * sizeof *loop);
	if (!xy || !loop) {
		free(xy), free(loop);
		return osc_no_memory(P);
	}
	int32_t e = pv->first;
	for (int32_t i = 0; i < pv->n && st == VC_OK; i++, e = P->val[e].next)
		if (!osc_get_numbers(P, e, 2, xy + 2 * i))
			st = osc_bad_value(P, VC_ERR_SYNTAX, e, nd, "each point must be [x, y]");
	int32_t pe = hv ? hv->first : -1;
	for (int32_t k = 0; k < (hv ? hv->n : 1) && st == VC_OK; k++) {
		const osc_value *iv = hv ? &P->val[pe] : NULL;
		if (iv && iv->kind != V_VECTOR) {
			st = osc_bad_value(P, VC_ERR_SYNTAX, pe, nd,
			                   "each path must be a vector of indices");
			break;
		}
		int32_t n = 0, ie = iv ? iv->first : -1;
		for (int32_t i = 0; i < (iv ? iv->n : pv->n) && st == VC_OK; i++) {
			int32_t j = i;
			if (iv && (st = osc_path_index(P, nd, &ie, pv->n, &j)) != VC_OK)
				break;
			if (n < pv->n)
				loop[2 * n] = xy[2 * j], loop[2 * n + 1] = xy[2 * j + 1], n++;
		}
		if (st == VC_OK && n >= 3 && !put_loop(r, m, loop, n))
			st = osc_no_memory(P);
		if (hv)
			pe = P->val[pe].next;
	}
	free(xy), free(loop);
	/* filled even-odd even where the paths cross, as OpenSCAD fills a
	 * polygon() before offsetting it */
	return st == VC_OK ? normalise(P, nd, r) : st;
}

/* text(): each glyph's loops filled even-odd, the glyphs united. */
static vc_status text_loops(osc_parser *P, const osc_node *nd, const double m[6],
                            osc_region *r)
{
	double *xy;
	int32_t *count, *group;
	size_t nloop;
	vc_status st = osc_text_loops(P, (int32_t)(nd - P->node), &xy, &count, &group,
	                              &nloop);
	osc_region *g = st == VC_OK ? calloc(nloop + 1, sizeof *g) : NULL;
	if (st == VC_OK && !g)
		st = osc_no_memory(P);
	int32_t ng = 0;
	double *p = xy;
	for (size_t k = 0; k < nloop && st == VC_OK; p += 2 * count[k++]) {
		if (k > 0 && group[k] != group[k - 1] && (st = normalise(P, nd, &g[ng - 1])) != VC_OK)
			break;
		ng += k == 0 || group[k] != group[k - 1];
		if (!put_loop(&g[ng - 1], m, p, count[k]))
			st = osc_no_memory(P);
	}
	if (st == VC_OK && ng > 0)
		st = normalise(P, nd, &g[ng - 1]);
	int ok = 1;
	if (st == VC_OK && ng > 0)
		ok = osc_region_bool(g, ng, OSC_R_UNION, r);
	for (int32_t k = 0; g && k < ng; k++)
		osc_region_free(&g[k]);
	free(g), free(xy), free(count), free(group);
	if (st == VC_OK && ok == 0)
		return osc_no_memory(P);
	if (st == VC_OK && ok < 0)
		return osc_refuse(P, (int32_t)(nd - P->node), "of a shape whose "
		                  "outline vecino cannot trace");
	return st;
}

/* A leaf (square, circle, polygon, text) as its outline, carried by m. */
static vc_status leaf_loops(osc_parser *P, const osc_node *nd, const double m[6],
                            osc_region *r)
{
	double lo[2], hi[2], q[8], rad;
	vc_status st;
	switch (osc_construct(nd)) {
	case K_SQUARE:
		if ((st = osc_square_args(P, nd, lo, hi)) != VC_OK)
			return st;
		q[0] = lo[0], q[1] = lo[1], q[2] = hi[0], q[3] = lo[1];
		q[4] = hi[0], q[5] = hi[1], q[6] = lo[0], q[7] = hi[1];
		break;
	case K_CIRCLE: {
		if ((st = osc_get_radius(P, nd, &rad)) != VC_OK)
			return st;
		const int n = osc_fragments(P, nd, rad);
		if (n > OFS_MAXSIDES)
			return osc_refuse(P, (int32_t)(nd - P->node), "of a circle of more "
			                  "than " OSC_STR(OFS_MAXSIDES) " fragments");
		double *c = malloc(2 * (size_t)n * sizeof *c);
		if (!c)
			return osc_no_memory(P);
		osc_circle_points(n, c);
		for (int j = 0; j < 2 * n; j++)
			c[j] *= rad;
		const int ok = put_loop(r, m, c, n);
		free(c);
		return ok ? normalise(P, nd, r) : osc_no_memory(P);
	}
	case K_TEXT:
		return text_loops(P, nd, m, r);
	default:
		return polygon_loops(P, nd, m, r);
	}
	return put_loop(r, m, q, 4) ? normalise(P, nd, r) : osc_no_memory(P);
}

/* The convex hull of the loops of rs[0..n-1] as one loop into out. */
static vc_status hull_loops(osc_parser *P, const osc_region *rs, int32_t n,
                            osc_region *out)
{
	size_t np = 0;
	for (int32_t k = 0; k < n; k++)
		np += rs[k].npt;
	double *p = malloc(2 * (np + 1) * sizeof *p);
	int32_t *h = malloc((np + 1) * sizeof *h);
	double *q = malloc(2 * (np + 1) * sizeof *q);
	vc_status st = p && h && q ? VC_OK : osc_no_memory(P);
	np = 0;
	for (int32_t k = 0; k < n && st == VC_OK; k++)
		if (rs[k].npt > 0) {  /* an empty region may have no array */
			memcpy(p + 2 * np, rs[k].xy, 2 * rs[k].npt * sizeof *p);
			np += rs[k].npt;
		}
	memset(out, 0, sizeof *out);
	if (st == VC_OK) {
		const int32_t cnt = osc_dedupe_points(p, (int32_t)np, 2);
		const int32_t hn = osc_hull2d(p, cnt, h);
		for (int32_t i = 0; i < hn; i++)
			q[2 * i] = p[2 * h[i]], q[2 * i + 1] = p[2 * h[i] + 1];
		if (hn < 0 || (hn >= 3 && !osc_region_add_loop(out, q, hn)))
			st = osc_no_memory(P);
	}
	free(p), free(h), free(q);
	return st;
}

/* Appends to pieces the loop of n points. */
static int piece(osc_region **pieces, int32_t *npieces, size_t *size,
                 const double *xy, int32_t n)
{
	if (!lex_grow((void **)pieces, size, (size_t)*npieces + 1, sizeof **pieces))
		return 0;
	osc_region *r = &(*pieces)[(*npieces)++];
	memset(r, 0, sizeof *r);
	return osc_region_add_loop(r, xy, n);
}

/* Clipper's offset of the outline r (the region on the left of each
 * loop) by d with the join (n: fragments of a round one), into out. */
static vc_status offset_region(osc_parser *P, const osc_node *nd,
                               const osc_region *r, double d, int join, int n,
                               osc_region *out)
{
	const double pi = 3.14159265358979323846;
	memset(out, 0, sizeof *out);
	if (d == 0 || r->nloops == 0) {
		for (int32_t l = 0, o = 0; l < r->nloops; o += r->count[l++])
			if (!osc_region_add_loop(out, r->xy + 2 * o, r->count[l]))
				return osc_no_memory(P);
		return VC_OK;
	}
	const double steps = join == OSC_J_ROUND ? osc_round_steps(n, fabs(d)) : 0;
	if (steps > OFS_MAXSIDES || (double)r->npt * (steps / 2 + 5) > OFS_MAXSIDES)
		return osc_refuse(P, (int32_t)(nd - P->node), "of a shape whose offset "
		                  "has more than " OSC_STR(OFS_MAXSIDES) " sides");
	const double rot = 2 * pi / steps, per_rad = steps / (2 * pi);
	osc_region *pieces = NULL;
	int32_t npieces = 1;
	size_t size = 0;
	if (!lex_grow((void **)&pieces, &size, 1, sizeof *pieces))
		return osc_no_memory(P);
	pieces[0] = *r;  /* borrowed: not freed with the pieces */
	double *q = malloc(2 * ((size_t)(steps / 2) + 8) * sizeof *q);
	int ok = q != NULL;
	const double *xy = r->xy;
	for (int32_t l = 0; l < r->nloops && ok; xy += 2 * r->count[l++]) {
		const int32_t m = r->count[l];
		for (int32_t j = 0; j < m && ok; j++) {
			/* the side j - 1 (k) into corner j, the side j out of it */
			const double *v = xy + 2 * j, *vk = xy + 2 * ((j + m - 1) % m);
			const double *vj = xy + 2 * ((j + 1) % m);
			double nk[2] = { v[1] - vk[1], vk[0] - v[0] };
			double nj[2] = { vj[1] - v[1], v[0] - vj[0] };
			const double lk = hypot(nk[0], nk[1]), lj = hypot(nj[0], nj[1]);
			nk[0] /= lk, nk[1] /= lk, nj[0] /= lj, nj[1] /= lj;
			const double ek[2] = { v[0] + d * nk[0], v[1] + d * nk[1] };
			const double ej[2] = { v[0] + d * nj[0], v[1] + d * nj[1] };
			const double strip[8] = { v[0], v[1], vj[0], vj[1], vj[0] + d * nj[0],
			                          vj[1] + d * nj[1], ej[0], ej[1] };
			ok = piece(&pieces, &npieces, &size, strip, 4);
			const double sa = nk[0] * nj[1] - nj[0] * nk[1];
			const double ca = nk[0] * nj[0] + nk[1] * nj[1];
			if (!ok || !(sa * d > 0) || fabs(sa) < 1e-12)
				continue;  /* no join: the path passes through v */
			int32_t c = 0;
			q[2 * c] = v[0], q[2 * c + 1] = v[1], c++;
			const double a = atan2(sa, ca);
			if (join == OSC_J_MITER && 1 + ca >= 2e-12) {
				const double f = d / (1 + ca);
				q[2 * c] = ek[0], q[2 * c + 1] = ek[1], c++;
				q[2 * c] = v[0] + f * (nk[0] + nj[0]);
				q[2 * c + 1] = v[1] + f * (nk[1] + nj[1]), c++;
			} else if (join != OSC_J_ROUND) {
				const double dx = tan(a / 4);
				q[2 * c] = ek[0], q[2 * c + 1] = ek[1], c++;
				q[2 * c] = v[0] + d * (nk[0] - nk[1] * dx);
				q[2 * c + 1] = v[1] + d * (nk[1] + nk[0] * dx), c++;
				q[2 * c] = v[0] + d * (nj[0] + nj[1] * dx);
				q[2 * c + 1] = v[1] + d * (nj[1] - nj[0] * dx), c++;
			} else {
				/* Clipper's steps: the normal of side k turned towards
				 * that of side j by whole steps */
				const int k = (int)fmax(round(per_rad * fabs(a)), 1);
				const double sr = d > 0 ? sin(rot) : -sin(rot), cr = cos(rot);
				double x = nk[0], y = nk[1];
				for (int t = 0; t < k && t < (int)(steps / 2) + 4; t++) {
					q[2 * c] = v[0] + d * x, q[2 * c + 1] = v[1] + d * y, c++;
					const double x2 = x;
					x = x * cr - sr * y;
					y = x2 * sr + y * cr;
				}
			}
			q[2 * c] = ej[0], q[2 * c + 1] = ej[1], c++;
			ok = piece(&pieces, &npieces, &size, q, c);
		}
	}
	int got = ok;
	if (ok)
		got = osc_region_bool(pieces, npieces, d > 0 ? OSC_R_UNION : OSC_R_DIFF, out);
	for (int32_t k = 1; k < npieces; k++)
		osc_region_free(&pieces[k]);
	free(pieces);
	free(q);
	if (got == 0)
		return osc_no_memory(P);
	if (got < 0)
		return osc_refuse(P, (int32_t)(nd - P->node), "of a shape whose offset's "
		                  "outline vecino cannot trace");
	return VC_OK;
}

/* Node nd's region from its nk children's (rs), into out. */
static vc_status combine(osc_parser *P, const wnode *w, osc_region *rs,
                         int32_t nk, osc_region *out)
{
	const osc_node *nd = &P->node[w->ni];
	const int kind = osc_construct(nd);
	memset(out, 0, sizeof *out);
	if (kind == K_HULL)
		return hull_loops(P, rs, nk, out);
	if (nk == 0)
		return VC_OK;
	if (nk == 1 && kind != K_OFFSET) {
		*out = rs[0];
		memset(&rs[0], 0, sizeof rs[0]);
		return VC_OK;
	}
	osc_region u;
	int ok = 1;
	memset(&u, 0, sizeof u);
	if (kind == K_DIFFERENCE || kind == K_INTERSECTION)
		ok = osc_region_bool(rs, nk, kind == K_DIFFERENCE ? OSC_R_DIFF : OSC_R_INTER,
		                     out);
	else if (nk > 1)
		ok = osc_region_bool(rs, nk, OSC_R_UNION, kind == K_OFFSET ? &u : out);
	else
		u = rs[0], memset(&rs[0], 0, sizeof rs[0]);
	if (ok == 0)
		return osc_no_memory(P);
	if (ok < 0)
		return osc_refuse(P, w->ni, "of a shape whose outline vecino cannot trace");
	if (kind != K_OFFSET)
		return VC_OK;  /* and the root of a measure */
	/* a nested offset, in its own frame, then carried by its map */
	double d;
	int join, n;
	vc_status st = osc_offset_args(P, nd, &d, &join, &n);
	if (st == VC_OK)
		st = offset_region(P, nd, &u, d, join, n, out);
	osc_region_free(&u);
	for (size_t i = 0; st == VC_OK && i < out->npt; i++)
		map_point(w->m, out->xy + 2 * i, out->xy + 2 * i);
	return st;
}

/* The regions of node ni's subtree: its children's, on the post-order
 * list, then each node's from the stack.  *out: the union of ni's
 * children offset by ni's own arguments. */
static vc_status walk(osc_parser *P, int32_t ni, osc_region *out)
{
	wnode *list = NULL, *stack = NULL;
	size_t nlist = 0, listsize = 0, nstack = 0, stacksize = 0;
	osc_region *val = NULL;
	size_t nval = 0, valsize = 0;
	vc_status st = VC_OK;
	int refused = 0;
	memset(out, 0, sizeof *out);
	if (!lex_grow((void **)&stack, &stacksize, 1, sizeof *stack))
		return osc_no_memory(P);
	stack[nstack++] = (wnode){ ni, { 1, 0, 0, 0, 1, 0 }, 0, 0 };
	while (nstack > 0 && st == VC_OK) {
		wnode w = stack[--nstack];
		const osc_node *nd = &P->node[w.ni];
		const int kind = osc_construct(nd);
		if (w.done) {
			if (!lex_grow((void **)&list, &listsize, nlist + 1, sizeof *list)) {
				st = osc_no_memory(P);
				break;
			}
			list[nlist++] = w;
			continue;
		}
		int branch = 0;
		double cm[6];
		memcpy(cm, w.m, sizeof cm);
		switch (w.ni == ni ? K_UNION : kind) {  /* the root: its children */
		case K_SQUARE: case K_CIRCLE: case K_POLYGON: case K_TEXT:
			break;
		case K_MULTMATRIX: {
			double mm[12];
			if ((st = osc_get_matrix(P, nd, mm)) != VC_OK)
				break;
			const double a[6] = { mm[0], mm[1], mm[3], mm[4], mm[5], mm[7] };
			for (int i = 0; i < 2; i++)
				for (int j = 0; j < 3; j++)
					cm[3 * i + j] = w.m[3 * i] * a[j] + w.m[3 * i + 1] * a[3 + j]
					              + (j == 2 ? w.m[3 * i + 2] : 0);
			branch = 1;
			break;
		}
		case K_OFFSET:  /* nested: in its own frame */
			cm[0] = 1, cm[1] = 0, cm[2] = 0, cm[3] = 0, cm[4] = 1, cm[5] = 0;
			branch = 1;
			break;
		case K_UNION: case K_COLOR: case K_RENDER: case K_DIFFERENCE:
		case K_INTERSECTION: case K_HULL:
			branch = 1;
			break;
		default:
			st = osc_refuse(P, ni, "of a construct other than 2D shapes, "
			                "text, booleans, moves, hulls, offsets");
			refused = 1;
			break;
		}
		if (st != VC_OK || refused)
			break;
		w.done = branch ? 1 : 2;
		w.kids = 0;
		size_t at = nstack;
		if (!lex_grow((void **)&stack, &stacksize, nstack + 1, sizeof *stack)) {
			st = osc_no_memory(P);
			break;
		}
		stack[nstack++] = w;
		if (!branch)
			continue;
		/* the children, the first on top */
		for (int32_t ci = nd->child; ci >= 0; ci = P->node[ci].next)
			if (!(P->node[ci].mods & (MOD_DISABLE | MOD_BACKGROUND)))
				stack[at].kids++;
		if (!lex_grow((void **)&stack, &stacksize, nstack + (size_t)stack[at].kids,
		              sizeof *stack)) {
			st = osc_no_memory(P);
			break;
		}
		nstack += (size_t)stack[at].kids;
		size_t pos = nstack;
		for (int32_t ci = nd->child; ci >= 0; ci = P->node[ci].next)
			if (!(P->node[ci].mods & (MOD_DISABLE | MOD_BACKGROUND))) {
				wnode c = { ci, { 0 }, 0, 0 };
				memcpy(c.m, cm, sizeof cm);
				stack[--pos] = c;
			}
	}
	for (size_t i = 0; i < nlist && st == VC_OK && !refused; i++) {
		const wnode *w = &list[i];
		const osc_node *nd = &P->node[w->ni];
		osc_region r;
		memset(&r, 0, sizeof r);
		if (w->done == 2)
			st = leaf_loops(P, nd, w->m, &r);
		else
			st = combine(P, w, val + nval - w->kids, w->kids, &r);
		for (int32_t k = 0; k < w->kids; k++)
			osc_region_free(&val[--nval]);
		if (st == VC_OK && !lex_grow((void **)&val, &valsize, nval + 1, sizeof *val))
			st = osc_no_memory(P);
		if (st != VC_OK) {
			osc_region_free(&r);
			break;
		}
		val[nval++] = r;
	}
	if (st == VC_OK && nval == 1)
		*out = val[0], nval = 0;
	while (nval > 0)
		osc_region_free(&val[--nval]);
	free(val), free(list), free(stack);
	return st;
}

vc_status osc_outline_reach(osc_parser *P, int32_t ni, const double s[2],
                            double *d2, int *known)
{
	osc_region r;
	const int64_t quiet = P->quiet_refusals;
	P->ghost++;
	vc_status st = walk(P, ni, &r);
	P->ghost--;
	if (st != VC_OK && st != VC_ERR_NOMEM) {
		/* a child's error, not recorded here: its build reports it */
		osc_region_free(&r);
		*known = 1, *d2 = 0;
		return VC_OK;
	}
	*known = st == VC_OK && P->quiet_refusals == quiet;
	*d2 = 0;
	for (size_t i = 0; i < r.npt; i++) {
		const double dx = (1 - s[0]) * r.xy[2 * i], dy = (1 - s[1]) * r.xy[2 * i + 1];
		*d2 = fmax(*d2, dx * dx + dy * dy);
	}
	osc_region_free(&r);
	return st;
}

vc_status osc_build_offset(osc_parser *P, int32_t ni)
{
	const osc_node *nd = &P->node[ni];
	osc_region r;
	const size_t nref = P->nrefused;
	P->has = 0;
	P->result = NOTHING;
	osc_box_empty(&P->resbox);
	vc_status st = walk(P, ni, &r);
	if (st != VC_OK || P->nrefused != nref) {
		osc_region_free(&r);
		return st;
	}
	double lo[2] = { HUGE_VAL, HUGE_VAL }, hi[2] = { -HUGE_VAL, -HUGE_VAL };
	for (size_t i = 0; i < r.npt; i++)
		for (int k = 0; k < 2; k++)
			lo[k] = fmin(lo[k], r.xy[2 * i + k]), hi[k] = fmax(hi[k], r.xy[2 * i + k]);
	if (r.nloops > 0)
		st = osc_loops_shape(P, nd, r.xy, r.count, NULL, r.nloops, lo, hi);
	osc_region_free(&r);
	return st;
}
