/*
 * solid.c - the solid rules of the scene parser: primitives, CSG blocks
 * and references to named solids.
 *
 * Solids nest as deep as PARSE_MAXDEPTH without recursion: a built solid
 * travels in P->result, the open CSG blocks wait on P->open, their
 * children on P->kid and pending transforms and paints on P->item, all on
 * the heap, so the parser's C stack is the same at any depth (lang/
 * GRAMMAR.md, "Limits", states the budget).
 */
#include "parser.h"

static const block_spec spec_sphere = {
	TK_SPHERE, { { TK_CENTER, 3 }, { TK_RADIUS, 1 } },
	{ 0, 0, 0, 1 }
};
static const block_spec spec_cylinder = {
	TK_CYLINDER, { { TK_FROM, 3 }, { TK_TO, 3 }, { TK_RADIUS, 1 } },
	{ 0, 0, 0, 0, 0, 1, 1 }
};
static const block_spec spec_cone = {
	TK_CONE, { { TK_FROM, 3 }, { TK_TO, 3 }, { TK_RADIUS, 2 } },
	{ 0, 0, 0, 0, 0, 1, 1, 0 }
};
static const block_spec spec_box = {
	TK_BOX, { { TK_MIN, 3 }, { TK_MAX, 3 } },
	{ 0, 0, 0, 1, 1, 1 }
};
static const block_spec spec_plane = {
	TK_PLANE, { { TK_NORMAL, 3 }, { TK_OFFSET, 1 } },
	{ 0, 0, 1, 0 }
};

static vc_status push_kid(parser *P, vc_solid s)
{
	if (!lex_grow((void **)&P->kid, &P->kidsize, P->nkid + 1, sizeof *P->kid))
		return parse_no_memory(P);
	P->kid[P->nkid++] = s;
	return VC_OK;
}

/* sphere   = "sphere" "{" { "center" vec3 | "radius" NUMBER | item } "}" .
 * cylinder = "cylinder" "{" { "from" vec3 | "to" vec3 | "radius" NUMBER
 *                           | item } "}" .
 * cone     = "cone" "{" { "from" vec3 | "to" vec3 | "radius" NUMBER NUMBER
 *                       | item } "}" .
 * box      = "box" "{" { "min" vec3 | "max" vec3 | item } "}" .
 * plane    = "plane" "{" { "normal" vec3 | "offset" NUMBER | item } "}" .
 * The values are checked here so that the message names what is wrong;
 * errors in them are reported at the keyword. */
static NOINLINE vc_status primitive(parser *P, const block_spec *spec)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	const size_t base = P->nitem;
	double v[NPARAMS_MAX];
	unsigned seen;
	vc_status st;
	if ((st = parse_next(P)) != VC_OK)
		return st;
	if ((st = parse_block(P, spec, v, &seen, 1)) != VC_OK)
		return st;
	const char *bad = NULL;
	/* from = to; only cylinders and cones have both (a sphere or a plane
	 * leaves v[4] and v[5] unset) */
	int same = (spec->kind == TK_CYLINDER || spec->kind == TK_CONE) &&
	           v[0] == v[3] && v[1] == v[4] && v[2] == v[5];
	switch (spec->kind) {
	case TK_SPHERE:
		if (!(v[3] > 0))
			bad = "sphere: radius must be > 0";
		else
			st = vc_sphere(P->scene, v, v[3], &P->result);
		break;
	case TK_CYLINDER:
		if (!(v[6] > 0))
			bad = "cylinder: radius must be > 0";
		else if (same)
			bad = "cylinder: 'from' and 'to' are the same point";
		else
			st = vc_cylinder(P->scene, v, v + 3, v[6], &P->result);
		break;
	case TK_CONE:
		if (!(v[6] >= 0 && v[7] >= 0) || (v[6] == 0 && v[7] == 0))
			bad = "cone: radii must be >= 0 and not both 0";
		else if (same)
			bad = "cone: 'from' and 'to' are the same point";
		else
			st = vc_cone(P->scene, v, v + 3, v[6], v[7], &P->result);
		break;
	case TK_BOX:
		if (!(v[0] < v[3] && v[1] < v[4] && v[2] < v[5]))
			bad = "box: 'min' must be below 'max' on every axis";
		else
			st = vc_box(P->scene, v, v + 3, &P->result);
		break;
	default:  /* TK_PLANE */
		if (v[0] == 0 && v[1] == 0 && v[2] == 0)
			bad = "plane: normal must be non-zero";
		else
			st = vc_halfspace(P->scene, v, v[3], &P->result);
		break;
	}
	if (bad)
		return parse_error(P, VC_ERR_RANGE, line, col, "%s", bad);
	if (st != VC_OK)
		return parse_relay(P, st, line, col);
	return parse_apply_items(P, base, NULL);
}

/* csg = ( "union" | "intersection" | "difference" )
 *       "{" { solidexpr | item } "}" .
 * A difference is its first child minus the others.  Items apply to the
 * combined solid whatever their place among the children.
 *
 * csg_open reads the keyword and the '{' and pushes the block on
 * P->open; csg_close reads the '}' and combines the children that wait
 * on P->kid into P->result.  parse_solid_expr reads what comes between. */
static NOINLINE vc_status csg_open(parser *P)
{
	parse_open o;
	o.kind = P->ls.t.kind;
	o.line = P->ls.t.line;
	o.col = P->ls.t.col;
	o.ibase = P->nitem;
	o.kbase = P->nkid;
	vc_status st;
	if ((st = parse_next(P)) != VC_OK)
		return st;
	o.oline = P->ls.t.line;
	o.ocol = P->ls.t.col;
	if ((st = parse_expect(P, TK_LBRACE, "'{'")) != VC_OK)
		return st;
	if (!lex_grow((void **)&P->open, &P->opensize, P->nopen + 1,
	              sizeof *P->open))
		return parse_no_memory(P);
	P->open[P->nopen++] = o;
	return VC_OK;
}

static NOINLINE vc_status csg_close(parser *P)
{
	const parse_open o = P->open[--P->nopen];
	vc_status st;
	if ((st = parse_check_match(P, o.oline, o.ocol)) != VC_OK)
		return st;
	if (P->nkid == o.kbase)
		return parse_error(P, VC_ERR_SYNTAX, o.line, o.col,
		                   "'%s' needs at least one solid",
		                   lex_reserved_word(o.kind));
	vc_op op = o.kind == TK_UNION ? VC_UNION
	         : o.kind == TK_INTERSECTION ? VC_INTERSECTION : VC_DIFFERENCE;
	st = vc_csg_n(P->scene, op, P->kid + o.kbase, P->nkid - o.kbase,
	              &P->result);
	if (st != VC_OK)
		return parse_relay(P, st, o.line, o.col);
	P->nkid = o.kbase;
	return parse_apply_items(P, o.ibase, NULL);
}

/* reference = NAME [ "{" { item } "}" ] .
 * Names are visible from the end of their definition on.  with_block is
 * 0 in an object statement, whose block is the object's. */
NOINLINE vc_status parse_reference(parser *P, int with_block)
{
	const lex_token name = P->ls.t;
	const name_entry *e = names_find(&P->solids, name.text, name.len);
	vc_status st;
	if (!e) {
		char shown[LEX_SHOW_MAX + 3];
		return parse_error(P, VC_ERR_SYNTAX, name.line, name.col,
		                   "undefined solid %s",
		                   lex_show(&name, shown, sizeof shown));
	}
	P->result = e->value;
	if ((st = parse_next(P)) != VC_OK)
		return st;
	if (!with_block || !parse_check(P, TK_LBRACE))
		return VC_OK;
	return parse_item_block(P, TK_NAME, name.text, name.len, NULL);
}

/* A solid that needs no block of its own: a primitive or a reference,
 * into P->result; or the error for what cannot start a solid. */
static NOINLINE vc_status leaf(parser *P)
{
	switch (P->ls.t.kind) {
	case TK_SPHERE:   return primitive(P, &spec_sphere);
	case TK_CYLINDER: return primitive(P, &spec_cylinder);
	case TK_CONE:     return primitive(P, &spec_cone);
	case TK_BOX:      return primitive(P, &spec_box);
	case TK_PLANE:    return primitive(P, &spec_plane);
	case TK_NAME:     return parse_reference(P, 1);
	default:          return parse_error_near(P, "solid expected");
	}
}

/* A solid is built, into P->result: the outermost one of the rule, whose
 * open blocks begin at base, is its result (*end 1), any other a child of
 * the innermost open block. */
static vc_status solid_done(parser *P, size_t base, int *end)
{
	P->depth--;
	*end = P->nopen == base;
	return *end ? VC_OK : push_kid(P, P->result);
}

/* solidexpr = sphere | cylinder | cone | box | plane | csg | reference .
 * One loop for any nesting: the open CSG blocks wait on P->open and their
 * children on P->kid, so the C stack stays the same at every depth (the
 * heap holds a few dozen bytes a level).  A solid is started at its first
 * token, and the depth counts the solids started and not finished. */
vc_status parse_solid_expr(parser *P)
{
	const size_t base = P->nopen;
	vc_status st;
	for (;;) {
		/* start a solid at the current token */
		if (++P->depth > PARSE_MAXDEPTH)
			return parse_error(P, VC_ERR_LIMIT, P->ls.t.line, P->ls.t.col,
			                   "nesting too deep (limit %d)",
			                   PARSE_MAXDEPTH);
		const int k = P->ls.t.kind;
		if (k == TK_UNION || k == TK_INTERSECTION || k == TK_DIFFERENCE) {
			if ((st = csg_open(P)) != VC_OK)
				return st;
		} else {
			int end;
			if ((st = leaf(P)) != VC_OK
			    || (st = solid_done(P, base, &end)) != VC_OK || end)
				return st;
		}
		/* the rest of the innermost open block, up to a child solid */
		for (;;) {
			const int kk = P->ls.t.kind;
			if (parse_starts_solid(kk))
				break;
			if (parse_is_item(kk)) {
				st = parse_item(P, P->open[P->nopen - 1].ibase);
			} else if (parse_is_stray(kk)) {
				st = parse_unexpected(P, P->open[P->nopen - 1].kind,
				                      NULL, 0);
			} else {
				int end;
				if ((st = csg_close(P)) != VC_OK
				    || (st = solid_done(P, base, &end)) != VC_OK || end)
					return st;
			}
			if (st != VC_OK)
				return st;
		}
	}
}
