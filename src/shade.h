/* shade.h - one level of shading, as in the paper. */
#ifndef VC_SHADE_H
#define VC_SHADE_H

#include "cull.h"

/* Kinds of secondary rays (secondary.h). */
enum { SEC_REFLECT, SEC_REFRACT, SEC_INTERNAL, SEC_KINDS };

/* The lights whose shadow rays keep a guess for the dark proof. */
#define SHADE_GUESSES 32

typedef struct shade_ctx {
	/* the render's pruning of shadow and secondary rays' trees; NULL:
	 * they walk the scene's */
	const cull *culling;
	const light *lights;
	int32_t nlights;
	light headlight;     /* used when the scene has no light */
	bool shadows;
	bool transparent;    /* some primitive's material transmits: shadow
	                        rays pass through it (optics.h) */
	bool optics;         /* some primitive's material reflects or
	                        transmits: hits cast secondary rays */
	bool bounded;        /* no coefficient or light negative, no
	                        transmission above 1: a colour is monotone in
	                        what each light brings (shade_unasked) */
	int max_depth;       /* the scene's */
	float cutoff;
	/* A proof that light k's shadow ray from p (on surface from) along L
	 * to the light dist away is blocked, by a guess occ of the surface it meets
	 * the solid's boundary on (NULL: none, the ray is cast).  Light k's
	 * guess is the surface that blocked its last ray. */
	bool (*dark)(void *ctx, int32_t k, int32_t occ, int32_t from,
	             const double p[3], const double L[3], double dist);
	void *dark_ctx;
	int32_t occluder[SHADE_GUESSES];
	uint64_t shadow_rays;
	uint64_t shadow_certified;  /* shadow rays a proof saved (shade_owned's
	                               known) */
	uint64_t shadow_dark;       /* shadow rays the dark proof saved */
	uint64_t shadow_transmissions;
	uint64_t secondary[SEC_KINDS];  /* rays cast, by kind */
} shade_ctx;

void shade_setup(const vc_scene *s, bool shadows, shade_ctx *c);

/* The colour of a hit at p with outward normal n, seen along dir: ambient
 * plus Lambert diffuse from each light, and the material's Blinn-Phong
 * highlight, shadow rays only when shadows are on and the light faces the
 * surface (through transparent solids, attenuated).  Returns the lights
 * that reach the point, light k as bit k mod 32. */
uint32_t shade_hit(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                   const csg_hit *hit, const double p[3], const double n[3],
                   const double dir[3], float rgb[3]);

/* The same when the primitive whose face the hit is on (csg_owner) is
 * known, and the lights a shadow proof showed to reach p (bit k: light k,
 * the first 32; opaque scenes only) cast no shadow ray. */
uint32_t shade_owned(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                     const csg_hit *hit, int32_t owner, uint32_t known,
                     const double p[3], const double n[3],
                     const double dir[3], float rgb[3]);

/* shade_owned's colour with known 0, the same floats, for a hit whose
 * lights no one asks for (secondary rays'): a shadow ray is cast only
 * while the colour with the lights not yet known blocked differs from
 * the colour with them clear (glass, lit by its highlight alone, mostly
 * needs none). */
void shade_unasked(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                   const csg_hit *hit, int32_t owner, const double p[3],
                   const double n[3], const double dir[3], float rgb[3]);

/* Lights a pending hit follows; a hit that more face is settled at once. */
#define SHADE_PENDING_LIGHTS 8

/* A light facing a pending hit: its terms with nothing in the way, and
 * whether its shadow ray was cast (shade.c's states). */
typedef struct shade_facing {
	int32_t k;
	int state;
	double L[3], dist;
	double d[3], h[3];  /* diffuse, highlight */
	float att[3];
} shade_facing;

/* shade_unasked's work on one hit, its shadow rays cast on demand: the
 * hit and the point are the caller's, and must outlive it. */
typedef struct shade_pending {
	const csg_hit *hit;
	const double *p;
	const material *m;
	double amb;
	int nf;              /* lights facing; -1: settled */
	shade_facing f[SHADE_PENDING_LIGHTS];
} shade_pending;

/* shade_unasked's colour as bounds: lo with the lights not yet known
 * blocked, hi with them clear; shade_owned's floats (known 0) lie
 * between, channel by channel, and are both when they are equal.  A hit
 * that saves nothing is settled at once (lo = hi, its rays cast). */
void shade_defer(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                 const csg_hit *hit, int32_t owner, const double p[3],
                 const double n[3], const double dir[3], shade_pending *pd,
                 float lo[3], float hi[3]);

/* Casts a pending hit's next shadow ray, for the light that can change
 * the colour most, and narrows lo and hi; false when every light is
 * known (then lo = hi). */
bool shade_ask(const vc_scene *s, csg_scratch *w, shade_ctx *c,
               shade_pending *pd, float lo[3], float hi[3]);

#endif
