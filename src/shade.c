/*
 * shade.c - ambient plus Lambert diffuse from point lights, in linear
 * light.  Surfaces are lit from the side the viewer sees, so the inside of
 * a hollow, seen through a hole, is lit like the outside.
 */
#include <math.h>

#include "shade.h"
#include "vec.h"

static const material default_material = { { 0.8f, 0.8f, 0.8f }, 1.0f, 1.0f };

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
}

uint32_t shade_hit(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                   const csg_hit *hit, const double p[3], const double n[3],
                   const double dir[3], float rgb[3])
{
	return shade_owned(s, w, c, hit, csg_owner(s, hit, p), p, n, dir, rgb);
}

uint32_t shade_owned(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                     const csg_hit *hit, int32_t owner, const double p[3],
                     const double n[3], const double dir[3], float rgb[3])
{
	uint32_t lit = 0;
	int32_t mi = s->prims[owner].material;
	const material *m = mi >= 0 ? &s->mat[mi] : &default_material;
	double ns[3];
	v3_copy(ns, n);
	if (v3_dot(ns, dir) > 0)
		v3_scale(ns, ns, -1);
	double acc[3];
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
		if (c->shadows) {
			c->shadow_rays++;
			if (csg_blocked(s, w, p, L, dist, hit->surf))
				continue;
		}
		for (int i = 0; i < 3; i++)
			acc[i] += m->diffuse * ndl * l->color[i];
		lit |= 1u << (k % 32);
	}
	/* Saturate: bright materials and lights may overflow a float. */
	for (int i = 0; i < 3; i++) {
		double v = acc[i] * m->color[i];
		rgb[i] = v < VC_COLOR_MAX ? (float)v : (float)VC_COLOR_MAX;
	}
	return lit;
}
