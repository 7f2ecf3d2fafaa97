/*
 * vecino.h - the public C API of vecino, an exact ray tracer for CSG solids
 * bounded by quadric surfaces.
 *
 * Life of a scene:
 *   vc_scene_new()                      caller frees with vc_scene_destroy()
 *   vc_scene_parse() or the builder     (vc_sphere(), vc_csg(), vc_object()...)
 *   vc_scene_compile()                  freezes it; parse() compiles by itself
 *   vc_render() into a vc_framebuffer   the caller owns every pixel buffer
 *   vc_write_png() / vc_write_exr()
 *
 * Every fallible call returns a vc_status; VC_OK is 0.  The library prints
 * nothing, never exits, and keeps no global state: a compiled scene is
 * read-only and may be rendered from several threads at once.  The last
 * error of a scene (message, file, line, column) stays on its handle.
 */
#ifndef VECINO_H
#define VECINO_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define VC_VERSION "0.1.0"

typedef enum vc_status {
	VC_OK = 0,
	VC_ERR_SYNTAX,  /* the scene text is malformed */
	VC_ERR_NOMEM,   /* an allocation failed */
	VC_ERR_IO,      /* reading or writing a file failed */
	VC_ERR_RANGE,   /* a value is out of its domain (radius <= 0, NaN...) */
	VC_ERR_MISUSE,  /* the call does not fit the handle's state */
	VC_ERR_LIMIT,   /* a size or depth limit of vecino was exceeded */
	VC_ERR_CANCELLED /* stopped by the progress callback or the stop flag */
} vc_status;

/* A static English phrase for a status; never NULL. */
const char *vc_status_str(vc_status status);

/* ---- scenes ------------------------------------------------------------ */

typedef struct vc_scene vc_scene;

/* Allocator hook in the style of Lua's lua_Alloc: nsize == 0 frees ptr and
 * returns NULL; otherwise behaves as realloc(ptr, nsize).  osize is the old
 * size (0 for a new block). */
typedef void *(*vc_alloc_fn)(void *ud, void *ptr, size_t osize, size_t nsize);

/* A new empty scene, or NULL when memory is short.  Caller frees it with
 * vc_scene_destroy().  The _with_allocator form routes every allocation the
 * scene and its renders make through alloc. */
vc_scene *vc_scene_new(void);
vc_scene *vc_scene_new_with_allocator(vc_alloc_fn alloc, void *ud);

/* Frees the scene and everything it owns; NULL is a harmless no-op. */
void vc_scene_destroy(vc_scene *scene);

/* The last error recorded on the scene.  Strings are valid until the next
 * call on the scene or its destruction.  line and col are 1-based, 0 when
 * the error has no place in a text. */
typedef struct vc_error {
	vc_status status;
	const char *message;  /* without the place; "" after success */
	const char *file;     /* the name given to the parser, or "" */
	int line, col;
} vc_error;
const vc_error *vc_scene_error(const vc_scene *scene);

/* Record an error on the scene (used by front ends such as the parser);
 * returns status.  message is copied.  VC_OK clears the record, as for a
 * new scene (a front end that turned a builder's refusal into a
 * warning). */
vc_status vc_scene_fail(vc_scene *scene, vc_status status, const char *file,
                        int line, int col, const char *message);

/* Parse scene text (the language of lang/GRAMMAR.md) into an empty scene
 * and compile it.  name is used in error places ("<stdin>" by convention).
 * On failure the scene keeps the error and must only be destroyed. */
vc_status vc_scene_parse(vc_scene *scene, const char *text, size_t len,
                         const char *name);
vc_status vc_scene_parse_file(vc_scene *scene, FILE *file, const char *name);

/* Read OpenSCAD's CSG export (`openscad -o model.csg model.scad`; the
 * constructs and their mapping are in lang/GRAMMAR.md, "OpenSCAD input")
 * into an empty scene and compile it.  Colours are taken as sRGB and
 * converted to linear albedo; the camera is set as OpenSCAD's preview with
 * --viewall --autocenter frames the model (vc_set_camera() may change it
 * afterwards).  Errors, names and ownership as for vc_scene_parse(). */
vc_status vc_scene_parse_openscad(vc_scene *scene, const char *text,
                                  size_t len, const char *name);
vc_status vc_scene_parse_openscad_file(vc_scene *scene, FILE *file,
                                       const char *name);

/* How the OpenSCAD reader treats circles, cylinders, spheres and
 * revolutions: as OpenSCAD's polygons when $fn, $fa and $fs give them at most
 * VC_FACETS_POLYGON sides (a hexagon means a hexagon) and as the true
 * quadric otherwise (AUTO); always as the true quadric (EXACT); always as
 * OpenSCAD's polygons (OPENSCAD). */
typedef enum vc_facets { VC_FACETS_AUTO, VC_FACETS_EXACT,
                         VC_FACETS_OPENSCAD } vc_facets;
#define VC_FACETS_POLYGON 12

/* Options of the OpenSCAD reader.  Without skip_unsupported, a model that
 * holds constructs vecino cannot render is refused with one message that
 * names them all, at the place of the first; with it, each of them is
 * left out (as the empty set), reported through warn, and the rest
 * rendered.  warn (NULL: no calls) also gets what OpenSCAD itself warns
 * of, such as a solid flattened to nothing by a singular matrix; file,
 * line, col and message are valid during the call only. */
/* How an OpenSCAD model looks: vecino's grey (VECINO), or OpenSCAD's
 * preview (OPENSCAD): its yellow for what no color() paints, its green
 * for what a difference subtracts (the faces it cuts), its background;
 * the light stays at the eye, as OpenSCAD's follows its camera. */
typedef enum vc_look { VC_LOOK_VECINO, VC_LOOK_OPENSCAD } vc_look;

struct vc_optics;
typedef struct vc_openscad_options {
	int skip_unsupported;
	vc_facets facets;
	vc_look look;
	/* NULL: none; else the optics (vc_material_optics()) given to every
	 * material of the model: its colours, the look's, and under
	 * VC_LOOK_VECINO a grey 0.8 for what no color() paints */
	const struct vc_optics *optics;
	void (*warn)(void *ctx, const char *file, int line, int col,
	             const char *message);
	void *warn_ctx;
	/* non-zero: a floor, the half-space z <= floor[0] of the colour
	 * floor[1..3] (linear RGB); unbounded, it leaves the framing alone */
	int has_floor;
	double floor[4];
} vc_openscad_options;
void vc_openscad_options_default(vc_openscad_options *opt);

/* vc_scene_parse_openscad() and _file() with options; opt NULL means the
 * defaults. */
vc_status vc_scene_parse_openscad_v2(vc_scene *scene, const char *text,
                                     size_t len, const char *name,
                                     const vc_openscad_options *opt);
vc_status vc_scene_parse_openscad_file_v2(vc_scene *scene, FILE *file,
                                          const char *name,
                                          const vc_openscad_options *opt);

/* ---- building a scene without text ------------------------------------- */

/* A solid under construction: an index into its scene, valid for the
 * scene's life.  A solid may be used any number of times (by reference). */
typedef int32_t vc_solid;
typedef int32_t vc_material;
#define VC_NO_MATERIAL ((vc_material)-1)

typedef enum vc_op { VC_UNION, VC_INTERSECTION, VC_DIFFERENCE } vc_op;

/* Primitives.  Radii must be > 0 (a cone may have one radius 0), lengths
 * non-zero, every number finite; otherwise VC_ERR_RANGE. */
vc_status vc_sphere(vc_scene *s, const double center[3], double radius,
                    vc_solid *out);
vc_status vc_cylinder(vc_scene *s, const double from[3], const double to[3],
                      double radius, vc_solid *out);
vc_status vc_cone(vc_scene *s, const double from[3], const double to[3],
                  double radius_from, double radius_to, vc_solid *out);
vc_status vc_box(vc_scene *s, const double lo[3], const double hi[3],
                 vc_solid *out);
/* The half-space of points p with dot(normal, p) <= offset. */
vc_status vc_halfspace(vc_scene *s, const double normal[3], double offset,
                       vc_solid *out);

/* CSG.  vc_csg_n takes n >= 1 children; a difference is the first child
 * minus all the others. */
vc_status vc_csg(vc_scene *s, vc_op op, vc_solid a, vc_solid b,
                 vc_solid *out);
vc_status vc_csg_n(vc_scene *s, vc_op op, const vc_solid *kids, size_t n,
                   vc_solid *out);

/* Transforms make a new solid; the original stays usable.  Rotation angles
 * are degrees about the x, then y, then z axis (right-handed). m is a
 * row-major 3x4 affine map, p' = M p + t, and must be invertible. */
vc_status vc_translate(vc_scene *s, vc_solid a, const double v[3],
                       vc_solid *out);
vc_status vc_rotate(vc_scene *s, vc_solid a, const double degrees[3],
                    vc_solid *out);
vc_status vc_scale(vc_scene *s, vc_solid a, const double factors[3],
                   vc_solid *out);
vc_status vc_transform(vc_scene *s, vc_solid a, const double m[12],
                       vc_solid *out);

/* Materials: colour (linear RGB albedo), ambient and diffuse factors. */
vc_status vc_material_new(vc_scene *s, const double color[3], double ambient,
                          double diffuse, vc_material *out);
/* What a material adds to ambient and diffuse: the paper's reflection
 * and refraction, and a highlight (the shading equation is vecino(5),
 * SHADING).  Colours are linear RGB weights >= 0, every number finite.
 * specular: the Blinn-Phong highlight's colour, with exponent shininess
 * (> 0); reflection: the mirror's weight; transmission: the weight of
 * the ray refracted into (or out of) the solid, bent by ior (> 0; 1: not
 * bent), and absorbed inside it by exp(-absorption * distance) per
 * channel (Beer-Lambert); fresnel non-zero: reflection is weighted by the
 * dielectric Fresnel reflectance F of ior at each hit, transmission by
 * 1 - F.  Under total internal reflection the transmission's weight goes
 * to the reflected ray.  Outside every solid the index is 1. */
typedef struct vc_optics {
	double specular[3];
	double shininess;
	double reflection[3];
	double transmission[3];
	double ior;
	double absorption[3];
	int fresnel;
} vc_optics;

/* All off: no highlight (shininess 50 when one is given), no reflection,
 * no transmission, ior 1, no absorption, no Fresnel weights. */
void vc_optics_default(vc_optics *o);

/* Gives material m the optics o (copied), before or after compile;
 * VC_ERR_RANGE for values out of their domain, VC_ERR_MISUSE for no such
 * material. */
vc_status vc_material_optics(vc_scene *s, vc_material m, const vc_optics *o);

/* A solid painted with a material; materials painted deeper inside win. */
vc_status vc_paint(vc_scene *s, vc_solid a, vc_material m, vc_solid *out);

/* Adds a solid to what is rendered; the scene is the union of its objects.
 * m may be VC_NO_MATERIAL (the default material: grey 0.8). */
vc_status vc_object(vc_scene *s, vc_solid a, vc_material m);

/* Settings.  Each has a default, so a scene needs to state none of them:
 * image 640x480; camera framing every bounded object from the (1,-1.5,1)
 * direction with z up and fov 40; a light at the eye when none is given;
 * background 0.1 0.1 0.12; ambient 0.1; shadows off. */
vc_status vc_set_image(vc_scene *s, int width, int height);
vc_status vc_set_camera(vc_scene *s, const double eye[3],
                        const double target[3], const double up[3],
                        double fov_degrees);
vc_status vc_add_light(vc_scene *s, const double position[3],
                       const double color[3]);
/* Light index (0-based, in the order added) of the scene: its position
 * and colour read, or set anew, before or after compile (a turntable's
 * lights may turn with the camera between renders).  VC_ERR_RANGE for an
 * index with no light; a scene without lights is lit from the eye. */
vc_status vc_get_light(const vc_scene *s, int index, double position[3],
                       double color[3]);
vc_status vc_set_light(vc_scene *s, int index, const double position[3],
                       const double color[3]);
vc_status vc_set_background(vc_scene *s, const double color[3]);
vc_status vc_set_ambient(vc_scene *s, double intensity);
vc_status vc_set_shadows(vc_scene *s, int on);
/* on non-zero: a transparent background (`background none`), as
 * vc_render_options.transparent describes; default off. */
vc_status vc_set_transparent(vc_scene *s, int on);
/* Secondary rays (reflected and refracted): at most max_depth of them in
 * a row from a primary hit (0 to VC_MAX_TRACE_DEPTH; 0: none), and none
 * whose weight, the largest channel of the product of the weights along
 * its path, is below cutoff (>= 0).  Defaults 5 and 1/255. */
#define VC_MAX_TRACE_DEPTH 64
#define VC_DEFAULT_TRACE_DEPTH 5
#define VC_DEFAULT_CUTOFF (1.0 / 255)
vc_status vc_set_trace(vc_scene *s, int max_depth, double cutoff);

/* Freezes the scene: expands solids into flat node arrays, merges
 * coincident surfaces, computes envelopes, rebalances long CSG chains,
 * fills defaults.  Settings may still change afterwards (image size and
 * camera through the setters); geometry may not.  VC_ERR_LIMIT, before
 * anything is allocated, when the objects hold more than
 * VC_MAX_PRIMITIVES primitives once every use of a shared solid counts. */
#define VC_MAX_PRIMITIVES (1 << 20)
vc_status vc_scene_compile(vc_scene *s);

/* Counts of a compiled scene. */
typedef struct vc_info {
	int64_t primitives;
	int64_t surfaces;                        /* as declared */
	int64_t planes, spheres, cylinders, cones;
	int64_t distinct_surfaces;               /* after merging coincident ones */
	int64_t csg_nodes;                       /* union/intersection/difference */
	int64_t objects, lights, materials;
	int64_t depth;                           /* of the compiled tree */
	int width, height;
	double eye[3], target[3], up[3], fov;    /* the camera in effect */
	double center[3], radius;                /* envelope of the bounded part */
	double tolerance;                        /* the coincidence tolerance */
} vc_info;
vc_status vc_scene_info(const vc_scene *s, vc_info *out);

/* The primary ray of pixel (x, y), 0-based from the top-left, through the
 * pixel's centre; dir has unit length.  The mapping is documented in
 * vecino(5).  VC_ERR_RANGE for x or y NaN, infinite or beyond 2^30 in
 * size, or a ray that would not be finite. */
vc_status vc_pixel_ray(const vc_scene *s, double x, double y,
                       double origin[3], double dir[3]);

/* ---- rendering --------------------------------------------------------- */

/* Pixel buffers, row-major from the top-left, all owned by the caller.
 * rgba (4 floats a pixel, linear light, colour premultiplied by alpha,
 * which is 1 but with a transparent background) is required; an AOV is produced
 * only when its pointer is non-NULL. */
typedef struct vc_framebuffer {
	int width, height;
	float *rgba;
	float *depth;   /* distance from the eye along the ray, +inf on a miss */
	float *normal;  /* 3 floats: world-space outward unit normal, 0 on a miss */
	int32_t *id;    /* surface ID, -1 on a miss */
} vc_framebuffer;

/* A successive-doubling schedule (PAPER.md section 8): x levels of
 * neighbourhood + inclusion, then y of neighbourhood only, then z of
 * interpolation.  {0, 0, 0} is the exact renderer on every pixel.  The
 * coarse lattice of each tile has a stride of 2^levels pixels.
 *
 * vecino adds a fourth algorithm, adaptive interpolation (w levels, run
 * after the x inclusion levels and before the y neighbourhood ones): a
 * point whose neighbours agree on surface, side and lit lights is
 * interpolated; any other point is computed by neighbourhood + inclusion. */
typedef struct vc_schedule {
	int inclusion, neighbour, interpolate;
	int adaptive;
	/* vecino's exact doubling, run before all the others: a point takes
	 * its neighbours' face only where a certificate proves that the exact
	 * renderer would find the same hit (the region between them is one
	 * convex primitive, the face is far from its edges); every other point
	 * is traced exactly.  The picture is bit-identical to {0, 0, 0}'s. */
	int certified;
} vc_schedule;

#define VC_MAX_LEVELS 10  /* x + y + z + w at most */

/* The default schedule: VC_EXACT_LEVELS levels of exact doubling. */
#define VC_EXACT_LEVELS 4

/* Parses a code "xyz" such as "222" (the paper's), or "xyzw" with w levels
 * of adaptive interpolation, or "auto", the exact default (VC_EXACT_LEVELS
 * certified levels); VC_ERR_RANGE for anything else or when the levels add
 * up to more than VC_MAX_LEVELS. */
vc_status vc_schedule_parse(const char *code, vc_schedule *out);

/* x + y + z + w: the number of doubling levels (clamped to the range of
 * int, so that absurd counts cannot overflow); 0 for NULL. */
int vc_schedule_levels(const vc_schedule *sc);

/* The default: exact doubling, VC_EXACT_LEVELS levels. */
vc_schedule vc_schedule_default(void);

/* What the coarsest level of a tile saw, for a schedule policy. */
typedef struct vc_tile_view {
	int x, y, width, height;   /* the tile in the image */
	int levels;                /* x + y + z of the base schedule */
	int points;                /* coarse points traced */
	int background;            /* of which missed everything */
	int surfaces;              /* distinct surfaces the others hit */
} vc_tile_view;

/* Picks a tile's schedule once its coarse level is traced.  The result
 * must have the same x + y + z as the base schedule (the coarse level is
 * already fixed); otherwise the base schedule is used.  It is called from
 * the render's threads, several at a time: whatever it changes through
 * ctx needs its own synchronisation. */
typedef vc_schedule (*vc_policy_fn)(void *ctx, const vc_tile_view *tile);

/* The rule behind `--schedule adaptive` (documented in vecino(1); the
 * name predates the exact default, which `auto` now means), meant for
 * VC_AUTO_LEVELS levels: neighbourhood + inclusion on every level but the
 * last two, then adaptive interpolation, which traces only where
 * neighbours disagree (2002); a tile whose coarse points saw an edge
 * (several surfaces, or a surface and background) keeps the inclusion
 * check one level longer (3001). */
#define VC_AUTO_LEVELS 4
vc_schedule vc_policy_auto(void *ctx, const vc_tile_view *tile);

typedef struct vc_render_options {
	int threads;            /* 0: OpenMP's default; 0 to 1024, else
	                           VC_ERR_RANGE; fewer are used when the
	                           system cannot create that many */
	int shadows;            /* -1: as the scene says; 0 off; 1 on */
	int tile;               /* tile side in pixels; 0: the default (64, or
	                           2^levels when that is larger) */
	vc_schedule schedule;   /* {0,0,0,0,0}: exact on every pixel;
	                           vc_render_options_default sets
	                           vc_schedule_default() */
	vc_policy_fn policy;    /* NULL: schedule for every tile */
	void *policy_ctx;
	/* Called after each finished tile, one call at a time (from any of
	 * the render's threads), with the tiles done and their total; a
	 * non-zero return stops the render with VC_ERR_CANCELLED, leaving
	 * the framebuffer partly written.  NULL: no calls. */
	int (*progress)(void *ctx, long done, long total);
	void *progress_ctx;
	/* The paper's future work, for the lossy schedules (the exact ones
	 * have nothing to correct): after a tile's levels, sweeps passes
	 * re-trace exactly every pixel not already exact whose surface no
	 * cross neighbour shares or whose colour is more than 0.05 from its
	 * neighbours' mean; quadratic interpolates colour to the second
	 * degree (the mean of the two parabolas through three lattice points
	 * on each side, along each axis whose four points share the surface)
	 * instead of linearly.  0: off. */
	int sweeps;
	int quadratic;
	/* Anti-aliasing by doubling below the pixel (vecino(1), --aa): at
	 * most aa x aa samples a pixel, aa a power of two up to VC_AA_MAX;
	 * 0 or 1: one ray per pixel, the picture of a render without these
	 * fields, bit for bit.  A pixel keeps its one ray where a certificate
	 * proves the square of its samples one surface (or background) and its
	 * neighbours on that surface agree with it on lights and on colour
	 * within aa_threshold (in sRGB, 0 to 1; vc_render_options_default
	 * sets VC_AA_THRESHOLD), and also, unless aa_strict is non-zero, on
	 * a surface the certificate cannot follow where all eight neighbours
	 * agree so and no primitive of an object none of them hit can meet
	 * the pixel; any other pixel is subdivided, its samples traced or
	 * proved, so that nothing a uniform aa x aa grid would see there is
	 * lost.  aa_filter: VC_FILTER_BOX or VC_FILTER_TENT.  aa_uniform
	 * non-zero: every pixel's aa x aa samples traced, no proofs (the
	 * reference the bench measures against).  depth, normal and id stay
	 * those of the pixel's centre ray. */
	int aa;
	double aa_threshold;
	int aa_filter;
	int aa_uniform;
	int aa_strict;
	/* -1: as the scene says (`background none`); 0: the background
	 * colour, alpha 1; 1: transparent: alpha is the covered fraction of
	 * the pixel and rgba is premultiplied by it (a miss is 0 0 0 0). */
	int transparent;
	/* A flag the render reads once a row of every tile (from any of its
	 * threads) and between tiles: once non-zero, the render stops part
	 * way through the tile with VC_ERR_CANCELLED, the framebuffer partly
	 * written, without waiting for the tile (one of a big model's can
	 * take seconds).  For a flag a signal handler sets.  NULL: none. */
	const volatile sig_atomic_t *stop;
} vc_render_options;

/* The anti-aliasing limits and defaults, and its filters: the box, the
 * mean of the pixel's samples (support: the pixel), and the tent, weights
 * (1 - |dx|)(1 - |dy|) in pixels from the centre (support: 2 x 2 pixels,
 * the pixel and half of each neighbour). */
#define VC_AA_MAX 16
#define VC_AA_THRESHOLD 0.1
enum { VC_FILTER_BOX, VC_FILTER_TENT };
void vc_render_options_default(vc_render_options *opt);

/* The algorithms a point can be computed by. */
enum {
	VC_ALG_EXACT,          /* the heavy algorithm */
	VC_ALG_INCLUSION,      /* vecindad-inclusion */
	VC_ALG_NEIGHBOUR,      /* vecindad */
	VC_ALG_INTERPOLATE,    /* interpolacion */
	VC_ALG_ADAPTIVE,       /* adaptive interpolation (vecino's) */
	VC_ALG_CERTIFIED,      /* exact doubling (vecino's) */
	VC_ALG_COUNT
};

/* Work of one doubling level; level 0 is the coarse lattice. */
typedef struct vc_level_stats {
	uint64_t points[VC_ALG_COUNT];  /* points computed by each algorithm */
	uint64_t surface_tests;
	uint64_t inclusion_tests;
	uint64_t envelope_tests;
	uint64_t retraces;              /* exact re-traces (section 7, 2.4) */
	uint64_t background_traces;     /* exact traces of points whose
	                                   neighbours all missed */
	uint64_t occluded;              /* points where a solid no neighbour
	                                   saw hid the neighbours' surface */
	uint64_t adaptive_traced;       /* adaptive points that were traced */
	uint64_t empty_tiles;           /* tiles whose rays all miss every
	                                   envelope: background without rays */
	uint64_t shadow_rays;
	uint64_t certified;             /* exact-doubling points that took
	                                   their neighbours' face */
	uint64_t certify_tests;         /* ... where the certificate was
	                                   tried */
	uint64_t pruned_background;     /* points whose region's pruned tree
	                                   is empty: background without a ray */
	uint64_t sweep_retraces;        /* pixels a correction sweep traced
	                                   again (on the last level's row) */
	uint64_t block_tests;           /* block certificates tried (level
	                                   0: before the levels) */
	uint64_t block_certified;       /* points whose block's certificate
	                                   settled them (counted in certified
	                                   too) */
	uint64_t block_background;      /* ... of them, background proved
	                                   without a ray */
} vc_level_stats;

/* Per-region CSG pruning: how big the trees the rays walked were. */
typedef struct vc_prune_stats {
	uint64_t regions;          /* regions given a pruned tree */
	uint64_t nodes;            /* nodes in those trees, summed */
	uint64_t max_nodes;        /* in the largest */
	uint64_t single;           /* regions whose tree is one primitive */
	uint64_t empty;            /* regions whose tree is empty */
} vc_prune_stats;

/* Work counters of one render, summed over threads; identical at any
 * thread count. */
typedef struct vc_stats {
	uint64_t pixels;
	uint64_t rays;             /* primary rays traced */
	uint64_t shadow_rays;
	uint64_t envelope_tests;   /* ray-sphere and point-sphere envelope tests */
	uint64_t surface_tests;    /* ray-surface intersections of primary rays */
	uint64_t shadow_surface_tests;  /* ... of shadow rays */
	uint64_t shadow_certified; /* shadow rays not cast: a proof showed the
	                              light reaches the pixels' hits */
	uint64_t lit_tests;        /* those proofs tried, per block or pixel
	                              and light */
	uint64_t shadow_dark;      /* shadow rays not cast: a proof showed the
	                              ray meets the solid (exact doubling) */
	uint64_t dark_tests;       /* those proofs tried, per pixel and light */
	uint64_t inclusion_tests;  /* classifications against the tree: of
	                              a ray's intervals, or of a point */
	uint64_t retraces;         /* exact re-traces inside doubling levels */
	double seconds;            /* wall-clock time of the render */
	int threads;               /* threads actually used */
	int tile;                  /* tile side used */
	int levels;                /* doubling levels: x + y + z */
	vc_level_stats level[VC_MAX_LEVELS + 1];
	vc_prune_stats prune_tile; /* the tiles' trees (64 x 64 by default) */
	vc_prune_stats prune_sub;  /* their 16 x 16 sub-tiles' trees */
	vc_prune_stats prune_block; /* the 4 x 4 blocks' trees, which the
	                               primary rays walk: only those of
	                               blocks a sub-tile's proof did not
	                               settle whole are pruned */
	/* Secondary rays, cast only from reflective or transparent
	 * materials, by kind; their surface tests are counted apart. */
	uint64_t secondary_rays;   /* reflection + refraction + internal */
	uint64_t reflection_rays;  /* mirror reflections */
	uint64_t refraction_rays;  /* transmissions into or out of a solid */
	uint64_t internal_reflection_rays; /* total internal reflections */
	uint64_t secondary_surface_tests;
	uint64_t shadow_transmissions; /* shadow rays that went through a
	                                  transparent solid */
	uint64_t optics_traced;    /* interpolation points traced by
	                              neighbourhood + inclusion instead, for
	                              their neighbours' secondary rays saw
	                              different surfaces */
	uint64_t aov_buffers;      /* AOV buffers the render wrote */
	/* Anti-aliasing (vc_render_options.aa). */
	int aa;                    /* samples a side at most; 1: none */
	uint64_t aa_subdivided;    /* pixels given more than their one ray */
	uint64_t aa_samples;       /* their samples that cast a ray */
	uint64_t aa_traced;        /* ... of them traced exactly (the rest
	                              found on a proved surface) */
	uint64_t aa_interpolated;  /* samples without a ray: in a proved
	                              square whose corners agree */
	uint64_t aa_proofs;        /* certificates tried over squares */
	uint64_t aa_proved;        /* pixels whose square one settled */
	uint64_t aa_apron;         /* rays of the ring around each tile */
} vc_stats;

/* Renders the compiled scene into fb, whose size must match the scene's
 * image size.  stats may be NULL. */
vc_status vc_render(const vc_scene *s, const vc_render_options *opt,
                    const vc_framebuffer *fb, vc_stats *stats);

/* A streamed render: the picture's memory is a band of tile rows, not the
 * whole of it.  shape gives the size (the scene's) and which buffers to
 * produce (non-NULL pointers, never used; rgba is required); the library
 * reserves them, and as each band of tile rows is done (every band above
 * it too) calls rows with the band (its buffers point at the band's first
 * row, valid during the call only) and the band's first row y, in order
 * from the top, one call at a time, from any of the render's threads
 * while the others render on; then it gives the band's memory back.  A
 * non-zero return stops the render with VC_ERR_CANCELLED.  The pixels
 * are vc_render's, bit for bit.  Meant for a vc_writer (vc_writer_rows()). */
typedef int (*vc_rows_fn)(void *ctx, const vc_framebuffer *rows, int y);
vc_status vc_render_rows(const vc_scene *s, const vc_render_options *opt,
                         const vc_framebuffer *shape, vc_rows_fn rows,
                         void *ctx, vc_stats *stats);

/* ---- a picture rendered a rectangle at a time -------------------------- */

/* A render split by the caller, for several processes or machines (the
 * MPI driver, vecino(1)): the picture's grid of tiles, the one vc_render
 * uses, from the top-left, rendered a rectangle of tiles at a time, in
 * any order and on any number of handles at once.  Each rectangle's
 * pixels are vc_render's bit for bit, and the counters of the rectangles
 * that cover the picture once, summed with vc_stats_add(), are
 * vc_render's.  vc_tiles_new() checks opt as vc_render() does and reads
 * the scene's image size, camera and lights: a camera or a light changed
 * afterwards is seen by a new handle only.  The scene must outlive the
 * handle.  On success *out is the handle, which the caller frees with
 * vc_tiles_destroy() (NULL is a harmless no-op); on failure *out is NULL. */
typedef struct vc_tiles vc_tiles;
vc_status vc_tiles_new(vc_tiles **out, const vc_scene *s,
                       const vc_render_options *opt);

/* The tile side in pixels and the grid's columns and rows (0 for NULL);
 * a pointer may be NULL. */
void vc_tiles_grid(const vc_tiles *t, int *side, int *columns, int *rows);

/* Renders into fb (the caller's buffers, fb->width x fb->height pixels
 * row-major from the rectangle's top-left; AOVs as for vc_render) the
 * rectangle whose top-left is picture pixel (x, y).  x and y are multiples
 * of the tile side, and each of fb's sides is a multiple of it or reaches
 * the picture's edge; else VC_ERR_RANGE.  stats (may be NULL) gets the
 * rectangle's counters, pixels and seconds (its wall-clock time).  The
 * options' progress callback counts the rectangle's tiles.  One call at a
 * time on a handle: it renders on the handle's threads. */
vc_status vc_tiles_render(vc_tiles *t, int x, int y, const vc_framebuffer *fb,
                          vc_stats *stats);
void vc_tiles_destroy(vc_tiles *t);

/* Adds the counters of part to sum: every count and seconds added, the
 * prune stats' max_nodes the larger of the two, threads, tile, levels
 * and aov_buffers the larger.  NULL for either is a harmless no-op. */
void vc_stats_add(vc_stats *sum, const vc_stats *part);

/* ---- writing images ---------------------------------------------------- */

/* A byte sink: returns 0 on success, non-zero to abort the write. */
typedef int (*vc_write_fn)(void *ctx, const void *data, size_t len);

#define VC_PNG_16BIT 1u  /* 16-bit linear PNG instead of 8-bit sRGB */

/* Whether the writers can take fb with flags, checked from its size and
 * which buffers it has alone, no pixel read: meant for before the render.
 * VC_OK; VC_ERR_LIMIT when the format or its library cannot hold the
 * picture (PNG: at most VC_PNG_MAX_SIDE pixels a side, libpng's default
 * limit; OpenEXR: each chunk, of 16 lines for ZIP, under 2 GiB, all channels;
 * DWAA where the installed core cannot encode it);
 * VC_ERR_MISUSE for what the writer would refuse as such. */
#define VC_PNG_MAX_SIDE 1000000
vc_status vc_write_png_check(const vc_framebuffer *fb, unsigned flags);
vc_status vc_write_exr_check(const vc_framebuffer *fb, unsigned flags);

/* PNG of fb's rgba.  The path form writes a temporary file beside path and
 * renames it over path only on success: path is never left truncated.  A
 * symbolic link is followed (the file it names is replaced, the link
 * stays); a path that is not a regular file (/dev/null, a FIFO) is
 * written into directly.  An existing file keeps its permission bits, and
 * its owner and group where the process may set them; one the process may
 * not write is refused (EACCES), as cp(1) refuses it; other hard links to
 * it keep the old picture.  On VC_ERR_IO, errno holds the reason of the
 * system call that failed (0 when none did). */
vc_status vc_write_png(const char *path, const vc_framebuffer *fb,
                       unsigned flags);
vc_status vc_write_png_to(vc_write_fn write, void *ctx,
                          const vc_framebuffer *fb, unsigned flags);

/* OpenEXR flags: R G B A as 32-bit float instead of half, and one of the
 * compressions (ZIP, 16-line chunks, when none is given; NONE, RLE and
 * ZIPS chunk single lines, PIZ and the lossy DWAA 32). */
#define VC_EXR_FLOAT 1u
enum { VC_EXR_ZIP, VC_EXR_NONE, VC_EXR_RLE, VC_EXR_ZIPS, VC_EXR_PIZ,
       VC_EXR_DWAA };
#define VC_EXR_COMPRESSION_SHIFT 8
#define VC_EXR_COMPRESSION(c) ((unsigned)(c) << VC_EXR_COMPRESSION_SHIFT)
#define VC_EXR_COMPRESSION_MASK (0xffu << VC_EXR_COMPRESSION_SHIFT)

/* OpenEXR, half RGBA (float with VC_EXR_FLOAT), plus Z (float), N.X N.Y
 * N.Z (half) and id (float, exact for IDs below 2^24, -1 on a miss) for
 * each AOV buffer of fb that is non-NULL; flags are VC_EXR_FLOAT and
 * VC_EXR_COMPRESSION(one of the above).  Same file safety as PNG.  Chunks
 * are compressed on several threads, as OpenMP's default allows. */
vc_status vc_write_exr(const char *path, const vc_framebuffer *fb,
                       unsigned flags);
vc_status vc_write_exr_to(vc_write_fn write, void *ctx,
                          const vc_framebuffer *fb, unsigned flags);

/* ---- writing a picture band by band ------------------------------------ */

/* A picture written as its rows come, top to bottom, so that only a band
 * of it need be in memory: PNG rows, EXR scanline chunks.  shape gives the
 * size and, for EXR, which AOV buffers there will be (non-NULL pointers;
 * no pixel is read); flags are the format's.  The path form writes a
 * temporary file and renames it over path at vc_writer_close() only when
 * every row was written; otherwise nothing of it stays.  On success *out
 * is the writer, which the caller ends with vc_writer_close() or
 * vc_writer_abort(); on failure *out is NULL. */
enum { VC_FORMAT_PNG, VC_FORMAT_EXR };
typedef struct vc_writer vc_writer;
vc_status vc_writer_open(vc_writer **out, const char *path, int format,
                         const vc_framebuffer *shape, unsigned flags);
vc_status vc_writer_open_to(vc_writer **out, vc_write_fn write, void *ctx,
                            int format, const vc_framebuffer *shape,
                            unsigned flags);

/* The next rows->height rows: rows has the picture's width and its
 * buffers point at the first of them (the caller's, read during the call
 * only).  After an error every later call returns it, and close fails. */
vc_status vc_writer_rows(vc_writer *w, const vc_framebuffer *rows);

/* Finishes the file (VC_ERR_MISUSE when rows are missing, and then
 * nothing stays) and frees w; the status of the whole write.  abort
 * discards it.  NULL is a harmless no-op for both. */
vc_status vc_writer_close(vc_writer *w);
void vc_writer_abort(vc_writer *w);

#ifdef __cplusplus
}
#endif
#endif
