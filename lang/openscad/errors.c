/*
 * errors.c - the OpenSCAD reader's errors: recorded on the scene at the
 * place of a token or a node, with the token shown as the scene
 * language's messages show it.
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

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

/* Tells the caller's warn callback of something at a place; nothing
 * inside '%' (only measured) or without a callback. */
NOINLINE void osc_warn(osc_parser *P, int line, int col, const char *fmt, ...)
{
	if (P->ghost || !P->opt.warn)
		return;
	char msg[256];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	P->opt.warn(P->opt.warn_ctx, P->file, line, col, msg);
}

/* Node ni is a construct vecino cannot render (why: NULL, or what of its
 * arguments it refuses): kept for the refusal or the warnings at the end,
 * and built as nothing meanwhile. */
NOINLINE vc_status osc_refuse(osc_parser *P, int32_t ni, const char *why)
{
	if (P->ghost) {
		P->quiet_refusals++;  /* for a measure that needs the whole */
		return VC_OK;
	}
	if (!lex_grow((void **)&P->refused, &P->refusedsize, P->nrefused + 1,
	              sizeof *P->refused))
		return osc_no_memory(P);
	osc_refusal r = { ni, why };
	P->refused[P->nrefused++] = r;
	return VC_OK;
}

/* What a refused node is called: "'text'" or "linear_extrude with twist". */
static void refusal_text(const osc_parser *P, const osc_refusal *r, char *buf,
                         size_t size)
{
	const osc_node *nd = &P->node[r->ni];
	char shown[LEX_SHOW_MAX + 3];
	lex_show_text(nd->name, nd->len, shown, sizeof shown);
	if (r->why)
		snprintf(buf, size, "%s %s", shown, r->why);
	else
		snprintf(buf, size, "%s", shown);
}

/* Constructs of the OpenSCAD language that its export writes as
 * multmatrix: seeing them means the file is a .scad source. */
static int scad_transform(const osc_node *nd)
{
	static const char *const w[] = { "mirror", "rotate", "scale", "translate" };
	for (size_t i = 0; i < sizeof w / sizeof w[0]; i++)
		if (nd->len == strlen(w[i]) && memcmp(nd->name, w[i], nd->len) == 0)
			return 1;
	return 0;
}

/* At the end of the build: when they are skipped, each refused
 * construct through warn; otherwise one error at the first that names
 * every distinct one, with its count and the first place of each. */
vc_status osc_refusals(osc_parser *P)
{
	char what[LEX_SHOW_MAX + 64], other[LEX_SHOW_MAX + 64];
	if (P->opt.skip_unsupported) {
		for (size_t i = 0; i < P->nrefused; i++) {
			const osc_node *nd = &P->node[P->refused[i].ni];
			refusal_text(P, &P->refused[i], what, sizeof what);
			osc_warn(P, nd->line, nd->col,
			         "skipped unsupported OpenSCAD construct %s", what);
		}
		return VC_OK;
	}
	if (P->nrefused == 0)
		return VC_OK;
	char msg[256];
	size_t len = 0, distinct = 0;
	for (size_t i = 0; i < P->nrefused; i++) {
		size_t count = 1, j;
		refusal_text(P, &P->refused[i], what, sizeof what);
		for (j = 0; j < i; j++) {
			refusal_text(P, &P->refused[j], other, sizeof other);
			if (strcmp(what, other) == 0)
				break;
		}
		if (j < i)
			continue;  /* named already */
		for (j = i + 1; j < P->nrefused; j++) {
			refusal_text(P, &P->refused[j], other, sizeof other);
			count += strcmp(what, other) == 0;
		}
		const osc_node *nd = &P->node[P->refused[i].ni];
		int k;
		if (distinct++ == 0)
			k = snprintf(msg, sizeof msg, "unsupported OpenSCAD construct %s",
			             what);
		else
			k = snprintf(msg + len, sizeof msg - len, "%s %s at %d:%d",
			             distinct == 2 ? "; also" : ",", what, nd->line,
			             nd->col);
		if (k < 0 || (size_t)k >= sizeof msg - len)
			break;  /* the message is full */
		len += (size_t)k;
		if (count > 1) {
			k = snprintf(msg + len, sizeof msg - len, " (%zu times)", count);
			if (k < 0 || (size_t)k >= sizeof msg - len)
				break;
			len += (size_t)k;
		}
	}
	const osc_node *first = &P->node[P->refused[0].ni];
	return osc_error(P, VC_ERR_SYNTAX, first->line, first->col, "%s%s", msg,
	                 scad_transform(first) ? OSC_SCAD_HINT : "");
}
