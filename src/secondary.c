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

/* What a hit's own colour goes through on its way out, in this order:
 * the light of its secondary rays added (add[0 .. nadd)), each channel
 * of sigma > 0 scaled by its Beer-Lambert factor (scale), saturation.
 * Each step is monotone in the colour, rounding too. */
typedef struct tail {
	float add[2][3];
	int nadd;
	const float *sigma;  /* NULL: no medium */
	double scale[3];
} tail;

static void saturate(float rgb[3])
{
	for (int i = 0; i < 3; i++)
		if (!(rgb[i] < VC_COLOR_MAX))
			rgb[i] = VC_COLOR_MAX;
}

static void run_tail(const tail *tl, const float own[3], float out[3])
{
	memcpy(out, own, 3 * sizeof *out);
	for (int j = 0; j < tl->nadd; j++)
		for (int i = 0; i < 3; i++)
			out[i] += tl->add[j][i];
	if (tl->sigma)
		for (int i = 0; i < 3; i++)
			if (tl->sigma[i] > 0)
				out[i] = (float)(out[i] * tl->scale[i]);
	saturate(out);
}

/* The colour out of a hit whose own colour lies in [lo, hi] (pd's
 * bounds, not the same): since the tail is monotone, once both bounds
 * come out as the same floats so does the own colour, and its shadow
 * rays are not cast; until then they are, one at a time. */
static void resolve(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                    shade_pending *pd, const tail *tl, float lo[3],
                    float hi[3], float out[3])
{
	for (;;) {
		float low[3];
		run_tail(tl, hi, out);
		run_tail(tl, lo, low);
		if (memcmp(out, low, sizeof low) == 0 ||
		    !shade_ask(s, w, c, pd, lo, hi))
			return;
	}
}

/* A secondary ray's light li, weighted by wt, added to rgb, or with tl
 * kept as its next addend. */
static ALWAYS_INLINE void give(tail *tl, const float wt[3], const float li[3], float rgb[3])
{
	if (tl) {
		for (int i = 0; i < 3; i++)
			tl->add[tl->nadd][i] = wt[i] * li[i];
		tl->nadd++;
	} else {
		for (int i = 0; i < 3; i++)
			rgb[i] += wt[i] * li[i];
	}
}

/* The secondary rays of a hit reached with weight wt at depth, inside a
 * medium absorbing sigma (NULL: none): the light each brings, weighted,
 * added to rgb, or with tl into its addends (rgb untouched); first[0]
 * and first[1] get the surfaces the reflected and refracted rays hit
 * (-1: a miss, -2: not cast). */
static void bounce(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                   const csg_hit *hit, const material *m, const double p[3],
                   const double n[3], const double d[3], int depth,
                   const float wt[3], const float *sigma, float rgb[3],
                   tail *tl, int32_t first[2])
{
	first[0] = first[1] = -2;
	if (tl)
		tl->nadd = 0;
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
		give(tl, sp.refl, li, rgb);
	}
	double t[3];
	if (worth(c, wtr) && opt_refract(t, d, sp.nf, sp.n1, sp.n2)) {
		c->secondary[SEC_REFRACT]++;
		bool absorbs = m->absorb[0] > 0 || m->absorb[1] > 0 || m->absorb[2] > 0;
		const float *inside = sp.entering && absorbs ? m->absorb : NULL;
		sec_radiance(s, w, c, p, t, hit->surf, depth + 1, wtr, inside, li,
		             &first[1]);
		give(tl, sp.refr, li, rgb);
	}
}

void sec_radiance(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                  const double p[3], const double d[3], int32_t from,
                  int depth, const float wt[3], const float *sigma,
                  float out[3], int32_t *first)
{
	csg_hit h;
	double t = INFINITY, q[3];
	shade_pending pd;
	float lo[3];
	tail tl;
	bool pending = false;
	if (cull_first_hit_from(s, c->culling, w, p, d, INFINITY, from,
	                        &w->count.secondary_surface_tests, &h)) {
		double n[3];
		t = h.t;
		v3_madd(q, p, h.t, d);
		csg_normal(s, &h, q, n);
		int32_t owner = csg_owner(s, w, &h, q);
		/* its own shadow rays wait for what its secondary rays bring */
		shade_defer(s, w, c, &h, owner, q, n, d, &pd, lo, out);
		pending = memcmp(lo, out, sizeof lo) != 0;
		int32_t seen[2];
		bounce(s, w, c, &h, opt_material(s, owner), q, n, d, depth, wt, sigma,
		       out, pending ? &tl : NULL, seen);
		*first = h.surf;
	} else {
		for (int i = 0; i < 3; i++)
			out[i] = s->background[i];
		*first = -1;
	}
	if (!pending) {
		if (sigma)  /* Beer-Lambert over the stretch inside */
			for (int i = 0; i < 3; i++)
				if (sigma[i] > 0)
					out[i] = (float)(out[i] * exp(-(double)sigma[i] * t));
		saturate(out);
		return;
	}
	tl.sigma = sigma;
	if (sigma)
		for (int i = 0; i < 3; i++)
			tl.scale[i] = sigma[i] > 0 ? exp(-(double)sigma[i] * t) : 1;
	float hi[3];
	memcpy(hi, out, sizeof hi);
	resolve(s, w, c, &pd, &tl, lo, hi, out);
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
	bounce(s, w, c, hit, m, p, n, d, 0, one, NULL, rgb, NULL, first);
	saturate(rgb);
	return (uint64_t)(uint32_t)(first[0] + 2) << 32 | (uint32_t)(first[1] + 2);
}
