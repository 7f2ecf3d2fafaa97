/*
 * parse.c - the recursive-descent parser of the scene language
 * (lang/GRAMMAR.md).  It builds the scene through the public builder of
 * vecino.h only, then compiles it.
 *
 * Shape: one function per grammar rule, its production in the comment
 * above it; the current token in P->ls.t.  Every function returns a
 * vc_status; the first error is recorded on the scene with its place at
 * once and the status travels back up unchanged.
 *
 * Solids nest as deep as PARSE_MAXDEPTH, so the functions on the recursive
 * path (solid_expr, csg) keep their frames small: a built solid travels in
 * P->result, CSG children wait on the shared P->kid stack and pending
 * transforms and paints on the shared P->item stack, and everything that
 * needs arrays or buffers lives in leaf functions kept out of line.
 */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"  /* for VC_API only: lang/ uses the public API */
#include "lex.h"

#define PARSE_MAXDEPTH 20000                  /* nested solids */
#define PARSE_MAXINPUT ((size_t)256 << 20)    /* bytes of scene text */
#define PARSE_MAXPIXELS ((int64_t)1 << 28)

#if defined(__GNUC__)
#define NOINLINE __attribute__((noinline))
#else
#define NOINLINE
#endif

/* A transform or paint written in a block, applied once the block's solid
 * is built, in the order written. */
typedef struct parse_item {
	int kind;           /* TK_TRANSLATE, TK_ROTATE, TK_SCALE, TK_COLOR or
	                       TK_MATERIAL (the last two paint) */
	vc_material mat;    /* of a paint */
	double v[3];        /* of a transform */
	int line, col;      /* of its keyword */
} parse_item;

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
	block_param param[5];      /* ended by tok 0 */
	double defaults[10];       /* the values of all params, in order */
} block_spec;

#define NPARAMS_MAX 10

static const block_spec spec_camera = {
	TK_CAMERA, { { TK_EYE, 3 }, { TK_TARGET, 3 }, { TK_UP, 3 }, { TK_FOV, 1 } },
	{ 0, 0, 0, 0, 0, 0, 0, 0, 1, 40 }
};
static const block_spec spec_light = {
	TK_LIGHT, { { TK_POSITION, 3 }, { TK_COLOR, 3 } },
	{ 0, 0, 0, 1, 1, 1 }
};
static const block_spec spec_material = {
	TK_MATERIAL, { { TK_COLOR, 3 }, { TK_AMBIENT, 1 }, { TK_DIFFUSE, 1 } },
	{ 0.8, 0.8, 0.8, 1, 1 }
};
static const block_spec spec_sphere = {
	TK_SPHERE, { { TK_CENTER, 3 }, { TK_RADIUS, 1 } },
	{ 0, 0, 0, 1 }
};
static const block_spec spec_cylinder = {
	TK_CYLINDER, { { TK_FROM, 3 }, { TK_TO, 3 }, { TK_RADIUS, 1 } },
	{ 0, 0, 0, 0, 0, 1, 1 }
};
static const block_spec spec_cone = {
	TK_CONE, { { TK_FROM, 3 }, { TK_TO, 3 }, { TK_RADIUS, 2 } },
	{ 0, 0, 0, 0, 0, 1, 1, 0 }
};
static const block_spec spec_box = {
	TK_BOX, { { TK_MIN, 3 }, { TK_MAX, 3 } },
	{ 0, 0, 0, 1, 1, 1 }
};
static const block_spec spec_plane = {
	TK_PLANE, { { TK_NORMAL, 3 }, { TK_OFFSET, 1 } },
	{ 0, 0, 1, 0 }
};

/* The top-level settings that may be given once (P->setting_line). */
enum { SET_IMAGE, SET_BACKGROUND, SET_AMBIENT, SET_SHADOWS, SET_CAMERA, NSET };

typedef struct parser {
	vc_scene *scene;
	const char *file;           /* the name in error places */
	lex_state ls;
	int depth;                  /* of nested solids */
	vc_solid result;            /* the solid the last solid rule built */
	parse_item *item;           /* pending items of the open blocks */
	size_t nitem, itemsize;
	vc_solid *kid;              /* children of the open CSG blocks */
	size_t nkid, kidsize;
	name_table solids, materials;
	int setting_line[NSET];     /* where each setting was given, or 0 */
	int64_t objects;
} parser;

/* ---- errors -------------------------------------------------------------- */

/* Records an error at a place; the message gets no place of its own. */
static NOINLINE vc_status error_at(parser *P, vc_status st, int line, int col,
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
static NOINLINE vc_status error_near(parser *P, const char *what)
{
	char shown[LEX_SHOW_MAX + 3];
	const lex_token *t = &P->ls.t;
	return error_at(P, VC_ERR_SYNTAX, t->line, t->col, "%s near %s", what,
	                lex_show(t, shown, sizeof shown));
}

/* "unexpected 'token'", or "unexpected 'token' in <where>" where the
 * construct is a keyword (kind) or, for kind TK_NAME, a solid's name. */
static NOINLINE vc_status unexpected(parser *P, int kind, const char *name,
                                     size_t len)
{
	char shown[LEX_SHOW_MAX + 3], where[LEX_SHOW_MAX + 3];
	const lex_token *t = &P->ls.t;
	lex_show(t, shown, sizeof shown);
	if (kind == TK_EOF)
		return error_at(P, VC_ERR_SYNTAX, t->line, t->col, "unexpected %s",
		                shown);
	if (kind == TK_NAME)
		lex_show_text(name, len, where, sizeof where);
	else
		snprintf(where, sizeof where, "%s", lex_reserved_word(kind));
	return error_at(P, VC_ERR_SYNTAX, t->line, t->col, "unexpected %s in %s",
	                shown, where);
}

/* Passes on the lexer's error. */
static NOINLINE vc_status lex_failed(parser *P)
{
	const lex_state *ls = &P->ls;
	return error_at(P, ls->status, ls->err_line, ls->err_col, "%s",
	                ls->err_msg);
}

/* Puts a builder's failure at a place in the text: the builder recorded
 * its message without one.  The message is copied first because recording
 * the new error releases the old one. */
static NOINLINE vc_status relay(parser *P, vc_status st, int line, int col)
{
	char msg[256];
	const vc_error *e = vc_scene_error(P->scene);
	const char *m = e && e->message && e->message[0] ? e->message
	                                                 : vc_status_str(st);
	snprintf(msg, sizeof msg, "%s", m);
	return vc_scene_fail(P->scene, st, P->file, line, col, msg);
}

static NOINLINE vc_status no_memory(parser *P)
{
	return error_at(P, VC_ERR_NOMEM, P->ls.t.line, P->ls.t.col,
	                "out of memory");
}

/* ---- tokens -------------------------------------------------------------- */

static vc_status next(parser *P)
{
	return lex_next(&P->ls) == VC_OK ? VC_OK : lex_failed(P);
}

static int check(const parser *P, int kind)
{
	return P->ls.t.kind == kind;
}

/* Consumes the current token when it is of kind; whether it was. */
static int accept(parser *P, int kind, vc_status *st)
{
	if (!check(P, kind))
		return 0;
	*st = next(P);
	return 1;
}

/* Consumes a token of kind, or fails with "<what> expected near ...". */
static NOINLINE vc_status expect(parser *P, int kind, const char *what)
{
	vc_status st;
	if (accept(P, kind, &st))
		return st;
	char msg[48];
	snprintf(msg, sizeof msg, "%s expected", what);
	return error_near(P, msg);
}

/* The '}' closing the '{' at (line, col).  Lua style: when the opener is
 * on another line, the message says where it is. */
static NOINLINE vc_status check_match(parser *P, int line, int col)
{
	vc_status st;
	if (accept(P, TK_RBRACE, &st))
		return st;
	if (P->ls.t.line == line)
		return error_near(P, "'}' expected");
	char msg[80];
	snprintf(msg, sizeof msg, "'}' expected (to close '{' at line %d col %d)",
	         line, col);
	return error_near(P, msg);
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
static int is_stray(int kind)
{
	switch (kind) {
	case TK_IMAGE: case TK_BACKGROUND: case TK_SHADOWS: case TK_CAMERA:
	case TK_LIGHT: case TK_SOLID: case TK_OBJECT:
		return 0;
	default:
		return is_word(kind);
	}
}

static int is_item(int kind)
{
	return kind == TK_TRANSLATE || kind == TK_ROTATE || kind == TK_SCALE
	    || kind == TK_COLOR || kind == TK_MATERIAL;
}

static int is_paint(int kind)
{
	return kind == TK_COLOR || kind == TK_MATERIAL;
}

static int starts_solid(int kind)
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

/* NUMBER */
static vc_status number(parser *P, double *out)
{
	if (!check(P, TK_NUMBER))
		return error_near(P, "number expected");
	*out = P->ls.t.num;
	return next(P);
}

/* vec3 = NUMBER NUMBER NUMBER . */
static vc_status vec3(parser *P, double v[3])
{
	vc_status st = VC_OK;
	for (int i = 0; i < 3 && st == VC_OK; i++)
		st = number(P, &v[i]);
	return st;
}

/* ---- names ------------------------------------------------------------- */

static size_t hash_name(const char *s, size_t len)
{
	uint64_t h = 1469598103934665603u;       /* FNV-1a */
	for (size_t i = 0; i < len; i++) {
		h ^= (unsigned char)s[i];
		h *= 1099511628211u;
	}
	return (size_t)h;
}

/* The entry of name, or NULL. */
static const name_entry *names_find(const name_table *tb, const char *s,
                                    size_t len)
{
	if (tb->size == 0)
		return NULL;
	size_t mask = tb->size - 1;
	for (size_t i = hash_name(s, len) & mask;; i = (i + 1) & mask) {
		const name_entry *e = &tb->slot[i];
		if (!e->name)
			return NULL;
		if (e->len == len && memcmp(e->name, s, len) == 0)
			return e;
	}
}

static void names_put(name_table *tb, const name_entry *e)
{
	size_t mask = tb->size - 1;
	size_t i = hash_name(e->name, e->len) & mask;
	while (tb->slot[i].name)
		i = (i + 1) & mask;
	tb->slot[i] = *e;
	tb->n++;
}

/* Adds a name not in the table; false when memory is short. */
static int names_add(name_table *tb, const char *s, size_t len, int32_t value,
                     int line)
{
	if (2 * (tb->n + 1) > tb->size) {
		size_t nsize = tb->size ? 2 * tb->size : 64;
		name_entry *old = tb->slot;
		size_t osize = tb->size;
		tb->slot = calloc(nsize, sizeof *tb->slot);
		if (!tb->slot) {
			tb->slot = old;
			return 0;
		}
		tb->size = nsize;
		tb->n = 0;
		for (size_t i = 0; i < osize; i++)
			if (old[i].name)
				names_put(tb, &old[i]);
		free(old);
	}
	name_entry e = { s, len, value, line };
	names_put(tb, &e);
	return 1;
}

static void names_free(name_table *tb)
{
	free(tb->slot);
	tb->slot = NULL;
	tb->n = tb->size = 0;
}

/* ---- the shared stacks ------------------------------------------------- */

static int grow(void **arr, size_t *size, size_t need, size_t elem)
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

static vc_status push_kid(parser *P, vc_solid s)
{
	if (!grow((void **)&P->kid, &P->kidsize, P->nkid + 1, sizeof *P->kid))
		return no_memory(P);
	P->kid[P->nkid++] = s;
	return VC_OK;
}

/* Applies the items P->item[base ..] to P->result in order and drops them.
 * For an object (objmat non-NULL) a paint sets *objmat instead. */
static NOINLINE vc_status apply_items(parser *P, size_t base,
                                      vc_material *objmat)
{
	for (size_t i = base; i < P->nitem; i++) {
		const parse_item *it = &P->item[i];
		vc_solid a = P->result;
		vc_status st = VC_OK;
		switch (it->kind) {
		case TK_TRANSLATE:
			st = vc_translate(P->scene, a, it->v, &P->result);
			break;
		case TK_ROTATE:
			st = vc_rotate(P->scene, a, it->v, &P->result);
			break;
		case TK_SCALE:
			st = vc_scale(P->scene, a, it->v, &P->result);
			break;
		default:  /* a paint */
			if (objmat)
				*objmat = it->mat;
			else
				st = vc_paint(P->scene, a, it->mat, &P->result);
			break;
		}
		if (st != VC_OK)
			return relay(P, st, it->line, it->col);
	}
	P->nitem = base;
	return VC_OK;
}

/* ---- items --------------------------------------------------------------- */

/* item      = transform | "color" vec3 | "material" NAME .
 * transform = "translate" vec3 | "rotate" vec3
 *           | "scale" NUMBER [ NUMBER NUMBER ] .
 * The items of the open block are P->item[base ..]: one paint at most. */
static NOINLINE vc_status item(parser *P, size_t base)
{
	const lex_token kw = P->ls.t;
	const char *word = lex_reserved_word(kw.kind);
	vc_status st;
	if (is_paint(kw.kind)) {
		for (size_t i = base; i < P->nitem; i++) {
			int k = P->item[i].kind;
			if (k == kw.kind)
				return error_at(P, VC_ERR_SYNTAX, kw.line, kw.col,
				                "duplicate '%s'", word);
			if (is_paint(k))
				return error_at(P, VC_ERR_SYNTAX, kw.line, kw.col,
				                "'%s' conflicts with '%s'", word,
				                lex_reserved_word(k));
		}
	}
	if (!grow((void **)&P->item, &P->itemsize, P->nitem + 1, sizeof *P->item))
		return no_memory(P);
	parse_item it;
	memset(&it, 0, sizeof it);
	it.kind = kw.kind;
	it.mat = VC_NO_MATERIAL;
	it.line = kw.line;
	it.col = kw.col;
	if ((st = next(P)) != VC_OK)
		return st;
	switch (kw.kind) {
	case TK_TRANSLATE:
	case TK_ROTATE:
		st = vec3(P, it.v);
		break;
	case TK_SCALE:
		st = number(P, &it.v[0]);
		if (st == VC_OK && check(P, TK_NUMBER)) {
			if ((st = number(P, &it.v[1])) == VC_OK)
				st = number(P, &it.v[2]);
		} else {
			it.v[1] = it.v[2] = it.v[0];
		}
		if (st == VC_OK && (it.v[0] == 0 || it.v[1] == 0 || it.v[2] == 0))
			return error_at(P, VC_ERR_RANGE, kw.line, kw.col,
			                "scale: factors must be non-zero");
		break;
	case TK_COLOR: {
		double c[3];
		if ((st = vec3(P, c)) != VC_OK)
			return st;
		if (c[0] < 0 || c[1] < 0 || c[2] < 0)
			return error_at(P, VC_ERR_RANGE, kw.line, kw.col,
			                "color: components must be >= 0");
		st = vc_material_new(P->scene, c, 1, 1, &it.mat);
		if (st != VC_OK)
			return relay(P, st, kw.line, kw.col);
		break;
	}
	default: {  /* TK_MATERIAL */
		const lex_token *t = &P->ls.t;
		if (!check(P, TK_NAME))
			return error_near(P, "name expected");
		const name_entry *e = names_find(&P->materials, t->text, t->len);
		if (!e) {
			char shown[LEX_SHOW_MAX + 3];
			return error_at(P, VC_ERR_SYNTAX, t->line, t->col,
			                "undefined material %s",
			                lex_show(t, shown, sizeof shown));
		}
		it.mat = e->value;
		st = next(P);
		break;
	}
	}
	if (st != VC_OK)
		return st;
	P->item[P->nitem++] = it;
	return VC_OK;
}

/* The keyword-value pairs of a block: '{', pairs of spec (each keyword
 * once) and, when with_items, items, then '}'.  Fills val from the
 * defaults, sets bit i of *seen for each spec->param[i] given. */
static NOINLINE vc_status param_block(parser *P, const block_spec *spec,
                                      double *val, unsigned *seen,
                                      int with_items)
{
	size_t base = P->nitem, nval = 0;
	vc_status st;
	for (int i = 0; spec->param[i].tok; i++)
		nval += (size_t)spec->param[i].n;
	memcpy(val, spec->defaults, nval * sizeof *val);
	*seen = 0;
	const int oline = P->ls.t.line, ocol = P->ls.t.col;
	if ((st = expect(P, TK_LBRACE, "'{'")) != VC_OK)
		return st;
	for (;;) {
		const lex_token *t = &P->ls.t;
		int i = 0;
		size_t off = 0;
		while (spec->param[i].tok && spec->param[i].tok != t->kind)
			off += (size_t)spec->param[i++].n;
		if (spec->param[i].tok) {
			if (*seen & (1u << i))
				return error_at(P, VC_ERR_SYNTAX, t->line, t->col,
				                "duplicate '%s'",
				                lex_reserved_word(t->kind));
			*seen |= 1u << i;
			if ((st = next(P)) != VC_OK)
				return st;
			for (int k = 0; k < spec->param[i].n; k++)
				if ((st = number(P, &val[off + (size_t)k])) != VC_OK)
					return st;
		} else if (with_items && is_item(t->kind)) {
			if ((st = item(P, base)) != VC_OK)
				return st;
		} else if (is_stray(t->kind)) {
			return unexpected(P, spec->kind, NULL, 0);
		} else {
			break;
		}
	}
	return check_match(P, oline, ocol);
}

/* ---- solids -------------------------------------------------------------- */

static vc_status solid_expr(parser *P);

/* sphere   = "sphere" "{" { "center" vec3 | "radius" NUMBER | item } "}" .
 * cylinder = "cylinder" "{" { "from" vec3 | "to" vec3 | "radius" NUMBER
 *                           | item } "}" .
 * cone     = "cone" "{" { "from" vec3 | "to" vec3 | "radius" NUMBER NUMBER
 *                       | item } "}" .
 * box      = "box" "{" { "min" vec3 | "max" vec3 | item } "}" .
 * plane    = "plane" "{" { "normal" vec3 | "offset" NUMBER | item } "}" .
 * The values are checked here so that the message names what is wrong;
 * errors in them are reported at the keyword. */
static NOINLINE vc_status primitive(parser *P, const block_spec *spec)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	const size_t base = P->nitem;
	double v[NPARAMS_MAX];
	unsigned seen;
	vc_status st;
	if ((st = next(P)) != VC_OK)
		return st;
	if ((st = param_block(P, spec, v, &seen, 1)) != VC_OK)
		return st;
	const char *bad = NULL;
	/* from = to; only cylinders and cones have both (a sphere or a plane
	 * leaves v[4] and v[5] unset) */
	int same = (spec->kind == TK_CYLINDER || spec->kind == TK_CONE) &&
	           v[0] == v[3] && v[1] == v[4] && v[2] == v[5];
	switch (spec->kind) {
	case TK_SPHERE:
		if (!(v[3] > 0))
			bad = "sphere: radius must be > 0";
		else
			st = vc_sphere(P->scene, v, v[3], &P->result);
		break;
	case TK_CYLINDER:
		if (!(v[6] > 0))
			bad = "cylinder: radius must be > 0";
		else if (same)
			bad = "cylinder: 'from' and 'to' are the same point";
		else
			st = vc_cylinder(P->scene, v, v + 3, v[6], &P->result);
		break;
	case TK_CONE:
		if (!(v[6] >= 0 && v[7] >= 0) || (v[6] == 0 && v[7] == 0))
			bad = "cone: radii must be >= 0 and not both 0";
		else if (same)
			bad = "cone: 'from' and 'to' are the same point";
		else
			st = vc_cone(P->scene, v, v + 3, v[6], v[7], &P->result);
		break;
	case TK_BOX:
		if (!(v[0] < v[3] && v[1] < v[4] && v[2] < v[5]))
			bad = "box: 'min' must be below 'max' on every axis";
		else
			st = vc_box(P->scene, v, v + 3, &P->result);
		break;
	default:  /* TK_PLANE */
		if (v[0] == 0 && v[1] == 0 && v[2] == 0)
			bad = "plane: normal must be non-zero";
		else
			st = vc_halfspace(P->scene, v, v[3], &P->result);
		break;
	}
	if (bad)
		return error_at(P, VC_ERR_RANGE, line, col, "%s", bad);
	if (st != VC_OK)
		return relay(P, st, line, col);
	return apply_items(P, base, NULL);
}

/* csg = ( "union" | "intersection" | "difference" )
 *       "{" { solidexpr | item } "}" .
 * A difference is its first child minus the others.  Items apply to the
 * combined solid whatever their place among the children. */
static vc_status csg(parser *P)
{
	const int kind = P->ls.t.kind, line = P->ls.t.line, col = P->ls.t.col;
	const size_t ibase = P->nitem, kbase = P->nkid;
	vc_status st;
	if ((st = next(P)) != VC_OK)
		return st;
	const int oline = P->ls.t.line, ocol = P->ls.t.col;
	if ((st = expect(P, TK_LBRACE, "'{'")) != VC_OK)
		return st;
	for (;;) {
		int k = P->ls.t.kind;
		if (starts_solid(k)) {
			if ((st = solid_expr(P)) == VC_OK)
				st = push_kid(P, P->result);
		} else if (is_item(k)) {
			st = item(P, ibase);
		} else if (is_stray(k)) {
			st = unexpected(P, kind, NULL, 0);
		} else {
			break;
		}
		if (st != VC_OK)
			return st;
	}
	if ((st = check_match(P, oline, ocol)) != VC_OK)
		return st;
	if (P->nkid == kbase)
		return error_at(P, VC_ERR_SYNTAX, line, col,
		                "'%s' needs at least one solid",
		                lex_reserved_word(kind));
	vc_op op = kind == TK_UNION ? VC_UNION
	         : kind == TK_INTERSECTION ? VC_INTERSECTION : VC_DIFFERENCE;
	st = vc_csg_n(P->scene, op, P->kid + kbase, P->nkid - kbase, &P->result);
	if (st != VC_OK)
		return relay(P, st, line, col);
	P->nkid = kbase;
	return apply_items(P, ibase, NULL);
}

/* reference = NAME [ "{" { item } "}" ] .
 * Names are visible from the end of their definition on.  with_block is
 * 0 in an object statement, whose block is the object's. */
static NOINLINE vc_status reference(parser *P, int with_block)
{
	const lex_token name = P->ls.t;
	const name_entry *e = names_find(&P->solids, name.text, name.len);
	vc_status st;
	if (!e) {
		char shown[LEX_SHOW_MAX + 3];
		return error_at(P, VC_ERR_SYNTAX, name.line, name.col,
		                "undefined solid %s",
		                lex_show(&name, shown, sizeof shown));
	}
	P->result = e->value;
	if ((st = next(P)) != VC_OK)
		return st;
	if (!with_block || !check(P, TK_LBRACE))
		return VC_OK;
	const size_t base = P->nitem;
	const int oline = P->ls.t.line, ocol = P->ls.t.col;
	if ((st = next(P)) != VC_OK)
		return st;
	while (is_item(P->ls.t.kind))
		if ((st = item(P, base)) != VC_OK)
			return st;
	if (is_stray(P->ls.t.kind))
		return unexpected(P, TK_NAME, name.text, name.len);
	if ((st = check_match(P, oline, ocol)) != VC_OK)
		return st;
	return apply_items(P, base, NULL);
}

/* solidexpr = sphere | cylinder | cone | box | plane | csg | reference . */
static vc_status solid_expr(parser *P)
{
	vc_status st;
	if (++P->depth > PARSE_MAXDEPTH)
		return error_at(P, VC_ERR_LIMIT, P->ls.t.line, P->ls.t.col,
		                "nesting too deep (limit %d)", PARSE_MAXDEPTH);
	switch (P->ls.t.kind) {
	case TK_SPHERE:   st = primitive(P, &spec_sphere); break;
	case TK_CYLINDER: st = primitive(P, &spec_cylinder); break;
	case TK_CONE:     st = primitive(P, &spec_cone); break;
	case TK_BOX:      st = primitive(P, &spec_box); break;
	case TK_PLANE:    st = primitive(P, &spec_plane); break;
	case TK_UNION:
	case TK_INTERSECTION:
	case TK_DIFFERENCE:
		st = csg(P);
		break;
	case TK_NAME:     st = reference(P, 1); break;
	default:          st = error_near(P, "solid expected"); break;
	}
	P->depth--;
	return st;
}

/* ---- statements ------------------------------------------------------ */

/* A setting given twice is an error; the first place is in the message. */
static vc_status once(parser *P, int which)
{
	const lex_token *t = &P->ls.t;
	if (P->setting_line[which])
		return error_at(P, VC_ERR_SYNTAX, t->line, t->col,
		                "duplicate '%s' (first given at line %d)",
		                lex_reserved_word(t->kind), P->setting_line[which]);
	P->setting_line[which] = t->line;
	return next(P);
}

/* image = "image" NUMBER NUMBER . */
static vc_status stat_image(parser *P)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	double w = 0, h = 0;
	vc_status st;
	if ((st = once(P, SET_IMAGE)) != VC_OK || (st = number(P, &w)) != VC_OK
	    || (st = number(P, &h)) != VC_OK)
		return st;
	if (!(w >= 1 && h >= 1 && w == floor(w) && h == floor(h)))
		return error_at(P, VC_ERR_RANGE, line, col,
		                "image: width and height must be positive integers");
	if (w > (double)PARSE_MAXPIXELS || h > (double)PARSE_MAXPIXELS
	    || (int64_t)w * (int64_t)h > PARSE_MAXPIXELS)
		return error_at(P, VC_ERR_LIMIT, line, col, "image too large");
	if ((st = vc_set_image(P->scene, (int)w, (int)h)) != VC_OK)
		return relay(P, st, line, col);
	return VC_OK;
}

/* background = "background" vec3 . */
static vc_status stat_background(parser *P)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	double c[3];
	vc_status st;
	if ((st = once(P, SET_BACKGROUND)) != VC_OK || (st = vec3(P, c)) != VC_OK)
		return st;
	if ((st = vc_set_background(P->scene, c)) != VC_OK)
		return relay(P, st, line, col);
	return VC_OK;
}

/* ambient = "ambient" NUMBER . */
static vc_status stat_ambient(parser *P)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	double a = 0;
	vc_status st;
	if ((st = once(P, SET_AMBIENT)) != VC_OK || (st = number(P, &a)) != VC_OK)
		return st;
	if ((st = vc_set_ambient(P->scene, a)) != VC_OK)
		return relay(P, st, line, col);
	return VC_OK;
}

/* shadows = "shadows" [ "on" | "off" ] . */
static vc_status stat_shadows(parser *P)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	int on = 1;
	vc_status st;
	if ((st = once(P, SET_SHADOWS)) != VC_OK)
		return st;
	if (check(P, TK_ON) || check(P, TK_OFF)) {
		on = check(P, TK_ON);
		if ((st = next(P)) != VC_OK)
			return st;
	}
	if ((st = vc_set_shadows(P->scene, on)) != VC_OK)
		return relay(P, st, line, col);
	return VC_OK;
}

/* camera = "camera" "{" { "eye" vec3 | "target" vec3 | "up" vec3
 *                       | "fov" NUMBER } "}" .
 * eye and target are required; up defaults to 0 0 1, fov to 40. */
static vc_status stat_camera(parser *P)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	double v[NPARAMS_MAX];
	unsigned seen;
	vc_status st;
	if ((st = once(P, SET_CAMERA)) != VC_OK)
		return st;
	const int oline = P->ls.t.line, ocol = P->ls.t.col;
	if ((st = param_block(P, &spec_camera, v, &seen, 0)) != VC_OK)
		return st;
	if (!(seen & 1u))
		return error_at(P, VC_ERR_SYNTAX, oline, ocol, "camera needs 'eye'");
	if (!(seen & 2u))
		return error_at(P, VC_ERR_SYNTAX, oline, ocol,
		                "camera needs 'target'");
	const double *eye = v, *target = v + 3, *up = v + 6, fov = v[9];
	const char *bad = NULL;
	if (!(fov > 0 && fov < 180))
		bad = "camera: fov must be between 0 and 180 degrees";
	else if (eye[0] == target[0] && eye[1] == target[1] && eye[2] == target[2])
		bad = "camera: eye and target are the same point";
	else if (up[0] == 0 && up[1] == 0 && up[2] == 0)
		bad = "camera: up must be non-zero";
	if (bad)
		return error_at(P, VC_ERR_RANGE, line, col, "%s", bad);
	if ((st = vc_set_camera(P->scene, eye, target, up, fov)) != VC_OK)
		return relay(P, st, line, col);
	return VC_OK;
}

/* light = "light" "{" { "position" vec3 | "color" vec3 } "}" .
 * position is required; color defaults to 1 1 1. */
static vc_status stat_light(parser *P)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	double v[NPARAMS_MAX];
	unsigned seen;
	vc_status st;
	if ((st = next(P)) != VC_OK)
		return st;
	const int oline = P->ls.t.line, ocol = P->ls.t.col;
	if ((st = param_block(P, &spec_light, v, &seen, 0)) != VC_OK)
		return st;
	if (!(seen & 1u))
		return error_at(P, VC_ERR_SYNTAX, oline, ocol,
		                "light needs 'position'");
	if ((st = vc_add_light(P->scene, v, v + 3)) != VC_OK)
		return relay(P, st, line, col);
	return VC_OK;
}

/* material = "material" NAME "{" { "color" vec3 | "ambient" NUMBER
 *                                | "diffuse" NUMBER } "}" .
 * Defaults: color 0.8 0.8 0.8, ambient 1, diffuse 1. */
static vc_status stat_material(parser *P)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	double v[NPARAMS_MAX];
	unsigned seen;
	vc_material m;
	vc_status st;
	if ((st = next(P)) != VC_OK)
		return st;
	const lex_token name = P->ls.t;
	if (!check(P, TK_NAME))
		return error_near(P, "name expected");
	const name_entry *e = names_find(&P->materials, name.text, name.len);
	if (e) {
		char shown[LEX_SHOW_MAX + 3];
		return error_at(P, VC_ERR_SYNTAX, name.line, name.col,
		                "duplicate material %s (first defined at line %d)",
		                lex_show(&name, shown, sizeof shown), e->line);
	}
	if ((st = next(P)) != VC_OK)
		return st;
	if ((st = param_block(P, &spec_material, v, &seen, 0)) != VC_OK)
		return st;
	if ((st = vc_material_new(P->scene, v, v[3], v[4], &m)) != VC_OK)
		return relay(P, st, line, col);
	if (!names_add(&P->materials, name.text, name.len, m, name.line))
		return no_memory(P);
	return VC_OK;
}

/* soliddef = "solid" NAME "=" solidexpr . */
static vc_status stat_solid(parser *P)
{
	vc_status st;
	if ((st = next(P)) != VC_OK)
		return st;
	const lex_token name = P->ls.t;
	if (!check(P, TK_NAME))
		return error_near(P, "name expected");
	const name_entry *e = names_find(&P->solids, name.text, name.len);
	if (e) {
		char shown[LEX_SHOW_MAX + 3];
		return error_at(P, VC_ERR_SYNTAX, name.line, name.col,
		                "duplicate solid %s (first defined at line %d)",
		                lex_show(&name, shown, sizeof shown), e->line);
	}
	if ((st = next(P)) != VC_OK || (st = expect(P, TK_EQUALS, "'='")) != VC_OK
	    || (st = solid_expr(P)) != VC_OK)
		return st;
	if (!names_add(&P->solids, name.text, name.len, P->result, name.line))
		return no_memory(P);
	return VC_OK;
}

/* object = "object" ( NAME | sphere | cylinder | cone | box | plane | csg )
 *          [ "{" { item } "}" ] .
 * The block is the object's: its paint is the object's material, its
 * transforms move the solid. */
static vc_status stat_object(parser *P)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	vc_material m = VC_NO_MATERIAL;
	vc_status st;
	if ((st = next(P)) != VC_OK)
		return st;
	if (check(P, TK_NAME))
		st = reference(P, 0);
	else if (starts_solid(P->ls.t.kind))
		st = solid_expr(P);
	else
		st = error_near(P, "solid expected");
	if (st != VC_OK)
		return st;
	if (check(P, TK_LBRACE)) {
		const size_t base = P->nitem;
		const int oline = P->ls.t.line, ocol = P->ls.t.col;
		if ((st = next(P)) != VC_OK)
			return st;
		while (is_item(P->ls.t.kind))
			if ((st = item(P, base)) != VC_OK)
				return st;
		if (is_stray(P->ls.t.kind))
			return unexpected(P, TK_OBJECT, NULL, 0);
		if ((st = check_match(P, oline, ocol)) != VC_OK
		    || (st = apply_items(P, base, &m)) != VC_OK)
			return st;
	}
	if ((st = vc_object(P->scene, P->result, m)) != VC_OK)
		return relay(P, st, line, col);
	P->objects++;
	return VC_OK;
}

/* statement = image | background | ambient | shadows | camera | light
 *           | material | soliddef | object . */
static vc_status statement(parser *P)
{
	switch (P->ls.t.kind) {
	case TK_IMAGE:      return stat_image(P);
	case TK_BACKGROUND: return stat_background(P);
	case TK_AMBIENT:    return stat_ambient(P);
	case TK_SHADOWS:    return stat_shadows(P);
	case TK_CAMERA:     return stat_camera(P);
	case TK_LIGHT:      return stat_light(P);
	case TK_MATERIAL:   return stat_material(P);
	case TK_SOLID:      return stat_solid(P);
	case TK_OBJECT:     return stat_object(P);
	default:            return unexpected(P, TK_EOF, NULL, 0);
	}
}

/* scene = { statement } EOF . */
static vc_status scene_rule(parser *P)
{
	while (!check(P, TK_EOF)) {
		vc_status st = statement(P);
		if (st != VC_OK)
			return st;
	}
	if (P->objects == 0)
		return error_at(P, VC_ERR_SYNTAX, P->ls.t.line, P->ls.t.col,
		                "scene has no objects");
	return VC_OK;
}

/* ---- entry points ------------------------------------------------------- */

VC_API vc_status vc_scene_parse(vc_scene *scene, const char *text, size_t len,
                                const char *name)
{
	if (!scene)
		return VC_ERR_MISUSE;
	const char *file = name ? name : "<string>";
	if (!text && len)
		return vc_scene_fail(scene, VC_ERR_MISUSE, file, 0, 0,
		                     "no text to parse");
	if (len > PARSE_MAXINPUT)
		return vc_scene_fail(scene, VC_ERR_LIMIT, file, 0, 0,
		                     "input too large");
	parser P;
	memset(&P, 0, sizeof P);
	P.scene = scene;
	P.file = file;
	P.result = -1;
	vc_status st = lex_init(&P.ls, text, len);
	st = st != VC_OK ? lex_failed(&P) : scene_rule(&P);
	if (st == VC_OK && (st = vc_scene_compile(scene)) != VC_OK)
		relay(&P, st, 0, 0);
	lex_free(&P.ls);
	free(P.item);
	free(P.kid);
	names_free(&P.solids);
	names_free(&P.materials);
	return st;
}

VC_API vc_status vc_scene_parse_file(vc_scene *scene, FILE *f,
                                     const char *name)
{
	if (!scene)
		return VC_ERR_MISUSE;
	const char *file = name ? name : "<string>";
	if (!f)
		return vc_scene_fail(scene, VC_ERR_MISUSE, file, 0, 0, "no file");
	char *buf;
	size_t n;
	vc_status st = lex_read_all(f, PARSE_MAXINPUT, &buf, &n);
	if (st)
		return vc_scene_fail(scene, st, file, 0, 0,
		                     st == VC_ERR_NOMEM ? "out of memory" :
		                     st == VC_ERR_IO ? "cannot read the scene" :
		                     "input too large");
	st = vc_scene_parse(scene, buf ? buf : "", n, name);
	free(buf);
	return st;
}
