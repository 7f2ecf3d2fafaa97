/*
 * secondary.c - the paper's illumination model beyond one level (its
 * Fig. 1-2): at a hit on a reflective or transparent material, the
 * mirror ray and the refracted ray, each weighted (optics.c) and traced
 * by the same exact intersection as primary rays, on the scene's whole
 * tree (a region's pruned tree answers only for the region's primary
 * rays), from inside a solid as well as from outside.  A ray leaves its
 * surface by csg_first_hit_from's rule, with no offset.
 */
#include <math.h>
#include <string.h>

#include "optics.h"
#include "secondary.h"
#include "vec.h"

static bool worth(const shade_ctx *c, const float wt[3])
{
	float l = opt_largest(wt);
	return l > 0 && l >= c->cutoff;
}

/* Adds to rgb the secondary rays of a hit reached with weight wt at
 * depth, inside a medium absorbing sigma (NULL: none); first[0] and
 * first[1] get the surfaces the reflected and refracted rays hit (-1: a
 * miss, -2: not cast). */
static void bounce(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                   const csg_hit *hit, const material *m, const double p[3],
                   const double n[3], const double d[3], int depth,
                   const float wt[3], const float *sigma, float rgb[3],
                   int32_t first[2])
{
	first[0] = first[1] = -2;
	if (!(m->optics & (MAT_REFLECT | MAT_TRANSMIT)) || depth >= c->max_depth)
		return;
	opt_split sp;
	opt_weights(m, d, n, &sp);
	float wr[3], wtr[3], li[3];
	for (int i = 0; i < 3; i++) {
		wr[i] = wt[i] * sp.refl[i];
		wtr[i] = wt[i] * sp.refr[i];
	}
	if (worth(c, wr)) {
		double r[3];
		opt_reflect(r, d, sp.nf);
		c->secondary[sp.tir ? SEC_INTERNAL : SEC_REFLECT]++;
		/* it stays on the side it came from, in the same medium */
		sec_radiance(s, w, c, p, r, hit->surf, depth + 1, wr, sigma, li,
		             &first[0]);
		for (int i = 0; i < 3; i++)
			rgb[i] += sp.refl[i] * li[i];
	}
	double t[3];
	if (worth(c, wtr) && opt_refract(t, d, sp.nf, sp.n1, sp.n2)) {
		c->secondary[SEC_REFRACT]++;
		bool absorbs = m->absorb[0] > 0 || m->absorb[1] > 0 || m->absorb[2] > 0;
		const float *inside = sp.entering && absorbs ? m->absorb : NULL;
		sec_radiance(s, w, c, p, t, hit->surf, depth + 1, wtr, inside, li,
		             &first[1]);
		for (int i = 0; i < 3; i++)
			rgb[i] += sp.refr[i] * li[i];
	}
}

static void saturate(float rgb[3])
{
	for (int i = 0; i < 3; i++)
		if (!(rgb[i] < VC_COLOR_MAX))
			rgb[i] = VC_COLOR_MAX;
}

void sec_radiance(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                  const double p[3], const double d[3], int32_t from,
                  int depth, const float wt[3], const float *sigma,
                  float out[3], int32_t *first)
{
	csg_hit h;
	double t = INFINITY;
	if (cull_first_hit_from(s, c->culling, w, p, d, INFINITY, from,
	                        &w->count.secondary_surface_tests, &h)) {
		double q[3], n[3];
		t = h.t;
		v3_madd(q, p, h.t, d);
		csg_normal(s, &h, q, n);
		int32_t owner = csg_owner(s, w, &h, q);
		shade_unasked(s, w, c, &h, owner, q, n, d, out);
		int32_t seen[2];
		bounce(s, w, c, &h, opt_material(s, owner), q, n, d, depth, wt, sigma,
		       out, seen);
		*first = h.surf;
	} else {
		for (int i = 0; i < 3; i++)
			out[i] = s->background[i];
		*first = -1;
	}
	if (sigma)  /* Beer-Lambert over the stretch inside */
		for (int i = 0; i < 3; i++)
			if (sigma[i] > 0)
				out[i] = (float)(out[i] * exp(-(double)sigma[i] * t));
	saturate(out);
}

uint64_t sec_add(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                 const csg_hit *hit, int32_t owner, const double p[3],
                 const double n[3], const double d[3], float rgb[3])
{
	const material *m = opt_material(s, owner);
	if (!(m->optics & (MAT_REFLECT | MAT_TRANSMIT)))
		return 0;
	static const float one[3] = { 1, 1, 1 };
	int32_t first[2];
	bounce(s, w, c, hit, m, p, n, d, 0, one, NULL, rgb, first);
	saturate(rgb);
	return (uint64_t)(uint32_t)(first[0] + 2) << 32 | (uint32_t)(first[1] + 2);
}
