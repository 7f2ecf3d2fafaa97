/* spatial.h - the pairs of touching bounding spheres, by a grid. */
#ifndef VC_SPATIAL_H
#define VC_SPATIAL_H

#include "internal.h"

/* Called with positions i != j in the caller's array; ctx is the caller's. */
typedef void (*spatial_fn)(void *ctx, int32_t i, int32_t j);

/* Calls fn once for every unordered pair of env[0..n) whose spheres come
 * within tol of each other, |c_i - c_j| <= r_i + r_j + tol (and perhaps
 * for pairs farther apart by a relative 1e-9, for the roundings: the
 * caller applies its own test).  With mark non-NULL, only the pairs with at least one marked
 * member are reported.  Every env[i] must be bounded (env_bounded) and
 * tol >= 0.  The work grows with n and the number of pairs reported, in
 * any arrangement.
 * Returns VC_OK, or VC_ERR_NOMEM (kept on s) with only some pairs
 * reported; s is used for its allocator. */
vc_status spatial_pairs(vc_scene *s, const sphere_env *env, int32_t n,
                        const bool *mark, double tol, spatial_fn fn,
                        void *ctx);

#endif
