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
}

uint32_t shade_hit(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                   const csg_hit *hit, const double p[3], const double n[3],
                   const double dir[3], float rgb[3])
{
	return shade_owned(s, w, c, hit, csg_owner(s, hit, p), p, n, dir, rgb);
}

/* Whether light L (unit, dist away) reaches p; att is what of it does
 * (1 unless it went through a transparent solid). */
static bool light_reaches(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                          const csg_hit *hit, const double p[3],
                          const double L[3], double dist, float att[3])
{
	att[0] = att[1] = att[2] = 1;
	if (!c->shadows)
		return true;
	c->shadow_rays++;
	if (!c->transparent)
		return !csg_blocked(s, w, p, L, dist, hit->surf);
	bool crossed;
	bool lit = opt_transmittance(s, w, p, L, dist, hit->surf, c->cutoff, att,
	                             &crossed);
	c->shadow_transmissions += crossed;
	return lit;
}

uint32_t shade_owned(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                     const csg_hit *hit, int32_t owner, const double p[3],
                     const double n[3], const double dir[3], float rgb[3])
{
	uint32_t lit = 0;
	const material *m = opt_material(s, owner);
	bool specular = (m->optics & MAT_SPECULAR) != 0;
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
		double dist = v3_normalize(L);
		double ndl = v3_dot(ns, L);
		if (!(ndl > 0))
			continue;
		float att[3];
		if (!light_reaches(s, w, c, hit, p, L, dist, att))
			continue;
		if (c->transparent)
			for (int i = 0; i < 3; i++)
				acc[i] += m->diffuse * ndl * l->color[i] * att[i];
		else
			for (int i = 0; i < 3; i++)
				acc[i] += m->diffuse * ndl * l->color[i];
		if (specular) {
			/* Blinn-Phong: the half vector between the light and the
			 * eye's direction */
			double H[3];
			v3_sub(H, L, dir);
			v3_normalize(H);
			double nh = v3_dot(ns, H);
			double g = nh > 0 ? pow(nh, m->shininess) : 0;
			for (int i = 0; i < 3; i++)
				hl[i] += g * m->specular[i] * l->color[i] * att[i];
		}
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
