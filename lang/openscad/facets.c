/*
 * facets.c - OpenSCAD's polygonal solids built exactly from planes: the
 * prism, frustum or pyramid whose sections are one convex polygon scaled
 * along z (a cylinder of few fragments, a linear extrusion), the convex
 * polyhedron of OpenSCAD's sphere, and its revolution in fragments.
 */
#include <math.h>
#include <stdlib.h>

#include "osc.h"

/* The unit circle's n vertices at 360 j / n degrees, as OpenSCAD places
 * them. */
void osc_circle_points(int n, double *pts)
{
	for (int j = 0; j < n; j++) {
		pts[2 * j] = osc_cos_deg(360.0 * j / n);
		pts[2 * j + 1] = osc_sin_deg(360.0 * j / n);
	}
}

/* The half-space n . p <= c with n scaled to unit length (so that equal
 * planes of different solids merge alike), into kids[*k]. */
static vc_status plane(osc_parser *P, const osc_node *nd, double nx,
                       double ny, double nz, double c, vc_solid *kids,
                       int *k)
{
	const double len = sqrt(nx * nx + ny * ny + nz * nz);
	const double n[3] = { nx / len, ny / len, nz / len };
	vc_status st = vc_halfspace(P->scene, n, c / len, &kids[*k]);
	if (st != VC_OK)
		return osc_relay(P, st, nd);
	(*k)++;
	return VC_OK;
}

/* The intersection of kids[0 .. k - 1] into *out; frees kids. */
static vc_status meet(osc_parser *P, const osc_node *nd, vc_solid *kids,
                      int k, vc_status st, vc_solid *out)
{
	if (st == VC_OK && (st = vc_csg_n(P->scene, VC_INTERSECTION, kids,
	                                  (size_t)k, out)) != VC_OK)
		st = osc_relay(P, st, nd);
	free(kids);
	return st;
}

/* Each side through edge (a, b) at z0 and the same edge scaled at z1 is
 * a plane: n . (x, y) <= c f(z) with f linear in z, n the edge's outward
 * normal and c = n . a. */
vc_status osc_prism(osc_parser *P, const osc_node *nd, const double *pts,
                    int n, double z0, double z1, double f0, double f1,
                    vc_solid *out)
{
	vc_solid *kids = malloc(((size_t)n + 1) * sizeof *kids);
	if (!kids)
		return osc_no_memory(P);
	const double k = (f1 - f0) / (z1 - z0);
	vc_status st = VC_OK;
	int nk = 0;
	for (int i = 0; i < n && st == VC_OK; i++) {
		const double *a = pts + 2 * i, *b = pts + 2 * ((i + 1) % n);
		const double nx = b[1] - a[1], ny = a[0] - b[0];
		const double c = nx * a[0] + ny * a[1];
		st = plane(P, nd, nx, ny, -c * k, c * (f0 - k * z0), kids, &nk);
	}
	/* the caps: the box of both ends, which bounds the solid's envelope
	 * (half-spaces alone have none) */
	double lo[3] = { HUGE_VAL, HUGE_VAL, z0 }, hi[3] = { -HUGE_VAL, -HUGE_VAL, z1 };
	for (int i = 0; i < n; i++)
		for (int c = 0; c < 2; c++) {
			lo[c] = fmin(lo[c], fmin(f0 * pts[2 * i + c], f1 * pts[2 * i + c]));
			hi[c] = fmax(hi[c], fmax(f0 * pts[2 * i + c], f1 * pts[2 * i + c]));
		}
	if (st == VC_OK)
		st = osc_bound(P, nd, lo, hi, kids, &nk);
	return meet(P, nd, kids, nk, st, out);
}

/* The box lo..hi into kids[*k]: the bounded part of an intersection of
 * half-spaces. */
vc_status osc_bound(osc_parser *P, const osc_node *nd, const double lo[3],
                    const double hi[3], vc_solid *kids, int *k)
{
	vc_status st = vc_box(P->scene, lo, hi, &kids[*k]);
	if (st != VC_OK)
		return osc_relay(P, st, nd);
	(*k)++;
	return VC_OK;
}

/* OpenSCAD's sphere: (n + 1) / 2 rings of n vertices, ring i at the polar
 * angle 180 (i + 0.5) / rings, every ring at the same azimuths; its faces
 * are the two end rings and the trapezoids between neighbouring rings. */
vc_status osc_poly_sphere(osc_parser *P, const osc_node *nd, double r, int n,
                          vc_solid *out)
{
	const int rings = (n + 1) / 2;
	vc_solid *kids = malloc(((size_t)n * (size_t)(rings - 1) + 1)
	                        * sizeof *kids);
	if (!kids)
		return osc_no_memory(P);
	int nk = 0;
	const double ztop = r * osc_cos_deg(180 * 0.5 / rings);
	const double lo[3] = { -r, -r, -ztop }, hi[3] = { r, r, ztop };
	vc_status st = osc_bound(P, nd, lo, hi, kids, &nk);  /* and the caps */
	for (int i = 0; i + 1 < rings && st == VC_OK; i++) {
		const double p0 = 180 * (i + 0.5) / rings, p1 = 180 * (i + 1.5) / rings;
		const double r0 = r * osc_sin_deg(p0), z0 = r * osc_cos_deg(p0);
		const double r1 = r * osc_sin_deg(p1), z1 = r * osc_cos_deg(p1);
		for (int j = 0; j < n && st == VC_OK; j++) {
			/* the plane through the trapezoid's edge on ring i and the
			 * parallel one on ring i + 1, facing out: its normal is
			 * radial at the mid-azimuth */
			const double am = 360.0 * (j + 0.5) / n;
			const double half = cos(3.14159265358979323846 / n);
			const double cx = osc_cos_deg(am), cy = osc_sin_deg(am);
			/* distances of the two edges from the axis, along (cx, cy) */
			const double d0 = r0 * half, d1 = r1 * half;
			/* normal (cx t, cy t, u) with t (d1 - d0) + u (z1 - z0) = 0 */
			const double t = z0 - z1, u = d1 - d0;
			st = plane(P, nd, cx * t, cy * t, u, t * d0 + u * z0, kids, &nk);
		}
	}
	return meet(P, nd, kids, nk, st, out);
}

/* One fragment of a revolution: the profile at azimuths a0 and a1 (unit
 * directions u0, u1), and between them the quads OpenSCAD makes of each
 * side's two places, which are planar (both places of a side are
 * parallel).  Every point of the fragment is (1 - t) A p + t B p for a
 * profile point p = (x, z) and its two places A p, B p: x w + z e_z with
 * w on the chord from u0 to u1, so the fragment is the wedge between u0
 * and u1 (the shorter way) where (q . m / |w_mid|, z) lies in the
 * profile, m the chord's mid-direction: each side n_r x + n_z z <= c
 * becomes a plane.  Into *out, or NOTHING when the chord passes
 * through the axis (the two places face each other: no volume). */
static vc_status fragment(osc_parser *P, const osc_node *nd,
                          const double *pts, int n, double a0, double a1,
                          vc_solid *out)
{
	const double u0[2] = { osc_cos_deg(a0), osc_sin_deg(a0) };
	const double u1[2] = { osc_cos_deg(a1), osc_sin_deg(a1) };
	const double wx = (u0[0] + u1[0]) / 2, wy = (u0[1] + u1[1]) / 2;
	const double ch = sqrt(wx * wx + wy * wy);
	const double turn = u0[0] * u1[1] - u0[1] * u1[0];  /* sin(a1 - a0) */
	*out = NOTHING;
	if (!(ch > 1e-9) || fabs(turn) < 1e-12)
		return VC_OK;
	const double mx = wx / ch, my = wy / ch, sg = turn > 0 ? 1 : -1;
	vc_solid *kids = malloc(((size_t)n + 3) * sizeof *kids);
	if (!kids)
		return osc_no_memory(P);
	int nk = 0;
	/* the wedge: u0 x q >= 0 and q x u1 >= 0, turned the shorter way */
	vc_status st = plane(P, nd, sg * u0[1], -sg * u0[0], 0, 0, kids, &nk);
	if (st == VC_OK)
		st = plane(P, nd, -sg * u1[1], sg * u1[0], 0, 0, kids, &nk);
	double xlo = HUGE_VAL, xhi = -HUGE_VAL, zlo = HUGE_VAL, zhi = -HUGE_VAL;
	for (int i = 0; i < n && st == VC_OK; i++) {
		const double *a = pts + 2 * i, *b = pts + 2 * ((i + 1) % n);
		const double nr = b[1] - a[1], nz = a[0] - b[0];
		const double c = nr * a[0] + nz * a[1];
		st = plane(P, nd, nr * mx / ch, nr * my / ch, nz, c, kids, &nk);
		xlo = fmin(xlo, a[0]), xhi = fmax(xhi, a[0]);
		zlo = fmin(zlo, a[1]), zhi = fmax(zhi, a[1]);
	}
	/* within the box of the profile's two places (the fragment lies in
	 * their hull) */
	double lo[3] = { HUGE_VAL, HUGE_VAL, zlo }, hi[3] = { -HUGE_VAL, -HUGE_VAL, zhi };
	for (int k = 0; k < 4; k++) {
		const double *u = k & 1 ? u1 : u0, x = k & 2 ? xhi : xlo;
		for (int c = 0; c < 2; c++)
			lo[c] = fmin(lo[c], x * u[c]), hi[c] = fmax(hi[c], x * u[c]);
	}
	if (st == VC_OK)
		st = osc_bound(P, nd, lo, hi, kids, &nk);
	return meet(P, nd, kids, nk, st, out);
}

vc_status osc_poly_revolve(osc_parser *P, const osc_node *nd,
                           const double *pts, int n, int w, double s,
                           double d, vc_solid *out)
{
	vc_solid *frag = malloc((size_t)w * sizeof *frag);
	if (!frag)
		return osc_no_memory(P);
	vc_status st = VC_OK;
	size_t nf = 0;
	for (int j = 0; j < w && st == VC_OK; j++) {
		vc_solid f;
		st = fragment(P, nd, pts, n, s + j * d, s + (j + 1) * d, &f);
		if (st == VC_OK && f != NOTHING)
			frag[nf++] = f;
	}
	*out = NOTHING;
	if (st == VC_OK && nf == 1)
		*out = frag[0];
	else if (st == VC_OK && nf > 1
	         && (st = vc_csg_n(P->scene, VC_UNION, frag, nf, out)) != VC_OK)
		st = osc_relay(P, st, nd);
	free(frag);
	return st;
}

/* The vertices of OpenSCAD's sphere (the rings of osc_poly_sphere()),
 * x, y, z each: ((n + 1) / 2) n of them. */
void osc_sphere_points(double r, int n, double *out)
{
	const int rings = (n + 1) / 2;
	for (int i = 0; i < rings; i++) {
		const double ph = 180 * (i + 0.5) / rings;
		const double rr = r * osc_sin_deg(ph), z = r * osc_cos_deg(ph);
		for (int j = 0; j < n; j++, out += 3) {
			out[0] = rr * osc_cos_deg(360.0 * j / n);
			out[1] = rr * osc_sin_deg(360.0 * j / n);
			out[2] = z;
		}
	}
}
