/*
 * extrude.c - linear_extrude and rotate_extrude: their arguments, the
 * frame their 2D children are built in, and the solid each convex
 * polygon or disc of those children sweeps.
 *
 * A linear extrusion scaled by s about the z axis sweeps each side of a
 * polygon into a plane (the side at the bottom and the same side scaled
 * at the top are parallel), so a convex polygon makes a prism or a
 * frustum of planes and a disc a cylinder or a cone, sheared when it is
 * off the axis.  A revolution sweeps each side of a convex profile into
 * a cone, a cylinder or a plane: the profile is the intersection of its
 * sides' half-planes, and its revolution the intersection of their
 * revolutions, each made finite inside the cylinder that bounds the
 * profile.  A twist makes ruled surfaces, approximated as OpenSCAD
 * approximates them, by slices (twist.c).  So does a scale that differs
 * between x and y: a side not along x or y then sweeps a quad that is
 * not flat, which OpenSCAD splits into triangles slice by slice; those
 * slices are built as a twist's are, exactly.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

static const osc_params params_linear = {
	{ "height", "center", "convexity", "twist", "slices", "scale", "v" }, 1
};
static const osc_params params_rotate = { { "angle", "convexity" }, 0 };

/* linear_extrude(height = 100, center, convexity, twist, slices, scale =
 * 1 | [x, y]) or rotate_extrude(angle = 360, convexity): P->ext, and the
 * frame of its children.  *refused when the arguments ask for what
 * vecino cannot build exactly (the node is then nothing). */
vc_status osc_extrude_begin(osc_parser *P, int32_t ni, int *refused)
{
	static const double id[12] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
	const osc_node *nd = &P->node[ni];
	const int kind = osc_construct(nd);
	int32_t v[OSC_MAXPARAM];
	vc_status st;
	*refused = 0;
	if (P->ext.ni >= 0)
		return osc_error(P, VC_ERR_SYNTAX, nd->line, nd->col,
		                 NAMEF ": a 3D object inside %s", NAMEA(nd),
		                 P->ext.kind == K_LINEAR_EXTRUDE ? "linear_extrude"
		                                                 : "rotate_extrude");
	osc_extrude e = { ni, kind, 0, 100, 1, 1, 1, 360, 0, 1, 0, 0, 0 };
	if (kind == K_LINEAR_EXTRUDE) {
		double h = 100, twist = 0, slices = 1, scale[2] = { 1, 1 };
		int center = 0;
		if ((st = osc_bind(P, nd, &params_linear, v)) != VC_OK
		    || (st = osc_get_number(P, nd, "height", v[0], &h)) != VC_OK
		    || (st = osc_get_bool(P, nd, "center", v[1], &center)) != VC_OK
		    || (st = osc_get_number(P, nd, "twist", v[3], &twist)) != VC_OK
		    || (st = osc_get_number(P, nd, "slices", v[4], &slices)) != VC_OK
		    || (st = osc_get_sizes(P, nd, v[5], 2, scale,
		                           "'scale' must be a number or [x, y]")) != VC_OK)
			return st;
		if (!(h > 0))
			return osc_error(P, VC_ERR_RANGE, nd->line, nd->col,
			                 "linear_extrude: height must be > 0");
		if (!(scale[0] >= 0 && scale[1] >= 0))
			return osc_error(P, VC_ERR_RANGE, nd->line, nd->col,
			                 "linear_extrude: scale must be >= 0");
		e.z0 = center ? -h / 2 : 0;
		e.z1 = e.z0 + h;
		e.f1 = scale[0];
		e.g1 = scale[1];
		e.twist = twist;
		/* twist: the slices given, else OpenSCAD's count: at least one
		 * per 120 degrees; |twist| / 360 $fn; or the fewer of |twist| /
		 * $fa and the helix of the shape's farthest vertex over $fs,
		 * which vecino does not measure before it builds the shape: it
		 * takes |twist| / $fa, the fewer unless the shape stays within
		 * 180 $fs / (pi $fa) of the axis (9.5 at OpenSCAD's defaults)
		 * and the height is under |twist| $fs / $fa */
		double fn, fa, fs, ns;
		const double turn = fabs(twist);
		osc_specials(P, nd, &fn, &fa, &fs);
		if (v[4] >= 0 && slices >= 1)
			ns = floor(slices);  /* as given, even one for a whole turn */
		else if (twist == 0 && scale[0] != scale[1]) {
			/* scaled unevenly, each side's quads split as OpenSCAD splits
			 * them: $fn slices, or the diagonal of the farthest move of a
			 * vertex over $fs; one for a move under 2^-20 */
			double d2;
			int known;
			if ((st = osc_outline_reach(P, ni, scale, &d2, &known)) != VC_OK)
				return st;
			if (!known) {
				*refused = 1;
				return osc_refuse(P, ni, "scaled unevenly, of an import or "
				                  "a projection");
			}
			ns = sqrt(d2) < 0x1p-20 ? 1 : isfinite(fn) && fn > 0 ? floor(fmin(fn, 1e9))
			   : ceil(sqrt(d2 + h * h) / fs);
		} else if (isfinite(fn) && fn > 0)
			ns = fmax(ceil(turn / 360 * fn), ceil(turn / 120));
		else
			ns = fmax(isfinite(fn) ? ceil(turn / fa) : 1, ceil(turn / 120));
		/* more would be OpenSCAD's shape, but too many solids to render */
		if ((twist != 0 || scale[0] != scale[1]) && !(ns <= OSC_MAXSLICES)) {
			*refused = 1;
			return osc_refuse(P, ni, twist != 0 ? "twisted in more than "
			                  OSC_STR(OSC_MAXSLICES) " slices" : "scaled "
			                  "unevenly in more than " OSC_STR(OSC_MAXSLICES)
			                  " slices");
		}
		e.slices = ns < 1 ? 1 : (int)ns;
	} else {
		if ((st = osc_bind(P, nd, &params_rotate, v)) != VC_OK
		    || (st = osc_get_number(P, nd, "angle", v[0], &e.angle)) != VC_OK)
			return st;
		if (e.angle == 0)
			return osc_error(P, VC_ERR_RANGE, nd->line, nd->col,
			                 "rotate_extrude: angle must not be 0");
		e.angle = fmax(-360, fmin(360, e.angle));
	}
	if ((st = osc_push_xf(P, id, id)) != VC_OK)
		return st;
	P->ext = e;
	osc_box_empty(&P->tbox);
	return VC_OK;
}

/* The wedge of angles from s through s + sweep degrees (0 < sweep < 360)
 * about the z axis: two vertical half-spaces, met below 180 degrees,
 * joined above. */
static vc_status wedge(osc_parser *P, const osc_node *nd, double s,
                       double sweep, vc_solid *out)
{
	const double e = s + sweep;
	const double n0[3] = { osc_sin_deg(s), -osc_cos_deg(s), 0 };
	const double n1[3] = { -osc_sin_deg(e), osc_cos_deg(e), 0 };
	vc_solid h[2];
	vc_status st;
	if ((st = vc_halfspace(P->scene, n0, 0, &h[0])) != VC_OK
	    || (st = vc_halfspace(P->scene, n1, 0, &h[1])) != VC_OK
	    || (st = vc_csg_n(P->scene, sweep <= 180 ? VC_INTERSECTION : VC_UNION,
	                      h, 2, out)) != VC_OK)
		return osc_relay(P, st, nd);
	return VC_OK;
}

/* The box of the revolution of the profile box b (x the radius, y the
 * height) over the extrusion's angle: of the profile's places, in
 * OpenSCAD's fragments (the solid lies in their hull) or all along the
 * turn, where it also reaches the axes' directions inside the sweep. */
static void revolved_box(const osc_parser *P, const osc_box *b, double lo[3],
                         double hi[3])
{
	const osc_extrude *e = &P->ext;
	const double rmax = fmax(fabs(b->lo[0]), fabs(b->hi[0]));
	const double rmin = fmax(e->mirror ? -b->hi[0] : b->lo[0], 0);
	const double a = e->angle, s = e->start + fmin(0, a), t = e->start + fmax(0, a);
	const int places = e->wedges > 0 ? e->wedges + 1 : 2;
	lo[2] = b->lo[1], hi[2] = b->hi[1];
	lo[0] = lo[1] = HUGE_VAL;
	hi[0] = hi[1] = -HUGE_VAL;
	for (int k = 0; k < 2 * places + 11; k++) {
		double ang, r;
		if (k < 2 * places) {
			ang = s + (t - s) * (k / 2) / (places - 1), r = k & 1 ? rmax : rmin;
		} else {
			ang = 90.0 * (k - 2 * places - 4);  /* -360 .. 540 */
			r = rmax;
			if (e->wedges > 0 || !(ang >= s && ang <= t))
				continue;
		}
		const double x = r * osc_cos_deg(ang), y = r * osc_sin_deg(ang);
		lo[0] = fmin(lo[0], x), hi[0] = fmax(hi[0], x);
		lo[1] = fmin(lo[1], y), hi[1] = fmax(hi[1], y);
	}
}

/* rotate_extrude's fragments as OpenSCAD counts them: a circle's of
 * radius max(x, 0) - min(x, 0) over the profile (its box here, which a
 * 2D difference can make larger than OpenSCAD's polygon), times the
 * share of a turn swept, at least one; the places of the profile at
 * azimuths 180 - 360 j / n for a whole turn of a profile at x >= 0
 * (OpenSCAD begins on -x), j angle / n from +x for a part of one; a
 * profile at x <= 0 is the mirrored one, half a turn on. */
vc_status osc_revolve_measured(osc_parser *P, int32_t ni, const osc_box *b,
                               int *refused)
{
	const osc_node *nd = &P->node[ni];
	osc_extrude *e = &P->ext;
	*refused = 0;
	if (!(b->lo[0] <= b->hi[0]))
		return VC_OK;  /* no profile */
	const double xmin = fmin(b->lo[0], 0), xmax = fmax(b->hi[0], 0);
	const int full = fabs(e->angle) >= 360;
	int n;
	e->mirror = xmax == 0 && xmin < 0;
	e->start = full == e->mirror ? 0 : 180;
	if (!osc_polygonal(P, nd, xmax - xmin, &n))
		return VC_OK;
	const double w = full ? n : fmax(floor(n * (fabs(e->angle) / 360)), 1);
	if (!(w <= OSC_MAXSLICES)) {
		*refused = 1;
		P->nxf -= 2;
		P->ext.ni = -1;
		return osc_refuse(P, ni, "in more than " OSC_STR(OSC_MAXSLICES)
		                  " fragments");
	}
	e->wedges = (int)w;
	return VC_OK;
}

/* After the children: P->result is in the extrusion's frame already;
 * its box is the 2D one swept; a partial revolution is cut to its
 * wedge. */
vc_status osc_extrude_end(osc_parser *P, int32_t ni)
{
	const osc_node *nd = &P->node[ni];
	const osc_extrude e = P->ext;
	vc_status st;
	P->nxf -= 2;
	P->ext.ni = -1;
	if (!P->has)
		return VC_OK;
	const osc_box b = P->resbox;
	double lo[3], hi[3];
	if (e.kind == K_LINEAR_EXTRUDE) {
		for (int i = 0; i < 2; i++) {
			const double f1 = i ? e.g1 : e.f1;
			lo[i] = fmin(fmin(b.lo[i] * e.f0, b.lo[i] * f1),
			             fmin(b.hi[i] * e.f0, b.hi[i] * f1));
			hi[i] = fmax(fmax(b.lo[i] * e.f0, b.lo[i] * f1),
			             fmax(b.hi[i] * e.f0, b.hi[i] * f1));
		}
		lo[2] = e.z0, hi[2] = e.z1;
		if (e.twist != 0 && P->tbox.lo[0] <= P->tbox.hi[0]) {
			/* turned: the box of the slices' vertices */
			for (int i = 0; i < 2; i++)
				lo[i] = P->tbox.lo[i], hi[i] = P->tbox.hi[i];
		} else if (e.twist != 0) {  /* measured only: every turn */
			double r = 0;
			for (int i = 0; i < 2; i++)
				r = fmax(r, fmax(-lo[i], hi[i]));
			r *= sqrt(2);
			lo[0] = lo[1] = -r, hi[0] = hi[1] = r;
		}
	} else {
		revolved_box(P, &b, lo, hi);
	}
	osc_frame_box(P, lo, hi, &P->resbox);
	if (P->ghost || e.kind != K_ROTATE_EXTRUDE || fabs(e.angle) >= 360
	    || e.wedges > 0)  /* the fragments span the sweep alone */
		return VC_OK;
	vc_solid w, k[2];
	if ((st = wedge(P, nd, e.start + fmin(0, e.angle), fabs(e.angle), &w))
	    != VC_OK)
		return st;
	k[0] = P->result, k[1] = w;
	if ((st = vc_csg_n(P->scene, VC_INTERSECTION, k, 2, &P->result)) != VC_OK)
		return osc_relay(P, st, nd);
	return VC_OK;
}

/* A solid of revolution about z, into list[*n]: the cylinder of radius r
 * or the frustum of radii r0 at z0 and r1 at z1. */
static vc_status round_solid(osc_parser *P, const osc_node *nd, double z0,
                             double z1, double r0, double r1, vc_solid *list,
                             int *n)
{
	const double a[3] = { 0, 0, z0 }, b[3] = { 0, 0, z1 };
	vc_status st = r0 == r1 ? vc_cylinder(P->scene, a, b, r0, &list[*n])
	                        : vc_cone(P->scene, a, b, r0, r1, &list[*n]);
	if (st != VC_OK)
		return osc_relay(P, st, nd);
	(*n)++;
	return VC_OK;
}

/* The revolution of {r <= re(z)}, re(z) = (c - nz z) / nr, inside the
 * cylinder of radius R over [zlo, zhi], into list[*n] (one solid, or the
 * union of a frustum and a cylinder): a frustum of the edge's cone up to
 * where it reaches 2 R, and beyond it, where re exceeds R, the whole
 * cylinder, the two overlapping so that no face of either lies inside
 * the other.  *all when it is the whole cylinder, *none when empty. */
static vc_status inner_region(osc_parser *P, const osc_node *nd, double nr,
                              double nz, double c, double R, double zlo,
                              double zhi, vc_solid *list, int *n, int *all,
                              int *none)
{
	const double eps = 1e-12 * (R + fabs(zlo) + fabs(zhi));
	const double ra = (c - nz * zlo) / nr, rb = (c - nz * zhi) / nr;
	*all = *none = 0;
	if (ra >= R - eps && rb >= R - eps) {
		*all = 1;
		return VC_OK;
	}
	if (ra <= eps && rb <= eps) {
		*none = 1;
		return VC_OK;
	}
	if (nz == 0)
		return round_solid(P, nd, zlo, zhi, ra, ra, list, n);
	/* z where re is 0, R and 2 R; re grows with z when up */
	const int up = rb > ra;
	const double z0 = c / nz, zR = (c - nr * R) / nz, z2 = (c - 2 * nr * R) / nz;
	double fa = up ? fmax(zlo, z0) : zlo, fb = up ? zhi : fmin(zhi, z0);
	if (up && z2 < fb)
		fb = z2;
	if (!up && z2 > fa)
		fa = z2;
	const double r0 = fmax(0, (c - nz * fa) / nr), r1 = fmax(0, (c - nz * fb) / nr);
	vc_solid parts[2];
	int k = 0;
	vc_status st;
	if (fb - fa > eps && (st = round_solid(P, nd, fa, fb, r0, r1, parts, &k)) != VC_OK)
		return st;
	const double ca = up ? fmax(zlo, zR) : zlo, cb = up ? zhi : fmin(zhi, zR);
	if ((up ? fb < zhi : fa > zlo) && cb - ca > eps
	    && (st = round_solid(P, nd, ca, cb, R, R, parts, &k)) != VC_OK)
		return st;
	if (k == 0) {
		*none = 1;
		return VC_OK;
	}
	list[*n] = parts[0];
	if (k == 2 && (st = vc_csg_n(P->scene, VC_UNION, parts, 2, &list[*n])) != VC_OK)
		return osc_relay(P, st, nd);
	(*n)++;
	return VC_OK;
}

/* The revolution of the convex profile pts (x the radius >= 0, y the
 * height): the cylinder that bounds it, cut by each side's revolution,
 * a cone region kept (a side facing away from the axis) or taken away
 * (facing it), or a plane (a flat side). */
static vc_status revolve(osc_parser *P, const osc_node *nd, const double *pts,
                         int n, vc_solid *out)
{
	double R = 0, zlo = HUGE_VAL, zhi = -HUGE_VAL;
	for (int i = 0; i < n; i++) {
		R = fmax(R, pts[2 * i]);
		zlo = fmin(zlo, pts[2 * i + 1]);
		zhi = fmax(zhi, pts[2 * i + 1]);
	}
	*out = NOTHING;
	if (!(R > 0 && zhi > zlo))
		return VC_OK;
	if (P->ext.wedges > 0) {
		const osc_extrude *e = &P->ext;
		const double d = fabs(e->angle) >= 360 ? 360.0 / e->wedges
		                                       : e->angle / e->wedges;
		return osc_poly_revolve(P, nd, pts, n, e->wedges, e->start, d, out);
	}
	vc_solid *keep = malloc(2 * ((size_t)n + 2) * sizeof *keep);
	if (!keep)
		return osc_no_memory(P);
	vc_solid *cut = keep + n + 2;
	int nkeep = 0, ncut = 0, empty = 0;
	vc_status st = round_solid(P, nd, zlo, zhi, R, R, keep, &nkeep);
	for (int i = 0; i < n && st == VC_OK && !empty; i++) {
		const double *a = pts + 2 * i, *b = pts + 2 * ((i + 1) % n);
		double nr = b[1] - a[1], nz = a[0] - b[0];
		const double len = sqrt(nr * nr + nz * nz);
		nr /= len, nz /= len;
		const double c = nr * a[0] + nz * a[1];
		if (fabs(nr) < 1e-12) {
			/* flat: a plane, unless it is the bounding cylinder's cap */
			const double zc = c / nz;
			if (zc > zlo && zc < zhi) {
				const double nn[3] = { 0, 0, nz > 0 ? 1 : -1 };
				if ((st = vc_halfspace(P->scene, nn, nz > 0 ? zc : -zc,
				                       &keep[nkeep])) != VC_OK)
					st = osc_relay(P, st, nd);
				nkeep++;
			}
			continue;
		}
		int all, none;
		if (nr > 0) {
			st = inner_region(P, nd, nr, nz, c, R, zlo, zhi, keep, &nkeep,
			                  &all, &none);
			empty = none;
		} else {
			st = inner_region(P, nd, nr, nz, c, R, zlo, zhi, cut, &ncut,
			                  &all, &none);
			empty = all;
		}
	}
	if (st == VC_OK && !empty
	    && (st = vc_csg_n(P->scene, VC_INTERSECTION, keep, (size_t)nkeep,
	                      out)) != VC_OK)
		st = osc_relay(P, st, nd);
	if (st == VC_OK && !empty && ncut > 0) {
		cut[-1] = *out;  /* the slot before cut[] is free: nkeep <= n + 1 */
		if ((st = vc_csg_n(P->scene, VC_DIFFERENCE, cut - 1, (size_t)ncut + 1,
		                   out)) != VC_OK)
			st = osc_relay(P, st, nd);
	}
	if (empty)
		*out = NOTHING;
	free(keep);
	return st;
}

vc_status osc_sweep_convex(osc_parser *P, const osc_node *nd,
                           const double *pts, int n, int sides, vc_solid *out)
{
	if (P->ext.kind == K_ROTATE_EXTRUDE) {
		/* x >= 0 (or the mirrored profile of one at x <= 0, counter-
		 * clockwise still), as OpenSCAD wants the whole profile */
		const double sg = P->ext.mirror ? -1 : 1;
		for (int i = 0; i < n; i++)
			if (sg * pts[2 * i] < -1e-9 * (1 + fabs(pts[2 * i + 1])))
				return osc_error(P, VC_ERR_RANGE, nd->line, nd->col,
				                 "rotate_extrude: the profile must not "
				                 "cross the axis (every x >= 0, or every "
				                 "x <= 0)");
		if (!P->ext.mirror)
			return revolve(P, nd, pts, n, out);
		double *q = malloc(2 * (size_t)n * sizeof *q);
		if (!q)
			return osc_no_memory(P);
		for (int i = 0; i < n; i++)
			q[2 * i] = -pts[2 * (n - 1 - i)], q[2 * i + 1] = pts[2 * (n - 1 - i) + 1];
		vc_status st = revolve(P, nd, q, n, out);
		free(q);
		return st;
	}
	if (P->ext.twist != 0 || P->ext.f1 != P->ext.g1)
		return osc_twisted(P, nd, pts, n, sides, out);
	return osc_prism(P, nd, pts, n, P->ext.z0, P->ext.z1, P->ext.f0,
	                 P->ext.f1, out);
}

/* The disc carried by m and scaled by f(z) about the axis: the cone of
 * radii r f0, r f1 on the axis, then x, y <- A (x, y) + f(z) t, which is
 * affine in x, y and z. */
vc_status osc_sweep_disc(osc_parser *P, const osc_node *nd, double r,
                         const double m[6], vc_solid *out)
{
	const osc_extrude *e = &P->ext;
	const double k = (e->f1 - e->f0) / (e->z1 - e->z0);
	const double a[3] = { 0, 0, e->z0 }, b[3] = { 0, 0, e->z1 };
	vc_solid s;
	vc_status st;
	*out = NOTHING;
	if (e->f0 == 0 && e->f1 == 0)
		return VC_OK;
	if (e->twist != 0 || e->f1 != e->g1) {
		/* twisted or scaled unevenly: as OpenSCAD's polygon of the disc */
		const int n = osc_fragments(P, nd, r);
		double *q = malloc(2 * (size_t)n * sizeof *q);
		if (!q)
			return osc_no_memory(P);
		osc_circle_points(n, q);
		for (int i = 0; i < n; i++) {
			const double x = r * q[2 * i], y = r * q[2 * i + 1];
			q[2 * i] = m[0] * x + m[1] * y + m[2];
			q[2 * i + 1] = m[3] * x + m[4] * y + m[5];
		}
		if (m[0] * m[4] - m[1] * m[3] < 0)  /* mirrored: counter-clockwise again */
			for (int i = 0, j = n - 1; i < j; i++, j--) {
				double x = q[2 * i], y = q[2 * i + 1];
				q[2 * i] = q[2 * j], q[2 * i + 1] = q[2 * j + 1];
				q[2 * j] = x, q[2 * j + 1] = y;
			}
		st = osc_twisted(P, nd, q, n, 0, out);
		free(q);
		return st;
	}
	st = e->f0 == e->f1 ? vc_cylinder(P->scene, a, b, r * e->f0, &s)
	                    : vc_cone(P->scene, a, b, r * e->f0, r * e->f1, &s);
	if (st != VC_OK)
		return osc_relay(P, st, nd);
	const double t = e->f0 - k * e->z0;
	const double M[12] = { m[0], m[1], k * m[2], t * m[2],
	                       m[3], m[4], k * m[5], t * m[5],
	                       0, 0, 1, 0 };
	st = vc_transform(P->scene, s, M, out);
	if (st == VC_ERR_RANGE) {
		osc_warn(P, nd->line, nd->col, "circle: flattened to nothing by "
		         "a singular matrix, left out");
		vc_scene_fail(P->scene, VC_OK, NULL, 0, 0, NULL);
		*out = NOTHING;
		return VC_OK;
	}
	return st == VC_OK ? VC_OK : osc_relay(P, st, nd);
}

/* A 2D shape outside any extrusion, as OpenSCAD's preview shows one: the
 * shape 1 thick, centred on z = 0, in the node's own frame (the moves
 * above it move the solid as they move any other). */
vc_status osc_build_flat(osc_parser *P, int32_t ni)
{
	static const double id[12] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
	const osc_extrude e = { ni, K_LINEAR_EXTRUDE, -0.5, 0.5, 1, 1, 1, 360, 0,
	                        1, 0, 0, 0 };
	vc_status st = osc_push_xf(P, id, id);
	if (st != VC_OK)
		return st;
	P->ext = e;
	st = osc_construct(&P->node[ni]) == K_OFFSET ? osc_build_hull(P, ni)
	                                              : osc_build_shape(P, ni);
	P->ext.ni = -1;
	P->nxf -= 2;
	if (st != VC_OK || !P->has)
		return st;
	const osc_box b = P->resbox;
	const double lo[3] = { b.lo[0], b.lo[1], -0.5 }, hi[3] = { b.hi[0], b.hi[1], 0.5 };
	osc_frame_box(P, lo, hi, &P->resbox);
	return VC_OK;
}
