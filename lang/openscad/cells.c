/*
 * cells.c - a closed mesh that is not convex, exactly, as a union of
 * convex cells: a binary space partition by the planes of its faces
 * (each node splits the faces left in its cell by one of their planes;
 * a side with no face left is wholly inside the mesh, behind the
 * faces, or wholly outside, in front of them).  Each inside cell is the
 * intersection of the half-spaces of the planes that bound it, within
 * its box; cells that share a plane meet flush, which the core merges.
 *
 * The cells are carried as convex polytopes, cut face by face at each
 * split, for their boxes (the envelopes that prune the rays) and for the
 * planes that really bound them: a plane of the path that leaves no face
 * on the cell adds nothing and is left out.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

/* A convex polytope: faces of count[i] points each, v holding them in
 * turn; tag[i], the plane a face lies on (-1: the mesh's box). */
typedef struct cell {
	double *v; size_t nv, vsize;
	int32_t *count, *tag; size_t nf, fsize, tsize;
} cell;

typedef struct bsp {
	osc_parser *P;
	const osc_node *nd;
	double eps;
	double *pl; size_t npl;         /* planes n . x <= d: nx ny nz d */
	double *v; size_t nv, vsize;    /* the pieces' points, x y z */
	int32_t *pc; size_t npc, pcsize;/* pieces: first point, count, plane */
	int8_t *side; size_t sidesize;  /* the path: each plane's side, 0: none */
	uint32_t *mark;                 /* a plane seen on the cell, by stamp */
	uint32_t stamp;
	vc_solid *cell; size_t ncell, cellsize;
	size_t halfspaces;              /* what the cells cost so far */
	int full;                       /* the budget is spent */
	vc_status st;
} bsp;

static double side_of(const double *pl, const double *x)
{
	return pl[0] * x[0] + pl[1] * x[1] + pl[2] * x[2] - pl[3];
}

static int cell_face(cell *c, const double *pts, int32_t k, int32_t tag)
{
	if (!lex_grow((void **)&c->v, &c->vsize, 3 * (c->nv + (size_t)k), sizeof *c->v)
	    || !lex_grow((void **)&c->count, &c->fsize, c->nf + 1, sizeof *c->count)
	    || !lex_grow((void **)&c->tag, &c->tsize, c->nf + 1, sizeof *c->tag))
		return 0;
	memcpy(c->v + 3 * c->nv, pts, 3 * (size_t)k * sizeof *pts);
	c->nv += (size_t)k;
	c->count[c->nf] = k;
	c->tag[c->nf++] = tag;
	return 1;
}

static void cell_free(cell *c)
{
	free(c->v);
	free(c->count);
	free(c->tag);
	memset(c, 0, sizeof *c);
}

/* The points on the cut, in order about their centre, as a face. */
static int cap(cell *c, double *pts, int32_t k, const double *pl, int32_t tag,
               double eps)
{
	double o[3] = { 0, 0, 0 }, u[3], w[3];
	for (int32_t i = 0; i < k; i++)
		for (int a = 0; a < 3; a++)
			o[a] += pts[3 * i + a] / k;
	/* u, w: a basis of the plane */
	const int ax = fabs(pl[0]) < 0.6 ? 0 : fabs(pl[1]) < 0.6 ? 1 : 2;
	double e[3] = { 0, 0, 0 };
	e[ax] = 1;
	u[0] = pl[1] * e[2] - pl[2] * e[1];
	u[1] = pl[2] * e[0] - pl[0] * e[2];
	u[2] = pl[0] * e[1] - pl[1] * e[0];
	const double ul = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
	for (int a = 0; a < 3; a++)
		u[a] /= ul;
	w[0] = pl[1] * u[2] - pl[2] * u[1];
	w[1] = pl[2] * u[0] - pl[0] * u[2];
	w[2] = pl[0] * u[1] - pl[1] * u[0];
	/* insertion sort by angle: caps have few points */
	double *ang = malloc((size_t)k * sizeof *ang);
	if (!ang)
		return 0;
	for (int32_t i = 0; i < k; i++) {
		const double *x = pts + 3 * i;
		ang[i] = atan2((x[0] - o[0]) * w[0] + (x[1] - o[1]) * w[1] + (x[2] - o[2]) * w[2],
		               (x[0] - o[0]) * u[0] + (x[1] - o[1]) * u[1] + (x[2] - o[2]) * u[2]);
	}
	for (int32_t i = 1; i < k; i++)
		for (int32_t j = i; j > 0 && ang[j - 1] > ang[j]; j--) {
			double t = ang[j];
			ang[j] = ang[j - 1], ang[j - 1] = t;
			for (int a = 0; a < 3; a++)
				t = pts[3 * j + a], pts[3 * j + a] = pts[3 * j - 3 + a], pts[3 * j - 3 + a] = t;
		}
	free(ang);
	int32_t m = 0;  /* the repeats dropped: each cut point comes twice */
	for (int32_t i = 0; i < k; i++) {
		const double *x = pts + 3 * i;
		if (m > 0 && fabs(x[0] - pts[3 * m - 3]) <= eps && fabs(x[1] - pts[3 * m - 2]) <= eps
		    && fabs(x[2] - pts[3 * m - 1]) <= eps)
			continue;
		memmove(pts + 3 * m, x, 3 * sizeof *x);
		m++;
	}
	while (m > 1 && fabs(pts[0] - pts[3 * m - 3]) <= eps && fabs(pts[1] - pts[3 * m - 2]) <= eps
	       && fabs(pts[2] - pts[3 * m - 1]) <= eps)
		m--;
	return m < 3 || cell_face(c, pts, m, tag);
}

/* The convex polygon x of k points split by plane pl into its part
 * behind (pb, *nb points) and in front (pf, *nf); the points it has on
 * the plane are appended to cut (if given). */
static void clip(const double *pl, double eps, const double *x, int32_t k,
                 double *pb, int32_t *nb, double *pf, int32_t *nf,
                 double *cut, int32_t *ncut)
{
	*nb = *nf = 0;
	for (int32_t j = 0; j < k; j++) {
		const double *a = x + 3 * j, *e = x + 3 * ((j + 1) % k);
		double sa = side_of(pl, a), se = side_of(pl, e);
		sa = fabs(sa) <= eps ? 0 : sa, se = fabs(se) <= eps ? 0 : se;
		if (sa <= 0)
			memcpy(pb + 3 * (*nb)++, a, 3 * sizeof *a);
		if (sa >= 0)
			memcpy(pf + 3 * (*nf)++, a, 3 * sizeof *a);
		if (sa == 0 && cut)
			memcpy(cut + 3 * (*ncut)++, a, 3 * sizeof *a);
		if ((sa < 0 && se > 0) || (sa > 0 && se < 0)) {
			const double t = sa / (sa - se);
			for (int d = 0; d < 3; d++)
				pb[3 * *nb + d] = pf[3 * *nf + d] = a[d] + t * (e[d] - a[d]);
			if (cut)
				memcpy(cut + 3 * (*ncut)++, pb + 3 * *nb, 3 * sizeof *pb);
			(*nb)++, (*nf)++;
		}
	}
}

/* Cell c cut by plane p into its parts behind (b) and in front (f);
 * a part that would be empty is left with no faces.  0: no memory. */
static int split_cell(const bsp *B, const cell *c, int32_t p, cell *b, cell *f)
{
	const double *pl = B->pl + 4 * p;
	double lo = HUGE_VAL, hi = -HUGE_VAL;
	for (size_t i = 0; i < c->nv; i++) {
		const double s = side_of(pl, c->v + 3 * i);
		lo = fmin(lo, s), hi = fmax(hi, s);
	}
	if (hi <= B->eps || lo >= -B->eps) {  /* all on one side */
		cell *to = hi <= B->eps ? b : f;
		for (size_t i = 0, at = 0; i < c->nf; at += (size_t)c->count[i++])
			if (!cell_face(to, c->v + 3 * at, c->count[i], c->tag[i]))
				return 0;
		return 1;
	}
	size_t most = 0;
	for (size_t i = 0; i < c->nf; i++)
		most = most > (size_t)c->count[i] ? most : (size_t)c->count[i];
	double *pb = malloc(3 * (most + 2) * sizeof *pb);
	double *pf = malloc(3 * (most + 2) * sizeof *pf);
	double *cut = malloc(3 * (2 * c->nf + 1) * sizeof *cut);
	int ok = pb && pf && cut;
	int32_t ncut = 0;
	for (size_t i = 0, at = 0; i < c->nf && ok; at += (size_t)c->count[i++]) {
		int32_t nb, nfr;
		clip(pl, B->eps, c->v + 3 * at, c->count[i], pb, &nb, pf, &nfr, cut, &ncut);
		if (nb >= 3)
			ok = cell_face(b, pb, nb, c->tag[i]);
		if (ok && nfr >= 3)
			ok = cell_face(f, pf, nfr, c->tag[i]);
	}
	if (ok && ncut >= 3) {
		double *cb = malloc(3 * (size_t)ncut * sizeof *cb);
		ok = cb != NULL;
		if (ok) {
			memcpy(cb, cut, 3 * (size_t)ncut * sizeof *cb);
			ok = cap(b, cut, ncut, pl, p, B->eps) && cap(f, cb, ncut, pl, p, B->eps);
		}
		free(cb);
	}
	free(pb);
	free(pf);
	free(cut);
	return ok;
}

/* An inside cell: the half-spaces of the path's planes it has faces on,
 * within its box. */
static void emit(bsp *B, const cell *c)
{
	if (c->nf < 4 || B->st != VC_OK)
		return;
	double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
	for (size_t i = 0; i < c->nv; i++)
		for (int a = 0; a < 3; a++)
			lo[a] = fmin(lo[a], c->v[3 * i + a]), hi[a] = fmax(hi[a], c->v[3 * i + a]);
	for (int a = 0; a < 3; a++)
		if (!(hi[a] - lo[a] > B->eps))
			return;  /* a sliver of rounding */
	B->stamp++;
	size_t nk = 1;
	for (size_t i = 0; i < c->nf; i++)
		if (c->tag[i] >= 0 && B->mark[c->tag[i]] != B->stamp)
			B->mark[c->tag[i]] = B->stamp, nk++;
	B->halfspaces += nk;
	if (B->halfspaces > OSC_MAXCELLS) {
		B->full = 1;
		return;
	}
	vc_solid *kids = malloc(nk * sizeof *kids);
	if (!kids) {
		B->st = osc_no_memory(B->P);
		return;
	}
	vc_status st = vc_box(B->P->scene, lo, hi, &kids[0]);
	size_t k = 1;
	B->stamp++;
	for (size_t i = 0; i < c->nf && st == VC_OK; i++) {
		const int32_t t = c->tag[i];
		if (t < 0 || B->mark[t] == B->stamp)
			continue;
		B->mark[t] = B->stamp;
		const double *pl = B->pl + 4 * t, s = B->side[t];
		const double n[3] = { s * pl[0], s * pl[1], s * pl[2] };
		st = vc_halfspace(B->P->scene, n, s * pl[3], &kids[k++]);
	}
	vc_solid out;
	if (st == VC_OK)
		st = vc_csg_n(B->P->scene, VC_INTERSECTION, kids, k, &out);
	free(kids);
	if (st == VC_OK && !lex_grow((void **)&B->cell, &B->cellsize, B->ncell + 1,
	                             sizeof *B->cell))
		st = VC_ERR_NOMEM;
	if (st == VC_OK)
		B->cell[B->ncell++] = out;
	else
		B->st = osc_relay(B->P, st, B->nd);
}

/* Where piece i lies against plane p: -1 behind, 1 in front, 0 on it,
 * 2 across. */
static int classify(const bsp *B, int32_t i, int32_t p)
{
	const int32_t *g = B->pc + 3 * i;
	int back = 0, front = 0;
	for (int32_t j = 0; j < g[1]; j++) {
		const double s = side_of(B->pl + 4 * p, B->v + 3 * ((size_t)g[0] + (size_t)j));
		back |= s < -B->eps, front |= s > B->eps;
	}
	return back && front ? 2 : back ? -1 : front ? 1 : 0;
}

/* A new piece of plane p from k points. */
static int32_t piece(bsp *B, const double *pts, int32_t k, int32_t p)
{
	if (!lex_grow((void **)&B->v, &B->vsize, 3 * (B->nv + (size_t)k), sizeof *B->v)
	    || !lex_grow((void **)&B->pc, &B->pcsize, 3 * (B->npc + 1), sizeof *B->pc))
		return -1;
	memcpy(B->v + 3 * B->nv, pts, 3 * (size_t)k * sizeof *pts);
	int32_t *g = B->pc + 3 * B->npc;
	g[0] = (int32_t)B->nv, g[1] = k, g[2] = p;
	B->nv += (size_t)k;
	return (int32_t)B->npc++;
}

/* The splitter among the pieces: the plane that cuts fewest and
 * balances best, tried on a sample of them. */
static int32_t choose(const bsp *B, const int32_t *list, size_t n)
{
	const size_t step = n > 24 ? n / 24 : 1;
	int32_t best = B->pc[3 * list[0] + 2];
	double score = HUGE_VAL;
	for (size_t c = 0; c < n; c += step) {
		const int32_t p = B->pc[3 * list[c] + 2];
		size_t cuts = 0, nb = 0, nf = 0;
		for (size_t i = 0; i < n; i++) {
			const int w = classify(B, list[i], p);
			cuts += w == 2, nb += w == -1, nf += w == 1;
		}
		const double s = 4.0 * (double)cuts + fabs((double)nb - (double)nf);
		if (s < score)
			score = s, best = p;
	}
	return best;
}

/* The partition of the pieces in list within cell c. */
static void build(bsp *B, const int32_t *list, size_t n, const cell *c,
                  int depth)
{
	if (B->st != VC_OK || B->full)
		return;
	if (depth > OSC_MAXCELLDEPTH) {  /* a path that long costs too much */
		B->full = 1;
		return;
	}
	const int32_t p = choose(B, list, n);
	int32_t *lb = malloc(2 * n * sizeof *lb), *lf = lb + n;
	size_t nb = 0, nf = 0;
	double *tmp = NULL;
	size_t tmpsize = 0;
	cell cb, cf;
	memset(&cb, 0, sizeof cb);
	memset(&cf, 0, sizeof cf);
	if (!lb)
		goto nomem;
	for (size_t i = 0; i < n; i++) {
		const int w = classify(B, list[i], p);
		if (w == -1)
			lb[nb++] = list[i];
		else if (w == 1)
			lf[nf++] = list[i];
		else if (w == 2) {  /* the piece cut in two, as a cell's face */
			const int32_t g0 = B->pc[3 * list[i]], k = B->pc[3 * list[i] + 1];
			const int32_t q = B->pc[3 * list[i] + 2];
			if (!lex_grow((void **)&tmp, &tmpsize, 6 * ((size_t)k + 2), sizeof *tmp))
				goto nomem;
			double *bk = tmp, *fr = tmp + 3 * ((size_t)k + 2);
			int32_t kb, kf;
			clip(B->pl + 4 * p, B->eps, B->v + 3 * (size_t)g0, k, bk, &kb, fr, &kf,
			     NULL, NULL);
			/* piece() may move B->v: bk and fr are in tmp */
			const int32_t ib = kb >= 3 ? piece(B, bk, kb, q) : -2;
			const int32_t jf = kf >= 3 ? piece(B, fr, kf, q) : -2;
			if (ib == -1 || jf == -1)
				goto nomem;
			if (ib >= 0)
				lb[nb++] = ib;
			if (jf >= 0)
				lf[nf++] = jf;
		}
	}
	if (B->npc > OSC_MAXCELLS * 4) {
		B->full = 1;
		goto out;
	}
	if (!split_cell(B, c, p, &cb, &cf))
		goto nomem;
	B->side[p] = 1;
	if (nb == 0)
		emit(B, &cb);
	else
		build(B, lb, nb, &cb, depth + 1);
	B->side[p] = -1;
	if (nf > 0)
		build(B, lf, nf, &cf, depth + 1);
	B->side[p] = 0;
	goto out;
nomem:
	B->st = osc_no_memory(B->P);
out:
	free(lb);
	free(tmp);
	cell_free(&cb);
	cell_free(&cf);
}

/* The welded mesh's np points and its outward flat convex faces (nf
 * ints: count, then indices) as a union of convex cells; *big when it
 * would take more than OSC_MAXCELLS half-spaces. */
vc_status osc_mesh_cells(osc_parser *P, const osc_node *nd, const double *p,
                         size_t np, const int32_t *f, size_t nf, vc_solid *out,
                         int *big)
{
	bsp B;
	memset(&B, 0, sizeof B);
	B.P = P, B.nd = nd, B.st = VC_OK;
	*out = NOTHING, *big = 0;
	double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
	double ext = 1;
	for (size_t i = 0; i < np; i++)
		for (int a = 0; a < 3; a++) {
			lo[a] = fmin(lo[a], p[3 * i + a]), hi[a] = fmax(hi[a], p[3 * i + a]);
			ext = fmax(ext, fabs(p[3 * i + a]));
		}
	B.eps = 1e-9 * ext;
	size_t nface = 0;
	for (size_t i = 0; i < nf; i += 1 + (size_t)f[i])
		nface++;
	B.pl = malloc((nface ? nface : 1) * 4 * sizeof *B.pl);
	B.side = calloc(nface ? nface : 1, sizeof *B.side);
	B.mark = calloc(nface ? nface : 1, sizeof *B.mark);
	int32_t *list = malloc((nface ? nface : 1) * sizeof *list);
	cell box;
	memset(&box, 0, sizeof box);
	vc_status st = VC_OK;
	if (!B.pl || !B.side || !B.mark || !list) {
		st = osc_no_memory(P);
		goto done;
	}
	/* each face's plane, and the face as the first pieces */
	for (size_t i = 0, k = 0; i < nf; i += 1 + (size_t)f[i], k++) {
		const int32_t c = f[i], *idx = f + i + 1;
		double n[3], d = 0;
		osc_newell(p, idx, c, n);
		const double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
		for (int32_t j = 0; j < c; j++)
			d += (n[0] * p[3 * idx[j]] + n[1] * p[3 * idx[j] + 1]
			      + n[2] * p[3 * idx[j] + 2]) / len / c;
		double *pl = B.pl + 4 * k;
		pl[0] = n[0] / len, pl[1] = n[1] / len, pl[2] = n[2] / len, pl[3] = d;
		double *pts = malloc(3 * (size_t)c * sizeof *pts);
		if (!pts) {
			st = osc_no_memory(P);
			goto done;
		}
		for (int32_t j = 0; j < c; j++)
			memcpy(pts + 3 * j, p + 3 * idx[j], 3 * sizeof *pts);
		const int32_t g = piece(&B, pts, c, (int32_t)k);
		free(pts);
		if (g < 0) {
			st = osc_no_memory(P);
			goto done;
		}
		list[k] = g;
	}
	B.npl = nface;
	/* the first cell: the mesh's box */
	for (int a = 0; a < 3 && st == VC_OK; a++)
		for (int s = 0; s < 2; s++) {
			const int b = (a + 1) % 3, c = (a + 2) % 3;
			double q[12];
			const double x = s ? hi[a] : lo[a];
			const double ub[4] = { lo[b], hi[b], hi[b], lo[b] };
			const double uc[4] = { lo[c], lo[c], hi[c], hi[c] };
			for (int j = 0; j < 4; j++)
				q[3 * j + a] = x, q[3 * j + b] = ub[j], q[3 * j + c] = uc[j];
			if (!cell_face(&box, q, 4, -1))
				st = osc_no_memory(P);
		}
	if (st == VC_OK) {
		build(&B, list, nface, &box, 0);
		st = B.st;
	}
	if (st == VC_OK && B.full)
		*big = 1;
	else if (st == VC_OK && B.ncell == 1)
		*out = B.cell[0];
	else if (st == VC_OK && B.ncell > 1
	         && (st = vc_csg_n(P->scene, VC_UNION, B.cell, B.ncell, out)) != VC_OK)
		st = osc_relay(P, st, nd);
done:
	free(B.pl);
	free(B.side);
	free(B.mark);
	free(B.v);
	free(B.pc);
	free(B.cell);
	free(list);
	cell_free(&box);
	return st;
}
