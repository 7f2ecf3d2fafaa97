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

/* A new value of kind at the current token; its index in P->vres. */
static NOINLINE vc_status new_value(osc_parser *P, int kind)
{
	if (!lex_grow((void **)&P->val, &P->valsize, P->nval + 1, sizeof *P->val))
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

/* A vector or range at its '[': a new value, pushed on P->vopen. */
static NOINLINE vc_status vector_open(osc_parser *P)
{
	vc_status st;
	if (P->nvopen >= OSC_MAXDEPTH)
		return too_deep(P);
	if (!lex_grow((void **)&P->vopen, &P->vopensize, P->nvopen + 1,
	              sizeof *P->vopen))
		return osc_no_memory(P);
	if ((st = new_value(P, V_VECTOR)) != VC_OK)
		return st;
	osc_vopen o = { P->vres, -1, OT_COMMA, P->t.line, P->t.col };
	P->vopen[P->nvopen++] = o;
	return osc_next(P);
}

/* The innermost open vector at its ']': ends and pops it, into P->vres. */
static NOINLINE vc_status vector_close(osc_parser *P)
{
	const osc_vopen o = P->vopen[--P->nvopen];
	vc_status st;
	if ((st = osc_check_match(P, OT_RBRACKET, o.line, o.col)) != VC_OK)
		return st;
	end_value(P, o.vi);
	P->vres = o.vi;
	return VC_OK;
}

/* value  = [ "+" | "-" ] ( NUMBER | "inf" | "nan" ) | "true" | "false"
 *        | "undef" | STRING | vector | range .
 * vector = "[" [ value { "," value } [ "," ] ] "]" .
 * range  = "[" value ":" value [ ":" value ] "]" .
 * Its index in P->vres; the elements of a vector are chained through
 * their next field.  One loop for any nesting: the open vectors wait on
 * P->vopen, so the C stack is the same at every depth.  Vectors nest at
 * most OSC_MAXDEPTH deep, and the '[' beyond is the error's place. */
static vc_status value(osc_parser *P)
{
	const size_t base = P->nvopen;
	vc_status st;
	for (;;) {
		/* a value at the current token */
		if (osc_check(P, OT_LBRACKET)) {
			if ((st = vector_open(P)) != VC_OK)
				return st;
			if (!osc_check(P, OT_RBRACKET))
				continue;
			if ((st = vector_close(P)) != VC_OK)
				return st;
		} else if ((st = scalar(P, NULL)) != VC_OK) {
			return st;
		}
		/* P->vres is done: an element of the innermost open vector,
		 * which may end with it */
		for (;;) {
			if (P->nvopen == base)
				return VC_OK;
			osc_vopen *o = &P->vopen[P->nvopen - 1];
			osc_value *v = &P->val[o->vi];
			if (o->last < 0)
				v->first = P->vres;
			else
				P->val[o->last].next = P->vres;
			o->last = P->vres;
			if (++v->n == 1 && osc_check(P, OT_COLON)) {
				v->kind = V_RANGE;
				o->sep = OT_COLON;
			}
			if (osc_check(P, o->sep) && !(o->sep == OT_COLON && v->n == 3)) {
				if ((st = osc_next(P)) != VC_OK)
					return st;
				if (o->sep == OT_COLON && osc_check(P, OT_RBRACKET))
					return osc_error_near(P, "value expected");
				if (!osc_check(P, OT_RBRACKET))
					break;  /* the next element */
			}
			if ((st = vector_close(P)) != VC_OK)
				return st;
		}
	}
}

/* arguments = [ argument { "," argument } [ "," ] ] .
 * argument  = [ NAME "=" ] value .
 * A name not followed by '=' is a value (true, undef...). */
static NOINLINE vc_status arguments(osc_parser *P, int32_t ni)
{
	vc_status st;
	P->node[ni].arg = (int32_t)P->narg;
	while (!osc_check(P, OT_RPAREN) && !osc_check(P, OT_EOF)) {
		if (!lex_grow((void **)&P->arg, &P->argsize, P->narg + 1, sizeof *P->arg))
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
	if (!lex_grow((void **)&P->node, &P->nodesize, P->nnode + 1, sizeof *P->node))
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

/* The call at the current token, a child of parent: its modifiers,
 * name and arguments, up to its ')'.  Counts in P->depth and, for '*',
 * P->disabled until call_end. */
static NOINLINE vc_status call_begin(osc_parser *P, int32_t parent,
                                     unsigned *mods)
{
	unsigned m;
	vc_status st;
	*mods = 0;
	if (++P->depth > OSC_MAXDEPTH)
		return too_deep(P);
	while ((m = modifier(P->t.kind)) != 0) {
		*mods |= m;
		if ((st = osc_next(P)) != VC_OK)
			return st;
	}
	if (!osc_check(P, OT_NAME) || scad_word(&P->t))
		return bad_statement(P, *mods);
	if ((st = new_node(P, parent, *mods)) != VC_OK)
		return st;
	if ((st = call(P, (int32_t)P->nnode - 1)) != VC_OK)
		return st;
	P->disabled += (*mods & MOD_DISABLE) != 0;
	return VC_OK;
}

/* The end of the call that call_begin began, with mods. */
static void call_end(osc_parser *P, unsigned mods)
{
	P->disabled -= (mods & MOD_DISABLE) != 0;
	P->depth--;
}

/* statement = ";" | { modifier } call ( ";" | "{" { statement } "}"
 *                                     | statement ) .
 * modifier  = "!" | "#" | "%" | "*" .
 * call      = NAME "(" arguments ")" .
 * One top-level statement, a child of node 0.  One loop for any nesting:
 * the calls whose children are being read wait on P->open, so the C
 * stack is the same at every depth. */
static vc_status statement(osc_parser *P)
{
	const size_t base = P->nopen;
	vc_status st;
	for (;;) {
		/* a statement at the current token */
		if (osc_check(P, OT_SEMI)) {
			if ((st = osc_next(P)) != VC_OK)
				return st;
		} else {
			const int32_t parent = P->nopen > base
			                     ? P->open[P->nopen - 1].ni : 0;
			osc_open o = { (int32_t)P->nnode, 0, 0, 0, 0 };
			if ((st = call_begin(P, parent, &o.mods)) != VC_OK)
				return st;
			if (osc_check(P, OT_SEMI)) {
				if ((st = osc_next(P)) != VC_OK)
					return st;
				call_end(P, o.mods);
			} else {
				if (osc_check(P, OT_LBRACE)) {
					o.brace = 1;
					o.line = P->t.line;
					o.col = P->t.col;
					if ((st = osc_next(P)) != VC_OK)
						return st;
				} else if (!osc_check(P, OT_NAME) && !modifier(P->t.kind)) {
					return osc_error_near(P, "';' expected");
				}
				if (!lex_grow((void **)&P->open, &P->opensize,
				              P->nopen + 1, sizeof *P->open))
					return osc_no_memory(P);
				P->open[P->nopen++] = o;
				if (!o.brace)
					continue;  /* its one child */
			}
		}
		/* what the statement completes: a call whose one child it was,
		 * a block at its '}' */
		for (;;) {
			if (P->nopen == base)
				return VC_OK;
			const osc_open *o = &P->open[P->nopen - 1];
			if (o->brace) {
				if (!osc_check(P, OT_RBRACE) && !osc_check(P, OT_EOF))
					break;  /* the next statement of the block */
				if ((st = osc_check_match(P, OT_RBRACE, o->line,
				                          o->col)) != VC_OK)
					return st;
			}
			call_end(P, o->mods);
			P->nopen--;
		}
	}
}

/* file = { statement } EOF . */
vc_status osc_file_rule(osc_parser *P)
{
	while (!osc_check(P, OT_EOF)) {
		vc_status st = statement(P);
		if (st != VC_OK)
			return st;
	}
	return VC_OK;
}
