/* prune.h - per-region CSG pruning by conservative screen footprints, and
 * the certificate that lets the exact doubling take a pixel's surface from
 * its neighbours without a full trace. */
#ifndef VC_PRUNE_H
#define VC_PRUNE_H

#include "camera.h"
#include "csg.h"

/* A closed rectangle in pixel-index coordinates: pixel (x, y) is the ray
 * through image point (x + 0.5, y + 0.5).  x0 > x1 is empty. */
typedef struct prune_rect {
	double x0, y0, x1, y1;
} prune_rect;

/* What one render knows about every node: the pixels whose rays may meet
 * it, and per surface the gain of its world -> local map (for margins of
 * quadric half-spaces). */
enum { CARVER_MAY = 1, CARVER_EYE = 2, CARVER_OUT = 4 };

typedef struct prune_ctx {
	prune_rect *fp;      /* per node of the scene's tree */
	double *gain;        /* per surface: Frobenius norm of the local map */
	double *feye;        /* per surface: its f at the eye */
	uint8_t *carver;     /* per primitive: CARVER_MAY when it may carve
	                        (outside the covering ones, its half-spaces
	                        convex, under a node that may carve), and
	                        CARVER_EYE when it also holds the eye inside
	                        each by a margin; CARVER_OUT when it is one
	                        plane the eye is outside of, outside of which
	                        the tree may be out */
	uint8_t carvers;     /* the bits of any */
	double *lip;         /* per surface: a bound on its local map's norm
	                        (the rows f reads; 1 for a plane) */
	double (*box)[8][3]; /* per primitive: its box (prim_box), when
	                        has_box; NULL in large scenes */
	uint8_t *has_box;
	int32_t nprims;
	int32_t nnodes, nsurf;
} prune_ctx;

vc_status prune_setup(const vc_scene *s, const cam_basis *cam, prune_ctx *pc);
void prune_free(const vc_scene *s, prune_ctx *pc);

/* A pruned tree: n nodes in post-order (root last; n = 0: empty), with
 * each node's index in the scene's tree. */
typedef struct ptree {
	node *nodes;
	int32_t *orig;
	int32_t n, cap;
} ptree;

/* A tree of room for cap nodes (false: out of memory; ptree_free frees
 * what was got), and its release. */
bool ptree_alloc(const vc_scene *s, ptree *t, int32_t cap);
void ptree_free(const vc_scene *s, ptree *t);

/* Simplifies in (the scene's tree when in_orig is NULL) for the rays of
 * region r: a node none of r's rays can meet becomes empty, and
 * A u 0 = A, A n 0 = 0, A - 0 = A, 0 - B = 0.  For those rays every query
 * gives the same answer on out as on in.  out->cap must be at least n;
 * scratch holds 3 n. */
void prune_tree(const prune_ctx *pc, const node *in, const int32_t *in_orig,
                int32_t n, const prune_rect *r, int32_t *scratch, ptree *out);

#define PRUNE_EMPTY (-1)

/* The certificate of the exact doubling.  For a primary ray from o along
 * d (from outside every positive primitive) whose region's pruned tree is
 * in[0..n), and a guess surf of the surface it hits (its neighbours'),
 * whether the exact trace's first hit is surf's entering root q: surf met
 * at a clear angle, every other half-space of the tree deciding q by a
 * margin far beyond rounding, q on the solid's boundary, and no solid
 * before q (those primitives bounded by surf on the solid's side are
 * entered at q; each other positive one is kept off the segment by one
 * of its half-spaces or its envelope; or else the segment lies in a
 * carving part: a convex part outside the covering primitives whose
 * inside the tree leaves out, which q leaves through surf).  On true
 * *hit is that hit, bit for bit what the exact trace returns.  mask holds
 * n. */
bool prune_certify(const vc_scene *s, const prune_ctx *pc, csg_scratch *w,
                   const node *in, int32_t n, int32_t *mask, int32_t surf,
                   const double o[3], const double d[3], csg_hit *hit);

/* The same certificate proved at once for every pixel ray of rectangle r
 * (the pixels' own rays, through their centres), on r's pruned tree
 * in[0..n): then each of those rays' first hit is surf's root number root
 * (0 or 1: the far wall of a sphere or cylinder, as a hole's is seen
 * through its opening), on the side *side, and on a face of primitive
 * *owner (csg_owner's answer for each of those hits; -1 where surf is a
 * face of several materials, which each pixel asks csg_owner for).  As
 * cheap as a few pixel certificates.  mask holds n. */
typedef struct prune_hits {
	double v[8][3];  /* vertices of a convex set around the hits */
	int nv;          /* 0: none kept (a second root) */
	int sign;        /* the solid's side of surf: +1 f <= 0, -1 f >= 0 */
} prune_hits;

bool prune_certify_block(const vc_scene *s, const prune_ctx *pc,
                         const cam_basis *cam, const node *in, int32_t n,
                         int32_t *mask, int32_t surf, int root,
                         const prune_rect *r, uint8_t *side, int32_t *owner);

/* The same, keeping the hull of the hits in *hits for the shadow
 * certificate. */
bool prune_certify_block_hits(const vc_scene *s, const prune_ctx *pc,
                              const cam_basis *cam, const node *in, int32_t n,
                              int32_t *mask, int32_t surf, int root,
                              const prune_rect *r, uint8_t *side,
                              int32_t *owner, prune_hits *hits);

/* Trees larger than this are not tried by prune_certify_lit. */
#define PRUNE_LIT_MAX_NODES 256

/* Whether every shadow ray towards the point light lp from a hit on surf
 * in the hull *hits (a block's, from prune_certify_block_hits, or one
 * pixel's hit alone) reaches it, i.e. csg_blocked from each of them
 * (starting surface surf) is false, proved on the scene's whole tree at
 * once. */
bool prune_certify_lit(const vc_scene *s, const prune_ctx *pc, int32_t surf,
                       const prune_hits *hits, const double lp[3]);

/* A ball around points of surface surf over which the tree is decided
 * as at its centre: the solid on one side of surf only (surf -1: none). */
typedef struct prune_ball {
	int32_t surf;
	double c[3], r;
} prune_ball;
/* Whether the shadow ray from p, a point on surface from, along L (unit)
 * to a light dist away meets the solid's boundary on surface occ, proved
 * by one root and the tree's half-spaces at it, or by that root in *ball,
 * which a proof at a new point replaces: then csg_blocked from p is
 * true. */
bool prune_certify_dark(const vc_scene *s, const prune_ctx *pc, int32_t occ,
                        int32_t from, const double p[3], const double L[3],
                        double dist, prune_ball *ball);
/* Whether every pixel ray of rectangle r misses the solid, whose pruned
 * tree for r is in[0..n): the tree is missed by the cone of those rays
 * (tree_missed), leaf by leaf by a half-space, the envelope or the box.
 * mask holds n. */
bool prune_certify_block_miss(const vc_scene *s, const prune_ctx *pc,
                              const cam_basis *cam, const node *in, int32_t n,
                              int32_t *mask, const prune_rect *r);

#endif
