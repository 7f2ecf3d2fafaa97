/*
 * openscad.c - the reader of the CSG tree that OpenSCAD exports
 * (`openscad -o model.csg model.scad`), described in lang/GRAMMAR.md,
 * "OpenSCAD input".  Like parse.c it builds the scene through the public
 * builder of vecino.h only, then compiles it.
 *
 * Two passes.  The parser checks the syntax only and reads the whole text
 * into three flat arrays linked by int32_t index: the calls (nodes, as a
 * first-child/next-sibling tree under node 0, the file), their arguments
 * and the argument values.  The builder then walks the model's root (the
 * first node marked '!', or else every top-level node) and makes the
 * solids.  Subtrees marked '*' or '%' are not part of the model, so what
 * they hold (even a construct vecino refuses) never fails the read; '%'
 * parts are still walked, without building anything, because OpenSCAD
 * frames them too.  The builder keeps each node's box as OpenSCAD bounds
 * it, and a last walk (frame_node) gathers the box OpenSCAD's preview
 * frames, for the default camera: OpenSCAD's after --viewall
 * --autocenter.
 *
 * Errors go through vc_scene_fail() with the place of the offending token
 * (syntax) or of the construct's name (values, unsupported constructs).
 */
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"  /* for VC_API only: lang/ uses the public API */
#include "lex.h"       /* lex_show_text, so that messages look alike */

#define OSC_MAXDEPTH 20000                  /* nested calls; nested vectors */
#define OSC_MAXINPUT ((size_t)256 << 20)    /* bytes of text */
#define OSC_MAXPARAM 8                      /* parameters of a construct */

#if defined(__GNUC__)
#define NOINLINE __attribute__((noinline))
#else
#define NOINLINE
#endif

/* ---- data ---------------------------------------------------------------- */

enum osc_tok {
	OT_EOF = 0, OT_NAME, OT_NUMBER, OT_STRING,
	OT_LPAREN, OT_RPAREN, OT_LBRACKET, OT_RBRACKET, OT_LBRACE, OT_RBRACE,
	OT_COMMA, OT_SEMI, OT_EQUALS, OT_COLON, OT_PLUS, OT_MINUS,
	OT_BANG, OT_HASH, OT_PERCENT, OT_STAR
};

typedef struct osc_token {
	int kind;            /* enum osc_tok */
	const char *text;    /* into the source; "" at the end of input */
	size_t len;
	int line, col;       /* 1-based; col counts bytes */
	double num;          /* the value of an OT_NUMBER */
} osc_token;

/* Modifier characters, as bits of osc_node.mods. */
enum { MOD_ROOT = 1, MOD_HIGHLIGHT = 2, MOD_BACKGROUND = 4, MOD_DISABLE = 8 };

typedef struct osc_node {
	const char *name;    /* into the source */
	size_t len;
	int line, col;       /* of the name */
	unsigned mods;       /* MOD_* */
	int32_t arg, nargs;  /* its arguments: arg[arg .. arg + nargs - 1] */
	int32_t child, next; /* first child, next sibling; -1 for none */
	int32_t tail;        /* last child, while parsing */
} osc_node;

typedef struct osc_arg {
	const char *name;    /* NULL for a positional argument */
	size_t len;
	int line, col;       /* of its first token */
	int32_t value;
} osc_arg;

enum { V_NUMBER, V_BOOL, V_UNDEF, V_STRING, V_VECTOR, V_RANGE };

typedef struct osc_value {
	int kind;            /* V_* */
	const char *text;    /* the value's whole text, for messages */
	size_t len;
	int line, col;       /* of its first token */
	double num;          /* V_NUMBER; 0 or 1 for V_BOOL */
	int32_t first, n;    /* V_VECTOR, V_RANGE: first element, count */
	int32_t next;        /* the next element of the enclosing vector */
} osc_value;

/* An axis-aligned box; empty when lo > hi on some axis. */
typedef struct osc_box {
	double lo[3], hi[3];
} osc_box;

/* The state of a node after building: built to a solid (inside '%', to
 * the box of one), and walked by frame_node() as a root of its own. */
enum { NS_SOLID = 1, NS_ROOTED = 2 };

/* What a built node is: a solid, or nothing at all (what an empty group
 * is: the empty set). */
#define NOTHING ((vc_solid)-1)

typedef struct osc_parser {
	vc_scene *scene;
	const char *file;             /* the name in error places */
	/* lexer */
	const char *p, *end;          /* the unread rest of the text */
	const char *linestart;
	int line;
	const char *prev_end;         /* the end of the last token consumed */
	osc_token t;                  /* the current token */
	/* the tree */
	osc_node *node; size_t nnode, nodesize;
	osc_arg *arg;   size_t narg, argsize;
	osc_value *val; size_t nval, valsize;
	int depth, vdepth;            /* of nested calls, of nested vectors */
	int32_t vres;                 /* the value the last value rule read */
	int disabled;                 /* open '*' subtrees while parsing */
	int32_t root;                 /* the first '!' node, or -1 */
	/* builder */
	vc_solid *kid; osc_box *kidbox; size_t nkid, kidsize;
	double *xf; size_t nxf, xfsize;  /* world matrices, 12 doubles each */
	int ghost;                    /* > 0 inside '%': boxes only, no errors */
	int32_t painter;              /* the color() node that paints, or -1 */
	vc_material paint;            /* with this */
	int has;                      /* whether the last built node is a solid */
	vc_solid result;              /* which one (NOTHING inside '%') */
	osc_box resbox;               /* and its box, as OpenSCAD bounds it */
	osc_box *nbox;                /* each built node's resbox */
	uint8_t *nstate;              /* each node: NS_* */
	int64_t fvisits;              /* frame_node() calls so far */
	osc_box frame;                /* everything OpenSCAD would frame */
	int64_t objects;
} osc_parser;

/* ---- errors -------------------------------------------------------------- */

/* Records an error at a place.  Inside a '%' subtree nothing is recorded
 * (the subtree is only measured, and a failure leaves it out), except that
 * a shortage of memory is always reported. */
static NOINLINE vc_status error_at(osc_parser *P, vc_status st, int line,
                                   int col, const char *fmt, ...)
{
	if (P->ghost && st != VC_ERR_NOMEM)
		return st;
	char msg[256];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	return vc_scene_fail(P->scene, st, P->file, line, col, msg);
}

static char *show_token(const osc_token *t, char *buf, size_t size)
{
	if (t->kind == OT_EOF) {
		snprintf(buf, size, "<eof>");
		return buf;
	}
	return lex_show_text(t->text, t->len, buf, size);
}

/* "<what> near 'token'" at the current token. */
static NOINLINE vc_status error_near(osc_parser *P, const char *what)
{
	char shown[LEX_SHOW_MAX + 3];
	return error_at(P, VC_ERR_SYNTAX, P->t.line, P->t.col, "%s near %s",
	                what, show_token(&P->t, shown, sizeof shown));
}

static NOINLINE vc_status no_memory(osc_parser *P)
{
	return error_at(P, VC_ERR_NOMEM, P->t.line, P->t.col, "out of memory");
}

/* Puts a builder's failure at a node: the builder recorded its message
 * without a place.  The message is copied first because recording the new
 * error releases the old one. */
static NOINLINE vc_status relay(osc_parser *P, vc_status st, const osc_node *nd)
{
	char msg[256];
	const vc_error *e = vc_scene_error(P->scene);
	const char *m = e && e->message && e->message[0] ? e->message
	                                                 : vc_status_str(st);
	snprintf(msg, sizeof msg, "%s", m);
	return vc_scene_fail(P->scene, st, P->file, nd ? nd->line : 0,
	                     nd ? nd->col : 0, msg);
}

/* ---- lexer --------------------------------------------------------------- */

/* The language is defined over ASCII bytes, whatever the locale. */
static int is_digit(int c) { return c >= '0' && c <= '9'; }
static int is_alpha(int c)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
static int is_alnum(int c) { return is_alpha(c) || is_digit(c); }
static int is_space(int c)
{
	return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v'
	    || c == '\f';
}

/* Lexer errors leave an end-of-input token, so a caller ignoring the
 * status still stops. */
static NOINLINE vc_status lex_fail(osc_parser *P, vc_status st, int line,
                                   int col, const char *fmt, const char *arg)
{
	P->t.kind = OT_EOF;
	P->t.text = "";
	P->t.len = 0;
	P->p = P->end;
	return error_at(P, st, line, col, fmt, arg);
}

/* Skips blanks and comments (from // to the end of the line, and C
 * block comments, which do not nest); counts lines. */
static vc_status skip_blanks(osc_parser *P)
{
	const char *p = P->p, *end = P->end;
	for (;;) {
		while (p < end && is_space((unsigned char)*p)) {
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

/* Reads the next token into P->t.  Kept out of line: the recursive
 * parser calls it, and its buffers would swell their frames. */
static NOINLINE vc_status next(osc_parser *P)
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
	if (is_alpha(c) || c == '$') {
		q = p + 1;
		while (q < end && is_alnum((unsigned char)*q))
			q++;
		t->kind = OT_NAME;
		t->len = (size_t)(q - p);
		P->p = q;
		return VC_OK;
	}
	if (is_digit(c) || (c == '.' && p + 1 < end && is_digit((unsigned char)p[1]))) {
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

static int check(const osc_parser *P, int kind)
{
	return P->t.kind == kind;
}

/* Whether the current token is the name w. */
static int check_word(const osc_parser *P, const char *w)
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
static NOINLINE vc_status check_match(osc_parser *P, int closer, int line,
                                      int col)
{
	if (check(P, closer))
		return next(P);
	char msg[96];
	if (P->t.line == line)
		snprintf(msg, sizeof msg, "%s expected", tok_spelling(closer));
	else
		snprintf(msg, sizeof msg, "%s expected (to close %s at line %d col %d)",
		         tok_spelling(closer), tok_spelling(closer - 1), line, col);
	return error_near(P, msg);
}

/* ---- the tree ------------------------------------------------------------ */

static int grow(void **arr, size_t *size, size_t need, size_t elem)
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
	if (!grow((void **)&P->val, &P->valsize, P->nval + 1, sizeof *P->val))
		return no_memory(P);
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
	if ((st = next(P)) != VC_OK)
		return st;
	while (!check(P, OT_RBRACKET)) {
		if ((st = value(P)) != VC_OK)
			return st;
		if (last < 0)
			P->val[vi].first = P->vres;
		else
			P->val[last].next = P->vres;
		last = P->vres;
		if (++P->val[vi].n == 1 && check(P, OT_COLON)) {
			P->val[vi].kind = V_RANGE;
			sep = OT_COLON;
		}
		if (!check(P, sep) || (sep == OT_COLON && P->val[vi].n == 3))
			break;
		if ((st = next(P)) != VC_OK)
			return st;
		if (sep == OT_COLON && check(P, OT_RBRACKET))
			return error_near(P, "value expected");
	}
	return check_match(P, OT_RBRACKET, line, col);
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
			return error_at(P, VC_ERR_SYNTAX, word->line, word->col,
			                "value expected near %s",
			                show_token(word, shown, sizeof shown));
		}
	} else {
		double sign = 1;
		if (check(P, OT_MINUS) || check(P, OT_PLUS)) {
			sign = check(P, OT_MINUS) ? -1 : 1;
			if ((st = next(P)) != VC_OK)
				return st;
			if (!check(P, OT_NUMBER) && !check_word(P, "inf")
			    && !check_word(P, "nan"))
				return error_near(P, "number expected");
		}
		if (check(P, OT_NUMBER))
			v->num = sign * P->t.num;
		else if (check(P, OT_STRING))
			v->kind = V_STRING;
		else if (!check(P, OT_NAME) || !word_value(v, &P->t, sign))
			return error_near(P, "value expected");
		if ((st = next(P)) != VC_OK)
			return st;
	}
	end_value(P, vi);
	P->vres = vi;
	return VC_OK;
}

static NOINLINE vc_status too_deep(osc_parser *P)
{
	return error_at(P, VC_ERR_LIMIT, P->t.line, P->t.col,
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
	if (!check(P, OT_LBRACKET)) {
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
	while (!check(P, OT_RPAREN) && !check(P, OT_EOF)) {
		if (!grow((void **)&P->arg, &P->argsize, P->narg + 1, sizeof *P->arg))
			return no_memory(P);
		osc_arg a = { NULL, 0, P->t.line, P->t.col, -1 };
		const osc_token name = P->t;
		const osc_token *word = NULL;
		if (check(P, OT_NAME)) {
			if ((st = next(P)) != VC_OK)
				return st;
			if (check(P, OT_EQUALS)) {
				a.name = name.text;
				a.len = name.len;
				if ((st = next(P)) != VC_OK)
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
		if (!check(P, OT_COMMA))
			break;
		if ((st = next(P)) != VC_OK)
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

#define SCAD_HINT " (vecino reads OpenSCAD's CSG export: openscad -o model.csg model.scad)"

/* A new node for the call at the current name, last child of parent;
 * its index in P->nnode - 1. */
static NOINLINE vc_status new_node(osc_parser *P, int32_t parent, unsigned mods)
{
	if (!grow((void **)&P->node, &P->nodesize, P->nnode + 1, sizeof *P->node))
		return no_memory(P);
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
	if (check(P, OT_NAME))
		return error_at(P, VC_ERR_SYNTAX, P->t.line, P->t.col,
		                "unsupported OpenSCAD construct %s" SCAD_HINT,
		                show_token(&P->t, shown, sizeof shown));
	if (mods)
		return error_near(P, "name expected");
	return error_at(P, VC_ERR_SYNTAX, P->t.line, P->t.col, "unexpected %s",
	                show_token(&P->t, shown, sizeof shown));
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
	if ((st = next(P)) != VC_OK)
		return st;
	const int line = P->t.line, col = P->t.col;
	if (!check(P, OT_LPAREN))
		return error_near(P, "'(' expected");
	if ((st = next(P)) != VC_OK || (st = arguments(P, ni)) != VC_OK)
		return st;
	return check_match(P, OT_RPAREN, line, col);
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
	if (check(P, OT_SEMI))
		return next(P);
	if (++P->depth > OSC_MAXDEPTH)
		return too_deep(P);
	while ((m = modifier(P->t.kind)) != 0) {
		mods |= m;
		if ((st = next(P)) != VC_OK)
			return st;
	}
	if (!check(P, OT_NAME) || scad_word(&P->t))
		return bad_statement(P, mods);
	if ((st = new_node(P, parent, mods)) != VC_OK)
		return st;
	const int32_t ni = (int32_t)P->nnode - 1;
	if ((st = call(P, ni)) != VC_OK)
		return st;
	P->disabled += (mods & MOD_DISABLE) != 0;
	if (check(P, OT_SEMI)) {
		st = next(P);
	} else if (check(P, OT_LBRACE)) {
		const int line = P->t.line, col = P->t.col;
		st = next(P);
		while (st == VC_OK && !check(P, OT_RBRACE) && !check(P, OT_EOF))
			st = statement(P, ni);
		if (st == VC_OK)
			st = check_match(P, OT_RBRACE, line, col);
	} else if (check(P, OT_NAME) || modifier(P->t.kind)) {
		st = statement(P, ni);
	} else {
		st = error_near(P, "';' expected");
	}
	P->disabled -= (mods & MOD_DISABLE) != 0;
	P->depth--;
	return st;
}

/* file = { statement } EOF . */
static vc_status file_rule(osc_parser *P)
{
	while (!check(P, OT_EOF)) {
		vc_status st = statement(P, 0);
		if (st != VC_OK)
			return st;
	}
	return VC_OK;
}

/* ---- boxes and matrices -------------------------------------------------- */

static void box_empty(osc_box *b)
{
	for (int i = 0; i < 3; i++) {
		b->lo[i] = HUGE_VAL;
		b->hi[i] = -HUGE_VAL;
	}
}

static int box_valid(const osc_box *b)
{
	for (int i = 0; i < 3; i++)
		if (!(b->lo[i] <= b->hi[i]) || !isfinite(b->lo[i])
		    || !isfinite(b->hi[i]))
			return 0;
	return 1;
}

static void box_union(osc_box *b, const osc_box *c)
{
	for (int i = 0; i < 3; i++) {
		b->lo[i] = fmin(b->lo[i], c->lo[i]);
		b->hi[i] = fmax(b->hi[i], c->hi[i]);
	}
}

static void box_intersect(osc_box *b, const osc_box *c)
{
	for (int i = 0; i < 3; i++) {
		b->lo[i] = fmax(b->lo[i], c->lo[i]);
		b->hi[i] = fmin(b->hi[i], c->hi[i]);
	}
}

/* Whether the box holds a point (OpenSCAD's boxes touch when they share
 * a face, and then count as intersecting). */
static int box_some(const osc_box *b)
{
	return b->lo[0] <= b->hi[0] && b->lo[1] <= b->hi[1] && b->lo[2] <= b->hi[2];
}

/* r = a b for row-major 3x4 affine maps (r may not alias). */
static void mat_mul(double r[12], const double a[12], const double b[12])
{
	for (int i = 0; i < 3; i++) {
		for (int j = 0; j < 4; j++) {
			double v = j == 3 ? a[i * 4 + 3] : 0;
			for (int k = 0; k < 3; k++)
				v += a[i * 4 + k] * b[k * 4 + j];
			r[i * 4 + j] = v;
		}
	}
}

static void mat_point(double r[3], const double m[12], double x, double y,
                      double z)
{
	for (int i = 0; i < 3; i++)
		r[i] = m[i * 4] * x + m[i * 4 + 1] * y + m[i * 4 + 2] * z + m[i * 4 + 3];
}

/* The world matrix of the node being built. */
static const double *world(const osc_parser *P)
{
	return P->xf + 12 * (P->nxf - 1);
}

/* ---- OpenSCAD's framing ------------------------------------------------
 *
 * OpenSCAD's preview frames the bounding box of the products of its
 * normalised CSG tree (intersections of primitives minus primitives): the
 * union of the boxes of each product's intersected, not subtracted,
 * primitives, after pruning the products whose parts' boxes are disjoint.
 * A primitive's box is that of its mesh in its own frame, carried to the
 * world by its matrix corner by corner; the mesh is what $fn, $fa and $fs
 * make of it, so these functions redo OpenSCAD's tessellation counts, for
 * the box only.  '#' and '%' parts are framed as models of their own.
 * The builder computes each node's box bottom-up as OpenSCAD's CSG nodes
 * do (a union's the union of its children's, an intersection's the
 * intersection, a difference's its first child's); frame_node() then
 * walks the tree top-down. */

/* sin and cos of degrees, exact at multiples of 90 as OpenSCAD's are. */
static double sin_deg(double a)
{
	a = fmod(a, 360);
	if (a < 0)
		a += 360;
	if (a == 0 || a == 180)
		return 0;
	if (a == 90)
		return 1;
	if (a == 270)
		return -1;
	return sin(a * (3.14159265358979323846 / 180));
}

static double cos_deg(double a)
{
	return sin_deg(a + 90);
}

/* The value of the special variable name ($fn...) written on the node,
 * or def. */
static double special(const osc_parser *P, const osc_node *nd,
                      const char *name, double def)
{
	const size_t len = strlen(name);
	for (int32_t k = nd->nargs - 1; k >= 0; k--) {
		const osc_arg *a = &P->arg[nd->arg + k];
		const osc_value *v = &P->val[a->value];
		if (a->name && a->len == len && memcmp(a->name, name, len) == 0)
			return v->kind == V_NUMBER ? v->num : def;
	}
	return def;
}

/* How many sides OpenSCAD gives a circle of radius r (at least 3, and
 * kept below a billion here). */
static int fragments(const osc_parser *P, const osc_node *nd, double r)
{
	const double fn = special(P, nd, "$fn", 0);
	const double fa = fmax(special(P, nd, "$fa", 12), 0.01);
	const double fs = fmax(special(P, nd, "$fs", 2), 0.01);
	double n;
	if (r < 0x1p-20 || !isfinite(fn))
		return 3;
	if (fn > 0)
		n = fn >= 3 ? floor(fn) : 3;
	else
		n = ceil(fmax(fmin(360 / fa, r * 2 * 3.14159265358979323846 / fs), 5));
	return n < 1e9 ? (int)n : 1000000000;
}

/* The extremes of cos and sin over the n vertices of OpenSCAD's circle,
 * at angles 360 j / n: ext = { min cos, max cos, min sin, max sin }; the
 * vertex nearest an axis is the extreme along it. */
static void circle_extremes(int n, double ext[4])
{
	static const double target[4] = { 0.5, 0, 0.75, 0.25 };
	for (int k = 0; k < 4; k++) {
		double t = target[k] * n, best = k & 1 ? -2 : 2;
		for (double j = floor(t); j <= ceil(t); j++) {
			double a = 360 * j / n;
			double c = k < 2 ? cos_deg(a) : sin_deg(a);
			best = k & 1 ? fmax(best, c) : fmin(best, c);
		}
		ext[k] = best;
	}
}

/* The local box lo..hi carried to the world by the matrix of the node
 * being built, corner by corner. */
static void frame_box(const osc_parser *P, const double lo[3],
                      const double hi[3], osc_box *b)
{
	box_empty(b);
	for (int k = 0; k < 8; k++) {
		double p[3];
		mat_point(p, P->xf + 12 * (P->nxf - 1), k & 1 ? hi[0] : lo[0],
		          k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]);
		for (int i = 0; i < 3; i++) {
			b->lo[i] = fmin(b->lo[i], p[i]);
			b->hi[i] = fmax(b->hi[i], p[i]);
		}
	}
}

/* ---- arguments ----------------------------------------------------------- */

/* The parameters of a construct: names in order, the first npos of them
 * also positional. */
typedef struct osc_params {
	const char *name[OSC_MAXPARAM + 1];
	int npos;
} osc_params;

static const osc_params params_sphere = { { "r", "d" }, 1 };
static const osc_params params_cube = { { "size", "center" }, 2 };
static const osc_params params_cylinder = {
	{ "h", "r1", "r2", "center", "r", "d", "d1", "d2" }, 4
};
static const osc_params params_multmatrix = { { "m" }, 1 };
static const osc_params params_color = { { "c", "alpha" }, 2 };
static const osc_params params_none = { { NULL }, 0 };

/* The node's name, for messages: "cube". */
#define NAMEF "%.*s"
#define NAMEA(nd) (int)(nd)->len, (nd)->name

/* An error about value vi: "<what> near '<value text>'". */
static NOINLINE vc_status bad_value(osc_parser *P, vc_status st, int32_t vi,
                                    const osc_node *nd, const char *what)
{
	const osc_value *v = &P->val[vi];
	char shown[LEX_SHOW_MAX + 3];
	return error_at(P, st, v->line, v->col, NAMEF ": %s near %s", NAMEA(nd),
	                what, lex_show_text(v->text, v->len, shown, sizeof shown));
}

/* Binds the node's arguments to the parameters: out[i] is the value of
 * parameter i, -1 when it is not given or undef.  Special variables ($fn,
 * $fa, $fs, $t...) are ignored: vecino renders the true quadric. */
static NOINLINE vc_status bind(osc_parser *P, const osc_node *nd,
                               const osc_params *ps, int32_t out[OSC_MAXPARAM])
{
	unsigned given = 0;
	int pos = 0;
	for (int i = 0; i < OSC_MAXPARAM; i++)
		out[i] = -1;
	for (int32_t k = 0; k < nd->nargs; k++) {
		const osc_arg *a = &P->arg[nd->arg + k];
		const osc_value *v = &P->val[a->value];
		char shown[LEX_SHOW_MAX + 3];
		int i = 0;
		if (a->name) {
			if (a->name[0] == '$')
				continue;
			while (ps->name[i] && !(strlen(ps->name[i]) == a->len
			                        && memcmp(ps->name[i], a->name, a->len) == 0))
				i++;
			if (!ps->name[i])
				return error_at(P, VC_ERR_SYNTAX, a->line, a->col,
				                NAMEF ": unknown argument %s", NAMEA(nd),
				                lex_show_text(a->name, a->len, shown,
				                              sizeof shown));
		} else {
			if (pos >= ps->npos)
				return bad_value(P, VC_ERR_SYNTAX, a->value, nd,
				                 "too many arguments");
			i = pos++;
		}
		if (given & (1u << i))
			return error_at(P, VC_ERR_SYNTAX, a->line, a->col,
			                NAMEF ": argument '%s' given twice", NAMEA(nd),
			                ps->name[i]);
		given |= 1u << i;
		if (v->kind != V_UNDEF)
			out[i] = a->value;
	}
	return VC_OK;
}

/* A number parameter: *out is left alone when vi is -1. */
static NOINLINE vc_status get_number(osc_parser *P, const osc_node *nd,
                                     const char *pname, int32_t vi, double *out)
{
	if (vi < 0)
		return VC_OK;
	const osc_value *v = &P->val[vi];
	char what[48];
	if (v->kind != V_NUMBER) {
		snprintf(what, sizeof what, "'%s' must be a number", pname);
		return bad_value(P, VC_ERR_SYNTAX, vi, nd, what);
	}
	if (!isfinite(v->num)) {
		snprintf(what, sizeof what, "'%s' must be finite", pname);
		return bad_value(P, VC_ERR_RANGE, vi, nd, what);
	}
	*out = v->num;
	return VC_OK;
}

static NOINLINE vc_status get_bool(osc_parser *P, const osc_node *nd,
                                   const char *pname, int32_t vi, int *out)
{
	if (vi < 0)
		return VC_OK;
	if (P->val[vi].kind != V_BOOL) {
		char what[48];
		snprintf(what, sizeof what, "'%s' must be true or false", pname);
		return bad_value(P, VC_ERR_SYNTAX, vi, nd, what);
	}
	*out = P->val[vi].num != 0;
	return VC_OK;
}

/* The numbers of vector vi, when it is a vector of n finite numbers. */
static int get_numbers(const osc_parser *P, int32_t vi, int n, double *out)
{
	const osc_value *v = &P->val[vi];
	if (v->kind != V_VECTOR || v->n != n)
		return 0;
	int32_t e = v->first;
	for (int i = 0; i < n; i++, e = P->val[e].next) {
		if (P->val[e].kind != V_NUMBER || !isfinite(P->val[e].num))
			return 0;
		out[i] = P->val[e].num;
	}
	return 1;
}

/* ---- building ------------------------------------------------------------ */

static vc_status build(osc_parser *P, int32_t ni);

/* Makes solid s (inside '%', only the box) the result. */
static void set_result(osc_parser *P, vc_solid s, const osc_box *b)
{
	P->has = 1;
	P->result = P->ghost ? NOTHING : s;
	P->resbox = *b;
}

static void set_nothing(osc_parser *P)
{
	P->has = 0;
	P->result = NOTHING;
	box_empty(&P->resbox);
}

/* sphere(r = 1 | d): centred at the origin; d wins over r, as in
 * OpenSCAD. */
static NOINLINE vc_status build_sphere(osc_parser *P, const osc_node *nd)
{
	int32_t v[OSC_MAXPARAM];
	double r = 1, d = 0;
	vc_status st;
	if ((st = bind(P, nd, &params_sphere, v)) != VC_OK
	    || (st = get_number(P, nd, "r", v[0], &r)) != VC_OK
	    || (st = get_number(P, nd, "d", v[1], &d)) != VC_OK)
		return st;
	if (v[1] >= 0)
		r = d / 2;
	if (!(r > 0))
		return error_at(P, VC_ERR_RANGE, nd->line, nd->col,
		                "sphere: radius must be > 0");
	/* OpenSCAD's mesh: (n + 1) / 2 rings of n vertices, ring i at the
	 * polar angle 180 (i + 0.5) / rings */
	const int n = fragments(P, nd, r), rings = (n + 1) / 2;
	double ext[4], lo[3], hi[3];
	const double rr = r * sin_deg(180 * (rings / 2 + 0.5) / rings);
	circle_extremes(n, ext);
	lo[0] = rr * ext[0], hi[0] = rr * ext[1];
	lo[1] = rr * ext[2], hi[1] = rr * ext[3];
	hi[2] = r * cos_deg(90.0 / rings), lo[2] = -hi[2];
	osc_box b;
	frame_box(P, lo, hi, &b);
	vc_solid s = NOTHING;
	const double o[3] = { 0, 0, 0 };
	if (!P->ghost && (st = vc_sphere(P->scene, o, r, &s)) != VC_OK)
		return relay(P, st, nd);
	set_result(P, s, &b);
	return VC_OK;
}

/* cube(size = 1 | [x, y, z], center = false): [0, size] on each axis, or
 * centred at the origin. */
static NOINLINE vc_status build_cube(osc_parser *P, const osc_node *nd)
{
	int32_t v[OSC_MAXPARAM];
	double size[3] = { 1, 1, 1 };
	int center = 0;
	vc_status st;
	if ((st = bind(P, nd, &params_cube, v)) != VC_OK
	    || (st = get_bool(P, nd, "center", v[1], &center)) != VC_OK)
		return st;
	if (v[0] >= 0) {
		const osc_value *sv = &P->val[v[0]];
		if (sv->kind == V_NUMBER && isfinite(sv->num))
			size[0] = size[1] = size[2] = sv->num;
		else if (!get_numbers(P, v[0], 3, size))
			return bad_value(P, VC_ERR_SYNTAX, v[0], nd,
			                 "'size' must be a number or [x, y, z]");
	}
	if (!(size[0] > 0 && size[1] > 0 && size[2] > 0))
		return error_at(P, VC_ERR_RANGE, nd->line, nd->col,
		                "cube: size must be > 0 on every axis");
	double lo[3], hi[3];
	for (int i = 0; i < 3; i++) {
		lo[i] = center ? -size[i] / 2 : 0;
		hi[i] = center ? size[i] / 2 : size[i];
	}
	osc_box b;
	frame_box(P, lo, hi, &b);
	vc_solid s = NOTHING;
	if (!P->ghost && (st = vc_box(P->scene, lo, hi, &s)) != VC_OK)
		return relay(P, st, nd);
	set_result(P, s, &b);
	return VC_OK;
}

/* cylinder(h = 1, r1 = 1, r2 = 1, center = false, r, d, d1, d2): along z
 * from 0 to h, or centred; r sets both radii, r1 and r2 win over it, and
 * each diameter wins over its radius, as in OpenSCAD.  Unequal radii make
 * a cone; one of them may be 0. */
static NOINLINE vc_status build_cylinder(osc_parser *P, const osc_node *nd)
{
	int32_t v[OSC_MAXPARAM];
	double h = 1, r1 = 1, r2 = 1, r = 1, d = 2, d1 = 2, d2 = 2;
	int center = 0;
	vc_status st;
	if ((st = bind(P, nd, &params_cylinder, v)) != VC_OK
	    || (st = get_number(P, nd, "h", v[0], &h)) != VC_OK
	    || (st = get_number(P, nd, "r1", v[1], &r1)) != VC_OK
	    || (st = get_number(P, nd, "r2", v[2], &r2)) != VC_OK
	    || (st = get_bool(P, nd, "center", v[3], &center)) != VC_OK
	    || (st = get_number(P, nd, "r", v[4], &r)) != VC_OK
	    || (st = get_number(P, nd, "d", v[5], &d)) != VC_OK
	    || (st = get_number(P, nd, "d1", v[6], &d1)) != VC_OK
	    || (st = get_number(P, nd, "d2", v[7], &d2)) != VC_OK)
		return st;
	if (v[5] >= 0)
		r = d / 2;
	if (v[4] >= 0 || v[5] >= 0) {
		if (v[1] < 0)
			r1 = r;
		if (v[2] < 0)
			r2 = r;
	}
	if (v[6] >= 0)
		r1 = d1 / 2;
	if (v[7] >= 0)
		r2 = d2 / 2;
	if (!(h > 0))
		return error_at(P, VC_ERR_RANGE, nd->line, nd->col,
		                "cylinder: height must be > 0");
	if (!(r1 >= 0 && r2 >= 0) || (r1 == 0 && r2 == 0))
		return error_at(P, VC_ERR_RANGE, nd->line, nd->col,
		                "cylinder: radii must be >= 0 and not both 0");
	double from[3] = { 0, 0, center ? -h / 2 : 0 };
	double to[3] = { 0, 0, center ? h / 2 : h };
	/* OpenSCAD's mesh: two circles of n vertices, n from the larger
	 * radius */
	const double rmax = fmax(r1, r2);
	double ext[4], lo[3], hi[3];
	circle_extremes(fragments(P, nd, rmax), ext);
	lo[0] = rmax * ext[0], hi[0] = rmax * ext[1];
	lo[1] = rmax * ext[2], hi[1] = rmax * ext[3];
	lo[2] = from[2], hi[2] = to[2];
	osc_box b;
	frame_box(P, lo, hi, &b);
	vc_solid s = NOTHING;
	if (!P->ghost) {
		st = r1 == r2 ? vc_cylinder(P->scene, from, to, r1, &s)
		              : vc_cone(P->scene, from, to, r1, r2, &s);
		if (st != VC_OK)
			return relay(P, st, nd);
	}
	set_result(P, s, &b);
	return VC_OK;
}

/* multmatrix(m): m is 4x4 row-major, [0, 0, 0, 1] last, applied to column
 * vectors (p' = M p), which is vc_transform's 3x4 convention with the last
 * row dropped.  Without m, the identity. */
static NOINLINE vc_status get_matrix(osc_parser *P, const osc_node *nd,
                                     double m[12])
{
	int32_t v[OSC_MAXPARAM];
	vc_status st;
	static const double id[12] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
	memcpy(m, id, sizeof id);
	if ((st = bind(P, nd, &params_multmatrix, v)) != VC_OK || v[0] < 0)
		return st;
	const osc_value *mv = &P->val[v[0]];
	int ok = mv->kind == V_VECTOR && (mv->n == 3 || mv->n == 4);
	int32_t row = ok ? mv->first : -1;
	for (int i = 0; i < 3 && ok; i++, row = P->val[row].next)
		ok = get_numbers(P, row, 4, m + 4 * i);
	if (!ok)
		return bad_value(P, VC_ERR_SYNTAX, v[0], nd,
		                 "'m' must be a 4x4 matrix of finite numbers");
	double last[4];
	if (row >= 0 && !(get_numbers(P, row, 4, last) && last[0] == 0
	                  && last[1] == 0 && last[2] == 0 && last[3] == 1))
		return bad_value(P, VC_ERR_RANGE, row, nd,
		                 "the last row must be [0, 0, 0, 1]");
	return VC_OK;
}

/* sRGB (OpenSCAD's colours go to the screen unchanged) to linear. */
static double srgb_to_linear(double c)
{
	c = c < 0 ? 0 : c > 1 ? 1 : c;
	return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

/* color(c = [r, g, b, a], alpha): the linear albedo of the paint in
 * lin, and *paint 0 for no paint: no c, or the [-1, -1, -1] that OpenSCAD
 * writes for a colour name it does not know.  Alpha is ignored; the
 * components are clamped to [0, 1] as on OpenSCAD's screen. */
static NOINLINE vc_status get_color(osc_parser *P, const osc_node *nd,
                                    double lin[3], int *paint)
{
	int32_t v[OSC_MAXPARAM];
	double c[4] = { 0, 0, 0, 1 }, alpha = 1;
	vc_status st;
	*paint = 0;
	if ((st = bind(P, nd, &params_color, v)) != VC_OK
	    || (st = get_number(P, nd, "alpha", v[1], &alpha)) != VC_OK
	    || v[0] < 0)
		return st;
	if (P->val[v[0]].kind == V_STRING)
		return bad_value(P, VC_ERR_SYNTAX, v[0], nd,
		                 "colour names are not supported, only [r, g, b, a]");
	if (!get_numbers(P, v[0], 3, c) && !get_numbers(P, v[0], 4, c))
		return bad_value(P, VC_ERR_SYNTAX, v[0], nd,
		                 "'c' must be [r, g, b] or [r, g, b, a]");
	if (c[0] < 0 && c[1] < 0 && c[2] < 0)
		return VC_OK;
	for (int i = 0; i < 3; i++)
		lin[i] = srgb_to_linear(c[i]);
	*paint = 1;
	return VC_OK;
}

enum { K_SPHERE, K_CUBE, K_CYLINDER, K_MULTMATRIX, K_COLOR, K_UNION,
       K_DIFFERENCE, K_INTERSECTION, K_OTHER };

static int construct(const osc_node *nd)
{
	static const struct { const char *name; int kind; } c[] = {
		{ "sphere", K_SPHERE }, { "cube", K_CUBE },
		{ "cylinder", K_CYLINDER }, { "multmatrix", K_MULTMATRIX },
		{ "color", K_COLOR }, { "union", K_UNION }, { "group", K_UNION },
		{ "difference", K_DIFFERENCE }, { "intersection", K_INTERSECTION }
	};
	for (size_t i = 0; i < sizeof c / sizeof c[0]; i++)
		if (nd->len == strlen(c[i].name)
		    && memcmp(nd->name, c[i].name, nd->len) == 0)
			return c[i].kind;
	return K_OTHER;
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

static NOINLINE vc_status push_kid(osc_parser *P, vc_solid s, const osc_box *b)
{
	size_t size = P->kidsize;
	if (!grow((void **)&P->kid, &size, P->nkid + 1, sizeof *P->kid))
		return no_memory(P);
	size = P->kidsize;
	if (!grow((void **)&P->kidbox, &size, P->nkid + 1, sizeof *P->kidbox))
		return no_memory(P);
	P->kidsize = size;
	P->kid[P->nkid] = s;
	P->kidbox[P->nkid] = *b;
	P->nkid++;
	return VC_OK;
}

/* A '%' child: measured for the framing only.  A child that fails to
 * measure (a bad argument) is left out of it. */
static NOINLINE vc_status measure_background(osc_parser *P, int32_t ci)
{
	P->ghost++;
	vc_status st = build(P, ci);
	P->ghost--;
	if (st == VC_ERR_NOMEM)
		return st;
	if (st != VC_OK)
		P->nstate[ci] = 0;  /* not framed */
	return VC_OK;
}

/* Combines the kids P->kid[base ..] with op into P->result (nothing when
 * there are none) and drops them. */
static NOINLINE vc_status combine(osc_parser *P, const osc_node *nd, vc_op op,
                                  size_t base)
{
	const size_t n = P->nkid - base;
	vc_status st;
	if (n == 0) {
		set_nothing(P);
		return VC_OK;
	}
	osc_box b = P->kidbox[base];
	for (size_t i = base + 1; i < P->nkid; i++) {
		if (op == VC_UNION)
			box_union(&b, &P->kidbox[i]);
		else if (op == VC_INTERSECTION)
			box_intersect(&b, &P->kidbox[i]);
	}
	vc_solid s = P->kid[base];
	if (!P->ghost && n > 1
	    && (st = vc_csg_n(P->scene, op, P->kid + base, n, &s)) != VC_OK)
		return relay(P, st, nd);
	P->nkid = base;
	set_result(P, s, &b);
	return VC_OK;
}

/* Builds the children of nd that are part of the model onto the kid
 * stack and combines them with op (union, difference, intersection as
 * vc_op) into P->result.  A child that is nothing is the empty set, as in
 * OpenSCAD: a union leaves it out, a difference whose first child it is
 * and an intersection holding it are nothing; so is a node without
 * children.  '%' and '*' children are not in the list at all.
 * On the recursive path: a small frame. */
static vc_status children(osc_parser *P, const osc_node *nd, vc_op op)
{
	const size_t base = P->nkid;
	int first = 1, empty = 0;
	vc_status st;
	for (int32_t ci = nd->child; ci >= 0; ci = P->node[ci].next) {
		const unsigned mods = P->node[ci].mods;
		if (mods & MOD_DISABLE)
			continue;
		if (mods & MOD_BACKGROUND) {
			if ((st = measure_background(P, ci)) != VC_OK)
				return st;
			continue;
		}
		if ((st = build(P, ci)) != VC_OK)
			return st;
		if (!P->has && (op == VC_INTERSECTION || (op == VC_DIFFERENCE && first)))
			empty = 1;
		first = 0;
		if (P->has && (st = push_kid(P, P->result, &P->resbox)) != VC_OK)
			return st;
	}
	if (empty)
		P->nkid = base;
	return combine(P, nd, op, base);
}

/* multmatrix, before its children: its matrix m and the world matrix of
 * its children pushed on P->xf, 24 doubles (m, then the world's). */
static NOINLINE vc_status multmatrix_begin(osc_parser *P, const osc_node *nd)
{
	double m[12], w[12];
	vc_status st;
	if ((st = get_matrix(P, nd, m)) != VC_OK)
		return st;
	size_t size = P->xfsize;
	if (!grow((void **)&P->xf, &size, 12 * (P->nxf + 2), sizeof *P->xf))
		return no_memory(P);
	P->xfsize = size;
	mat_mul(w, world(P), m);
	memcpy(P->xf + 12 * P->nxf, m, sizeof m);
	memcpy(P->xf + 12 * (P->nxf + 1), w, sizeof w);
	P->nxf += 2;
	return VC_OK;
}

/* multmatrix, after its children: pops the matrices and moves the
 * result. */
static NOINLINE vc_status multmatrix_end(osc_parser *P, const osc_node *nd)
{
	P->nxf -= 2;
	const double *m = P->xf + 12 * P->nxf;
	vc_status st;
	if (P->has && !P->ghost
	    && (st = vc_transform(P->scene, P->result, m, &P->result)) != VC_OK)
		return error_at(P, st, nd->line, nd->col,
		                "multmatrix: the matrix is singular");
	return VC_OK;
}

/* color, before its children: when it paints, the material in P->paint
 * and P->painter = ni.  OpenSCAD's outermost colour wins: inside a
 * painting color(), the others are plain unions, so one material is
 * pending at a time. */
static NOINLINE vc_status color_begin(osc_parser *P, int32_t ni)
{
	const osc_node *nd = &P->node[ni];
	double lin[3];
	int paint;
	vc_status st;
	if ((st = get_color(P, nd, lin, &paint)) != VC_OK)
		return st;
	if (!paint || P->painter >= 0 || P->ghost)
		return VC_OK;
	if ((st = vc_material_new(P->scene, lin, 1, 1, &P->paint)) != VC_OK)
		return relay(P, st, nd);
	P->painter = ni;
	return VC_OK;
}

/* color, after its children: paints the result if it is the painter. */
static NOINLINE vc_status color_end(osc_parser *P, int32_t ni)
{
	vc_status st;
	if (P->painter != ni)
		return VC_OK;
	P->painter = -1;
	if (P->has && (st = vc_paint(P->scene, P->result, P->paint,
	                             &P->result)) != VC_OK)
		return relay(P, st, &P->node[ni]);
	return VC_OK;
}

static NOINLINE vc_status unsupported(osc_parser *P, const osc_node *nd)
{
	char shown[LEX_SHOW_MAX + 3];
	return error_at(P, VC_ERR_SYNTAX, nd->line, nd->col,
	                "unsupported OpenSCAD construct %s%s",
	                lex_show_text(nd->name, nd->len, shown, sizeof shown),
	                scad_transform(nd) ? SCAD_HINT : "");
}

static NOINLINE vc_status no_children(osc_parser *P, const osc_node *nd)
{
	const osc_node *c = &P->node[nd->child];
	return error_at(P, VC_ERR_SYNTAX, c->line, c->col,
	                NAMEF ": unexpected children", NAMEA(nd));
}

static NOINLINE vc_status bind_none(osc_parser *P, const osc_node *nd)
{
	int32_t v[OSC_MAXPARAM];
	return bind(P, nd, &params_none, v);
}

/* A node and everything under it, into P->result and P->resbox.  Inside
 * '%' (P->ghost) nothing is built and a construct vecino does not support
 * counts as the union of its children, for the box.  On the recursive
 * path: a small frame, the work in the helpers. */
static vc_status build(osc_parser *P, int32_t ni)
{
	const osc_node *nd = &P->node[ni];
	const int kind = construct(nd);
	vc_status st;
	if (kind == K_OTHER && !P->ghost)
		return unsupported(P, nd);
	if ((kind == K_SPHERE || kind == K_CUBE || kind == K_CYLINDER)
	    && nd->child >= 0)
		return no_children(P, nd);
	switch (kind) {
	case K_SPHERE:   st = build_sphere(P, nd); break;
	case K_CUBE:     st = build_cube(P, nd); break;
	case K_CYLINDER: st = build_cylinder(P, nd); break;
	case K_MULTMATRIX:
		if ((st = multmatrix_begin(P, nd)) == VC_OK
		    && (st = children(P, nd, VC_UNION)) == VC_OK)
			st = multmatrix_end(P, nd);
		break;
	case K_COLOR:
		if ((st = color_begin(P, ni)) == VC_OK
		    && (st = children(P, nd, VC_UNION)) == VC_OK)
			st = color_end(P, ni);
		break;
	case K_UNION:
	case K_DIFFERENCE:
	case K_INTERSECTION:
		if ((st = bind_none(P, nd)) == VC_OK)
			st = children(P, nd, kind == K_UNION ? VC_UNION
			                     : kind == K_DIFFERENCE ? VC_DIFFERENCE
			                     : VC_INTERSECTION);
		break;
	default:  /* unsupported, inside '%' */
		st = children(P, nd, VC_UNION);
		break;
	}
	if (st == VC_OK) {
		P->nstate[ni] = P->has ? NS_SOLID : 0;
		P->nbox[ni] = P->resbox;
	}
	return st;
}

/* The kids of a node that are part of the model and were built to
 * solids, from ci on: the next one, or -1. */
static int32_t model_kid(const osc_parser *P, int32_t ci)
{
	while (ci >= 0 && ((P->node[ci].mods & (MOD_DISABLE | MOD_BACKGROUND))
	                   || !(P->nstate[ci] & NS_SOLID)))
		ci = P->node[ci].next;
	return ci;
}

static const osc_box box_all = {
	{ -HUGE_VAL, -HUGE_VAL, -HUGE_VAL }, { HUGE_VAL, HUGE_VAL, HUGE_VAL }
};

static int box_is_all(const osc_box *b)
{
	return memcmp(b, &box_all, sizeof *b) == 0;
}

/* Adds to P->frame what OpenSCAD frames of the built node ni: its
 * primitives that are intersected, not subtracted (odd: an odd number of
 * difference right-hand sides above, from the root of the walk), and
 * whose box meets ctx, the box of what they are intersected with in
 * their product; a subtracted difference p - (A - B) is (p - A) + (p * B),
 * so B counts again.  The '%' parts, and the '#' parts where the walk
 * would not count them whole, are walked once more as roots of their own.
 * The walk stops after 8 calls a node (plus 100000): far more than any
 * model needs, but it keeps nested '#' parts in subtracted positions from
 * making it quadratic.  On the recursive path: a small frame. */
static void frame_node(osc_parser *P, int32_t ni, const osc_box *ctx, int odd)
{
	const osc_node *nd = &P->node[ni];
	const int kind = construct(nd);
	osc_box c;
	if (++P->fvisits > 8 * (int64_t)P->nnode + 100000)
		return;
	if ((nd->mods & MOD_HIGHLIGHT) && (odd || !box_is_all(ctx))
	    && !(P->nstate[ni] & NS_ROOTED)) {
		P->nstate[ni] |= NS_ROOTED;
		frame_node(P, ni, &box_all, 0);
	}
	for (int32_t ci = nd->child; ci >= 0; ci = P->node[ci].next) {
		const unsigned m = P->node[ci].mods;
		if ((m & MOD_BACKGROUND) && !(m & MOD_DISABLE)
		    && (P->nstate[ci] & NS_SOLID) && !(P->nstate[ci] & NS_ROOTED)) {
			P->nstate[ci] |= NS_ROOTED;
			frame_node(P, ci, &box_all, 0);
		}
	}
	switch (kind) {
	case K_SPHERE:
	case K_CUBE:
	case K_CYLINDER:
		c = P->nbox[ni];
		box_intersect(&c, ctx);
		if (!odd && box_some(&c))
			box_union(&P->frame, &P->nbox[ni]);
		return;
	case K_INTERSECTION:
		c = *ctx;
		if (!odd)
			for (int32_t ci = model_kid(P, nd->child); ci >= 0;
			     ci = model_kid(P, P->node[ci].next))
				box_intersect(&c, &P->nbox[ci]);
		if (!box_some(&c))
			return;
		for (int32_t ci = model_kid(P, nd->child); ci >= 0;
		     ci = model_kid(P, P->node[ci].next))
			frame_node(P, ci, &c, odd);
		return;
	case K_DIFFERENCE: {
		const int32_t first = model_kid(P, nd->child);
		if (first < 0)
			return;
		frame_node(P, first, ctx, odd);
		c = *ctx;
		if (!odd)
			box_intersect(&c, &P->nbox[first]);
		for (int32_t ci = model_kid(P, P->node[first].next); ci >= 0;
		     ci = model_kid(P, P->node[ci].next))
			frame_node(P, ci, &c, !odd);
		return;
	}
	default:  /* unions, and what moves or paints */
		for (int32_t ci = model_kid(P, nd->child); ci >= 0;
		     ci = model_kid(P, P->node[ci].next))
			frame_node(P, ci, ctx, odd);
		return;
	}
}

/* The model's solids as objects, in the order written: the '!' node, or
 * else every top-level node that is not '%' or '*'. */
static vc_status build_model(osc_parser *P)
{
	static const double id[12] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
	vc_status st;
	if (!grow((void **)&P->xf, &P->xfsize, 12, sizeof *P->xf))
		return no_memory(P);
	memcpy(P->xf, id, sizeof id);
	P->nxf = 1;
	box_empty(&P->frame);
	P->nbox = malloc(P->nnode * sizeof *P->nbox);
	P->nstate = calloc(P->nnode, sizeof *P->nstate);
	if (!P->nbox || !P->nstate)
		return no_memory(P);
	for (int32_t ni = P->root >= 0 ? P->root : P->node[0].child; ni >= 0;
	     ni = P->root >= 0 ? -1 : P->node[ni].next) {
		const unsigned mods = P->root >= 0 ? 0 : P->node[ni].mods;
		if (mods & MOD_DISABLE)
			continue;
		if (mods & MOD_BACKGROUND) {
			if ((st = measure_background(P, ni)) != VC_OK)
				return st;
			continue;
		}
		if ((st = build(P, ni)) != VC_OK)
			return st;
		if (!P->has)
			continue;
		if ((st = vc_object(P->scene, P->result, VC_NO_MATERIAL)) != VC_OK)
			return relay(P, st, &P->node[ni]);
		P->objects++;
	}
	if (P->objects == 0)
		return error_at(P, VC_ERR_SYNTAX, P->t.line, P->t.col,
		                "model has no solids");
	/* what OpenSCAD frames: the model, and the '%' parts at the top */
	for (int32_t ni = P->root >= 0 ? P->root : P->node[0].child; ni >= 0;
	     ni = P->root >= 0 ? -1 : P->node[ni].next)
		if ((P->root >= 0 || !(P->node[ni].mods & MOD_DISABLE))
		    && (P->nstate[ni] & NS_SOLID))
			frame_node(P, ni, &box_all, 0);
	return VC_OK;
}

/* OpenSCAD's preview camera after --viewall --autocenter (its viewport
 * rotation 55, 0, 25, fov 22.5): looking at the centre of the bounding
 * box from 35 degrees above the horizon and 25 degrees to the right of
 * the -y direction, z up, far enough for the box's circumscribed sphere
 * to fill the vertical field of view. */
static vc_status openscad_camera(osc_parser *P)
{
	const double deg = 3.14159265358979323846 / 180, fov = 22.5;
	double c[3], r = 0;
	if (box_valid(&P->frame)) {
		for (int i = 0; i < 3; i++) {
			double e = P->frame.hi[i] - P->frame.lo[i];
			c[i] = (P->frame.lo[i] + P->frame.hi[i]) / 2;
			r += e * e;
		}
		r = sqrt(r) / 2;
	}
	if (!(r > 0)) {  /* an empty intersection: vecino's envelope */
		vc_info info;
		vc_scene_info(P->scene, &info);
		memcpy(c, info.center, sizeof c);
		r = info.radius;
	}
	const double dir[3] = { sin(25 * deg) * cos(35 * deg),
	                        -cos(25 * deg) * cos(35 * deg), sin(35 * deg) };
	const double up[3] = { 0, 0, 1 };
	double dist = r / sin(fov / 2 * deg), eye[3];
	for (int i = 0; i < 3; i++)
		eye[i] = c[i] + dist * dir[i];
	return vc_set_camera(P->scene, eye, c, up, fov);
}

/* ---- entry points ------------------------------------------------------- */

VC_API vc_status vc_scene_parse_openscad(vc_scene *scene, const char *text,
                                         size_t len, const char *name)
{
	if (!scene)
		return VC_ERR_MISUSE;
	const char *file = name ? name : "<string>";
	if (!text && len)
		return vc_scene_fail(scene, VC_ERR_MISUSE, file, 0, 0,
		                     "no text to parse");
	if (len > OSC_MAXINPUT)
		return vc_scene_fail(scene, VC_ERR_LIMIT, file, 0, 0,
		                     "input too large");
	osc_parser P;
	memset(&P, 0, sizeof P);
	P.scene = scene;
	P.file = file;
	P.p = text ? text : "";
	P.end = P.p + len;
	P.linestart = P.p;
	P.line = 1;
	P.root = -1;
	P.painter = -1;
	P.result = NOTHING;
	P.t.kind = OT_NAME;  /* not the end yet: next() reads the first token */
	P.t.text = P.p;
	vc_status st = VC_OK;
	/* node 0 stands for the file, the parent of the top-level calls */
	if (!grow((void **)&P.node, &P.nodesize, 1, sizeof *P.node)) {
		st = vc_scene_fail(scene, VC_ERR_NOMEM, file, 0, 0, "out of memory");
	} else {
		memset(P.node, 0, sizeof *P.node);
		P.node[0].child = P.node[0].next = P.node[0].tail = -1;
		P.nnode = 1;
		if ((st = next(&P)) == VC_OK && (st = file_rule(&P)) == VC_OK)
			st = build_model(&P);
	}
	if (st == VC_OK && (st = vc_scene_compile(scene)) != VC_OK)
		relay(&P, st, NULL);
	if (st == VC_OK && (st = openscad_camera(&P)) != VC_OK)
		relay(&P, st, NULL);
	free(P.node);
	free(P.arg);
	free(P.val);
	free(P.kid);
	free(P.kidbox);
	free(P.nbox);
	free(P.nstate);
	free(P.xf);
	return st;
}

VC_API vc_status vc_scene_parse_openscad_file(vc_scene *scene, FILE *f,
                                              const char *name)
{
	if (!scene)
		return VC_ERR_MISUSE;
	const char *file = name ? name : "<string>";
	if (!f)
		return vc_scene_fail(scene, VC_ERR_MISUSE, file, 0, 0, "no file");
	char *buf;
	size_t n;
	vc_status st = lex_read_all(f, OSC_MAXINPUT, &buf, &n);
	if (st)
		return vc_scene_fail(scene, st, file, 0, 0,
		                     st == VC_ERR_NOMEM ? "out of memory" :
		                     st == VC_ERR_IO ? "cannot read the model" :
		                     "input too large");
	st = vc_scene_parse_openscad(scene, buf ? buf : "", n, name);
	free(buf);
	return st;
}
