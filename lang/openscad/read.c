/*
 * read.c - the syntax of OpenSCAD's CSG export: the text read into the
 * flat tree of calls (P->node), their arguments (P->arg) and the values
 * (P->val), checking nothing but the syntax.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

int osc_grow(void **arr, size_t *size, size_t need, size_t elem)
{
	if (need <= *size)
		return 1;
	size_t n = *size ? *size : 16;
	while (n < need)
		n *= 2;
	if (n > SIZE_MAX / elem || n > INT32_MAX)
		return 0;
	void *p = realloc(*arr, n * elem);
	if (!p)
		return 0;
	*arr = p;
	*size = n;
	return 1;
}

/* A new value of kind at the current token; its index in P->vres. */
static NOINLINE vc_status new_value(osc_parser *P, int kind)
{
	if (!osc_grow((void **)&P->val, &P->valsize, P->nval + 1, sizeof *P->val))
		return osc_no_memory(P);
	osc_value *v = &P->val[P->nval];
	memset(v, 0, sizeof *v);
	v->kind = kind;
	v->text = P->t.text;
	v->line = P->t.line;
	v->col = P->t.col;
	v->first = v->next = -1;
	P->vres = (int32_t)P->nval++;
	return VC_OK;
}

/* Ends value vi at the last token consumed. */
static void end_value(osc_parser *P, int32_t vi)
{
	osc_value *v = &P->val[vi];
	v->len = (size_t)(P->prev_end - v->text);
}

static vc_status value(osc_parser *P);

/* vector = "[" [ value { "," value } [ "," ] ] "]" .
 * range  = "[" value ":" value [ ":" value ] "]" .
 * Elements are chained through their next field.  On the recursive
 * path, as value() is. */
static vc_status vector(osc_parser *P, int32_t vi)
{
	const int line = P->t.line, col = P->t.col;
	int32_t last = -1;
	int sep = OT_COMMA;
	vc_status st;
	if ((st = osc_next(P)) != VC_OK)
		return st;
	while (!osc_check(P, OT_RBRACKET)) {
		if ((st = value(P)) != VC_OK)
			return st;
		if (last < 0)
			P->val[vi].first = P->vres;
		else
			P->val[last].next = P->vres;
		last = P->vres;
		if (++P->val[vi].n == 1 && osc_check(P, OT_COLON)) {
			P->val[vi].kind = V_RANGE;
			sep = OT_COLON;
		}
		if (!osc_check(P, sep) || (sep == OT_COLON && P->val[vi].n == 3))
			break;
		if ((st = osc_next(P)) != VC_OK)
			return st;
		if (sep == OT_COLON && osc_check(P, OT_RBRACKET))
			return osc_error_near(P, "value expected");
	}
	return osc_check_match(P, OT_RBRACKET, line, col);
}

/* The value of the word t, already consumed: true, false, undef, inf
 * (what OpenSCAD writes for 1/0) or nan (0/0), times sign for the last
 * two.  Returns 0 for any other word. */
static int word_value(osc_value *v, const osc_token *t, double sign)
{
	static const char *const w[] = { "true", "false", "undef", "inf", "nan" };
	int i = 0;
	while (i < 5 && !(t->len == strlen(w[i]) && memcmp(t->text, w[i], t->len) == 0))
		i++;
	switch (i) {
	case 0: case 1: v->kind = V_BOOL; v->num = i == 0; return 1;
	case 2: v->kind = V_UNDEF; return 1;
	case 3: v->num = sign * HUGE_VAL; return 1;
	case 4: v->num = NAN; return 1;
	default: return 0;
	}
}

/* A value that is not a vector, into P->vres.  When word is not NULL, the
 * value is that word, already consumed. */
static NOINLINE vc_status scalar(osc_parser *P, const osc_token *word)
{
	vc_status st;
	if ((st = new_value(P, V_NUMBER)) != VC_OK)
		return st;
	const int32_t vi = P->vres;
	osc_value *v = &P->val[vi];
	if (word) {
		v->text = word->text;
		v->line = word->line;
		v->col = word->col;
		if (!word_value(v, word, 1)) {
			char shown[LEX_SHOW_MAX + 3];
			return osc_error(P, VC_ERR_SYNTAX, word->line, word->col,
			                 "value expected near %s",
			                 osc_show_token(word, shown, sizeof shown));
		}
	} else {
		double sign = 1;
		if (osc_check(P, OT_MINUS) || osc_check(P, OT_PLUS)) {
			sign = osc_check(P, OT_MINUS) ? -1 : 1;
			if ((st = osc_next(P)) != VC_OK)
				return st;
			if (!osc_check(P, OT_NUMBER) && !osc_check_word(P, "inf")
			    && !osc_check_word(P, "nan"))
				return osc_error_near(P, "number expected");
		}
		if (osc_check(P, OT_NUMBER))
			v->num = sign * P->t.num;
		else if (osc_check(P, OT_STRING))
			v->kind = V_STRING;
		else if (!osc_check(P, OT_NAME) || !word_value(v, &P->t, sign))
			return osc_error_near(P, "value expected");
		if ((st = osc_next(P)) != VC_OK)
			return st;
	}
	end_value(P, vi);
	P->vres = vi;
	return VC_OK;
}

static NOINLINE vc_status too_deep(osc_parser *P)
{
	return osc_error(P, VC_ERR_LIMIT, P->t.line, P->t.col,
	                 "nesting too deep (limit %d)", OSC_MAXDEPTH);
}

/* value = [ "+" | "-" ] ( NUMBER | "inf" | "nan" ) | "true" | "false"
 *       | "undef" | STRING | vector | range .
 * Its index in P->vres. */
static vc_status value(osc_parser *P)
{
	vc_status st;
	if (++P->vdepth > OSC_MAXDEPTH)
		return too_deep(P);
	if (!osc_check(P, OT_LBRACKET)) {
		st = scalar(P, NULL);
	} else if ((st = new_value(P, V_VECTOR)) == VC_OK) {
		const int32_t vi = P->vres;
		if ((st = vector(P, vi)) == VC_OK) {
			end_value(P, vi);
			P->vres = vi;
		}
	}
	P->vdepth--;
	return st;
}

/* arguments = [ argument { "," argument } [ "," ] ] .
 * argument  = [ NAME "=" ] value .
 * A name not followed by '=' is a value (true, undef...). */
static NOINLINE vc_status arguments(osc_parser *P, int32_t ni)
{
	vc_status st;
	P->node[ni].arg = (int32_t)P->narg;
	while (!osc_check(P, OT_RPAREN) && !osc_check(P, OT_EOF)) {
		if (!osc_grow((void **)&P->arg, &P->argsize, P->narg + 1, sizeof *P->arg))
			return osc_no_memory(P);
		osc_arg a = { NULL, 0, P->t.line, P->t.col, -1 };
		const osc_token name = P->t;
		const osc_token *word = NULL;
		if (osc_check(P, OT_NAME)) {
			if ((st = osc_next(P)) != VC_OK)
				return st;
			if (osc_check(P, OT_EQUALS)) {
				a.name = name.text;
				a.len = name.len;
				if ((st = osc_next(P)) != VC_OK)
					return st;
			} else {
				word = &name;
			}
		}
		if ((st = word ? scalar(P, word) : value(P)) != VC_OK)
			return st;
		a.value = P->vres;
		P->arg[P->narg++] = a;
		P->node[ni].nargs++;
		if (!osc_check(P, OT_COMMA))
			break;
		if ((st = osc_next(P)) != VC_OK)
			return st;
	}
	return VC_OK;
}

/* Words of the OpenSCAD language that its CSG export never holds, because
 * exporting evaluates them: such a file is a .scad source. */
static int scad_word(const osc_token *t)
{
	static const char *const w[] = {
		"assert", "each", "echo", "else", "for", "function", "if",
		"include", "intersection_for", "let", "module", "use"
	};
	for (size_t i = 0; i < sizeof w / sizeof w[0]; i++)
		if (t->len == strlen(w[i]) && memcmp(t->text, w[i], t->len) == 0)
			return 1;
	return 0;
}

/* A new node for the call at the current name, last child of parent;
 * its index in P->nnode - 1. */
static NOINLINE vc_status new_node(osc_parser *P, int32_t parent, unsigned mods)
{
	if (!osc_grow((void **)&P->node, &P->nodesize, P->nnode + 1, sizeof *P->node))
		return osc_no_memory(P);
	int32_t ni = (int32_t)P->nnode++;
	osc_node *nd = &P->node[ni];
	nd->name = P->t.text;
	nd->len = P->t.len;
	nd->line = P->t.line;
	nd->col = P->t.col;
	nd->mods = mods;
	nd->arg = nd->nargs = 0;
	nd->child = nd->next = nd->tail = -1;
	osc_node *pa = &P->node[parent];
	if (pa->tail < 0)
		pa->child = ni;
	else
		P->node[pa->tail].next = ni;
	pa->tail = ni;
	if ((mods & MOD_ROOT) && P->disabled == 0 && P->root < 0)
		P->root = ni;
	return VC_OK;
}

/* What may not start a statement: "unexpected 't'", or after modifiers
 * "name expected"; a word of the .scad language. */
static NOINLINE vc_status bad_statement(osc_parser *P, unsigned mods)
{
	char shown[LEX_SHOW_MAX + 3];
	if (osc_check(P, OT_NAME))
		return osc_error(P, VC_ERR_SYNTAX, P->t.line, P->t.col,
		                 "unsupported OpenSCAD construct %s" OSC_SCAD_HINT,
		                 osc_show_token(&P->t, shown, sizeof shown));
	if (mods)
		return osc_error_near(P, "name expected");
	return osc_error(P, VC_ERR_SYNTAX, P->t.line, P->t.col, "unexpected %s",
	                 osc_show_token(&P->t, shown, sizeof shown));
}

static unsigned modifier(int kind)
{
	return kind == OT_BANG ? MOD_ROOT : kind == OT_HASH ? MOD_HIGHLIGHT
	     : kind == OT_PERCENT ? MOD_BACKGROUND
	     : kind == OT_STAR ? MOD_DISABLE : 0;
}

/* The call of node ni from its name to its ')'. */
static NOINLINE vc_status call(osc_parser *P, int32_t ni)
{
	vc_status st;
	if ((st = osc_next(P)) != VC_OK)
		return st;
	const int line = P->t.line, col = P->t.col;
	if (!osc_check(P, OT_LPAREN))
		return osc_error_near(P, "'(' expected");
	if ((st = osc_next(P)) != VC_OK || (st = arguments(P, ni)) != VC_OK)
		return st;
	return osc_check_match(P, OT_RPAREN, line, col);
}

/* statement = ";" | { modifier } call ( ";" | "{" { statement } "}"
 *                                     | statement ) .
 * modifier  = "!" | "#" | "%" | "*" .
 * call      = NAME "(" arguments ")" .
 * The statement becomes the last child of parent.  On the recursive
 * path: a small frame, the work in the helpers. */
static vc_status statement(osc_parser *P, int32_t parent)
{
	unsigned mods = 0, m;
	vc_status st;
	if (osc_check(P, OT_SEMI))
		return osc_next(P);
	if (++P->depth > OSC_MAXDEPTH)
		return too_deep(P);
	while ((m = modifier(P->t.kind)) != 0) {
		mods |= m;
		if ((st = osc_next(P)) != VC_OK)
			return st;
	}
	if (!osc_check(P, OT_NAME) || scad_word(&P->t))
		return bad_statement(P, mods);
	if ((st = new_node(P, parent, mods)) != VC_OK)
		return st;
	const int32_t ni = (int32_t)P->nnode - 1;
	if ((st = call(P, ni)) != VC_OK)
		return st;
	P->disabled += (mods & MOD_DISABLE) != 0;
	if (osc_check(P, OT_SEMI)) {
		st = osc_next(P);
	} else if (osc_check(P, OT_LBRACE)) {
		const int line = P->t.line, col = P->t.col;
		st = osc_next(P);
		while (st == VC_OK && !osc_check(P, OT_RBRACE) && !osc_check(P, OT_EOF))
			st = statement(P, ni);
		if (st == VC_OK)
			st = osc_check_match(P, OT_RBRACE, line, col);
	} else if (osc_check(P, OT_NAME) || modifier(P->t.kind)) {
		st = statement(P, ni);
	} else {
		st = osc_error_near(P, "';' expected");
	}
	P->disabled -= (mods & MOD_DISABLE) != 0;
	P->depth--;
	return st;
}

/* file = { statement } EOF . */
vc_status osc_file_rule(osc_parser *P)
{
	while (!osc_check(P, OT_EOF)) {
		vc_status st = statement(P, 0);
		if (st != VC_OK)
			return st;
	}
	return VC_OK;
}
