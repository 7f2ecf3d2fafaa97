/*
 * lex.c - the lexer of the scene language: names, reserved words, numbers,
 * the three punctuation tokens and comments, with a line and a byte column
 * for every token.
 */
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lex.h"

/* Sorted: the index of a word plus LEX_FIRST_RESERVED is its kind. */
static const char *const reserved[] = {
	"absorption", "ambient", "background", "box", "camera", "center",
	"color", "cone", "cutoff", "cylinder", "difference", "diffuse", "eye",
	"fov", "fresnel", "from", "image", "intersection", "ior", "light",
	"material", "max", "max_depth", "min", "normal", "object", "off",
	"offset", "on", "plane", "position", "radius", "reflection", "rotate",
	"scale", "shadows", "shininess", "solid", "specular", "sphere",
	"target", "to", "translate", "transmission", "union", "up"
};


/* The C library's ctype functions depend on the locale; the languages
 * are defined over ASCII bytes. */
/* The classes, inline for this file's loops (calls per character were
 * a tenth of reading a large scene); the exported functions wrap them.
 * Each byte's classes, one load for a test of a name's or a blank's byte
 * instead of a chain of comparisons: 1 a digit
 * '0'..'9', 2 a letter 'a'..'z', 'A'..'Z' or '_', 4 a blank (space, \t,
 * \n, \v, \f, \r).  test_parse checks every byte against these. */
static const unsigned char byte_class[256] = {
	0, 0, 0, 0, 0, 0, 0, 0, 0, 4, 4, 4, 4, 4, 0, 0,
	0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
	4, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
	1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0,
	0, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2,
	2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 0, 0, 0, 0, 2,
	0, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2,
	2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 0, 0, 0, 0, 0,
	0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
	0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
	0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
	0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
	0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
	0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
	0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
	0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
};
static inline int is_digit(int c) { return c >= '0' && c <= '9'; }
static inline int is_class(int c, int k)
{
	return (unsigned)c < 256 && (byte_class[c] & k);
}
static inline int is_alpha(int c) { return is_class(c, 2); }
static inline int is_alnum(int c) { return is_class(c, 3); }
static inline int is_space(int c) { return is_class(c, 4); }
int lex_is_digit(int c) { return is_digit(c); }
int lex_is_alpha(int c) { return is_alpha(c); }
int lex_is_alnum(int c) { return is_alnum(c); }
int lex_is_space(int c) { return is_space(c); }

const char *lex_reserved_word(int kind)
{
	if (kind < LEX_FIRST_RESERVED || kind > LEX_LAST_RESERVED)
		return NULL;
	return reserved[kind - LEX_FIRST_RESERVED];
}

/* Where the reserved words of each first letter begin in reserved[]:
 * those of letter c are [by_letter[c - 'a'], by_letter[c - 'a' + 1]).
 * A wrong entry could only miss a word, which test_parse's every
 * reserved word lexing as itself would show. */
static const unsigned char by_letter[27] = {
	0, 2, 4, 10, 12, 13, 16, 16, 16, 19, 19, 19, 20,   /* a .. m */
	24, 25, 29, 31, 31, 34, 40, 44, 46, 46, 46, 46, 46, /* n .. z */
	46
};

/* The kind of the identifier text[0 .. len-1]: a reserved word or TK_NAME.
 * The words of its first letter only, each compared up to its end: a
 * binary search of them all was a twentieth of reading a large scene. */
static int word_kind(const char *text, size_t len)
{
	unsigned l = (unsigned)((unsigned char)text[0] - 'a');
	if (l >= 26)
		return TK_NAME;
	for (int k = by_letter[l]; k < by_letter[l + 1]; k++) {
		const char *w = reserved[k];
		size_t i = 1;
		while (i < len && text[i] == w[i])
			i++;
		/* the text's bytes all matched, and the word ends there */
		if (i == len && w[i] == '\0')
			return LEX_FIRST_RESERVED + k;
	}
	return TK_NAME;
}

char *lex_show_text(const char *text, size_t len, char *buf, size_t size)
{
	if (len > LEX_SHOW_MAX)
		snprintf(buf, size, "'%.*s...'", LEX_SHOW_MAX - 3, text);
	else
		snprintf(buf, size, "'%.*s'", (int)len, text);
	return buf;
}

char *lex_show(const lex_token *t, char *buf, size_t size)
{
	if (t->kind == TK_EOF) {
		snprintf(buf, size, "<eof>");
		return buf;
	}
	return lex_show_text(t->text, t->len, buf, size);
}

/* Records an error at (line, col) and leaves an end-of-input token in
 * *t so that a caller ignoring the status still stops. */
static vc_status lex_error(lex_state *ls, lex_token *t, vc_status st,
                           int line, int col, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(ls->err_msg, sizeof ls->err_msg, fmt, ap);
	va_end(ap);
	ls->status = st;
	ls->err_line = line;
	ls->err_col = col;
	t->kind = TK_EOF;
	t->text = "";
	t->len = 0;
	ls->p = ls->end;
	return st;
}

const char *lex_number_run(const char *p, const char *end)
{
	const char *q = p + 1;
	while (q < end) {
		unsigned char d = (unsigned char)*q;
		if (is_alnum(d) || d == '.')
			q++;
		else if ((d == '+' || d == '-') && (q[-1] == 'e' || q[-1] == 'E'))
			q++;
		else
			break;
	}
	return q;
}

/* Whether s[0 .. n-1] has the shape of a number:
 *   [sign] (digits ["." {digit}] | "." digits) [("e"|"E") [sign] digits] */
int lex_number_shape(const char *s, size_t n)
{
	size_t i = 0, mant = 0;
	if (i < n && (s[i] == '+' || s[i] == '-'))
		i++;
	while (i < n && is_digit(s[i]))
		i++, mant++;
	if (i < n && s[i] == '.') {
		i++;
		while (i < n && is_digit(s[i]))
			i++, mant++;
	}
	if (mant == 0)
		return 0;
	if (i < n && (s[i] == 'e' || s[i] == 'E')) {
		size_t exp = 0;
		i++;
		if (i < n && (s[i] == '+' || s[i] == '-'))
			i++;
		while (i < n && is_digit(s[i]))
			i++, exp++;
		if (exp == 0)
			return 0;
	}
	return i == n;
}

/* The powers of ten that are exact doubles. */
static const double p10[23] = {
	1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
	1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/* The value of the number token text[0, len) (of the right shape) when
 * its digits make an integer m below 2^53 and its decimal exponent k
 * lies within 22 of 0: m and 10^|k| are then exact doubles, and one
 * product or quotient of them rounds once, to what strtod gives (which
 * rounds correctly), at a fraction of its cost.  0 otherwise. */
static int fast_number(const char *text, size_t len, double *out)
{
	const char *p = text, *end = text + len;
	int neg = 0, k = 0;
	uint64_t m = 0;
	if (p < end && (*p == '+' || *p == '-'))
		neg = *p++ == '-';
	for (int frac = 0; p < end; p++) {
		if (*p == '.' && !frac) {
			frac = 1;
			continue;
		}
		if (!is_digit((unsigned char)*p))
			break;
		if (m > ((UINT64_C(1) << 53) - 10) / 10)
			return 0;
		m = 10 * m + (uint64_t)(*p - '0');
		k -= frac;
	}
	if (p < end) {  /* the exponent */
		int eneg = 0, e = 0;
		p++;
		if (p < end && (*p == '+' || *p == '-'))
			eneg = *p++ == '-';
		for (; p < end; p++) {
			if (e > 1000)
				return 0;
			e = 10 * e + (*p - '0');
		}
		k += eneg ? -e : e;
	}
	if (k < -22 || k > 22)
		return 0;
	double v = (double)m;
	v = k < 0 ? v / p10[-k] : v * p10[k];
	*out = neg ? -v : v;
	return 1;
}

/* The common number, [sign] digits with at most one '.' among or after
 * them, read in the one pass that finds its end: the end (the token's,
 * as lex_number_run finds it) when the next byte cannot continue a
 * number, its digits make an integer below 2^53 and at most 22 of them
 * follow the point, with its value in *out as fast_number gives it;
 * NULL for every other text, which the general path reads. */
static const char *simple_number(const char *p, const char *end, double *out)
{
	int neg = 0, point = 0, k = 0, digits = 0;
	uint64_t m = 0;
	if (*p == '+' || *p == '-')
		neg = *p++ == '-';
	for (; p < end; p++) {
		unsigned d = (unsigned)((unsigned char)*p - '0');
		if (d < 10) {
			if (m > ((UINT64_C(1) << 53) - 10) / 10)
				return NULL;
			m = 10 * m + d;
			digits++;
			k -= point;
		} else if (*p == '.' && !point) {
			point = 1;
		} else {
			break;
		}
	}
	if (digits == 0 || k < -22 ||
	    (p < end && (is_alnum((unsigned char)*p) || *p == '.')))
		return NULL;
	double v = (double)m;
	v = k < 0 ? v / p10[-k] : v;
	*out = neg ? -v : v;
	return p;
}

/* Converts the number token *t (already of the right shape) with strtod.
 * strtod reads the decimal point of the current locale: when the host
 * program set one other than '.', retry with it in place of the '.'. */
static vc_status convert_number(lex_state *ls, lex_token *t)
{
	if (fast_number(t->text, t->len, &t->num))
		return VC_OK;
	if (t->len + 1 > ls->bufsize) {
		size_t n = ls->bufsize ? ls->bufsize : 64;
		while (n < t->len + 1)
			n *= 2;
		char *b = realloc(ls->buf, n);
		if (!b)
			return lex_error(ls, t, VC_ERR_NOMEM, t->line, t->col,
			                 "not enough memory");
		ls->buf = b;
		ls->bufsize = n;
	}
	memcpy(ls->buf, t->text, t->len);
	ls->buf[t->len] = '\0';
	char *endp;
	double v = strtod(ls->buf, &endp);
	if (endp != ls->buf + t->len) {
		char *dot = strchr(ls->buf, '.');
		const char *dp = localeconv()->decimal_point;
		if (dot && dp && dp[0] && !dp[1])
			*dot = dp[0];
		v = strtod(ls->buf, &endp);
	}
	if (endp != ls->buf + t->len) {
		char shown[LEX_SHOW_MAX + 3];
		return lex_error(ls, t, VC_ERR_SYNTAX, t->line, t->col,
		                 "malformed number near %s",
		                 lex_show(t, shown, sizeof shown));
	}
	if (isinf(v)) {
		char shown[LEX_SHOW_MAX + 3];
		return lex_error(ls, t, VC_ERR_RANGE, t->line, t->col,
		                 "number out of range near %s",
		                 lex_show(t, shown, sizeof shown));
	}
	t->num = v;
	return VC_OK;
}

/* Whether a number starts at p: a digit, or a "." followed by a digit,
 * either of them after one sign. */
static int number_start(const char *p, const char *end)
{
	if (p < end && (*p == '+' || *p == '-'))
		p++;
	if (p < end && is_digit((unsigned char)*p))
		return 1;
	return p + 1 < end && p[0] == '.' && is_digit((unsigned char)p[1]);
}

/* Reads one token into *t. */
static vc_status read_token(lex_state *ls, lex_token *t)
{
	const char *p = ls->p, *end = ls->end;
	t->num = 0;
	for (;;) {
		/* skip blanks and comments */
		while (p < end && is_space((unsigned char)*p)) {
			if (*p == '\n') {
				ls->line++;
				ls->linestart = p + 1;
			}
			p++;
		}
		if (p < end && *p == '#') {
			/* A comment may hold any byte but NUL (UTF-8 prose). */
			while (p < end && *p != '\n') {
				if (*p == '\0')
					return lex_error(ls, t, VC_ERR_SYNTAX, ls->line,
					                 (int)(p - ls->linestart) + 1,
					                 "unexpected character '\\x00'");
				p++;
			}
			continue;
		}
		break;
	}
	t->text = p;
	t->line = ls->line;
	t->col = (int)(p - ls->linestart) + 1;
	if (p == end) {
		t->kind = TK_EOF;
		t->text = "";
		t->len = 0;
		ls->p = p;
		return VC_OK;
	}
	unsigned char c = (unsigned char)*p;
	if (c == '{' || c == '}' || c == '=') {
		t->kind = c == '{' ? TK_LBRACE : c == '}' ? TK_RBRACE : TK_EQUALS;
		t->len = 1;
		ls->p = p + 1;
		return VC_OK;
	}
	if (is_alpha(c)) {
		const char *q = p + 1;
		while (q < end && is_alnum((unsigned char)*q))
			q++;
		t->len = (size_t)(q - p);
		t->kind = word_kind(p, t->len);
		ls->p = q;
		return VC_OK;
	}
	if (number_start(p, end)) {
		const char *q = simple_number(p, end, &t->num);
		if (q) {
			t->kind = TK_NUMBER;
			t->len = (size_t)(q - p);
			ls->p = q;
			return VC_OK;
		}
		/* Take the longest run that could belong to a number, as Lua
		 * does, so that "3x" or "1.2.3" is one malformed token rather
		 * than a number followed by something. */
		q = lex_number_run(p, end);
		t->kind = TK_NUMBER;
		t->len = (size_t)(q - p);
		ls->p = q;
		if (!lex_number_shape(p, t->len)) {
			char shown[LEX_SHOW_MAX + 3];
			return lex_error(ls, t, VC_ERR_SYNTAX, t->line, t->col,
			                 "malformed number near %s",
			                 lex_show(t, shown, sizeof shown));
		}
		return convert_number(ls, t);
	}
	if (c < 0x20 || c >= 0x7f)
		return lex_error(ls, t, VC_ERR_SYNTAX, t->line, t->col,
		                 "unexpected character '\\x%02x'", (unsigned)c);
	return lex_error(ls, t, VC_ERR_SYNTAX, t->line, t->col,
	                 "unexpected character '%c'", c);
}

vc_status lex_init(lex_state *ls, const char *text, size_t len)
{
	memset(ls, 0, sizeof *ls);
	if (!text)
		text = "";
	ls->p = text;
	ls->end = text + len;
	ls->linestart = text;
	ls->line = 1;
	ls->status = VC_OK;
	return lex_next(ls);
}

void lex_free(lex_state *ls)
{
	free(ls->buf);
	ls->buf = NULL;
	ls->bufsize = 0;
}

vc_status lex_next(lex_state *ls)
{
	if (ls->status != VC_OK)
		return ls->status;
	if (ls->has_ahead) {
		ls->t = ls->ahead;
		ls->has_ahead = 0;
		return VC_OK;
	}
	return read_token(ls, &ls->t);
}

vc_status lex_lookahead(lex_state *ls)
{
	if (ls->status != VC_OK)
		return ls->status;
	if (ls->has_ahead)
		return VC_OK;
	vc_status st = read_token(ls, &ls->ahead);
	if (st == VC_OK)
		ls->has_ahead = 1;
	return st;
}

vc_status lex_read_all(FILE *f, size_t limit, char **out, size_t *len)
{
	/* One byte beyond the limit tells a file of exactly the limit from a
	 * larger one. */
	const size_t cap_max = limit + 1;
	char *buf = NULL;
	size_t n = 0, cap = 0;
	*out = NULL;
	*len = 0;
	for (;;) {
		if (n == cap) {
			if (cap == cap_max)
				break;
			size_t ncap = cap ? 2 * cap : 65536;
			if (ncap > cap_max)
				ncap = cap_max;
			char *p = realloc(buf, ncap);
			if (!p) {
				free(buf);
				return VC_ERR_NOMEM;
			}
			buf = p;
			cap = ncap;
		}
		size_t got = fread(buf + n, 1, cap - n, f);
		n += got;
		if (got == 0 || n < cap) {
			if (ferror(f)) {
				free(buf);
				return VC_ERR_IO;
			}
			if (feof(f))
				break;
		}
	}
	if (n > limit) {
		free(buf);
		return VC_ERR_LIMIT;
	}
	*out = buf;
	*len = n;
	return VC_OK;
}

vc_status lex_parse_file(vc_scene *scene, FILE *f, const char *name,
                         size_t limit, const char *what,
                         vc_status (*parse)(vc_scene *, const char *, size_t,
                                            const char *, const void *),
                         const void *ctx)
{
	if (!scene)
		return VC_ERR_MISUSE;
	const char *file = name ? name : "<string>";
	if (!f)
		return vc_scene_fail(scene, VC_ERR_MISUSE, file, 0, 0, "no file");
	char *buf;
	size_t n;
	vc_status st = lex_read_all(f, limit, &buf, &n);
	if (st) {
		char msg[64];
		snprintf(msg, sizeof msg, "%s%s",
		         st == VC_ERR_NOMEM ? "out of memory" :
		         st == VC_ERR_IO ? "cannot read the " : "input too large",
		         st == VC_ERR_IO ? what : "");
		return vc_scene_fail(scene, st, file, 0, 0, msg);
	}
	st = parse(scene, buf ? buf : "", n, name, ctx);
	free(buf);
	return st;
}

vc_status lex_check_input(vc_scene *scene, const char *text, size_t len,
                          const char *file, size_t limit)
{
	if (!text && len)
		return vc_scene_fail(scene, VC_ERR_MISUSE, file, 0, 0,
		                     "no text to parse");
	if (len > limit)
		return vc_scene_fail(scene, VC_ERR_LIMIT, file, 0, 0,
		                     "input too large");
	return VC_OK;
}

int lex_grow(void **arr, size_t *size, size_t need, size_t elem)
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

vc_status lex_vfail(vc_scene *scene, vc_status st, const char *file,
                    int line, int col, const char *fmt, va_list ap)
{
	char msg[256];
	vsnprintf(msg, sizeof msg, fmt, ap);
	return vc_scene_fail(scene, st, file, line, col, msg);
}

vc_status lex_relay(vc_scene *scene, vc_status st, const char *file,
                    int line, int col)
{
	/* copied first: recording the new error releases the old one */
	char msg[256];
	const vc_error *e = vc_scene_error(scene);
	const char *m = e && e->message && e->message[0] ? e->message
	                                                 : vc_status_str(st);
	snprintf(msg, sizeof msg, "%s", m);
	return vc_scene_fail(scene, st, file, line, col, msg);
}
