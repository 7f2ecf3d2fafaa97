/* optics.h - the optical model's formulas (vecino(5), SHADING): Fresnel
 * reflectance, mirror and Snell directions, a material's weights at a
 * hit, and the light a shadow ray carries through transparent solids. */
#ifndef VC_OPTICS_H
#define VC_OPTICS_H

#include "cull.h"

/* The dielectric Fresnel reflectance, unpolarised, of light meeting a
 * boundary from index n1 into index n2 at cos_i (> 0) of the normal: the
 * mean of the s and p reflectances; 1 under total internal reflection. */
double opt_fresnel(double cos_i, double n1, double n2);

/* The mirror direction of d about the unit normal n. */
void opt_reflect(double r[3], const double d[3], const double n[3]);

/* The direction of d (unit) refracted through the boundary whose unit
 * normal n faces d's side (d . n < 0), from index n1 into n2, by Snell's
 * law; false under total internal reflection (t untouched). */
bool opt_refract(double t[3], const double d[3], const double n[3], double n1,
                 double n2);

/* What a material does with a ray meeting it along d at outward normal n
 * (the solid's): the indices on either side, and the weights of the
 * reflected and refracted rays (refr all 0 under total internal
 * reflection, whose weight is then in refl). */
typedef struct opt_split {
	bool entering;        /* d goes into the solid */
	bool tir;             /* total internal reflection */
	double n1, n2;        /* indices before and after the boundary */
	double nf[3];         /* the normal facing d's side */
	float refl[3], refr[3];
} opt_split;
void opt_weights(const material *m, const double d[3], const double n[3],
                 opt_split *out);

/* The light a shadow ray from p (on surface from) along unit L carries
 * to distance dist, each channel in [0, 1] in att: through each
 * transparent boundary it crosses the material's transmission weight
 * (with 1 - F under fresnel, F of light entering at the ray's angle: the
 * ray goes straight, so there is no total internal reflection), inside
 * each stretch exp(-absorption * length); an opaque boundary, or an
 * attenuation whose largest channel falls below cutoff, gives false.
 * *crossed is set when it went through a transparent solid.  Each
 * crossing is found on the tree c prunes for what is left of the segment
 * (c NULL: on the scene's). */
bool opt_transmittance(const vc_scene *s, csg_scratch *w, const cull *c,
                       const double p[3], const double L[3], double dist,
                       int32_t from, float cutoff, float att[3],
                       bool *crossed);

/* The largest of c's channels, NaNs passed over as fmaxf passes them
 * (inline: libm's fmaxf is a call). */
static inline float opt_largest(const float c[3])
{
	float m = c[1] > c[2] || c[2] != c[2] ? c[1] : c[2];
	return m > c[0] || c[0] != c[0] ? m : c[0];
}

/* The material of primitive owner's face (the default grey for none). */
extern const material opt_default_material;
static inline const material *opt_material(const vc_scene *s, int32_t owner)
{
	int32_t mi = s->prims[owner].material;
	return mi >= 0 ? &s->mat[mi] : &opt_default_material;
}

#endif
