/*
 * hard.c - hard cases for the exact renderer and the doubling schedules
 * (issue 5): tangent and axial rays, apexes, rays parallel to faces,
 * coincident faces, tangent solids, walls and holes far below a pixel,
 * extreme scales and positions, degenerate cones, non-uniform scales, an
 * eye inside a solid or on its surface, CSG chains 10,000 deep and
 * shadow acne.
 *
 * Every case is a scene text rendered through the public API
 * (vc_scene_parse, vc_render with depth, normal and ID buffers) under the
 * schedules 000, auto (the exact default), 600, 222, 060, 006 and
 * adaptive (2002/3001 per tile), and judged pixel by pixel
 * against an answer worked out by hand:
 *  - at a few chosen pixels, literal numbers (the probes: hit distance,
 *    normal), checked on the exact trace in double precision;
 *  - over the whole image, the hand-simplified solid (a union of two boxes
 *    sharing a face is one box, ...) traced in closed form by the small
 *    interval code below, which shares nothing with the library but the
 *    documented pixel-ray mapping (vc_pixel_ray).
 * A pixel is *wrong* when it misses where the answer hits or the reverse,
 * shows another surface (its ID's surface does not pass through the
 * answer's point with the answer's normal), flips the normal, has a colour
 * more than 0.01 off where the case checks colours (shadow acne), or has
 * NaN or inconsistent buffers (a miss must have depth +inf, a zero normal
 * and ID -1; a hit a finite positive depth, a unit normal, a valid ID).
 * It is *off* when it shows the right surface but its depth (beyond 1e-6
 * relative), normal (beyond 1e-5) or colour (beyond 1e-6, or a miss not
 * in the background colour) is off: what interpolation does by design.
 * Pixels whose answer is within the case's margin of a tangency or an
 * edge are *ambiguous*: any consistent answer passes there.
 *
 * The exact renderer (000) must have no wrong and no off pixel on every
 * case and must pass every probe; so must 600 on convex solids, which
 * doubling.c documents as exact.  The default, auto, must moreover give
 * 000's picture bit for bit (colour, depth, normal and ID of every pixel):
 * a pixel that differs in any of them counts as wrong.  The other
 * schedules are only counted: the thin-feature family (poles, bars,
 * wires, holes, edge-on walls and small solids at every phase of the
 * coarse lattice and across tile edges) shows what they lose.
 *
 * Tolerances, and why:
 *  - depth 1e-6 relative, normal 1e-5, colour 1e-6 on the buffers: they
 *    are floats (2^-24 = 6e-8 relative rounding), and the answer and the
 *    library agree to ~1e-12 in double away from tangencies;
 *  - the ambiguity margin eps is 1e-9 of the scene's size by default
 *    (the library's coincidence tolerance is 1e-9 R as well, and a root's
 *    rounding is ~1e-15 relative); the cases that put a ray 1e-12 from a
 *    surface or 1e-9 from a rim use 1e-13 or 1e-12, so that the pixels
 *    they are about stay decided; the cases 1e7 from the origin use 1e-7
 *    (16 ulp(1e7) and more);
 *  - probes: t to 1e-12 (absolute, for t <= 20), normal to 1e-9, in
 *    double; near-tangent roots to 1e-9 only, because a root of a ray at
 *    distance h from the centre of a sphere of radius r moves by
 *    r / sqrt(r^2 - h^2) (7e5 at 1e-12 from tangency) times any rounding
 *    of the geometry (1e-16);
 *  - scale and offset: see ex_scaled().
 * The checks on the exact trace call the library's internal csg_first_hit,
 * csg_normal, quad_eval and quad_gradient (the surface behind an ID).
 *
 * Usage: hard [--report] [--only SUBSTRING] [-v]
 *   prints one line per case and exits 1 if any case fails; --report
 *   prints markdown tables instead (wrong pixels and time per schedule,
 *   the probes, the scale agreement).  Run from anywhere: the scenes are
 *   in this file.
 */
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "vecino.h"
#include "csg.h"
#include "internal.h"
#include "quadric.h"
#include "vec.h"

#define NSCHED 7
static const char *const sched_name[NSCHED] = {
	"000", "auto", "600", "222", "060", "006", "adaptive"
};
enum { S_EXACT = 0, S_AUTO = 1, S_600 = 2, S_ADAPTIVE = 6 };

/* ---- small utilities -------------------------------------------------- */

static void *xmalloc(size_t n)
{
	void *p = malloc(n ? n : 1);
	if (!p) {
		fprintf(stderr, "hard: out of memory\n");
		exit(2);
	}
	return p;
}

/* A growing string. */
typedef struct sbuf {
	char *p;
	size_t n, cap;
} sbuf;

static void sb_init(sbuf *b)
{
	b->cap = 1024;
	b->n = 0;
	b->p = xmalloc(b->cap);
	b->p[0] = 0;
}

static void sb_add(sbuf *b, const char *fmt, ...)
{
	for (;;) {
		va_list ap;
		va_start(ap, fmt);
		int k = vsnprintf(b->p + b->n, b->cap - b->n, fmt, ap);
		va_end(ap);
		if (k < 0) {
			fprintf(stderr, "hard: vsnprintf failed\n");
			exit(2);
		}
		if ((size_t)k < b->cap - b->n) {
			b->n += (size_t)k;
			return;
		}
		b->cap = 2 * b->cap + (size_t)k;
		char *q = realloc(b->p, b->cap);
		if (!q) {
			fprintf(stderr, "hard: out of memory\n");
			exit(2);
		}
		b->p = q;
	}
}

/* Three numbers, exactly as the doubles hold them. */
static void sb_v3(sbuf *b, double x, double y, double z)
{
	sb_add(b, " %.17g %.17g %.17g ", x, y, z);
}

static double ulp(double x)
{
	x = fabs(x);
	return nextafter(x, INFINITY) - x;
}

/* R = Rz Ry Rx for `rotate ax ay az` (degrees, about the world axes, x
 * first), as lang/GRAMMAR.md defines it; row-major 3x3. */
static void rotation(double r[9], double ax, double ay, double az)
{
	const double k = 3.14159265358979323846 / 180;
	double cx = cos(ax * k), sx = sin(ax * k), cy = cos(ay * k),
	       sy = sin(ay * k), cz = cos(az * k), sz = sin(az * k);
	double rx[9] = { 1, 0, 0, 0, cx, -sx, 0, sx, cx };
	double ry[9] = { cy, 0, sy, 0, 1, 0, -sy, 0, cy };
	double rz[9] = { cz, -sz, 0, sz, cz, 0, 0, 0, 1 };
	double t[9];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			t[3 * i + j] = 0;
			for (int l = 0; l < 3; l++)
				t[3 * i + j] += ry[3 * i + l] * rx[3 * l + j];
		}
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			r[3 * i + j] = 0;
			for (int l = 0; l < 3; l++)
				r[3 * i + j] += rz[3 * i + l] * t[3 * l + j];
		}
}

static void mat_vec(double r[3], const double m[9], const double v[3])
{
	double x = m[0] * v[0] + m[1] * v[1] + m[2] * v[2];
	double y = m[3] * v[0] + m[4] * v[1] + m[5] * v[2];
	double z = m[6] * v[0] + m[7] * v[1] + m[8] * v[2];
	v3_set(r, x, y, z);
}

static void mat_tvec(double r[3], const double m[9], const double v[3])
{
	double x = m[0] * v[0] + m[3] * v[1] + m[6] * v[2];
	double y = m[1] * v[0] + m[4] * v[1] + m[7] * v[2];
	double z = m[2] * v[0] + m[5] * v[1] + m[8] * v[2];
	v3_set(r, x, y, z);
}

/* ---- the hand-worked answers: ray intervals of convex solids ----------
 *
 * A ray o + t d meets a convex solid in one interval of t; CSG combines
 * interval lists.  Each end carries the outward normal of the solid there.
 * amb is the smallest t >= 0 where the answer is uncertain: the ray passes
 * within eps of a tangency or of an edge (where two surfaces meet with
 * different normals). */

#define MAXSP 64

typedef struct bnd {
	double t, n[3];
} bnd;

typedef struct spans {
	int n;
	bnd in[MAXSP], out[MAXSP];  /* inside for t in [in[i].t, out[i].t] */
	double amb;
} spans;

static void sp_empty(spans *s)
{
	s->n = 0;
	s->amb = INFINITY;
}

static void amb_at(spans *s, double t)
{
	if (t >= 0 && t < s->amb)
		s->amb = t;
}

static void sp_set(spans *s, double t0, const double n0[3], double t1,
                   const double n1[3])
{
	s->n = 1;
	s->in[0].t = t0;
	v3_copy(s->in[0].n, n0);
	s->out[0].t = t1;
	v3_copy(s->out[0].n, n1);
}

/* The ball |p - c| <= r; d need not have unit length. */
static void iv_sphere(const double o[3], const double d[3], const double c[3],
                      double r, double eps, spans *s)
{
	double oc[3], x[3], n0[3], n1[3];
	sp_empty(s);
	v3_sub(oc, c, o);
	double dd = v3_dot(d, d), dl = sqrt(dd);
	double tc = v3_dot(oc, d) / dd;
	v3_cross(x, oc, d);
	double h = v3_len(x) / dl;  /* distance from c to the line */
	if (fabs(h - r) <= eps)
		amb_at(s, tc);
	if (!(h < r))
		return;
	double half = sqrt((r - h) * (r + h)) / dl;
	double t0 = tc - half, t1 = tc + half;
	v3_madd(n0, o, t0, d);
	v3_sub(n0, n0, c);
	v3_scale(n0, n0, 1 / r);
	v3_madd(n1, o, t1, d);
	v3_sub(n1, n1, c);
	v3_scale(n1, n1, 1 / r);
	sp_set(s, t0, n0, t1, n1);
}

/* The axis-aligned box [lo, hi]. */
static void iv_box(const double o[3], const double d[3], const double lo[3],
                   const double hi[3], double eps, spans *s)
{
	double tin = -INFINITY, tout = INFINITY;
	int ain = -1, aout = -1;
	sp_empty(s);
	for (int i = 0; i < 3; i++) {
		if (d[i] == 0) {
			if (fabs(o[i] - lo[i]) <= eps || fabs(o[i] - hi[i]) <= eps)
				amb_at(s, 0);
			if (o[i] < lo[i] || o[i] > hi[i])
				return;
			continue;
		}
		double ta = (lo[i] - o[i]) / d[i], tb = (hi[i] - o[i]) / d[i];
		if (ta > tb) {
			double x = ta;
			ta = tb;
			tb = x;
		}
		if (ta > tin) {
			tin = ta;
			ain = i;
		}
		if (tb < tout) {
			tout = tb;
			aout = i;
		}
	}
	/* near an edge: the crossing of one face's plane close to another's */
	double ts[2] = { tin, tout };
	int as[2] = { ain, aout };
	for (int k = 0; k < 2; k++) {
		if (!isfinite(ts[k]))
			continue;
		double p[3];
		v3_madd(p, o, ts[k], d);
		for (int j = 0; j < 3; j++)
			if (j != as[k] &&
			    (fabs(p[j] - lo[j]) <= eps || fabs(p[j] - hi[j]) <= eps))
				amb_at(s, ts[k]);
	}
	if (!(tin <= tout))
		return;
	double n0[3] = { 0, 0, 0 }, n1[3] = { 0, 0, 0 };
	if (ain >= 0)
		n0[ain] = d[ain] > 0 ? -1 : 1;
	if (aout >= 0)
		n1[aout] = d[aout] > 0 ? 1 : -1;
	sp_set(s, tin, n0, tout, n1);
}

/* The half-space n.p <= off (n of unit length). */
static void iv_half(const double o[3], const double d[3], const double n[3],
                    double off, double eps, spans *s)
{
	sp_empty(s);
	double den = v3_dot(n, d), f0 = v3_dot(n, o) - off;
	if (den == 0) {
		if (fabs(f0) <= eps)
			amb_at(s, 0);
		if (f0 <= 0)
			sp_set(s, -INFINITY, n, INFINITY, n);
		return;
	}
	double t = -f0 / den;
	if (den < 0)
		sp_set(s, t, n, INFINITY, n);
	else
		sp_set(s, -INFINITY, n, t, n);
}

/* The truncated cone (a cylinder when r0 == r1) with axis from f to g,
 * radius r0 at f and r1 at g, closed by flat caps.  The quadratic of the
 * side is |w(t)|^2 = rho(t)^2 for the part w of o + t d - f across the
 * axis and the radius rho at its place along it. */
static void iv_cone(const double o[3], const double d[3], const double f[3],
                    const double g[3], double r0, double r1, double eps,
                    spans *s)
{
	sp_empty(s);
	double a[3], q[3], w0[3], wd[3];
	v3_sub(a, g, f);
	double L = v3_normalize(a);
	v3_sub(q, o, f);
	double s0 = v3_dot(q, a), sd = v3_dot(d, a);
	v3_madd(w0, q, -s0, a);
	v3_madd(wd, d, -sd, a);
	double beta = (r1 - r0) / L, rho0 = r0 + beta * s0, rhod = beta * sd;
	double A = v3_dot(wd, wd) - rhod * rhod;
	double bh = v3_dot(w0, wd) - rho0 * rhod;
	double C = v3_dot(w0, w0) - rho0 * rho0;
	/* bh^2 - A C = |rho0 wd - rhod w0|^2 - |w0 x wd|^2, without the
	 * cancellation of the expanded form */
	double x[3], y[3];
	v3_cross(x, w0, wd);
	v3_scale(y, wd, rho0);
	v3_madd(y, y, -rhod, w0);
	double disc = v3_dot(y, y) - v3_dot(x, x);

	/* the breakpoints: caps (tag 1: s = 0, tag 2: s = L) and side roots */
	double bt[4];
	int tag[4], nb = 0;
	if (sd != 0) {
		double ta = -s0 / sd, tb = (L - s0) / sd;
		bt[nb] = ta; tag[nb++] = 1;
		bt[nb] = tb; tag[nb++] = 2;
	} else if (s0 < 0 || s0 > L) {
		return;
	}
	if (A != 0 && disc >= 0) {
		double sq = sqrt(disc);
		double qq = -(bh + (bh >= 0 ? sq : -sq));
		if (qq != 0) {
			bt[nb] = qq / A; tag[nb++] = 0;
			bt[nb] = C / qq; tag[nb++] = 0;
		} else {
			bt[nb] = 0; tag[nb++] = 0;
		}
	} else if (A == 0 && bh != 0) {
		bt[nb] = -C / (2 * bh); tag[nb++] = 0;
	}
	/* graze: the line's closest approach to the side, to first order */
	if (A != 0) {
		double tv = -bh / A, sv = s0 + tv * sd, wv[3];
		v3_madd(wv, w0, tv, wd);
		double rv = rho0 + tv * rhod;
		double gl = 2 * sqrt(v3_dot(wv, wv) + rv * rv * beta * beta);
		if (sv >= -eps && sv <= L + eps &&
		    (gl == 0 || fabs(disc / A) / gl <= eps))
			amb_at(s, tv);
	}
	/* edges: a cap crossing near the rim, a side crossing near a cap */
	for (int i = 0; i < nb; i++) {
		double w[3], st = s0 + bt[i] * sd;
		v3_madd(w, w0, bt[i], wd);
		if (tag[i] == 0 ? (fabs(st) <= eps || fabs(st - L) <= eps)
		                : fabs(v3_len(w) - (tag[i] == 1 ? r0 : r1)) <= eps)
			amb_at(s, bt[i]);
	}
	/* sort, then test the middle of every piece */
	for (int i = 1; i < nb; i++)
		for (int j = i; j > 0 && bt[j] < bt[j - 1]; j--) {
			double xt = bt[j]; bt[j] = bt[j - 1]; bt[j - 1] = xt;
			int xg = tag[j]; tag[j] = tag[j - 1]; tag[j - 1] = xg;
		}
	int lo = -2, hi = -2;  /* breakpoint indices of the ends; -1 = infinite */
	for (int i = 0; i <= nb; i++) {
		double ta = i == 0 ? -INFINITY : bt[i - 1];
		double tb = i == nb ? INFINITY : bt[i];
		double tm;
		if (isinf(ta) && isinf(tb))
			tm = 0;
		else if (isinf(ta))
			tm = tb - 1 - fabs(tb);
		else if (isinf(tb))
			tm = ta + 1 + fabs(ta);
		else
			tm = 0.5 * (ta + tb);
		double w[3], sm = s0 + tm * sd;
		v3_madd(w, w0, tm, wd);
		double rho = rho0 + tm * rhod;
		bool inside = sm >= 0 && sm <= L && v3_dot(w, w) <= rho * rho;
		if (!inside || (ta == tb))
			continue;
		if (lo == -2)
			lo = i - 1;
		hi = i == nb ? -1 : i;
	}
	if (lo == -2)
		return;
	double te[2], ne[2][3];
	int ie[2] = { lo, hi };
	for (int k = 0; k < 2; k++) {
		int i = ie[k];
		if (i < 0) {
			te[k] = k == 0 ? -INFINITY : INFINITY;
			v3_copy(ne[k], a);
			continue;
		}
		te[k] = bt[i];
		if (tag[i] == 1) {
			v3_scale(ne[k], a, -1);
		} else if (tag[i] == 2) {
			v3_copy(ne[k], a);
		} else {
			double w[3], st = s0 + bt[i] * sd;
			v3_madd(w, w0, bt[i], wd);
			double rho = r0 + beta * st;
			v3_madd(ne[k], w, -rho * beta, a);
			v3_normalize(ne[k]);
		}
	}
	sp_set(s, te[0], ne[0], te[1], ne[1]);
}

/* Maps the normals of spans found in a local frame back to the world:
 * by the transpose of the world-to-local linear map m. */
static void sp_normals_to_world(spans *s, const double m[9])
{
	for (int i = 0; i < s->n; i++) {
		mat_tvec(s->in[i].n, m, s->in[i].n);
		v3_normalize(s->in[i].n);
		mat_tvec(s->out[i].n, m, s->out[i].n);
		v3_normalize(s->out[i].n);
	}
}

enum { OP_UNION, OP_INTER, OP_DIFF };

typedef struct event {
	double t;
	int who, enter;
	const double *n;
} event;

static bool op_in(int op, bool a, bool b)
{
	return op == OP_UNION ? (a || b) : op == OP_INTER ? (a && b) : (a && !b);
}

/* CSG of interval lists.  Crossings within eps of each other are one
 * crossing: two faces on one plane (a box minus a box sharing a face) meet
 * there, and only the change of membership across the group counts; a
 * group whose normals differ is an edge and makes the answer uncertain. */
static void iv_op(int op, const spans *a, const spans *b, double eps,
                  spans *out)
{
	event ev[4 * MAXSP];
	int ne = 0;
	const spans *src[2] = { a, b };
	for (int k = 0; k < 2; k++)
		for (int i = 0; i < src[k]->n; i++) {
			event e1 = { src[k]->in[i].t, k, 1, src[k]->in[i].n };
			event e2 = { src[k]->out[i].t, k, 0, src[k]->out[i].n };
			ev[ne++] = e1;
			ev[ne++] = e2;
		}
	for (int i = 1; i < ne; i++)
		for (int j = i; j > 0 && ev[j].t < ev[j - 1].t; j--) {
			event x = ev[j];
			ev[j] = ev[j - 1];
			ev[j - 1] = x;
		}
	sp_empty(out);
	out->amb = fmin(a->amb, b->amb);
	bool in[2] = { false, false };
	for (int i = 0; i < ne;) {
		int j = i + 1;
		while (j < ne && (ev[j].t == ev[i].t || ev[j].t - ev[i].t <= eps))
			j++;
		bool before = op_in(op, in[0], in[1]);
		for (int k = i + 1; k < j; k++)
			if (fabs(v3_dot(ev[k].n, ev[i].n)) < 1 - 1e-9)
				amb_at(out, ev[i].t);
		bool st[2] = { in[0], in[1] };
		for (int k = i; k < j; k++)
			in[ev[k].who] = ev[k].enter != 0;
		bool after = op_in(op, in[0], in[1]);
		if (before != after) {
			/* the crossing that makes the change by itself */
			int pick = i;
			for (int k = i; k < j; k++) {
				bool s2[2] = { st[0], st[1] };
				s2[ev[k].who] = ev[k].enter != 0;
				if (op_in(op, s2[0], s2[1]) == after) {
					pick = k;
					break;
				}
			}
			double n[3];
			v3_copy(n, ev[pick].n);
			if (op == OP_DIFF && ev[pick].who == 1)
				v3_scale(n, n, -1);
			if (out->n >= MAXSP) {
				fprintf(stderr, "hard: too many spans\n");
				exit(2);
			}
			if (after) {
				out->in[out->n].t = ev[pick].t;
				v3_copy(out->in[out->n].n, n);
			} else {
				out->out[out->n].t = ev[pick].t;
				v3_copy(out->out[out->n].n, n);
				out->n++;
			}
		}
		i = j;
	}
}

/* What a pixel must show. */
enum { A_MISS, A_HIT, A_EITHER };

typedef struct answer {
	int kind;
	double t, n[3];
	bool has_rgb;
	double rgb[3];
} answer;

/* The first boundary point with t > tmin (the renderer's documented
 * rule: roots closer than the tolerance are the eye's own surface). */
static void first_hit(const spans *s, double tmin, double eps, answer *a)
{
	memset(a, 0, sizeof *a);
	a->kind = A_MISS;
	for (int i = 0; i < s->n && a->kind == A_MISS; i++) {
		const bnd *b = s->in[i].t > tmin ? &s->in[i] :
		               s->out[i].t > tmin ? &s->out[i] : NULL;
		if (b && isfinite(b->t)) {
			a->kind = A_HIT;
			a->t = b->t;
			v3_copy(a->n, b->n);
			v3_normalize(a->n);
		} else if (b) {
			break;
		}
	}
	if (a->kind == A_HIT ? s->amb <= a->t + eps : s->amb < INFINITY)
		a->kind = A_EITHER;
}

/* ---- cases ------------------------------------------------------------- */

#define MAXPROBES 4

/* A hand-worked answer at one pixel, checked on the exact trace in double
 * precision and on the 000 buffers. */
typedef struct probe {
	int x, y;
	int kind;          /* A_HIT, A_MISS, or A_EITHER: t and n if it hits */
	double t, n[3];
	double ttol;       /* on t; the normal must be within 1e-9 */
	/* the exact trace, and the schedules that got the pixel wrong, for
	 * the report */
	int got;
	double gt, gn[3];
	bool bad[NSCHED];
} probe;

enum {
	F_CONVEX = 1,      /* a convex solid: 600 must be exact too */
	F_MERGED = 2       /* one surface through every point of a face */
};

typedef struct hcase hcase;

/* Per-pixel results of one render. */
typedef struct tally {
	size_t wrong, off;
	double ms;
	bool ran;
} tally;

struct hcase {
	const char *name;
	const char *what;                /* what is asserted, for the report */
	void (*scene)(hcase *c, sbuf *b);
	void (*ref)(const hcase *c, const double o[3], const double d[3],
	            answer *a);
	bool (*extra)(hcase *c, vc_scene *s, char *msg, size_t n);
	double eps;                      /* the margin of ambiguity */
	unsigned flags;
	double k[32];                    /* the case's numbers */
	/* set when run */
	probe pr[MAXPROBES];
	int npr;
	double tmin;
	int w, h;
	size_t namb;
	double parse_ms;                 /* vc_scene_parse, compile included */
	tally res[NSCHED];
	char note[160];                  /* a line for the report */
	bool failed;
};

static void add_probe(hcase *c, int x, int y, int kind, double t, double nx,
                      double ny, double nz, double ttol)
{
	probe *p = &c->pr[c->npr++];
	memset(p, 0, sizeof *p);
	p->x = x;
	p->y = y;
	p->kind = kind;
	p->t = t;
	v3_set(p->n, nx, ny, nz);
	v3_normalize(p->n);
	p->ttol = ttol;
}

static void cam_text(sbuf *b, int w, int h, const double eye[3],
                   const double target[3], const double up[3], double fov)
{
	sb_add(b, "image %d %d\ncamera { eye", w, h);
	sb_v3(b, eye[0], eye[1], eye[2]);
	sb_add(b, "target");
	sb_v3(b, target[0], target[1], target[2]);
	sb_add(b, "up");
	sb_v3(b, up[0], up[1], up[2]);
	sb_add(b, "fov %.17g }\n", fov);
}

static const double UPZ[3] = { 0, 0, 1 };

/* k[0..2] eye, k[3..5] target, k[6..8] up: the usual 97 x 97 view. */
static void std_camera(hcase *c, sbuf *b)
{
	c->w = c->h = 97;
	cam_text(b, 97, 97, c->k, c->k + 3, c->k + 6, 30);
	sb_add(b, "light { position 5 -10 8 }\n");
}

#define CENTRE 48  /* the centre pixel of 97 x 97: its ray is the view axis */

/* ---- single primitives ---- */

/* k[10..13]: centre, radius */
static void rf_sphere(const hcase *c, const double o[3], const double d[3],
                      answer *a)
{
	spans s;
	iv_sphere(o, d, c->k + 10, c->k[13], c->eps, &s);
	first_hit(&s, c->tmin, c->eps, a);
}

static void sc_sphere(hcase *c, sbuf *b)
{
	std_camera(c, b);
	sb_add(b, "object sphere { center");
	sb_v3(b, c->k[10], c->k[11], c->k[12]);
	sb_add(b, "radius %.17g }\n", c->k[13]);
}

/* Tangent sphere: eye (0,-10,1) looking along +y; the unit sphere's top
 * point (0,0,1) is on the centre ray, so it touches the sphere exactly
 * (discriminant 0 in double).  With radius r = 1 + 1e-12 the centre ray
 * crosses it at y = -sqrt(r^2 - 1): t = 10 - sqrt((r-1)(r+1)), normal
 * (0, -sqrt(r^2-1), 1)/r; with r = 1 - 1e-12 it misses.  The root of a ray
 * this close to tangency moves by r / sqrt(r^2 - h^2) ~ 7e5 times any
 * rounding of the geometry (1e-16), so t is asserted to 1e-9. */
static void sc_tangent_sphere(hcase *c, sbuf *b)
{
	double r = c->k[13];
	sc_sphere(c, b);
	if (r == 1) {
		add_probe(c, CENTRE, CENTRE, A_EITHER, 10, 0, 0, 1, 1e-9);
	} else if (r > 1) {
		double e = sqrt((r - 1) * (r + 1));
		add_probe(c, CENTRE, CENTRE, A_HIT, 10 - e, 0, -e, 1, 1e-9);
	} else {
		add_probe(c, CENTRE, CENTRE, A_MISS, 0, 0, 0, 0, 0);
	}
}

/* k[10..12] from, k[13..15] to, k[16] r0, k[17] r1 */
static void rf_cone(const hcase *c, const double o[3], const double d[3],
                    answer *a)
{
	spans s;
	iv_cone(o, d, c->k + 10, c->k + 13, c->k[16], c->k[17], c->eps, &s);
	first_hit(&s, c->tmin, c->eps, a);
}

static void sc_cone(hcase *c, sbuf *b)
{
	std_camera(c, b);
	bool cyl = c->k[16] == c->k[17];
	sb_add(b, "object %s { from", cyl ? "cylinder" : "cone");
	sb_v3(b, c->k[10], c->k[11], c->k[12]);
	sb_add(b, "to");
	sb_v3(b, c->k[13], c->k[14], c->k[15]);
	if (cyl)
		sb_add(b, "radius %.17g }\n", c->k[16]);
	else
		sb_add(b, "radius %.17g %.17g }\n", c->k[16], c->k[17]);
}

/* Tangent cylinder: eye (-10,1,0) looking along +x at the cylinder
 * x^2 + y^2 = r^2, |z| <= 1.  Every ray of the centre column lies in the
 * plane y = 1 (its y component is exactly 0), so for r = 1 all of them
 * touch the side along the line (0, 1, z).  r = 1 + 1e-12: the centre ray
 * enters at x = -sqrt(r^2 - 1): t = 10 - sqrt((r-1)(r+1)), normal
 * (-sqrt(r^2-1), 1, 0)/r. */
static void sc_tangent_cylinder(hcase *c, sbuf *b)
{
	double r = c->k[16];
	sc_cone(c, b);
	if (r == 1) {
		add_probe(c, CENTRE, CENTRE, A_EITHER, 10, 0, 1, 0, 1e-9);
		/* pixel (48,30): direction (1, 0, sy)/|..| with sy = (1 - 61/97)
		 * tan 15 deg (lang/GRAMMAR.md), touching at x = 0, z = 10 sy */
		double sy = (1 - 61.0 / 97) * tan(15 * 3.14159265358979323846 / 180);
		add_probe(c, CENTRE, 30, A_EITHER, 10 * sqrt(1 + sy * sy), 0, 1, 0,
		          1e-9);
	} else if (r > 1) {
		double e = sqrt((r - 1) * (r + 1));
		add_probe(c, CENTRE, CENTRE, A_HIT, 10 - e, -e, 1, 0, 1e-9);
	} else {
		add_probe(c, CENTRE, CENTRE, A_MISS, 0, 0, 0, 0, 0);
	}
}

/* Axial rays.  Cylinder z in [0,2], r 1, eye (0,0,10) looking down: the
 * centre ray runs down the axis (the side's quadratic has a = 0 and b = 0)
 * and meets the top cap at t = 8 with normal +z.  The oblique one runs
 * along the axis (1,2,2)/3 of a cylinder from the origin to (1,2,2), from
 * 10 beyond its end: t = 10, normal (1,2,2)/3. */
static void sc_axial(hcase *c, sbuf *b)
{
	sc_cone(c, b);
	double a[3], g[3];
	v3_sub(a, c->k + 13, c->k + 10);
	v3_normalize(a);
	v3_copy(g, c->k + 13);
	add_probe(c, CENTRE, CENTRE, A_HIT, v3_dist(c->k, g), a[0], a[1], a[2],
	          1e-12);
}

/* Apexes of the cone from the origin (radius 1) to (0,0,1) (radius 0).
 * Down the axis from (0,0,10): the apex at t = 9.  Horizontally from
 * (10,0,1): the ray touches the cone at the apex only (t = 10, or a
 * miss).  From (3,0,5) towards the apex: inside the cone's half-angle of
 * 45 degrees (tan = 3/4), so the ray meets the apex at t = 5 and goes on
 * inside the solid.  At the apex the side has no gradient; the normal
 * there is the axis, out of the apex: (0,0,1). */
static void sc_apex(hcase *c, sbuf *b)
{
	sc_cone(c, b);
	int kind = c->k[20] == 1 ? A_EITHER : A_HIT;
	add_probe(c, CENTRE, CENTRE, kind, v3_dist(c->k, c->k + 13), 0, 0, 1,
	          1e-9);
}

/* Degenerate cones, seen down the view axis at the centre pixel:
 *  - a needle, radius 1e-6 at z = 0 to 0 at z = 1, seen from (10,0,0.5):
 *    the centre ray crosses its axis at z = 0.5, where the radius is 5e-7:
 *    t = 10 - 5e-7, normal (1, 0, 1e-6)/|..| (the radius falls by 1e-6
 *    per unit of z);
 *  - radius 1 to 1e-9, seen from (0,0,10): the centre ray hits the top
 *    cap, a disc of radius 1e-9, at t = 9, normal +z;
 *  - radius 1 to 1 + 1e-6 (the apex 1e6 away), seen from (10,0,0.5):
 *    t = 10 - (1 + 0.5 (r1 - 1)), normal (1, 0, -(r1 - 1))/|..|. */
static void sc_degenerate_cone(hcase *c, sbuf *b)
{
	sc_cone(c, b);
	double r0 = c->k[16], r1 = c->k[17];
	if (r0 == 1e-6)
		add_probe(c, CENTRE, CENTRE, A_HIT, 10 - 5e-7, 1, 0, 1e-6, 1e-12);
	else if (r1 < r0)
		add_probe(c, CENTRE, CENTRE, A_HIT, 9, 0, 0, 1, 1e-12);
	else
		add_probe(c, CENTRE, CENTRE, A_HIT, 10 - (1 + 0.5 * (r1 - 1)), 1, 0,
		          -(r1 - 1), 1e-12);
}

/* k[10..15] the box */
static void rf_box(const hcase *c, const double o[3], const double d[3],
                   answer *a)
{
	spans s;
	iv_box(o, d, c->k + 10, c->k + 13, c->eps, &s);
	first_hit(&s, c->tmin, c->eps, a);
}

static void sc_box(hcase *c, sbuf *b)
{
	std_camera(c, b);
	sb_add(b, "object box { min");
	sb_v3(b, c->k[10], c->k[11], c->k[12]);
	sb_add(b, "max");
	sb_v3(b, c->k[13], c->k[14], c->k[15]);
	sb_add(b, "}\n");
}

/* Rays parallel to a face.  The box [-1,1]^3 seen from (0,-10,z0) along
 * +y: the centre row is horizontal (its z component is exactly 0), so it
 * runs parallel to the top face z = 1 at z0.  z0 = 1 - 1e-12: inside the
 * top face's slab, the centre ray hits the front face y = -1 at t = 9,
 * normal -y, 1e-12 below the edge.  z0 = 1 + 1e-12: it misses. */
static void sc_parallel_face(hcase *c, sbuf *b)
{
	sc_box(c, b);
	if (c->k[2] < 1)
		add_probe(c, CENTRE, CENTRE, A_HIT, 9, 0, -1, 0, 1e-12);
	else
		add_probe(c, CENTRE, CENTRE, A_MISS, 0, 0, 0, 0, 0);
}

/* A wall [-1,1] x [-1e-6,1e-6] x [-1,1]: 2e-6 thick, 1e-6 of its size.
 * Seen from (3,-8,2) (or (-3,8,2)) towards the origin, the centre ray
 * meets the near face y = -+1e-6 where y(t) = -+(8 - t 8/sqrt(77)):
 * t = (8 - 1e-6) sqrt(77)/8, normal -+y; the far face is 2e-6 behind and
 * must not show.  Edge-on from (10,0,0.3) along -x, the centre column has
 * y = 0 exactly and hits the side face x = 1: t = 9, normal +x at the
 * centre pixel; every other column misses. */
static void sc_thin_wall(hcase *c, sbuf *b)
{
	sc_box(c, b);
	double ey = c->k[1];
	if (ey != 0)
		add_probe(c, CENTRE, CENTRE, A_HIT, (8 - 1e-6) * sqrt(77.0) / 8, 0,
		          ey < 0 ? -1 : 1, 0, 1e-12);
	else
		add_probe(c, CENTRE, CENTRE, A_HIT, 9, 1, 0, 0, 1e-12);
}

/* Rays parallel to a half-space's plane: the floor z <= 0 and a wall
 * [-5,5] x [5,6] x [-1,3], eye at height z0 = +-1e-12 looking along +y.
 * The centre row runs parallel to the floor.  Above it (z0 = 1e-12), the
 * centre ray reaches the wall: t = 15, normal -y.  Below it (z0 = -1e-12),
 * the eye is inside the solid and the centre ray never leaves it (it runs
 * inside the floor, through the wall): a miss.  Rays going down from above
 * enter the floor, and rays going up from below leave it, within 2e-10 of
 * the eye, closer than the tolerance (~5.7e-9): by the documented rule
 * (roots in (tol, inf)) those are the eye's own surface, not hits. */
static void rf_parallel_half(const hcase *c, const double o[3],
                             const double d[3], answer *a)
{
	static const double nz[3] = { 0, 0, 1 };
	const double lo[3] = { -5, 5, -1 }, hi[3] = { 5, 6, 3 };
	spans f, w, u;
	iv_half(o, d, nz, 0, c->eps, &f);
	iv_box(o, d, lo, hi, c->eps, &w);
	iv_op(OP_UNION, &f, &w, c->eps, &u);
	first_hit(&u, c->tmin, c->eps, a);
}

static void sc_parallel_half(hcase *c, sbuf *b)
{
	std_camera(c, b);
	sb_add(b, "object plane { normal 0 0 1 offset 0 }\n"
	          "object box { min -5 5 -1 max 5 6 3 }\n");
	if (c->k[2] > 0)
		add_probe(c, CENTRE, CENTRE, A_HIT, 15, 0, -1, 0, 1e-12);
	else
		add_probe(c, CENTRE, CENTRE, A_MISS, 0, 0, 0, 0, 0);
}

/* ---- coincident faces ---- */

/* [0,2]x[0,1]x[0,1] minus [1,2]x[0,1]x[0,1]: the unit cube.  The removed
 * half shares five of its planes with the minuend (x = 2, y = 0, y = 1,
 * z = 0, z = 1): none of them may show beyond x = 1, and the cut face
 * x = 1 (a face of the subtrahend) is the cube's +x face.  Optionally
 * under `rotate 17 29 41 translate 0.3 -0.7 0.2` (k[20] = 1), so that the
 * planes coincide only up to rounding. */
static void rf_cube_cut(const hcase *c, const double o[3], const double d[3],
                        answer *a)
{
	const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
	double ol[3] = { o[0], o[1], o[2] }, dl[3] = { d[0], d[1], d[2] };
	double r[9];
	spans s;
	if (c->k[20] == 1) {
		const double t[3] = { 0.3, -0.7, 0.2 };
		double q[3];
		rotation(r, 17, 29, 41);
		v3_sub(q, o, t);
		mat_tvec(ol, r, q);
		mat_tvec(dl, r, d);
	}
	iv_box(ol, dl, lo, hi, c->eps, &s);
	if (c->k[20] == 1) {
		double rt[9];
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				rt[3 * i + j] = r[3 * j + i];
		sp_normals_to_world(&s, rt);
	}
	first_hit(&s, c->tmin, c->eps, a);
}

static void sc_cube_cut(hcase *c, sbuf *b)
{
	std_camera(c, b);
	sb_add(b, "object difference {\n"
	          "  box { min 0 0 0 max 2 1 1 }\n"
	          "  box { min 1 0 0 max 2 1 1 }\n"
	          "%s}\n",
	       c->k[20] == 1 ? "  rotate 17 29 41 translate 0.3 -0.7 0.2\n" : "");
}

/* The box [-1,1]^3 with a pocket [0.5,1] x [-0.5,0.5]^2 cut into its
 * face x = 1 by a box whose face x = 1 lies in that face. */
static void rf_pocket(const hcase *c, const double o[3], const double d[3],
                      answer *a)
{
	const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
	const double plo[3] = { 0.5, -0.5, -0.5 }, phi[3] = { 1, 0.5, 0.5 };
	spans s1, s2, s;
	iv_box(o, d, lo, hi, c->eps, &s1);
	iv_box(o, d, plo, phi, c->eps, &s2);
	iv_op(OP_DIFF, &s1, &s2, c->eps, &s);
	first_hit(&s, c->tmin, c->eps, a);
}

static void sc_pocket(hcase *c, sbuf *b)
{
	std_camera(c, b);
	sb_add(b, "object difference {\n"
	          "  box { min -1 -1 -1 max 1 1 1 }\n"
	          "  box { min 0.5 -0.5 -0.5 max 1 0.5 0.5 }\n"
	          "}\n");
}

/* [0,1]^3 u [1,2] x [0,1] x [0,z1]: with z1 = 1 the box [0,2]x[0,1]^2
 * (the shared face x = 1 is inside it); with z1 = 0.5 a step whose riser
 * x = 1, z in [0.5, 1] is the only visible part of that plane. */
static void rf_box_union(const hcase *c, const double o[3], const double d[3],
                         answer *a)
{
	const double lo1[3] = { 0, 0, 0 }, hi1[3] = { 1, 1, 1 };
	const double lo2[3] = { 1, 0, 0 }, hi2[3] = { 2, 1, c->k[20] };
	spans s1, s2, s;
	if (c->k[20] == 1) {
		const double hi[3] = { 2, 1, 1 };
		iv_box(o, d, lo1, hi, c->eps, &s);
	} else {
		iv_box(o, d, lo1, hi1, c->eps, &s1);
		iv_box(o, d, lo2, hi2, c->eps, &s2);
		iv_op(OP_UNION, &s1, &s2, c->eps, &s);
	}
	first_hit(&s, c->tmin, c->eps, a);
}

static void sc_box_union(hcase *c, sbuf *b)
{
	std_camera(c, b);
	sb_add(b, "object union {\n"
	          "  box { min 0 0 0 max 1 1 1 }\n"
	          "  box { min 1 0 0 max 2 1 %.17g }\n"
	          "}\n", c->k[20]);
}

/* Stacked cylinders on the z axis: r0 on z in [0,1] and r1 on [1, z1].
 * Equal radii (k[20] = 1, 1, 2): one cylinder z in [0,2].  Unequal
 * (0.5, 1, 1.5) seen from below: the underside of the top one is an
 * annulus at z = 1, around the lower one's top cap, which is inside. */
static void rf_stacked(const hcase *c, const double o[3], const double d[3],
                       answer *a)
{
	const double f0[3] = { 0, 0, 0 }, f1[3] = { 0, 0, 1 };
	const double f2[3] = { 0, 0, c->k[22] };
	spans s1, s2, s;
	if (c->k[20] == c->k[21]) {
		iv_cone(o, d, f0, f2, c->k[20], c->k[20], c->eps, &s);
	} else {
		iv_cone(o, d, f0, f1, c->k[20], c->k[20], c->eps, &s1);
		iv_cone(o, d, f1, f2, c->k[21], c->k[21], c->eps, &s2);
		iv_op(OP_UNION, &s1, &s2, c->eps, &s);
	}
	first_hit(&s, c->tmin, c->eps, a);
}

static void sc_stacked(hcase *c, sbuf *b)
{
	std_camera(c, b);
	sb_add(b, "object union {\n"
	          "  cylinder { from 0 0 0 to 0 0 1 radius %.17g }\n"
	          "  cylinder { from 0 0 1 to 0 0 %.17g radius %.17g }\n"
	          "}\n", c->k[20], c->k[22], c->k[21]);
}

/* A cylinder r 1, z in [0,2], minus a blind hole r 0.5, z in [1,2]: the
 * hole's top cap lies in the outer top cap and must not close it. */
static void rf_blind_hole(const hcase *c, const double o[3], const double d[3],
                          answer *a)
{
	const double f0[3] = { 0, 0, 0 }, f1[3] = { 0, 0, 1 }, f2[3] = { 0, 0, 2 };
	spans s1, s2, s;
	iv_cone(o, d, f0, f2, 1, 1, c->eps, &s1);
	iv_cone(o, d, f1, f2, 0.5, 0.5, c->eps, &s2);
	iv_op(OP_DIFF, &s1, &s2, c->eps, &s);
	first_hit(&s, c->tmin, c->eps, a);
}

static void sc_blind_hole(hcase *c, sbuf *b)
{
	std_camera(c, b);
	sb_add(b, "object difference {\n"
	          "  cylinder { from 0 0 0 to 0 0 2 radius 1 }\n"
	          "  cylinder { from 0 0 1 to 0 0 2 radius 0.5 }\n"
	          "}\n");
}

/* ---- tangent solids, thin walls, small holes ---- */

/* Unit spheres at (-1,0,0) and (1,0,0), touching at the origin; seen from
 * (0,-10,0), the centre ray is tangent to both there (t = 10, or a miss).
 * Their intersection is that point alone: every other pixel misses. */
static void rf_tangent_pair(const hcase *c, const double o[3],
                            const double d[3], answer *a)
{
	const double c1[3] = { -1, 0, 0 }, c2[3] = { 1, 0, 0 };
	spans s1, s2, s;
	iv_sphere(o, d, c1, 1, c->eps, &s1);
	iv_sphere(o, d, c2, 1, c->eps, &s2);
	iv_op(c->k[20] == 0 ? OP_UNION : OP_INTER, &s1, &s2, c->eps, &s);
	first_hit(&s, c->tmin, c->eps, a);
}

static void sc_tangent_pair(hcase *c, sbuf *b)
{
	std_camera(c, b);
	sb_add(b, "object %s {\n"
	          "  sphere { center -1 0 0 radius 1 }\n"
	          "  sphere { center 1 0 0 radius 1 }\n"
	          "}\n", c->k[20] == 0 ? "union" : "intersection");
	add_probe(c, CENTRE, CENTRE, A_EITHER, 10, 0, 0, 0, 1e-9);
}

/* A plate [-2,2]^2 x [-0.2,0] with holes of radius k[20] (vertical
 * cylinders through k[21..]: x y pairs, k[20 + 1 + 2 n]), above a floor
 * [-3,3]^2 x [-2,-1]. */
static void rf_plate(const hcase *c, const double o[3], const double d[3],
                     answer *a)
{
	const double plo[3] = { -2, -2, -0.2 }, phi[3] = { 2, 2, 0 };
	const double flo[3] = { -3, -3, -2 }, fhi[3] = { 3, 3, -1 };
	spans p, h, t, f, s;
	iv_box(o, d, plo, phi, c->eps, &p);
	for (int i = 0; i < (int)c->k[19]; i++) {
		double f0[3] = { c->k[21 + 2 * i], c->k[22 + 2 * i], -1 };
		double f1[3] = { f0[0], f0[1], 1 };
		iv_cone(o, d, f0, f1, c->k[20], c->k[20], c->eps, &h);
		iv_op(OP_DIFF, &p, &h, c->eps, &t);
		p = t;
	}
	iv_box(o, d, flo, fhi, c->eps, &f);
	iv_op(OP_UNION, &p, &f, c->eps, &s);
	first_hit(&s, c->tmin, c->eps, a);
}

static void plate_text(const hcase *c, sbuf *b)
{
	sb_add(b, "object difference {\n  box { min -2 -2 -0.2 max 2 2 0 }\n");
	for (int i = 0; i < (int)c->k[19]; i++) {
		sb_add(b, "  cylinder { from");
		sb_v3(b, c->k[21 + 2 * i], c->k[22 + 2 * i], -1);
		sb_add(b, "to");
		sb_v3(b, c->k[21 + 2 * i], c->k[22 + 2 * i], 1);
		sb_add(b, "radius %.17g }\n", c->k[20]);
	}
	sb_add(b, "}\nobject box { min -3 -3 -2 max 3 3 -1 }\n");
}

/* A hole of radius 1e-3 on the view axis, seen from (0,0,10): a pixel is
 * 0.055 wide there.  The centre ray goes down the hole's axis to the
 * floor: t = 11, normal +z. */
static void sc_hole_axis(hcase *c, sbuf *b)
{
	std_camera(c, b);
	c->k[19] = 1;
	c->k[20] = 1e-3;
	c->k[21] = c->k[22] = 0;
	plate_text(c, b);
	add_probe(c, CENTRE, CENTRE, A_HIT, 11, 0, 0, 1, 1e-12);
}

/* Holes of radius 2e-3 whose axes pass through the points where the rays
 * of pixels (20,30), (70,60) and (33,80) cross the top z = 0, at t0 =
 * -o_z/d_z.  Such a ray enters its hole on the axis and, being oblique,
 * meets the wall when it has moved r across: at t0 + r/|d_xy|, with the
 * normal pointing back to the axis, -d_xy/|d_xy| (the bottom z = -0.2 is
 * much further: |d_z| r/|d_xy| < 0.02). */
static void sc_hole_oblique(hcase *c, sbuf *b)
{
	static const int px[3][2] = { { 20, 30 }, { 70, 60 }, { 33, 80 } };
	sbuf cam;
	sb_init(&cam);
	std_camera(c, &cam);
	sb_add(&cam, "object sphere { }\n");
	vc_scene *s = vc_scene_new();
	if (!s || vc_scene_parse(s, cam.p, cam.n, "camera")) {
		fprintf(stderr, "hard: camera scene failed\n");
		exit(2);
	}
	c->k[19] = 3;
	c->k[20] = 2e-3;
	double o[3], d[3], t0[3];
	for (int i = 0; i < 3; i++) {
		vc_pixel_ray(s, px[i][0], px[i][1], o, d);
		t0[i] = -o[2] / d[2];
		c->k[21 + 2 * i] = o[0] + t0[i] * d[0];
		c->k[22 + 2 * i] = o[1] + t0[i] * d[1];
		double l = hypot(d[0], d[1]);
		add_probe(c, px[i][0], px[i][1], A_HIT, t0[i] + c->k[20] / l,
		          -d[0] / l, -d[1] / l, 0, 1e-9);
	}
	vc_scene_destroy(s);
	free(cam.p);
	std_camera(c, b);
	plate_text(c, b);
}

/* ---- scale and position ----
 *
 * The same solid, written with every coordinate mapped p -> k p + T (each
 * number correctly rounded by printf and strtod), and the camera and light
 * mapped alike:
 *   union { difference { box [-1,1]^3, sphere (0,0,1) r 0.7 },
 *           cylinder (1.5,0,-1) -> (1.5,0,0.5) r 0.3 }
 * seen from (4,-5,3.5) towards (0.2,0,0).  k[20] = k, k[21..23] = T. */
static void base_geometry(const double o[3], const double d[3], double eps,
                          spans *s)
{
	const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
	const double sc[3] = { 0, 0, 1 };
	const double f0[3] = { 1.5, 0, -1 }, f1[3] = { 1.5, 0, 0.5 };
	spans b, p, q, cy;
	iv_box(o, d, lo, hi, eps, &b);
	iv_sphere(o, d, sc, 0.7, eps, &p);
	iv_op(OP_DIFF, &b, &p, eps, &q);
	iv_cone(o, d, f0, f1, 0.3, 0.3, eps, &cy);
	iv_op(OP_UNION, &q, &cy, eps, s);
}

static void rf_scaled(const hcase *c, const double o[3], const double d[3],
                      answer *a)
{
	double k = c->k[20], ob[3];
	for (int i = 0; i < 3; i++)
		ob[i] = (o[i] - c->k[21 + i]) / k;  /* o - T is exact */
	spans s;
	base_geometry(ob, d, c->eps / k, &s);
	first_hit(&s, c->tmin / k, c->eps / k, a);
	a->t *= k;
}

static void mapped(sbuf *b, const hcase *c, double x, double y, double z)
{
	double k = c->k[20];
	sb_v3(b, k * x + c->k[21], k * y + c->k[22], k * z + c->k[23]);
}

static void scaled_text(const hcase *c, sbuf *b)
{
	double k = c->k[20];
	sb_add(b, "image 97 97\ncamera { eye");
	mapped(b, c, 4, -5, 3.5);
	sb_add(b, "target");
	mapped(b, c, 0.2, 0, 0);
	sb_add(b, "up 0 0 1 fov 30 }\nlight { position");
	mapped(b, c, 5, -8, 9);
	sb_add(b, "}\nobject union {\n  difference {\n    box { min");
	mapped(b, c, -1, -1, -1);
	sb_add(b, "max");
	mapped(b, c, 1, 1, 1);
	sb_add(b, "}\n    sphere { center");
	mapped(b, c, 0, 0, 1);
	sb_add(b, "radius %.17g }\n  }\n  cylinder { from", 0.7 * k);
	mapped(b, c, 1.5, 0, -1);
	sb_add(b, "to");
	mapped(b, c, 1.5, 0, 0.5);
	sb_add(b, "radius %.17g }\n}\n", 0.3 * k);
}

static void sc_scaled(hcase *c, sbuf *b)
{
	c->w = c->h = 97;
	scaled_text(c, b);
}

/* Scale agreement, on the exact trace in double precision, against the
 * scene at k = 1, T = 0: the same hit or miss and surface ID at every
 * pixel whose answer is not ambiguous, and where the ray meets the
 * surface at |n.d| >= 0.05 (a root's error grows as 1/|n.d|):
 *   |t/k - t1| <= 1e-12 t1 and |n - n1| <= 1e-12 at scale k (T = 0):
 *     every coordinate and every intermediate result scales with k up
 *     to relative rounding, about 10 operations of 1.1e-16 each,
 *     amplified by 1/|n.d| <= 20: a few 1e-14; the bound leaves a factor
 *     of 10-100 and would catch any absolute epsilon in the pipeline;
 *   |t - t1| <= 16 ulp(|T|) / |n.d| and |n - n1| <= 1e-6 at offset T:
 *     each input coordinate is rounded to 0.5 ulp(|T|) (1e7 + 0.3 is not
 *     a double), and the surface and ray arithmetic subtract numbers of
 *     size |T|, adding an ulp or so each: a few ulp(|T|) of position
 *     error along the normal, 16 ulp(1e7) = 3e-8 with room to spare; a
 *     normal computed from such points is off by that over the feature
 *     size (0.3): 1e-7. */
static bool ex_scaled(hcase *c, vc_scene *s, char *msg, size_t n)
{
	hcase base = *c;
	base.k[20] = 1;
	base.k[21] = base.k[22] = base.k[23] = 0;
	sbuf b;
	sb_init(&b);
	scaled_text(&base, &b);
	vc_scene *s1 = vc_scene_new();
	bool ok = true;
	if (!s1 || vc_scene_parse(s1, b.p, b.n, "base")) {
		snprintf(msg, n, "base scene failed");
		free(b.p);
		vc_scene_destroy(s1);
		return false;
	}
	free(b.p);
	csg_scratch w, w1;
	if (csg_scratch_init(s, &w) || csg_scratch_init(s1, &w1)) {
		snprintf(msg, n, "out of memory");
		return false;
	}
	double k = c->k[20], T = v3_len(c->k + 21), worst_t = 0, worst_n = 0;
	double ttol = T > 0 ? 16 * ulp(T) : 1e-12;
	double ntol = T > 0 ? 1e-6 : 1e-12;
	size_t compared = 0;
	for (int y = 0; y < c->h && ok; y++)
		for (int x = 0; x < c->w && ok; x++) {
			double o[3], d[3], o1[3], d1[3], p[3], p1[3], nn[3], n1[3];
			answer a;
			vc_pixel_ray(s, x, y, o, d);
			vc_pixel_ray(s1, x, y, o1, d1);
			c->ref(c, o, d, &a);
			if (a.kind == A_EITHER)
				continue;
			csg_hit h, h1;
			bool hit = csg_first_hit(s, &w, o, d, s->tol, INFINITY, &h);
			bool hit1 = csg_first_hit(s1, &w1, o1, d1, s1->tol, INFINITY,
			                          &h1);
			if (hit != hit1 || (hit && h.surf != h1.surf)) {
				snprintf(msg, n, "pixel (%d,%d): %s surface %d, at scale 1 "
				         "%s %d",
				         x, y, hit ? "hit" : "miss", hit ? h.surf : -1,
				         hit1 ? "hit" : "miss", hit1 ? h1.surf : -1);
				ok = false;
				break;
			}
			if (!hit)
				continue;
			v3_madd(p, o, h.t, d);
			v3_madd(p1, o1, h1.t, d1);
			csg_normal(s, &h, p, nn);
			csg_normal(s1, &h1, p1, n1);
			double cosi = fabs(v3_dot(n1, d1));
			if (cosi < 0.05)
				continue;
			compared++;
			double et, lim;
			if (T > 0) {
				et = fabs(h.t - h1.t) * cosi;
				lim = ttol;
			} else {
				et = fabs(h.t / k - h1.t) / h1.t;
				lim = ttol;
			}
			double en = v3_dist(nn, n1);
			worst_t = fmax(worst_t, et);
			worst_n = fmax(worst_n, en);
			if (et > lim || en > ntol) {
				snprintf(msg, n, "pixel (%d,%d): t %.17g vs %.17g at scale 1, "
				         "normal off by %.3g", x, y, h.t, h1.t, en);
				ok = false;
			}
		}
	if (T > 0)
		snprintf(c->note, sizeof c->note, "%zu pixels: max |dt|.|n.d| = %.3g "
		         "(%.2f ulp(%.0e)), max |dn| = %.3g", compared, worst_t,
		         worst_t / ulp(T), T, worst_n);
	else
		snprintf(c->note, sizeof c->note, "%zu pixels: max |t/k - t1|/t1 = "
		         "%.3g, max |dn| = %.3g", compared, worst_t, worst_n);
	csg_scratch_free(s, &w);
	csg_scratch_free(s1, &w1);
	vc_scene_destroy(s1);
	return ok;
}

/* ---- transforms ---- */

/* The unit sphere under `scale 1 2 3`, then `rotate 20 0 30 translate 0.5
 * -0.25 1` when k[20] = 1: the ellipsoid x^2 + y^2/4 + z^2/9 <= 1 in its
 * own frame.  Its point p = (1,2,3)/sqrt(3) has the gradient (x, y/4,
 * z/9) * 2 ~ (6,3,2): normal (6,3,2)/7, the naive M n would be (1,2,3)/..
 * The eye is at p + 10 e, e = (2,-1,1)/sqrt(6) (e.n = 11/(7 sqrt 6) > 0,
 * so p is where the ray enters): t = 10, normal (6,3,2)/7, both mapped by
 * the rotation when there is one. */
static void ellipsoid_frame(const hcase *c, double r[9], double tr[3])
{
	if (c->k[20] == 1) {
		rotation(r, 20, 0, 30);
		v3_set(tr, 0.5, -0.25, 1);
	} else {
		rotation(r, 0, 0, 0);
		v3_set(tr, 0, 0, 0);
	}
}

static void rf_ellipsoid(const hcase *c, const double o[3], const double d[3],
                         answer *a)
{
	double r[9], tr[3], q[3], ol[3], dl[3], m[9];
	static const double zero[3] = { 0, 0, 0 };
	ellipsoid_frame(c, r, tr);
	v3_sub(q, o, tr);
	mat_tvec(ol, r, q);
	mat_tvec(dl, r, d);
	for (int i = 0; i < 3; i++) {
		ol[i] /= (double)(i + 1);
		dl[i] /= (double)(i + 1);
	}
	spans s;
	iv_sphere(ol, dl, zero, 1, c->eps, &s);
	/* world -> local linear map: S^-1 R^T */
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			m[3 * i + j] = r[3 * j + i] / (double)(i + 1);
	sp_normals_to_world(&s, m);
	first_hit(&s, c->tmin, c->eps, a);
}

static void sc_ellipsoid(hcase *c, sbuf *b)
{
	double r[9], tr[3], p[3], n[3], e[3], eye[3];
	ellipsoid_frame(c, r, tr);
	double k = 1 / sqrt(3.0);
	double pl[3] = { k, 2 * k, 3 * k }, nl[3] = { 6.0 / 7, 3.0 / 7, 2.0 / 7 };
	double el[3] = { 2 / sqrt(6.0), -1 / sqrt(6.0), 1 / sqrt(6.0) };
	mat_vec(p, r, pl);
	v3_add(p, p, tr);
	mat_vec(n, r, nl);
	mat_vec(e, r, el);
	v3_madd(eye, p, 10, e);
	c->w = c->h = 97;
	cam_text(b, 97, 97, eye, p, UPZ, 30);
	sb_add(b, "light { position 5 -10 8 }\n"
	          "object sphere { radius 1 scale 1 2 3 %s}\n",
	       c->k[20] == 1 ? "rotate 20 0 30 translate 0.5 -0.25 1 " : "");
	add_probe(c, CENTRE, CENTRE, A_HIT, 10, n[0], n[1], n[2], 1e-12);
}

/* The cylinder x^2 + y^2 <= 1, |z| <= 1 under `scale 2 1 1`: x^2/4 + y^2
 * <= 1.  At p = (2 cos 60, sin 60, 0.3) = (1, sqrt(3)/2, 0.3) the gradient
 * is (x/2, 2y, 0) ~ (1/4, sqrt(3)/2, 0).  Eye p + 10 e, e = (1,1,0.2)/|..|:
 * t = 10 at the centre pixel. */
static void rf_elliptic(const hcase *c, const double o[3], const double d[3],
                        answer *a)
{
	const double f0[3] = { 0, 0, -1 }, f1[3] = { 0, 0, 1 };
	const double m[9] = { 0.5, 0, 0, 0, 1, 0, 0, 0, 1 };
	double ol[3] = { o[0] / 2, o[1], o[2] }, dl[3] = { d[0] / 2, d[1], d[2] };
	spans s;
	iv_cone(ol, dl, f0, f1, 1, 1, c->eps, &s);
	sp_normals_to_world(&s, m);
	first_hit(&s, c->tmin, c->eps, a);
}

static void sc_elliptic(hcase *c, sbuf *b)
{
	double p[3] = { 1, sqrt(3.0) / 2, 0.3 }, e[3] = { 1, 1, 0.2 }, eye[3];
	v3_normalize(e);
	v3_madd(eye, p, 10, e);
	c->w = c->h = 97;
	cam_text(b, 97, 97, eye, p, UPZ, 30);
	sb_add(b, "light { position 5 -10 8 }\n"
	          "object cylinder { from 0 0 -1 to 0 0 1 radius 1\n"
	          "                  scale 2 1 1 }\n");
	add_probe(c, CENTRE, CENTRE, A_HIT, 10, 0.25, sqrt(3.0) / 2, 0, 1e-12);
}

/* ---- the eye inside a solid or on its surface ---- */

/* The box [-4,4]^3 minus the ball (2,0,0) r 1.5, eye (-1,0,0) inside the
 * solid looking at the ball's centre: the ray leaves the solid into the
 * cavity at x = 0.5: t = 1.5, normal +x (out of the solid, into the
 * cavity). */
static void rf_cavity(const hcase *c, const double o[3], const double d[3],
                      answer *a)
{
	const double lo[3] = { -4, -4, -4 }, hi[3] = { 4, 4, 4 };
	const double sc[3] = { 2, 0, 0 };
	spans b, p, s;
	iv_box(o, d, lo, hi, c->eps, &b);
	iv_sphere(o, d, sc, 1.5, c->eps, &p);
	iv_op(OP_DIFF, &b, &p, c->eps, &s);
	first_hit(&s, c->tmin, c->eps, a);
}

static void sc_cavity(hcase *c, sbuf *b)
{
	std_camera(c, b);
	sb_add(b, "object difference {\n"
	          "  box { min -4 -4 -4 max 4 4 4 }\n"
	          "  sphere { center 2 0 0 radius 1.5 }\n"
	          "}\n");
	add_probe(c, CENTRE, CENTRE, A_HIT, 1.5, 1, 0, 0, 1e-12);
}

/* Probes of the eye cases: k[20] t, k[21..23] n, or a miss when t = 0. */
static void sc_eye_sphere(hcase *c, sbuf *b)
{
	sc_sphere(c, b);
	add_probe(c, CENTRE, CENTRE, c->k[20] > 0 ? A_HIT : A_MISS, c->k[20],
	          c->k[21], c->k[22], c->k[23], 1e-12);
}

static void sc_eye_box(hcase *c, sbuf *b)
{
	sc_box(c, b);
	add_probe(c, CENTRE, CENTRE, A_HIT, c->k[20], c->k[21], c->k[22],
	          c->k[23], 1e-12);
}

/* ---- deep CSG ---- */

#define CHAIN 10000

/* S0 - (S1 - (S2 - ... - (S9999 - S10000))), concentric balls of radius
 * r_i = 1 - 0.5 i/10000, seen from their common centre.  The compiled tree
 * cannot be flattened: it is 10,001 deep.  Membership at radius rho is the
 * parity of the spheres outside it... the eye (inside all 10,001) is in
 * the solid because 10,000 is even, and just outside S10000 it is not: the
 * ray leaves the solid at r = 0.5 exactly.  Every pixel: t = 0.5, normal
 * d (outward, along the ray). */
static void rf_chain_right(const hcase *c, const double o[3],
                           const double d[3], answer *a)
{
	(void)c;
	(void)o;
	memset(a, 0, sizeof *a);
	a->kind = A_HIT;
	a->t = 0.5;
	v3_copy(a->n, d);
}

static void sc_chain_right(hcase *c, sbuf *b)
{
	c->w = c->h = 17;
	sb_add(b, "image 17 17\ncamera { eye 0 0 0 target 1 0 0 up 0 0 1 fov 30 }\n"
	          "object\n");
	for (int i = 0; i < CHAIN; i++)
		sb_add(b, "difference { sphere { radius %.17g }\n",
		       1 - 0.5 * i / CHAIN);
	sb_add(b, "sphere { radius 0.5 }\n");
	for (int i = 0; i < CHAIN; i++)
		sb_add(b, "}");
	sb_add(b, "\n");
	add_probe(c, 8, 8, A_HIT, 0.5, 1, 0, 0, 1e-15);
}

/* (((P - S1) - S2) - ... ) - S10000: a plate [-1,1]^2 x [-0.1,0] minus
 * 10,000 balls of radius 0.006 centred on its top at the grid
 * (-0.99 + 0.02 i, -0.99 + 0.02 j): dimples below the pixel size (0.049).
 * The parser nests 10,000 deep; the compiler flattens the chain into the
 * plate minus a balanced union. */
#define GRID 100
static double grid_xy(int i)
{
	return -0.99 + 0.02 * i;
}

static void rf_chain_left(const hcase *c, const double o[3],
                          const double d[3], answer *a)
{
	const double lo[3] = { -1, -1, -0.1 }, hi[3] = { 1, 1, 0 };
	spans p, q, t;
	iv_box(o, d, lo, hi, c->eps, &p);
	/* only balls the ray passes near can matter: those within 0.05 of
	 * its crossing of z = 0 and z = -0.1 */
	double ta = -o[2] / d[2], tb = (-0.1 - o[2]) / d[2];
	double x0 = fmin(o[0] + ta * d[0], o[0] + tb * d[0]) - 0.05;
	double x1 = fmax(o[0] + ta * d[0], o[0] + tb * d[0]) + 0.05;
	double y0 = fmin(o[1] + ta * d[1], o[1] + tb * d[1]) - 0.05;
	double y1 = fmax(o[1] + ta * d[1], o[1] + tb * d[1]) + 0.05;
	for (int i = 0; i < GRID; i++)
		for (int j = 0; j < GRID; j++) {
			double cc[3] = { grid_xy(i), grid_xy(j), 0 };
			if (cc[0] < x0 || cc[0] > x1 || cc[1] < y0 || cc[1] > y1)
				continue;
			iv_sphere(o, d, cc, 0.006, c->eps, &q);
			iv_op(OP_DIFF, &p, &q, c->eps, &t);
			p = t;
		}
	first_hit(&p, c->tmin, c->eps, a);
}

static void sc_chain_left(hcase *c, sbuf *b)
{
	c->w = c->h = 33;
	sb_add(b, "image 33 33\n"
	          "camera { eye 0.05 -0.03 3 target 0 0 0 up 0 1 0 fov 30 }\n"
	          "light { position 1 -2 5 }\nobject\n");
	for (int i = 0; i < GRID * GRID; i++)
		sb_add(b, "difference {\n");
	sb_add(b, "box { min -1 -1 -0.1 max 1 1 0 }\n");
	for (int i = 0; i < GRID; i++)
		for (int j = 0; j < GRID; j++)
			sb_add(b, "sphere { center %.17g %.17g 0 radius 0.006 } }\n",
			       grid_xy(i), grid_xy(j));
}

/* The parser's limit, 20,000 nested solids: S0 - (S1 - (S2 - ... S19999))
 * with S0 the unit ball and Si (i >= 1) balls of radius 0.4 at (3i,0,0),
 * disjoint from S0 and from each other, so that the solid is S0 alone.
 * The compiled tree is 20,000 deep (differences alternate with the unions
 * of their subtrahends: nothing flattens).  Seen from (3 * 19999 + 2, 0, 0)
 * down the row of balls, every pixel misses but the centre one, whose ray
 * passes through all 19,999 of them to S0: t = 3 * 19999 + 1, normal +x. */
#define LIMIT 19999
static void limit_text(sbuf *b, int n)
{
	sb_add(b, "image 17 17\n"
	          "camera { eye %d 0 0 target 0 0 0 up 0 0 1 fov 30 }\n"
	          "object\n", 3 * LIMIT + 2);
	for (int i = 0; i < n; i++)
		sb_add(b, "difference { sphere { center %d 0 0 radius %s }\n", 3 * i,
		       i == 0 ? "1" : "0.4");
	sb_add(b, "sphere { center %d 0 0 radius 0.4 }\n", 3 * n);
	for (int i = 0; i < n; i++)
		sb_add(b, "}");
	sb_add(b, "\n");
}

static void sc_chain_limit(hcase *c, sbuf *b)
{
	c->w = c->h = 17;
	limit_text(b, LIMIT);
	add_probe(c, 8, 8, A_HIT, 3 * LIMIT + 1, 1, 0, 0, 1e-9);
}

/* One level more is refused: VC_ERR_LIMIT at the solid beyond it. */
static bool ex_chain_limit(hcase *c, vc_scene *s, char *msg, size_t n)
{
	vc_info in;
	vc_scene_info(s, &in);
	snprintf(c->note, sizeof c->note, "%lld CSG nodes, compiled depth %lld",
	         (long long)in.csg_nodes, (long long)in.depth);
	if (in.depth != LIMIT + 1) {
		snprintf(msg, n, "compiled depth %lld", (long long)in.depth);
		return false;
	}
	sbuf b;
	sb_init(&b);
	limit_text(&b, LIMIT + 1);
	vc_scene *t = vc_scene_new();
	vc_status st = t ? vc_scene_parse(t, b.p, b.n, "limit") : VC_ERR_NOMEM;
	bool ok = st == VC_ERR_LIMIT &&
	          strstr(vc_scene_error(t)->message, "nesting too deep");
	if (!ok)
		snprintf(msg, n, "%d nested solids: %s (%s)", LIMIT + 2,
		         vc_status_str(st), t ? vc_scene_error(t)->message : "");
	vc_scene_destroy(t);
	free(b.p);
	return ok;
}

/* The compiled shapes of the chains: vc_scene_info's counts. */
static bool ex_chain(hcase *c, vc_scene *s, char *msg, size_t n)
{
	vc_info in;
	vc_scene_info(s, &in);
	snprintf(c->note, sizeof c->note, "%lld CSG nodes, compiled depth %lld, "
	         "%lld distinct surfaces", (long long)in.csg_nodes,
	         (long long)in.depth, (long long)in.distinct_surfaces);
	if (in.csg_nodes != CHAIN) {
		snprintf(msg, n, "%lld CSG nodes, not %d", (long long)in.csg_nodes,
		         CHAIN);
		return false;
	}
	bool right = c->ref == rf_chain_right;
	if (right ? in.depth < CHAIN + 1 : in.depth > 64) {
		snprintf(msg, n, "compiled depth %lld", (long long)in.depth);
		return false;
	}
	return true;
}

/* ---- shadow acne ----
 *
 * A ball (0,0,1.5) r 1 above the floor z <= 0, both white (albedo 1,
 * ambient and diffuse factors 1), scene ambient 0.1, one white light at
 * L = (4,-3,8), shadows on; everything offset by T = k[20..22].  The
 * colour of a point p with outward normal n is 0.1 + max(0, n.l), l the
 * unit vector to the light, unless the segment p-L crosses the ball (the
 * geometric shadow), then 0.1.  The lit side of the ball can be shadowed
 * by nothing (the ball is convex, the floor below it); a floor point is in
 * shadow iff the segment passes within r of the centre.  Colour within
 * 1e-6 everywhere; ambiguous within 1e-9 of the terminator (n.l = 0) or
 * within eps of the shadow's edge. */
static void rf_acne(const hcase *c, const double o[3], const double d[3],
                    answer *a)
{
	const double nz[3] = { 0, 0, 1 }, bc[3] = { 0, 0, 1.5 };
	const double L[3] = { 4, -3, 8 };
	double ol[3];
	for (int i = 0; i < 3; i++)
		ol[i] = o[i] - c->k[20 + i];
	spans f, s, u;
	iv_half(ol, d, nz, 0, c->eps, &f);
	iv_sphere(ol, d, bc, 1, c->eps, &s);
	iv_op(OP_UNION, &f, &s, c->eps, &u);
	first_hit(&u, c->tmin, c->eps, a);
	if (a->kind != A_HIT)
		return;
	double p[3], l[3], pc[3], x[3];
	v3_madd(p, ol, a->t, d);
	v3_sub(l, L, p);
	double dist = v3_normalize(l);
	double ndl = v3_dot(a->n, l);
	bool lit = ndl > 0;
	if (fabs(ndl) <= 1e-9)
		a->kind = A_EITHER;
	bool on_floor = fabs(a->n[2] - 1) < 1e-12 && p[2] < 1e-6;
	if (on_floor) {
		/* the segment from p to L against the ball */
		v3_sub(pc, bc, p);
		double tc = v3_dot(pc, l);
		v3_cross(x, pc, l);
		double h = tc <= 0 ? v3_len(pc) :
		           tc >= dist ? v3_dist(bc, L) : v3_len(x);
		if (fabs(h - 1) <= c->eps)
			a->kind = A_EITHER;
		if (h < 1)
			lit = false;
	}
	a->has_rgb = true;
	for (int i = 0; i < 3; i++)
		a->rgb[i] = 0.1 + (lit ? ndl : 0);
}

static void sc_acne(hcase *c, sbuf *b)
{
	const double *T = c->k + 20;
	double eye[3] = { 6 + T[0], -8 + T[1], 5 + T[2] };
	double tg[3] = { T[0], T[1], 0.8 + T[2] };
	c->w = c->h = 97;
	cam_text(b, 97, 97, eye, tg, UPZ, 30);
	sb_add(b, "ambient 0.1\nshadows on\nlight { position");
	sb_v3(b, 4 + T[0], -3 + T[1], 8 + T[2]);
	sb_add(b, "}\nmaterial white { color 1 1 1 ambient 1 diffuse 1 }\n"
	          "object sphere { center");
	sb_v3(b, T[0], T[1], 1.5 + T[2]);
	sb_add(b, "radius 1 } { material white }\n"
	          "object plane { normal 0 0 1 offset %.17g } { material "
	          "white }\n",
	       T[2]);
}

/* ---- the table ----
 * k[0..2] eye, k[3..5] target, k[6..8] up of the usual view; k[10..]
 * the primitive (sphere: centre, radius; cone: from, to, r0, r1; box: min,
 * max); k[20..] the case's own numbers. */

/* ---- the thin-feature family ------------------------------------------
 *
 * Features of 0.5 to 4 pixels at every phase of the default's coarse
 * lattice (stride 16) and across tile edges (64): the camera looks along
 * +y from (0, -D, 0) with z up, so a world point (x, y, z) is seen at
 * pixel column u = W/2 (1 + x / (a h (D + y))) - 0.5 + 0.5 (pixel centres
 * at integer + 0.5 in u) and row likewise; thin_x() inverts that.  The
 * features are boxes, cylinders and spheres, the solid is the union of
 * the positive ones minus the union of the negative ones; the reference
 * traces them with the interval code above, each only where its screen
 * extent (kept beside it) can reach the pixel. */

enum { TP_BOX, TP_CYL, TP_SPHERE };

typedef struct tprim {
	int kind;
	bool neg;
	double a[3], b[3], r;     /* box lo, hi; cylinder ends, radius; centre */
	double u0, u1, v0, v1;    /* the pixel columns and rows it may cover */
} tprim;

#define THIN_MAX 512
static tprim thin_p[THIN_MAX];
static int thin_n;

#define THIN_D 50.0
#define THIN_FOV 20.0

/* World x (or z, for rows) at depth y of image coordinate u (pixels, the
 * left edge of column 0 at u = 0) on an axis of n pixels of an image of
 * height h. */
static double thin_x(double u, int n, int h, double y)
{
	double th = tan(THIN_FOV * 3.14159265358979323846 / 360);
	return (2 * u / n - 1) * th * ((double)n / h) * (THIN_D + y);
}

/* Adds a feature; the pixels it may cover come from projecting the
 * corners of its bounding box (pixel coordinates, as thin_x's u). */
static void thin_add(int kind, bool neg, const double a[3], const double b[3],
                     double r, int w, int h)
{
	if (thin_n >= THIN_MAX) {
		fprintf(stderr, "hard: too many thin features\n");
		exit(2);
	}
	tprim *t = &thin_p[thin_n++];
	t->kind = kind;
	t->neg = neg;
	v3_copy(t->a, a);
	v3_copy(t->b, b);
	t->r = r;
	double lo[3], hi[3], pad = kind == TP_BOX ? 0 : r;
	for (int k = 0; k < 3; k++) {
		double b2 = kind == TP_SPHERE ? a[k] : b[k];
		lo[k] = fmin(a[k], b2) - pad;
		hi[k] = fmax(a[k], b2) + pad;
	}
	double th = tan(THIN_FOV * 3.14159265358979323846 / 360);
	t->u0 = t->v0 = INFINITY;
	t->u1 = t->v1 = -INFINITY;
	for (int k = 0; k < 8; k++) {
		double x = k & 1 ? hi[0] : lo[0], y = k & 2 ? hi[1] : lo[1];
		double z = k & 4 ? hi[2] : lo[2];
		if (THIN_D + y <= 0) {
			t->u0 = t->v0 = -INFINITY;
			t->u1 = t->v1 = INFINITY;
			return;
		}
		double u = (x / (th * ((double)w / h) * (THIN_D + y)) + 1) * w / 2;
		double v = (1 - z / (th * (THIN_D + y))) * h / 2;
		t->u0 = fmin(t->u0, u - 2);
		t->u1 = fmax(t->u1, u + 2);
		t->v0 = fmin(t->v0, v - 2);
		t->v1 = fmax(t->v1, v + 2);
	}
}

static void thin_scene_text(const hcase *c, sbuf *b)
{
	const double eye[3] = { 0, -THIN_D, 0 }, tgt[3] = { 0, 0, 0 };
	cam_text(b, c->w, c->h, eye, tgt, UPZ, THIN_FOV);
	sb_add(b, "light { position 20 -60 30 }\nobject difference {\n union {\n");
	for (int neg = 0; neg < 2; neg++) {
		if (neg)
			sb_add(b, " }\n union {\n  box { min 1e3 1e3 1e3 max 1001 1001 1001 }\n");
		for (int i = 0; i < thin_n; i++) {
			const tprim *t = &thin_p[i];
			if (t->neg != (neg != 0))
				continue;
			if (t->kind == TP_BOX) {
				sb_add(b, "  box { min");
				sb_v3(b, t->a[0], t->a[1], t->a[2]);
				sb_add(b, "max");
				sb_v3(b, t->b[0], t->b[1], t->b[2]);
				sb_add(b, "}\n");
			} else if (t->kind == TP_CYL) {
				sb_add(b, "  cylinder { from");
				sb_v3(b, t->a[0], t->a[1], t->a[2]);
				sb_add(b, "to");
				sb_v3(b, t->b[0], t->b[1], t->b[2]);
				sb_add(b, "radius %.17g }\n", t->r);
			} else {
				sb_add(b, "  sphere { center");
				sb_v3(b, t->a[0], t->a[1], t->a[2]);
				sb_add(b, "radius %.17g }\n", t->r);
			}
		}
	}
	sb_add(b, " }\n}\n");
}

static void rf_thin(const hcase *c, const double o[3], const double d[3],
                    answer *a)
{
	/* the pixel this ray belongs to, from its direction */
	double th = tan(THIN_FOV * 3.14159265358979323846 / 360);
	double u = (d[0] / d[1] / (th * (double)c->w / c->h) + 1) * c->w / 2;
	double v = (1 - d[2] / d[1] / th) * c->h / 2;
	spans acc[2], one, tmp;
	sp_empty(&acc[0]);
	sp_empty(&acc[1]);
	for (int i = 0; i < thin_n; i++) {
		const tprim *t = &thin_p[i];
		if (u < t->u0 || u > t->u1 || v < t->v0 || v > t->v1)
			continue;
		if (t->kind == TP_BOX)
			iv_box(o, d, t->a, t->b, c->eps, &one);
		else if (t->kind == TP_CYL)
			iv_cone(o, d, t->a, t->b, t->r, t->r, c->eps, &one);
		else
			iv_sphere(o, d, t->a, t->r, c->eps, &one);
		iv_op(OP_UNION, &acc[t->neg], &one, c->eps, &tmp);
		acc[t->neg] = tmp;
	}
	iv_op(OP_DIFF, &acc[0], &acc[1], c->eps, &tmp);
	first_hit(&tmp, c->tmin, c->eps, a);
}

/* The far wall behind everything, at depth y = 20. */
static void thin_wall(const hcase *c)
{
	double y = 20, x = thin_x(c->w + 4, c->w, c->h, y);
	double z = thin_x(c->h + 4, c->h, c->h, y);
	const double lo[3] = { -x, y, -z }, hi[3] = { x, y + 1, z };
	thin_add(TP_BOX, false, lo, hi, 0, c->w, c->h);
}

/* k[20]: width in pixels; k[21]: 0 poles, 1 bars, 2 edge-on walls, 3
 * cylinders (wires, diagonal), 4 holes through a plate, 5 small spheres
 * alone, 6 small cubes before the wall; k[22]: spacing in pixels (coprime
 * with 16, so the 16 features meet every phase); k[23]: sub-pixel offset;
 * k[24]: 1 for the far wall. */
static void sc_thin(hcase *c, sbuf *b)
{
	int kind = (int)c->k[21], n = 16;
	double wpx = c->k[20], sp = c->k[22], off = c->k[23];
	if (c->k[25] > 0) {
		c->w = (int)c->k[25];
		c->h = (int)c->k[26];
		n = (int)c->k[27];
	} else if (kind == 1) {
		c->w = 97;
		c->h = (int)(n * sp + 5);
	} else {
		c->w = (int)(n * sp + 5);
		c->h = kind == 3 ? c->w : 97;
	}
	thin_n = 0;
	if (c->k[24] > 0)
		thin_wall(c);
	double y = 0, zt = thin_x(c->h + 4, c->h, c->h, y);
	double xt = thin_x(c->w + 4, c->w, c->w, y) * c->w / c->h;
	for (int i = 0; i < n; i++) {
		/* widths from 0.5 to 4 px when k[20] is 0 */
		double w = wpx > 0 ? wpx : 0.5 + 3.5 * (i % 8) / 7.0;
		double e0 = 2 + i * sp + off, e1 = e0 + w;
		if (kind == 0 || kind == 2) {
			double x0 = thin_x(e0, c->w, c->h, y), x1 = thin_x(e1, c->w, c->h, y);
			double depth = kind == 2 ? 8 : 0.3;
			const double lo[3] = { x0, y, -zt }, hi[3] = { x1, y + depth, zt };
			thin_add(TP_BOX, false, lo, hi, 0, c->w, c->h);
		} else if (kind == 1) {
			/* rows count down in z */
			double z1 = -thin_x(e0, c->h, c->h, y), z0 = -thin_x(e1, c->h, c->h, y);
			const double lo[3] = { -xt, y, z0 }, hi[3] = { xt, y + 0.3, z1 };
			thin_add(TP_BOX, false, lo, hi, 0, c->w, c->h);
		} else if (kind == 3) {
			/* a diagonal wire of diameter w from the top edge */
			double r = (thin_x(e1, c->w, c->h, y) - thin_x(e0, c->w, c->h, y)) / 2;
			double xa = thin_x(e0 + w / 2, c->w, c->h, y);
			const double a[3] = { xa - 2 * zt, y, zt }, bb[3] = { xa + 2 * zt, y, -3 * zt };
			thin_add(TP_CYL, false, a, bb, r, c->w, c->h);
		} else if (kind == 4 || kind == 5 || kind == 6) {
			/* a disc (hole, sphere, cube) of diameter w on the middle row */
			double cu = e0 + w / 2, cv = c->h / 2.0 + 0.5 + off * (i % 3);
			double cx = thin_x(cu, c->w, c->h, y);
			double cz = -thin_x(cv, c->h, c->h, y);
			double r = (thin_x(e1, c->w, c->h, y) - thin_x(e0, c->w, c->h, y)) / 2;
			if (kind == 4) {
				const double a[3] = { cx, y - 1, cz }, bb[3] = { cx, y + 2, cz };
				thin_add(TP_CYL, true, a, bb, r, c->w, c->h);
			} else if (kind == 5) {
				const double a[3] = { cx, y, cz };
				thin_add(TP_SPHERE, false, a, a, r, c->w, c->h);
			} else {
				const double lo[3] = { cx - r, y - r, cz - r }, hi[3] = { cx + r, y + r, cz + r };
				thin_add(TP_BOX, false, lo, hi, 0, c->w, c->h);
			}
		}
	}
	if (kind == 4) {
		/* the plate the holes go through, 1 thick, in front of the wall */
		const double lo[3] = { -xt, y, -zt }, hi[3] = { xt, y + 1, zt };
		thin_add(TP_BOX, false, lo, hi, 0, c->w, c->h);
	}
	thin_scene_text(c, b);
}

/* Poles straddling tile edges and corners: boxes and cubes of 1 to 3
 * pixels centred on columns and rows 63.5, 64, 64.5 and 128 of a 193 x
 * 193 image, and cubes on the corners (64, 64), (128, 128). */
static void sc_thin_tiles(hcase *c, sbuf *b)
{
	c->w = c->h = 193;
	thin_n = 0;
	thin_wall(c);
	double y = 0, zt = thin_x(c->h + 4, c->h, c->h, y);
	const double at[6] = { 63.5, 64, 64.5, 128, 127.7, 128.4 };
	for (int i = 0; i < 6; i++) {
		double w = 1 + i % 3, e0 = at[i] - w / 2, e1 = at[i] + w / 2;
		double x0 = thin_x(e0, c->w, c->h, y), x1 = thin_x(e1, c->w, c->h, y);
		const double lo[3] = { x0, y, -zt }, hi[3] = { x1, y + 0.3, i < 3 ? 0 : zt };
		thin_add(TP_BOX, false, lo, hi, 0, c->w, c->h);
		/* and a bar across, right of the poles */
		double z1 = -thin_x(e0, c->h, c->h, y), z0 = -thin_x(e1, c->h, c->h, y);
		double xl = thin_x(150, c->w, c->h, y), xr = thin_x(190, c->w, c->h, y);
		const double lo2[3] = { xl, y, z0 }, hi2[3] = { xr, y + 0.3, z1 };
		thin_add(TP_BOX, false, lo2, hi2, 0, c->w, c->h);
	}
	for (int i = 0; i < 2; i++) {
		double cu = 64 + 64 * i, r = thin_x(cu + 1, c->w, c->h, y) -
		                                thin_x(cu, c->w, c->h, y);
		double cx = thin_x(cu, c->w, c->h, y), cz = -thin_x(cu, c->h, c->h, y);
		const double lo[3] = { cx - r, y - 4, cz - r }, hi[3] = { cx + r, y - 2, cz + r };
		thin_add(TP_BOX, false, lo, hi, 0, c->w, c->h);
	}
	thin_scene_text(c, b);
}

#define THIN(kind, w, sp, off, wall) \
	[20] = w, [21] = kind, [22] = sp, [23] = off, [24] = wall

#define VIEW(ex, ey, ez, tx, ty, tz, ux, uy, uz) \
	[0] = ex, [1] = ey, [2] = ez, [3] = tx, [4] = ty, [5] = tz, \
	[6] = ux, [7] = uy, [8] = uz
#define SPHERE(x, y, z, r) [10] = x, [11] = y, [12] = z, [13] = r
#define CONE(x0, y0, z0, x1, y1, z1, r0, r1) \
	[10] = x0, [11] = y0, [12] = z0, [13] = x1, [14] = y1, [15] = z1, \
	[16] = r0, [17] = r1
#define BOX(x0, y0, z0, x1, y1, z1) \
	[10] = x0, [11] = y0, [12] = z0, [13] = x1, [14] = y1, [15] = z1

#define CASE(nm, wh, sc, rf, ex, ep, fl, ...) \
	{ .name = nm, .what = wh, .scene = sc, .ref = rf, .extra = ex, \
	  .eps = ep, .flags = fl, .k = { __VA_ARGS__ } }

static hcase cases[] = {
	CASE("tangent-sphere",
	     "centre ray touches the unit sphere at (0,0,1) (disc = 0 in double): "
	     "a consistent hit (t = 10, n = +z) or miss",
	     sc_tangent_sphere, rf_sphere, NULL, 1e-9, F_CONVEX,
	     VIEW(0, -10, 1, 0, 0, 1, 0, 0, 1), SPHERE(0, 0, 0, 1)),
	CASE("tangent-sphere-in",
	     "r = 1+1e-12: centre ray hits at t = 10 - sqrt(r^2-1) = 9.9999985858,"
	     " n = (0, -1.41e-6, 1)/r",
	     sc_tangent_sphere, rf_sphere, NULL, 1e-13, F_CONVEX,
	     VIEW(0, -10, 1, 0, 0, 1, 0, 0, 1), SPHERE(0, 0, 0, 1 + 1e-12)),
	CASE("tangent-sphere-out",
	     "r = 1-1e-12: centre ray misses by 1e-12",
	     sc_tangent_sphere, rf_sphere, NULL, 1e-13, F_CONVEX,
	     VIEW(0, -10, 1, 0, 0, 1, 0, 0, 1), SPHERE(0, 0, 0, 1 - 1e-12)),
	CASE("tangent-cylinder",
	     "every ray of the centre column lies in y = 1, tangent to the side: "
	     "consistent hits (n = +y) or misses",
	     sc_tangent_cylinder, rf_cone, NULL, 1e-9, F_CONVEX,
	     VIEW(-10, 1, 0, 0, 1, 0, 0, 0, 1), CONE(0, 0, -1, 0, 0, 1, 1, 1)),
	CASE("tangent-cylinder-in",
	     "r = 1+1e-12: centre ray hits at t = 10 - sqrt(r^2-1), n = (-1.41e-6,"
	     " 1, 0)/r",
	     sc_tangent_cylinder, rf_cone, NULL, 1e-13, F_CONVEX,
	     VIEW(-10, 1, 0, 0, 1, 0, 0, 0, 1),
	     CONE(0, 0, -1, 0, 0, 1, 1 + 1e-12, 1 + 1e-12)),
	CASE("tangent-cylinder-out",
	     "r = 1-1e-12: the centre column misses by 1e-12",
	     sc_tangent_cylinder, rf_cone, NULL, 1e-13, F_CONVEX,
	     VIEW(-10, 1, 0, 0, 1, 0, 0, 0, 1),
	     CONE(0, 0, -1, 0, 0, 1, 1 - 1e-12, 1 - 1e-12)),
	CASE("axial-cylinder",
	     "ray down the axis (a = b = 0 in the side's quadratic) hits the top "
	     "cap: t = 8, n = +z",
	     sc_axial, rf_cone, NULL, 1e-9, F_CONVEX,
	     VIEW(0, 0, 10, 0, 0, 0, 0, 1, 0), CONE(0, 0, 0, 0, 0, 2, 1, 1)),
	CASE("axial-oblique-cylinder",
	     "ray along the axis (1,2,2)/3, 10 beyond the cap: t = 10, n = "
	     "(1,2,2)/3",
	     sc_axial, rf_cone, NULL, 1e-9, F_CONVEX,
	     VIEW(1 + 10.0 / 3, 2 + 20.0 / 3, 2 + 20.0 / 3, 1, 2, 2, 0, 0, 1),
	     CONE(0, 0, 0, 1, 2, 2, 0.5, 0.5)),
	CASE("apex-axis",
	     "ray down the axis meets the apex: t = 9, n = the axis (0,0,1)",
	     sc_apex, rf_cone, NULL, 1e-9, F_CONVEX,
	     VIEW(0, 0, 10, 0, 0, 0, 0, 1, 0), CONE(0, 0, 0, 0, 0, 1, 1, 0)),
	CASE("apex-graze",
	     "horizontal ray touching the cone at its apex only: a consistent hit "
	     "(t = 10) or miss",
	     sc_apex, rf_cone, NULL, 1e-9, F_CONVEX,
	     VIEW(10, 0, 1, 0, 0, 1, 0, 0, 1), CONE(0, 0, 0, 0, 0, 1, 1, 0),
	     [20] = 1),
	CASE("apex-into",
	     "ray through the apex within the half-angle, on into the solid: t = "
	     "5, n = (0,0,1)",
	     sc_apex, rf_cone, NULL, 1e-9, F_CONVEX,
	     VIEW(3, 0, 5, 0, 0, 1, 0, 0, 1), CONE(0, 0, 0, 0, 0, 1, 1, 0)),
	CASE("parallel-face-inside",
	     "centre row parallel to the top face, 1e-12 below it: centre hits the"
	     " front face, t = 9, n = -y",
	     sc_parallel_face, rf_box, NULL, 1e-13, F_CONVEX,
	     VIEW(0, -10, 1 - 1e-12, 0, 0, 1 - 1e-12, 0, 0, 1),
	     BOX(-1, -1, -1, 1, 1, 1)),
	CASE("parallel-face-outside",
	     "centre row parallel to the top face, 1e-12 above it: centre misses",
	     sc_parallel_face, rf_box, NULL, 1e-13, F_CONVEX,
	     VIEW(0, -10, 1 + 1e-12, 0, 0, 1 + 1e-12, 0, 0, 1),
	     BOX(-1, -1, -1, 1, 1, 1)),
	CASE("parallel-floor-above",
	     "eye 1e-12 above a floor plane: the centre row runs parallel to it "
	     "and hits the wall, t = 15, n = -y",
	     sc_parallel_half, rf_parallel_half, NULL, 1e-13, 0,
	     VIEW(0, -10, 1e-12, 0, 0, 1e-12, 0, 0, 1)),
	CASE("parallel-floor-below",
	     "eye 1e-12 inside the floor: the centre row never leaves the solid: "
	     "miss",
	     sc_parallel_half, rf_parallel_half, NULL, 1e-13, 0,
	     VIEW(0, -10, -1e-12, 0, 0, -1e-12, 0, 0, 1)),
	CASE("cube-cut",
	     "[0,2]x[0,1]^2 minus [1,2]x[0,1]^2 (5 shared planes) is the unit "
	     "cube: no speckle, no removed face",
	     sc_cube_cut, rf_cube_cut, NULL, 1e-9, F_CONVEX | F_MERGED,
	     VIEW(3.2, -2.1, 2.4, 0.5, 0.5, 0.5, 0, 0, 1)),
	CASE("cube-cut-rotated",
	     "the same under rotate 17 29 41 translate 0.3 -0.7 0.2 (coincident up"
	     " to rounding)",
	     sc_cube_cut, rf_cube_cut, NULL, 1e-9, F_CONVEX | F_MERGED,
	     VIEW(3.5, -1.5, 2.9, 0.5, -0.3, 0.9, 0, 0, 1), [20] = 1),
	CASE("box-pocket",
	     "a pocket cut into a face by a box sharing that face: the opening "
	     "shows the pocket, no speckle",
	     sc_pocket, rf_pocket, NULL, 1e-9, F_MERGED,
	     VIEW(5, 1.6, 1.3, 0.6, 0, 0, 0, 0, 1)),
	CASE("box-union",
	     "[0,1]^3 u [1,2]x[0,1]^2 is one box: the shared face x = 1 never "
	     "shows, coplanar faces merged",
	     sc_box_union, rf_box_union, NULL, 1e-9, F_CONVEX | F_MERGED,
	     VIEW(3, -2.5, 2, 1, 0.5, 0.5, 0, 0, 1), [20] = 1),
	CASE("box-union-step",
	     "[0,1]^3 u [1,2]x[0,1]x[0,0.5]: of the plane x = 1 only the riser "
	     "shows",
	     sc_box_union, rf_box_union, NULL, 1e-9, F_MERGED,
	     VIEW(3.5, -2.5, 2.5, 1, 0.5, 0.4, 0, 0, 1), [20] = 0.5),
	CASE("stacked-cylinders",
	     "two r 1 cylinders stacked at z = 1 are one: no seam, the inner caps "
	     "never show",
	     sc_stacked, rf_stacked, NULL, 1e-9, F_CONVEX | F_MERGED,
	     VIEW(4, -5, 3, 0, 0, 1, 0, 0, 1), [20] = 1, [21] = 1, [22] = 2),
	CASE("stacked-coplanar-caps",
	     "r 1 on r 0.5, from below: the annulus at z = 1 shows, the r 0.5 cap "
	     "in it does not",
	     sc_stacked, rf_stacked, NULL, 1e-9, F_MERGED,
	     VIEW(3, -4, -1.5, 0, 0, 0.8, 0, 0, 1),
	     [20] = 0.5, [21] = 1, [22] = 1.5),
	CASE("blind-hole",
	     "r 1 cylinder minus an r 0.5 hole whose cap lies in its top face: the"
	     " hole stays open",
	     sc_blind_hole, rf_blind_hole, NULL, 1e-9, F_MERGED,
	     VIEW(1.5, -2, 5, 0, 0, 1.5, 0, 0, 1)),
	CASE("tangent-spheres-union",
	     "unit balls touching at the origin; the centre ray is tangent to both"
	     " there",
	     sc_tangent_pair, rf_tangent_pair, NULL, 1e-9, 0,
	     VIEW(0, -10, 0, 0, 0, 0, 0, 0, 1)),
	CASE("tangent-spheres-intersection",
	     "their intersection is one point: every other pixel misses",
	     sc_tangent_pair, rf_tangent_pair, NULL, 1e-9, F_CONVEX,
	     VIEW(0, -10, 0, 0, 0, 0, 0, 0, 1), [20] = 1),
	CASE("thin-wall-front",
	     "wall 2e-6 thick (1e-6 of its size), near face: t = (8-1e-6) "
	     "sqrt(77)/8, n = -y",
	     sc_thin_wall, rf_box, NULL, 1e-9, F_CONVEX,
	     VIEW(3, -8, 2, 0, 0, 0, 0, 0, 1), BOX(-1, -1e-6, -1, 1, 1e-6, 1)),
	CASE("thin-wall-back",
	     "the same wall from behind: the other face, n = +y",
	     sc_thin_wall, rf_box, NULL, 1e-9, F_CONVEX,
	     VIEW(-3, 8, 2, 0, 0, 0, 0, 0, 1), BOX(-1, -1e-6, -1, 1, 1e-6, 1)),
	CASE("thin-wall-edge-on",
	     "edge-on: only the centre column (y = 0 exactly) hits the 2e-6 side "
	     "face, t = 9, n = +x",
	     sc_thin_wall, rf_box, NULL, 1e-9, F_CONVEX,
	     VIEW(10, 0, 0.3, 0, 0, 0.3, 0, 0, 1), BOX(-1, -1e-6, -1, 1, 1e-6, 1)),
	CASE("hole-subpixel-axis",
	     "hole r 1e-3 (a pixel is 0.055 there): the centre ray goes down it to"
	     " the floor, t = 11, n = +z",
	     sc_hole_axis, rf_plate, NULL, 1e-9, 0,
	     VIEW(0, 0, 10, 0, 0, 0, 0, 1, 0)),
	CASE("hole-subpixel-oblique",
	     "holes r 2e-3 on three oblique pixel rays: each ray meets its hole's "
	     "wall at t0 + r/|d_xy|",
	     sc_hole_oblique, rf_plate, NULL, 1e-9, 0,
	     VIEW(0.4, -0.3, 10, 0.3, 0.2, 0, 0, 1, 0)),
	CASE("scale-1e-6",
	     "the scene at scale 1e-6 against scale 1 (exact traces): same "
	     "surfaces, |t/k - t1| <= 1e-12 t1",
	     sc_scaled, rf_scaled, ex_scaled, 1e-15, 0,
	     [20] = 1e-6),
	CASE("scale-1",
	     "the base scene of the scale cases",
	     sc_scaled, rf_scaled, NULL, 1e-9, 0,
	     [20] = 1),
	CASE("scale-1e6",
	     "the scene at scale 1e6 against scale 1: same surfaces, |t/k - t1| <="
	     " 1e-12 t1",
	     sc_scaled, rf_scaled, ex_scaled, 1e-3, 0,
	     [20] = 1e6),
	CASE("offset-1e7",
	     "moved by T = (6e6,-8e6,0), |T| = 1e7, camera too: same surfaces, "
	     "|dt| |n.d| <= 16 ulp(1e7)",
	     sc_scaled, rf_scaled, ex_scaled, 1e-7, 0,
	     [20] = 1, [21] = 6e6, [22] = -8e6, [23] = 0),
	CASE("cone-needle",
	     "apex angle 2e-6: the centre ray crosses the needle where r = 5e-7: t"
	     " = 10 - 5e-7, n = (1,0,1e-6)/|..|",
	     sc_degenerate_cone, rf_cone, NULL, 1e-12, F_CONVEX,
	     VIEW(10, 0, 0.5, 0, 0, 0.5, 0, 0, 1), CONE(0, 0, 0, 0, 0, 1, 1e-6, 0)),
	CASE("cone-tiny-cap",
	     "radius 1 to 1e-9: the centre ray hits the cap of radius 1e-9: t = 9,"
	     " n = +z",
	     sc_degenerate_cone, rf_cone, NULL, 1e-12, F_CONVEX,
	     VIEW(0, 0, 10, 0, 0, 0, 0, 1, 0), CONE(0, 0, 0, 0, 0, 1, 1, 1e-9)),
	CASE("cone-almost-cylinder",
	     "radius 1 to 1+1e-6 (apex 1e6 away): t = 9 - 5e-7, n = "
	     "(1,0,-1e-6)/|..|",
	     sc_degenerate_cone, rf_cone, NULL, 1e-12, F_CONVEX,
	     VIEW(10, 0, 0.5, 0, 0, 0.5, 0, 0, 1),
	     CONE(0, 0, 0, 0, 0, 1, 1, 1 + 1e-6)),
	CASE("ellipsoid",
	     "sphere scaled 1 2 3: at p = (1,2,3)/sqrt3, t = 10 and n = (6,3,2)/7 "
	     "(not M n = (1,2,3)/sqrt14)",
	     sc_ellipsoid, rf_ellipsoid, NULL, 1e-9, F_CONVEX,
	     [20] = 0),
	CASE("ellipsoid-rotated",
	     "the same, then rotate 20 0 30 translate 0.5 -0.25 1: t = 10, n = R "
	     "(6,3,2)/7",
	     sc_ellipsoid, rf_ellipsoid, NULL, 1e-9, F_CONVEX,
	     [20] = 1),
	CASE("elliptic-cylinder",
	     "cylinder scaled 2 1 1: at (1, sqrt3/2, 0.3), t = 10, n ~ (1/4, "
	     "sqrt3/2, 0)",
	     sc_elliptic, rf_elliptic, NULL, 1e-9, F_CONVEX,
	     [20] = 0),
	CASE("eye-inside-sphere",
	     "eye (3,0,0) inside a ball r 5: every ray leaves it; centre t = 8, n "
	     "= -x",
	     sc_eye_sphere, rf_sphere, NULL, 1e-9, F_CONVEX,
	     VIEW(3, 0, 0, 0, 0, 0, 0, 0, 1), SPHERE(0, 0, 0, 5),
	     [20] = 8, [21] = -1, [22] = 0, [23] = 0),
	CASE("eye-inside-cavity-solid",
	     "eye inside a box minus a ball: it leaves the solid into the cavity "
	     "at t = 1.5, n = +x",
	     sc_cavity, rf_cavity, NULL, 1e-9, 0,
	     VIEW(-1, 0, 0, 2, 0, 0, 0, 0, 1)),
	CASE("eye-on-sphere",
	     "eye exactly on the unit sphere at (0,0,1), looking in: centre t = 2,"
	     " n = -z",
	     sc_eye_sphere, rf_sphere, NULL, 1e-9, F_CONVEX,
	     VIEW(0, 0, 1, 0, 0, -1, 0, 1, 0), SPHERE(0, 0, 0, 1),
	     [20] = 2, [21] = 0, [22] = 0, [23] = -1),
	CASE("eye-on-sphere-outward",
	     "eye on the sphere looking away: no ray hits its own starting point",
	     sc_eye_sphere, rf_sphere, NULL, 1e-9, F_CONVEX,
	     VIEW(0, 0, 1, 0, 0, 5, 0, 1, 0), SPHERE(0, 0, 0, 1)),
	CASE("eye-on-box-face",
	     "eye on the top face at (0.2,0.1,1), looking down at 45 deg: centre t"
	     " = 0.8 sqrt2, n = +x",
	     sc_eye_box, rf_box, NULL, 1e-9, F_CONVEX,
	     VIEW(0.2, 0.1, 1, 1.2, 0.1, 0, 0, 0, 1), BOX(-1, -1, -1, 1, 1, 1),
	     [20] = 0.8 * 1.4142135623730951 /* 0.8 sqrt 2 */, [21] = 1, [22] = 0,
	     [23] = 0),
	CASE("csg-chain-right",
	     "a-(b-(c-...)) of 10,001 concentric balls, compiled 10,001 deep, from"
	     " the centre: t = 0.5, n = d",
	     sc_chain_right, rf_chain_right, ex_chain, 1e-9, 0,
	     0),
	CASE("csg-chain-left",
	     "((plate-s1)-s2)-... with 10,000 sub-pixel dimples, parsed 10,000 "
	     "deep",
	     sc_chain_left, rf_chain_left, ex_chain, 1e-9, 0,
	     0),
	CASE("csg-chain-limit",
	     "S0-(S1-(S2-...)) 20,000 solids deep (the parser's limit; compiled "
	     "20,000 deep): only S0 shows, t = 59998; 20,001 are refused",
	     sc_chain_limit, rf_sphere, ex_chain_limit, 1e-9, 0,
	     SPHERE(0, 0, 0, 1)),
	CASE("shadow-acne",
	     "lit ball over a lit floor, shadows on: colour 0.1 + n.l within 1e-6 "
	     "wherever lit, 0.1 in the shadow",
	     sc_acne, rf_acne, NULL, 1e-9, 0,
	     0),
	CASE("shadow-acne-far",
	     "the same moved by (0,-6e6,8e6) (|T| = 1e7)",
	     sc_acne, rf_acne, NULL, 1e-7, 0,
	     [20] = 0, [21] = -6e6, [22] = 8e6),
	CASE("thin-poles-0.5px", "16 poles 0.5 px wide before a wall, at every "
	     "phase of the 16-pixel lattice", sc_thin, rf_thin, NULL, 1e-9, 0,
	     THIN(0, 0.5, 13, 0.3, 1)),
	CASE("thin-poles-1px", "16 poles 1 px wide, every phase", sc_thin,
	     rf_thin, NULL, 1e-9, 0, THIN(0, 1, 13, 0.3, 1)),
	CASE("thin-poles-1.5px", "16 poles 1.5 px wide, every phase", sc_thin,
	     rf_thin, NULL, 1e-9, 0, THIN(0, 1.5, 13, 0.1, 1)),
	CASE("thin-poles-2px", "16 poles 2 px wide, every phase", sc_thin,
	     rf_thin, NULL, 1e-9, 0, THIN(0, 2, 13, 0.3, 1)),
	CASE("thin-poles-3px", "16 poles 3 px wide, every phase", sc_thin,
	     rf_thin, NULL, 1e-9, 0, THIN(0, 3, 13, 0.7, 1)),
	CASE("thin-poles-4px", "16 poles 4 px wide, every phase", sc_thin,
	     rf_thin, NULL, 1e-9, 0, THIN(0, 4, 13, 0.3, 1)),
	CASE("thin-poles-on-edges", "poles whose edges fall on pixel centres",
	     sc_thin, rf_thin, NULL, 1e-9, 0, THIN(0, 1, 13, 0.5, 1)),
	CASE("thin-poles-alone", "poles 0.5-4 px with no wall behind", sc_thin,
	     rf_thin, NULL, 1e-9, 0, THIN(0, 0, 13, 0.3, 0)),
	CASE("thin-bars", "horizontal bars 0.5-4 px, every phase of the rows",
	     sc_thin, rf_thin, NULL, 1e-9, 0, THIN(1, 0, 13, 0.3, 1)),
	CASE("thin-walls-edge-on", "walls 0.5-4 px thick seen edge-on, 8 deep",
	     sc_thin, rf_thin, NULL, 1e-9, 0, THIN(2, 0, 13, 0.3, 1)),
	CASE("thin-wires", "diagonal wires 0.5-4 px across", sc_thin, rf_thin,
	     NULL, 1e-9, 0, THIN(3, 0, 13, 0.3, 1)),
	CASE("thin-holes", "holes 1-3 px across through a plate before a wall",
	     sc_thin, rf_thin, NULL, 1e-9, 0, [20] = 0, [21] = 4, [22] = 13,
	     [23] = 0.3, [24] = 1),
	CASE("thin-holes-1px", "holes 1 px across, every phase", sc_thin,
	     rf_thin, NULL, 1e-9, 0, THIN(4, 1, 13, 0.3, 1)),
	CASE("thin-spheres-alone", "spheres 0.5-4 px across against the "
	     "background", sc_thin, rf_thin, NULL, 1e-9, 0, THIN(5, 0, 13, 0.3, 0)),
	CASE("thin-cubes-fig13", "cubes 0.5-4 px before a wall that every "
	     "neighbour sees (the paper's Fig. 13-14)", sc_thin, rf_thin, NULL,
	     1e-9, 0, THIN(6, 0, 13, 0.3, 1)),
	CASE("thin-tile-edges", "poles, bars and cubes across tile edges and "
	     "corners (64, 128)", sc_thin_tiles, rf_thin, NULL, 1e-9, 0, [20] = 0),
	CASE("thin-1080p", "100 poles 0.5-4 px at 19-px spacing over a "
	     "1920 x 1080 picture", sc_thin, rf_thin, NULL, 1e-9, 0,
	     THIN(0, 0, 19, 0.3, 1), [25] = 1920, [26] = 1080, [27] = 100),
	CASE("thin-odd-size", "poles 0.5-4 px in a 333 x 121 picture", sc_thin,
	     rf_thin, NULL, 1e-9, 0, THIN(0, 0, 19, 0.45, 1), [25] = 333,
	     [26] = 121, [27] = 17),
};

#define NCASES (sizeof cases / sizeof cases[0])

/* ---- judging pixels ---------------------------------------------------- */

enum { PX_OK, PX_OFF, PX_WRONG };

typedef struct image {
	vc_framebuffer fb;
	size_t n;
} image;

static void image_alloc(image *im, int w, int h)
{
	im->n = (size_t)w * (size_t)h;
	im->fb.width = w;
	im->fb.height = h;
	im->fb.rgba = xmalloc(sizeof(float) * 4 * im->n);
	im->fb.depth = xmalloc(sizeof(float) * im->n);
	im->fb.normal = xmalloc(sizeof(float) * 3 * im->n);
	im->fb.id = xmalloc(sizeof(int32_t) * im->n);
}

static void image_clear(image *im)
{
	/* NaN and -7 mark pixels nobody wrote */
	for (size_t i = 0; i < 4 * im->n; i++)
		im->fb.rgba[i] = NAN;
	for (size_t i = 0; i < im->n; i++) {
		im->fb.depth[i] = NAN;
		im->fb.id[i] = -7;
	}
	for (size_t i = 0; i < 3 * im->n; i++)
		im->fb.normal[i] = NAN;
}

static void image_free(image *im)
{
	free(im->fb.rgba);
	free(im->fb.depth);
	free(im->fb.normal);
	free(im->fb.id);
}

/* Whether surface id passes within tol of p with its gradient along n. */
static bool on_surface(const vc_scene *s, int32_t id, const double p[3],
                       const double n[3], double tol)
{
	if (id < 0 || id >= s->nsurf)
		return false;
	const surface *sf = &s->surf[id];
	double g[3];
	quad_gradient(sf, p, g);
	double gl = v3_len(g), f = quad_eval(sf, p);
	if (!(gl > 0))
		return fabs(f) <= tol;  /* a cone's apex */
	return fabs(f) <= tol * gl && fabs(v3_dot(g, n)) >= (1 - 1e-6) * gl;
}

/* Checks that the pixel's buffers agree with each other (a miss has
 * depth +inf, a zero normal and ID -1; a hit a finite positive depth, a
 * unit normal and a valid ID; no NaN anywhere), then judges them against
 * the answer: PX_WRONG for a wrong hit or miss, another surface, a flipped
 * normal, or (where the case checks colours) a colour more than 0.01 off;
 * PX_OFF when only depth, normal or colour are off. */
static int judge(const hcase *c, const vc_scene *s, const image *im, size_t i,
                 const double o[3], const double d[3], const answer *a,
                 char *why, size_t wn)
{
	const float *px = &im->fb.rgba[4 * i], *nf = &im->fb.normal[3 * i];
	double dep = im->fb.depth[i], n[3] = { nf[0], nf[1], nf[2] };
	int32_t id = im->fb.id[i];
	for (int k = 0; k < 4; k++)
		if (!isfinite(px[k])) {
			snprintf(why, wn, "colour %g", px[k]);
			return PX_WRONG;
		}
	if (id == -1) {
		if (!(dep == INFINITY) || n[0] != 0 || n[1] != 0 || n[2] != 0) {
			snprintf(why, wn, "inconsistent miss: depth %g normal %g %g %g",
			         dep, n[0], n[1], n[2]);
			return PX_WRONG;
		}
	} else {
		double nl = v3_len(n);
		if (id < 0 || id >= s->nsurf || !isfinite(dep) || !(dep > 0) ||
		    !v3_finite(n) || fabs(nl - 1) > 1e-4) {
			snprintf(why, wn, "inconsistent hit: id %d depth %g |n| %g", id,
			         dep, nl);
			return PX_WRONG;
		}
	}
	if (a->kind == A_EITHER)
		return PX_OK;
	if ((id >= 0) != (a->kind == A_HIT)) {
		if (id >= 0)
			snprintf(why, wn, "hit surface %d at %.9g, expected a miss", id,
			         dep);
		else
			snprintf(why, wn, "miss, expected a hit at %.9g", a->t);
		return PX_WRONG;
	}
	int verdict = PX_OK;
	if (id >= 0) {
		double p[3];
		v3_madd(p, o, a->t, d);
		double tol = fmax(c->eps, 1e-12 * a->t);
		if (!on_surface(s, id, p, a->n, tol)) {
			snprintf(why, wn, "surface %d is not the answer's (t %.9g, n %.4f "
			         "%.4f %.4f; depth %.9g)", id, a->t, a->n[0], a->n[1],
			         a->n[2], dep);
			return PX_WRONG;
		}
		if (v3_dot(n, a->n) < 0) {
			snprintf(why, wn, "normal %.4f %.4f %.4f flipped", n[0], n[1],
			         n[2]);
			return PX_WRONG;
		}
		double dn = v3_dist(n, a->n), dt = fabs(dep - a->t);
		if (dn > 1e-5 || dt > 1e-6 * a->t) {
			snprintf(why, wn, "depth %.9g (expected %.9g), normal off by %.3g",
			         dep, a->t, dn);
			verdict = PX_OFF;
		}
	}
	double e = 0;
	for (int k = 0; k < 3; k++)
		e = fmax(e, fabs(px[k] - (a->has_rgb ? a->rgb[k] :
		                          id < 0 ? s->background[k] : px[k])));
	if (a->has_rgb && e > 1e-2) {
		snprintf(why, wn, "colour %.6f, expected %.6f", px[0], a->rgb[0]);
		return PX_WRONG;
	}
	if (e > 1e-6) {
		snprintf(why, wn, "colour %.7f, expected %.7f", px[0],
		         a->has_rgb ? a->rgb[0] : s->background[0]);
		verdict = PX_OFF;
	}
	return verdict;
}

/* Exactly one surface through the answer's point with its normal: the
 * coincident faces were merged. */
static bool one_surface(const hcase *c, const vc_scene *s, const double p[3],
                        const double n[3])
{
	int count = 0;
	for (int32_t k = 0; k < s->nsurf; k++)
		count += on_surface(s, k, p, n, c->eps);
	return count == 1;
}

/* ---- running a case ---------------------------------------------------- */

static bool verbose;

static void render_with(const vc_scene *s, int sched, image *im, vc_stats *st)
{
	vc_render_options o;
	vc_render_options_default(&o);
	if (sched == S_ADAPTIVE) {
		/* as `--schedule adaptive` */
		vc_schedule a = { VC_AUTO_LEVELS, 0, 0, 0, 0 };
		o.schedule = a;
		o.policy = vc_policy_auto;
	} else if (vc_schedule_parse(sched_name[sched], &o.schedule)) {
		fprintf(stderr, "hard: bad schedule\n");
		exit(2);
	}
	image_clear(im);
	vc_status r = vc_render(s, &o, &im->fb, st);
	if (r) {
		fprintf(stderr, "hard: render %s: %s\n", sched_name[sched],
		        vc_status_str(r));
		exit(2);
	}
}

/* The probes on the exact trace (double) and on the 000 buffers. */
static bool check_probes(hcase *c, vc_scene *s, const image *im, char *msg,
                         size_t n)
{
	csg_scratch w;
	if (csg_scratch_init(s, &w)) {
		snprintf(msg, n, "out of memory");
		return false;
	}
	bool ok = true;
	for (int k = 0; k < c->npr && ok; k++) {
		probe *p = &c->pr[k];
		double o[3], d[3], q[3], nn[3];
		vc_pixel_ray(s, p->x, p->y, o, d);
		csg_hit h;
		bool hit = csg_first_hit(s, &w, o, d, s->tol, INFINITY, &h);
		size_t i = (size_t)p->y * (size_t)c->w + (size_t)p->x;
		p->got = hit ? A_HIT : A_MISS;
		if (hit) {
			v3_madd(q, o, h.t, d);
			csg_normal(s, &h, q, nn);
			p->gt = h.t;
			v3_copy(p->gn, nn);
			bool nan_free = isfinite(h.t) && v3_finite(nn);
			if (!nan_free || fabs(v3_len(nn) - 1) > 1e-12) {
				snprintf(msg, n, "probe (%d,%d): t %g, normal %g %g %g", p->x,
				         p->y, h.t, nn[0], nn[1], nn[2]);
				ok = false;
			} else if (im->fb.id[i] != h.surf ||
			           im->fb.depth[i] != (float)h.t) {
				snprintf(msg, n, "probe (%d,%d): the 000 image has surface "
				         "%d at %.9g, the trace %d at %.9g", p->x, p->y,
				         im->fb.id[i], im->fb.depth[i], h.surf, h.t);
				ok = false;
			}
		} else if (im->fb.id[i] != -1) {
			snprintf(msg, n, "probe (%d,%d): the trace misses, the 000 image "
			         "has surface %d", p->x, p->y, im->fb.id[i]);
			ok = false;
		}
		if (!ok)
			break;
		if (p->kind == A_MISS && hit) {
			snprintf(msg, n, "probe (%d,%d): hit at t = %.17g, expected a miss",
			         p->x, p->y, h.t);
			ok = false;
		} else if (p->kind == A_HIT && !hit) {
			snprintf(msg, n, "probe (%d,%d): miss, expected t = %.17g", p->x,
			         p->y, p->t);
			ok = false;
		} else if (hit && p->kind != A_MISS) {
			bool tok = fabs(h.t - p->t) <= p->ttol;
			bool nok = v3_len(p->n) == 0 || v3_dist(nn, p->n) <= 1e-9;
			if (!tok || !nok) {
				snprintf(msg, n, "probe (%d,%d): t = %.17g n = (%.12g %.12g "
				         "%.12g), expected t = %.17g n = "
				         "(%.12g %.12g %.12g)",
				         p->x, p->y, h.t, nn[0], nn[1], nn[2], p->t, p->n[0],
				         p->n[1], p->n[2]);
				ok = false;
			}
		}
	}
	csg_scratch_free(s, &w);
	return ok;
}

/* Whether pixel i of a and b holds the same bits in every buffer. */
static bool same_pixel(const image *a, const image *b, size_t i)
{
	return !memcmp(&a->fb.rgba[4 * i], &b->fb.rgba[4 * i], 4 * sizeof(float)) &&
	       !memcmp(&a->fb.depth[i], &b->fb.depth[i], sizeof(float)) &&
	       !memcmp(&a->fb.normal[3 * i], &b->fb.normal[3 * i], 3 * sizeof(float)) &&
	       a->fb.id[i] == b->fb.id[i];
}

static int run_case(hcase *c, bool quiet)
{
	sbuf b;
	char msg[512] = "";
	sb_init(&b);
	c->npr = 0;
	c->note[0] = 0;
	c->failed = false;
	c->scene(c, &b);
	vc_scene *s = vc_scene_new();
	if (!s) {
		fprintf(stderr, "hard: out of memory\n");
		exit(2);
	}
	clock_t c0 = clock();
	vc_status st = vc_scene_parse(s, b.p, b.n, c->name);
	c->parse_ms = (double)(clock() - c0) * 1e3 / CLOCKS_PER_SEC;
	free(b.p);
	if (st) {
		const vc_error *e = vc_scene_error(s);
		printf("FAIL %-28s parse: %d:%d: %s\n", c->name, e->line, e->col,
		       e->message);
		vc_scene_destroy(s);
		c->failed = true;
		return 1;
	}
	c->tmin = s->tol;
	size_t npx = (size_t)c->w * (size_t)c->h;
	answer *ans = xmalloc(sizeof(answer) * npx);
	double (*rays)[6] = xmalloc(sizeof(double) * 6 * npx);
	c->namb = 0;
	for (int y = 0; y < c->h; y++)
		for (int x = 0; x < c->w; x++) {
			size_t i = (size_t)y * (size_t)c->w + (size_t)x;
			vc_pixel_ray(s, x, y, rays[i], rays[i] + 3);
			c->ref(c, rays[i], rays[i] + 3, &ans[i]);
			c->namb += ans[i].kind == A_EITHER;
			if (verbose && ans[i].kind == A_EITHER)
				fprintf(stderr, "  %s: (%d,%d) ambiguous\n", c->name, x, y);
		}
	image im, ex;
	image_alloc(&im, c->w, c->h);
	image_alloc(&ex, c->w, c->h);
	bool ok = true;
	for (int k = 0; k < NSCHED; k++) {
		vc_stats stats;
		render_with(s, k, k == S_EXACT ? &ex : &im, &stats);
		const image *got = k == S_EXACT ? &ex : &im;
		tally *t = &c->res[k];
		t->ran = true;
		t->wrong = t->off = 0;
		t->ms = stats.seconds * 1e3;
		bool must = k == S_EXACT || k == S_AUTO ||
		            (k == S_600 && (c->flags & F_CONVEX));
		char why[300];
		for (size_t i = 0; i < npx; i++) {
			int v = judge(c, s, got, i, rays[i], rays[i] + 3, &ans[i], why,
			              sizeof why);
			if (k == S_AUTO && v != PX_WRONG && !same_pixel(&ex, &im, i)) {
				snprintf(why, sizeof why, "differs from 000: id %d/%d "
				         "depth %.9g/%.9g", im.fb.id[i], ex.fb.id[i],
				         im.fb.depth[i], ex.fb.depth[i]);
				v = PX_WRONG;
			}
			if (v == PX_OK && k == S_EXACT && (c->flags & F_MERGED) &&
			    ans[i].kind == A_HIT) {
				double p[3];
				v3_madd(p, rays[i], ans[i].t, rays[i] + 3);
				if (!one_surface(c, s, p, ans[i].n)) {
					snprintf(why, sizeof why, "not exactly one surface through "
					         "the face point");
					v = PX_WRONG;
				}
			}
			if (v == PX_WRONG)
				t->wrong++;
			else if (v == PX_OFF)
				t->off++;
			if (v != PX_OK && must && ok) {
				snprintf(msg, sizeof msg, "%s: pixel (%zu,%zu): %s",
				         sched_name[k], i % (size_t)c->w, i / (size_t)c->w,
				         why);
				ok = false;
			}
			for (int j = 0; j < c->npr; j++)
				if (i == (size_t)c->pr[j].y * (size_t)c->w + (size_t)c->pr[j].x)
					c->pr[j].bad[k] = v != PX_OK;
			if (v != PX_OK && verbose)
				fprintf(stderr, "  %s %s (%zu,%zu): %s\n", c->name,
				        sched_name[k], i % (size_t)c->w, i / (size_t)c->w, why);
		}
		if (k == S_EXACT) {
			char pm[400];
			if (!check_probes(c, s, &ex, pm, sizeof pm) && ok) {
				snprintf(msg, sizeof msg, "000: %s", pm);
				ok = false;
			}
			if (c->extra && !c->extra(c, s, pm, sizeof pm) && ok) {
				snprintf(msg, sizeof msg, "%s", pm);
				ok = false;
			}
		}
	}
	image_free(&im);
	image_free(&ex);
	free(ans);
	free(rays);
	vc_scene_destroy(s);
	c->failed = !ok;
	if (!quiet) {
		if (ok) {
			printf("ok   %-28s %5zu px %4zu amb  wrong", c->name, npx, c->namb);
			for (int k = 0; k < NSCHED; k++)
				printf(" %s:%zu", sched_name[k], c->res[k].wrong);
			printf("\n");
		} else {
			printf("FAIL %-28s %s\n", c->name, msg);
		}
	}
	return ok ? 0 : 1;
}

/* ---- the report ---------------------------------------------------------- */

static void report(void)
{
	printf("## Hard cases: wrong pixels and time per schedule\n\n");
	printf("A cell is `wrong +off / time`: *wrong* pixels miss, hit, or show "
	       "another surface against the hand-worked answer (or violate "
	       "the "
	       "case's invariant); *off* pixels show the right surface with "
	       "depth, "
	       "normal or colour beyond 1e-6 / 1e-5 / 1e-6 (interpolation). "
	       "*amb*: pixels within the case's margin of a tangency or an "
	       "edge, "
	       "where any consistent answer passes. 000 must be 0 everywhere,"
	       " and "
	       "600 on the convex cases (C). *parse*: vc_scene_parse with the "
	       "compile (CPU time); the times of the schedules are "
	       "vc_render's "
	       "wall-clock seconds.\n\n");
	printf("| case | C | pixels | amb | parse |");
	for (int k = 0; k < NSCHED; k++)
		printf(" %s |", sched_name[k]);
	printf(" result |\n|---|---|---|---|---|");
	for (int k = 0; k < NSCHED; k++)
		printf("---|");
	printf("---|\n");
	for (size_t ci = 0; ci < NCASES; ci++) {
		const hcase *c = &cases[ci];
		if (!c->res[0].ran)
			continue;
		printf("| %s | %s | %d | %zu | %.0f ms |", c->name,
		       (c->flags & F_CONVEX) ? "C" : "", c->w * c->h, c->namb,
		       c->parse_ms);
		for (int k = 0; k < NSCHED; k++) {
			const tally *t = &c->res[k];
			if (t->off)
				printf(" %zu +%zu / %.1f ms |", t->wrong, t->off, t->ms);
			else
				printf(" %zu / %.1f ms |", t->wrong, t->ms);
		}
		printf(" %s |\n", c->failed ? "**FAIL**" : "ok");
	}
	printf("\n## What each case asserts\n\n| case | assertion |\n|---|---|\n");
	for (size_t ci = 0; ci < NCASES; ci++)
		if (cases[ci].res[0].ran)
			printf("| %s | %s |\n", cases[ci].name, cases[ci].what);
	printf("\n## Probes: the hand-worked numbers and the exact trace\n\n"
	       "The last column lists the schedules whose picture is wrong or"
	       " off "
	       "at the probe's pixel.\n\n"
	       "| case | pixel | expected | exact renderer (double) | "
	       "wrong under |\n|---|---|---|---|---|\n");
	for (size_t ci = 0; ci < NCASES; ci++) {
		const hcase *c = &cases[ci];
		if (!c->res[0].ran)
			continue;
		for (int k = 0; k < c->npr; k++) {
			const probe *p = &c->pr[k];
			printf("| %s | (%d,%d) | ", c->name, p->x, p->y);
			if (p->kind == A_MISS)
				printf("miss");
			else
				printf("%st = %.15g, n = (%.9g, %.9g, %.9g)",
				       p->kind == A_EITHER ? "miss, or " : "", p->t, p->n[0],
				       p->n[1], p->n[2]);
			if (p->got == A_HIT)
				printf(" | t = %.15g, n = (%.9g, %.9g, %.9g) |", p->gt,
				       p->gn[0], p->gn[1], p->gn[2]);
			else
				printf(" | miss |");
			int nbad = 0;
			for (int j = 0; j < NSCHED; j++)
				if (p->bad[j])
					printf("%s%s", nbad++ ? ", " : " ", sched_name[j]);
			printf("%s |\n", nbad ? "" : " -");
		}
	}
	printf("\n## Notes\n\n");
	for (size_t ci = 0; ci < NCASES; ci++)
		if (cases[ci].res[0].ran && cases[ci].note[0])
			printf("- %s: %s\n", cases[ci].name, cases[ci].note);
}

int main(int argc, char **argv)
{
	bool rep = false;
	const char *only = NULL;
	for (int i = 1; i < argc; i++) {
		if (!strcmp(argv[i], "--report")) {
			rep = true;
		} else if (!strcmp(argv[i], "-v")) {
			verbose = true;
		} else if (!strcmp(argv[i], "--only") && i + 1 < argc) {
			only = argv[++i];
		} else {
			fprintf(stderr, "usage: hard [--report] [--only SUBSTRING] [-v]\n");
			return 2;
		}
	}
	int failed = 0, ran = 0;
	for (size_t ci = 0; ci < NCASES; ci++) {
		if (only && !strstr(cases[ci].name, only))
			continue;
		failed += run_case(&cases[ci], rep);
		ran++;
		fflush(stdout);
	}
	if (rep)
		report();
	else
		printf("%d of %d hard cases passed\n", ran - failed, ran);
	return failed ? 1 : 0;
}
