/* secondary.h - the reflected and refracted rays of a hit (the paper's
 * Fig. 1-2), traced exactly on the scene's whole tree. */
#ifndef VC_SECONDARY_H
#define VC_SECONDARY_H

#include "shade.h"

/* Adds to rgb (the hit's own shading, shade_owned's) what the reflected
 * and refracted rays of a primary hit at p bring (outward normal n, seen
 * along d, on a face of primitive owner), recursively to the scene's
 * max_depth and down to its cut-off weight, counting them by kind in c.
 * Returns what the first secondary rays saw, for the doubling's
 * neighbourhood test: the surface ID + 2 of the reflected ray's first
 * hit in the high 32 bits and of the refracted ray's in the low ones
 * (1: it missed, 0: none was cast); 0 when the material casts none. */
uint64_t sec_add(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                 const csg_hit *hit, int32_t owner, const double p[3],
                 const double n[3], const double d[3], float rgb[3]);

/* The colour a secondary ray from p (a point on surface from) along unit
 * d brings, at depth rays from the primary hit, with weight wt (of its
 * path), through a medium absorbing sigma per unit (NULL: none); *first
 * is the surface it hit, -1 for none. */
void sec_radiance(const vc_scene *s, csg_scratch *w, shade_ctx *c,
                  const double p[3], const double d[3], int32_t from,
                  int depth, const float wt[3], const float *sigma,
                  float out[3], int32_t *first);

#endif
