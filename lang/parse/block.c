/*
 * block.c - the scene parser's values: numbers, vectors, the items
 * (transforms and paints) a block may hold, and blocks of keyword-value
 * pairs checked against a block_spec.
 */
#include <stdio.h>
#include <string.h>

#include "parser.h"

/* NUMBER */
vc_status parse_number(parser *P, double *out)
{
	if (!parse_check(P, TK_NUMBER))
		return parse_error_near(P, "number expected");
	*out = P->ls.t.num;
	return parse_next(P);
}

/* vec3 = NUMBER NUMBER NUMBER . */
vc_status parse_vec3(parser *P, double v[3])
{
	vc_status st = VC_OK;
	for (int i = 0; i < 3 && st == VC_OK; i++)
		st = parse_number(P, &v[i]);
	return st;
}

static int is_paint(int kind)
{
	return kind == TK_COLOR || kind == TK_MATERIAL;
}

/* Applies the items P->item[base ..] to P->result in order and drops them.
 * For an object (objmat non-NULL) a paint sets *objmat instead. */
NOINLINE vc_status parse_apply_items(parser *P, size_t base,
                                     vc_material *objmat)
{
	for (size_t i = base; i < P->nitem; i++) {
		const parse_pending *it = &P->item[i];
		vc_solid a = P->result;
		vc_status st = VC_OK;
		switch (it->kind) {
		case TK_TRANSLATE:
			st = vc_translate(P->scene, a, it->v, &P->result);
			break;
		case TK_ROTATE:
			st = vc_rotate(P->scene, a, it->v, &P->result);
			break;
		case TK_SCALE:
			st = vc_scale(P->scene, a, it->v, &P->result);
			break;
		default:  /* a paint */
			if (objmat)
				*objmat = it->mat;
			else
				st = vc_paint(P->scene, a, it->mat, &P->result);
			break;
		}
		if (st != VC_OK)
			return parse_relay(P, st, it->line, it->col);
	}
	P->nitem = base;
	return VC_OK;
}

/* ---- items --------------------------------------------------------------- */

/* item      = transform | "color" vec3 | "material" NAME .
 * transform = "translate" vec3 | "rotate" vec3
 *           | "scale" NUMBER [ NUMBER NUMBER ] .
 * The items of the open block are P->item[base ..]: one paint at most. */
NOINLINE vc_status parse_item(parser *P, size_t base)
{
	const lex_token kw = P->ls.t;
	const char *word = lex_reserved_word(kw.kind);
	vc_status st;
	if (is_paint(kw.kind)) {
		for (size_t i = base; i < P->nitem; i++) {
			int k = P->item[i].kind;
			if (k == kw.kind)
				return parse_error(P, VC_ERR_SYNTAX, kw.line, kw.col,
				                   "duplicate '%s'", word);
			if (is_paint(k))
				return parse_error(P, VC_ERR_SYNTAX, kw.line, kw.col,
				                   "'%s' conflicts with '%s'", word,
				                   lex_reserved_word(k));
		}
	}
	if (!lex_grow((void **)&P->item, &P->itemsize, P->nitem + 1, sizeof *P->item))
		return parse_no_memory(P);
	parse_pending it;
	memset(&it, 0, sizeof it);
	it.kind = kw.kind;
	it.mat = VC_NO_MATERIAL;
	it.line = kw.line;
	it.col = kw.col;
	if ((st = parse_next(P)) != VC_OK)
		return st;
	switch (kw.kind) {
	case TK_TRANSLATE:
	case TK_ROTATE:
		st = parse_vec3(P, it.v);
		break;
	case TK_SCALE:
		st = parse_number(P, &it.v[0]);
		if (st == VC_OK && parse_check(P, TK_NUMBER)) {
			if ((st = parse_number(P, &it.v[1])) == VC_OK)
				st = parse_number(P, &it.v[2]);
		} else {
			it.v[1] = it.v[2] = it.v[0];
		}
		if (st == VC_OK && (it.v[0] == 0 || it.v[1] == 0 || it.v[2] == 0))
			return parse_error(P, VC_ERR_RANGE, kw.line, kw.col,
			                   "scale: factors must be non-zero");
		break;
	case TK_COLOR: {
		double c[3];
		if ((st = parse_vec3(P, c)) != VC_OK)
			return st;
		if (c[0] < 0 || c[1] < 0 || c[2] < 0)
			return parse_error(P, VC_ERR_RANGE, kw.line, kw.col,
			                   "color: components must be >= 0");
		st = vc_material_new(P->scene, c, 1, 1, &it.mat);
		if (st != VC_OK)
			return parse_relay(P, st, kw.line, kw.col);
		break;
	}
	default: {  /* TK_MATERIAL */
		const lex_token *t = &P->ls.t;
		if (!parse_check(P, TK_NAME))
			return parse_error_near(P, "name expected");
		const name_entry *e = names_find(&P->materials, t->text, t->len);
		if (!e) {
			char shown[LEX_SHOW_MAX + 3];
			return parse_error(P, VC_ERR_SYNTAX, t->line, t->col,
			                   "undefined material %s",
			                   lex_show(t, shown, sizeof shown));
		}
		it.mat = e->value;
		st = parse_next(P);
		break;
	}
	}
	if (st != VC_OK)
		return st;
	P->item[P->nitem++] = it;
	return VC_OK;
}

/* "{" { item } "}" at the current '{', then the items applied to
 * P->result (for an object, objmat non-NULL, a paint sets *objmat).  A
 * stray word is "unexpected 'w' in <kind>", or in the solid's name for
 * kind TK_NAME. */
NOINLINE vc_status parse_item_block(parser *P, int kind, const char *name,
                                    size_t len, vc_material *objmat)
{
	const size_t base = P->nitem;
	const int oline = P->ls.t.line, ocol = P->ls.t.col;
	vc_status st;
	if ((st = parse_next(P)) != VC_OK)
		return st;
	while (parse_is_item(P->ls.t.kind))
		if ((st = parse_item(P, base)) != VC_OK)
			return st;
	if (parse_is_stray(P->ls.t.kind))
		return parse_unexpected(P, kind, name, len);
	if ((st = parse_check_match(P, oline, ocol)) != VC_OK)
		return st;
	return parse_apply_items(P, base, objmat);
}

/* The keyword-value pairs of a block: '{', pairs of spec (each keyword
 * once) and, when with_items, items, then '}'.  Fills val from the
 * defaults, sets bit i of *seen for each spec->param[i] given. */
NOINLINE vc_status parse_block(parser *P, const block_spec *spec,
                               double *val, unsigned *seen,
                               int with_items)
{
	size_t base = P->nitem, nval = 0;
	vc_status st;
	for (int i = 0; spec->param[i].tok; i++)
		nval += (size_t)spec->param[i].n;
	memcpy(val, spec->defaults, nval * sizeof *val);
	*seen = 0;
	const int oline = P->ls.t.line, ocol = P->ls.t.col;
	if ((st = parse_expect(P, TK_LBRACE, "'{'")) != VC_OK)
		return st;
	for (;;) {
		const lex_token *t = &P->ls.t;
		int i = 0;
		size_t off = 0;
		while (spec->param[i].tok && spec->param[i].tok != t->kind)
			off += (size_t)spec->param[i++].n;
		if (spec->param[i].tok) {
			if (*seen & (1u << i))
				return parse_error(P, VC_ERR_SYNTAX, t->line, t->col,
				                   "duplicate '%s'",
				                   lex_reserved_word(t->kind));
			*seen |= 1u << i;
			if ((st = parse_next(P)) != VC_OK)
				return st;
			for (int k = 0; k < spec->param[i].n; k++) {
				st = parse_number(P, &val[off + (size_t)k]);
				if (st != VC_OK)
					return st;
			}
		} else if (with_items && parse_is_item(t->kind)) {
			if ((st = parse_item(P, base)) != VC_OK)
				return st;
		} else if (parse_is_stray(t->kind)) {
			return parse_unexpected(P, spec->kind, NULL, 0);
		} else {
			break;
		}
	}
	return parse_check_match(P, oline, ocol);
}
