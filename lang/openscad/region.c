/*
 * region.c - 2D regions as polygon loops, and booleans of them: the
 * union, intersection or difference of several regions as the loops
 * that bound it, for offset.c, which needs a shape's outline to offset
 * it as OpenSCAD (Clipper) does.
 *
 * Each operand is filled even-odd.  Every side of every operand is cut
 * where it meets another; each piece is then kept when the result holds
 * the points on one side of it and not those on the other (each
 * operand's fill on either side is the parity of the sides a ray from
 * the piece's middle crosses, and a side running along the piece counts
 * for one side only), turned so that the result lies on its left, and
 * the kept pieces are chained into loops.  Ends closer than a hair are
 * welded first, so that pieces shared by two operands are one.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

/* A side of an operand. */
typedef struct rseg {
	double a[2], b[2];
	int32_t op;
	double xlo, xhi;
} rseg;

/* A cut of side s at parameter t, the point p. */
typedef struct rcut {
	int32_t s;
	double t, p[2];
} rcut;

/* A piece: its ends as welded point indices. */
typedef struct rpiece {
	int32_t u, v;
} rpiece;

void osc_region_free(osc_region *r)
{
	free(r->xy);
	free(r->count);
	memset(r, 0, sizeof *r);
}

int osc_region_add_loop(osc_region *r, const double *xy, int32_t n)
{
	if (!lex_grow((void **)&r->xy, &r->xysize, 2 * (r->npt + (size_t)n), sizeof *r->xy)
	    || !lex_grow((void **)&r->count, &r->countsize, (size_t)r->nloops + 1,
	                 sizeof *r->count))
		return 0;
	if (n > 0)
		memcpy(r->xy + 2 * r->npt, xy, 2 * (size_t)n * sizeof *xy);
	r->npt += (size_t)n;
	r->count[r->nloops++] = n;
	return 1;
}

static int by_xlo(const void *u, const void *v)
{
	const rseg *p = *(rseg *const *)u, *q = *(rseg *const *)v;
	return (p->xlo > q->xlo) - (p->xlo < q->xlo);
}

static int by_cut(const void *u, const void *v)
{
	const rcut *p = u, *q = v;
	if (p->s != q->s)
		return (p->s > q->s) - (p->s < q->s);
	return (p->t > q->t) - (p->t < q->t);
}

static double cross3(const double *o, const double *a, const double *b)
{
	return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/* Adds the cut of side si at the point p (its parameter found). */
static int add_cut(rcut **cut, size_t *n, size_t *size, const rseg *sg,
                   int32_t si, const double p[2])
{
	const rseg *s = &sg[si];
	const double dx = s->b[0] - s->a[0], dy = s->b[1] - s->a[1];
	if (!lex_grow((void **)cut, size, *n + 1, sizeof **cut))
		return 0;
	rcut *c = &(*cut)[(*n)++];
	c->s = si;
	c->t = ((p[0] - s->a[0]) * dx + (p[1] - s->a[1]) * dy) / (dx * dx + dy * dy);
	c->p[0] = p[0], c->p[1] = p[1];
	return 1;
}

/* The cuts where sides i and j meet: an end of one inside the other
 * (the end itself, so that both keep the same point), or a crossing
 * (one point for both).  tol: the hair. */
static int meet(const rseg *sg, int32_t i, int32_t j, double tol, rcut **cut,
                size_t *n, size_t *size)
{
	const rseg *s = &sg[i], *r = &sg[j];
	const double l1 = hypot(s->b[0] - s->a[0], s->b[1] - s->a[1]);
	const double l2 = hypot(r->b[0] - r->a[0], r->b[1] - r->a[1]);
	const double oc = cross3(s->a, s->b, r->a) / l1, od = cross3(s->a, s->b, r->b) / l1;
	const double oa = cross3(r->a, r->b, s->a) / l2, ob = cross3(r->a, r->b, s->b) / l2;
	const rseg *on[2] = { s, r }, *other[2] = { r, s };
	const int32_t idx[2] = { i, j };
	const double dist[2][2] = { { oc, od }, { oa, ob } };
	int touched = 0;
	for (int k = 0; k < 2; k++)
		for (int e = 0; e < 2; e++) {
			/* the end e of other[k] on side on[k], strictly inside it */
			const double *p = e ? other[k]->b : other[k]->a;
			if (fabs(dist[k][e]) > tol)
				continue;
			const rseg *h = on[k];
			const double dx = h->b[0] - h->a[0], dy = h->b[1] - h->a[1];
			const double len = hypot(dx, dy);
			const double t = ((p[0] - h->a[0]) * dx + (p[1] - h->a[1]) * dy) / len;
			touched = 1;
			if (t > tol && t < len - tol && !add_cut(cut, n, size, sg, idx[k], p))
				return 0;
		}
	if (!touched && ((oc > tol && od < -tol) || (oc < -tol && od > tol))
	    && ((oa > tol && ob < -tol) || (oa < -tol && ob > tol))) {
		const double u = oc / (oc - od);
		const double p[2] = { r->a[0] + u * (r->b[0] - r->a[0]),
		                      r->a[1] + u * (r->b[1] - r->a[1]) };
		if (!add_cut(cut, n, size, sg, i, p) || !add_cut(cut, n, size, sg, j, p))
			return 0;
	}
	return 1;
}

/* Points within tol of an earlier one take its index (rep); by x, each
 * compared with those at most tol to its left. */
typedef struct rpt {
	double x, y;
	int32_t i;
} rpt;

static int by_x(const void *u, const void *v)
{
	const rpt *p = u, *q = v;
	return (p->x > q->x) - (p->x < q->x);
}

static int by_ends(const void *u, const void *v)
{
	const rpiece *p = u, *q = v;
	const int32_t pu = p->u < p->v ? p->u : p->v, pv = p->u < p->v ? p->v : p->u;
	const int32_t qu = q->u < q->v ? q->u : q->v, qv = q->u < q->v ? q->v : q->u;
	if (pu != qu)
		return (pu > qu) - (pu < qu);
	return (pv > qv) - (pv < qv);
}

static int by_start(const void *u, const void *v)
{
	const rpiece *p = u, *q = v;
	return (p->u > q->u) - (p->u < q->u);
}

/* Whether the result holds a point inside the operands marked in in. */
static int holds(int op, const unsigned char *in, int32_t nops)
{
	int any = 0;
	for (int32_t k = op == OSC_R_DIFF ? 1 : 0; k < nops; k++)
		any |= in[k];
	switch (op) {
	case OSC_R_UNION: return any;
	case OSC_R_DIFF:  return in[0] && !any;
	default:
		for (int32_t k = 0; k < nops; k++)
			if (!in[k])
				return 0;
		return nops > 0;
	}
}

/* The loops of the kept pieces (ends into pts), each the next piece
 * from a point the one turning most to the left; points on a line with
 * their neighbours dropped.  0: no memory; -1: a piece with no way on. */
static int chain(rpiece *pc, size_t npc, const double *pts, double tol,
                 osc_region *out)
{
	qsort(pc, npc, sizeof *pc, by_start);
	unsigned char *used = calloc(npc + 1, 1);
	double *loop = malloc(2 * (npc + 1) * sizeof *loop);
	int ok = used && loop ? 1 : 0;
	for (size_t s = 0; s < npc && ok == 1; s++) {
		if (used[s])
			continue;
		int32_t n = 0;
		size_t e = s;
		for (;;) {
			used[e] = 1;
			loop[2 * n] = pts[2 * pc[e].u], loop[2 * n + 1] = pts[2 * pc[e].u + 1];
			n++;
			if (pc[e].v == pc[s].u)
				break;
			/* the pieces from pc[e].v: a binary search, then the run */
			size_t lo = 0, hi = npc;
			while (lo < hi) {
				const size_t mid = (lo + hi) / 2;
				if (pc[mid].u < pc[e].v)
					lo = mid + 1;
				else
					hi = mid;
			}
			const double *p0 = pts + 2 * pc[e].u, *p1 = pts + 2 * pc[e].v;
			const double dx = p1[0] - p0[0], dy = p1[1] - p0[1];
			size_t best = npc;
			double bestang = -HUGE_VAL;
			for (size_t k = lo; k < npc && pc[k].u == pc[e].v; k++) {
				if (used[k] && k != s)
					continue;
				const double *q = pts + 2 * pc[k].v;
				const double ex = q[0] - p1[0], ey = q[1] - p1[1];
				const double ang = atan2(dx * ey - dy * ex, dx * ex + dy * ey);
				if (ang > bestang)
					bestang = ang, best = k;
			}
			if (best == npc || best == s) {
				if (best == s)
					break;
				ok = -1;
				break;
			}
			e = best;
		}
		if (ok != 1)
			break;
		/* drop points on a line with both neighbours, until none is */
		for (int changed = 1; changed && n >= 3;) {
			changed = 0;
			for (int32_t i = 0; i < n && n >= 3; i++) {
				const double *a = loop + 2 * ((i + n - 1) % n), *b = loop + 2 * i;
				const double *c = loop + 2 * ((i + 1) % n);
				const double l = hypot(c[0] - a[0], c[1] - a[1]);
				if (fabs(cross3(a, b, c)) <= tol * fmax(l, tol)) {
					memmove(loop + 2 * i, loop + 2 * (i + 1),
					        2 * (size_t)(n - i - 1) * sizeof *loop);
					n--, i--, changed = 1;
				}
			}
		}
		double ar = 0;
		for (int32_t i = 0; i < n; i++)
			ar += cross3(loop, loop + 2 * i, loop + 2 * ((i + 1) % n));
		if (n >= 3 && fabs(ar) > tol * tol && !osc_region_add_loop(out, loop, n))
			ok = 0;
	}
	free(used);
	free(loop);
	return ok;
}

int osc_region_bool(const osc_region *ops, int32_t nops, int op, osc_region *out)
{
	memset(out, 0, sizeof *out);
	size_t ns = 0;
	double ext = 0;
	for (int32_t k = 0; k < nops; k++) {
		ns += ops[k].npt;
		for (size_t i = 0; i < 2 * ops[k].npt; i++)
			ext = fmax(ext, fabs(ops[k].xy[i]));
	}
	const double tol = 1e-9 * fmax(ext, 1e-300);
	rseg *sg = malloc((ns + 1) * sizeof *sg);
	rseg **order = malloc((ns + 1) * sizeof *order);
	rcut *cut = NULL;
	size_t ncut = 0, cutsize = 0;
	rpt *pt = NULL;
	rpiece *pc = NULL;
	double *pts = NULL;
	unsigned char *in = malloc(2 * ((size_t)nops + 1));
	int32_t *rep = NULL;
	int ok = sg && order && in;
	/* the sides, then their cuts where they meet (by least x) */
	ns = 0;
	for (int32_t k = 0; k < nops && ok; k++) {
		const double *xy = ops[k].xy;
		for (int32_t l = 0; l < ops[k].nloops; xy += 2 * ops[k].count[l++])
			for (int32_t i = 0; i < ops[k].count[l]; i++) {
				const double *a = xy + 2 * i, *b = xy + 2 * ((i + 1) % ops[k].count[l]);
				if (hypot(b[0] - a[0], b[1] - a[1]) <= tol)
					continue;
				rseg *s = &sg[ns++];
				memcpy(s->a, a, sizeof s->a), memcpy(s->b, b, sizeof s->b);
				s->op = k;
				s->xlo = fmin(a[0], b[0]), s->xhi = fmax(a[0], b[0]);
			}
	}
	for (size_t i = 0; i < ns && ok; i++)
		order[i] = &sg[i];
	if (ok)
		qsort(order, ns, sizeof *order, by_xlo);
	for (size_t i = 0; i < ns && ok; i++)
		for (size_t j = i + 1; j < ns && ok && order[j]->xlo <= order[i]->xhi + tol; j++) {
			const rseg *s = order[i], *r = order[j];
			if (fmin(s->a[1], s->b[1]) > fmax(r->a[1], r->b[1]) + tol
			    || fmin(r->a[1], r->b[1]) > fmax(s->a[1], s->b[1]) + tol)
				continue;
			ok = meet(sg, (int32_t)(s - sg), (int32_t)(r - sg), tol, &cut, &ncut,
			          &cutsize);
		}
	/* the pieces' ends: each side's ends and cuts in order */
	size_t npt = 0, npc = 0;
	if (ok) {
		if (ncut > 0)  /* no cuts: no array */
			qsort(cut, ncut, sizeof *cut, by_cut);
		pt = malloc((2 * ns + 2 * ncut + 1) * sizeof *pt);
		pc = malloc((ns + ncut + 1) * sizeof *pc);
		ok = pt && pc;
	}
	for (size_t i = 0, c = 0; i < ns && ok; i++) {
		pt[npt] = (rpt){ sg[i].a[0], sg[i].a[1], (int32_t)npt };
		npt++;
		for (; c < ncut && cut[c].s == (int32_t)i; c++) {
			pt[npt] = (rpt){ cut[c].p[0], cut[c].p[1], (int32_t)npt };
			pc[npc++] = (rpiece){ (int32_t)npt - 1, (int32_t)npt };
			npt++;
		}
		pt[npt] = (rpt){ sg[i].b[0], sg[i].b[1], (int32_t)npt };
		pc[npc++] = (rpiece){ (int32_t)npt - 1, (int32_t)npt };
		npt++;
	}
	/* weld: rep[i], the first point within tol of point i */
	if (ok) {
		rep = malloc((npt + 1) * sizeof *rep);
		pts = malloc(2 * (npt + 1) * sizeof *pts);
		ok = rep && pts;
	}
	if (ok) {
		for (size_t i = 0; i < npt; i++)
			pts[2 * i] = pt[i].x, pts[2 * i + 1] = pt[i].y;
		qsort(pt, npt, sizeof *pt, by_x);
		for (size_t i = 0; i < npt; i++) {
			rep[pt[i].i] = pt[i].i;
			for (size_t j = i; j-- > 0 && pt[i].x - pt[j].x <= tol;)
				if (fabs(pt[i].y - pt[j].y) <= tol) {
					rep[pt[i].i] = rep[pt[j].i];
					break;
				}
		}
	}
	/* the pieces welded, one of each pair of ends */
	size_t nu = 0;
	for (size_t i = 0; i < npc && ok; i++) {
		pc[i].u = rep[pc[i].u], pc[i].v = rep[pc[i].v];
		if (pc[i].u != pc[i].v)
			pc[nu++] = pc[i];
	}
	if (ok)
		qsort(pc, nu, sizeof *pc, by_ends);
	size_t nk = 0;
	for (size_t i = 0; i < nu && ok; i++) {
		if (nk > 0 && by_ends(&pc[nk - 1], &pc[i]) == 0)
			continue;
		/* which side of the piece the result holds: a ray from its
		 * middle to its left, each operand's sides crossing it */
		const double *a = pts + 2 * pc[i].u, *b = pts + 2 * pc[i].v;
		const double m[2] = { (a[0] + b[0]) / 2, (a[1] + b[1]) / 2 };
		const double len = hypot(b[0] - a[0], b[1] - a[1]);
		const double t[2] = { (b[0] - a[0]) / len, (b[1] - a[1]) / len };
		const double nl[2] = { -t[1], t[0] };
		unsigned char *left = in, *along = in + nops;
		memset(in, 0, 2 * (size_t)nops);
		for (size_t k = 0; k < ns; k++) {
			const rseg *s = &sg[k];
			const double vp = (s->a[0] - m[0]) * t[0] + (s->a[1] - m[1]) * t[1];
			const double vq = (s->b[0] - m[0]) * t[0] + (s->b[1] - m[1]) * t[1];
			if ((vp > 0) == (vq > 0))
				continue;
			const double up = (s->a[0] - m[0]) * nl[0] + (s->a[1] - m[1]) * nl[1];
			const double uq = (s->b[0] - m[0]) * nl[0] + (s->b[1] - m[1]) * nl[1];
			if (fabs(up) <= tol && fabs(uq) <= tol)
				along[s->op] ^= 1;
			else if (up + (uq - up) * (0 - vp) / (vq - vp) > 0)
				left[s->op] ^= 1;
		}
		const int hl = holds(op, left, nops);
		for (int32_t k = 0; k < nops; k++)
			left[k] ^= along[k];
		const int hr = holds(op, left, nops);
		if (hl == hr)
			continue;
		const rpiece keep = pc[i];
		pc[nk].u = hl ? keep.u : keep.v;
		pc[nk].v = hl ? keep.v : keep.u;
		nk++;
	}
	if (ok) {
		ok = chain(pc, nk, pts, tol, out);
		if (ok != 1)
			osc_region_free(out);
	} else {
		osc_region_free(out);
	}
	free(sg), free(order), free(cut), free(pt), free(pc), free(pts), free(in), free(rep);
	return ok;
}
