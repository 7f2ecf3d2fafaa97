/* aa_miss.h - the proof that every ray through a small image rectangle
 * misses the solid, by branch and bound over pieces of the rays' pyramid
 * (for the samples of anti-aliasing, aa.c). */
#ifndef VC_AA_MISS_H
#define VC_AA_MISS_H

#include <stdbool.h>

#include "prune.h"

/* A thread's scratch for the proof: aa_miss_new() allocates it (NULL
 * when memory is short), aa_miss_free() frees it (NULL: a no-op). */
struct aa_miss;
struct aa_miss *aa_miss_new(const vc_scene *s);
void aa_miss_free(const vc_scene *s, struct aa_miss *m);

/* Whether every ray of the pinhole pyramid through rectangle r (corners
 * included) misses the solid whose tree for r's rays is in[0..n): the
 * exact trace of each of them on that tree finds no hit.  Each piece of
 * the pyramid, between two distances along its axis and over part of r,
 * is evaluated three-valued on the tree (every half-space of a leaf
 * holding or failing on the whole piece by the certificates' margin, or
 * undecided), and pieces the tree is not surely out of are split, up to
 * a budget: false means not proved, never that a ray hits. */
bool aa_miss_proved(struct aa_miss *m, const vc_scene *s,
                    const prune_ctx *pc, const cam_basis *cam,
                    const node *in, int32_t n, const prune_rect *r);

#endif
