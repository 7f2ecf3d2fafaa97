/*
 * frame.c - what OpenSCAD's preview frames: boxes, the world matrices
 * that carry them, the walk over the built tree that gathers the framed
 * box, and the default camera that looks at it.
 */
#include <math.h>
#include <string.h>

#include "osc.h"

/* ---- boxes and matrices -------------------------------------------------- */

void osc_box_empty(osc_box *b)
{
	for (int i = 0; i < 3; i++) {
		b->lo[i] = HUGE_VAL;
		b->hi[i] = -HUGE_VAL;
	}
}

static int box_valid(const osc_box *b)
{
	for (int i = 0; i < 3; i++)
		if (!(b->lo[i] <= b->hi[i]) || !isfinite(b->lo[i])
		    || !isfinite(b->hi[i]))
			return 0;
	return 1;
}

void osc_box_union(osc_box *b, const osc_box *c)
{
	for (int i = 0; i < 3; i++) {
		b->lo[i] = fmin(b->lo[i], c->lo[i]);
		b->hi[i] = fmax(b->hi[i], c->hi[i]);
	}
}

void osc_box_intersect(osc_box *b, const osc_box *c)
{
	for (int i = 0; i < 3; i++) {
		b->lo[i] = fmax(b->lo[i], c->lo[i]);
		b->hi[i] = fmin(b->hi[i], c->hi[i]);
	}
}

/* Whether the box holds a point (OpenSCAD's boxes touch when they share
 * a face, and then count as intersecting). */
static int box_some(const osc_box *b)
{
	return b->lo[0] <= b->hi[0] && b->lo[1] <= b->hi[1] && b->lo[2] <= b->hi[2];
}

/* r = a b for row-major 3x4 affine maps (r may not alias). */
void osc_mat_mul(double r[12], const double a[12], const double b[12])
{
	for (int i = 0; i < 3; i++) {
		for (int j = 0; j < 4; j++) {
			double v = j == 3 ? a[i * 4 + 3] : 0;
			for (int k = 0; k < 3; k++)
				v += a[i * 4 + k] * b[k * 4 + j];
			r[i * 4 + j] = v;
		}
	}
}

static void mat_point(double r[3], const double m[12], double x, double y,
                      double z)
{
	for (int i = 0; i < 3; i++)
		r[i] = m[i * 4] * x + m[i * 4 + 1] * y + m[i * 4 + 2] * z + m[i * 4 + 3];
}

/* The world matrix of the node being built. */
const double *osc_world(const osc_parser *P)
{
	return P->xf + 12 * (P->nxf - 1);
}

/* The local box lo..hi carried to the world by the matrix of the node
 * being built, corner by corner. */
void osc_frame_box(const osc_parser *P, const double lo[3],
                   const double hi[3], osc_box *b)
{
	osc_box_empty(b);
	for (int k = 0; k < 8; k++) {
		double p[3];
		mat_point(p, P->xf + 12 * (P->nxf - 1), k & 1 ? hi[0] : lo[0],
		          k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]);
		for (int i = 0; i < 3; i++) {
			b->lo[i] = fmin(b->lo[i], p[i]);
			b->hi[i] = fmax(b->hi[i], p[i]);
		}
	}
}

static int32_t model_kid(const osc_parser *P, int32_t ci)
{
	while (ci >= 0 && ((P->node[ci].mods & (MOD_DISABLE | MOD_BACKGROUND))
	                   || !(P->nstate[ci] & (NS_SOLID | NS_FLAT))))
		ci = P->node[ci].next;
	return ci;
}

static const osc_box box_all = {
	{ -HUGE_VAL, -HUGE_VAL, -HUGE_VAL }, { HUGE_VAL, HUGE_VAL, HUGE_VAL }
};

static int box_is_all(const osc_box *b)
{
	return memcmp(b, &box_all, sizeof *b) == 0;
}

/* Puts the visit of ni with ctx and odd on P->fwalk; false when memory is
 * short. */
static int visit_later(osc_parser *P, int32_t ni, const osc_box *ctx, int odd)
{
	if (!lex_grow((void **)&P->fwalk, &P->fwalksize, P->nfwalk + 1,
	              sizeof *P->fwalk))
		return 0;
	osc_visit *v = &P->fwalk[P->nfwalk++];
	v->ni = ni;
	v->odd = odd;
	v->ctx = *ctx;
	return 1;
}

/* One visit of the walk: adds to P->frame what OpenSCAD frames of the
 * built node ni: its primitives that are intersected, not subtracted
 * (odd: an odd number of difference right-hand sides above, from the root
 * of the walk), and whose box meets ctx, the box of what they are
 * intersected with in their product; a subtracted difference
 * p - (A - B) is (p - A) + (p * B), so B counts again.  The '%' parts,
 * and the '#' parts where the walk would not count them whole, are
 * walked once more as roots of their own.  The children's visits go on
 * P->fwalk, so the walk is one loop at any depth; the union of boxes it
 * makes does not depend on their order.  False when memory is short. */
static int visit(osc_parser *P, int32_t ni, const osc_box *ctx, int odd)
{
	const osc_node *nd = &P->node[ni];
	const int kind = osc_construct(nd);
	osc_box c;
	int ok = 1;
	if ((nd->mods & MOD_HIGHLIGHT) && (odd || !box_is_all(ctx))
	    && !(P->nstate[ni] & NS_ROOTED)) {
		P->nstate[ni] |= NS_ROOTED;
		ok = visit_later(P, ni, &box_all, 0);
	}
	for (int32_t ci = nd->child; ok && ci >= 0; ci = P->node[ci].next) {
		const unsigned m = P->node[ci].mods;
		if ((m & MOD_BACKGROUND) && !(m & MOD_DISABLE)
		    && (P->nstate[ci] & NS_SOLID) && !(P->nstate[ci] & NS_ROOTED)) {
			P->nstate[ci] |= NS_ROOTED;
			ok = visit_later(P, ci, &box_all, 0);
		}
	}
	if (!ok)
		return 0;
	switch (P->nstate[ni] & NS_SOLID ? kind : K_SPHERE) {  /* flat: a leaf */
	case K_SPHERE:
	case K_CUBE:
	case K_CYLINDER:
	case K_LINEAR_EXTRUDE:  /* leaves of OpenSCAD's CSG tree */
	case K_ROTATE_EXTRUDE:
	case K_HULL:
	case K_MINKOWSKI:
	case K_POLYHEDRON:
	case K_SURFACE:
	case K_IMPORT:
	case K_CIRCLE:          /* flat, outside an extrusion */
	case K_SQUARE:
	case K_POLYGON:
	case K_TEXT:
	case K_PROJECTION:
	case K_RENDER:          /* one mesh in OpenSCAD's preview: a leaf */
	case K_OFFSET:
		c = P->nbox[ni];
		osc_box_intersect(&c, ctx);
		if (!odd && box_some(&c))
			osc_box_union(&P->frame, &P->nbox[ni]);
		return 1;
	case K_INTERSECTION:
		c = *ctx;
		if (!odd)
			for (int32_t ci = model_kid(P, nd->child); ci >= 0;
			     ci = model_kid(P, P->node[ci].next))
				osc_box_intersect(&c, &P->nbox[ci]);
		if (!box_some(&c))
			return 1;
		for (int32_t ci = model_kid(P, nd->child); ok && ci >= 0;
		     ci = model_kid(P, P->node[ci].next))
			ok = visit_later(P, ci, &c, odd);
		return ok;
	case K_DIFFERENCE: {
		const int32_t first = model_kid(P, nd->child);
		if (first < 0)
			return 1;
		ok = visit_later(P, first, ctx, odd);
		c = *ctx;
		if (!odd)
			osc_box_intersect(&c, &P->nbox[first]);
		for (int32_t ci = model_kid(P, P->node[first].next); ok && ci >= 0;
		     ci = model_kid(P, P->node[ci].next))
			ok = visit_later(P, ci, &c, !odd);
		return ok;
	}
	default:  /* unions, and what moves or paints */
		for (int32_t ci = model_kid(P, nd->child); ok && ci >= 0;
		     ci = model_kid(P, P->node[ci].next))
			ok = visit_later(P, ci, ctx, odd);
		return ok;
	}
}

/* Adds to P->frame what OpenSCAD frames of the built model: the model,
 * and the '%' parts at the top.  The walk stops after 8 visits a node
 * (plus 100000): far more than any model needs, but it keeps nested '#'
 * parts in subtracted positions from making it quadratic. */
vc_status osc_frame_model(osc_parser *P)
{
	const int64_t most = 8 * (int64_t)P->nnode + 100000;
	int64_t visits = 0;
	for (int32_t ni = P->root >= 0 ? P->root : P->node[0].child; ni >= 0;
	     ni = P->root >= 0 ? -1 : P->node[ni].next) {
		if ((P->root < 0 && (P->node[ni].mods & MOD_DISABLE))
		    || !(P->nstate[ni] & (NS_SOLID | NS_FLAT)))
			continue;
		if (!visit_later(P, ni, &box_all, 0))
			return osc_no_memory(P);
		while (P->nfwalk > 0 && visits++ < most) {
			const osc_visit v = P->fwalk[--P->nfwalk];
			if (!visit(P, v.ni, &v.ctx, v.odd))
				return osc_no_memory(P);
		}
		P->nfwalk = 0;
	}
	return VC_OK;
}

/* OpenSCAD's preview camera after --viewall --autocenter (its viewport
 * rotation 55, 0, 25, fov 22.5): looking at the centre of the bounding
 * box from 35 degrees above the horizon and 25 degrees to the right of
 * the -y direction, z up, far enough for the box's circumscribed sphere
 * to fill the vertical field of view. */
vc_status osc_camera(osc_parser *P)
{
	const double deg = 3.14159265358979323846 / 180, fov = 22.5;
	double c[3], r = 0;
	if (box_valid(&P->frame)) {
		for (int i = 0; i < 3; i++) {
			double e = P->frame.hi[i] - P->frame.lo[i];
			c[i] = (P->frame.lo[i] + P->frame.hi[i]) / 2;
			r += e * e;
		}
		r = sqrt(r) / 2;
	}
	if (!(r > 0)) {  /* an empty intersection: vecino's envelope */
		vc_info info;
		vc_scene_info(P->scene, &info);
		memcpy(c, info.center, sizeof c);
		r = info.radius;
	}
	const double dir[3] = { sin(25 * deg) * cos(35 * deg),
	                        -cos(25 * deg) * cos(35 * deg), sin(35 * deg) };
	const double up[3] = { 0, 0, 1 };
	double dist = r / sin(fov / 2 * deg), eye[3];
	for (int i = 0; i < 3; i++)
		eye[i] = c[i] + dist * dir[i];
	return vc_set_camera(P->scene, eye, c, up, fov);
}/* ---- OpenSCAD's framing ------------------------------------------------
 *
 * OpenSCAD's preview frames the bounding box of the products of its
 * normalised CSG tree (intersections of primitives minus primitives): the
 * union of the boxes of each product's intersected, not subtracted,
 * primitives, after pruning the products whose parts' boxes are disjoint.
 * A primitive's box is that of its mesh in its own frame, carried to the
 * world by its matrix corner by corner; the mesh is what $fn, $fa and $fs
 * make of it, so these functions redo OpenSCAD's tessellation counts, for
 * the box only.  '#' and '%' parts are framed as models of their own.
 * The builder computes each node's box bottom-up as OpenSCAD's CSG nodes
 * do (a union's the union of its children's, an intersection's the
 * intersection, a difference's its first child's); frame_node() then
 * walks the tree top-down. */


