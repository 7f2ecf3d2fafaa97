/*
 * lex.c - the tokens of OpenSCAD's CSG export: names, numbers, strings
 * and punctuation, with // and block comments skipped.  The current
 * token is P->t; a lexer error leaves an end-of-input token.
 */
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

/* Lexer errors leave an end-of-input token, so a caller ignoring the
 * status still stops. */
static NOINLINE vc_status lex_fail(osc_parser *P, vc_status st, int line,
                                   int col, const char *fmt, const char *arg)
{
	P->t.kind = OT_EOF;
	P->t.text = "";
	P->t.len = 0;
	P->p = P->end;
	return osc_error(P, st, line, col, fmt, arg);
}

/* Skips blanks and comments (from // to the end of the line, and C
 * block comments, which do not nest); counts lines. */
static vc_status skip_blanks(osc_parser *P)
{
	const char *p = P->p, *end = P->end;
	for (;;) {
		while (p < end && lex_is_space((unsigned char)*p)) {
			if (*p == '\n') {
				P->line++;
				P->linestart = p + 1;
			}
			p++;
		}
		if (p + 1 < end && p[0] == '/' && p[1] == '/') {
			while (p < end && *p != '\n') {
				if (*p == '\0') {
					P->p = p;
					return lex_fail(P, VC_ERR_SYNTAX, P->line,
					                (int)(p - P->linestart) + 1,
					                "unexpected character '%s'", "\\x00");
				}
				p++;
			}
			continue;
		}
		if (p + 1 < end && p[0] == '/' && p[1] == '*') {
			const int line = P->line, col = (int)(p - P->linestart) + 1;
			p += 2;
			while (p < end && !(p[0] == '*' && p + 1 < end && p[1] == '/')) {
				if (*p == '\0') {
					P->p = p;
					return lex_fail(P, VC_ERR_SYNTAX, P->line,
					                (int)(p - P->linestart) + 1,
					                "unexpected character '%s'", "\\x00");
				}
				if (*p == '\n') {
					P->line++;
					P->linestart = p + 1;
				}
				p++;
			}
			if (p == end)
				return lex_fail(P, VC_ERR_SYNTAX, line, col, "%s",
				                "unfinished comment");
			p += 2;
			continue;
		}
		break;
	}
	P->p = p;
	return VC_OK;
}

/* The value of the number token text[0 .. len-1] (of the right shape) by
 * strtod, which reads the decimal point of the current locale: when the
 * host program set one other than '.', retry with it in place of the '.'.
 * Returns 0 when memory is short. */
static int convert_number(const char *text, size_t len, double *out)
{
	char small[64], *buf = small;
	if (len + 1 > sizeof small && !(buf = malloc(len + 1)))
		return 0;
	memcpy(buf, text, len);
	buf[len] = '\0';
	char *endp;
	double v = strtod(buf, &endp);
	if (endp != buf + len) {
		char *dot = strchr(buf, '.');
		const char *dp = localeconv()->decimal_point;
		if (dot && dp && dp[0] && !dp[1])
			*dot = dp[0];
		v = strtod(buf, &endp);
	}
	if (buf != small)
		free(buf);
	*out = v;
	return 1;
}

/* Reads the next token into P->t. */
NOINLINE vc_status osc_next(osc_parser *P)
{
	osc_token *t = &P->t;
	vc_status st;
	if (t->kind == OT_EOF && P->prev_end)
		return VC_OK;
	P->prev_end = t->text + t->len;
	if ((st = skip_blanks(P)) != VC_OK)
		return st;
	const char *p = P->p, *end = P->end;
	t->num = 0;
	t->text = p;
	t->line = P->line;
	t->col = (int)(p - P->linestart) + 1;
	if (p == end) {
		t->kind = OT_EOF;
		t->text = "";
		t->len = 0;
		return VC_OK;
	}
	unsigned char c = (unsigned char)*p;
	static const char punct[] = "()[]{},;=:+-!#%*";
	const char *q = c ? strchr(punct, c) : NULL;
	if (q) {
		t->kind = OT_LPAREN + (int)(q - punct);
		t->len = 1;
		P->p = p + 1;
		return VC_OK;
	}
	if (lex_is_alpha(c) || c == '$') {
		q = p + 1;
		while (q < end && lex_is_alnum((unsigned char)*q))
			q++;
		t->kind = OT_NAME;
		t->len = (size_t)(q - p);
		P->p = q;
		return VC_OK;
	}
	if (lex_is_digit(c) || (c == '.' && p + 1 < end && lex_is_digit((unsigned char)p[1]))) {
		/* The longest run that could belong to a number, so that "3x"
		 * or "1.2.3" is one malformed token. */
		q = lex_number_run(p, end);
		t->kind = OT_NUMBER;
		t->len = (size_t)(q - p);
		P->p = q;
		char shown[LEX_SHOW_MAX + 3];
		if (!lex_number_shape(p, t->len))
			return lex_fail(P, VC_ERR_SYNTAX, t->line, t->col,
			                "malformed number near %s",
			                lex_show_text(p, t->len, shown, sizeof shown));
		if (!convert_number(p, t->len, &t->num))
			return lex_fail(P, VC_ERR_NOMEM, t->line, t->col, "%s",
			                "out of memory");
		if (isinf(t->num))
			return lex_fail(P, VC_ERR_RANGE, t->line, t->col,
			                "number out of range near %s",
			                lex_show_text(p, t->len, shown, sizeof shown));
		return VC_OK;
	}
	if (c == '"') {
		/* Escapes are skipped, not decoded: no string is used for more
		 * than a message. */
		q = p + 1;
		int line = P->line;
		const char *ls = P->linestart;
		while (q < end && *q != '"') {
			if (*q == '\0')
				return lex_fail(P, VC_ERR_SYNTAX, line, (int)(q - ls) + 1,
				                "unexpected character '%s'", "\\x00");
			if (*q == '\\' && q + 1 < end && q[1] != '\0')
				q++;
			if (*q == '\n') {
				line++;
				ls = q + 1;
			}
			q++;
		}
		if (q == end)
			return lex_fail(P, VC_ERR_SYNTAX, t->line, t->col, "%s",
			                "unfinished string");
		P->line = line;
		P->linestart = ls;
		t->kind = OT_STRING;
		t->len = (size_t)(q + 1 - p);
		P->p = q + 1;
		return VC_OK;
	}
	char ch[8];
	if (c < 0x20 || c >= 0x7f)
		snprintf(ch, sizeof ch, "\\x%02x", (unsigned)c);
	else
		snprintf(ch, sizeof ch, "%c", c);
	return lex_fail(P, VC_ERR_SYNTAX, t->line, t->col,
	                "unexpected character '%s'", ch);
}

int osc_check(const osc_parser *P, int kind)
{
	return P->t.kind == kind;
}

/* Whether the current token is the name w. */
int osc_check_word(const osc_parser *P, const char *w)
{
	return P->t.kind == OT_NAME && P->t.len == strlen(w)
	    && memcmp(P->t.text, w, P->t.len) == 0;
}

static const char *tok_spelling(int kind)
{
	static const char *const s[] = {
		"<eof>", "name", "number", "string", "'('", "')'", "'['", "']'",
		"'{'", "'}'", "','", "';'", "'='", "':'", "'+'", "'-'", "'!'",
		"'#'", "'%'", "'*'"
	};
	return s[kind];
}

/* Consumes the closer of the opener at (line, col), or fails Lua-style,
 * naming the opener when it is on another line. */
NOINLINE vc_status osc_check_match(osc_parser *P, int closer, int line,
                                   int col)
{
	if (osc_check(P, closer))
		return osc_next(P);
	char msg[96];
	if (P->t.line == line)
		snprintf(msg, sizeof msg, "%s expected", tok_spelling(closer));
	else
		snprintf(msg, sizeof msg, "%s expected (to close %s at line %d col %d)",
		         tok_spelling(closer), tok_spelling(closer - 1), line, col);
	return osc_error_near(P, msg);
}
