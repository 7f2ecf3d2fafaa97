/*
 * openscad.c - the reader of the CSG tree that OpenSCAD exports
 * (`openscad -o model.csg model.scad`), described in lang/GRAMMAR.md,
 * "OpenSCAD input": its entry points.  Like the
 * scene parser it builds the scene through the public builder of
 * vecino.h only, then compiles it.
 *
 * Two passes.  The parser (read.c) checks the syntax only and reads the
 * whole text into three flat arrays linked by int32_t index: the calls
 * (nodes, as a first-child/next-sibling tree under node 0, the file),
 * their arguments and the argument values.  The builder (build.c) then
 * walks the model's root (the first node marked '!', or else every
 * top-level node) and makes the solids.  Subtrees marked '*' or '%' are
 * not part of the model, so what they hold (even a construct vecino
 * refuses) never fails the read; '%' parts are still walked, without
 * building anything, because OpenSCAD frames them too.  The builder keeps
 * each node's box as OpenSCAD bounds it, and a last walk (frame.c)
 * gathers the box OpenSCAD's preview frames, for the default camera:
 * OpenSCAD's after --viewall --autocenter.
 *
 * Errors (errors.c) go through vc_scene_fail() with the place of the
 * offending token (syntax) or of the construct's name (values,
 * unsupported constructs).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"  /* for VC_API only: lang/ uses the public API */
#include "osc.h"

VC_API void vc_openscad_options_default(vc_openscad_options *opt)
{
	if (opt)
		memset(opt, 0, sizeof *opt);
}

/* The floor the options ask for: everything below z = floor[0], an
 * object of its own colour. */
static vc_status add_floor(osc_parser *P)
{
	const double up[3] = { 0, 0, 1 };
	vc_material m;
	vc_solid k;
	vc_status st = vc_material_new(P->scene, P->opt.floor + 1, 1, 1, &m);
	if (st == VC_OK)
		st = vc_halfspace(P->scene, up, P->opt.floor[0], &k);
	if (st == VC_OK)
		st = vc_object(P->scene, k, m);
	return st;
}

VC_API vc_status vc_scene_parse_openscad(vc_scene *scene, const char *text,
                                         size_t len, const char *name)
{
	return vc_scene_parse_openscad_v2(scene, text, len, name, NULL);
}

VC_API vc_status vc_scene_parse_openscad_v2(vc_scene *scene, const char *text,
                                            size_t len, const char *name,
                                            const vc_openscad_options *opt)
{
	if (!scene)
		return VC_ERR_MISUSE;
	const char *file = name ? name : "<string>";
	vc_status st = lex_check_input(scene, text, len, file, OSC_MAXINPUT);
	if (st != VC_OK)
		return st;
	osc_parser P;
	memset(&P, 0, sizeof P);
	P.scene = scene;
	if (opt)
		P.opt = *opt;
	P.file = file;
	P.p = text ? text : "";
	P.end = P.p + len;
	P.linestart = P.p;
	P.line = 1;
	P.root = -1;
	P.painter = -1;
	P.ext.ni = -1;
	P.result = NOTHING;
	P.t.kind = OT_NAME;  /* not the end yet: osc_next() reads the first token */
	P.t.text = P.p;
	/* node 0 stands for the file, the parent of the top-level calls */
	if (!lex_grow((void **)&P.node, &P.nodesize, 1, sizeof *P.node)) {
		st = vc_scene_fail(scene, VC_ERR_NOMEM, file, 0, 0, "out of memory");
	} else {
		memset(P.node, 0, sizeof *P.node);
		P.node[0].child = P.node[0].next = P.node[0].tail = -1;
		P.nnode = 1;
		if ((st = osc_next(&P)) == VC_OK && (st = osc_file_rule(&P)) == VC_OK)
			st = osc_build_model(&P);
	}
	if (st == VC_OK && P.opt.has_floor && (st = add_floor(&P)) != VC_OK)
		osc_relay(&P, st, NULL);
	if (st == VC_OK && (st = vc_scene_compile(scene)) != VC_OK)
		osc_relay(&P, st, NULL);
	if (st == VC_OK && (st = osc_camera(&P)) != VC_OK)
		osc_relay(&P, st, NULL);
	free(P.node);
	free(P.arg);
	free(P.val);
	free(P.open);
	free(P.vopen);
	free(P.bframe);
	free(P.bmark);
	free(P.fwalk);
	free(P.kid);
	free(P.kidbox);
	free(P.nbox);
	free(P.nstate);
	free(P.xf);
	free(P.refused);
	free(P.pt);
	free(P.piece);
	osc_text_free(&P);
	return st;
}

/* vc_scene_parse_openscad_v2() as lex_parse_file() calls it. */
static vc_status parse_text(vc_scene *scene, const char *text, size_t len,
                            const char *name, const void *opt)
{
	return vc_scene_parse_openscad_v2(scene, text, len, name, opt);
}

VC_API vc_status vc_scene_parse_openscad_file(vc_scene *scene, FILE *f,
                                              const char *name)
{
	return lex_parse_file(scene, f, name, OSC_MAXINPUT, "model", parse_text,
	                      NULL);
}

VC_API vc_status vc_scene_parse_openscad_file_v2(vc_scene *scene, FILE *f,
                                                 const char *name,
                                                 const vc_openscad_options *opt)
{
	return lex_parse_file(scene, f, name, OSC_MAXINPUT, "model", parse_text,
	                      opt);
}
