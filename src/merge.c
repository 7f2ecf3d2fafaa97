/*
 * merge.c - coincident surfaces become one surface.
 *
 * The tolerance rule (the only one vecino has): two surfaces of the same
 * kind whose primitives' envelopes touch are the same surface when every
 * sample point of the first, taken over its primitive's face, lies within
 * tol of the second (distance to first order, |f| / |grad f|), where
 * tol = 1e-9 R + 256 eps (|c| + R) for the bounded part's envelope (c, R)
 * in the frame the scene is compiled in (centred on the scene when it lies
 * far from the world origin: compile.c), so the rule is the same wherever
 * the scene stands.  The samples and their tests are taken in that frame.
 * Merged surfaces share one ID, and a point found on that surface is
 * classified with the surface forced both ways in every primitive that
 * uses it, so a box minus a box sharing a face, or two boxes sharing a
 * face, have no speckles.
 *
 * The rule is applied to the pairs it names (see tested_first), but
 * found without comparing them all: copies stand behind one surface,
 * keys put surfaces that can pass into the same cells, and spatial.c
 * finds the touching envelopes in a cell; test_merge.c checks that this
 * merges what the exhaustive comparison merges.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "envelope.h"
#include "merge.h"
#include "quadric.h"
#include "radix.h"
#include "spatial.h"
#include "vec.h"

#define MAX_SAMPLES 18

typedef struct merger {
	vc_scene *s;
	const surface *raw;
	const sphere_env *penv;
	int32_t *parent;
	int8_t *parity;    /* orientation relative to the parent */
	int32_t *owner;    /* primitive of each raw surface */
	/* per primitive */
	uint8_t *cls;      /* ENV_BOUNDED, _UNBOUNDED or _EMPTY */
	int32_t *ord;      /* bounded: place in the sweep's order; else index */
	/* per raw surface: the copies (same surface, same envelope) stand
	 * behind the first of them, their representative */
	int32_t *rep;
	int32_t *ncopy, *first_copy, *last_copy;  /* of a representative:
	                     how many, and the primitives first and last in
	                     the order */
} merger;

static int32_t find(merger *m, int32_t i, int *sign)
{
	int sg = 1;
	int32_t r = i;
	while (m->parent[r] != r) {
		sg *= m->parity[r];
		r = m->parent[r];
	}
	/* compress the path: every node on it now points at the root, with
	 * its parity relative to the root */
	int s = sg;
	while (m->parent[i] != r && i != r) {
		int32_t next = m->parent[i];
		int ps = m->parity[i];
		m->parent[i] = r;
		m->parity[i] = (int8_t)s;
		s *= ps;
		i = next;
	}
	*sign = sg;
	return r;
}

static void unite(merger *m, int32_t a, int32_t b, int sign)
{
	int sa, sb;
	int32_t ra = find(m, a, &sa), rb = find(m, b, &sb);
	if (ra == rb)
		return;
	/* keep the smaller index as the representative: IDs stay in order */
	if (ra < rb) {
		m->parent[rb] = ra;
		m->parity[rb] = (int8_t)(sa * sb * sign);
	} else {
		m->parent[ra] = rb;
		m->parity[ra] = (int8_t)(sa * sb * sign);
	}
}

/* The quadric's map from the compiled frame (about the shared anchor) to
 * its canonical frame. */
static void frame_map(const surface *sf, double fm[12])
{
	memcpy(fm, sf->m, sizeof(double) * 12);
	fm[3] = sf->rel[0];
	fm[7] = sf->rel[1];
	fm[11] = sf->rel[2];
}

/* Points on surface sf within the part that primitive envelope e covers,
 * in the compiled frame (relative to the anchor every surface shares). */
static int samples(const surface *sf, const sphere_env *e, const sphere_env *other,
                   double pts[][3])
{
	int n = 0;
	if (sf->kind == SURF_PLANE) {
		/* around the projection of the smaller envelope's centre */
		const sphere_env *c = e;
		if (!env_bounded(c) || (env_bounded(other) && other->r < c->r))
			c = other;
		double u[3], v[3], p0[3], r = env_bounded(c) ? c->r : 1;
		double t[3] = { 1, 0, 0 };
		if (fabs(sf->n[0]) > 0.6)
			v3_set(t, 0, 1, 0);
		v3_cross(u, t, sf->n);
		v3_normalize(u);
		v3_cross(v, sf->n, u);
		double cc[3] = { 0, 0, 0 };
		if (env_bounded(c))
			v3_copy(cc, c->c);
		v3_madd(p0, cc, -(v3_dot(sf->n, cc) - sf->rel[0]), sf->n);
		v3_copy(pts[n++], p0);
		v3_madd(pts[n++], p0, r, u);
		v3_madd(pts[n++], p0, -r, u);
		v3_madd(pts[n++], p0, r, v);
		v3_madd(pts[n++], p0, -r, v);
		return n;
	}
	double fm[12], inv[12];
	frame_map(sf, fm);
	if (!m34_invert(inv, fm))
		return 0;
	double loc[MAX_SAMPLES][3];
	if (sf->kind == SURF_SPHERE) {
		for (int i = 0; i < 3; i++)
			for (int sg = -1; sg <= 1; sg += 2) {
				v3_set(loc[n], 0, 0, 0);
				loc[n++][i] = sg;
			}
		for (int i = 0; i < 8; i++) {
			double k = 1 / sqrt(3.0);
			v3_set(loc[n++], (i & 1) ? k : -k, (i & 2) ? k : -k, (i & 4) ? k : -k);
		}
	} else {
		/* cylinder z' in [0,1]; cone z' between its end radii, which the
		 * world-to-local map does not record, so sample z' = 0.5..1.5
		 * relative to the canonical frame near the primitive: take the
		 * local position of the envelope's centre as the middle */
		double lc[3];
		m34_point(lc, fm, e->c);
		for (int k = 0; k < 3; k++) {
			double z = sf->kind == SURF_CYLINDER ? 0.5 * k : lc[2] * (0.5 + 0.5 * k);
			double r = sf->kind == SURF_CYLINDER ? 1 : fabs(z);
			if (r == 0)
				continue;
			for (int a = 0; a < 6; a++) {
				double th = a * (3.14159265358979323846 / 3);
				v3_set(loc[n++], r * cos(th), r * sin(th), z);
			}
		}
	}
	for (int i = 0; i < n; i++)
		m34_point(pts[i], inv, loc[i]);
	return n;
}

/* 0 when a and b are different surfaces; +1 when they are the same with
 * the same solid side, -1 with opposite sides. */
static int same_surface(const merger *m, int32_t a, int32_t b)
{
	const surface *sa = &m->raw[a], *sb = &m->raw[b];
	if (sa->kind != sb->kind)
		return 0;
	double tol = m->s->tol;
	if (sa->kind == SURF_PLANE) {
		double dot = v3_dot(sa->n, sb->n);
		if (fabs(fabs(dot) - 1) > 1e-6)
			return 0;
	}
	double pts[MAX_SAMPLES][3];
	int n = samples(sa, &m->penv[m->owner[a]], &m->penv[m->owner[b]], pts);
	if (n == 0)
		return 0;
	for (int i = 0; i < n; i++) {
		double g[3];
		quad_gradient_rel(sb, pts[i], g);
		double gl = v3_len(g);
		double f = quad_eval_rel(sb, pts[i]);
		if (!(gl > 0) || !(fabs(f) <= tol * gl))
			return 0;
	}
	double ga[3], gb[3];
	quad_gradient_rel(sa, pts[0], ga);
	quad_gradient_rel(sb, pts[0], gb);
	return v3_dot(ga, gb) > 0 ? 1 : -1;
}

/* ---- which pairs the rule compares -------------------------------------- */

/* The rule compares two surfaces of different primitives when the
 * primitives' envelopes touch: both bounded, tested from the one first in
 * the order of their envelopes' left ends on x (then index); or one
 * unbounded, tested first, against any other that is not (an empty one
 * too); or both unbounded, the lower index first.  Each primitive's place
 * in that order is its ord; enumerating the pairs is what this file does
 * without an x-sweep, which was quadratic whenever envelopes shared an
 * x-range. */
enum { ENV_BOUNDED, ENV_UNBOUNDED, ENV_EMPTY };

static int env_class(const sphere_env *e)
{
	if (env_bounded(e))
		return ENV_BOUNDED;
	return e->r == INFINITY ? ENV_UNBOUNDED : ENV_EMPTY;
}

/* Whether the rule tests prim p first against q (their classes cp, cq). */
static bool tested_first(const merger *m, int32_t p, int32_t q)
{
	int cp = m->cls[p], cq = m->cls[q];
	if (cp == ENV_UNBOUNDED)
		return cq != ENV_UNBOUNDED || p < q;
	if (cp == ENV_EMPTY || cq != ENV_BOUNDED || m->ord[p] > m->ord[q])
		return false;
	/* the sweep's two tests, with its roundings */
	const sphere_env *e = m->penv;
	double right = e[p].c[0] + e[p].r + m->s->tol;
	return e[q].c[0] - e[q].r <= right &&
	       v3_dist(e[p].c, e[q].c) <= e[p].r + e[q].r + m->s->tol;
}

/* Surfaces a and b (each standing for its copies, below) under the rule:
 * united when the rule would unite some copy of a with some of b. */
static void test_pair(merger *m, int32_t a, int32_t b)
{
	const surface *sa = &m->raw[a], *sb = &m->raw[b];
	if (sa->kind != sb->kind || a == b)
		return;
	int32_t p = m->owner[a], q = m->owner[b];
	if (p == q && m->ncopy[a] == 1 && m->ncopy[b] == 1)
		return;  /* a primitive's own faces are never merged */
	int ga, gb;
	/* one parent is one root, without two finds: most touching pairs of
	 * a shared cap plane are found already united */
	if (m->parent[a] == m->parent[b] || find(m, a, &ga) == find(m, b, &gb))
		return;  /* already one surface */
	/* Copies share their primitive's envelope but not its place in the
	 * order: some copy of a may come before some of b, and some after
	 * (only when their left ends are equal). */
	for (int dir = 0; dir < 2; dir++) {
		int32_t x = dir ? b : a, y = dir ? a : b;
		if (!tested_first(m, m->first_copy[x], m->last_copy[y]))
			continue;
		int sign = same_surface(m, x, y);
		if (sign) {
			unite(m, x, y, sign);
			return;
		}
	}
}
/* ---- copies --------------------------------------------------------------- */

/* Raw surfaces equal in every field, of primitives with the same envelope,
 * give the same answers in every comparison: all but the first of them
 * (its representative) stay out of the search and join it at the end.
 * Not for empty envelopes, which the rule never compares among
 * themselves. */
/* Folds n doubles' bits into h (a multiply-xorshift per word). */
static uint64_t mix(uint64_t h, const double *v, size_t n)
{
	for (size_t i = 0; i < n; i++) {
		uint64_t w;
		memcpy(&w, &v[i], sizeof w);
		h = (h ^ w) * 0x9e3779b97f4a7c15u;
		h ^= h >> 32;
	}
	return h;
}

/* Of the fields that copies() compares, the few that tell surfaces apart
 * in practice: a plane's normal and offset, another surface's map's
 * diagonal and translation, and the envelope.  Surfaces equal in these
 * but not in the rest share a hash, and copies() still tells them apart;
 * the other 13 to 15 of its 23 words were over half the hash's work. */
static uint64_t copy_hash(const merger *m, int32_t i)
{
	const surface *f = &m->raw[i];
	const sphere_env *e = &m->penv[m->owner[i]];
	uint64_t h;
	if (f->kind == SURF_PLANE) {
		h = mix(f->kind, f->n, 3);
		h = mix(h, f->rel, 1);
	} else {
		const double diag[3] = { f->m[0], f->m[5], f->m[10] };
		h = mix(f->kind, diag, 3);
		h = mix(h, f->rel, 3);
	}
	h = mix(h, e->c, 3);
	h = mix(h, &e->r, 1);
	h ^= h >> 29;
	return h * 0xbf58476d1ce4e5b9u;
}

static bool copies(const merger *m, int32_t i, int32_t j)
{
	const surface *a = &m->raw[i], *b = &m->raw[j];
	const sphere_env *ea = &m->penv[m->owner[i]], *eb = &m->penv[m->owner[j]];
	return a->kind == b->kind && !memcmp(a->n, b->n, sizeof a->n) &&
	       !memcmp(&a->d, &b->d, sizeof a->d) &&
	       !memcmp(a->m, b->m, sizeof a->m) &&
	       !memcmp(a->rel, b->rel, sizeof a->rel) &&
	       !memcmp(ea->c, eb->c, sizeof ea->c) &&
	       !memcmp(&ea->r, &eb->r, sizeof ea->r);
}

static vc_status find_copies(merger *m, int32_t nraw, bool none)
{
	for (int32_t i = 0; i < nraw; i++) {
		m->rep[i] = i;
		m->ncopy[i] = 1;
		m->first_copy[i] = m->last_copy[i] = m->owner[i];
	}
	if (none)
		return VC_OK;
	uint32_t slots = 2;
	while (slots < 2 * (uint32_t)nraw)
		slots *= 2;
	/* slots of (the hash's low half, surface), 8 bytes: the high half
	 * picks the slot, the low one spares most comparisons (16-byte slots
	 * of the whole hash made a table of 32 MB, probed at random, for
	 * 10^6 spheres) */
	typedef struct slot {
		uint32_t h;
		int32_t i;
	} slot;
	slot *tab = vc__alloc(m->s, sizeof(slot) * slots);
	if (!tab)
		return vc_scene_fail(m->s, VC_ERR_NOMEM, NULL, 0, 0, "out of memory");
	for (uint32_t k = 0; k < slots; k++)
		tab[k].i = -1;
	for (int32_t i = 0; i < nraw; i++) {
		int32_t p = m->owner[i];
		if (m->cls[p] == ENV_EMPTY)
			continue;
		uint64_t h = copy_hash(m, i);
		uint32_t k = (uint32_t)(h >> 32) & (slots - 1), lo = (uint32_t)h;
		while (tab[k].i >= 0 && (tab[k].h != lo || !copies(m, tab[k].i, i)))
			k = (k + 1) & (slots - 1);
		if (tab[k].i < 0) {
			tab[k].h = lo;
			tab[k].i = i;
			continue;
		}
		int32_t r = tab[k].i;
		m->rep[i] = r;
		m->ncopy[r]++;
		if (m->ord[p] < m->ord[m->first_copy[r]])
			m->first_copy[r] = p;
		if (m->ord[p] > m->ord[m->last_copy[r]])
			m->last_copy[r] = p;
	}
	vc__free(m->s, tab, sizeof(slot) * slots);
	/* copies the rule would not merge with each other (a degenerate
	 * surface) are searched one by one */
	for (int32_t i = 0; i < nraw; i++) {
		int32_t r = m->rep[i];
		if (m->ncopy[r] > 1 && r == i && same_surface(m, r, r) <= 0)
			m->ncopy[r] = -1;
	}
	for (int32_t i = 0; i < nraw; i++)
		if (m->ncopy[m->rep[i]] < 0 && m->rep[i] != i) {
			m->rep[i] = i;
			m->ncopy[i] = 1;
			m->first_copy[i] = m->last_copy[i] = m->owner[i];
		}
	for (int32_t i = 0; i < nraw; i++)
		if (m->ncopy[i] < 0) {
			m->ncopy[i] = 1;
			m->first_copy[i] = m->last_copy[i] = m->owner[i];
		}
	return VC_OK;
}

/* ---- keys ------------------------------------------------------------------- */

/* A necessary condition for the rule, so that the search compares only
 * surfaces that can pass it: each surface gets a key of four numbers that
 * determine it (in the compiled frame) and a radius per number such that
 * two surfaces the rule merges have keys within the sum of their radii.
 *   sphere:   the centre and the rms semi-axis sqrt(tr (L^T L)^-1 / 3);
 *   cylinder: the point of the axis nearest the frame's origin and the
 *             rms radius;
 *   plane:    the unit normal, turned so that its largest component is
 *             positive (both ways when two are nearly as large), and d.
 * The rule puts every sample of one surface within tol |grad f| of the
 * other: for a sphere of local map L that puts the samples within
 * 2 tol |L| of the unit sphere in its frame, so the centres differ by at
 * most 2 sqrt(3) tol |L^-1|^2 |L| |L'| (Frobenius norms), under 31 tol for
 * two round spheres; the radii below take 8 tol kappa^2 for each surface,
 * kappa = |L| |L^-1| (3 for a round one), a margin of 4 over that, and the
 * cylinder's axis may turn by that over its length, moving the nearest
 * point by the distance to it over the length.  A plane's samples lie r
 * from the projection of the smaller envelope's centre (radius r), which
 * bounds the normals' difference by 2 tol / r and d's by tol (1 + 2 |p|
 * / r).  Surfaces for which these bounds are poor (kappa > 1e3, a normal
 * radius above 0.01, a size below SMALL kappa tol, no key) and cones, whose apex runs away as they
 * approach a cylinder, are wild: compared with every surface of their
 * kind whose envelope touches theirs, as the rule alone says. */
#define KEY_DIMS 4
#define KAPPA_MAX 1e3
/* A surface within a few tol of flat across its samples passes the rule
 * against any surface it touches, whatever the keys: a sphere or a
 * cylinder whose least semi-axis is under about 2 sqrt(3) tol (its
 * samples on either side of the other surface must lie within tol of
 * it).  The least semi-axis is at least the rms one over kappa, so those
 * with an rms size under SMALL kappa tol (a margin of 9) are wild. */
#define SMALL 64

typedef struct key {
	double v[2][KEY_DIMS];  /* the key, and the other orientation */
	double rho[KEY_DIMS];
	int nvar;               /* 1 or 2 orientations; 0 when wild */
} key;

static double frob(const double m[12])
{
	double s = 0;
	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 3; c++)
			s += m[4 * r + c] * m[4 * r + c];
	return sqrt(s);
}

/* The inverse of a map whose linear part is diagonal, with entries of
 * moderate size, as an untransformed sphere's is: 1 when it is one (and
 * m34_invert would succeed), 0 to leave the map to m34_invert.  Within
 * an ulp or two of m34_invert's: a key need only be that near (its radii
 * allow four times the rule's bound), and inverting every sphere's map
 * in general was a tenth of compiling a million spheres. */
static int diagonal_invert(double r[12], const double m[12])
{
	if (m[1] != 0 || m[2] != 0 || m[4] != 0 || m[6] != 0 || m[8] != 0 ||
	    m[9] != 0)
		return 0;
	for (int i = 0; i < 3; i++) {
		double d = fabs(m[5 * i]);
		if (!(d >= 0x1p-300 && d <= 0x1p300) || !isfinite(m[4 * i + 3]))
			return 0;
	}
	memset(r, 0, sizeof(double) * 12);
	for (int i = 0; i < 3; i++) {
		r[5 * i] = 1 / m[5 * i];
		r[4 * i + 3] = -m[4 * i + 3] * r[5 * i];
	}
	return 1;
}

static key key_of(const merger *m, int32_t i, double extent)
{
	const surface *f = &m->raw[i];
	const sphere_env *e = &m->penv[m->owner[i]];
	double tol = m->s->tol;
	key k;
	k.nvar = 0;
	if (f->kind == SURF_PLANE) {
		double r = env_bounded(e) ? e->r : 1;
		double rn = 8 * tol / r;
		double rd = 8 * tol * (1 + 2 * (extent + fabs(f->rel[0])) / r);
		if (!(rn <= 0.01) || !(rd <= 0.01 * extent + 8 * tol))
			return k;
		int big = 0;
		for (int c = 1; c < 3; c++)
			if (fabs(f->n[c]) > fabs(f->n[big]))
				big = c;
		double sg = f->n[big] < 0 ? -1 : 1;
		bool twice = false;
		for (int c = 0; c < 3; c++)
			twice |= c != big && fabs(f->n[c]) >= fabs(f->n[big]) - 4 * rn;
		for (int c = 0; c < 3; c++) {
			k.v[0][c] = sg * f->n[c];
			k.v[1][c] = -sg * f->n[c];
			k.rho[c] = rn;
		}
		k.v[0][3] = sg * f->rel[0];
		k.v[1][3] = -sg * f->rel[0];
		k.rho[3] = rd;
		k.nvar = twice ? 2 : 1;
		return k;
	}
	if (f->kind == SURF_CONE)
		return k;
	double lin[12], inv[12];
	frame_map(f, lin);
	if (f->kind == SURF_SPHERE) {
		if (!diagonal_invert(inv, lin) && !m34_invert(inv, lin))
			return k;
		double finv = frob(inv), kappa = frob(lin) * finv;
		if (!(kappa <= KAPPA_MAX))
			return k;
		/* the centre is where the local point is 0 */
		v3_set(k.v[0], inv[3], inv[7], inv[11]);
		k.v[0][3] = finv / sqrt(3.0);
		if (!(k.v[0][3] >= SMALL * kappa * tol))
			return k;
		for (int c = 0; c < KEY_DIMS; c++)
			k.rho[c] = 8 * tol * kappa * kappa;
	} else {
		const double *r1 = lin, *r2 = lin + 4, *r3 = lin + 8;
		double w[3], a[3], b[3];
		v3_cross(w, r1, r2);
		double det = v3_dot(w, w);   /* of the rows r1, r2, w */
		double len = v3_normalize(w);
		if (!(det > 0) || !(len > 0))
			return k;
		/* x with r1.x = -t1, r2.x = -t2, w.x = 0, by the inverse's
		 * columns r2 x w and w x r1 over det [r1; r2; w] = |r1 x r2| */
		v3_cross(a, r2, w);
		v3_cross(b, w, r1);
		for (int c = 0; c < 3; c++)
			k.v[0][c] = -(lin[3] * a[c] + lin[7] * b[c]) / len;
		double g11 = v3_dot(r1, r1), g22 = v3_dot(r2, r2), g12 = v3_dot(r1, r2);
		double gdet = g11 * g22 - g12 * g12, tr = g11 + g22;
		double trinv = tr / gdet;   /* trace of the Gram matrix's inverse */
		double kappa = sqrt(tr * trinv);
		double along = fabs(v3_dot(w, r3));  /* 1 / the sampled length */
		if (!(kappa <= KAPPA_MAX) || !(along > 0) || !(gdet > 0))
			return k;
		k.v[0][3] = sqrt(trinv / 2);
		if (!(k.v[0][3] >= SMALL * kappa * tol))
			return k;
		double far = v3_dist(k.v[0], e->c) + e->r;
		double rho = 8 * tol * kappa * kappa * (1 + 2 * far * along);
		if (!(rho <= 0.01 * extent + 8 * tol))
			return k;
		for (int c = 0; c < KEY_DIMS; c++)
			k.rho[c] = rho;
	}
	for (int c = 0; c < KEY_DIMS; c++)
		if (!isfinite(k.v[0][c]) || !isfinite(k.rho[c]))
			return k;
	k.nvar = 1;
	return k;
}
/* A key as search_all keeps it between its two passes: the second
 * orientation is the first negated and the radii are those of the
 * normal (or of every number) and of the last number, so a key takes
 * half the memory. */
typedef struct kept_key {
	double v[KEY_DIMS];
	double rho, rho_last;
	int nvar;
} kept_key;

static kept_key keep_key(const key *k)
{
	kept_key c;
	memcpy(c.v, k->v[0], sizeof c.v);
	c.rho = k->rho[0];
	c.rho_last = k->rho[KEY_DIMS - 1];
	c.nvar = k->nvar;
	return c;
}

static key kept(const kept_key *c)
{
	key k;
	for (int i = 0; i < KEY_DIMS; i++) {
		k.v[0][i] = c->v[i];
		k.v[1][i] = -c->v[i];
		k.rho[i] = i < KEY_DIMS - 1 ? c->rho : c->rho_last;
	}
	k.nvar = c->nvar;
	return k;
}

/* The primitives of each surface, in declaration order, so that a face
 * of a merged surface takes the material of the primitive it is on. */
static vc_status index_owners(vc_scene *s)
{
	s->owner_first = vc__alloc(s, sizeof(int32_t) * ((size_t)s->nsurf + 1));
	s->owners = vc__alloc(s, sizeof(int32_t) * (size_t)s->nrefs);
	if (!s->owner_first || !s->owners)
		return vc_scene_fail(s, VC_ERR_NOMEM, NULL, 0, 0, "out of memory");
	memset(s->owner_first, 0, sizeof(int32_t) * ((size_t)s->nsurf + 1));
	for (int32_t k = 0; k < s->nrefs; k++)
		s->owner_first[s->refs[k].surf + 1]++;
	for (int32_t i = 0; i < s->nsurf; i++)
		s->owner_first[i + 1] += s->owner_first[i];
	for (int32_t p = 0; p < s->nprims; p++)
		for (int32_t k = 0; k < s->prims[p].count; k++) {
			int32_t sf = s->refs[s->prims[p].first + k].surf;
			/* fill from the front: owner_first[sf] is the cursor,
			 * shifted back below */
			s->owners[s->owner_first[sf]++] = p;
		}
	for (int32_t i = s->nsurf; i > 0; i--)
		s->owner_first[i] = s->owner_first[i - 1];
	s->owner_first[0] = 0;
	return VC_OK;
}

/* ---- the search ----------------------------------------------------------- */

/* a surface and the hash of one of its key's cells */
typedef radix_entry entry;

typedef struct search {
	merger *m;
	const int32_t *ids;   /* the spatial positions' surfaces */
} search;

static void on_pair(void *ctx, int32_t i, int32_t j)
{
	search *sr = ctx;
	test_pair(sr->m, sr->ids[i], sr->ids[j]);
}

/* Scratch for one group of surfaces: their ids, and the bounded ones'
 * envelopes for spatial_pairs. */
typedef struct group {
	int32_t *ids, *bids, *others;
	sphere_env *benv;
	bool *mark;
	int32_t n, nb, no;
} group;

/* Compares the pairs of g touching as the rule says; with mark, only the
 * pairs with a marked (wild) member. */
static vc_status search_group(merger *m, group *g, const bool *wild)
{
	g->nb = g->no = 0;
	for (int32_t i = 0; i < g->n; i++) {
		int32_t a = g->ids[i];
		if (m->cls[m->owner[a]] == ENV_BOUNDED) {
			g->benv[g->nb] = m->penv[m->owner[a]];
			if (wild)
				g->mark[g->nb] = wild[a];
			g->bids[g->nb++] = a;
		} else {
			g->others[g->no++] = a;
		}
	}
	/* unbounded and empty envelopes against the whole group */
	for (int32_t i = 0; i < g->no; i++)
		for (int32_t j = 0; j < g->n; j++) {
			int32_t a = g->others[i], b = g->ids[j];
			bool other_b = m->cls[m->owner[b]] != ENV_BOUNDED;
			if (other_b && b <= a)
				continue;  /* that pair once */
			if (!wild || wild[a] || wild[b])
				test_pair(m, a, b);
		}
	if (g->nb <= 12 && !wild) {
		for (int32_t i = 0; i < g->nb; i++)
			for (int32_t j = i + 1; j < g->nb; j++)
				test_pair(m, g->bids[i], g->bids[j]);
		return VC_OK;
	}
	search sr = { m, g->bids };
	return spatial_pairs(m->s, g->benv, g->nb, wild ? g->mark : NULL,
	                     m->s->tol, on_pair, &sr);
}

/* The cells of item i's key boxes, hashed with its kind, into e. */
static int32_t key_cells(const key *k, int kind, const double h[2],
                         int32_t item, entry *e)
{
	int32_t n = 0;
	for (int var = 0; var < k->nvar; var++) {
		int64_t lo[KEY_DIMS], hi[KEY_DIMS];
		for (int c = 0; c < KEY_DIMS; c++) {
			/* cells centred on the multiples of hc, a power of
			 * two: 0 and whole numbers, common in keys, stay off
			 * the cells' borders */
			double hc = h[kind == SURF_PLANE && c < 3];
			lo[c] = (int64_t)floor((k->v[var][c] - k->rho[c]) / hc + 0.5);
			hi[c] = (int64_t)floor((k->v[var][c] + k->rho[c]) / hc + 0.5);
		}
		/* the corners that differ from the first only where the box
		 * spans two cells, in order: mostly the first alone */
		int split = 0;
		for (int c = 0; c < KEY_DIMS; c++)
			split |= (hi[c] != lo[c]) << c;
		for (int corner = 0; corner < 1 << KEY_DIMS; corner++) {
			if (corner & ~split)
				continue;
			uint64_t hs = 0x84222325cbf29ce4u ^ (uint64_t)kind;
			for (int c = 0; c < KEY_DIMS; c++) {
				int64_t v = (corner >> c & 1) ? hi[c] : lo[c];
				hs = (hs ^ (uint64_t)v) * 0x100000001b3u;
				hs ^= hs >> 29;
			}
			e[n].h = hs;
			e[n++].item = item;
		}
	}
	return n;
}

/* Every representative goes into the cells its key touches, or is wild;
 * each cell's surfaces are searched as a group, then the wild ones
 * against all of their kind. */
static vc_status search_all(merger *m, int32_t nraw, bool exhaustive)
{
	vc_scene *s = m->s;
	double extent = 0;
	for (int32_t p = 0; p < s->nprims; p++)
		if (m->cls[p] == ENV_BOUNDED)
			extent = fmax(extent, v3_len(m->penv[p].c) + m->penv[p].r);
	bool *wild = vc__alloc(s, sizeof(bool) * (size_t)nraw);
	uint8_t *kinds = NULL;  /* per surface: its kind, or UINT8_MAX for a copy */
	/* the keys, computed once (twice was a fifth of the compile) */
	kept_key *keys = vc__alloc(s, sizeof(kept_key) * (size_t)nraw);
	entry *ent = NULL;
	size_t nent = 0, capent = 0;
	group g = { NULL, NULL, NULL, NULL, NULL, 0, 0, 0 };
	size_t gsz = (size_t)nraw;
	g.ids = vc__alloc(s, sizeof(int32_t) * gsz);
	g.bids = vc__alloc(s, sizeof(int32_t) * gsz);
	g.others = vc__alloc(s, sizeof(int32_t) * gsz);
	g.benv = vc__alloc(s, sizeof(sphere_env) * gsz);
	g.mark = vc__alloc(s, sizeof(bool) * gsz);
	vc_status st = VC_OK;
	if (!wild || !keys || !g.ids || !g.bids || !g.others || !g.benv ||
	    !g.mark)
		goto nomem;
	/* cell sizes per kind: the power of two above 16 times the largest
	 * radius (of lengths, and of the plane normal's components), so that
	 * a key box rarely straddles two cells */
	double h[4][2] = { { 0 } };
	for (int32_t i = 0; i < nraw; i++) {
		wild[i] = true;
		if (m->rep[i] != i || exhaustive)
			continue;
		key k = key_of(m, i, extent);
		wild[i] = k.nvar == 0;
		if (!wild[i])
			keys[i] = keep_key(&k);
		int kd = m->raw[i].kind;
		for (int c = 0; c < KEY_DIMS && !wild[i]; c++) {
			int gi = kd == SURF_PLANE && c < 3;
			h[kd][gi] = fmax(h[kd][gi], 16 * k.rho[c]);
		}
	}
	for (int kd = 0; kd < 4; kd++)
		for (int gi = 0; gi < 2; gi++)
			if (h[kd][gi] > 0)
				h[kd][gi] = ldexp(1.0, ilogb(h[kd][gi]) + 1);
	for (int32_t i = 0; i < nraw; i++) {
		if (m->rep[i] != i || wild[i])
			continue;
		int kd = m->raw[i].kind;
		/* whole cell numbers, or wild */
		key k = kept(&keys[i]);
		for (int v = 0; v < k.nvar; v++)
			for (int c = 0; c < KEY_DIMS; c++) {
				double hc = h[kd][kd == SURF_PLANE && c < 3];
				if (!(hc > 0) || !(fabs(k.v[v][c]) / hc < 0x1p50))
					wild[i] = true;
			}
		if (wild[i])
			continue;
		if (nent + 2 * (1 << KEY_DIMS) > capent) {
			size_t nc = capent ? 2 * capent : 1024;
			while (nc < nent + 2 * (1 << KEY_DIMS))
				nc *= 2;
			entry *ne = vc__realloc(s, ent, sizeof(entry) * capent,
			                        sizeof(entry) * nc);
			if (!ne)
				goto nomem;
			ent = ne;
			capent = nc;
		}
		nent += (size_t)key_cells(&k, kd, h[kd], i, ent + nent);
	}
	if (nent && !radix_sort(s, ent, nent))
		goto nomem;
	for (size_t a = 0; a < nent && !st;) {
		size_t b = a;
		g.n = 0;
		for (; b < nent && ent[b].h == ent[a].h; b++)
			if (g.n == 0 || g.ids[g.n - 1] != ent[b].item)
				g.ids[g.n++] = ent[b].item;
		if (g.n > 1)
			st = search_group(m, &g, NULL);
		a = b;
	}
	/* the wild ones, kind by kind, against every representative; the
	 * representatives' kinds read in one pass, into a byte each (a pass
	 * over the large surface records per kind was a seventh of the
	 * merge's time on 10^6 spheres) */
	if (st)
		goto out;
	kinds = vc__alloc(s, (size_t)nraw);
	if (!kinds)
		goto nomem;
	bool any[4] = { false, false, false, false };
	for (int32_t i = 0; i < nraw; i++) {
		kinds[i] = m->rep[i] == i ? (uint8_t)m->raw[i].kind : UINT8_MAX;
		if (kinds[i] < 4)
			any[kinds[i]] |= wild[i];
	}
	for (int kd = 0; kd < 4 && !st; kd++) {
		if (!any[kd])
			continue;
		g.n = 0;
		for (int32_t i = 0; i < nraw; i++)
			if (kinds[i] == kd)
				g.ids[g.n++] = i;
		st = search_group(m, &g, wild);
	}
	goto out;
nomem:
	st = vc_scene_fail(s, VC_ERR_NOMEM, NULL, 0, 0, "out of memory");
out:
	vc__free(s, wild, sizeof(bool) * (size_t)nraw);
	vc__free(s, kinds, (size_t)nraw);
	vc__free(s, keys, sizeof(kept_key) * (size_t)nraw);
	vc__free(s, ent, sizeof(entry) * capent);
	vc__free(s, g.ids, sizeof(int32_t) * gsz);
	vc__free(s, g.bids, sizeof(int32_t) * gsz);
	vc__free(s, g.others, sizeof(int32_t) * gsz);
	vc__free(s, g.benv, sizeof(sphere_env) * gsz);
	vc__free(s, g.mark, sizeof(bool) * gsz);
	return st;
}

vc_status merge_surfaces(vc_scene *s, surface **rawp, int32_t nraw,
                         int32_t cap, const sphere_env *penv)
{
	surface *raw = *rawp;
	merger m;
	memset(&m, 0, sizeof m);
	m.s = s;
	m.raw = raw;
	m.penv = penv;
	int32_t np = s->nprims;
	size_t nr = (size_t)nraw, npz = (size_t)np;
	m.parent = vc__alloc(s, sizeof(int32_t) * nr);
	m.parity = vc__alloc(s, sizeof(int8_t) * nr);
	m.owner = vc__alloc(s, sizeof(int32_t) * nr);
	m.rep = vc__alloc(s, sizeof(int32_t) * nr);
	m.ncopy = vc__alloc(s, sizeof(int32_t) * nr);
	m.first_copy = vc__alloc(s, sizeof(int32_t) * nr);
	m.last_copy = vc__alloc(s, sizeof(int32_t) * nr);
	m.cls = vc__alloc(s, npz);
	m.ord = vc__alloc(s, sizeof(int32_t) * npz);
	/* the sweep's order: (left end on x, prim) for bounded prims, by a
	 * radix sort that keeps the order of the prims (qsort's comparisons
	 * were a twentieth of compiling a million spheres) */
	entry *sweep = vc__alloc(s, sizeof(entry) * npz);
	int32_t *newid = vc__alloc(s, sizeof(int32_t) * nr);
	vc_status st = VC_OK;
	if (!m.parent || !m.parity || !m.owner || !m.rep || !m.ncopy ||
	    !m.first_copy || !m.last_copy || !m.cls || !m.ord || !sweep ||
	    !newid) {
		st = vc_scene_fail(s, VC_ERR_NOMEM, NULL, 0, 0, "out of memory");
		goto out;
	}
	for (int32_t i = 0; i < nraw; i++) {
		m.parent[i] = i;
		m.parity[i] = 1;
	}
	for (int32_t p = 0; p < np; p++)
		for (int32_t k = 0; k < s->prims[p].count; k++)
			m.owner[s->refs[s->prims[p].first + k].surf] = p;
	int32_t nb = 0;
	for (int32_t p = 0; p < np; p++) {
		m.cls[p] = (uint8_t)env_class(&penv[p]);
		m.ord[p] = p;
		if (m.cls[p] == ENV_BOUNDED) {
			sweep[nb].h = radix_key(penv[p].c[0] - penv[p].r);
			sweep[nb].item = p;
			nb++;
		}
	}
	if (nb > 0 && !radix_sort(s, sweep, (size_t)nb)) {
		st = vc_scene_fail(s, VC_ERR_NOMEM, NULL, 0, 0, "out of memory");
		goto out;
	}
	for (int32_t i = 0; i < nb; i++)
		m.ord[sweep[i].item] = i;

	st = find_copies(&m, nraw, s->merge_exhaustive);
	if (!st)
		st = search_all(&m, nraw, s->merge_exhaustive);
	if (st)
		goto out;
	for (int32_t i = 0; i < nraw; i++)
		if (m.rep[i] != i)
			unite(&m, i, m.rep[i], 1);

	/* compact IDs in order of first declaration */
	int32_t nsurf = 0;
	for (int32_t i = 0; i < nraw; i++) {
		int sg;
		int32_t r = find(&m, i, &sg);
		newid[i] = (r == i) ? nsurf++ : newid[r];
	}
	for (int32_t k = 0; k < s->nrefs; k++) {
		int sg;
		int32_t raw_i = s->refs[k].surf;
		find(&m, raw_i, &sg);
		s->refs[k].surf = newid[raw_i];
		s->refs[k].sign *= sg;
	}
	/* the distinct surfaces in place, in order (newid[i] <= i), then
	 * the array is the scene's: no second copy of every surface */
	for (int32_t i = 0; i < nraw; i++)
		if (m.parent[i] == i && newid[i] != i)
			raw[newid[i]] = raw[i];
	surface *sh = vc__realloc(s, raw, sizeof(surface) * (size_t)cap,
	                          sizeof(surface) * (size_t)nsurf);
	if (!sh) {
		st = vc_scene_fail(s, VC_ERR_NOMEM, NULL, 0, 0, "out of memory");
		goto out;
	}
	s->surf = sh;
	s->nsurf = nsurf;
	*rawp = NULL;
	st = index_owners(s);
out:
	vc__free(s, m.parent, sizeof(int32_t) * nr);
	vc__free(s, m.parity, sizeof(int8_t) * nr);
	vc__free(s, m.owner, sizeof(int32_t) * nr);
	vc__free(s, m.rep, sizeof(int32_t) * nr);
	vc__free(s, m.ncopy, sizeof(int32_t) * nr);
	vc__free(s, m.first_copy, sizeof(int32_t) * nr);
	vc__free(s, m.last_copy, sizeof(int32_t) * nr);
	vc__free(s, m.cls, npz);
	vc__free(s, m.ord, sizeof(int32_t) * npz);
	vc__free(s, sweep, sizeof(entry) * npz);
	vc__free(s, newid, sizeof(int32_t) * nr);
	return st;
}
