/*
 * shade.c - ambient plus Lambert diffuse from point lights, in linear
 * light, and the Blinn-Phong highlight of materials that ask for one.
 * Surfaces are lit from the side the viewer sees, so the inside of a
 * hollow, seen through a hole, is lit like the outside.
 */
#include <math.h>
#include <string.h>

#include "optics.h"
#include "shade.h"
#include "vec.h"

static bool nonneg(const float v[3])
{
	return v[0] >= 0 && v[1] >= 0 && v[2] >= 0;
}

/* Whether every hit's colour is monotone in what each light brings, that
 * in [0, 1]: no coefficient or light negative, no transmission above 1
 * (then a shadow ray carries at most 1 in each channel). */
static bool monotone(const vc_scene *s)
{
	if (!(s->ambient >= 0))
		return false;
	for (int32_t k = 0; k < s->nlights; k++)
		if (!nonneg(s->lights[k].color))
			return false;
	for (int32_t i = 0; i < s->nprims; i++) {
		const material *m = opt_material(s, i);
		if (!(m->ambient >= 0 && m->diffuse >= 0) || !nonneg(m->color) ||
		    !nonneg(m->specular) || !nonneg(m->transmit))
			return false;
		for (int j = 0; j < 3; j++)
			if (m->transmit[j] > 1)
				return false;
	}
	return true;
}

void shade_setup(const vc_scene *s, bool shadows, shade_ctx *c)
{
	c->lights = s->lights;
	c->nlights = s->nlights;
	if (s->nlights == 0) {
		v3_copy(c->headlight.pos, s->cam.eye);
		c->headlight.color[0] = c->headlight.color[1] = c->headlight.color[2] = 1;
		c->lights = &c->headlight;
		c->nlights = 1;
	}
	c->shadows = shadows;
	c->shadow_rays = 0;
	c->shadow_certified = 0;
	c->shadow_dark = 0;
	c->dark = NULL;
	c->dark_ctx = NULL;
	for (int k = 0; k < SHADE_GUESSES; k++)
		c->occluder[k] = -1;
	c->shadow_transmissions = 0;
	memset(c->secondary, 0, sizeof c->secondary);
	c->max_depth = s->max_depth;
	c->cutoff = s->cutoff;
	/* what the scene's primitives use, so that a scene pays only for
	 * that */
	unsigned used = 0;
	for (int32_t i = 0; i < s->nprims; i++)
		used |= opt_material(s, i)->optics;
	c->transparent = (used & MAT_TRANSMIT) != 0;
	c->bounded = monotone(s);
	c->optics = (used & (MAT_REFLECT | MAT_TRANSMIT)) != 0 && s->max_depth > 0;
	c->culling = NULL;
}

uint32_t shade_hit(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                   const csg_hit *hit, const double p[3], const double n[3],
                   const double dir[3], float rgb[3])
{
	return shade_owned(s, w, c, hit, csg_owner(s, w, hit, p), 0, p, n, dir,
	                   rgb);
}

/* Whether light L (unit, dist away) reaches p through transparent
 * solids; att is what of it does. */
static bool light_through(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                          const csg_hit *hit, const double p[3],
                          const double L[3], double dist, float att[3])
{
	bool crossed;
	bool lit = opt_transmittance(s, w, c->culling, p, L, dist, hit->surf,
	                             c->cutoff, att, &crossed);
	c->shadow_transmissions += crossed;
	return lit;
}

/* Whether light k along L (unit, dist away) reaches p, when nothing
 * known says so: through transparent solids (through), att what of it
 * does; else unless the dark proof from k's guess or a shadow ray finds
 * it blocked, the ray's blocker then k's guess. */
static ALWAYS_INLINE bool reaches(const vc_scene *s, csg_scratch *w,
                                  shade_ctx *c, const csg_hit *hit, int32_t k,
                                  const double p[3], const double L[3],
                                  double dist, bool through, float att[3])
{
	bool guess = !through && k < SHADE_GUESSES && c->dark &&
	             c->occluder[k] >= 0;
	if (guess && c->dark(c->dark_ctx, k, c->occluder[k], hit->surf, p, L,
	                     dist)) {
		c->shadow_dark++;
		return false;
	}
	c->shadow_rays++;
	if (through)
		return light_through(s, w, c, hit, p, L, dist, att);
	if (cull_blocked(s, c->culling, w, p, L, dist, hit->surf)) {
		if (c->dark && k < SHADE_GUESSES)
			c->occluder[k] = w->blocker;
		return false;
	}
	return true;
}

/* The Blinn-Phong highlight of light l along L (unit) at a point of
 * viewer-facing normal ns seen along dir, added to hl; kept out of the
 * loop of shade_owned so that plain materials pay nothing for it. */
static double highlight_of(const material *m, const double L[3],
                           const double ns[3], const double dir[3])
{
	double H[3];
	v3_sub(H, L, dir);
	/* L and -dir are unit: H is as long as 2 cos of half their angle, 0
	 * only for a light straight behind the point, which gives none */
	double len = v3_len(H);
	double nh = len > 0 ? v3_dot(ns, H) / len : 0;
	return nh > 0 ? pow(nh, m->shininess) : 0;
}

static NOINLINE void highlight(const material *m, const light *l,
                               const double L[3], const double ns[3],
                               const double dir[3], const float att[3],
                               double hl[3])
{
	double g = highlight_of(m, L, ns, dir);
	for (int i = 0; i < 3; i++)
		hl[i] += g * m->specular[i] * l->color[i] * att[i];
}

/* The normal n turned to the viewer's side, into ns. */
static ALWAYS_INLINE void viewer_side(double ns[3], const double n[3],
                                      const double dir[3])
{
	v3_copy(ns, n);
	if (v3_dot(ns, dir) > 0)
		v3_scale(ns, ns, -1);
}

/* The unit direction L from p to light l, its distance in *dist, and the
 * cosine to ns (the light faces the point when it is > 0). */
static ALWAYS_INLINE double towards(const light *l, const double p[3],
                                    const double ns[3], double L[3],
                                    double *dist)
{
	v3_sub(L, l->pos, p);
	*dist = v3_normalize(L);
	return v3_dot(ns, L);
}

/* The colour rgb from the sums of the ambient and diffuse light acc and
 * (with specular) of the highlights hl, saturated: bright materials and
 * lights may overflow a float. */
static ALWAYS_INLINE void finish(const material *m, const double acc[3],
                                 const double hl[3], bool specular,
                                 float rgb[3])
{
	for (int i = 0; i < 3; i++) {
		double v = acc[i] * m->color[i];
		if (specular)
			v += hl[i];
		rgb[i] = v < VC_COLOR_MAX ? (float)v : (float)VC_COLOR_MAX;
	}
}

/* The shading of shade_owned, for material m; with optics false (a
 * constant where it is inlined) the highlight and the transparent
 * shadows compile away, so that plain scenes run the paper's loop. */
static ALWAYS_INLINE uint32_t shade_body(const vc_scene *s, csg_scratch *w,
                                         shade_ctx *c, const csg_hit *hit,
                                         const material *m, const double p[3],
                                         const double n[3], const double dir[3],
                                         float rgb[3], uint32_t known,
                                         bool optics)
{
	uint32_t lit = 0;
	bool specular = optics && (m->optics & MAT_SPECULAR);
	bool through = optics && c->transparent;
	double ns[3];
	viewer_side(ns, n, dir);
	double acc[3], hl[3] = { 0, 0, 0 };
	for (int i = 0; i < 3; i++)
		acc[i] = (double)s->ambient * m->ambient;
	for (int32_t k = 0; k < c->nlights; k++) {
		const light *l = &c->lights[k];
		double L[3], dist;
		double ndl = towards(l, p, ns, L, &dist);
		if (!(ndl > 0))
			continue;
		float att[3] = { 1, 1, 1 };
		if (c->shadows && !through && k < 32 && (known >> k & 1)) {
			c->shadow_certified++;
		} else if (c->shadows &&
		           !reaches(s, w, c, hit, k, p, L, dist, through, att)) {
			continue;
		}
		if (through)
			for (int i = 0; i < 3; i++)
				acc[i] += m->diffuse * ndl * l->color[i] * att[i];
		else
			for (int i = 0; i < 3; i++)
				acc[i] += m->diffuse * ndl * l->color[i];
		if (specular)
			highlight(m, l, L, ns, dir, att, hl);
		lit |= 1u << (k % 32);
	}
	finish(m, acc, hl, specular, rgb);
	return lit;
}

static NOINLINE uint32_t shade_optics(const vc_scene *s, csg_scratch *w,
                                      shade_ctx *c, const csg_hit *hit,
                                      const material *m, const double p[3],
                                      const double n[3], const double dir[3],
                                      float rgb[3], uint32_t known)
{
	return shade_body(s, w, c, hit, m, p, n, dir, rgb, known, true);
}

static ALWAYS_INLINE uint32_t shade_by(const vc_scene *s, csg_scratch *w,
                                       shade_ctx *c, const csg_hit *hit,
                                       const material *m, uint32_t known,
                                       const double p[3], const double n[3],
                                       const double dir[3], float rgb[3])
{
	if ((m->optics & MAT_SPECULAR) || c->transparent)
		return shade_optics(s, w, c, hit, m, p, n, dir, rgb, known);
	return shade_body(s, w, c, hit, m, p, n, dir, rgb, known, false);
}

uint32_t shade_owned(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                     const csg_hit *hit, int32_t owner, uint32_t known,
                     const double p[3], const double n[3],
                     const double dir[3], float rgb[3])
{
	return shade_by(s, w, c, hit, opt_material(s, owner), known, p, n, dir,
	                rgb);
}

/* ---- hits whose lights no one asks for ---------------------------------- */

enum { LIGHT_OPEN, LIGHT_BLOCKED, LIGHT_PASSED };

/* shade_body's sums over the lights f in one pass, those still open
 * taken as blocked (into dark) and as clear (into clear: a term times 1
 * is the term); f's terms are in shade_body's order of operations, so
 * that each times att is the term shade_body adds. */
static void sum_facing(const material *m, double amb, const shade_facing *f,
                       int nf, float dark[3], float clear[3])
{
	double acc[2][3] = { { amb, amb, amb }, { amb, amb, amb } };
	double hl[2][3] = { { 0, 0, 0 }, { 0, 0, 0 } };
	for (int j = 0; j < nf; j++) {
		if (f[j].state == LIGHT_BLOCKED)
			continue;
		for (int i = 0; i < 3; i++) {
			if (f[j].state == LIGHT_OPEN) {
				acc[1][i] += f[j].d[i];
				hl[1][i] += f[j].h[i];
				continue;
			}
			double x = f[j].d[i] * f[j].att[i], y = f[j].h[i] * f[j].att[i];
			acc[0][i] += x;
			acc[1][i] += x;
			hl[0][i] += y;
			hl[1][i] += y;
		}
	}
	bool specular = (m->optics & MAT_SPECULAR) != 0;
	finish(m, acc[0], hl[0], specular, dark);
	finish(m, acc[1], hl[1], specular, clear);
}

/* shade_body's shadow ray for the light f (known 0): blocked or passed,
 * with what passed in f->att. */
static void cast_for(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                     const csg_hit *hit, const double p[3], shade_facing *f)
{
	f->att[0] = f->att[1] = f->att[2] = 1;
	f->state = reaches(s, w, c, hit, f->k, p, f->L, f->dist, c->transparent,
	                   f->att) ? LIGHT_PASSED : LIGHT_BLOCKED;
}

void shade_defer(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                 const csg_hit *hit, int32_t owner, const double p[3],
                 const double n[3], const double dir[3], shade_pending *pd,
                 float lo[3], float hi[3])
{
	const material *m = opt_material(s, owner);
	double amb = (double)s->ambient * m->ambient;
	/* a diffuse colour shows every light: nothing to save.  A zero amb
	 * must be +0 so that equal sums are equal floats. */
	if (!c->shadows || !c->bounded || !(m->diffuse == 0 ||
	    (m->color[0] == 0 && m->color[1] == 0 && m->color[2] == 0)) ||
	    signbit(amb))
		goto settle;
	double ns[3];
	viewer_side(ns, n, dir);
	bool specular = (m->optics & MAT_SPECULAR) != 0;
	pd->hit = hit;
	pd->p = p;
	pd->m = m;
	pd->amb = amb;
	pd->nf = 0;
	for (int32_t k = 0; k < c->nlights; k++) {
		const light *l = &c->lights[k];
		double L[3], dist;
		double ndl = towards(l, p, ns, L, &dist);
		if (!(ndl > 0))
			continue;
		if (pd->nf == SHADE_PENDING_LIGHTS)
			goto settle;
		shade_facing *e = &pd->f[pd->nf++];
		e->k = k;
		e->state = LIGHT_OPEN;
		v3_copy(e->L, L);
		e->dist = dist;
		double g = specular ? highlight_of(m, L, ns, dir) : 0;
		for (int i = 0; i < 3; i++) {
			e->d[i] = m->diffuse * ndl * l->color[i];
			e->h[i] = g * m->specular[i] * l->color[i];
		}
	}
	/* Every term is >= 0 and each rounding monotone, so the colour lies
	 * between the sums with the open lights blocked and clear */
	sum_facing(m, pd->amb, pd->f, pd->nf, lo, hi);
	return;
settle:  /* at once: shade_owned's colour in both bounds */
	shade_by(s, w, c, hit, m, 0, p, n, dir, hi);
	memcpy(lo, hi, 3 * sizeof *lo);
	pd->nf = -1;
}

bool shade_ask(const vc_scene *s, csg_scratch *w, shade_ctx *c,
               shade_pending *pd, float lo[3], float hi[3])
{
	/* the light that can change the colour most first */
	int best = -1;
	double most = -1;
	for (int j = 0; j < pd->nf; j++) {
		if (pd->f[j].state != LIGHT_OPEN)
			continue;
		double v = 0;
		for (int i = 0; i < 3; i++)
			v = fmax(v, pd->f[j].d[i] * pd->m->color[i] + pd->f[j].h[i]);
		if (v > most) {
			most = v;
			best = j;
		}
	}
	if (best < 0)  /* every light known: the two sums are one */
		return false;
	cast_for(s, w, c, pd->hit, pd->p, &pd->f[best]);
	sum_facing(pd->m, pd->amb, pd->f, pd->nf, lo, hi);
	return true;
}

void shade_unasked(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                   const csg_hit *hit, int32_t owner, const double p[3],
                   const double n[3], const double dir[3], float rgb[3])
{
	/* once the two sums are the same floats, no shadow ray can change
	 * the colour */
	shade_pending pd;
	float dark[3];
	shade_defer(s, w, c, hit, owner, p, n, dir, &pd, dark, rgb);
	while (memcmp(rgb, dark, sizeof dark) != 0 &&
	       shade_ask(s, w, c, &pd, dark, rgb))
		;
}
