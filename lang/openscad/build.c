/*
 * build.c - the tree of calls evaluated into solids through the builder
 * of vecino.h: the primitives, multmatrix, color and the CSG operations,
 * each node's box kept for the framing (frame.c), and the model's
 * objects.  Inside '%' subtrees only the boxes are made.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

static const osc_params params_cube = { { "size", "center" }, 2 };
static const osc_params params_cylinder = {
	{ "h", "r1", "r2", "center", "r", "d", "d1", "d2" }, 4
};
static const osc_params params_multmatrix = { { "m" }, 1 };
static const osc_params params_color = { { "c", "alpha" }, 2 };
static vc_status cut_paint(osc_parser *P, int32_t ni);

static const osc_params params_render = { { "convexity" }, 1 };
static const osc_params params_none = { { NULL }, 0 };

/* Makes solid s (inside '%', only the box) the result. */
static void set_result(osc_parser *P, vc_solid s, const osc_box *b)
{
	P->has = 1;
	P->result = P->ghost ? NOTHING : s;
	P->resbox = *b;
}

static void set_nothing(osc_parser *P)
{
	P->has = 0;
	P->result = NOTHING;
	osc_box_empty(&P->resbox);
}

/* sphere(r = 1 | d): centred at the origin; d wins over r, as in
 * OpenSCAD. */
static NOINLINE vc_status build_sphere(osc_parser *P, const osc_node *nd)
{
	double r;
	vc_status st;
	if ((st = osc_get_radius(P, nd, &r)) != VC_OK)
		return st;
	/* OpenSCAD's mesh: (n + 1) / 2 rings of n vertices, ring i at the
	 * polar angle 180 (i + 0.5) / rings */
	int n;
	const int poly = osc_polygonal(P, nd, r, &n), rings = (n + 1) / 2;
	double ext[4], lo[3], hi[3];
	const double rr = r * osc_sin_deg(180 * (rings / 2 + 0.5) / rings);
	osc_circle_extremes(n, ext);
	lo[0] = rr * ext[0], hi[0] = rr * ext[1];
	lo[1] = rr * ext[2], hi[1] = rr * ext[3];
	hi[2] = r * osc_cos_deg(90.0 / rings), lo[2] = -hi[2];
	osc_box b;
	osc_frame_box(P, lo, hi, &b);
	vc_solid s = NOTHING;
	const double o[3] = { 0, 0, 0 };
	if (!P->ghost && poly)
		st = osc_poly_sphere(P, nd, r, n, &s);
	else if (!P->ghost && (st = vc_sphere(P->scene, o, r, &s)) != VC_OK)
		st = osc_relay(P, st, nd);
	if (st != VC_OK)
		return st;
	set_result(P, s, &b);
	return VC_OK;
}

/* cube(size = 1 | [x, y, z], center = false): [0, size] on each axis, or
 * centred at the origin. */
NOINLINE vc_status osc_cube_args(osc_parser *P, const osc_node *nd,
                                 double lo[3], double hi[3])
{
	int32_t v[OSC_MAXPARAM];
	double size[3] = { 1, 1, 1 };
	int center = 0;
	vc_status st;
	if ((st = osc_bind(P, nd, &params_cube, v)) != VC_OK
	    || (st = osc_get_bool(P, nd, "center", v[1], &center)) != VC_OK)
		return st;
	if ((st = osc_get_sizes(P, nd, v[0], 3, size,
	                        "'size' must be a number or [x, y, z]")) != VC_OK)
		return st;
	if (!(size[0] > 0 && size[1] > 0 && size[2] > 0))
		return osc_error(P, VC_ERR_RANGE, nd->line, nd->col,
		                 "cube: size must be > 0 on every axis");
	for (int i = 0; i < 3; i++) {
		lo[i] = center ? -size[i] / 2 : 0;
		hi[i] = center ? size[i] / 2 : size[i];
	}
	return VC_OK;
}

static NOINLINE vc_status build_cube(osc_parser *P, const osc_node *nd)
{
	double lo[3], hi[3];
	vc_status st;
	if ((st = osc_cube_args(P, nd, lo, hi)) != VC_OK)
		return st;
	osc_box b;
	osc_frame_box(P, lo, hi, &b);
	vc_solid s = NOTHING;
	if (!P->ghost && (st = vc_box(P->scene, lo, hi, &s)) != VC_OK)
		return osc_relay(P, st, nd);
	set_result(P, s, &b);
	return VC_OK;
}

/* cylinder(h = 1, r1 = 1, r2 = 1, center = false, r, d, d1, d2): along z
 * from 0 to h, or centred; r sets both radii, r1 and r2 win over it, and
 * each diameter wins over its radius, as in OpenSCAD.  Unequal radii make
 * a cone; one of them may be 0. */
NOINLINE vc_status osc_cylinder_args(osc_parser *P, const osc_node *nd,
                                     double *z0, double *z1, double *pr1,
                                     double *pr2)
{
	int32_t v[OSC_MAXPARAM];
	double h = 1, r1 = 1, r2 = 1, r = 1, d = 2, d1 = 2, d2 = 2;
	int center = 0;
	vc_status st;
	if ((st = osc_bind(P, nd, &params_cylinder, v)) != VC_OK
	    || (st = osc_get_number(P, nd, "h", v[0], &h)) != VC_OK
	    || (st = osc_get_number(P, nd, "r1", v[1], &r1)) != VC_OK
	    || (st = osc_get_number(P, nd, "r2", v[2], &r2)) != VC_OK
	    || (st = osc_get_bool(P, nd, "center", v[3], &center)) != VC_OK
	    || (st = osc_get_number(P, nd, "r", v[4], &r)) != VC_OK
	    || (st = osc_get_number(P, nd, "d", v[5], &d)) != VC_OK
	    || (st = osc_get_number(P, nd, "d1", v[6], &d1)) != VC_OK
	    || (st = osc_get_number(P, nd, "d2", v[7], &d2)) != VC_OK)
		return st;
	if (v[5] >= 0)
		r = d / 2;
	if (v[4] >= 0 || v[5] >= 0) {
		if (v[1] < 0)
			r1 = r;
		if (v[2] < 0)
			r2 = r;
	}
	if (v[6] >= 0)
		r1 = d1 / 2;
	if (v[7] >= 0)
		r2 = d2 / 2;
	if (!(h > 0))
		return osc_error(P, VC_ERR_RANGE, nd->line, nd->col,
		                 "cylinder: height must be > 0");
	if (!(r1 >= 0 && r2 >= 0) || (r1 == 0 && r2 == 0))
		return osc_error(P, VC_ERR_RANGE, nd->line, nd->col,
		                 "cylinder: radii must be >= 0 and not both 0");
	*z0 = center ? -h / 2 : 0;
	*z1 = center ? h / 2 : h;
	*pr1 = r1, *pr2 = r2;
	return VC_OK;
}

static NOINLINE vc_status build_cylinder(osc_parser *P, const osc_node *nd)
{
	double z0, z1, r1, r2;
	vc_status st;
	if ((st = osc_cylinder_args(P, nd, &z0, &z1, &r1, &r2)) != VC_OK)
		return st;
	double from[3] = { 0, 0, z0 }, to[3] = { 0, 0, z1 };
	/* OpenSCAD's mesh: two circles of n vertices, n from the larger
	 * radius */
	const double rmax = fmax(r1, r2);
	double ext[4], lo[3], hi[3];
	int n;
	const int poly = osc_polygonal(P, nd, rmax, &n);
	osc_circle_extremes(n, ext);
	lo[0] = rmax * ext[0], hi[0] = rmax * ext[1];
	lo[1] = rmax * ext[2], hi[1] = rmax * ext[3];
	lo[2] = from[2], hi[2] = to[2];
	osc_box b;
	osc_frame_box(P, lo, hi, &b);
	vc_solid s = NOTHING;
	if (!P->ghost && poly) {
		/* OpenSCAD's prism, frustum or pyramid of n sides */
		double *unit = malloc(2 * (size_t)n * sizeof *unit);
		if (!unit)
			return osc_no_memory(P);
		osc_circle_points(n, unit);
		st = osc_prism(P, nd, unit, n, from[2], to[2], r1, r2, &s);
		free(unit);
		if (st != VC_OK)
			return st;
	} else if (!P->ghost) {
		st = r1 == r2 ? vc_cylinder(P->scene, from, to, r1, &s)
		              : vc_cone(P->scene, from, to, r1, r2, &s);
		if (st != VC_OK)
			return osc_relay(P, st, nd);
	}
	set_result(P, s, &b);
	return VC_OK;
}

/* multmatrix(m): m is 4x4 row-major, [0, 0, 0, 1] last, applied to column
 * vectors (p' = M p), which is vc_transform's 3x4 convention with the last
 * row dropped.  Without m, the identity. */
NOINLINE vc_status osc_get_matrix(osc_parser *P, const osc_node *nd,
                                  double m[12])
{
	int32_t v[OSC_MAXPARAM];
	vc_status st;
	static const double id[12] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
	memcpy(m, id, sizeof id);
	if ((st = osc_bind(P, nd, &params_multmatrix, v)) != VC_OK || v[0] < 0)
		return st;
	const osc_value *mv = &P->val[v[0]];
	int ok = mv->kind == V_VECTOR && (mv->n == 3 || mv->n == 4);
	int32_t row = ok ? mv->first : -1;
	for (int i = 0; i < 3 && ok; i++, row = P->val[row].next)
		ok = osc_get_numbers(P, row, 4, m + 4 * i);
	if (!ok)
		return osc_bad_value(P, VC_ERR_SYNTAX, v[0], nd,
		                     "'m' must be a 4x4 matrix of finite numbers");
	double last[4];
	if (row >= 0 && !(osc_get_numbers(P, row, 4, last) && last[0] == 0
	                  && last[1] == 0 && last[2] == 0 && last[3] == 1))
		return osc_bad_value(P, VC_ERR_RANGE, row, nd,
		                     "the last row must be [0, 0, 0, 1]");
	return VC_OK;
}

/* sRGB (OpenSCAD's colours go to the screen unchanged) to linear. */
static double srgb_to_linear(double c)
{
	c = c < 0 ? 0 : c > 1 ? 1 : c;
	return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

/* color(c = [r, g, b, a], alpha): the linear albedo of the paint in
 * lin, and *paint 0 for no paint: no c, or the [-1, -1, -1] that OpenSCAD
 * writes for a colour name it does not know.  Alpha is ignored; the
 * components are clamped to [0, 1] as on OpenSCAD's screen. */
static NOINLINE vc_status get_color(osc_parser *P, const osc_node *nd,
                                    double lin[3], int *paint)
{
	int32_t v[OSC_MAXPARAM];
	double c[4] = { 0, 0, 0, 1 }, alpha = 1;
	vc_status st;
	*paint = 0;
	if ((st = osc_bind(P, nd, &params_color, v)) != VC_OK
	    || (st = osc_get_number(P, nd, "alpha", v[1], &alpha)) != VC_OK
	    || v[0] < 0)
		return st;
	if (P->val[v[0]].kind == V_STRING)
		return osc_bad_value(P, VC_ERR_SYNTAX, v[0], nd,
		                     "colour names are not supported, only [r, g, b, a]");
	if (!osc_get_numbers(P, v[0], 3, c) && !osc_get_numbers(P, v[0], 4, c))
		return osc_bad_value(P, VC_ERR_SYNTAX, v[0], nd,
		                     "'c' must be [r, g, b] or [r, g, b, a]");
	if (c[0] < 0 && c[1] < 0 && c[2] < 0)
		return VC_OK;
	for (int i = 0; i < 3; i++)
		lin[i] = srgb_to_linear(c[i]);
	*paint = 1;
	return VC_OK;
}

static NOINLINE vc_status push_kid(osc_parser *P, vc_solid s, const osc_box *b)
{
	size_t size = P->kidsize;
	if (!lex_grow((void **)&P->kid, &size, P->nkid + 1, sizeof *P->kid))
		return osc_no_memory(P);
	size = P->kidsize;
	if (!lex_grow((void **)&P->kidbox, &size, P->nkid + 1, sizeof *P->kidbox))
		return osc_no_memory(P);
	P->kidsize = size;
	P->kid[P->nkid] = s;
	P->kidbox[P->nkid] = *b;
	P->nkid++;
	return VC_OK;
}

/* Combines the kids P->kid[base ..] with op into P->result (nothing when
 * there are none) and drops them. */
static NOINLINE vc_status combine(osc_parser *P, const osc_node *nd, vc_op op,
                                  size_t base)
{
	const size_t n = P->nkid - base;
	vc_status st;
	if (n == 0) {
		set_nothing(P);
		return VC_OK;
	}
	osc_box b = P->kidbox[base];
	for (size_t i = base + 1; i < P->nkid; i++) {
		if (op == VC_UNION)
			osc_box_union(&b, &P->kidbox[i]);
		else if (op == VC_INTERSECTION)
			osc_box_intersect(&b, &P->kidbox[i]);
	}
	vc_solid s = P->kid[base];
	if (!P->ghost && n > 1
	    && (st = vc_csg_n(P->scene, op, P->kid + base, n, &s)) != VC_OK)
		return osc_relay(P, st, nd);
	P->nkid = base;
	set_result(P, s, &b);
	return VC_OK;
}

vc_status osc_push_xf(osc_parser *P, const double m[12], const double w[12])
{
	size_t size = P->xfsize;
	if (!lex_grow((void **)&P->xf, &size, 12 * (P->nxf + 2), sizeof *P->xf))
		return osc_no_memory(P);
	P->xfsize = size;
	memcpy(P->xf + 12 * P->nxf, m, 12 * sizeof *m);
	memcpy(P->xf + 12 * (P->nxf + 1), w, 12 * sizeof *w);
	P->nxf += 2;
	return VC_OK;
}

/* multmatrix, before its children: its matrix m and the world matrix of
 * its children pushed on P->xf, 24 doubles (m, then the world's). */
static NOINLINE vc_status multmatrix_begin(osc_parser *P, const osc_node *nd)
{
	double m[12], w[12];
	vc_status st;
	if ((st = osc_get_matrix(P, nd, m)) != VC_OK)
		return st;
	osc_mat_mul(w, osc_world(P), m);
	return osc_push_xf(P, m, w);
}

/* multmatrix, after its children: pops the matrices and moves the
 * result. */
static NOINLINE vc_status multmatrix_end(osc_parser *P, const osc_node *nd)
{
	P->nxf -= 2;
	const double *m = P->xf + 12 * P->nxf;
	vc_status st;
	if (!P->has || P->ghost || P->ext.ni >= 0  /* moved its points */
	    || (st = vc_transform(P->scene, P->result, m, &P->result)) == VC_OK)
		return VC_OK;
	/* the builder refuses a finite matrix only as singular: the solid is
	 * flattened to nothing, and OpenSCAD drops it with a warning too;
	 * anything else (memory) keeps its own message */
	if (st != VC_ERR_RANGE)
		return osc_relay(P, st, nd);
	osc_warn(P, nd->line, nd->col,
	         "multmatrix: the matrix is singular: its solid is flattened "
	         "to nothing and left out");
	vc_scene_fail(P->scene, VC_OK, NULL, 0, 0, NULL);
	P->flat = 1;
	P->flatbox = P->resbox;  /* the box carried flat, as OpenSCAD frames it */
	set_nothing(P);
	return VC_OK;
}

/* A material of albedo lin, ambient and diffuse 1, with the options'
 * optics if any. */
static vc_status new_material(osc_parser *P, const double lin[3],
                              vc_material *out)
{
	vc_status st = vc_material_new(P->scene, lin, 1, 1, out);
	if (st == VC_OK && P->opt.optics)
		st = vc_material_optics(P->scene, *out, P->opt.optics);
	return st;
}

/* color, before its children: when it paints, the material in P->paint
 * and P->painter = ni.  OpenSCAD's outermost colour wins: inside a
 * painting color(), the others are plain unions, so one material is
 * pending at a time. */
static NOINLINE vc_status color_begin(osc_parser *P, int32_t ni)
{
	const osc_node *nd = &P->node[ni];
	double lin[3];
	int paint;
	vc_status st;
	if ((st = get_color(P, nd, lin, &paint)) != VC_OK)
		return st;
	if (!paint || P->painter >= 0 || P->ghost)
		return VC_OK;
	if ((st = new_material(P, lin, &P->paint)) != VC_OK)
		return osc_relay(P, st, nd);
	P->painter = ni;
	return VC_OK;
}

/* color, after its children: paints the result if it is the painter. */
static NOINLINE vc_status color_end(osc_parser *P, int32_t ni)
{
	vc_status st;
	if (P->painter != ni)
		return VC_OK;
	P->painter = -1;
	if (P->has && (st = vc_paint(P->scene, P->result, P->paint,
	                             &P->result)) != VC_OK)
		return osc_relay(P, st, &P->node[ni]);
	return VC_OK;
}

static NOINLINE vc_status no_children(osc_parser *P, const osc_node *nd)
{
	const osc_node *c = &P->node[nd->child];
	return osc_error(P, VC_ERR_SYNTAX, c->line, c->col,
	                 NAMEF ": unexpected children", NAMEA(nd));
}

static NOINLINE vc_status bind_none(osc_parser *P, const osc_node *nd)
{
	int32_t v[OSC_MAXPARAM];
	return osc_bind(P, nd, &params_none, v);
}

static vc_status build_node(osc_parser *P, int32_t ni, int bg);

/* rotate_extrude ni, begun: its children measured first, as '%' parts
 * are (boxes only, no messages), since OpenSCAD's fragments of the
 * revolution follow from the whole profile's extent. */
static NOINLINE vc_status measure_profile(osc_parser *P, int32_t ni,
                                          int *refused)
{
	osc_box b;
	osc_box_empty(&b);
	for (int32_t ci = P->node[ni].child; ci >= 0; ci = P->node[ci].next) {
		if (P->node[ci].mods & (MOD_DISABLE | MOD_BACKGROUND))
			continue;
		vc_status st = build_node(P, ci, 1);
		if (st != VC_OK)
			return st;
		if (P->nstate[ci] & NS_SOLID)
			osc_box_union(&b, &P->nbox[ci]);
	}
	return osc_revolve_measured(P, ni, &b, refused);
}

/* Starts node ni: a primitive is built at once (*open 0); a node with
 * children gets its frame on P->bframe (*open 1), and what must happen
 * before its children does (its matrix, its paint).  Inside '%'
 * (P->ghost) a construct vecino does not support counts as the union of
 * its children, for the box. */
static NOINLINE vc_status enter(osc_parser *P, int32_t ni, int *open)
{
	const osc_node *nd = &P->node[ni];
	const int kind = osc_construct(nd);
	int32_t v[OSC_MAXPARAM];
	vc_op op = VC_UNION;
	vc_status st = VC_OK;
	*open = 0;
	if (kind == K_OTHER && !P->ghost) {
		set_nothing(P);
		return osc_refuse(P, ni, NULL);
	}
	const int dxf = kind == K_IMPORT && osc_import_2d(P, nd);
	const int solid = kind == K_SPHERE || kind == K_CUBE || kind == K_CYLINDER
	                  || kind == K_POLYHEDRON || kind == K_SURFACE
	                  || (kind == K_IMPORT && !dxf);
	const int shape = kind == K_CIRCLE || kind == K_SQUARE || kind == K_POLYGON
	                  || kind == K_TEXT || dxf;
	if ((solid || shape) && nd->child >= 0)
		return no_children(P, nd);
	if (solid && P->ext.ni >= 0)
		return osc_error(P, VC_ERR_SYNTAX, nd->line, nd->col,
		                 NAMEF ": a 3D object inside %s", NAMEA(nd),
		                 P->ext.kind == K_LINEAR_EXTRUDE ? "linear_extrude"
		                                                 : "rotate_extrude");
	if ((shape || kind == K_OFFSET || kind == K_PROJECTION) && P->ext.ni < 0)
		return osc_build_flat(P, ni);
	if ((kind == K_UNION || kind == K_DIFFERENCE || kind == K_INTERSECTION)
	    && P->ext.ni >= 0 && P->ext.kind == K_LINEAR_EXTRUDE && !P->ghost
	    && (P->ext.twist != 0 || P->ext.f1 != P->ext.g1)) {
		/* OpenSCAD meshes the boolean's outline, with a vertex where
		 * two sides cross, and a twist or an uneven scale bends each
		 * side's quads: from the outline where vecino traces it */
		const double one[2] = { 1, 1 };
		double d2;
		int known;
		if ((st = bind_none(P, nd)) != VC_OK
		    || (st = osc_outline_reach(P, ni, one, &d2, &known)) != VC_OK)
			return st;
		if (known)
			return osc_build_offset(P, ni);
	}
	switch (kind) {
	case K_SPHERE:     return build_sphere(P, nd);
	case K_CUBE:       return build_cube(P, nd);
	case K_CYLINDER:   return build_cylinder(P, nd);
	case K_CIRCLE:
	case K_SQUARE:
	case K_POLYGON:
	case K_TEXT:       return osc_build_shape(P, ni);
	case K_PROJECTION: return osc_build_projection(P, ni);
	case K_HULL:
	case K_MINKOWSKI:
	case K_OFFSET:     return osc_build_hull(P, ni);
	case K_POLYHEDRON:
	case K_SURFACE:    return osc_build_mesh(P, ni);
	case K_IMPORT:     return dxf ? osc_build_shape(P, ni) : osc_build_mesh(P, ni);
	case K_LINEAR_EXTRUDE:
	case K_ROTATE_EXTRUDE: {
		int refused;
		if ((st = osc_extrude_begin(P, ni, &refused)) == VC_OK && !refused
		    && kind == K_ROTATE_EXTRUDE && !P->ghost)
			st = measure_profile(P, ni, &refused);
		if (st != VC_OK || refused) {
			set_nothing(P);
			return st;
		}
		break;
	}
	case K_MULTMATRIX: st = multmatrix_begin(P, nd); break;
	case K_COLOR:      st = color_begin(P, ni); break;
	case K_RENDER:
		st = osc_bind(P, nd, &params_render, v);
		break;
	case K_UNION:
	case K_DIFFERENCE:
	case K_INTERSECTION:
		st = bind_none(P, nd);
		op = kind == K_UNION ? VC_UNION
		                             : kind == K_DIFFERENCE ? VC_DIFFERENCE : VC_INTERSECTION;
		break;
	default:  /* unsupported, inside '%' */
		break;
	}
	if (st != VC_OK)
		return st;
	if (!lex_grow((void **)&P->bframe, &P->bframesize, P->nbframe + 1,
	              sizeof *P->bframe))
		return osc_no_memory(P);
	osc_bframe f = { ni, nd->child, P->nkid, op, 1, 0 };
	P->bframe[P->nbframe++] = f;
	*open = 1;
	return VC_OK;
}

/* Node ni, built to nothing: NS_FLAT when it was flattened by its own
 * matrix, or when children of it were, with the union of their boxes
 * (what OpenSCAD's preview frames of them). */
static void flat_state(osc_parser *P, int32_t ni)
{
	if (P->flat) {
		P->flat = 0;
		P->nstate[ni] = NS_FLAT;
		P->nbox[ni] = P->flatbox;
		return;
	}
	osc_box b;
	osc_box_empty(&b);
	int any = 0;
	for (int32_t ci = P->node[ni].child; ci >= 0; ci = P->node[ci].next)
		if ((P->nstate[ci] & NS_FLAT) && !(P->node[ci].mods & (MOD_DISABLE | MOD_BACKGROUND))) {
			osc_box_union(&b, &P->nbox[ci]);
			any = 1;
		}
	if (any) {
		P->nstate[ni] = NS_FLAT;
		P->nbox[ni] = b;
	}
}

/* Ends the node of the innermost frame, whose children are built: they
 * are combined into P->result, then what must happen after them does
 * (the move, the paint).  Pops the frame. */
static NOINLINE vc_status leave(osc_parser *P)
{
	const osc_bframe f = P->bframe[--P->nbframe];
	const osc_node *nd = &P->node[f.ni];
	vc_status st;
	if (f.empty)
		P->nkid = f.base;
	if ((st = combine(P, nd, f.op, f.base)) != VC_OK)
		return st;
	switch (osc_construct(nd)) {
	case K_MULTMATRIX: return multmatrix_end(P, nd);
	case K_COLOR:      return color_end(P, f.ni);
	case K_LINEAR_EXTRUDE:
	case K_ROTATE_EXTRUDE: return osc_extrude_end(P, f.ni);
	default:           return VC_OK;
	}
}

/* A '%' part begins at node ni: measured for the framing only, and the
 * place to come back to if it fails. */
static NOINLINE vc_status ghost_begin(osc_parser *P, int32_t ni)
{
	if (!lex_grow((void **)&P->bmark, &P->bmarksize, P->nbmark + 1,
	              sizeof *P->bmark))
		return osc_no_memory(P);
	osc_bmark m = { ni, P->nbframe, P->nkid, P->nxf, P->ext };
	P->bmark[P->nbmark++] = m;
	P->ghost++;
	return VC_OK;
}

/* The innermost '%' part ends with st: a part that fails to measure (a
 * bad argument) is left out of the framing, and whatever its subtree
 * left open is dropped; only a shortage of memory goes on. */
static vc_status ghost_end(osc_parser *P, vc_status st)
{
	const osc_bmark m = P->bmark[--P->nbmark];
	P->ghost--;
	if (st == VC_OK)
		return VC_OK;
	if (st == VC_ERR_NOMEM)
		return st;
	P->nstate[m.ni] = 0;  /* not framed */
	P->nbframe = m.nbframe;
	P->nkid = m.nkid;
	P->nxf = m.nxf;
	P->ext = m.ext;
	return VC_OK;
}

/* The next child of the innermost frame's node that is part of the
 * tree ('*' children are not), or -1. */
static int32_t next_child(osc_parser *P)
{
	osc_bframe *f = &P->bframe[P->nbframe - 1];
	while (f->ci >= 0 && (P->node[f->ci].mods & MOD_DISABLE))
		f->ci = P->node[f->ci].next;
	const int32_t ci = f->ci;
	if (ci >= 0)
		f->ci = P->node[ci].next;
	return ci;
}

/* Node ni and everything under it, into P->result and P->resbox, or when
 * bg (a '%' part) only measured.  A child that is nothing is the empty
 * set, as in OpenSCAD: a union leaves it out, a difference whose first
 * child it is and an intersection holding it are nothing; so is a node
 * without children.  '%' children are measured only and '*' children
 * are not in the tree at all.
 *
 * One loop for any nesting: the nodes whose children are being built
 * wait on P->bframe, their built children on P->kid and the '%' parts
 * on P->bmark, so the C stack is the same at every depth. */
static vc_status build_node(osc_parser *P, int32_t ni, int bg)
{
	const size_t base = P->nbframe;
	int32_t cur = ni;
	vc_status st;
	for (;;) {
		/* start node cur */
		int open;
		if (bg && (st = ghost_begin(P, cur)) != VC_OK)
			return st;
		st = enter(P, cur, &open);
		if (st == VC_OK && open) {
			const int32_t ci = next_child(P);
			if (ci >= 0) {
				cur = ci;
				bg = (P->node[ci].mods & MOD_BACKGROUND) != 0;
				continue;
			}
			st = leave(P);  /* no children */
		}
		/* cur is done with st; so may be its parents */
		for (;;) {
			int measured = 0;
			if (st == VC_OK) {
				P->nstate[cur] = P->has ? NS_SOLID : 0;
				P->nbox[cur] = P->resbox;
				if (!P->has)
					flat_state(P, cur);
			}
			if (P->nbmark > 0
			    && (st != VC_OK || (P->bmark[P->nbmark - 1].ni == cur
			                        && P->bmark[P->nbmark - 1].nbframe
			                           == P->nbframe))) {
				/* the end of a '%' part, or a failure inside one */
				cur = P->bmark[P->nbmark - 1].ni;
				st = ghost_end(P, st);
				measured = 1;
			}
			if (st != VC_OK)
				return st;
			if (P->nbframe == base)
				return VC_OK;
			osc_bframe *f = &P->bframe[P->nbframe - 1];
			if (!measured) {
				if (!P->has && (f->op == VC_INTERSECTION
				                || (f->op == VC_DIFFERENCE && f->first)))
					f->empty = 1;
				if (P->has && f->op == VC_DIFFERENCE && !f->first
				    && (st = cut_paint(P, cur)) != VC_OK)
					return st;
				f->first = 0;
				if (P->has
				    && (st = push_kid(P, P->result, &P->resbox)) != VC_OK)
					return st;
			}
			const int32_t ci = next_child(P);
			if (ci >= 0) {
				cur = ci;
				bg = (P->node[ci].mods & MOD_BACKGROUND) != 0;
				break;
			}
			cur = P->bframe[P->nbframe - 1].ni;
			st = leave(P);
		}
	}
}

/* OpenSCAD's preview colours (its Cornfield scheme), sRGB: what no
 * color() paints, what a difference cuts, the background. */
static const double look_rgb[3][3] = {
	{ 0xf9 / 255.0, 0xd7 / 255.0, 0x2c / 255.0 },
	{ 0x9d / 255.0, 0xcb / 255.0, 0x51 / 255.0 },
	{ 0xff / 255.0, 0xff / 255.0, 0xe5 / 255.0 },
};

/* --look openscad: the two materials and the background. */
static vc_status look_begin(osc_parser *P)
{
	double lin[3][3];
	vc_status st;
	P->look[0] = P->look[1] = VC_NO_MATERIAL;
	if (P->opt.look != VC_LOOK_OPENSCAD) {
		/* optics for the default grey need a material of its own */
		static const double grey[3] = { 0.8, 0.8, 0.8 };
		if (P->opt.optics && (st = new_material(P, grey, &P->look[0])) != VC_OK)
			return osc_relay(P, st, NULL);
		return VC_OK;
	}
	for (int k = 0; k < 3; k++)
		for (int i = 0; i < 3; i++)
			lin[k][i] = srgb_to_linear(look_rgb[k][i]);
	if ((st = new_material(P, lin[0], &P->look[0])) != VC_OK
	    || (st = new_material(P, lin[1], &P->look[1])) != VC_OK
	    || (st = vc_set_background(P->scene, lin[2])) != VC_OK)
		return osc_relay(P, st, NULL);
	return VC_OK;
}

/* A solid a 3D difference subtracts (node ni, just built), painted with
 * OpenSCAD's cut-face colour under --look openscad: the faces it cuts
 * show in it, as in OpenSCAD's preview. */
static vc_status cut_paint(osc_parser *P, int32_t ni)
{
	vc_status st;
	if (P->look[1] == VC_NO_MATERIAL || P->ghost || P->ext.ni >= 0)
		return VC_OK;
	if ((st = vc_paint(P->scene, P->result, P->look[1], &P->result)) != VC_OK)
		return osc_relay(P, st, &P->node[ni]);
	return VC_OK;
}

/* The model's solids as objects, in the order written: the '!' node, or
 * else every top-level node that is not '%' or '*'. */
vc_status osc_build_model(osc_parser *P)
{
	static const double id[12] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
	vc_status st;
	if ((st = look_begin(P)) != VC_OK)
		return st;
	if (!lex_grow((void **)&P->xf, &P->xfsize, 12, sizeof *P->xf))
		return osc_no_memory(P);
	memcpy(P->xf, id, sizeof id);
	P->nxf = 1;
	osc_box_empty(&P->frame);
	P->nbox = malloc(P->nnode * sizeof *P->nbox);
	P->nstate = calloc(P->nnode, sizeof *P->nstate);
	if (!P->nbox || !P->nstate)
		return osc_no_memory(P);
	for (int32_t ni = P->root >= 0 ? P->root : P->node[0].child; ni >= 0;
	     ni = P->root >= 0 ? -1 : P->node[ni].next) {
		const unsigned mods = P->root >= 0 ? 0 : P->node[ni].mods;
		if (mods & MOD_DISABLE)
			continue;
		if ((st = build_node(P, ni, (mods & MOD_BACKGROUND) != 0)) != VC_OK)
			return st;
		if ((mods & MOD_BACKGROUND) || !P->has)
			continue;
		if ((st = vc_object(P->scene, P->result, P->look[0])) != VC_OK)
			return osc_relay(P, st, &P->node[ni]);
		P->objects++;
	}
	if ((st = osc_refusals(P)) != VC_OK)
		return st;
	if (P->objects == 0)
		return osc_error(P, VC_ERR_SYNTAX, P->t.line, P->t.col,
		                 "model has no solids");
	return osc_frame_model(P);
}
