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
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "envelope.h"
#include "merge.h"
#include "quadric.h"
#include "vec.h"

#define MAX_SAMPLES 18

typedef struct merger {
	vc_scene *s;
	const surface *raw;
	const sphere_env *penv;
	int32_t *parent;
	int8_t *parity;    /* orientation relative to the parent */
	int32_t *owner;    /* primitive of each raw surface */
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
	memcpy(fm, sf->m, sizeof fm);
	fm[3] = sf->rel[0];
	fm[7] = sf->rel[1];
	fm[11] = sf->rel[2];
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

static void compare_prims(merger *m, int32_t p, int32_t q)
{
	const prim *pp = &m->s->prims[p], *pq = &m->s->prims[q];
	for (int32_t i = 0; i < pp->count; i++)
		for (int32_t j = 0; j < pq->count; j++) {
			int32_t a = m->s->refs[pp->first + i].surf;
			int32_t b = m->s->refs[pq->first + j].surf;
			int sa, sb;
			if (find(m, a, &sa) == find(m, b, &sb))
				continue;  /* already one surface */
			int sign = same_surface(m, a, b);
			if (sign)
				unite(m, a, b, sign);
		}
}

static int cmp_left(const void *x, const void *y)
{
	const double *a = x, *b = y;
	if (a[0] != b[0])
		return a[0] < b[0] ? -1 : 1;
	return (a[1] > b[1]) - (a[1] < b[1]);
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

vc_status merge_surfaces(vc_scene *s, const surface *raw, int32_t nraw,
                         const sphere_env *penv)
{
	merger m = { s, raw, penv, NULL, NULL, NULL };
	int32_t np = s->nprims;
	m.parent = vc__alloc(s, sizeof(int32_t) * (size_t)nraw);
	m.parity = vc__alloc(s, sizeof(int8_t) * (size_t)nraw);
	m.owner = vc__alloc(s, sizeof(int32_t) * (size_t)nraw);
	/* sweep list: (left end on x, prim) for bounded prims */
	double *sweep = vc__alloc(s, sizeof(double) * 2 * (size_t)np);
	int32_t *unb = vc__alloc(s, sizeof(int32_t) * (size_t)np);
	int32_t *newid = vc__alloc(s, sizeof(int32_t) * (size_t)nraw);
	vc_status st = VC_OK;
	if (!m.parent || !m.parity || !m.owner || !sweep || !unb || !newid) {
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

	int32_t nb = 0, nu = 0;
	for (int32_t p = 0; p < np; p++) {
		if (env_bounded(&penv[p])) {
			sweep[2 * nb] = penv[p].c[0] - penv[p].r;
			sweep[2 * nb + 1] = p;
			nb++;
		} else if (penv[p].r == INFINITY) {
			unb[nu++] = p;
		}
	}
	qsort(sweep, (size_t)nb, 2 * sizeof(double), cmp_left);
	double tol = s->tol;
	for (int32_t i = 0; i < nb; i++) {
		int32_t p = (int32_t)sweep[2 * i + 1];
		double right = penv[p].c[0] + penv[p].r + tol;
		for (int32_t j = i + 1; j < nb && sweep[2 * j] <= right; j++) {
			int32_t q = (int32_t)sweep[2 * j + 1];
			if (v3_dist(penv[p].c, penv[q].c) <= penv[p].r + penv[q].r + tol)
				compare_prims(&m, p, q);
		}
	}
	for (int32_t i = 0; i < nu; i++)
		for (int32_t q = 0; q < np; q++)
			if (q != unb[i] && (penv[q].r != INFINITY || q > unb[i]))
				compare_prims(&m, unb[i], q);

	/* compact IDs in order of first declaration */
	int32_t nsurf = 0;
	for (int32_t i = 0; i < nraw; i++) {
		int sg;
		int32_t r = find(&m, i, &sg);
		newid[i] = (r == i) ? nsurf++ : newid[r];
	}
	s->surf = vc__alloc(s, sizeof(surface) * (size_t)nsurf);
	if (!s->surf) {
		st = vc_scene_fail(s, VC_ERR_NOMEM, NULL, 0, 0, "out of memory");
		goto out;
	}
	s->nsurf = nsurf;
	for (int32_t i = 0; i < nraw; i++)
		if (m.parent[i] == i)
			s->surf[newid[i]] = raw[i];
	for (int32_t k = 0; k < s->nrefs; k++) {
		int sg;
		int32_t raw_i = s->refs[k].surf;
		find(&m, raw_i, &sg);
		s->refs[k].surf = newid[raw_i];
		s->refs[k].sign *= sg;
	}
	st = index_owners(s);
out:
	vc__free(s, m.parent, sizeof(int32_t) * (size_t)nraw);
	vc__free(s, m.parity, sizeof(int8_t) * (size_t)nraw);
	vc__free(s, m.owner, sizeof(int32_t) * (size_t)nraw);
	vc__free(s, sweep, sizeof(double) * 2 * (size_t)np);
	vc__free(s, unb, sizeof(int32_t) * (size_t)np);
	vc__free(s, newid, sizeof(int32_t) * (size_t)nraw);
	return st;
}
