/* envelope.h - bounding spheres of primitives and of CSG operations. */
#ifndef VC_ENVELOPE_H
#define VC_ENVELOPE_H

#include <math.h>

#include "internal.h"

/* The minimal sphere enclosing both. */
sphere_env env_union(sphere_env a, sphere_env b);
/* A sphere no larger than the smaller operand: the sphere around the lens
 * when the two overlap; empty (r < 0) when they are disjoint. */
sphere_env env_intersection(sphere_env a, sphere_env b);
/* A sphere around the points { e + a cos th + b sin th } of two ellipses
 * (the end discs of a cylinder or cone, whose convex hull is the solid). */
sphere_env env_two_ellipses(const double e0[3], const double a0[3],
                            const double b0[3], const double e1[3],
                            const double a1[3], const double b1[3]);

static inline int env_bounded(const sphere_env *e)
{
	return e->r >= 0 && e->r < INFINITY;
}

#endif
