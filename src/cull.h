/* cull.h - the scene's tree pruned for one shadow, reflected or refracted
 * ray, which no region's pruned tree serves: the few leaves whose boxes
 * are much tighter than their bounding spheres (in a scene with
 * reflection or transmission, every bounded leaf, as many as CULL_MAX)
 * are tested against the segment, with the leaf it leaves for good at
 * its start, and the tree without those it misses is one of 2^n made
 * once per render. */
#ifndef VC_CULL_H
#define VC_CULL_H

#include "csg.h"
#include "prune.h"

/* Leaves tested per segment, at most: 2^CULL_MAX trees (fewer where
 * cull.c's CULL_NODES would be passed). */
#define CULL_MAX 12

/* Made once per render, read by every thread. */
typedef struct cull {
	int32_t n;                    /* leaves tested */
	double box[CULL_MAX][2][3];   /* their boxes' lower, upper corners */
	double lo[3][CULL_MAX], hi[3][CULL_MAX];  /* the same by axis, so
	                                 that one loop tests every box */
	int8_t *bit;                  /* per primitive: its leaf's number
	                                 among those, -1: not tested */
	node *nodes;                  /* the 2^n trees, one after another */
	int32_t *first, *root;        /* per set of leaves missed (bit k:
	                                 leaf k): where its tree starts in
	                                 nodes, its root there (-1: empty) */
	/* per surface, the tested leaves it bounds and on which side, for
	 * the segments that leave from it: (leave_bit, leave_sign)
	 * [leave_first[i] .. leave_first[i + 1]) for surface i */
	int32_t *leave_first;
	int8_t *leave_bit, *leave_sign;
	int32_t cap, nprims, nsurf, nleave;
} cull;

/* Chooses the leaves and makes the trees, from the boxes of pc (NULL:
 * none is tested); c->n = 0 when none is worth a test (and in scenes so
 * large that the trees would not fit), and then nothing is allocated but
 * the per-primitive bits.  On VC_OK, free with cull_free. */
vc_status cull_build(const vc_scene *s, const prune_ctx *pc, cull *c);
void cull_free(const vc_scene *s, cull *c);

/* The scene's tree pruned for the segment from p, a point on surface
 * from (-1: none), along unit d to tmax (INFINITY: a ray): a tested leaf
 * is empty when the segment misses its box, or when the ray leaves its
 * half-space of from at p for good (by the roots span.c takes, before
 * the segment's start).  A missed leaf is empty on the segment and the
 * set operations act point by point, so every span query on the segment
 * (csg_blocked_in, csg_first_hit_from_in) gives the same answer on that
 * tree as on the scene's.  Returns the tree, and its root in *root (-1:
 * empty, the segment meets nothing). */
const node *cull_tree(const vc_scene *s, const cull *c, const double p[3],
                      const double d[3], double tmax, int32_t from,
                      int32_t *root);

/* The tested leaves (bit k: the k-th) whose boxes the segment from p
 * along unit d to tmax misses. */
unsigned cull_boxes_missed(const cull *c, const double p[3], const double d[3],
                           double tmax);

/* csg_first_hit_from and csg_blocked on the segment's pruned tree; c
 * NULL: on the scene's. */
bool cull_first_hit_from(const vc_scene *s, const cull *c, csg_scratch *w,
                         const double p[3], const double d[3], double tmax,
                         int32_t from, uint64_t *tests_into, csg_hit *hit);
bool cull_blocked(const vc_scene *s, const cull *c, csg_scratch *w,
                  const double p[3], const double d[3], double tmax,
                  int32_t from);

/* csg_segment_bounds_in on the segment's pruned tree (c NULL: the
 * scene's). */
bool cull_segment_bounds(const vc_scene *s, const cull *c, csg_scratch *w,
                         const double p[3], const double d[3], double tmax,
                         int32_t from, uint64_t *tests, csg_bounds *b);

#endif
