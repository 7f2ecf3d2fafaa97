/*
 * span.c - the first hit of a ray as the first end of the solid's
 * intervals along it.  Each half-space is an interval set of the line
 * read off its surface's roots (quad_span), a primitive the meet of its
 * half-spaces, a node its children's sets combined; the sets are closed
 * and regularised as csg_classify's masks are: touching intervals of a
 * union merge (an inner face is no boundary), and a single point stays
 * only where both its ends say the solid is on the same side of the same
 * surface (a tangent ray), as a mask of 1 or 2 does.
 */
#include <math.h>
#include <string.h>

#include "quadric.h"
#include "span.h"
#include "vec.h"

/* Past this many intervals a scene keeps to the inclusion tests: the
 * scratch would cost more memory than the spans save time. */
#define SPAN_MAX_CAP ((size_t)1 << 16)

/* Three times the intervals live at once in the worst case: those of the
 * pending subtrees, bounded by each leaf's half-spaces plus one, and the
 * room their combination needs. */
static size_t span_need(const vc_scene *s)
{
	size_t n = 16;
	for (int32_t i = 0; i < s->nnodes; i++) {
		const node *nd = &s->nodes[i];
		n += nd->op == N_LEAF ? (size_t)s->prims[nd->left].count + 2 : 2;
	}
	return 3 * n;
}

bool span_fits(const vc_scene *s)
{
	return s->nnodes > 0 && span_need(s) <= SPAN_MAX_CAP;
}

vc_status span_scratch_init(const vc_scene *s, span_scratch *w)
{
	memset(w, 0, sizeof *w);
	if (!span_fits(s))
		return VC_OK;
	w->cap = span_need(s);
	w->iv = vc__alloc(s, sizeof(span) * w->cap);
	w->root = vc__alloc(s, sizeof(span_root) * (size_t)s->nsurf);
	w->stamp = vc__alloc(s, sizeof(uint32_t) * (size_t)s->nsurf);
	w->frames = vc__alloc(s, sizeof(span_frame) * ((size_t)s->depth + 1));
	w->at_eye = vc__alloc(s, sizeof(double[3]) * (size_t)s->nsurf);
	w->eye_stamp = vc__alloc(s, sizeof(uint32_t) * (size_t)s->nsurf);
	if (!w->iv || !w->root || !w->stamp || !w->frames || !w->at_eye ||
	    !w->eye_stamp) {
		span_scratch_free(s, w);
		return VC_ERR_NOMEM;
	}
	memset(w->stamp, 0, sizeof(uint32_t) * (size_t)s->nsurf);
	memset(w->eye_stamp, 0, sizeof(uint32_t) * (size_t)s->nsurf);
	return VC_OK;
}

void span_set_eye(const vc_scene *s, span_scratch *w, const double eye[3])
{
	if (!w->cap)
		return;
	memcpy(w->eye, eye, sizeof w->eye);
	if (++w->eye_epoch == 0) {
		memset(w->eye_stamp, 0, sizeof(uint32_t) * (size_t)s->nsurf);
		w->eye_epoch = 1;
	}
}

void span_scratch_free(const vc_scene *s, span_scratch *w)
{
	if (w->cap) {
		vc__free(s, w->iv, sizeof(span) * w->cap);
		vc__free(s, w->root, sizeof(span_root) * (size_t)s->nsurf);
		vc__free(s, w->stamp, sizeof(uint32_t) * (size_t)s->nsurf);
		vc__free(s, w->frames, sizeof(span_frame) * ((size_t)s->depth + 1));
		vc__free(s, w->at_eye, sizeof(double[3]) * (size_t)s->nsurf);
		vc__free(s, w->eye_stamp, sizeof(uint32_t) * (size_t)s->nsurf);
	}
	memset(w, 0, sizeof *w);
}

static const span whole = { -INFINITY, INFINITY, -1, -1, 0, 0 };

/* Whether an interval of one point is kept: both its ends on one side of
 * one surface. */
static bool kept(const span *x)
{
	return x->lo < x->hi ||
	       (x->lo == x->hi && x->slo >= 0 && x->slo == x->shi &&
	        x->dlo == x->dhi);
}

/* The later of two lower ends (ties: the lower surface ID, the order in
 * which csg_resolve sorts candidates), and the earlier of two upper. */
static void later_lo(span *x, const span *a, const span *b)
{
	const span *p = a->lo > b->lo || (a->lo == b->lo && a->slo <= b->slo) ?
	                a : b;
	x->lo = p->lo;
	x->slo = p->slo;
	x->dlo = p->dlo;
}

static void earlier_hi(span *x, const span *a, const span *b)
{
	const span *p = a->hi < b->hi || (a->hi == b->hi && a->shi <= b->shi) ?
	                a : b;
	x->hi = p->hi;
	x->shi = p->shi;
	x->dhi = p->dhi;
}

static size_t meet(const span *a, size_t na, const span *b, size_t nb,
                   span *out)
{
	size_t i = 0, j = 0, m = 0;
	while (i < na && j < nb) {
		span x;
		later_lo(&x, &a[i], &b[j]);
		earlier_hi(&x, &a[i], &b[j]);
		if (kept(&x))
			out[m++] = x;
		if (a[i].hi <= b[j].hi)
			i++;
		else
			j++;
	}
	return m;
}

static size_t unite(const span *a, size_t na, const span *b, size_t nb,
                    span *out)
{
	size_t i = 0, j = 0, m = 0;
	while (i < na || j < nb) {
		const span *x = j >= nb || (i < na && (a[i].lo < b[j].lo ||
		                 (a[i].lo == b[j].lo && a[i].slo <= b[j].slo))) ?
		                &a[i++] : &b[j++];
		if (m > 0 && x->lo <= out[m - 1].hi) {
			span *c = &out[m - 1];
			if (x->hi > c->hi || (x->hi == c->hi && x->shi < c->shi)) {
				c->hi = x->hi;
				c->shi = x->shi;
				c->dhi = x->dhi;
			}
		} else {
			out[m++] = *x;
		}
	}
	return m;
}

/* The closure of the complement: the gaps, their ends on the other side
 * of the same surfaces. */
static size_t complement(const span *a, size_t na, span *out)
{
	span g = { -INFINITY, 0, -1, -1, 0, 0 };
	size_t m = 0;
	for (size_t i = 0; i <= na; i++) {
		if (i < na) {
			g.hi = a[i].lo;
			g.shi = a[i].slo;
			g.dhi = (uint8_t)(3 - a[i].dlo);
		} else {
			g.hi = INFINITY;
			g.shi = -1;
			g.dhi = 0;
		}
		if (g.lo < INFINITY && g.hi > -INFINITY && kept(&g))
			out[m++] = g;
		if (i < na) {
			g.lo = a[i].hi;
			g.slo = a[i].shi;
			g.dlo = (uint8_t)(3 - a[i].dhi);
		}
	}
	return m;
}

/* The roots of surface sf along this ray, found once per ray. */
static const span_root *roots_of(const vc_scene *s, span_scratch *w,
                                 span_tally *tally, int32_t sf,
                                 const double o[3], const double d[3])
{
	span_root *r = &w->root[sf];
	if (w->stamp[sf] != w->ray) {
		int shape;
		w->stamp[sf] = w->ray;
		(*tally->surface_tests)++;
		r->n = (int8_t)span_quad_from(s, w, sf, w->from_eye, o, d, r->t,
		                              &shape);
		r->shape = (int8_t)shape;
	}
	return r;
}

/* The half-space of surface sf on the side sign gives (+1: f <= 0), as
 * at most two intervals. */
static size_t half_space(const span_root *r, int32_t sf, int sign,
                         span out[2])
{
	span f[2];
	size_t n = 1;
	f[0] = whole;
	f[1] = whole;
	switch (r->shape) {
	case QS_NONE:
		n = 0;
		break;
	case QS_BELOW:
		f[0].hi = r->t[0];
		break;
	case QS_ABOVE:
		f[0].lo = r->t[0];
		break;
	case QS_BETWEEN:
		f[0].lo = r->t[0];
		f[0].hi = r->t[1];
		break;
	case QS_OUTSIDE:
		f[0].hi = r->t[0];
		f[1].lo = r->t[1];
		n = 2;
		break;
	default: /* QS_ALL */
		break;
	}
	for (size_t i = 0; i < n; i++) {
		if (f[i].lo > -INFINITY)
			f[i].slo = sf, f[i].dlo = 1;
		if (f[i].hi < INFINITY)
			f[i].shi = sf, f[i].dhi = 1;
	}
	if (sign > 0) {
		memcpy(out, f, n * sizeof *f);
		return n;
	}
	return complement(f, n, out);
}

/* Clips the one interval x to a half-space that is one interval too, or
 * nothing or everything: 1 when x is kept, 0 when it is emptied, -1 when
 * the half-space is two intervals.  The ends and ties are meet's. */
static int clip_convex(span *x, const span_root *r, int32_t sf, int sign)
{
	int shape = r->shape;
	if (sign < 0) {
		/* f >= 0, the closure of the complement */
		static const int8_t flip[] = {
			[QS_NONE] = QS_ALL, [QS_ALL] = QS_NONE, [QS_BELOW] = QS_ABOVE,
			[QS_ABOVE] = QS_BELOW, [QS_BETWEEN] = -1,
			[QS_OUTSIDE] = QS_BETWEEN, [QS_UNDEFINED] = -1
		};
		shape = flip[shape];
	}
	if (shape < 0 || shape == QS_OUTSIDE)
		return -1;
	if (shape == QS_ALL)
		return 1;
	if (shape == QS_NONE)
		return 0;
	uint8_t side = sign > 0 ? 1 : 2;
	if (shape != QS_BELOW) {
		double t = r->t[0];
		if (t > x->lo || (t == x->lo && x->slo > sf)) {
			x->lo = t;
			x->slo = sf;
			x->dlo = side;
		}
	}
	if (shape != QS_ABOVE) {
		double t = r->t[shape == QS_BETWEEN];
		if (t < x->hi || (t == x->hi && x->shi > sf)) {
			x->hi = t;
			x->shi = sf;
			x->dhi = side;
		}
	}
	return kept(x);
}

/* Primitive pr's intervals, into out (room for count + 1 and as much
 * again to work in); -1 when a root is not a number. */
static long leaf_spans(const vc_scene *s, span_scratch *w, span_tally *tally,
                       const prim *pr, const double o[3], const double d[3],
                       span *out)
{
	size_t n = 1;
	out[0] = whole;
	for (int32_t k = 0; k < pr->count && n > 0; k++) {
		const surfref *rf = &s->refs[pr->first + k];
		const span_root *r = roots_of(s, w, tally, rf->surf, o, d);
		if (r->shape == QS_UNDEFINED)
			return -1;
		if (n == 1) {
			int c = clip_convex(&out[0], r, rf->surf, rf->sign);
			if (c >= 0) {
				n = (size_t)c;
				continue;
			}
		}
		span h[2];
		size_t nh = half_space(r, rf->surf, rf->sign, h);
		size_t m = meet(out, n, h, nh, out + n);
		memmove(out, out + n, m * sizeof *out);
		n = m;
	}
	return (long)n;
}

/* Whether a list covers [tmin, tmax] with no end inside it. */
static bool covers(const span *a, size_t n, double tmin, double tmax)
{
	for (size_t i = 0; i < n; i++)
		if (a[i].lo < tmin && a[i].hi > tmax)
			return true;
	return false;
}

long span_list(const vc_scene *s, span_scratch *w, span_tally *tally,
               const node *nodes, int32_t root, const double o[3],
               const double d[3], double tmin, double tmax,
               const span **list)
{
	if (++w->ray == 0) {
		memset(w->stamp, 0, sizeof(uint32_t) * (size_t)s->nsurf);
		w->ray = 1;
	}
	w->from_eye = span_at_eye(w, o);
	span_frame *st = w->frames;
	int32_t sp = 0, n = root;
	size_t top = 0, rb = 0, rc = 0;
	for (;;) {
		const node *nd = &nodes[n];
		if (nd->env.r < INFINITY)
			(*tally->envelope_tests)++;
		if (!span_env_meets(&nd->env, s->tol, o, d, tmin, tmax)) {
			rb = top;
			rc = 0;
		} else if (nd->op == N_LEAF) {
			long m = leaf_spans(s, w, tally, &s->prims[nd->left], o, d,
			                    w->iv + top);
			if (m < 0)
				return -1;
			rb = top;
			rc = (size_t)m;
		} else {
			st[sp].node = n;
			st[sp].base = (int32_t)top;
			st[sp].phase = 0;
			sp++;
			n = nd->left;
			continue;
		}
		/* hand the list up until a frame needs its right child */
		for (;;) {
			if (sp == 0)
				goto done;
			span_frame *f = &st[sp - 1];
			const node *pn = &nodes[f->node];
			size_t base = (size_t)f->base;
			if (f->phase == 0) {
				/* short cuts: nothing on the right can change these */
				if ((pn->op != N_UNION && rc == 0) ||
				    (pn->op == N_UNION && covers(w->iv + base, rc, tmin, tmax))) {
					sp--;
					continue;
				}
				f->left = (int32_t)rc;
				f->phase = 1;
				top = base + rc;
				n = pn->right;
				break;
			}
			span *l = w->iv + base, *r = l + f->left;
			size_t lc = (size_t)f->left, out = base + lc + rc, m;
			sp--;
			if (pn->op == N_DIFFERENCE && rc == 0) {
				rb = base;
				rc = lc;
				continue;
			}
			if (pn->op == N_UNION) {
				m = unite(l, lc, r, rc, w->iv + out);
			} else if (pn->op == N_INTERSECTION) {
				m = meet(l, lc, r, rc, w->iv + out);
			} else {
				size_t nc = complement(r, rc, w->iv + out);
				m = meet(l, lc, w->iv + out, nc, w->iv + out + nc);
				out += nc;
			}
			memmove(w->iv + base, w->iv + out, m * sizeof(span));
			rb = base;
			rc = m;
		}
	}
done:
	*list = w->iv + rb;
	return (long)rc;
}

int span_first_hit(const vc_scene *s, span_scratch *w, span_tally *tally,
                   const node *nodes, int32_t root, const double o[3],
                   const double d[3], double tmin, double tmax,
                   int32_t skip_surf, double skip_t, double *t,
                   int32_t *surf, uint8_t *side)
{
	const span *iv;
	long rc = span_list(s, w, tally, nodes, root, o, d, tmin, tmax, &iv);
	if (rc < 0)
		return -1;
	for (long i = 0; i < rc; i++) {
		const span *x = &iv[i];
		if (x->lo >= tmax)
			break;
		if (x->lo > tmin && x->slo >= 0 &&
		    !(x->slo == skip_surf && x->lo == skip_t)) {
			*t = x->lo;
			*surf = x->slo;
			*side = x->dlo;
			return 1;
		}
		if (x->hi > tmin && x->hi < tmax && x->shi >= 0 &&
		    !(x->shi == skip_surf && x->hi == skip_t)) {
			*t = x->hi;
			*surf = x->shi;
			*side = x->dhi;
			return 1;
		}
	}
	return 0;
}
