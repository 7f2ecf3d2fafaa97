/*
 * parser.h - what the files of the scene-language parser share
 * (lang/GRAMMAR.md): the parser's state, the helpers for errors and
 * tokens (tokens.c), the name tables (names.c), numbers, items and blocks
 * of keyword-value pairs (block.c), the solid rules (solid.c) and the
 * statements (stat.c).  Internal to lang/parse/; the library's users see
 * only vc_scene_parse() and vc_scene_parse_file() of vecino.h.
 *
 * Every function returning a vc_status records the first error on the
 * scene with its place at once; the status travels back up unchanged.
 */
#ifndef VC_PARSER_H
#define VC_PARSER_H

#include <stddef.h>
#include <stdint.h>

#include "vecino.h"
#include "../lex.h"

#define PARSE_MAXDEPTH 20000                  /* nested solids */
#define PARSE_MAXINPUT ((size_t)256 << 20)    /* bytes of scene text */
#define PARSE_MAXPIXELS ((int64_t)1 << 30)
#define NPARAMS_MAX 24                        /* numbers of a block_spec */

#if defined(__GNUC__)
#define NOINLINE __attribute__((noinline))
#else
#define NOINLINE
#endif

/* A transform or paint written in a block, applied once the block's solid
 * is built, in the order written. */
typedef struct parse_pending {
	int kind;           /* TK_TRANSLATE, TK_ROTATE, TK_SCALE, TK_COLOR or
	                       TK_MATERIAL (the last two paint) */
	vc_material mat;    /* of a paint */
	double v[3];        /* of a transform */
	int line, col;      /* of its keyword */
} parse_pending;

/* A defined name: solids and materials have a table each. */
typedef struct name_entry {
	const char *name;   /* into the scene text; NULL in a free slot */
	size_t len;
	int32_t value;      /* a vc_solid or a vc_material */
	int line;           /* of the definition */
} name_entry;

/* Open addressing with linear probing; size is 0 or a power of two and
 * the table is kept at most half full. */
typedef struct name_table {
	name_entry *slot;
	size_t n, size;
} name_table;

/* The values one block keyword takes: its keyword and how many numbers. */
typedef struct block_param {
	int tok;
	int n;
} block_param;

/* What a block of keyword-value pairs accepts, and the defaults. */
typedef struct block_spec {
	int kind;                  /* the keyword opening the construct */
	block_param param[12];     /* ended by tok 0 */
	double defaults[NPARAMS_MAX]; /* the values of all params, in order */
} block_spec;

/* A CSG block being read: its keyword, where its children and items
 * start on P->kid and P->item. */
typedef struct parse_open {
	int kind;                   /* TK_UNION, TK_INTERSECTION, TK_DIFFERENCE */
	int line, col;              /* of the keyword */
	int oline, ocol;            /* of its '{' */
	size_t ibase, kbase;
} parse_open;

/* The top-level settings that may be given once (P->setting_line). */
enum { SET_IMAGE, SET_BACKGROUND, SET_AMBIENT, SET_SHADOWS, SET_CAMERA,
       SET_MAX_DEPTH, SET_CUTOFF, NSET };

typedef struct parser {
	vc_scene *scene;
	const char *file;           /* the name in error places */
	lex_state ls;
	int depth;                  /* of nested solids */
	vc_solid result;            /* the solid the last solid rule built */
	parse_pending *item;        /* pending items of the open blocks */
	size_t nitem, itemsize;
	vc_solid *kid;              /* children of the open CSG blocks */
	size_t nkid, kidsize;
	parse_open *open;           /* the open CSG blocks, innermost last */
	size_t nopen, opensize;
	name_table solids, materials;
	int setting_line[NSET];     /* where each setting was given, or 0 */
	double trace[2];            /* max_depth and cutoff as given so far */
	int64_t objects;
} parser;

/* ---- tokens.c: errors -------------------------------------------------- */

/* Records an error at a place; the message gets no place of its own. */
vc_status parse_error(parser *P, vc_status st, int line, int col,
                      const char *fmt, ...);
/* "<what> near 'token'" at the current token. */
vc_status parse_error_near(parser *P, const char *what);
/* "unexpected 'token'", or "unexpected 'token' in <where>" where the
 * construct is a keyword (kind) or, for kind TK_NAME, a solid's name. */
vc_status parse_unexpected(parser *P, int kind, const char *name, size_t len);
/* Puts a builder's failure at a place in the text. */
vc_status parse_relay(parser *P, vc_status st, int line, int col);
vc_status parse_no_memory(parser *P);
/* Passes on the lexer's error. */
vc_status parse_lex_failed(parser *P);

/* ---- tokens.c: tokens -------------------------------------------------- */

vc_status parse_next(parser *P);
int parse_check(const parser *P, int kind);
/* Consumes a token of kind, or fails with "<what> expected near ...". */
vc_status parse_expect(parser *P, int kind, const char *what);
/* The '}' closing the '{' at (line, col). */
vc_status parse_check_match(parser *P, int line, int col);
/* A word that has no business in a block. */
int parse_is_stray(int kind);
int parse_is_item(int kind);
int parse_starts_solid(int kind);

/* ---- names.c ---------------------------------------------------------- */

/* The entry of name, or NULL. */
const name_entry *names_find(const name_table *tb, const char *s, size_t len);
/* Adds a name not in the table; false when memory is short. */
int names_add(name_table *tb, const char *s, size_t len, int32_t value,
              int line);
void names_free(name_table *tb);

/* ---- block.c ---------------------------------------------------------- */

/* NUMBER, and vec3 = NUMBER NUMBER NUMBER . */
vc_status parse_number(parser *P, double *out);
vc_status parse_vec3(parser *P, double v[3]);
/* item: one transform or paint onto P->item; the open block's items are
 * P->item[base ..]. */
vc_status parse_item(parser *P, size_t base);
/* Applies the items P->item[base ..] to P->result in order and drops
 * them; for an object (objmat non-NULL) a paint sets *objmat instead. */
vc_status parse_apply_items(parser *P, size_t base, vc_material *objmat);
/* "{" { item } "}", then the items applied; a stray word is unexpected
 * in kind (TK_NAME: in the solid name[0..len)). */
vc_status parse_item_block(parser *P, int kind, const char *name, size_t len,
                           vc_material *objmat);
/* The keyword-value pairs of a block, '{' to '}': val from the defaults,
 * bit i of *seen for each spec->param[i] given. */
vc_status parse_block(parser *P, const block_spec *spec, double *val,
                      unsigned *seen, int with_items);

/* ---- solid.c ---------------------------------------------------------- */

/* solidexpr, into P->result. */
vc_status parse_solid_expr(parser *P);
/* reference = NAME [ "{" { item } "}" ], into P->result. */
vc_status parse_reference(parser *P, int with_block);

/* ---- stat.c ----------------------------------------------------------- */

/* scene = { statement } EOF . */
vc_status parse_scene(parser *P);

#endif
