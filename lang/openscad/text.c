/*
 * text.c - text(): the glyph outlines of a font, shaped and polygonized
 * as OpenSCAD 2021.01 shapes and polygonizes them, as 2D shapes (each
 * glyph filled even-odd, the glyphs united) that the extrusions sweep
 * like any polygon.  The font is found by fontconfig from OpenSCAD's
 * font name ("Liberation Sans" when empty, "Name:style=Bold"), read by
 * FreeType and shaped by HarfBuzz (kerning, ligatures, marks,
 * right-to-left order), the three libraries OpenSCAD itself uses.
 *
 * OpenSCAD's measures (facts of its FreetypeRenderer, checked against
 * its DXF export): the font is set to 1e5 (26.6) at 100 dpi; the
 * outline FreeType loads at that size, hinted, is divided by 1e5, and
 * HarfBuzz's advances and offsets and the grid-fitted boxes of the
 * glyphs that align the text by 1.024e5 instead, all times the size.
 * Each curve of the outline is cut into max(floor(n / 8 + 1), 2)
 * straight pieces at equal steps of its parameter, n the fragments of a
 * circle of radius size.  Vertical directions are refused.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <ft2build.h>
#include FT_FREETYPE_H
#include FT_OUTLINE_H
#include <fontconfig/fontconfig.h>
#include <hb.h>
#include <hb-ft.h>

#include "osc.h"

static const osc_params params_text = {
	{ "text", "size", "font", "direction", "language", "script", "halign",
	  "valign", "spacing" }, 9
};

/* The fonts a model has asked for, each loaded once. */
typedef struct font {
	char *name;
	FT_Face face;        /* NULL: fontconfig found no scalable font */
} font;

typedef struct osc_fonts {
	FT_Library ft;
	FcConfig *fc;
	font *f; size_t n, size;
} osc_fonts;

/* The outline being read: points in model units, loops of them, the
 * glyph each loop is of. */
typedef struct outline {
	double *xy; size_t n, size;
	int32_t *count, *group; size_t nloop, loopsize, groupsize;
	double k, ox, oy;    /* font units to the model, the glyph's origin */
	int segments;
	double pen[2];       /* the last point, in font units */
	int32_t glyph;
	int nomem;
	int big;             /* more than OSC_MAXTEXT points */
} outline;

static int add_point(outline *o, double u, double v)
{
	if (o->n >= OSC_MAXTEXT) {
		o->big = 1;
		return 0;
	}
	if (!lex_grow((void **)&o->xy, &o->size, 2 * (o->n + 1), sizeof *o->xy)) {
		o->nomem = 1;
		return 0;
	}
	o->xy[2 * o->n] = o->ox + o->k * u;
	o->xy[2 * o->n + 1] = o->oy + o->k * v;
	o->n++;
	o->count[o->nloop - 1]++;
	o->pen[0] = u, o->pen[1] = v;
	return 1;
}

static int move_to(const FT_Vector *to, void *user)
{
	outline *o = user;
	if (!lex_grow((void **)&o->count, &o->loopsize, o->nloop + 1, sizeof *o->count)
	    || !lex_grow((void **)&o->group, &o->groupsize, o->nloop + 1, sizeof *o->group)) {
		o->nomem = 1;
		return 1;
	}
	o->count[o->nloop] = 0;
	o->group[o->nloop++] = o->glyph;
	return !add_point(o, (double)to->x, (double)to->y);
}

static int line_to(const FT_Vector *to, void *user)
{
	outline *o = user;
	return o->nloop == 0 || !add_point(o, (double)to->x, (double)to->y);
}

/* A quadratic or cubic Bezier curve from the pen through the control
 * points c (nc of them) to its end, cut into o->segments pieces. */
static int curve(outline *o, const FT_Vector *const *c, int nc)
{
	if (o->nloop == 0)
		return 1;
	const double p0[2] = { o->pen[0], o->pen[1] };
	for (int i = 1; i <= o->segments; i++) {
		const double a = i * (1.0 / o->segments), b = 1 - a;
		double x, y;
		if (nc == 2) {
			x = p0[0] * b * b + (double)c[0]->x * 2 * b * a + (double)c[1]->x * a * a;
			y = p0[1] * b * b + (double)c[0]->y * 2 * b * a + (double)c[1]->y * a * a;
		} else {
			x = p0[0] * b * b * b + (double)c[0]->x * 3 * b * b * a
			  + (double)c[1]->x * 3 * b * a * a + (double)c[2]->x * a * a * a;
			y = p0[1] * b * b * b + (double)c[0]->y * 3 * b * b * a
			  + (double)c[1]->y * 3 * b * a * a + (double)c[2]->y * a * a * a;
		}
		if (!add_point(o, x, y))
			return 1;
	}
	return 0;
}

static int conic_to(const FT_Vector *c1, const FT_Vector *to, void *user)
{
	const FT_Vector *c[2] = { c1, to };
	return curve(user, c, 2);
}

static int cubic_to(const FT_Vector *c1, const FT_Vector *c2,
                    const FT_Vector *to, void *user)
{
	const FT_Vector *c[3] = { c1, c2, to };
	return curve(user, c, 3);
}

void osc_text_free(osc_parser *P)
{
	osc_fonts *F = P->fonts;
	if (!F)
		return;
	for (size_t i = 0; i < F->n; i++) {
		if (F->f[i].face)
			FT_Done_Face(F->f[i].face);
		free(F->f[i].name);
	}
	free(F->f);
	if (F->ft)
		FT_Done_FreeType(F->ft);
	if (F->fc)
		FcConfigDestroy(F->fc);
	free(F);
	P->fonts = NULL;
}

/* The face of OpenSCAD font name (len bytes), loaded on first use;
 * *face NULL when there is none. */
static vc_status find_font(osc_parser *P, const osc_node *nd, const char *name,
                           size_t len, FT_Face *face)
{
	*face = NULL;
	if (!P->fonts) {
		osc_fonts *F = calloc(1, sizeof *F);
		if (!F)
			return osc_no_memory(P);
		P->fonts = F;
		if (FT_Init_FreeType(&F->ft) != 0) {
			F->ft = NULL;
			return osc_error(P, VC_ERR_IO, nd->line, nd->col,
			                 "text: FreeType cannot start");
		}
		if (!(F->fc = FcInitLoadConfigAndFonts()))
			return osc_error(P, VC_ERR_IO, nd->line, nd->col,
			                 "text: fontconfig cannot start");
	}
	osc_fonts *F = P->fonts;
	if (!F->ft || !F->fc)
		return osc_error(P, VC_ERR_IO, nd->line, nd->col,
		                 "text: FreeType or fontconfig cannot start");
	if (len == 0)
		name = "Liberation Sans", len = strlen(name);
	for (size_t i = 0; i < F->n; i++)
		if (strlen(F->f[i].name) == len && memcmp(F->f[i].name, name, len) == 0) {
			*face = F->f[i].face;
			return VC_OK;
		}
	if (!lex_grow((void **)&F->f, &F->size, F->n + 1, sizeof *F->f))
		return osc_no_memory(P);
	font *f = &F->f[F->n];
	if (!(f->name = malloc(len + 1)))
		return osc_no_memory(P);
	memcpy(f->name, name, len);
	f->name[len] = '\0';
	f->face = NULL;
	F->n++;
	FcPattern *pat = FcNameParse((const FcChar8 *)f->name);
	if (!pat)
		return VC_OK;
	FcPatternAddBool(pat, FC_SCALABLE, FcTrue);
	FcConfigSubstitute(F->fc, pat, FcMatchPattern);
	FcDefaultSubstitute(pat);
	FcResult res;
	FcPattern *m = FcFontMatch(F->fc, pat, &res);
	FcChar8 *file;
	int index = 0;
	if (m && FcPatternGetString(m, FC_FILE, 0, &file) == FcResultMatch) {
		FcPatternGetInteger(m, FC_INDEX, 0, &index);
		if (FT_New_Face(F->ft, (const char *)file, index, &f->face) != 0
		    || !FT_IS_SCALABLE(f->face)) {
			if (f->face)
				FT_Done_Face(f->face);
			f->face = NULL;
		}
	}
	if (m)
		FcPatternDestroy(m);
	FcPatternDestroy(pat);
	*face = f->face;
	return VC_OK;
}

/* The string value's characters, its escapes undone (caller frees). */
static char *unquote(const osc_value *v, size_t *len)
{
	char *s = malloc(v->len + 1);
	size_t n = 0;
	if (!s)
		return NULL;
	for (size_t i = 1; i + 1 < v->len; i++) {
		char c = v->text[i];
		if (c == '\\' && i + 2 < v->len) {
			c = v->text[++i];
			c = c == 'n' ? '\n' : c == 't' ? '\t' : c == 'r' ? '\r' : c;
		}
		s[n++] = c;
	}
	s[n] = '\0';
	*len = n;
	return s;
}

/* The next code point of UTF-8 text at *i (which moves past it), or -1
 * for a malformed sequence. */
static long utf8_next(const unsigned char *s, size_t len, size_t *i)
{
	const unsigned c = s[(*i)++];
	const int more = c < 0x80 ? 0 : (c & 0xe0) == 0xc0 ? 1 : (c & 0xf0) == 0xe0 ? 2
	               : (c & 0xf8) == 0xf0 ? 3 : -1;
	if (more < 0)
		return -1;
	long cp = more == 0 ? (long)c : (long)(c & (0x3f >> more));
	for (int k = 0; k < more; k++) {
		if (*i >= len || (s[*i] & 0xc0) != 0x80)
			return -1;
		cp = cp << 6 | (s[(*i)++] & 0x3f);
	}
	return cp;
}

/* A string parameter (its text between the quotes), or "" when absent. */
static vc_status string_arg(osc_parser *P, const osc_node *nd, int32_t vi,
                            const char *pname, char **out, size_t *len)
{
	*out = NULL, *len = 0;
	if (vi >= 0 && P->val[vi].kind != V_STRING)
		return osc_bad_value(P, VC_ERR_SYNTAX, vi, nd, pname);
	static const osc_value empty = { V_STRING, "\"\"", 2, 0, 0, 0, 0, 0, -1 };
	if (!(*out = unquote(vi >= 0 ? &P->val[vi] : &empty, len)))
		return osc_no_memory(P);
	return VC_OK;
}

/* OpenSCAD's scale: the font set to 1e5 (26.6) at 100 dpi, outlines
 * divided by 1e5 and HarfBuzz's positions and the grid-fitted boxes by
 * 1.024e5, times the size. */
#define TEXT_SCALE 1e5
#define TEXT_UNSCALE 1.024e5

/* The glyphs of the text laid out as HarfBuzz shapes it (kerning,
 * ligatures, marks, right-to-left order), each its loops in o. */
static vc_status lay_out(osc_parser *P, const osc_node *nd, FT_Face face,
                         const char *text, size_t len, double size,
                         double spacing, const char *const prop[3],
                         const char *halign, const char *valign, outline *o)
{
	for (size_t i = 0; i < len; )
		if (utf8_next((const unsigned char *)text, len, &i) < 0) {
			osc_warn(P, nd->line, nd->col, "text: not UTF-8, left out");
			return VC_OK;
		}
	if (FT_Set_Char_Size(face, 0, (FT_F26Dot6)TEXT_SCALE, 100, 100) != 0)
		return osc_error(P, VC_ERR_RANGE, nd->line, nd->col,
		                 "text: FreeType cannot take size %g", size);
	/* OpenSCAD shapes the text up to its first NUL */
	const size_t n = strnlen(text, len);
	hb_font_t *hf = hb_ft_font_create(face, NULL);
	hb_buffer_t *buf = hb_buffer_create();
	hb_buffer_set_direction(buf, hb_direction_from_string(prop[0], -1));
	hb_buffer_set_script(buf, hb_script_from_string(prop[1], -1));
	hb_buffer_set_language(buf, hb_language_from_string(prop[2], -1));
	hb_buffer_add_utf8(buf, text, (int)n, 0, (int)n);
	hb_shape(hf, buf, NULL, 0);
	unsigned ng = 0;
	const hb_glyph_info_t *info = hb_buffer_get_glyph_infos(buf, &ng);
	const hb_glyph_position_t *pos = hb_buffer_get_glyph_positions(buf, &ng);
	vc_status st = VC_OK;
	if (!hb_buffer_allocation_successful(buf) || (ng > 0 && (!info || !pos)))
		st = osc_no_memory(P);
	/* the first pass measures: the advances and the box of the hinted
	 * outline, grid-fitted */
	double width = 0, ascend = 0, descend = 0;
	for (unsigned i = 0; i < ng && st == VC_OK; i++) {
		width += pos[i].x_advance / TEXT_UNSCALE * size * spacing;
		if (FT_Load_Glyph(face, info[i].codepoint, FT_LOAD_DEFAULT) != 0
		    || face->glyph->format != FT_GLYPH_FORMAT_OUTLINE)
			continue;
		FT_BBox b;
		FT_Outline_Get_CBox(&face->glyph->outline, &b);
		ascend = fmax(ascend, (double)((b.yMax + 63) & -64) / TEXT_UNSCALE * size);
		descend = fmax(descend, -(double)(b.yMin & -64) / TEXT_UNSCALE * size);
	}
	double x = strcmp(halign, "right") == 0 ? -width
	         : strcmp(halign, "center") == 0 ? -width / 2 : 0;
	double y = strcmp(valign, "top") == 0 ? -ascend
	         : strcmp(valign, "center") == 0 ? descend / 2 - ascend / 2
	         : strcmp(valign, "bottom") == 0 ? descend : 0;
	FT_Outline_Funcs fn = { move_to, line_to, conic_to, cubic_to, 0, 0 };
	o->k = size / TEXT_SCALE;  /* the outline's 26.6 units to the model */
	for (unsigned i = 0; i < ng && st == VC_OK && !o->nomem && !o->big; i++) {
		const double u = size / TEXT_UNSCALE;
		if (FT_Load_Glyph(face, info[i].codepoint, FT_LOAD_DEFAULT) == 0
		    && face->glyph->format == FT_GLYPH_FORMAT_OUTLINE) {
			o->ox = x + pos[i].x_offset * u, o->oy = y + pos[i].y_offset * u;
			o->glyph = (int32_t)i;
			FT_Outline_Decompose(&face->glyph->outline, &fn, o);
		}
		x += pos[i].x_advance * u * spacing;
		y += pos[i].y_advance * u * spacing;
	}
	hb_buffer_destroy(buf);
	hb_font_destroy(hf);
	if (st != VC_OK)
		return st;
	if (o->big)
		return osc_error(P, VC_ERR_LIMIT, nd->line, nd->col, "text: more than "
		                 "%d points (each curve in %d pieces)", OSC_MAXTEXT, o->segments);
	return o->nomem ? osc_no_memory(P) : VC_OK;
}

vc_status osc_text_loops(osc_parser *P, int32_t ni, double **xy,
                         int32_t **count, int32_t **group, size_t *nloop)
{
	const osc_node *nd = &P->node[ni];
	int32_t v[OSC_MAXPARAM];
	vc_status st;
	*xy = NULL, *count = NULL, *group = NULL, *nloop = 0;
	if ((st = osc_bind(P, nd, &params_text, v)) != VC_OK)
		return st;
	double size = 10, spacing = 1;
	if ((st = osc_get_number(P, nd, "size", v[1], &size)) != VC_OK
	    || (st = osc_get_number(P, nd, "spacing", v[8], &spacing)) != VC_OK)
		return st;
	if (!(size > 0 && size < 1e12) || !(fabs(spacing) < 1e12))
		return osc_error(P, VC_ERR_RANGE, nd->line, nd->col,
		                 "text: size must be > 0 and spacing finite");
	char *s[7] = { NULL, NULL, NULL, NULL, NULL, NULL, NULL };
	size_t len[7];
	static const int which[7] = { 0, 2, 3, 6, 7, 4, 5 };
	static const char *const what[7] = {
		"'text' must be a string", "'font' must be a string",
		"'direction' must be a string", "'halign' must be a string",
		"'valign' must be a string", "'language' must be a string",
		"'script' must be a string"
	};
	for (int i = 0; i < 7 && st == VC_OK; i++)
		st = string_arg(P, nd, v[which[i]], what[i], &s[i], &len[i]);
	const char *dir = s[2] ? s[2] : "";
	if (st == VC_OK && strcmp(dir, "") != 0 && strcmp(dir, "ltr") != 0
	    && strcmp(dir, "rtl") != 0) {
		st = osc_refuse(P, ni, "with a vertical direction");
		goto done;
	}
	for (int i = 3; i < 5 && st == VC_OK; i++) {
		static const char *const ok[2][5] = { { "", "left", "right", "center", NULL },
		                                      { "", "baseline", "top", "center", "bottom" } };
		int j = 0;
		while (j < 5 && ok[i - 3][j] && strcmp(ok[i - 3][j], s[i]) != 0)
			j++;
		if (j == 5 || !ok[i - 3][j])
			osc_warn(P, nd->line, nd->col, "text: unknown %s '%s', taken as %s",
			         i == 3 ? "halign" : "valign", s[i], i == 3 ? "left" : "baseline");
	}
	FT_Face face = NULL;
	if (st == VC_OK && len[0] > 0
	    && (st = find_font(P, nd, s[1], len[1], &face)) == VC_OK && !face)
		st = osc_error(P, VC_ERR_IO, nd->line, nd->col,
		               "text: no scalable font matches '%s'", len[1] ? s[1] : "Liberation Sans");
	outline o;
	memset(&o, 0, sizeof o);
	const int n = osc_fragments(P, nd, size);
	o.segments = (int)fmin(fmax(floor(n / 8.0 + 1), 2), OSC_MAXTEXT);
	/* OpenSCAD's defaults: left to right, Latin, English */
	const char *prop[3] = { *dir ? dir : "ltr", s[6] && *s[6] ? s[6] : "Latn",
	                        s[5] && *s[5] ? s[5] : "en" };
	if (st == VC_OK && face)
		st = lay_out(P, nd, face, s[0], len[0], size, spacing, prop, s[3],
		             s[4], &o);
	if (st == VC_OK) {
		*xy = o.xy, *count = o.count, *group = o.group, *nloop = o.nloop;
	} else {
		free(o.xy);
		free(o.count);
		free(o.group);
	}
done:
	for (int i = 0; i < 7; i++)
		free(s[i]);
	return st;
}

vc_status osc_build_text(osc_parser *P, int32_t ni)
{
	double *xy;
	int32_t *count, *group;
	size_t nloop, npt = 0;
	P->has = 0;
	P->result = NOTHING;
	osc_box_empty(&P->resbox);
	vc_status st = osc_text_loops(P, ni, &xy, &count, &group, &nloop);
	if (st == VC_OK && nloop > 0) {
		double lo[2] = { HUGE_VAL, HUGE_VAL }, hi[2] = { -HUGE_VAL, -HUGE_VAL };
		for (size_t k = 0; k < nloop; k++)
			npt += (size_t)count[k];
		for (size_t i = 0; i < npt; i++)
			for (int c = 0; c < 2; c++)
				lo[c] = fmin(lo[c], xy[2 * i + c]), hi[c] = fmax(hi[c], xy[2 * i + c]);
		st = osc_loops_shape(P, &P->node[ni], xy, count, group, (int32_t)nloop, lo, hi);
	}
	free(xy);
	free(count);
	free(group);
	return st;
}
