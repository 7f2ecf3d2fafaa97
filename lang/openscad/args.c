/*
 * args.c - what a call is: the construct its name names, and its
 * arguments bound to the construct's parameters and read as the types
 * the construct wants, with the messages that name the value at fault.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "osc.h"

/* An error about value vi: "<what> near '<value text>'". */
NOINLINE vc_status osc_bad_value(osc_parser *P, vc_status st, int32_t vi,
                                 const osc_node *nd, const char *what)
{
	const osc_value *v = &P->val[vi];
	char shown[LEX_SHOW_MAX + 3];
	return osc_error(P, st, v->line, v->col, NAMEF ": %s near %s", NAMEA(nd),
	                 what, lex_show_text(v->text, v->len, shown, sizeof shown));
}

/* Binds the node's arguments to the parameters: out[i] is the value of
 * parameter i, -1 when it is not given or undef.  Special variables ($fn,
 * $fa, $fs, $t...) are ignored: vecino renders the true quadric. */
NOINLINE vc_status osc_bind(osc_parser *P, const osc_node *nd,
                            const osc_params *ps, int32_t out[OSC_MAXPARAM])
{
	unsigned given = 0;
	int pos = 0;
	for (int i = 0; i < OSC_MAXPARAM; i++)
		out[i] = -1;
	for (int32_t k = 0; k < nd->nargs; k++) {
		const osc_arg *a = &P->arg[nd->arg + k];
		const osc_value *v = &P->val[a->value];
		char shown[LEX_SHOW_MAX + 3];
		int i = 0;
		if (a->name) {
			if (a->name[0] == '$')
				continue;
			while (ps->name[i] && !(strlen(ps->name[i]) == a->len
			                        && memcmp(ps->name[i], a->name, a->len) == 0))
				i++;
			if (!ps->name[i])
				return osc_error(P, VC_ERR_SYNTAX, a->line, a->col,
				                 NAMEF ": unknown argument %s", NAMEA(nd),
				                 lex_show_text(a->name, a->len, shown,
				                               sizeof shown));
		} else {
			if (pos >= ps->npos)
				return osc_bad_value(P, VC_ERR_SYNTAX, a->value, nd,
				                     "too many arguments");
			i = pos++;
		}
		if (given & (1u << i))
			return osc_error(P, VC_ERR_SYNTAX, a->line, a->col,
			                 NAMEF ": argument '%s' given twice", NAMEA(nd),
			                 ps->name[i]);
		given |= 1u << i;
		if (v->kind != V_UNDEF)
			out[i] = a->value;
	}
	return VC_OK;
}

/* A number parameter: *out is left alone when vi is -1. */
NOINLINE vc_status osc_get_number(osc_parser *P, const osc_node *nd,
                                  const char *pname, int32_t vi, double *out)
{
	if (vi < 0)
		return VC_OK;
	const osc_value *v = &P->val[vi];
	char what[48];
	if (v->kind != V_NUMBER) {
		snprintf(what, sizeof what, "'%s' must be a number", pname);
		return osc_bad_value(P, VC_ERR_SYNTAX, vi, nd, what);
	}
	if (!isfinite(v->num)) {
		snprintf(what, sizeof what, "'%s' must be finite", pname);
		return osc_bad_value(P, VC_ERR_RANGE, vi, nd, what);
	}
	*out = v->num;
	return VC_OK;
}

NOINLINE vc_status osc_get_bool(osc_parser *P, const osc_node *nd,
                                const char *pname, int32_t vi, int *out)
{
	if (vi < 0)
		return VC_OK;
	if (P->val[vi].kind != V_BOOL) {
		char what[48];
		snprintf(what, sizeof what, "'%s' must be true or false", pname);
		return osc_bad_value(P, VC_ERR_SYNTAX, vi, nd, what);
	}
	*out = P->val[vi].num != 0;
	return VC_OK;
}

/* The numbers of vector vi, when it is a vector of n finite numbers. */
int osc_get_numbers(const osc_parser *P, int32_t vi, int n, double *out)
{
	const osc_value *v = &P->val[vi];
	if (v->kind != V_VECTOR || v->n != n)
		return 0;
	int32_t e = v->first;
	for (int i = 0; i < n; i++, e = P->val[e].next) {
		if (P->val[e].kind != V_NUMBER || !isfinite(P->val[e].num))
			return 0;
		out[i] = P->val[e].num;
	}
	return 1;
}

int osc_construct(const osc_node *nd)
{
	static const struct { const char *name; int kind; } c[] = {
		{ "sphere", K_SPHERE }, { "cube", K_CUBE },
		{ "cylinder", K_CYLINDER }, { "multmatrix", K_MULTMATRIX },
		{ "color", K_COLOR }, { "union", K_UNION }, { "group", K_UNION },
		{ "difference", K_DIFFERENCE }, { "intersection", K_INTERSECTION },
		{ "render", K_RENDER }, { "circle", K_CIRCLE }, { "square", K_SQUARE },
		{ "polygon", K_POLYGON }, { "linear_extrude", K_LINEAR_EXTRUDE },
		{ "rotate_extrude", K_ROTATE_EXTRUDE }, { "hull", K_HULL },
		{ "minkowski", K_MINKOWSKI }, { "offset", K_OFFSET },
		{ "polyhedron", K_POLYHEDRON }, { "import", K_IMPORT },
		{ "text", K_TEXT }, { "projection", K_PROJECTION },
		{ "surface", K_SURFACE }
	};
	for (size_t i = 0; i < sizeof c / sizeof c[0]; i++)
		if (nd->len == strlen(c[i].name)
		    && memcmp(nd->name, c[i].name, nd->len) == 0)
			return c[i].kind;
	return K_OTHER;
}

/* A radius given as r (default 1) or as the diameter d, which wins, as in
 * OpenSCAD: sphere and circle.  Must be > 0. */
vc_status osc_get_radius(osc_parser *P, const osc_node *nd, double *r)
{
	static const osc_params ps = { { "r", "d" }, 1 };
	int32_t v[OSC_MAXPARAM];
	double d = 0;
	vc_status st;
	*r = 1;
	if ((st = osc_bind(P, nd, &ps, v)) != VC_OK
	    || (st = osc_get_number(P, nd, "r", v[0], r)) != VC_OK
	    || (st = osc_get_number(P, nd, "d", v[1], &d)) != VC_OK)
		return st;
	if (v[1] >= 0)
		*r = d / 2;
	if (!(*r > 0))
		return osc_error(P, VC_ERR_RANGE, nd->line, nd->col,
		                 NAMEF ": radius must be > 0", NAMEA(nd));
	return VC_OK;
}

/* A size or scale given as one number for every axis or as a vector of
 * n (vi -1: out left alone). */
vc_status osc_get_sizes(osc_parser *P, const osc_node *nd, int32_t vi, int n,
                        double *out, const char *what)
{
	if (vi < 0)
		return VC_OK;
	const osc_value *sv = &P->val[vi];
	if (sv->kind == V_NUMBER && isfinite(sv->num)) {
		for (int i = 0; i < n; i++)
			out[i] = sv->num;
		return VC_OK;
	}
	if (!osc_get_numbers(P, vi, n, out))
		return osc_bad_value(P, VC_ERR_SYNTAX, vi, nd, what);
	return VC_OK;
}
