/*
 * lex.h - the lexer of the scene language (lang/GRAMMAR.md).
 *
 * The lexer turns a byte string into tokens on demand: the current token
 * and at most one token of lookahead.  Tokens point into the text, which
 * the caller keeps alive and unchanged while the lexer is used.  The lexer
 * allocates only a scratch buffer for number conversion (plain malloc,
 * released by lex_free); it records no error anywhere but in its own state.
 */
#ifndef VC_LEX_H
#define VC_LEX_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#include "vecino.h"

/* Token kinds.  The reserved words come in the alphabetical order of their
 * spelling (lex_reserved_word() maps them back to their text). */
enum lex_kind {
	TK_EOF = 0,
	TK_LBRACE,        /* { */
	TK_RBRACE,        /* } */
	TK_EQUALS,        /* = */
	TK_NUMBER,
	TK_NAME,          /* an identifier that is not a reserved word */
	TK_ABSORPTION,    /* first reserved word */
	TK_AMBIENT,
	TK_BACKGROUND,
	TK_BOX,
	TK_CAMERA,
	TK_CENTER,
	TK_COLOR,
	TK_CONE,
	TK_CUTOFF,
	TK_CYLINDER,
	TK_DIFFERENCE,
	TK_DIFFUSE,
	TK_EYE,
	TK_FOV,
	TK_FRESNEL,
	TK_FROM,
	TK_IMAGE,
	TK_INTERSECTION,
	TK_IOR,
	TK_LIGHT,
	TK_MATERIAL,
	TK_MAX,
	TK_MAX_DEPTH,
	TK_MIN,
	TK_NORMAL,
	TK_OBJECT,
	TK_OFF,
	TK_OFFSET,
	TK_ON,
	TK_PLANE,
	TK_POSITION,
	TK_RADIUS,
	TK_REFLECTION,
	TK_ROTATE,
	TK_SCALE,
	TK_SHADOWS,
	TK_SHININESS,
	TK_SOLID,
	TK_SPECULAR,
	TK_SPHERE,
	TK_TARGET,
	TK_TO,
	TK_TRANSLATE,
	TK_TRANSMISSION,
	TK_UNION,
	TK_UP              /* last reserved word */
};

#define LEX_FIRST_RESERVED TK_ABSORPTION
#define LEX_LAST_RESERVED  TK_UP

/* The longest token text shown in a message; longer ones are cut to
 * LEX_SHOW_MAX - 3 bytes followed by "...". */
#define LEX_SHOW_MAX 32

typedef struct lex_token {
	int kind;             /* enum lex_kind */
	const char *text;     /* into the source; "" at the end of input */
	size_t len;
	int line, col;        /* 1-based; col counts bytes, a tab is one */
	double num;           /* the value of a TK_NUMBER */
} lex_token;

typedef struct lex_state {
	const char *p, *end;      /* the unread rest of the text */
	const char *linestart;    /* the first byte of the current line */
	int line;
	lex_token t;              /* the current token */
	lex_token ahead;          /* the lookahead, when has_ahead */
	int has_ahead;
	char *buf;                /* scratch for strtod, malloc'ed */
	size_t bufsize;
	/* the last error, set when a function returns other than VC_OK */
	vc_status status;
	int err_line, err_col;
	char err_msg[96];
} lex_state;

/* Starts reading text[0 .. len-1] (NUL bytes in it are errors, not its
 * end) and reads the first token into ls->t.  The state needs lex_free()
 * afterwards whatever the result. */
vc_status lex_init(lex_state *ls, const char *text, size_t len);

/* Releases the scratch buffer; the state may not be used afterwards. */
void lex_free(lex_state *ls);

/* Makes the next token current.  On an error ls->t is left as an end of
 * input token, and ls->status, err_line, err_col and err_msg tell what and
 * where; the error repeats on every later call. */
vc_status lex_next(lex_state *ls);

/* Reads the token after the current one into ls->ahead without consuming
 * it (repeated calls read it once). */
vc_status lex_lookahead(lex_state *ls);

/* The spelling of a reserved word kind, or NULL for other kinds. */
const char *lex_reserved_word(int kind);

/* Writes the token as messages show it: <eof> at the end of input, the
 * text between single quotes otherwise, cut as LEX_SHOW_MAX says.  buf
 * should have room for LEX_SHOW_MAX + 3 bytes; the result is always
 * NUL-terminated.  Returns buf. */
char *lex_show(const lex_token *t, char *buf, size_t size);

/* As lex_show, for any byte string (names in messages). */
char *lex_show_text(const char *text, size_t len, char *buf, size_t size);

/* The end of the longest run from p that could belong to a number (as
 * Lua takes it), so that "3x" or "1.2.3" is one malformed token. */
const char *lex_number_run(const char *p, const char *end);

/* Whether s[0..n) has the shape of a number: digits with an optional
 * point and exponent (the sign is read apart). */
int lex_number_shape(const char *s, size_t n);

/* Character classes over ASCII bytes, whatever the locale. */
int lex_is_digit(int c);
int lex_is_alpha(int c);
int lex_is_alnum(int c);
int lex_is_space(int c);

/* Records an error on the scene at file:line:col, the message formatted
 * from fmt and ap (cut to 255 bytes); returns st. */
vc_status lex_vfail(vc_scene *scene, vc_status st, const char *file,
                    int line, int col, const char *fmt, va_list ap);

/* Puts the failure st of a builder call, whose message the builder
 * recorded without a place, at file:line:col; returns st. */
vc_status lex_relay(vc_scene *scene, vc_status st, const char *file,
                    int line, int col);

/* Grows the array *arr of *size elements of elem bytes to hold need
 * (doubling, from 16; at most INT32_MAX elements, so that int32_t
 * indices reach them all); false when memory is short or need is too
 * large, the array then unchanged. */
int lex_grow(void **arr, size_t *size, size_t need, size_t elem);

/* Reads all of f into a new buffer (caller frees *out), refusing more
 * than limit bytes: VC_ERR_LIMIT, VC_ERR_NOMEM or VC_ERR_IO. */
vc_status lex_read_all(FILE *f, size_t limit, char **out, size_t *len);

/* The checks of the entry points on the text they are given: NULL with
 * a length, or more than limit bytes, recorded on the scene at line 0. */
vc_status lex_check_input(vc_scene *scene, const char *text, size_t len,
                          const char *file, size_t limit);

/* The body of the _file entry points: reads all of f (at most limit
 * bytes), then parse(scene, text, len, name).  A failure to read is
 * recorded on the scene at line 0, "cannot read the <what>" for an I/O
 * error.  ctx is passed on to parse.  The text is freed before
 * returning. */
vc_status lex_parse_file(vc_scene *scene, FILE *f, const char *name,
                         size_t limit, const char *what,
                         vc_status (*parse)(vc_scene *, const char *, size_t,
                                            const char *, const void *),
                         const void *ctx);

#endif
