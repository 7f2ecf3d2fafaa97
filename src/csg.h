/* csg.h - inclusion, the exact first hit, and shadow any-hit queries. */
#ifndef VC_CSG_H
#define VC_CSG_H

#include "internal.h"
#include "span.h"

/* A ray-surface intersection waiting for the inclusion test. */
typedef struct cand {
	double t;
	int32_t surf;
} cand;

/* Work counted by one thread. */
typedef struct csg_count {
	uint64_t envelope_tests, surface_tests, inclusion_tests;
	uint64_t shadow_surface_tests;  /* of shadow rays, apart */
	uint64_t secondary_surface_tests; /* of reflected and refracted
	                                     rays, apart */
} csg_count;

/* Per-thread scratch, sized for one scene, allocated once per render. */
typedef struct csg_scratch {
	cand *cand;          /* room for every root of every surface */
	int32_t *stack;      /* ray traversal, depth + 2, then a list of up
	                        to nprims leaves */
	struct csg_frame *frames;  /* inclusion traversal, depth + 1 */
	uint32_t *stamp;     /* per surface: the last ray that intersected it */
	int32_t *cand_at;    /* per surface: where its roots for that ray are */
	uint32_t ray;
	csg_count count;
	span_scratch span;   /* first hits by intervals, when the scene fits */
	/* The tree primary queries (csg_classify, the first-hit searches)
	 * walk: the scene's, or a region's pruned copy (prune.h), which gives
	 * the same answers for the region's rays.  Shadow rays always walk the
	 * scene's. */
	const node *nodes;
	int32_t root;
	int32_t blocker;     /* the surface of the boundary point by which
	                        csg_blocked last answered true */
} csg_scratch;

typedef struct csg_hit {
	double t;
	int32_t surf;
	uint8_t side;        /* 1: the solid is on f <= 0; 2: on f >= 0 */
} csg_hit;

/* The solid's intervals along a segment from p on surface from, for its
 * boundary points (csg_first_hit_from's rule): those that count lie
 * strictly between tmin and tmax and are not p's own root (skip_t of
 * skip_surf). */
typedef struct csg_bounds {
	const span *iv;
	long n;
	double tmin, tmax, skip_t;
	int32_t skip_surf;
} csg_bounds;

/* The intervals of the segment from p along d to tmax on tree
 * nodes[..root], in *b (w's scratch, good until its next ray); false when
 * the spans cannot tell (the scene too large, or a root not a number).
 * Its surface tests go to *tests. */
bool csg_segment_bounds_in(const vc_scene *s, csg_scratch *w,
                           const node *nodes, int32_t root, const double p[3],
                           const double d[3], double tmax, int32_t from,
                           uint64_t *tests, csg_bounds *b);

vc_status csg_scratch_init(const vc_scene *s, csg_scratch *w);
/* Makes primary queries walk nodes[0..root] (post-order, root last);
 * NULL: the scene's own tree. */
void csg_use_tree(const vc_scene *s, csg_scratch *w, const node *nodes,
                  int32_t root);
void csg_scratch_free(const vc_scene *s, csg_scratch *w);

/* Point membership of p against the whole tree, pruned by envelopes.  on
 * is the surface p is known to lie on (-1: none), whose half-space is
 * taken both ways: bit 0 of the result is "inside" with p counted in that
 * half-space, bit 1 with p counted out.  So 3 = in, 0 = out, 1 or 2 = on
 * the boundary. */
unsigned csg_classify(const vc_scene *s, csg_scratch *w, const double p[3],
                      int32_t on);

/* The paper's heavy algorithm: every surface whose envelopes the ray
 * crosses, roots in (tmin, tmax), sorted, the first on the boundary. */
bool csg_first_hit(const vc_scene *s, csg_scratch *w, const double o[3],
                   const double d[3], double tmin, double tmax, csg_hit *hit);

/* The same for a ray that may start outside every positive primitive
 * (origin_in_positive false), as primary rays do when the eye is outside
 * them: then a ray that meets no positive primitive is known to miss
 * without trying the primitives under differences. */
bool csg_first_hit_primary(const vc_scene *s, csg_scratch *w, const double o[3],
                           const double d[3], double tmin, double tmax,
                           bool origin_in_positive, csg_hit *hit);

/* Sorts cands[0..n) by distance and takes the first point the inclusion
 * test puts on the boundary. */
bool csg_resolve(const vc_scene *s, csg_scratch *w, const double o[3],
                 const double d[3], cand *cands, int32_t n, csg_hit *hit);

/* Sorts candidates by distance, then surface ID (a total order, so the
 * result does not depend on the order they were found in). */
void csg_sort_cands(cand *c, int32_t n);

/* Appends to cands the roots of surface surf in (tmin, tmax); returns the
 * new count. */
int32_t csg_surface_cands(const vc_scene *s, csg_scratch *w, int32_t surf,
                          const double o[3], const double d[3],
                          double tmin, double tmax, cand *cands, int32_t n);

/* The guard of vecindad-inclusion against a solid in front of the
 * surface its neighbours saw (the paper's pathological case): the first
 * boundary point before front->t on the surfaces not in known[0..nknown),
 * found through the envelopes.  Two facts keep it cheap:
 *  - a primitive that bounds front's surface on the solid's side is
 *    entered at front (primitives are convex): the ray is outside it
 *    before, so it is skipped;
 *  - the solid lies inside the union of its positive primitives (those
 *    not under the right side of a difference), so unless the eye is in
 *    one (eye_in_positive) or the ray meets one before front (a root on
 *    its closure), nothing is in front and the others are not tried. */
bool csg_first_hit_unknown(const vc_scene *s, csg_scratch *w, const double o[3],
                           const double d[3], double tmin, const csg_hit *front,
                           const int32_t *known, int nknown,
                           bool eye_in_positive, csg_hit *hit);

/* Whether some leaf envelope meets the cone of rays from apex around the
 * unit axis with half-angle acos(cos_half): false means every ray in the
 * cone misses the solid (a whole tile of background, without a ray). */
bool csg_cone_meets(const vc_scene *s, csg_scratch *w, const double apex[3],
                    const double axis[3], double cos_half);

/* Whether p is inside one of the positive primitives. */
bool csg_in_positive(const vc_scene *s, const double p[3]);

/* The tolerance of a segment from p to distance tmax: a root of its
 * within this of either end is that end's own (csg_blocked's window). */
double csg_segment_tend(const vc_scene *s, const double p[3], double tmax);

/* Whether the segment from a point on surface from (p, towards d of unit
 * length) to distance tmax crosses the solid's boundary: the shadow test.
 * The root of from that is p itself is left out instead of offsetting p. */
bool csg_blocked(const vc_scene *s, csg_scratch *w, const double p[3],
                 const double d[3], double tmax, int32_t from);

/* The first boundary point of the ray from p, a point on surface from,
 * along d (unit length) before tmax, on the scene's whole tree whatever
 * the primary queries walk, from anywhere (inside a solid too): a
 * secondary ray's hit.  As in csg_blocked, the root of from that is p
 * itself is left out, and so is any root within the segment's tolerance
 * of either end, instead of offsetting p.  Its surface tests are added
 * to *tests_into (a counter of w->count), not to surface_tests. */
bool csg_first_hit_from(const vc_scene *s, csg_scratch *w, const double p[3],
                        const double d[3], double tmax, int32_t from,
                        uint64_t *tests_into, csg_hit *hit);

/* csg_blocked and csg_first_hit_from by spans on the tree nodes[0..root]
 * (post-order) instead of the scene's: a tree that gives the segment the
 * same answers (cull.h's, pruned to what it can meet).  Where spans cannot
 * tell, they fall back on the scene's tree as those do. */
bool csg_blocked_in(const vc_scene *s, csg_scratch *w, const node *nodes,
                    int32_t root, const double p[3], const double d[3],
                    double tmax, int32_t from);
bool csg_first_hit_from_in(const vc_scene *s, csg_scratch *w,
                           const node *nodes, int32_t root, const double p[3],
                           const double d[3], double tmax, int32_t from,
                           uint64_t *tests_into, csg_hit *hit);

/* The primitive whose face the hit at p is on: the first of the surface's
 * primitives whose other half-spaces hold p (merged surfaces are shared);
 * where they are of several materials, the first whose material's solids
 * alone have p on their boundary. */
int32_t csg_owner(const vc_scene *s, csg_scratch *w, const csg_hit *hit,
                  const double p[3]);
/* Whether surface surf's primitives are of more than one material. */
bool csg_owners_mixed(const vc_scene *s, int32_t surf);

/* The outward unit normal at a hit point; within the tolerance of a
 * cone's apex, the cone's axis pointing out of the apex. */
void csg_normal(const vc_scene *s, const csg_hit *hit, const double p[3],
                double n[3]);

#endif
