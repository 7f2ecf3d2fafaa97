/*
 * optics.c - the formulas of the optical model (PAPER.md section 8's one
 * level of shading widened to its Fig. 1-2: reflection and refraction):
 * Fresnel, the mirror and Snell directions, a material's weights, and
 * shadow rays through transparent solids.  Outside every solid the index
 * is 1.
 */
#include <math.h>

#include "optics.h"
#include "vec.h"

const material opt_default_material = {
	{ 0.8f, 0.8f, 0.8f }, 1.0f, 1.0f, 0, 0, { 0, 0, 0 }, 50.0f,
	{ 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 }, 1.0
};

/* 1 - sin^2 of the refracted angle: negative under total internal
 * reflection.  One expression for opt_fresnel, opt_refract and
 * opt_weights, so that they agree on where it starts. */
static double cos_t_squared(double cos_i, double n1, double n2)
{
	double eta = n1 / n2;
	return 1 - eta * eta * (1 - cos_i * cos_i);
}

double opt_fresnel(double cos_i, double n1, double n2)
{
	double k = cos_t_squared(cos_i, n1, n2);
	if (k < 0)
		return 1;
	double cos_t = sqrt(k);
	double rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t);
	double rp = (n1 * cos_t - n2 * cos_i) / (n1 * cos_t + n2 * cos_i);
	return (rs * rs + rp * rp) / 2;
}

void opt_reflect(double r[3], const double d[3], const double n[3])
{
	v3_madd(r, d, -2 * v3_dot(d, n), n);
	v3_normalize(r);
}

bool opt_refract(double t[3], const double d[3], const double n[3], double n1,
                 double n2)
{
	double c1 = -v3_dot(d, n);
	double k = cos_t_squared(c1, n1, n2);
	if (k < 0)
		return false;
	double eta = n1 / n2;
	v3_scale(t, d, eta);
	v3_madd(t, t, eta * c1 - sqrt(k), n);
	v3_normalize(t);
	return true;
}

/* |dn| at most 1, as fmin(fabs(dn), 1) (1 for a NaN), without libm's
 * call. */
static double unit_cos(double dn)
{
	double c = fabs(dn);
	return c < 1 ? c : 1;
}

void opt_weights(const material *m, const double d[3], const double n[3],
                 opt_split *out)
{
	double dn = v3_dot(d, n);
	out->entering = dn < 0;
	v3_scale(out->nf, n, out->entering ? 1 : -1);
	double cos_i = unit_cos(dn);
	out->n1 = out->entering ? 1 : m->ior;
	out->n2 = out->entering ? m->ior : 1;
	double F = m->fresnel ? opt_fresnel(cos_i, out->n1, out->n2) : 0;
	out->tir = (m->optics & MAT_TRANSMIT) &&
	           cos_t_squared(cos_i, out->n1, out->n2) < 0;
	for (int i = 0; i < 3; i++) {
		float r = m->fresnel ? (float)(m->reflect[i] * F) : m->reflect[i];
		float t = m->fresnel ? (float)(m->transmit[i] * (1 - F)) : m->transmit[i];
		out->refl[i] = out->tir ? r + t : r;
		out->refr[i] = out->tir ? 0 : t;
	}
}

/* What crossing the boundary of the hit h at x on the way along L does
 * to att, after a stretch of length len inside when it leaves: false
 * for an opaque boundary.  A shadow ray goes straight, so it meets no
 * critical angle: its Fresnel term is that of light entering at its
 * angle, whichever way it crosses. */
static bool cross(const vc_scene *s, csg_scratch *w, const csg_hit *h,
                  const double x[3], const double L[3], double len,
                  float att[3])
{
	double n[3];
	csg_normal(s, h, x, n);
	const material *m = opt_material(s, csg_owner(s, w, h, x));
	if (!(m->optics & MAT_TRANSMIT))
		return false;
	double dn = v3_dot(L, n);
	double F = m->fresnel ? opt_fresnel(unit_cos(dn), 1, m->ior) : 0;
	for (int i = 0; i < 3; i++) {
		double a = m->transmit[i] * (1 - F);
		/* leaving: the stretch just gone was inside (clear glass's
		 * exp(-0 len) is 1, exactly, for the finite len here) */
		if (dn > 0 && m->absorb[i] != 0)
			a *= exp(-(double)m->absorb[i] * len);
		att[i] = (float)(att[i] * a);
	}
	return true;
}

/* Whether a shadow ray, att after a crossing, goes on. */
static bool goes_on(const float att[3], float cutoff)
{
	float l = opt_largest(att);
	return l >= cutoff && l > 0;
}

bool opt_transmittance(const vc_scene *s, csg_scratch *w, const cull *c,
                       const double p[3], const double L[3], double dist,
                       int32_t from, float cutoff, float att[3],
                       bool *crossed)
{
	uint64_t *tests = &w->count.shadow_surface_tests;
	csg_bounds b;
	att[0] = att[1] = att[2] = 1;
	*crossed = false;
	if (cull_segment_bounds(s, c, w, p, L, dist, from, tests, &b)) {
		/* every boundary point of the segment from one pass over the
		 * tree, in order: the ends of its intervals that count */
		double prev = 0;
		for (long i = 0; i < b.n && b.iv[i].lo < b.tmax; i++)
			for (int e = 0; e < 2; e++) {
				const span *x = &b.iv[i];
				csg_hit h = { e ? x->hi : x->lo, e ? x->shi : x->slo,
				              e ? x->dhi : x->dlo };
				if (!(h.t > b.tmin && h.t < b.tmax) || h.surf < 0 ||
				    (h.surf == b.skip_surf && h.t == b.skip_t))
					continue;
				double q[3];
				v3_madd(q, p, h.t, L);
				if (!cross(s, w, &h, q, L, h.t - prev, att))
					goto blocked;
				*crossed = true;
				if (!goes_on(att, cutoff))
					goto blocked;
				prev = h.t;
			}
		return true;
	}
	/* the spans cannot tell: crossing by crossing, each found by the
	 * inclusion tests; a line crosses each quadric at most twice, and
	 * each step moves on along it past a root, so the loop ends */
	double q[3];
	v3_copy(q, p);
	for (;;) {
		csg_hit h;
		if (!cull_first_hit_from(s, c, w, q, L, dist, from, tests, &h))
			return true;
		double x[3];
		v3_madd(x, q, h.t, L);
		if (!cross(s, w, &h, x, L, h.t, att))
			break;
		*crossed = true;
		if (!goes_on(att, cutoff))
			break;
		v3_copy(q, x);
		from = h.surf;
		dist -= h.t;
	}
blocked:
	att[0] = att[1] = att[2] = 0;
	return false;
}
