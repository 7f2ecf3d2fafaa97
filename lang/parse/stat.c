/*
 * stat.c - the statements of the scene parser: the settings given once
 * (image, background, ambient, shadows, camera), lights, materials,
 * solid definitions and objects, and the scene rule over them.
 */
#include <math.h>
#include <stdint.h>

#include <string.h>

#include "parser.h"

static const block_spec spec_camera = {
	TK_CAMERA, { { TK_EYE, 3 }, { TK_TARGET, 3 }, { TK_UP, 3 }, { TK_FOV, 1 } },
	{ 0, 0, 0, 0, 0, 0, 0, 0, 1, 40 }
};
static const block_spec spec_light = {
	TK_LIGHT, { { TK_POSITION, 3 }, { TK_COLOR, 3 } },
	{ 0, 0, 0, 1, 1, 1 }
};
static const block_spec spec_material = {
	TK_MATERIAL, { { TK_COLOR, 3 }, { TK_AMBIENT, 1 }, { TK_DIFFUSE, 1 },
	               { TK_SPECULAR, 3 }, { TK_SHININESS, 1 },
	               { TK_REFLECTION, 3 }, { TK_TRANSMISSION, 3 },
	               { TK_IOR, 1 }, { TK_ABSORPTION, 3 }, { TK_FRESNEL, 0 } },
	{ 0.8, 0.8, 0.8, 1, 1,  0, 0, 0, 50,  0, 0, 0,  0, 0, 0,  1,  0, 0, 0 }
};
/* the bit parse_block sets for fresnel, the last of spec_material */
#define SEEN_FRESNEL (1u << 9)

/* A setting given twice is an error; the first place is in the message. */
static vc_status once(parser *P, int which)
{
	const lex_token *t = &P->ls.t;
	if (P->setting_line[which])
		return parse_error(P, VC_ERR_SYNTAX, t->line, t->col,
		                   "duplicate '%s' (first given at line %d)",
		                   lex_reserved_word(t->kind), P->setting_line[which]);
	P->setting_line[which] = t->line;
	return parse_next(P);
}

/* image = "image" NUMBER NUMBER . */
static vc_status stat_image(parser *P)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	double w = 0, h = 0;
	vc_status st;
	if ((st = once(P, SET_IMAGE)) != VC_OK || (st = parse_number(P, &w)) != VC_OK
	    || (st = parse_number(P, &h)) != VC_OK)
		return st;
	if (!(w >= 1 && h >= 1 && w == floor(w) && h == floor(h)))
		return parse_error(P, VC_ERR_RANGE, line, col,
		                   "image: width and height must be positive integers");
	if (w > (double)PARSE_MAXPIXELS || h > (double)PARSE_MAXPIXELS
	    || (int64_t)w * (int64_t)h > PARSE_MAXPIXELS)
		return parse_error(P, VC_ERR_LIMIT, line, col, "image too large");
	if ((st = vc_set_image(P->scene, (int)w, (int)h)) != VC_OK)
		return parse_relay(P, st, line, col);
	return VC_OK;
}

/* background = "background" ( vec3 | "none" ) . */
static vc_status stat_background(parser *P)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	double c[3];
	vc_status st;
	if ((st = once(P, SET_BACKGROUND)) != VC_OK)
		return st;
	/* "none" is not reserved: a solid may still be called none */
	const lex_token *t = &P->ls.t;
	if (t->kind == TK_NAME && t->len == 4 && !memcmp(t->text, "none", 4)) {
		if ((st = vc_set_transparent(P->scene, 1)) != VC_OK)
			return parse_relay(P, st, line, col);
		return parse_next(P);
	}
	if ((st = parse_vec3(P, c)) != VC_OK)
		return st;
	if ((st = vc_set_background(P->scene, c)) != VC_OK)
		return parse_relay(P, st, line, col);
	return VC_OK;
}

/* ambient = "ambient" NUMBER . */
static vc_status stat_ambient(parser *P)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	double a = 0;
	vc_status st;
	if ((st = once(P, SET_AMBIENT)) != VC_OK || (st = parse_number(P, &a)) != VC_OK)
		return st;
	if ((st = vc_set_ambient(P->scene, a)) != VC_OK)
		return parse_relay(P, st, line, col);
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
	if (parse_check(P, TK_ON) || parse_check(P, TK_OFF)) {
		on = parse_check(P, TK_ON);
		if ((st = parse_next(P)) != VC_OK)
			return st;
	}
	if ((st = vc_set_shadows(P->scene, on)) != VC_OK)
		return parse_relay(P, st, line, col);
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
	if ((st = parse_block(P, &spec_camera, v, &seen, 0)) != VC_OK)
		return st;
	if (!(seen & 1u))
		return parse_error(P, VC_ERR_SYNTAX, oline, ocol, "camera needs 'eye'");
	if (!(seen & 2u))
		return parse_error(P, VC_ERR_SYNTAX, oline, ocol,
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
		return parse_error(P, VC_ERR_RANGE, line, col, "%s", bad);
	if ((st = vc_set_camera(P->scene, eye, target, up, fov)) != VC_OK)
		return parse_relay(P, st, line, col);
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
	if ((st = parse_next(P)) != VC_OK)
		return st;
	const int oline = P->ls.t.line, ocol = P->ls.t.col;
	if ((st = parse_block(P, &spec_light, v, &seen, 0)) != VC_OK)
		return st;
	if (!(seen & 1u))
		return parse_error(P, VC_ERR_SYNTAX, oline, ocol,
		                   "light needs 'position'");
	if ((st = vc_add_light(P->scene, v, v + 3)) != VC_OK)
		return parse_relay(P, st, line, col);
	return VC_OK;
}

/* material = "material" NAME "{" { "color" vec3 | "ambient" NUMBER
 *            | "diffuse" NUMBER | "specular" vec3 | "shininess" NUMBER
 *            | "reflection" vec3 | "transmission" vec3 | "ior" NUMBER
 *            | "absorption" vec3 | "fresnel" } "}" .
 * Defaults: color 0.8 0.8 0.8, ambient 1, diffuse 1, shininess 50, ior 1,
 * the rest 0 (off). */
static vc_status stat_material(parser *P)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	double v[NPARAMS_MAX];
	unsigned seen;
	vc_material m;
	vc_status st;
	if ((st = parse_next(P)) != VC_OK)
		return st;
	const lex_token name = P->ls.t;
	if (!parse_check(P, TK_NAME))
		return parse_error_near(P, "name expected");
	const name_entry *e = names_find(&P->materials, name.text, name.len);
	if (e) {
		char shown[LEX_SHOW_MAX + 3];
		return parse_error(P, VC_ERR_SYNTAX, name.line, name.col,
		                   "duplicate material %s (first defined at line %d)",
		                   lex_show(&name, shown, sizeof shown), e->line);
	}
	if ((st = parse_next(P)) != VC_OK)
		return st;
	if ((st = parse_block(P, &spec_material, v, &seen, 0)) != VC_OK)
		return st;
	if ((st = vc_material_new(P->scene, v, v[3], v[4], &m)) != VC_OK)
		return parse_relay(P, st, line, col);
	vc_optics o;
	vc_optics_default(&o);
	for (int i = 0; i < 3; i++) {
		o.specular[i] = v[5 + i];
		o.reflection[i] = v[9 + i];
		o.transmission[i] = v[12 + i];
		o.absorption[i] = v[16 + i];
	}
	o.shininess = v[8];
	o.ior = v[15];
	o.fresnel = (seen & SEEN_FRESNEL) != 0;
	if ((st = vc_material_optics(P->scene, m, &o)) != VC_OK)
		return parse_relay(P, st, line, col);
	if (!names_add(&P->materials, name.text, name.len, m, name.line))
		return parse_no_memory(P);
	return VC_OK;
}

/* trace = "max_depth" NUMBER | "cutoff" NUMBER .  (secondary rays) */
static vc_status stat_trace(parser *P)
{
	const int line = P->ls.t.line, col = P->ls.t.col;
	int depth = P->ls.t.kind == TK_MAX_DEPTH;
	double v = 0;
	vc_status st;
	if ((st = once(P, depth ? SET_MAX_DEPTH : SET_CUTOFF)) != VC_OK ||
	    (st = parse_number(P, &v)) != VC_OK)
		return st;
	if (depth && !(v >= 0 && v <= VC_MAX_TRACE_DEPTH && v == floor(v)))
		return parse_error(P, VC_ERR_RANGE, line, col,
		                   "max_depth must be an integer from 0 to %d",
		                   VC_MAX_TRACE_DEPTH);
	P->trace[!depth] = v;
	if ((st = vc_set_trace(P->scene, (int)P->trace[0], P->trace[1])) != VC_OK)
		return parse_relay(P, st, line, col);
	return VC_OK;
}

/* soliddef = "solid" NAME "=" solidexpr . */
static vc_status stat_solid(parser *P)
{
	vc_status st;
	if ((st = parse_next(P)) != VC_OK)
		return st;
	const lex_token name = P->ls.t;
	if (!parse_check(P, TK_NAME))
		return parse_error_near(P, "name expected");
	const name_entry *e = names_find(&P->solids, name.text, name.len);
	if (e) {
		char shown[LEX_SHOW_MAX + 3];
		return parse_error(P, VC_ERR_SYNTAX, name.line, name.col,
		                   "duplicate solid %s (first defined at line %d)",
		                   lex_show(&name, shown, sizeof shown), e->line);
	}
	if ((st = parse_next(P)) != VC_OK
	    || (st = parse_expect(P, TK_EQUALS, "'='")) != VC_OK
	    || (st = parse_solid_expr(P)) != VC_OK)
		return st;
	if (!names_add(&P->solids, name.text, name.len, P->result, name.line))
		return parse_no_memory(P);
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
	if ((st = parse_next(P)) != VC_OK)
		return st;
	if (parse_check(P, TK_NAME))
		st = parse_reference(P, 0);
	else if (parse_starts_solid(P->ls.t.kind))
		st = parse_solid_expr(P);
	else
		st = parse_error_near(P, "solid expected");
	if (st != VC_OK)
		return st;
	if (parse_check(P, TK_LBRACE)
	    && (st = parse_item_block(P, TK_OBJECT, NULL, 0, &m)) != VC_OK)
		return st;
	if ((st = vc_object(P->scene, P->result, m)) != VC_OK)
		return parse_relay(P, st, line, col);
	P->objects++;
	return VC_OK;
}

/* statement = image | background | ambient | shadows | camera | light
 *           | material | trace | soliddef | object . */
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
	case TK_MAX_DEPTH:
	case TK_CUTOFF:     return stat_trace(P);
	case TK_SOLID:      return stat_solid(P);
	case TK_OBJECT:     return stat_object(P);
	default:            return parse_unexpected(P, TK_EOF, NULL, 0);
	}
}

/* scene = { statement } EOF . */
vc_status parse_scene(parser *P)
{
	while (!parse_check(P, TK_EOF)) {
		vc_status st = statement(P);
		if (st != VC_OK)
			return st;
	}
	if (P->objects == 0)
		return parse_error(P, VC_ERR_SYNTAX, P->ls.t.line, P->ls.t.col,
		                   "scene has no objects");
	return VC_OK;
}
