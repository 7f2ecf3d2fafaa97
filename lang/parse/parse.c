/*
 * parse.c - the parser of the scene language (lang/GRAMMAR.md), top-down
 * with one token of lookahead: its entry points.  It builds the scene
 * through the public builder of vecino.h only, then compiles it.
 *
 * Shape: one function per grammar rule, its production in the comment
 * above it; the current token in P->ls.t; nesting kept on heap stacks,
 * not in C recursion (solid.c).  The rules live by concern: numbers,
 * items and blocks in block.c, solids in solid.c, statements in stat.c;
 * the helpers for errors and tokens in tokens.c, the name tables in
 * names.c.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"  /* for VC_API only: lang/ uses the public API */
#include "parser.h"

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
	P.trace[0] = VC_DEFAULT_TRACE_DEPTH;
	P.trace[1] = VC_DEFAULT_CUTOFF;
	st = lex_init(&P.ls, text, len);
	st = st != VC_OK ? parse_lex_failed(&P) : parse_scene(&P);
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

/* vc_scene_parse() as lex_parse_file() calls it (no options). */
static vc_status parse_text(vc_scene *scene, const char *text, size_t len,
                            const char *name, const void *ctx)
{
	(void)ctx;
	return vc_scene_parse(scene, text, len, name);
}

VC_API vc_status vc_scene_parse_file(vc_scene *scene, FILE *f,
                                     const char *name)
{
	return lex_parse_file(scene, f, name, PARSE_MAXINPUT, "scene",
	                      parse_text, NULL);
}
