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

#if defined(__GNUC__)
#define NOINLINE __attribute__((noinline))
#define ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define NOINLINE
#define ALWAYS_INLINE inline
#endif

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

/* The Blinn-Phong highlight of light l along L (unit) at a point of
 * viewer-facing normal ns seen along dir, added to hl; kept out of the
 * loop of shade_owned so that plain materials pay nothing for it. */
static NOINLINE void highlight(const material *m, const light *l,
                               const double L[3], const double ns[3],
                               const double dir[3], const float att[3],
                               double hl[3])
{
	double H[3];
	v3_sub(H, L, dir);
	/* L and -dir are unit: H is as long as 2 cos of half their angle, 0
	 * only for a light straight behind the point, which gives none */
	double len = v3_len(H);
	double nh = len > 0 ? v3_dot(ns, H) / len : 0;
	double g = nh > 0 ? pow(nh, m->shininess) : 0;
	for (int i = 0; i < 3; i++)
		hl[i] += g * m->specular[i] * l->color[i] * att[i];
}

/* v3_normalize, bit for bit, with its common case inline in both copies
 * of shade_body (GCC otherwise calls it out of line there). */
static ALWAYS_INLINE double to_unit(double a[3])
{
	double l = v3_len(a);
	if (!(l > 1e-150 && l < 1e150))
		return v3_normalize(a);
	v3_scale(a, a, 1.0 / l);
	return l;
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
	v3_copy(ns, n);
	if (v3_dot(ns, dir) > 0)
		v3_scale(ns, ns, -1);
	double acc[3], hl[3] = { 0, 0, 0 };
	for (int i = 0; i < 3; i++)
		acc[i] = (double)s->ambient * m->ambient;
	for (int32_t k = 0; k < c->nlights; k++) {
		const light *l = &c->lights[k];
		double L[3];
		v3_sub(L, l->pos, p);
		double dist = to_unit(L);
		double ndl = v3_dot(ns, L);
		if (!(ndl > 0))
			continue;
		float att[3] = { 1, 1, 1 };
		if (c->shadows && !through && k < 32 && (known >> k & 1)) {
			c->shadow_certified++;
		} else if (c->shadows) {
			bool guess = !through && k < SHADE_GUESSES && c->dark &&
			             c->occluder[k] >= 0;
			if (guess && c->dark(c->dark_ctx, k, c->occluder[k], hit->surf,
			                     p, L, dist)) {
				c->shadow_dark++;
				continue;
			}
			c->shadow_rays++;
			if (through) {
				if (!light_through(s, w, c, hit, p, L, dist, att))
					continue;
			} else if (cull_blocked(s, c->culling, w, p, L, dist, hit->surf)) {
				if (c->dark && k < SHADE_GUESSES)
					c->occluder[k] = w->blocker;
				continue;
			}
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
	/* Saturate: bright materials and lights may overflow a float. */
	for (int i = 0; i < 3; i++) {
		double v = acc[i] * m->color[i];
		if (specular)
			v += hl[i];
		rgb[i] = v < VC_COLOR_MAX ? (float)v : (float)VC_COLOR_MAX;
	}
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

uint32_t shade_owned(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                     const csg_hit *hit, int32_t owner, uint32_t known,
                     const double p[3], const double n[3],
                     const double dir[3], float rgb[3])
{
	const material *m = opt_material(s, owner);
	if ((m->optics & MAT_SPECULAR) || c->transparent)
		return shade_optics(s, w, c, hit, m, p, n, dir, rgb, known);
	return shade_body(s, w, c, hit, m, p, n, dir, rgb, known, false);
}
