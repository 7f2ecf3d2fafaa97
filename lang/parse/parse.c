/*
 * parse.c - the recursive-descent parser of the scene language
 * (lang/GRAMMAR.md): its entry points, and the helpers for errors and
 * tokens that every rule uses.  It builds the scene through the public
 * builder of vecino.h only, then compiles it.
 *
 * Shape: one function per grammar rule, its production in the comment
 * above it; the current token in P->ls.t.  The rules live by concern:
 * numbers, items and blocks in block.c, solids in solid.c, statements in
 * stat.c, the name tables in names.c.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"  /* for VC_API only: lang/ uses the public API */
#include "parse.h"

/* ---- errors -------------------------------------------------------------- */

/* Records an error at a place; the message gets no place of its own. */
NOINLINE vc_status parse_error(parser *P, vc_status st, int line, int col,
                               const char *fmt, ...)
{
	char msg[256];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	return vc_scene_fail(P->scene, st, P->file, line, col, msg);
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
static NOINLINE vc_status lex_failed(parser *P)
{
	const lex_state *ls = &P->ls;
	return parse_error(P, ls->status, ls->err_line, ls->err_col, "%s",
	                   ls->err_msg);
}

/* Puts a builder's failure at a place in the text: the builder recorded
 * its message without one.  The message is copied first because recording
 * the new error releases the old one. */
NOINLINE vc_status parse_relay(parser *P, vc_status st, int line, int col)
{
	char msg[256];
	const vc_error *e = vc_scene_error(P->scene);
	const char *m = e && e->message && e->message[0] ? e->message
	                                                 : vc_status_str(st);
	snprintf(msg, sizeof msg, "%s", m);
	return vc_scene_fail(P->scene, st, P->file, line, col, msg);
}

NOINLINE vc_status parse_no_memory(parser *P)
{
	return parse_error(P, VC_ERR_NOMEM, P->ls.t.line, P->ls.t.col,
	                   "out of memory");
}

/* ---- tokens -------------------------------------------------------------- */

vc_status parse_next(parser *P)
{
	return lex_next(&P->ls) == VC_OK ? VC_OK : lex_failed(P);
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
	case TK_LIGHT: case TK_SOLID: case TK_OBJECT:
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

/* ---- growable arrays ------------------------------------------------- */

int parse_grow(void **arr, size_t *size, size_t need, size_t elem)
{
	if (need <= *size)
		return 1;
	size_t n = *size ? *size : 16;
	while (n < need)
		n *= 2;
	if (n > SIZE_MAX / elem)
		return 0;
	void *p = realloc(*arr, n * elem);
	if (!p)
		return 0;
	*arr = p;
	*size = n;
	return 1;
}

/* ---- entry points ------------------------------------------------------- */

VC_API vc_status vc_scene_parse(vc_scene *scene, const char *text, size_t len,
                                const char *name)
{
	if (!scene)
		return VC_ERR_MISUSE;
	const char *file = name ? name : "<string>";
	vc_status st = lex_check_input(scene, text, len, file, PARSE_MAXINPUT);
	if (st != VC_OK)
		return st;
	parser P;
	memset(&P, 0, sizeof P);
	P.scene = scene;
	P.file = file;
	P.result = -1;
	st = lex_init(&P.ls, text, len);
	st = st != VC_OK ? lex_failed(&P) : parse_scene(&P);
	if (st == VC_OK && (st = vc_scene_compile(scene)) != VC_OK)
		parse_relay(&P, st, 0, 0);
	lex_free(&P.ls);
	free(P.item);
	free(P.kid);
	free(P.open);
	names_free(&P.solids);
	names_free(&P.materials);
	return st;
}

VC_API vc_status vc_scene_parse_file(vc_scene *scene, FILE *f,
                                     const char *name)
{
	return lex_parse_file(scene, f, name, PARSE_MAXINPUT, "scene",
	                      vc_scene_parse);
}
