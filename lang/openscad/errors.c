/*
 * errors.c - the OpenSCAD reader's errors: recorded on the scene at the
 * place of a token or a node, with the token shown as the scene
 * language's messages show it.
 */
#include <stdarg.h>
#include <stdio.h>

#include "osc.h"

/* Records an error at a place.  Inside a '%' subtree nothing is recorded
 * (the subtree is only measured, and a failure leaves it out), except that
 * a shortage of memory is always reported. */
NOINLINE vc_status osc_error(osc_parser *P, vc_status st, int line,
                             int col, const char *fmt, ...)
{
	if (P->ghost && st != VC_ERR_NOMEM)
		return st;
	va_list ap;
	va_start(ap, fmt);
	st = lex_vfail(P->scene, st, P->file, line, col, fmt, ap);
	va_end(ap);
	return st;
}

char *osc_show_token(const osc_token *t, char *buf, size_t size)
{
	if (t->kind == OT_EOF) {
		snprintf(buf, size, "<eof>");
		return buf;
	}
	return lex_show_text(t->text, t->len, buf, size);
}

/* "<what> near 'token'" at the current token. */
NOINLINE vc_status osc_error_near(osc_parser *P, const char *what)
{
	char shown[LEX_SHOW_MAX + 3];
	return osc_error(P, VC_ERR_SYNTAX, P->t.line, P->t.col, "%s near %s",
	                 what, osc_show_token(&P->t, shown, sizeof shown));
}

NOINLINE vc_status osc_no_memory(osc_parser *P)
{
	return osc_error(P, VC_ERR_NOMEM, P->t.line, P->t.col, "out of memory");
}

/* Puts a builder's failure at a node (NULL: no place): the builder
 * recorded its message without one. */
NOINLINE vc_status osc_relay(osc_parser *P, vc_status st, const osc_node *nd)
{
	return lex_relay(P->scene, st, P->file, nd ? nd->line : 0,
	                 nd ? nd->col : 0);
}
