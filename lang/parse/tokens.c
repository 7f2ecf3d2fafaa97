/*
 * tokens.c - what every rule of the scene parser uses: the errors,
 * recorded on the scene at a place, and the current token, its
 * consumption and its classes.
 */
#include <stdarg.h>
#include <stdio.h>

#include "parser.h"

/* ---- errors -------------------------------------------------------------- */

/* Records an error at a place; the message gets no place of its own. */
NOINLINE vc_status parse_error(parser *P, vc_status st, int line, int col,
                               const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	st = lex_vfail(P->scene, st, P->file, line, col, fmt, ap);
	va_end(ap);
	return st;
}

/* "<what> near 'token'" at the current token. */
NOINLINE vc_status parse_error_near(parser *P, const char *what)
{
	char shown[LEX_SHOW_MAX + 3];
	const lex_token *t = &P->ls.t;
	return parse_error(P, VC_ERR_SYNTAX, t->line, t->col, "%s near %s", what,
	                   lex_show(t, shown, sizeof shown));
}

/* "unexpected 'token'", or "unexpected 'token' in <where>" where the
 * construct is a keyword (kind) or, for kind TK_NAME, a solid's name. */
NOINLINE vc_status parse_unexpected(parser *P, int kind, const char *name,
                                    size_t len)
{
	char shown[LEX_SHOW_MAX + 3], where[LEX_SHOW_MAX + 3];
	const lex_token *t = &P->ls.t;
	lex_show(t, shown, sizeof shown);
	if (kind == TK_EOF)
		return parse_error(P, VC_ERR_SYNTAX, t->line, t->col, "unexpected %s",
		                   shown);
	if (kind == TK_NAME)
		lex_show_text(name, len, where, sizeof where);
	else
		snprintf(where, sizeof where, "%s", lex_reserved_word(kind));
	return parse_error(P, VC_ERR_SYNTAX, t->line, t->col, "unexpected %s in %s",
	                   shown, where);
}

/* Passes on the lexer's error. */
NOINLINE vc_status parse_lex_failed(parser *P)
{
	const lex_state *ls = &P->ls;
	return parse_error(P, ls->status, ls->err_line, ls->err_col, "%s",
	                   ls->err_msg);
}

/* Puts a builder's failure at a place in the text: the builder recorded
 * its message without one. */
NOINLINE vc_status parse_relay(parser *P, vc_status st, int line, int col)
{
	return lex_relay(P->scene, st, P->file, line, col);
}

NOINLINE vc_status parse_no_memory(parser *P)
{
	return parse_error(P, VC_ERR_NOMEM, P->ls.t.line, P->ls.t.col,
	                   "out of memory");
}

/* ---- tokens -------------------------------------------------------------- */

vc_status parse_next(parser *P)
{
	return lex_next(&P->ls) == VC_OK ? VC_OK : parse_lex_failed(P);
}

int parse_check(const parser *P, int kind)
{
	return P->ls.t.kind == kind;
}

/* Consumes the current token when it is of kind; whether it was. */
static int accept(parser *P, int kind, vc_status *st)
{
	if (!parse_check(P, kind))
		return 0;
	*st = parse_next(P);
	return 1;
}

/* Consumes a token of kind, or fails with "<what> expected near ...". */
NOINLINE vc_status parse_expect(parser *P, int kind, const char *what)
{
	vc_status st;
	if (accept(P, kind, &st))
		return st;
	char msg[48];
	snprintf(msg, sizeof msg, "%s expected", what);
	return parse_error_near(P, msg);
}

/* The '}' closing the '{' at (line, col).  Lua style: when the opener is
 * on another line, the message says where it is. */
NOINLINE vc_status parse_check_match(parser *P, int line, int col)
{
	vc_status st;
	if (accept(P, TK_RBRACE, &st))
		return st;
	if (P->ls.t.line == line)
		return parse_error_near(P, "'}' expected");
	char msg[80];
	snprintf(msg, sizeof msg, "'}' expected (to close '{' at line %d col %d)",
	         line, col);
	return parse_error_near(P, msg);
}

static int is_word(int kind)
{
	return kind == TK_NAME
	    || (kind >= LEX_FIRST_RESERVED && kind <= LEX_LAST_RESERVED);
}

/* A word that has no business in a block: reported as "unexpected 'w' in
 * <block>".  Words that can only start a statement are left out: in a
 * block they most likely mean a forgotten '}', so the block ends there
 * and the missing brace is reported against its opener. */
int parse_is_stray(int kind)
{
	switch (kind) {
	case TK_IMAGE: case TK_BACKGROUND: case TK_SHADOWS: case TK_CAMERA:
	case TK_LIGHT: case TK_SOLID: case TK_OBJECT: case TK_MAX_DEPTH:
	case TK_CUTOFF:
		return 0;
	default:
		return is_word(kind);
	}
}

int parse_is_item(int kind)
{
	return kind == TK_TRANSLATE || kind == TK_ROTATE || kind == TK_SCALE
	    || kind == TK_COLOR || kind == TK_MATERIAL;
}

int parse_starts_solid(int kind)
{
	switch (kind) {
	case TK_SPHERE: case TK_CYLINDER: case TK_CONE: case TK_BOX:
	case TK_PLANE: case TK_UNION: case TK_INTERSECTION: case TK_DIFFERENCE:
	case TK_NAME:
		return 1;
	default:
		return 0;
	}
}
