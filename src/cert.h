/* cert.h - what the pruning and the certificates share: margins, the
 * three-valued tree, the pyramid of a rectangle's rays, and the tests
 * each proof borrows from another.  Internal to prune.c and cert_*.c;
 * the rest of the renderer sees prune.h. */
#ifndef VC_CERT_H
#define VC_CERT_H

#include <math.h>

#include "prune.h"

/* Margins that keep a certified hit far from the rounding of every test
 * the exact trace makes near it: distances of 64 tolerances, faces met at
 * more than 0.6 degrees, quadric chords of more than 1% of their radius. */
#define CERT_TOL 64.0
#define CERT_COS 1e-2
#define CERT_CHORD 1e-2

static const prune_rect whole = { -INFINITY, -INFINITY, INFINITY, INFINITY };
static const prune_rect nothing = { INFINITY, INFINITY, -INFINITY, -INFINITY };

/* Three-valued membership: out, in, or too close to call. */
enum { TRI_OUT, TRI_IN, TRI_UNKNOWN };

static inline int tri_op(int op, int a, int b)
{
	if (op == N_DIFFERENCE)
		b = b == TRI_IN ? TRI_OUT : b == TRI_OUT ? TRI_IN : TRI_UNKNOWN;
	if (op == N_UNION) {
		if (a == TRI_IN || b == TRI_IN)
			return TRI_IN;
		return a == TRI_OUT && b == TRI_OUT ? TRI_OUT : TRI_UNKNOWN;
	}
	if (a == TRI_OUT || b == TRI_OUT)
		return TRI_OUT;
	return a == TRI_IN && b == TRI_IN ? TRI_IN : TRI_UNKNOWN;
}

static inline double dmin(double a, double b)
{
	return b < a ? b : a;
}

static inline double dmax(double a, double b)
{
	return b > a ? b : a;
}

/* Trees up to this size are tried for carvers. */
#define CARVE_MAX 64

/* The most vertices a hull of hits keeps. */
#define HULL_MAX 8

/* A plane beyond which a pyramid from the eye has no point: n faces the
 * eye, and every point x of the pyramid has n . (x - p) >= -slack. */
typedef struct far_plane {
	double n[3], p[3], slack;
} far_plane;

/* The pyramid from the eye o to the hull of v[0..nv), all within the cone
 * of the corner rays d[0..4): its side planes through o (unit outward
 * normals; a side whose two rays coincide is left out) and the plane
 * across the cone's mean direction beyond every vertex. */
typedef struct pyramid {
	double side[4][3];
	int nside;
	double axis[3], near, reach;  /* its points' (x - o) . axis range */
	far_plane far;
	const double *apex;           /* o, or NULL: o is the eye */
} pyramid;

/* The most points clipped_part takes, and the most it gives. */
#define CLIP_IN (2 * HULL_MAX + 1)
#define CLIP_OUT (CLIP_IN + CLIP_IN * (CLIP_IN - 1) / 2)

/* prune_carving's flags (prune.c). */
enum { CARVE_IN_OUT = 1, CARVE_OUT_OUT = 2, CARVE_HOLDS = 4 };
/* Whether an inner node is missed, from its children's answers in miss:
 * a union missed by both sides, an intersection by one, a difference by
 * its left (the solid lies in the positive primitives). */
static inline int32_t tree_missed(const node *nd, const int32_t *miss)
{
	if (nd->op == N_UNION)
		return miss[nd->left] && miss[nd->right];
	if (nd->op == N_INTERSECTION)
		return miss[nd->left] || miss[nd->right];
	return miss[nd->left];
}

/* A primitive's box: its 8 corners. */
typedef const double (*prim_corners)[3];

/* ---- prune.c */

/* Corners of a convex box around primitive pr; 0 when it has none. */
int prune_prim_box(const vc_scene *s, const prim *pr, const sphere_env *e,
                   double out[8][3]);

void prune_carving(const node *in, int32_t n, bool loose, const int8_t *val,
                   int32_t *flag);

/* val for prune_carving, from each leaf's known membership (leaf_out[i] set:
 * out; else unknown). */
void prune_known_values(const node *in, int32_t n, const int32_t *leaf_out,
                        int8_t *val);

/* Whether half-space r is convex: a plane, or the inside of a sphere or
 * cylinder (whose vertices then decide a hull). */
bool prune_convex_ref(const vc_scene *s, const surfref *r);

/* ---- cert_point.c */

/* The entering root of guess surf: q and its t, when the ray meets surf
 * at a clear angle (a plane) or well inside its silhouette (a sphere or
 * cylinder: its first root, or with root 1 its second, the far wall of a
 * hole).  *sign is the side of surf the solid
 * must be on for the ray to enter it there: +1 f <= 0, -1 f >= 0. */
bool cert_entering_root(const vc_scene *s, csg_scratch *w, int32_t surf,
                        int root, const double o[3], const double d[3],
                        double q[3], double *t, int *sign);

bool cert_bounds_surface(const vc_scene *s, const prim *pr, int32_t surf);

/* The tree's mask (mask holds n) at every point of that hull, on surf:
 * the side of the solid, 1 or 2, when the points are on its boundary
 * there, else 0.  Far outside its envelope, a primitive is out whatever
 * its half-spaces say. */
int cert_tree_side(const vc_scene *s, const prune_ctx *pc, const node *in,
                   int32_t n, int32_t *mask, int32_t surf,
                   const double (*v)[3], int nv, const double q[3],
                   double rho, double need);

/* Whether the segment from o (the eye when at_eye) to o + t d (t =
 * INFINITY: the whole ray) stays, by a margin, outside primitive pr:
 * outside its envelope, or at every point outside one of its half-spaces
 * by more than need (its near span misses the segment). */
bool cert_segment_misses(const vc_scene *s, const prune_ctx *pc,
                         const prim *pr, const sphere_env *env,
                         const double o[3], bool at_eye, const double d[3],
                         double t, double need);

/* Whether primitive pr holds v[0..nv) inside each of its half-spaces by
 * need, but surf's, on which the v lie (a hit leaving pr there). */
bool cert_holds_hull(const vc_scene *s, const prune_ctx *pc, const prim *pr,
                     int32_t surf, const double (*v)[3], int nv);

/* Whether the hull of the eye o and v[0..nv) (the rays' points before
 * their hits on surf) lies, but for the v on surf, inside a carving part
 * of the tree by need: a primitive of planes and quadrics' insides outside
 * the covering ones, or an intersection of such, whose inside the tree
 * leaves out (prune_carving, the leaves as val says).  Convex: its vertices
 * decide it.  CARVED_NONE when no such part holds the hull, CARVED_NOT
 * when one does but does not carve.  flag is prune_carving()'s; n at most
 * CARVE_MAX. */
enum { CARVED_NONE, CARVED, CARVED_NOT };

int cert_carved_hull(const vc_scene *s, const prune_ctx *pc,
                     const node *in, int32_t n, const int32_t *flag,
                     int32_t surf, const double (*v)[3], int nv, uint8_t bits);

/* Whether the hull of the eye o and v[0..nv) lies outside sphere or
 * cylinder surf by need: mapped to the unit sphere (disc), the hull is
 * beyond the tangent plane (line) across one of a few directions, those
 * of its points and of their mean, at which f >= need * gain. */
bool cert_hull_outside(const vc_scene *s, const prune_ctx *pc, int32_t surf,
                       const double o[3], const double (*v)[3], int nv,
                       double need);

/* ---- cert_pyramid.c */

void cert_pyramid_extent(const double o[3], const double (*v)[3], int nv,
                         pyramid *py);

/* The side planes through the apex of the pyramid whose edges from it run
 * along e[0..4) (corners in image order), with unit outward normals; a
 * side whose two edges coincide is left out.  mean points inside. */
void cert_pyramid_sides(const double (*e)[3], const double mean[3],
                        pyramid *py);

void cert_pyramid_of(const double o[3], const double (*d)[3],
                     const double (*v)[3], int nv, pyramid *py);

/* Primitive pr's box (prune_prim_box), from the cache when the scene is small
 * enough to keep one; NULL when it has none. */
prim_corners cert_box(const vc_scene *s, const prune_ctx *pc, const prim *pr,
                     const sphere_env *env, double (*scratch)[3]);

/* Whether one of pr's plane half-spaces holds off, by need, the apex (NULL:
 * the eye), the points v[0..nv) and the rays from the apex along d[0..nd)
 * (none goes towards it), and so everything convex they span. */
bool cert_plane_keeps_off(const vc_scene *s, const prune_ctx *pc,
                          const prim *pr, const double *apex,
                          const double (*v)[3], int nv,
                          const double (*d)[3], int nd, double need);

/* Whether the convex hull of p[0..np), whose edges run along
 * e[0..ne), and a primitive's box are apart by need: by the separating
 * axis test over the box's face normals and the cross products of its
 * edges with those (a subset of the polytope's edges only weakens it). */
bool cert_box_apart(const double (*p)[3], int np, const double (*e)[3],
                    int ne, const double (*box)[3], double need);

/* Whether the pyramid stays outside primitive pr by need: by a plane
 * half-space that holds at the eye and at the hull's vertices, by a
 * sphere or cylinder it bounds on its inside, or by its envelope lying
 * beyond one of the pyramid's planes. */
bool cert_pyramid_misses(const vc_scene *s, const prune_ctx *pc,
                         const prim *pr, const sphere_env *env,
                         const double o[3], const double (*v)[3], int nv,
                         const pyramid *py, double need);

/* Whether the tree, with leaf in and the others as val says (NULL:
 * unknown), is out. */
bool cert_out_with(const node *in, int32_t n, int32_t leaf, int32_t *tri,
                   const int8_t *val);

/* ---- cert_block.c */

/* Points whose hull is the part of the hull of p[0..np) where plane sf's
 * half-space sign is not held by need (its outside, grown inward by
 * need): the points there, and where each pair of them crosses that
 * depth; their count, into q. */
int cert_clipped_part(const surface *sf, int sign, double need,
                      const double (*p)[3], int np, double (*q)[3]);

#endif
