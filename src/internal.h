/*
 * internal.h - the scene's data layout, shared by the library's modules and
 * hidden from its users.  A compiled scene is a handful of flat arrays that
 * refer to each other by int32_t index (see src/README.md).
 */
#ifndef VC_INTERNAL_H
#define VC_INTERNAL_H

#include <float.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "vecino.h"

/* The library is built with -fvisibility=hidden: only definitions marked
 * VC_API are exported from libvecino.so. */
#define VC_API __attribute__((visibility("default")))

/* How far from the origin a scene's bounded part, and every coordinate or
 * size given to the builder, may reach: the squares of coordinates stay
 * far from overflow, and so does the default camera's distance. */
#define VC_SCENE_EXTENT 1e100

/* ---- what the builder records (before compile) ------------------------- */

enum bkind {
	B_SPHERE, B_CYLINDER, B_CONE, B_BOX, B_HALFSPACE, /* primitives */
	B_CSG, B_XFORM, B_PAINT
};

typedef struct bnode {
	uint8_t kind;
	uint8_t op;          /* vc_op, for B_CSG */
	int32_t a, b;        /* children (B_CSG: both; B_XFORM/B_PAINT: a) */
	int32_t material;    /* B_PAINT */
	int32_t p;           /* primitive parameters, or the B_XFORM matrix:
	                        from scene->bparam[p]; -1 for none (kept
	                        apart: most nodes are CSG nodes, which have
	                        none, and 96 bytes each was most of a large
	                        scene's records) */
	int64_t leaves;      /* primitives once shared solids are expanded,
	                        at most VC_MAX_PRIMITIVES + 1 */
} bnode;

typedef struct bobject {
	int32_t solid, material;
} bobject;

/* ---- what compile produces ---------------------------------------------- */

enum surf_kind { SURF_PLANE, SURF_SPHERE, SURF_CYLINDER, SURF_CONE };

/* One quadric surface.  Its solid side (the half-space) is f <= 0.
 * A plane is kept in world space with a unit normal, f(p) = n.p - d, so f is
 * a signed distance.  The others keep the world->local affine map in which
 * they are canonical: sphere x2+y2+z2-1, cylinder x2+y2-1, cone x2+y2-z2.
 *
 * Those world forms lose digits to cancellation when the scene lies far
 * from the world origin (n.p and d both near 1e8 for a face 1e-4 long), so
 * the surface is also anchored at o, the origin of the frame it was
 * compiled in (near the scene; 0 for a scene near the world origin), and
 * quadric.c evaluates it on p - o, which is exact for points near the
 * scene: f(p) = n.(p - o) - rel[0] for a plane, and the local point is
 * L (p - o) + rel[0..2] for the others (L the linear part of m).  n, d and
 * m stay the same surface in world terms, rounded. */
typedef struct surface {
	uint8_t kind;
	double n[3], d;      /* plane */
	double m[12];        /* world -> local, row-major 3x4 */
	double o[3];         /* the anchor: the compiled frame's origin */
	double rel[3];       /* plane: rel[0] is d about o; others: the local
	                        map's translation about o */
} surface;

/* A primitive's reference to one of its bounding surfaces: the half-space
 * used is f <= 0 when sign > 0 and f >= 0 when sign < 0 (merged coincident
 * surfaces may face the other way). */
typedef struct surfref {
	int32_t surf;
	int32_t sign;
} surfref;

typedef struct prim {
	int32_t first, count;  /* range in scene->refs */
	int32_t material;
	uint8_t kind;          /* enum bkind of the primitive */
	uint8_t positive;      /* covering: the solid lies inside the union of
	                          these (compile.c, mark_covering) */
} prim;

enum node_op { N_LEAF, N_UNION, N_INTERSECTION, N_DIFFERENCE };

/* A bounding sphere; r = INFINITY for an unbounded node, r < 0 when the
 * node is provably empty. */
typedef struct sphere_env {
	double c[3], r;
} sphere_env;

/* CSG node in post-order: children have smaller indices than parents and
 * the root is last.  A leaf's left is its primitive's index. */
typedef struct node {
	uint8_t op;
	int32_t left, right;
	sphere_env env;
} node;

/* The largest colour value stored or shaded; larger ones saturate.  Half
 * the largest float, so that the means interpolation takes of such values
 * stay finite: every pixel a render writes is finite. */
#define VC_COLOR_MAX (FLT_MAX / 2)

/* What a material adds to ambient and diffuse (optics.h); a material
 * with none of these bits shades as the paper's one level does. */
enum { MAT_SPECULAR = 1, MAT_REFLECT = 2, MAT_TRANSMIT = 4 };

typedef struct material {
	float color[3];
	float ambient, diffuse;
	uint8_t optics;       /* MAT_* bits: which of the rest are in use */
	uint8_t fresnel;      /* reflect and transmit weighted by F and 1 - F */
	float specular[3];    /* Blinn-Phong highlight colour */
	float shininess;      /* its exponent */
	float reflect[3];     /* mirror weight */
	float transmit[3];    /* transparency weight */
	float absorb[3];      /* Beer-Lambert coefficients inside, per unit */
	double ior;           /* index of refraction (outside: 1) */
} material;

typedef struct light {
	double pos[3];
	float color[3];
} light;

typedef struct camera {
	double eye[3], target[3], up[3], fov;
	bool set;
} camera;

struct vc_scene {
	vc_alloc_fn alloc;
	void *ud;

	/* the error kept on the handle */
	vc_error err;
	char *err_msg, *err_file;

	/* builder */
	bnode *bn;     int32_t nbn, capbn;
	double *bparam; int32_t nbparam, capbparam;  /* of the nodes */
	bobject *obj;  int32_t nobj, capobj;
	material *mat; int32_t nmat, capmat;
	light *lights; int32_t nlights, caplights;
	camera cam;
	int width, height;
	float background[3];
	float ambient;
	bool shadows;
	bool transparent;     /* background none */
	int max_depth;        /* of secondary rays (reflection, refraction) */
	float cutoff;         /* the weight below which they are not cast */

	/* compiled */
	bool compiled;
	surface *surf;  int32_t nsurf;
	surfref *refs;  int32_t nrefs;
	prim *prims;    int32_t nprims;
	node *nodes;    int32_t nnodes;   /* root is nodes[nnodes - 1] */
	int32_t *owners;                  /* primitives bounded by each surface: */
	int32_t *owner_first;             /* owners[owner_first[i] .. [i + 1]) */
	int32_t depth;                    /* of the node tree, root = 1 */
	int64_t declared[4];              /* surfaces by enum surf_kind */
	int64_t csg_nodes;
	sphere_env bounds;                /* envelope of the bounded part */
	double tol;                       /* the coincidence tolerance */
	bool merge_exhaustive;            /* tests: merge.c compares every pair
	                                     the rule names, no keys, no copies */
	double origin[3];                 /* of the frame compiled in (world) */
};

/* Allocation through the scene's hook (alloc.c). */
void *vc__alloc(const vc_scene *s, size_t n);
void *vc__realloc(const vc_scene *s, void *p, size_t old, size_t n);
void vc__free(const vc_scene *s, void *p, size_t n);

/* Grows *arr (of *cap elements of size elem) to hold at least need;
 * false when memory is short. */
bool vc__grow(const vc_scene *s, void **arr, int32_t *cap, int32_t need,
              size_t elem);

/* Frees the error text kept on the handle (status.c). */
void vc__error_free(vc_scene *s);

/* Inlining where it decides the speed of a hot loop. */
#if defined(__GNUC__)
#define NOINLINE __attribute__((noinline))
#define ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define NOINLINE
#define ALWAYS_INLINE inline
#endif

#endif
