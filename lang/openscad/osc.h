/*
 * osc.h - what the files of the OpenSCAD reader share (lang/GRAMMAR.md,
 * "OpenSCAD input"): the reader's state and the tree it reads, and the
 * functions of each file.  Internal to lang/openscad/; the library's
 * users see only vc_scene_parse_openscad() and _file() of vecino.h.
 *
 *   openscad.c  the entry points
 *   errors.c    the errors, at a token or a node
 *   lex.c       the tokens of the .csg text
 *   read.c      the syntax: the text into the flat tree of calls,
 *               arguments and values
 *   args.c      a call's construct, and its arguments bound to the
 *               construct's parameters and typed
 *   build.c     the tree evaluated into solids through the builder
 *   circle.c    OpenSCAD's circles: its fragment counts, for boxes and
 *               for when a circle is a polygon
 *   facets.c    OpenSCAD's polygonal solids, exactly: prisms, pyramids
 *               and the polyhedron of its sphere, from planes
 *   shape2d.c   the 2D shapes (circle, square, polygon) as regions of
 *               convex polygons, a non-convex one by its convex hull
 *               minus its pockets
 *   extrude.c   linear_extrude and rotate_extrude: a convex polygon or a
 *               disc of the 2D frame into the solid it sweeps
 *   hull.c      hull, minkowski and offset: the leaves of their children,
 *               and which exact solid they make
 *   polytope.c  convex hulls of points from planes, grown by a ball or a
 *               disc (rounded boxes), and capsules
 *   mesh.c      polyhedron and import of STL and OFF: their points and
 *               faces, and the solid of a convex or a non-convex mesh
 *   faces.c     a mesh welded, checked closed, turned outward, its faces
 *               flat and convex
 *   cells.c     a closed mesh as a union of convex cells (a binary space
 *               partition by its face planes)
 *   region.c    2D regions as polygon loops, and their booleans
 *   offset.c    offset of any 2D shape as OpenSCAD's Clipper makes it,
 *               from its outline
 *   dxf.c       import of DXF outlines as 2D shapes
 *   surface.c   surface(): a height map (.dat, PNG) as OpenSCAD's mesh
 *   project.c   projection() of meshes: sections and shadows as 2D
 *               shapes
 *   text.c      text(): glyph outlines (FreeType, fontconfig) as 2D
 *               shapes, polygonized as OpenSCAD does
 *   frame.c     boxes, world matrices, what OpenSCAD's preview frames,
 *               and the default camera from it
 */
#ifndef VC_OSC_H
#define VC_OSC_H

#include <stddef.h>
#include <stdint.h>

#include "vecino.h"
#include "../lex.h"


#define OSC_MAXDEPTH 20000                  /* nested calls; nested vectors */
#define OSC_MAXINPUT ((size_t)256 << 20)    /* bytes of text */
#define OSC_MAXPARAM 9                      /* parameters of a construct */
#define OSC_MAXHULL 4000                    /* distinct vertices of a hull */
#define OSC_MAXTRIPLES 200                  /* of a flat one */
#define OSC_MAXSLICES 1000                  /* of a twisted extrusion */
#define OSC_STR(x) OSC_STR_(x)              /* a limit in a message */
#define OSC_STR_(x) #x
#define OSC_MAXMESH 60000                   /* points of a mesh, as read */
#define OSC_MAXCELLS 30000                  /* half-spaces of a mesh's cells */
#define OSC_MAXCELLDEPTH 1000               /* planes on a path to a cell */
#define OSC_MAXTEXT (1 << 15)               /* points of one text() */

#if defined(__GNUC__)
#define NOINLINE __attribute__((noinline))
#else
#define NOINLINE
#endif

enum osc_tok {
	OT_EOF = 0, OT_NAME, OT_NUMBER, OT_STRING,
	OT_LPAREN, OT_RPAREN, OT_LBRACKET, OT_RBRACKET, OT_LBRACE, OT_RBRACE,
	OT_COMMA, OT_SEMI, OT_EQUALS, OT_COLON, OT_PLUS, OT_MINUS,
	OT_BANG, OT_HASH, OT_PERCENT, OT_STAR
};

typedef struct osc_token {
	int kind;            /* enum osc_tok */
	const char *text;    /* into the source; "" at the end of input */
	size_t len;
	int line, col;       /* 1-based; col counts bytes */
	double num;          /* the value of an OT_NUMBER */
} osc_token;

/* Modifier characters, as bits of osc_node.mods. */
enum { MOD_ROOT = 1, MOD_HIGHLIGHT = 2, MOD_BACKGROUND = 4, MOD_DISABLE = 8 };

typedef struct osc_node {
	const char *name;    /* into the source */
	size_t len;
	int line, col;       /* of the name */
	unsigned mods;       /* MOD_* */
	int32_t arg, nargs;  /* its arguments: arg[arg .. arg + nargs - 1] */
	int32_t child, next; /* first child, next sibling; -1 for none */
	int32_t tail;        /* last child, while parsing */
} osc_node;

typedef struct osc_arg {
	const char *name;    /* NULL for a positional argument */
	size_t len;
	int line, col;       /* of its first token */
	int32_t value;
} osc_arg;

enum { V_NUMBER, V_BOOL, V_UNDEF, V_STRING, V_VECTOR, V_RANGE };

typedef struct osc_value {
	int kind;            /* V_* */
	const char *text;    /* the value's whole text, for messages */
	size_t len;
	int line, col;       /* of its first token */
	double num;          /* V_NUMBER; 0 or 1 for V_BOOL */
	int32_t first, n;    /* V_VECTOR, V_RANGE: first element, count */
	int32_t next;        /* the next element of the enclosing vector */
} osc_value;

/* A call whose children are being read: a block from its '{' at
 * (line, col), or a single child statement (brace 0). */
typedef struct osc_open {
	int32_t ni;          /* the call's node */
	unsigned mods;       /* MOD_* */
	int brace;
	int line, col;
} osc_open;

/* A vector being read, from its '[' at (line, col). */
typedef struct osc_vopen {
	int32_t vi;          /* its value */
	int32_t last;        /* its last element so far, or -1 */
	int sep;             /* OT_COMMA, or OT_COLON in a range */
	int line, col;
} osc_vopen;

/* A node whose children are being built: the next child to look at,
 * where its built children start on P->kid, and how they combine. */
typedef struct osc_bframe {
	int32_t ni;
	int32_t ci;          /* -1 when no child is left */
	size_t base;
	int op;              /* vc_op */
	int first, empty;    /* no child built yet; the result is nothing */
} osc_bframe;

/* The extrusion whose 2D children are being built (ni -1: none).  Its
 * children build their solids in its frame: the world matrices restart
 * from the identity at it, and multmatrix moves points, not solids. */
typedef struct osc_extrude {
	int32_t ni;
	int kind;            /* K_LINEAR_EXTRUDE or K_ROTATE_EXTRUDE */
	double z0, z1;       /* linear: the bottom and the top */
	double f0, f1;       /* linear: the scale at the bottom and the top */
	double g1;           /* linear: the top's y scale (f1 its x scale) */
	double angle;        /* rotate: degrees swept from +x */
	double twist;        /* linear: degrees turned clockwise, bottom to top */
	int slices;          /* linear with twist: how many hulls approximate it */
	int wedges;          /* rotate: OpenSCAD's fragments swept (0: round) */
	double start;        /* rotate: the azimuth of the profile's first place */
	int mirror;          /* rotate: the profile lies at x <= 0 */
} osc_extrude;

/* A '%' part being measured: where to come back to if it fails. */
typedef struct osc_bmark {
	int32_t ni;          /* its node */
	size_t nbframe, nkid, nxf;  /* the stacks when it began */
	osc_extrude ext;     /* and the extrusion */
} osc_bmark;

/* An axis-aligned box; empty when lo > hi on some axis. */
typedef struct osc_box {
	double lo[3], hi[3];
} osc_box;

/* A visit of the framing walk, waiting: node ni, the box of what it is
 * intersected with, and whether it is subtracted. */
typedef struct osc_visit {
	int32_t ni;
	int odd;
	osc_box ctx;
} osc_visit;

/* The state of a node after building: built to a solid (inside '%', to
 * the box of one), walked by frame_node() as a root of its own, and
 * flattened to nothing by a singular matrix (or holding only such
 * parts), which OpenSCAD's preview still frames: nbox is then the
 * flattened box. */
enum { NS_SOLID = 1, NS_ROOTED = 2, NS_FLAT = 4 };

/* What a built node is: a solid, or nothing at all (what an empty group
 * is: the empty set). */
#define NOTHING ((vc_solid)-1)

/* A construct vecino refused: its node, and what of it (NULL: all). */
typedef struct osc_refusal {
	int32_t ni;
	const char *why;
} osc_refusal;

typedef struct osc_parser {
	vc_scene *scene;
	vc_openscad_options opt;
	const char *file;             /* the name in error places */
	/* lexer */
	const char *p, *end;          /* the unread rest of the text */
	const char *linestart;
	int line;
	const char *prev_end;         /* the end of the last token consumed */
	osc_token t;                  /* the current token */
	/* the tree */
	osc_node *node; size_t nnode, nodesize;
	osc_arg *arg;   size_t narg, argsize;
	osc_value *val; size_t nval, valsize;
	int depth;                    /* of nested calls */
	osc_open *open; size_t nopen, opensize;     /* calls being read */
	osc_vopen *vopen; size_t nvopen, vopensize; /* vectors being read */
	int32_t vres;                 /* the value the last value rule read */
	int disabled;                 /* open '*' subtrees while parsing */
	int32_t root;                 /* the first '!' node, or -1 */
	/* builder */
	vc_solid *kid; osc_box *kidbox; size_t nkid, kidsize;
	double *xf; size_t nxf, xfsize;  /* world matrices, 12 doubles each */
	osc_bframe *bframe; size_t nbframe, bframesize;  /* nodes being built */
	osc_bmark *bmark; size_t nbmark, bmarksize;      /* '%' parts being built */
	int ghost;                    /* > 0 inside '%': boxes only, no errors */
	int64_t quiet_refusals;       /* what osc_refuse() passed over inside '%' */
	int32_t painter;              /* the color() node that paints, or -1 */
	vc_material paint;            /* with this */
	int has;                      /* whether the last built node is a solid */
	vc_solid result;              /* which one (NOTHING inside '%') */
	osc_box resbox;               /* and its box, as OpenSCAD bounds it */
	int flat;                     /* the last built node was flattened */
	osc_box flatbox;              /* to this box */
	osc_box *nbox;                /* each built node's resbox */
	uint8_t *nstate;              /* each node: NS_* */
	osc_visit *fwalk; size_t nfwalk, fwalksize;  /* framing visits to come */
	osc_box frame;                /* everything OpenSCAD would frame */
	int64_t objects;
	osc_refusal *refused; size_t nrefused, refusedsize;
	vc_material look[2];          /* --look openscad: plain, cut */
	osc_extrude ext;              /* the extrusion being built */
	osc_box tbox;                 /* the box of its twisted slices */
	double *pt; size_t npt, ptsize;  /* 2D points (x, y pairs): polygons */
	struct osc_piece *piece; size_t npiece, piecesize;  /* shape2d.c */
	struct osc_fonts *fonts;      /* text.c: FreeType, fontconfig, faces */
} osc_parser;

/* What a .scad source instead of a CSG export is told. */
#define OSC_SCAD_HINT " (vecino reads OpenSCAD's CSG export: openscad -o model.csg model.scad)"

/* The constructs vecino builds (osc_construct). */
enum { K_SPHERE, K_CUBE, K_CYLINDER, K_MULTMATRIX, K_COLOR, K_UNION,
       K_DIFFERENCE, K_INTERSECTION, K_RENDER, K_CIRCLE, K_SQUARE,
       K_POLYGON, K_LINEAR_EXTRUDE, K_ROTATE_EXTRUDE, K_HULL, K_MINKOWSKI,
       K_OFFSET, K_POLYHEDRON, K_IMPORT, K_TEXT, K_PROJECTION, K_SURFACE,
       K_OTHER };

/* The parameters of a construct: names in order, the first npos of them
 * also positional. */
typedef struct osc_params {
	const char *name[OSC_MAXPARAM + 1];
	int npos;
} osc_params;

/* The node's name, for messages: "cube". */
#define NAMEF "%.*s"
#define NAMEA(nd) (int)(nd)->len, (nd)->name

/* ---- errors.c ----------------------------------------------- */

/* Records an error at a place; inside '%' only a shortage of memory. */
vc_status osc_error(osc_parser *P, vc_status st, int line, int col,
                    const char *fmt, ...);
/* "<what> near 'token'" at the current token. */
vc_status osc_error_near(osc_parser *P, const char *what);
vc_status osc_no_memory(osc_parser *P);
/* Puts a builder's failure at a node (none: line 0). */
vc_status osc_relay(osc_parser *P, vc_status st, const osc_node *nd);
/* The token as messages show it. */
char *osc_show_token(const osc_token *t, char *buf, size_t size);
/* A warning through the options' callback. */
void osc_warn(osc_parser *P, int line, int col, const char *fmt, ...);
/* Node ni refused (why: NULL, or what of it); the build goes on. */
vc_status osc_refuse(osc_parser *P, int32_t ni, const char *why);
/* The refused constructs reported: warnings, then one error naming them
 * all unless the options skip them. */
vc_status osc_refusals(osc_parser *P);

/* ---- lex.c ------------------------------------------------------------ */

/* Reads the next token into P->t. */
vc_status osc_next(osc_parser *P);
int osc_check(const osc_parser *P, int kind);
/* Whether the current token is the name w. */
int osc_check_word(const osc_parser *P, const char *w);
/* Consumes the closer of the opener at (line, col). */
vc_status osc_check_match(osc_parser *P, int closer, int line, int col);

/* ---- read.c ----------------------------------------------------------- */

/* file = { statement } EOF: the whole text under node 0. */
vc_status osc_file_rule(osc_parser *P);

/* ---- args.c ----------------------------------------------------------- */

/* An error about value vi: "<what> near '<value text>'". */
vc_status osc_bad_value(osc_parser *P, vc_status st, int32_t vi,
                        const osc_node *nd, const char *what);
/* The node's arguments bound to ps: out[i] is the value of parameter i,
 * -1 when not given or undef. */
vc_status osc_bind(osc_parser *P, const osc_node *nd, const osc_params *ps,
                   int32_t out[OSC_MAXPARAM]);
/* A number or a bool parameter: *out is left alone when vi is -1. */
vc_status osc_get_number(osc_parser *P, const osc_node *nd, const char *pname,
                         int32_t vi, double *out);
vc_status osc_get_bool(osc_parser *P, const osc_node *nd, const char *pname,
                       int32_t vi, int *out);
/* The numbers of vector vi, when it is a vector of n finite numbers. */
int osc_get_numbers(const osc_parser *P, int32_t vi, int n, double *out);
/* r = 1 or d, > 0 (sphere, circle). */
vc_status osc_get_radius(osc_parser *P, const osc_node *nd, double *r);
/* One number for all n axes or a vector of n; what is the message. */
vc_status osc_get_sizes(osc_parser *P, const osc_node *nd, int32_t vi, int n,
                        double *out, const char *what);
/* The K_* of a node. */
int osc_construct(const osc_node *nd);

/* ---- build.c ---------------------------------------------------------- */

/* The model's solids as objects, and P->frame from them. */
vc_status osc_build_model(osc_parser *P);
/* cube's corners lo..hi; cylinder's ends z0, z1 and radii there. */
vc_status osc_cube_args(osc_parser *P, const osc_node *nd, double lo[3],
                        double hi[3]);
vc_status osc_cylinder_args(osc_parser *P, const osc_node *nd, double *z0,
                            double *z1, double *r1, double *r2);
/* multmatrix's m (the identity without one). */
vc_status osc_get_matrix(osc_parser *P, const osc_node *nd, double m[12]);

/* ---- circle.c --------------------------------------------------------- */

/* sin and cos of degrees, exact at multiples of 90. */
double osc_sin_deg(double a);
double osc_cos_deg(double a);
/* How many sides OpenSCAD gives a circle of radius r on node nd. */
int osc_fragments(const osc_parser *P, const osc_node *nd, double r);
/* $fn, $fa and $fs on the node as osc_fragments() takes them. */
void osc_specials(const osc_parser *P, const osc_node *nd, double *fn,
                  double *fa, double *fs);
/* { min cos, max cos, min sin, max sin } over the n vertices of
 * OpenSCAD's circle. */
void osc_circle_extremes(int n, double ext[4]);

/* Whether node nd's circle of radius r is built as OpenSCAD's polygon of
 * *n sides (the options' facets rule) rather than the true circle. */
int osc_polygonal(const osc_parser *P, const osc_node *nd, double r, int *n);

/* ---- facets.c --------------------------------------------------------- */

/* The solid between z0 and z1 whose section at z is the convex polygon
 * pts (n x, y pairs, counter-clockwise) scaled about the z axis by f0 at
 * z0 to f1 at z1, linearly (each side a plane): a prism, a frustum or a
 * pyramid. */
vc_status osc_prism(osc_parser *P, const osc_node *nd, const double *pts,
                    int n, double z0, double z1, double f0, double f1,
                    vc_solid *out);
/* The box lo..hi into kids[*k], which bounds an intersection of
 * half-spaces. */
vc_status osc_bound(osc_parser *P, const osc_node *nd, const double lo[3],
                    const double hi[3], vc_solid *kids, int *k);
/* OpenSCAD's sphere of radius r and n fragments: the convex polyhedron
 * of its rings, from planes. */
vc_status osc_poly_sphere(osc_parser *P, const osc_node *nd, double r, int n,
                          vc_solid *out);
/* OpenSCAD's revolution of the convex profile pts (n x, y pairs, x >= 0
 * the radius, counter-clockwise) in w fragments, the first place of the
 * profile at azimuth s degrees and each next d further: the union of
 * the fragments, each of planes. */
vc_status osc_poly_revolve(osc_parser *P, const osc_node *nd,
                           const double *pts, int n, int w, double s,
                           double d, vc_solid *out);
/* The unit circle's n vertices, counter-clockwise from +x, into pts. */
void osc_circle_points(int n, double *pts);
/* The vertices of OpenSCAD's sphere: ((n + 1) / 2) n points, x, y, z. */
void osc_sphere_points(double r, int n, double *out);

/* ---- shape2d.c -------------------------------------------------------- */

/* circle, square, polygon: built inside an extrusion. */
vc_status osc_build_shape(osc_parser *P, int32_t ni);
/* Closed loops (count[k] points each, in xy) of the node's frame as its
 * shape, filled even-odd among the loops of one group (group[k], a group's loops one after another; NULL:
 * all one), the groups united; lo..hi their box. */
vc_status osc_loops_shape(osc_parser *P, const osc_node *nd, const double *xy,
                          const int32_t *count, const int32_t *group,
                          int32_t nloops, const double lo[2], const double hi[2]);
/* The point index at value *ie of a path of polygon nd (of npts
 * points) into *j, *ie moved to the next; an error when it is none. */
vc_status osc_path_index(osc_parser *P, const osc_node *nd, int32_t *ie,
                         int32_t npts, int32_t *j);
/* square's corners lo..hi. */
vc_status osc_square_args(osc_parser *P, const osc_node *nd, double lo[2],
                          double hi[2]);
/* The convex hull of the n points at p (x, y pairs): its vertices'
 * indices into hull, counter-clockwise, collinear points left out; its
 * count (1 or 2 for points on a line); -1 when memory is short. */
int32_t osc_hull2d(const double *p, int32_t n, int32_t *hull);

/* ---- extrude.c -------------------------------------------------------- */

/* A 2D shape or offset outside an extrusion: 1 thick about z = 0, as
 * OpenSCAD's preview shows it. */
vc_status osc_build_flat(osc_parser *P, int32_t ni);
/* An extrusion node, before its children (*refused: it is nothing, and
 * has none), and after them. */
vc_status osc_extrude_begin(osc_parser *P, int32_t ni, int *refused);
vc_status osc_extrude_end(osc_parser *P, int32_t ni);
/* rotate_extrude ni, its children measured (their box b in the profile's
 * plane): OpenSCAD's fragments, and whether vecino builds them (the
 * facets rule) or the true revolution (*refused: too many; the node is
 * then nothing and its frame gone). */
vc_status osc_revolve_measured(osc_parser *P, int32_t ni, const osc_box *b,
                               int *refused);
/* The solid the extrusion makes of the convex polygon pts (n x, y
 * pairs in its frame, counter-clockwise).  sides says how OpenSCAD's
 * outline runs along the polygon's sides, which a twist needs to split
 * them as OpenSCAD does: OSC_SIDES_TAKEN when the polygon is taken away
 * from the region (its sides run clockwise in the outline), plus
 * OSC_SIDES_HOLE when they belong to a hole's outline. */
#define OSC_SIDES_TAKEN 1
#define OSC_SIDES_HOLE 2
vc_status osc_sweep_convex(osc_parser *P, const osc_node *nd,
                           const double *pts, int n, int sides, vc_solid *out);
/* ... twisted (P->ext.twist != 0), in P->ext.slices slices (twist.c). */
vc_status osc_twisted(osc_parser *P, const osc_node *nd, const double *pts,
                      int n, int sides, vc_solid *out);
/* ... and of the disc of radius r carried by the 2D map m (x' = m0 x +
 * m1 y + m2, y' = m3 x + m4 y + m5): linear extrusions only. */
vc_status osc_sweep_disc(osc_parser *P, const osc_node *nd, double r,
                         const double m[6], vc_solid *out);

/* ---- polytope.c ------------------------------------------------------- */

/* Drops the points (dim doubles each) within a hair of an earlier one;
 * the count left. */
int32_t osc_dedupe_points(double *p, int32_t n, int dim);
/* The convex hull of np 3D points (reordered in place) as the
 * intersection of its face planes (NOTHING when flat), and the same hull
 * grown by a ball of radius r.  More than OSC_MAXHULL distinct points
 * refuse the node. */
vc_status osc_convex_solid(osc_parser *P, const osc_node *nd, double *p,
                           int32_t np, vc_solid *out);
vc_status osc_rounded_solid(osc_parser *P, const osc_node *nd, double *p,
                            int32_t np, double r, vc_solid *out);
/* ... and by the horizontal disc of radius r (a minkowski sum with an
 * upright cylinder, whose height the points already hold). */
vc_status osc_disc_grown_solid(osc_parser *P, const osc_node *nd, double *p,
                               int32_t np, double r, vc_solid *out);
/* Two balls and the cone tangent to both. */
vc_status osc_capsule(osc_parser *P, const osc_node *nd, const double c1[3],
                      double r1, const double c2[3], double r2, vc_solid *out);
/* The same in 2D, swept by the extrusion: the hull of np points, grown
 * by a disc of radius r; two discs and their tangent strip. */
vc_status osc_convex_shape(osc_parser *P, const osc_node *nd, double *p,
                           int32_t np, vc_solid *out);
vc_status osc_rounded_shape(osc_parser *P, const osc_node *nd, double *p,
                            int32_t np, double r, vc_solid *out);
vc_status osc_capsule_shape(osc_parser *P, const osc_node *nd,
                            const double c1[2], double r1, const double c2[2],
                            double r2, vc_solid *out);

/* ---- mesh.c ----------------------------------------------------------- */

/* polyhedron and import (STL, OFF): a convex mesh as its planes. */
vc_status osc_build_mesh(osc_parser *P, int32_t ni);
/* Their points (caller frees *out) and whether the mesh is convex;
 * *refused for a file vecino does not read. */
vc_status osc_mesh_points(osc_parser *P, int32_t ni, double **out, size_t *n,
                          int *convex, int *refused);

/* Their points and faces as read (each face a count, then indices;
 * caller frees both); *refused for a file vecino does not read. */
vc_status osc_mesh_read(osc_parser *P, int32_t ni, double **p, size_t *np,
                        int32_t **f, size_t *nf, int *refused);

/* The file a string value names, beside the model, read whole. */
vc_status osc_read_beside(osc_parser *P, const osc_node *nd, int32_t vi,
                          char **text, size_t *len);

/* ---- faces.c ---------------------------------------------------------- */

/* The mesh's *np points welded in place (*np becomes their count) and
 * its nf face ints (each face a count, then indices) rewritten as flat
 * convex faces over them, wound outward, into *out (caller frees).
 * *why: what makes the mesh no solid (not closed, not manifold), with
 * the ends of the edge at fault in bad; 0 when memory is short. */
int osc_mesh_faces(double *p, size_t *np, const int32_t *f, size_t nf,
                   int32_t **out, size_t *nout, const char **why,
                   double bad[6]);
/* Newell's normal (not unit) of the k points p[idx[j]] of a loop. */
void osc_newell(const double *p, const int32_t *idx, int32_t k, double n[3]);

/* ---- cells.c ---------------------------------------------------------- */

/* Those faces' solid as a union of convex cells; *big, and nothing
 * built, when it needs more than OSC_MAXCELLS half-spaces. */
vc_status osc_mesh_cells(osc_parser *P, const osc_node *nd, const double *p,
                         size_t np, const int32_t *f, size_t nf, vc_solid *out,
                         int *big);

/* ---- region.c ------------------------------------------------------- */

/* A 2D region: loops of points (x, y pairs, one loop after another).
 * What osc_region_bool() makes has the region on the left of each loop
 * and no loop crossing another. */
typedef struct osc_region {
	double *xy; size_t npt, xysize;
	int32_t *count; size_t countsize;
	int32_t nloops;
} osc_region;

enum { OSC_R_UNION, OSC_R_INTER, OSC_R_DIFF };

void osc_region_free(osc_region *r);
/* Appends a loop of n points; 0 when memory is short. */
int osc_region_add_loop(osc_region *r, const double *xy, int32_t n);
/* The union, intersection, or difference (the first less the others) of
 * nops regions, each filled even-odd, as the loops bounding it into *out
 * (zeroed first; the caller frees it).  1, or 0 when memory is short, -1
 * when the pieces of the outline do not close into loops. */
int osc_region_bool(const osc_region *ops, int32_t nops, int op, osc_region *out);

/* ---- offset.c ------------------------------------------------------- */

/* offset node ni of any 2D shape: the outline of the union of its
 * children (its own frame), offset as OpenSCAD's Clipper does it, as
 * the node's shape. */
vc_status osc_build_offset(osc_parser *P, int32_t ni);
/* offset's arguments: the signed distance, the join, and OpenSCAD's
 * fragments of a circle of that radius (for round joins). */
enum { OSC_J_ROUND, OSC_J_MITER, OSC_J_SQUARE };
vc_status osc_offset_args(osc_parser *P, const osc_node *nd, double *d,
                          int *join, int *n);
/* The largest squared distance a vertex of the outline of node ni's
 * children (its own frame) moves when scaled by s[0], s[1] about the
 * origin, quietly; *known false when the outline is not measured (text,
 * imports, projections). */
vc_status osc_outline_reach(osc_parser *P, int32_t ni, const double s[2],
                            double *d2, int *known);
/* How many of Clipper's steps make a whole turn of a round join of
 * radius d > 0 whose circle OpenSCAD gives n fragments. */
double osc_round_steps(int n, double d);

/* ---- dxf.c ------------------------------------------------------------ */

/* Whether the import node reads a DXF outline (a 2D shape). */
int osc_import_2d(const osc_parser *P, const osc_node *nd);
/* That outline as the node's shape. */
vc_status osc_build_dxf(osc_parser *P, const osc_node *nd);
/* n segments (x0 y0 x1 y1 each) chained into closed loops by their
 * shared ends, an open chain closed: *xy and *count (caller frees), as
 * osc_loops_shape() takes them.  0 when memory is short. */
int osc_chain_segments(const double *s, size_t n, double **xy,
                       int32_t **count, int32_t *nloops);

/* ---- surface.c -------------------------------------------------------- */

/* surface()'s height map as OpenSCAD meshes it: points and faces as
 * osc_mesh_read() gives them (caller frees); a grid too big is refused
 * (nothing returned). */
vc_status osc_surface_mesh(osc_parser *P, int32_t ni, double **p, size_t *np,
                           int32_t **f, size_t *nf);

/* ---- project.c -------------------------------------------------------- */

/* projection(cut) of meshes and cubes: the section or the shadow on
 * z = 0 as the node's shape; other subtrees are refused. */
vc_status osc_build_projection(osc_parser *P, int32_t ni);

/* ---- text.c ----------------------------------------------------------- */

/* text(): its glyphs' loops (caller frees; count[k] points each, group[k]
 * the glyph, filled even-odd within it), and those as the node's shape. */
vc_status osc_text_loops(osc_parser *P, int32_t ni, double **xy,
                         int32_t **count, int32_t **group, size_t *nloop);
vc_status osc_build_text(osc_parser *P, int32_t ni);
/* The fonts the parse loaded, closed. */
void osc_text_free(osc_parser *P);

/* ---- hull.c ----------------------------------------------------------- */

/* hull, minkowski, offset: built from their subtree's leaves at once. */
vc_status osc_build_hull(osc_parser *P, int32_t ni);

/* ---- frame.c ---------------------------------------------------------- */

void osc_box_empty(osc_box *b);
void osc_box_union(osc_box *b, const osc_box *c);
void osc_box_intersect(osc_box *b, const osc_box *c);
/* r = a b for row-major 3x4 affine maps (r may not alias). */
void osc_mat_mul(double r[12], const double a[12], const double b[12]);
/* The world matrix of the node being built. */
const double *osc_world(const osc_parser *P);
/* Pushes a node's matrix m and the world matrix w of its children on
 * P->xf (24 doubles); its end pops them. */
vc_status osc_push_xf(osc_parser *P, const double m[12], const double w[12]);
/* The local box lo..hi carried to the world, corner by corner. */
void osc_frame_box(const osc_parser *P, const double lo[3],
                   const double hi[3], osc_box *b);
/* Adds to P->frame what OpenSCAD frames of the built model. */
vc_status osc_frame_model(osc_parser *P);
/* OpenSCAD's preview camera for P->frame. */
vc_status osc_camera(osc_parser *P);

#endif
