/*
 * circle.c - OpenSCAD's circles, for the boxes of its meshes: degrees
 * as OpenSCAD computes them, the number of fragments $fn, $fa and $fs
 * give a circle, and the extremes of the circle's vertices.
 */
#include <math.h>
#include <string.h>

#include "osc.h"

/* sin and cos of degrees, exact at multiples of 90 as OpenSCAD's are. */
double osc_sin_deg(double a)
{
	a = fmod(a, 360);
	if (a < 0)
		a += 360;
	if (a == 0 || a == 180)
		return 0;
	if (a == 90)
		return 1;
	if (a == 270)
		return -1;
	return sin(a * (3.14159265358979323846 / 180));
}

double osc_cos_deg(double a)
{
	return osc_sin_deg(a + 90);
}

/* The value of the special variable name ($fn...) written on the node,
 * or def. */
static double special(const osc_parser *P, const osc_node *nd,
                      const char *name, double def)
{
	const size_t len = strlen(name);
	for (int32_t k = nd->nargs - 1; k >= 0; k--) {
		const osc_arg *a = &P->arg[nd->arg + k];
		const osc_value *v = &P->val[a->value];
		if (a->name && a->len == len && memcmp(a->name, name, len) == 0)
			return v->kind == V_NUMBER ? v->num : def;
	}
	return def;
}

void osc_specials(const osc_parser *P, const osc_node *nd, double *fn,
                  double *fa, double *fs)
{
	*fn = special(P, nd, "$fn", 0);
	*fa = fmax(special(P, nd, "$fa", 12), 0.01);
	*fs = fmax(special(P, nd, "$fs", 2), 0.01);
}

/* How many sides OpenSCAD gives a circle of radius r (at least 3, and
 * kept below a billion here; a $fn that is not a number is ignored, as
 * OpenSCAD's fn > 0 ignores it). */
int osc_fragments(const osc_parser *P, const osc_node *nd, double r)
{
	double fn, fa, fs, n;
	osc_specials(P, nd, &fn, &fa, &fs);
	if (r < 0x1p-20)
		return 3;
	if (fn > 0)
		n = fn >= 3 ? floor(fmin(fn, 1e9)) : 3;
	else
		n = ceil(fmax(fmin(360 / fa, r * 2 * 3.14159265358979323846 / fs), 5));
	return n < 1e9 ? (int)n : 1000000000;
}

/* The extremes of cos and sin over the n vertices of OpenSCAD's circle,
 * at angles 360 j / n: ext = { min cos, max cos, min sin, max sin }; the
 * vertex nearest an axis is the extreme along it. */
void osc_circle_extremes(int n, double ext[4])
{
	static const double target[4] = { 0.5, 0, 0.75, 0.25 };
	for (int k = 0; k < 4; k++) {
		double t = target[k] * n, best = k & 1 ? -2 : 2;
		for (double j = floor(t); j <= ceil(t); j++) {
			double a = 360 * j / n;
			double c = k < 2 ? osc_cos_deg(a) : osc_sin_deg(a);
			best = k & 1 ? fmax(best, c) : fmin(best, c);
		}
		ext[k] = best;
	}
}

/* The facets rule: OpenSCAD's polygon when the options say so, or by
 * default when it has at most VC_FACETS_POLYGON sides, whichever of $fn,
 * $fa and $fs set the count: a polygon that far from its circle (its
 * sides 1 - cos(180 / n), 3.4% of the radius, or more inside it) is the
 * shape OpenSCAD shows and exports, a hexagonal nut trap or the 5-sided
 * sphere(1) of its defaults alike; the true circle otherwise. */
int osc_polygonal(const osc_parser *P, const osc_node *nd, double r, int *n)
{
	*n = osc_fragments(P, nd, r);
	switch (P->opt.facets) {
	case VC_FACETS_EXACT:    return 0;
	case VC_FACETS_OPENSCAD: return 1;
	default:                 return *n <= VC_FACETS_POLYGON;
	}
}
