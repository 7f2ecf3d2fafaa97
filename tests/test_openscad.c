/*
 * test_openscad.c - the reader of OpenSCAD's CSG export (lang/openscad/).
 * Every model of tests/openscad/ (written as .scad, exported to .csg by
 * OpenSCAD 2021.01) is checked against hand-worked counts, and the ones
 * with a .scn twin (the same solids in vecino's language, in the same
 * order) pixel by pixel against it: surface IDs equal and depths equal
 * within 1e-9 relative along double-precision rays, and in the rendered
 * id and depth buffers too (float depths: within 1e-6).  The exact twins
 * agree bit for bit today.
 * Then the camera (OpenSCAD's framing, box by box), colours, the number
 * forms, the FILE* entry point, allocation failures, the nesting limit,
 * and the exact message and place of each error.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vecino.h"
#include "csg.h"       /* csg_first_hit: depths in double precision */

#define PI 3.14159265358979323846

/* ---- helpers ------------------------------------------------------------- */

/* tests/openscad/name under $VECINO_SRC (the repository; "." when
 * unset), read whole; caller frees. */
static char *read_model(const char *name, size_t *len)
{
	const char *root = getenv("VECINO_SRC");
	char path[1024];
	snprintf(path, sizeof path, "%s/tests/openscad/%s", root ? root : ".",
	         name);
	FILE *f = fopen(path, "rb");
	if (!f)
		fail_msg("cannot open %s (set VECINO_SRC to the repository)", path);
	char *buf = NULL;
	size_t n = 0, cap = 0, got;
	do {
		if (n == cap) {
			cap = cap ? 2 * cap : 4096;
			buf = realloc(buf, cap + 1);
			assert_non_null(buf);
		}
		got = fread(buf + n, 1, cap - n, f);
		n += got;
	} while (got > 0);
	fclose(f);
	buf[n] = '\0';
	*len = n;
	return buf;
}

/* The facets rule of the models read by load(): the first models ignore
 * $fn (true quadrics), the later ones follow the default. */
static vc_facets load_facets = VC_FACETS_EXACT;

static vc_scene *parse_text(const char *text, size_t len, const char *name,
                            int openscad)
{
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	vc_openscad_options oo;
	vc_openscad_options_default(&oo);
	oo.facets = load_facets;
	vc_status st = openscad ? vc_scene_parse_openscad_v2(s, text, len, name, &oo)
	                        : vc_scene_parse(s, text, len, name);
	if (st != VC_OK) {
		const vc_error *e = vc_scene_error(s);
		fail_msg("%s:%d:%d: %s (status %d)", e->file, e->line, e->col,
		         e->message, (int)st);
	}
	return s;
}

/* The model tests/openscad/name, parsed by the reader its extension
 * says. */
static vc_scene *load(const char *name)
{
	size_t len;
	char *text = read_model(name, &len);
	size_t n = strlen(name);
	vc_scene *s = parse_text(text, len, name,
	                         n > 4 && strcmp(name + n - 4, ".csg") == 0);
	free(text);
	return s;
}

static vc_scene *osc(const char *text)
{
	return parse_text(text, strlen(text), "t.csg", 1);
}

/* The model tests/openscad/name with the default facets rule. */
static vc_scene *load_auto(const char *name)
{
	load_facets = VC_FACETS_AUTO;
	vc_scene *s = load(name);
	load_facets = VC_FACETS_EXACT;
	return s;
}

static void info_of(const vc_scene *s, vc_info *in)
{
	assert_int_equal(vc_scene_info(s, in), VC_OK);
}

/* Expects exactly this error from the text. */
static void osc_err_len(const char *text, size_t len, vc_status status,
                        int line, int col, const char *message)
{
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	vc_status st = vc_scene_parse_openscad(s, text, len, "t.csg");
	const vc_error *e = vc_scene_error(s);
	if (st != status || e->status != status || e->line != line
	    || e->col != col || strcmp(e->message, message) != 0
	    || strcmp(e->file, "t.csg") != 0)
		fail_msg("text: %.200s\n  got      %d %s:%d:%d: %s\n"
		         "  expected %d t.csg:%d:%d: %s",
		         text, (int)st, e->file, e->line, e->col, e->message,
		         (int)status, line, col, message);
	vc_scene_destroy(s);
}

static void osc_err(const char *text, vc_status status, int line, int col,
                    const char *message)
{
	osc_err_len(text, strlen(text), status, line, col, message);
}

/* ---- counts ---------------------------------------------------------- */

typedef struct expect_counts {
	const char *file;
	int64_t primitives, planes, spheres, cylinders, cones, csg_nodes;
	int64_t objects, materials;
} expect_counts;

/* Worked by hand from the .scad files: a cube is 6 planes, a cylinder or
 * a cone its quadric and 2 caps (an apex keeps its cap plane); a CSG
 * operation of n solids is n - 1 nodes; one object per top-level node
 * that is a solid; one material per painting color(). */
static const expect_counts model_counts[] = {
	/* 2 spheres, 3 cubes, 3 cylinders (one positional), 3 cones (two
	 * with an apex) */
	{ "primitives.csg", 11, 3 * 6 + 6 * 2, 2, 3, 3, 0, 11, 0 },
	/* 3 cubes, 2 spheres (one scaled), a cone, a mirrored cylinder */
	{ "transforms.csg", 7, 3 * 6 + 2 * 2, 2, 1, 1, 0, 7, 0 },
	{ "shear.csg", 2, 6 + 2, 0, 1, 0, 0, 2, 0 },
	/* box - (shell) - hole: 2 + 1 nodes; a 3-way intersection: 2; a union
	 * of 2 (the empty group left out): 1; a group of one 3-way
	 * difference: 2 */
	{ "csg.csg", 12, 2 * 6 + 7 * 2, 3, 6, 1, 8, 4, 0 },
	/* 4 cubes, 2 spheres, a cylinder; materials: red, the blue sphere's,
	 * the green cylinder's, orange (its blue sphere is inside it: the
	 * outer colour wins), white; the unknown name paints nothing */
	{ "color.csg", 7, 4 * 6 + 2, 2, 1, 0, 1, 6, 5 },
	/* the cube, the '#' sphere, cube - '#' cylinder ('%' sphere and '*'
	 * sphere left out), the intersection of a sphere alone */
	{ "modifiers.csg", 5, 2 * 6 + 2, 2, 1, 0, 1, 4, 0 },
	{ "root.csg", 2, 6 + 2, 0, 1, 0, 1, 1, 0 },
	/* cube; union { group, sphere } = the sphere; difference { group,
	 * cube } and intersection { cube, group } are empty; difference {
	 * cube, group } = the cube; group alone is nothing */
	{ "empty.csg", 3, 2 * 6, 1, 0, 0, 0, 3, 0 },
};

static void test_counts(void **state)
{
	(void)state;
	for (size_t i = 0; i < sizeof model_counts / sizeof model_counts[0]; i++) {
		const expect_counts *x = &model_counts[i];
		vc_scene *s = load(x->file);
		vc_info in;
		info_of(s, &in);
		if (in.primitives != x->primitives || in.planes != x->planes
		    || in.spheres != x->spheres || in.cylinders != x->cylinders
		    || in.cones != x->cones || in.csg_nodes != x->csg_nodes
		    || in.objects != x->objects || in.materials != x->materials
		    || in.surfaces != x->planes + x->spheres + x->cylinders + x->cones
		    || in.lights != 0)
			fail_msg("%s: primitives %lld planes %lld spheres %lld "
			         "cylinders %lld cones %lld csg %lld objects %lld "
			         "materials %lld", x->file, (long long)in.primitives,
			         (long long)in.planes, (long long)in.spheres,
			         (long long)in.cylinders, (long long)in.cones,
			         (long long)in.csg_nodes, (long long)in.objects,
			         (long long)in.materials);
		vc_scene_destroy(s);
	}
}

/* ---- against the .scn twins ---------------------------------------------- */

/* Both scenes' facts and ray scratch, for tracing the same rays. */
static void scratch_pair(vc_scene *a, vc_scene *b, vc_info in[2], csg_scratch w[2])
{
	info_of(a, &in[0]);
	info_of(b, &in[1]);
	memset(w, 0, 2 * sizeof *w);
	assert_int_equal(csg_scratch_init(a, &w[0]), VC_OK);
	assert_int_equal(csg_scratch_init(b, &w[1]), VC_OK);
}

/* Traces the same rays in both scenes: for every pixel of a 64 x 48 grid,
 * IDs equal and depths within rel relative, except on at most maxdiff
 * pixels where the IDs may differ (silhouettes, when the two models are
 * not exactly the same). */
static void compare_rays_ids(vc_scene *a, vc_scene *b, double rel,
                             int maxdiff, int ids, const char *what)
{
	vc_info in[2];
	csg_scratch w[2];
	scratch_pair(a, b, in, w);
	int hits = 0, diff = 0;
	for (int y = 0; y < 48; y++) {
		for (int x = 0; x < 64; x++) {
			double o[3], d[3];
			assert_int_equal(vc_pixel_ray(a, (x + 0.5) * in[0].width / 64.0 - 0.5,
			                              (y + 0.5) * in[0].height / 48.0 - 0.5,
			                              o, d), VC_OK);
			csg_hit ha, hb;
			bool fa = csg_first_hit(a, &w[0], o, d, in[0].tolerance, INFINITY, &ha);
			bool fb = csg_first_hit(b, &w[1], o, d, in[1].tolerance, INFINITY, &hb);
			if (fa != fb || (fa && ids && ha.surf != hb.surf)) {
				if (++diff > maxdiff)
					fail_msg("%s: pixel %d %d: hit %d surface %d vs %d %d",
					         what, x, y, fa, fa ? ha.surf : -1, fb,
					         fb ? hb.surf : -1);
				continue;
			}
			if (!fa)
				continue;
			hits++;
			if (!(fabs(ha.t - hb.t) <= rel * fmax(ha.t, hb.t)))
				fail_msg("%s: pixel %d %d: depth %.17g vs %.17g", what, x, y,
				         ha.t, hb.t);
		}
	}
	if (hits < 50)
		fail_msg("%s: only %d of the rays hit", what, hits);
	csg_scratch_free(a, &w[0]);
	csg_scratch_free(b, &w[1]);
}

static void compare_rays(vc_scene *a, vc_scene *b, double rel, int maxdiff,
                         const char *what)
{
	compare_rays_ids(a, b, rel, maxdiff, 1, what);
}

typedef struct buffers {
	vc_framebuffer fb;
} buffers;

static void render(vc_scene *s, buffers *b, int w, int h)
{
	size_t n = (size_t)w * (size_t)h;
	memset(b, 0, sizeof *b);
	b->fb.width = w;
	b->fb.height = h;
	b->fb.rgba = calloc(4 * n, sizeof(float));
	b->fb.depth = calloc(n, sizeof(float));
	b->fb.id = calloc(n, sizeof(int32_t));
	assert_true(b->fb.rgba && b->fb.depth && b->fb.id);
	assert_int_equal(vc_set_image(s, w, h), VC_OK);
	vc_render_options opt;
	vc_render_options_default(&opt);
	assert_int_equal(vc_render(s, &opt, &b->fb, NULL), VC_OK);
}

static void buffers_free(buffers *b)
{
	free(b->fb.rgba);
	free(b->fb.depth);
	free(b->fb.id);
}

/* The rendered id and depth buffers (depths are floats: rel is at least
 * their precision). */
static void compare_renders(vc_scene *a, vc_scene *b, double rel, int maxdiff,
                            const char *what)
{
	buffers ba, bb;
	render(a, &ba, 160, 120);
	render(b, &bb, 160, 120);
	int diff = 0;
	for (int i = 0; i < 160 * 120; i++) {
		float da = ba.fb.depth[i], db = bb.fb.depth[i];
		if (ba.fb.id[i] != bb.fb.id[i]) {
			if (++diff > maxdiff)
				fail_msg("%s: pixel %d: id %d vs %d", what, i,
				         (int)ba.fb.id[i], (int)bb.fb.id[i]);
			continue;
		}
		if (ba.fb.id[i] >= 0 && !(fabs(da - db) <= rel * fmax(da, db)))
			fail_msg("%s: pixel %d: depth %.9g vs %.9g", what, i, da, db);
	}
	buffers_free(&ba);
	buffers_free(&bb);
}

/* The .csg model and its .scn twin seen by the .csg's camera (OpenSCAD's
 * framing; the twin has vecino's own). */
static void compare_twins(const char *base, double rel, int maxdiff)
{
	char csg[64], scn[64];
	snprintf(csg, sizeof csg, "%s.csg", base);
	snprintf(scn, sizeof scn, "%s.scn", base);
	vc_scene *a = load(csg), *b = load(scn);
	vc_info ia, ib;
	info_of(a, &ia);
	info_of(b, &ib);
	assert_int_equal(ia.primitives, ib.primitives);
	assert_int_equal(ia.surfaces, ib.surfaces);
	assert_int_equal(ia.distinct_surfaces, ib.distinct_surfaces);
	assert_int_equal(ia.csg_nodes, ib.csg_nodes);
	assert_int_equal(vc_set_camera(b, ia.eye, ia.target, ia.up, ia.fov), VC_OK);
	compare_rays(a, b, rel, maxdiff, base);
	compare_renders(a, b, rel < 1e-6 ? 1e-6 : rel, maxdiff, base);
	vc_scene_destroy(a);
	vc_scene_destroy(b);
}

static void test_twin_primitives(void **state)
{
	(void)state;
	compare_twins("primitives", 1e-9, 0);
}

static void test_twin_csg(void **state)
{
	(void)state;
	compare_twins("csg", 1e-9, 0);
}

static void test_twin_modifiers(void **state)
{
	(void)state;
	compare_twins("modifiers", 1e-9, 0);
}

static void test_twin_root(void **state)
{
	(void)state;
	compare_twins("root", 1e-9, 0);
}

static void test_twin_empty(void **state)
{
	(void)state;
	compare_twins("empty", 1e-9, 0);
}

/* OpenSCAD writes matrices with 6 significant digits: the rotations by
 * 30, 45 and 60 degrees are off in the 7th digit, so the depths agree to
 * 1e-5 (2e-6 measured) and a silhouette pixel may see another surface
 * (none does today). */
static void test_twin_transforms(void **state)
{
	(void)state;
	compare_twins("transforms", 1e-5, 4);
}

/* ---- camera -------------------------------------------------------------- */

/* OpenSCAD's view (rotation 55, 0, 25; fov 22.5) of the box [lo, hi]
 * after --viewall --autocenter. */
static void expect_camera(const vc_scene *s, const double lo[3],
                          const double hi[3], double eps)
{
	vc_info in;
	info_of(s, &in);
	double c[3], r = 0, deg = PI / 180;
	for (int i = 0; i < 3; i++) {
		c[i] = (lo[i] + hi[i]) / 2;
		r += (hi[i] - lo[i]) * (hi[i] - lo[i]);
	}
	r = sqrt(r) / 2;
	double dist = r / sin(11.25 * deg);
	double dir[3] = { sin(25 * deg) * cos(35 * deg),
	                  -cos(25 * deg) * cos(35 * deg), sin(35 * deg) };
	for (int i = 0; i < 3; i++) {
		assert_near(in.target[i], c[i], eps);
		assert_near(in.eye[i], c[i] + dist * dir[i], eps * 10);
	}
	assert_near(in.up[0], 0, 0);
	assert_near(in.up[1], 0, 0);
	assert_near(in.up[2], 1, 0);
	assert_near(in.fov, 22.5, 0);
}

/* The export of translate([x, y, z]). */
#define MOVE(x, y, z) "multmatrix([[1, 0, 0, " #x "], [0, 1, 0, " #y "], " \
	"[0, 0, 1, " #z "], [0, 0, 0, 1]]) "

static void test_camera(void **state)
{
	(void)state;
	vc_scene *s = osc("cube(size = [2, 2, 2], center = false);");
	expect_camera(s, (double[]){ 0, 0, 0 }, (double[]){ 2, 2, 2 }, 1e-12);
	vc_scene_destroy(s);

	/* the box of OpenSCAD's mesh: sphere(1) with the default $fa = 12,
	 * $fs = 2 has 5 sides and 3 rings, at 30, 90 and 150 degrees */
	s = osc("sphere($fn = 0, $fa = 12, $fs = 2, r = 1);");
	const double c144 = cos(144 * PI / 180), s72 = sin(72 * PI / 180),
	             c30 = cos(30 * PI / 180);
	expect_camera(s, (double[]){ c144, -s72, -c30 }, (double[]){ 1, s72, c30 },
	              1e-12);
	vc_scene_destroy(s);

	/* ... carried by the matrix corner by corner, as OpenSCAD does: $fn = 8
	 * makes the local box [-a, a]^3, a = cos 22.5 degrees, and a turn by
	 * 45 degrees widens it */
	s = osc("multmatrix([[0.707107, -0.707107, 0, 0], [0.707107, 0.707107, 0, 0], "
	        "[0, 0, 1, 0], [0, 0, 0, 1]]) { sphere($fn = 8, r = 1); }");
	const double a = cos(22.5 * PI / 180), w = 2 * 0.707107 * a;
	expect_camera(s, (double[]){ -w, -w, -a }, (double[]){ w, w, a }, 1e-12);
	vc_scene_destroy(s);

	/* $fs: a circle of radius 2 gets ceil(2 pi 2 / 2) = 7 sides */
	s = osc("cylinder($fn = 0, $fa = 12, $fs = 2, h = 1, r1 = 2, r2 = 2);");
	const double c7 = 2 * cos(3 * 2 * PI / 7), s7 = 2 * sin(2 * 2 * PI / 7);
	expect_camera(s, (double[]){ c7, -s7, 0 }, (double[]){ 2, s7, 1 }, 1e-12);
	vc_scene_destroy(s);
	/* $fa: 360 / 30 = 12 sides, the radius 100 asking for more */
	s = osc("cylinder($fn = 0, $fa = 30, $fs = 2, h = 1, r1 = 100, r2 = 0);");
	expect_camera(s, (double[]){ -100, -100, 0 }, (double[]){ 100, 100, 1 }, 1e-12);
	vc_scene_destroy(s);
	/* any $fn of 3 or more wins; absurd ones are cut short */
	s = osc("cylinder($fn = 3, $fa = 30, $fs = 2, h = 1, r = 1);\n"
	        MOVE(0, 0, 5) "cylinder($fn = 1e300, $fs = 0, $fa = -1, h = 1, r = 1);");
	expect_camera(s, (double[]){ -1, -1, 0 }, (double[]){ 1, 1, 6 }, 1e-9);
	vc_scene_destroy(s);

	/* cones and cylinders: the box of their two circles */
	s = osc("cylinder(h = 2, r1 = 1, r2 = 0, center = true, $fn = 4);");
	expect_camera(s, (double[]){ -1, -1, -1 }, (double[]){ 1, 1, 1 }, 1e-12);
	vc_scene_destroy(s);
	s = osc("multmatrix([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]]) "
	        "cylinder(h = 3, r1 = 0.5, r2 = 1, $fn = 4);");
	expect_camera(s, (double[]){ -1, -3, -1 }, (double[]){ 1, 0, 1 }, 1e-12);
	vc_scene_destroy(s);

	/* OpenSCAD frames the '%' parts too, though they are not drawn */
	s = osc("cube(1);\n%" MOVE(5, 0, 0) "cube(1);");
	expect_camera(s, (double[]){ 0, 0, 0 }, (double[]){ 6, 1, 1 }, 1e-12);
	vc_info in;
	info_of(s, &in);
	assert_int_equal(in.objects, 1);
	vc_scene_destroy(s);

	/* every part of an intersection counts (its products' boxes are
	 * unions), subtracted parts do not */
	const double b = 3 * cos(45 * PI / 180);
	s = osc("intersection() { cube(4); sphere(3, $fn = 4); }\n"
	        "difference() { cube(1); sphere(5); }");
	expect_camera(s, (double[]){ -b, -b, -b }, (double[]){ 4, 4, 4 }, 1e-12);
	vc_scene_destroy(s);

	/* what a subtracted difference subtracts is intersected again, unless
	 * it misses the first child's box; a '#' part counts on its own */
	s = osc("difference() { cube(4); difference() { sphere(9, $fn = 4); "
	        MOVE(20, 0, 0) "cube(1); " MOVE(3, 0, 0) "cube([3, 1, 1]); } }");
	expect_camera(s, (double[]){ 0, 0, 0 }, (double[]){ 6, 4, 4 }, 1e-12);
	vc_scene_destroy(s);
	s = osc("difference() { cube(2); #" MOVE(8, 0, 0) "cube(1); }");
	expect_camera(s, (double[]){ 0, 0, 0 }, (double[]){ 9, 2, 2 }, 1e-12);
	vc_scene_destroy(s);

	/* an intersection of parts whose boxes are disjoint is pruned; with
	 * nothing left to frame, vecino's envelope is looked at */
	s = osc("intersection() { cube(1); " MOVE(5, 0, 0) "cube(1); }");
	info_of(s, &in);
	assert_near(in.fov, 22.5, 0);
	for (int i = 0; i < 3; i++)
		assert_near(in.target[i], in.center[i], 1e-12);
	vc_scene_destroy(s);
	s = osc("intersection() { cube(1); " MOVE(5, 0, 0) "cube(1); }\n"
	        MOVE(0, 3, 0) "cube(1);");
	expect_camera(s, (double[]){ 0, 3, 0 }, (double[]){ 1, 4, 1 }, 1e-12);
	vc_scene_destroy(s);
}

/* ---- colours ------------------------------------------------------------- */

static double lin(double c)
{
	return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

/* The rgba of the two scenes, seen from the first's camera. */
static void compare_rgba(vc_scene *a, vc_scene *b)
{
	vc_info ia;
	info_of(a, &ia);
	assert_int_equal(vc_set_camera(b, ia.eye, ia.target, ia.up, ia.fov), VC_OK);
	buffers ba, bb;
	render(a, &ba, 64, 48);
	render(b, &bb, 64, 48);
	int lit = 0;
	for (int i = 0; i < 64 * 48; i++) {
		lit += ba.fb.id[i] >= 0;
		for (int k = 0; k < 4; k++)
			if (ba.fb.rgba[4 * i + k] != bb.fb.rgba[4 * i + k])
				fail_msg("pixel %d channel %d: %.9g vs %.9g", i, k,
				         ba.fb.rgba[4 * i + k], bb.fb.rgba[4 * i + k]);
	}
	assert_true(lit > 100);
	buffers_free(&ba);
	buffers_free(&bb);
}

static void test_colors(void **state)
{
	(void)state;
	char scn[256];
	/* sRGB to linear; alpha ignored */
	vc_scene *a = osc("color([0.5, 0.25, 1, 0.3]) { sphere(r = 1); }");
	snprintf(scn, sizeof scn, "object sphere { color %.17g %.17g %.17g }",
	         lin(0.5), lin(0.25), lin(1));
	vc_scene *b = parse_text(scn, strlen(scn), "t.scn", 0);
	compare_rgba(a, b);
	vc_scene_destroy(a);
	vc_scene_destroy(b);

	/* clamped to [0, 1]; a 3-vector; the alpha argument */
	a = osc("color(c = [2, -0.5, 0.02], alpha = 0.5) sphere(1);");
	snprintf(scn, sizeof scn, "object sphere { color 1 0 %.17g }", lin(0.02));
	b = parse_text(scn, strlen(scn), "t.scn", 0);
	compare_rgba(a, b);
	vc_scene_destroy(a);
	vc_scene_destroy(b);

	/* [-1, -1, -1] (an unknown name), undef and no argument: no paint */
	static const char *const none[] = {
		"color([-1, -1, -1, 1]) { sphere(r = 1); }",
		"color(undef) sphere(1);",
		"color() sphere(1);",
	};
	for (size_t i = 0; i < 3; i++) {
		a = osc(none[i]);
		b = parse_text("object sphere { }", 17, "t.scn", 0);
		vc_info in;
		info_of(a, &in);
		assert_int_equal(in.materials, 0);
		compare_rgba(a, b);
		vc_scene_destroy(a);
		vc_scene_destroy(b);
	}

	/* the outermost colour wins, as in OpenSCAD */
	a = osc("color([1, 0, 0, 1]) { union() { cube(1); color([0, 0, 1, 1]) "
	        "sphere(0.75); } }");
	b = parse_text("object union { box { } sphere { radius 0.75 } color 1 0 0 }",
	               59, "t.scn", 0);
	compare_rgba(a, b);
	vc_scene_destroy(a);
	vc_scene_destroy(b);
}

/* ---- numbers, syntax forms, entry points --------------------------------- */

static void test_forms(void **state)
{
	(void)state;
	/* the numbers OpenSCAD writes, and others */
	vc_scene *s = osc("multmatrix([[1, 0, 0, 1e-05], [0, 1, 0, -0], "
	                  "[0, 0, 1, 1E+2], [0, 0, 0, 1]]) { sphere(r = 2.5e-1); }\n"
	                  "multmatrix([[1, 0, 0, -.5], [0, 1, 0, 5.], [0, 0, 1, +2], "
	                  "[0, 0, 0, 1]]) sphere(d = 1e-1);");
	vc_info in;
	info_of(s, &in);
	assert_int_equal(in.spheres, 2);
	vc_scene_destroy(s);
	s = osc("sphere(r = 0.25);");
	vc_scene_destroy(s);

	/* center = true/false, and positional arguments */
	s = osc("cube(size = 2, center = true);");
	info_of(s, &in);
	for (int i = 0; i < 3; i++)
		assert_near(in.target[i], 0, 1e-15);
	vc_scene_destroy(s);
	s = osc("cube(2, false);");
	info_of(s, &in);
	for (int i = 0; i < 3; i++)
		assert_near(in.target[i], 1, 1e-15);
	vc_scene_destroy(s);

	/* comments, blanks, trailing commas, empty statements, special
	 * variables, a child without braces, undef for a default */
	s = osc("/* a model */ ;\n"
	        "// a line\n"
	        "group ( ) { ; multmatrix ( m = [ [1,0,0,0] , [0,1,0,0] , [0,0,1,0] , "
	        "[0,0,0,1] , ] , ) cube ( size = [1, 2, 3], center = false, $fn = 3,"
	        " ) ; }\r\n"
	        "cylinder($fn = 0, $fa = 12, $fs = 2, $t = 0.5, h = 1, r = undef);\n"
	        "*hull() { polyhedron(points = [[0, 0, 0]], faces = [[0]]); }\n"
	        "%text(text = \"a \\\"b\\\"\\n\", size = 10, halign = \"left\");\n"
	        "%linear_extrude(height = 3, scale = [1, 1]) circle(r = 1);\n");
	info_of(s, &in);
	assert_int_equal(in.objects, 2);
	assert_int_equal(in.primitives, 2);
	assert_int_equal(in.cylinders, 1);
	vc_scene_destroy(s);

	/* cylinder radii: r for both, d wins over r, r1/r2 over r, d1/d2
	 * over r1/r2; equal radii make a cylinder, unequal a cone */
	static const struct { const char *text; int64_t cyl, cone; } cyls[] = {
		{ "cylinder(h = 1, r = 2);", 1, 0 },
		{ "cylinder(h = 1, r = 2, d = 2);", 1, 0 },
		{ "cylinder(h = 1, r = 1, r2 = 2);", 0, 1 },
		{ "cylinder(h = 1, r1 = 1, r2 = 2, d2 = 2);", 1, 0 },
		{ "cylinder(h = 1, d1 = 2, d2 = 0);", 0, 1 },
		{ "cylinder();", 1, 0 },
	};
	for (size_t i = 0; i < sizeof cyls / sizeof cyls[0]; i++) {
		s = osc(cyls[i].text);
		info_of(s, &in);
		if (in.cylinders != cyls[i].cyl || in.cones != cyls[i].cone)
			fail_msg("%s: %lld cylinders, %lld cones", cyls[i].text,
			         (long long)in.cylinders, (long long)in.cones);
		vc_scene_destroy(s);
	}

	/* sphere(d) wins over r; the defaults of sphere() and cube() */
	const double h = cos(45 * PI / 180);
	s = osc("sphere(r = 5, d = 2, $fn = 4);");
	expect_camera(s, (double[]){ -h, -h, -h }, (double[]){ h, h, h }, 1e-12);
	vc_scene_destroy(s);
	s = osc("sphere($fn = 4);");
	expect_camera(s, (double[]){ -h, -h, -h }, (double[]){ h, h, h }, 1e-12);
	vc_scene_destroy(s);
	s = osc("cube();");
	expect_camera(s, (double[]){ 0, 0, 0 }, (double[]){ 1, 1, 1 }, 1e-12);
	vc_scene_destroy(s);

	/* a root inside a '*' subtree is not one */
	s = osc("*union() { !sphere(1); } cube(1);");
	info_of(s, &in);
	assert_int_equal(in.planes, 6);
	vc_scene_destroy(s);
	/* a root inside a '%' subtree is */
	s = osc("cube(1); %union() { !sphere(1); }");
	info_of(s, &in);
	assert_int_equal(in.spheres, 1);
	assert_int_equal(in.planes, 0);
	vc_scene_destroy(s);
}

static void test_file_entry(void **state)
{
	(void)state;
	const char *root = getenv("VECINO_SRC");
	char path[1024];
	snprintf(path, sizeof path, "%s/tests/openscad/csg.csg", root ? root : ".");
	FILE *f = fopen(path, "rb");
	assert_non_null(f);
	vc_scene *s = vc_scene_new();
	assert_int_equal(vc_scene_parse_openscad_file(s, f, "csg.csg"), VC_OK);
	fclose(f);
	vc_info in;
	info_of(s, &in);
	assert_int_equal(in.primitives, 12);
	vc_scene_destroy(s);

	s = vc_scene_new();
	assert_int_equal(vc_scene_parse_openscad_file(s, NULL, "x"), VC_ERR_MISUSE);
	vc_scene_destroy(s);
	assert_int_equal(vc_scene_parse_openscad(NULL, "", 0, "x"), VC_ERR_MISUSE);
	assert_int_equal(vc_scene_parse_openscad_file(NULL, stdin, "x"),
	                 VC_ERR_MISUSE);
	s = vc_scene_new();
	assert_int_equal(vc_scene_parse_openscad(s, NULL, 3, NULL), VC_ERR_MISUSE);
	assert_string_equal(vc_scene_error(s)->file, "<string>");
	vc_scene_destroy(s);

	/* a text with a NUL byte in it is not cut short there */
	osc_err_len("cube(1);\0", 9, VC_ERR_SYNTAX, 1, 9,
	            "unexpected character '\\x00'");
}

/* ---- allocation failures ------------------------------------------------- */

typedef struct fail_alloc {
	long left;  /* allocations before the first failure */
} fail_alloc;

static void *failing_alloc(void *ud, void *ptr, size_t osize, size_t nsize)
{
	fail_alloc *fa = ud;
	(void)osize;
	if (nsize == 0) {
		free(ptr);
		return NULL;
	}
	if (fa->left-- <= 0)
		return NULL;
	return realloc(ptr, nsize);
}

static void test_alloc_failures(void **state)
{
	(void)state;
	size_t len;
	char *text = read_model("color.csg", &len);
	for (long n = 0;; n++) {
		fail_alloc fa = { n };
		vc_scene *s = vc_scene_new_with_allocator(failing_alloc, &fa);
		if (!s)
			continue;
		vc_status st = vc_scene_parse_openscad(s, text, len, "color.csg");
		if (st == VC_OK) {
			vc_info in;
			info_of(s, &in);
			assert_int_equal(in.materials, 5);
			vc_scene_destroy(s);
			assert_true(n > 10);
			break;
		}
		if (st != VC_ERR_NOMEM || vc_scene_error(s)->status != VC_ERR_NOMEM)
			fail_msg("allocation %ld: status %d: %s", n, (int)st,
			         vc_scene_error(s)->message);
		vc_scene_destroy(s);
		assert_true(n < 100000);
	}
	free(text);
}

/* ---- limits -------------------------------------------------------------- */

/* head, n pieces, mid, n tails, end; caller frees. */
static char *repeat(const char *head, const char *piece, const char *mid,
                    const char *tail, size_t n, const char *end)
{
	size_t lh = strlen(head), lp = strlen(piece), lm = strlen(mid),
	       lt = strlen(tail), le = strlen(end);
	char *s = malloc(lh + (lp + lt) * n + lm + le + 1), *p = s;
	assert_non_null(s);
	memcpy(p, head, lh), p += lh;
	for (size_t i = 0; i < n; i++)
		memcpy(p, piece, lp), p += lp;
	memcpy(p, mid, lm), p += lm;
	for (size_t i = 0; i < n; i++)
		memcpy(p, tail, lt), p += lt;
	memcpy(p, end, le + 1);
	return s;
}

static void test_limits(void **state)
{
	(void)state;
	/* 20000 nested calls: fine, and each may have vectors 20000 deep */
	char *t = repeat("", "group(){", "cube(1);", "}", 19999, "");
	vc_scene *s = osc(t);
	vc_info in;
	info_of(s, &in);
	assert_int_equal(in.primitives, 1);
	vc_scene_destroy(s);
	free(t);
	t = repeat("cube(", "[", "", "]", 20000, ");");
	osc_err(t, VC_ERR_SYNTAX, 1, 6, "cube: 'size' must be a number or "
	        "[x, y, z] near '[[[[[[[[[[[[[[[[[[[[[[[[[[[[[...'");
	free(t);
	/* one more is refused at the call or the vector beyond the limit */
	t = repeat("", "group(){", "cube(1);", "}", 20000, "");
	osc_err(t, VC_ERR_LIMIT, 1, 8 * 20000 + 1, "nesting too deep (limit 20000)");
	free(t);
	t = repeat("cube(", "[", "", "]", 20001, ");");
	osc_err(t, VC_ERR_LIMIT, 1, 6 + 20000, "nesting too deep (limit 20000)");
	free(t);
}

/* A '%' part that fails to measure is left out of the framing, and
 * nothing of it stays behind: not its half-built children (the union
 * around it was refused as "no such solid"), not its matrices (the
 * models after it were framed through them). */
static void test_background_failure(void **state)
{
	(void)state;
	vc_info in, ref;
	vc_scene *s = osc("union() { cube(1); %union() { cube(1); sphere(r=-1); } }");
	info_of(s, &in);
	assert_int_equal(in.primitives, 1);
	vc_scene_destroy(s);
	s = osc("union() { cube(1); %multmatrix([[2, 0, 0, 0], [0, 2, 0, 0], "
	        "[0, 0, 2, 0], [0, 0, 0, 1]]) { sphere(r=-1); } } cube(1);");
	info_of(s, &in);
	vc_scene_destroy(s);
	s = osc("union() { cube(1); } cube(1);");
	info_of(s, &ref);
	vc_scene_destroy(s);
	for (int i = 0; i < 3; i++) {
		assert_near(in.eye[i], ref.eye[i], 1e-12);
		assert_near(in.target[i], ref.target[i], 1e-12);
	}
}

/* Vectors nest 20,000 deep, whatever their innermost element; the '['
 * beyond the limit is the error's place, on its own line too. */
static void test_vector_depth(void **state)
{
	(void)state;
	char *t = repeat("cube(", "[", "1", "]", 20000, ");");
	osc_err(t, VC_ERR_SYNTAX, 1, 6, "cube: 'size' must be a number or "
	        "[x, y, z] near '[[[[[[[[[[[[[[[[[[[[[[[[[[[[[...'");
	free(t);
	t = repeat("cube(", "[", "1", "]", 20001, ");");
	osc_err(t, VC_ERR_LIMIT, 1, 6 + 20000, "nesting too deep (limit 20000)");
	free(t);
	t = repeat("cube(", " [\n", "1", "]", 20001, ");");
	osc_err(t, VC_ERR_LIMIT, 20001, 2, "nesting too deep (limit 20000)");
	free(t);
}

/* A matrix is singular when it is, not when its entries are large: a
 * shear of 1e6 (determinant 1) reads, and the issue's diagonal of 1e300
 * and shear of 1e200 are not called singular (they may be too large for
 * the scene's bounds, which is another message).  The judgement is the
 * builder's (vc_transform); the reader must pass it on. */
static void test_multmatrix_conditioning(void **state)
{
	(void)state;
	vc_info in;
	vc_scene *s = osc("multmatrix([[1, 1e6, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], "
	                  "[0, 0, 0, 1]]) cube(1);");
	info_of(s, &in);
	assert_int_equal(in.primitives, 1);
	vc_scene_destroy(s);
	static const char *const huge[] = {
		"multmatrix([[1e300, 0, 0, 0], [0, 1e300, 0, 0], [0, 0, 1e300, 0], "
		"[0, 0, 0, 1]]) cube(1);",
		"multmatrix([[1, 1e200, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], "
		"[0, 0, 0, 1]]) cube(1);",
	};
	for (size_t i = 0; i < sizeof huge / sizeof huge[0]; i++) {
		s = vc_scene_new();
		assert_non_null(s);
		vc_status st = vc_scene_parse_openscad(s, huge[i], strlen(huge[i]),
		                                       "huge.csg");
		const vc_error *e = vc_scene_error(s);
		if (st != VC_OK && strstr(e->message, "singular"))
			fail_msg("%s: %d:%d: %s", huge[i], e->line, e->col, e->message);
		vc_scene_destroy(s);
	}
}

/* ---- errors -------------------------------------------------------------- */

#define SCAD_HINT " (vecino reads OpenSCAD's CSG export: openscad -o model.csg model.scad)"

static void test_errors(void **state)
{
	(void)state;
	static const struct {
		const char *text;
		vc_status st;
		int line, col;
		const char *msg;
	} cases[] = {
		/* constructs vecino cannot render exactly */
		{ "hull() { cube(1); sphere(1, $fn = 30); }", VC_ERR_SYNTAX, 1, 1,
		  "unsupported OpenSCAD construct 'hull' of round and flat solids "
		  "together" },
		{ "hull() { difference() { cube(1); sphere(1); } }", VC_ERR_SYNTAX,
		  1, 1, "unsupported OpenSCAD construct 'hull' of a construct other "
		  "than primitives, unions and moves" },
		{ "linear_extrude(height = 1, twist = 1e6) square(1);", VC_ERR_SYNTAX,
		  1, 1, "unsupported OpenSCAD construct 'linear_extrude' twisted in "
		  "more than 1000 slices" },
		{ "linear_extrude(height = 1, twist = 10, slices = 1001) square(1);",
		  VC_ERR_SYNTAX, 1, 1, "unsupported OpenSCAD construct "
		  "'linear_extrude' twisted in more than 1000 slices" },
		{ "linear_extrude(height = 30, scale = [1, 2], $fs = 0.01) square(1);",
		  VC_ERR_SYNTAX, 1, 1, "unsupported OpenSCAD construct "
		  "'linear_extrude' scaled unevenly in more than 1000 slices" },

		{ "text(\"a\", direction = \"ttb\"); cube(1);\nresize(newsize = 1); "
		  "text(\"b\", direction = \"btt\");",
		  VC_ERR_SYNTAX, 1, 1, "unsupported OpenSCAD construct 'text' with a "
		  "vertical direction (2 times); also 'resize' at 2:1" },
		{ "linear_extrude(height = 1) cube(1);", VC_ERR_SYNTAX, 1, 28,
		  "cube: a 3D object inside linear_extrude" },
		{ "rotate_extrude() square(2, center = true);", VC_ERR_RANGE, 1, 18,
		  "rotate_extrude: the profile must not cross the axis (every x >= 0, "
		  "or every x <= 0)" },
		{ "linear_extrude(height = 0) square(1);", VC_ERR_RANGE, 1, 1,
		  "linear_extrude: height must be > 0" },
		{ "linear_extrude(height = 1) polygon(points = [[0, 0], [1]]);",
		  VC_ERR_SYNTAX, 1, 54, "polygon: each point must be [x, y] near '[1]'" },
		{ "linear_extrude(height = 1) polygon(points = [[0, 0], [1, 0], "
		  "[0, 1]], paths = [[0, 1, 3]]);", VC_ERR_RANGE, 1, 87,
		  "polygon: a path index must be a point's near '3'" },
		{ "union() { cube(1); minkowski() { sphere(1, $fn = 30); cylinder(1, $fn = 30); } }",
		  VC_ERR_SYNTAX, 1, 20, "unsupported OpenSCAD construct 'minkowski' "
		  "other than of a convex solid and a sphere, convex solid or upright "
		  "cylinder" },

		{ "linear_extrude(height = 1) offset(r = 1) { square(2); cube(1); }",
		  VC_ERR_SYNTAX, 1, 28, "unsupported OpenSCAD construct 'offset' of a "
		  "construct other than 2D shapes, text, booleans, moves, hulls, "
		  "offsets" },
		{ "difference() { cube(2); %sphere(1); polyhedron(points = [[0, 0, 0], "
		  "[1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1], [0.5, 0.5, 0.5]], "
		  "faces = [[0, 1, 4], [1, 2, 5], [2, 3, 4], [3, 0, 4], [0, 3, 2, 1]]); }",
		  VC_ERR_SYNTAX, 1, 37, "unsupported OpenSCAD construct 'polyhedron' "
		  "that is not closed (an edge of one face)" },

		/* .scad sources */
		{ "translate([1, 0, 0]) cube(1);", VC_ERR_SYNTAX, 1, 1,
		  "unsupported OpenSCAD construct 'translate'" SCAD_HINT },
		{ "module foo() { }", VC_ERR_SYNTAX, 1, 1,
		  "unsupported OpenSCAD construct 'module'" SCAD_HINT },
		{ "cube(1);\nfor (i = [0:2]) cube(i);", VC_ERR_SYNTAX, 2, 1,
		  "unsupported OpenSCAD construct 'for'" SCAD_HINT },
		/* numbers */
		{ "cube(1.2.3);", VC_ERR_SYNTAX, 1, 6, "malformed number near '1.2.3'" },
		{ "cube(3x);", VC_ERR_SYNTAX, 1, 6, "malformed number near '3x'" },
		{ "cube(size = 1e);", VC_ERR_SYNTAX, 1, 13, "malformed number near '1e'" },
		{ "cube(1e999);", VC_ERR_RANGE, 1, 6, "number out of range near '1e999'" },
		{ "cube(-[1, 2, 3]);", VC_ERR_SYNTAX, 1, 7, "number expected near '['" },
		{ "cube(- - 1);", VC_ERR_SYNTAX, 1, 8, "number expected near '-'" },
		/* brackets */
		{ "cube([1, 2, 3);", VC_ERR_SYNTAX, 1, 14, "']' expected near ')'" },
		{ "cube([1,\n2,\n3);", VC_ERR_SYNTAX, 3, 2,
		  "']' expected (to close '[' at line 1 col 6) near ')'" },
		{ "cube(1;", VC_ERR_SYNTAX, 1, 7, "')' expected near ';'" },
		{ "cube(size = [1, 2, 3],\n  center = true", VC_ERR_SYNTAX, 2, 16,
		  "')' expected (to close '(' at line 1 col 5) near <eof>" },
		{ "multmatrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n"
		  "  cube(1);\n", VC_ERR_SYNTAX, 3, 1,
		  "'}' expected (to close '{' at line 1 col 70) near <eof>" },
		{ "group() { cube(1); ]", VC_ERR_SYNTAX, 1, 20, "unexpected ']'" },
		{ "cube([1:2:]);", VC_ERR_SYNTAX, 1, 11, "value expected near ']'" },
		/* statements */
		{ "cube(1)", VC_ERR_SYNTAX, 1, 8, "';' expected near <eof>" },
		{ "cube(1) = 2;", VC_ERR_SYNTAX, 1, 9, "';' expected near '='" },
		{ "cube 1;", VC_ERR_SYNTAX, 1, 6, "'(' expected near '1'" },
		{ "x = 3;", VC_ERR_SYNTAX, 1, 3, "'(' expected near '='" },
		{ "cube(size = );", VC_ERR_SYNTAX, 1, 13, "value expected near ')'" },
		{ "cube(size = foo);", VC_ERR_SYNTAX, 1, 13, "value expected near 'foo'" },
		{ "cube(1); )", VC_ERR_SYNTAX, 1, 10, "unexpected ')'" },
		{ "% ;", VC_ERR_SYNTAX, 1, 3, "name expected near ';'" },
		{ "sphere(1) { cube(1); }", VC_ERR_SYNTAX, 1, 13,
		  "sphere: unexpected children" },
		/* characters, strings, comments */
		{ "cube(1); @", VC_ERR_SYNTAX, 1, 10, "unexpected character '@'" },
		{ "cube(1); \x01", VC_ERR_SYNTAX, 1, 10, "unexpected character '\\x01'" },
		{ "cube(1); \xc3\xa9", VC_ERR_SYNTAX, 1, 10, "unexpected character '\\xc3'" },
		{ "cube(1);\n/* open\n", VC_ERR_SYNTAX, 2, 1, "unfinished comment" },
		{ "text(\"abc);", VC_ERR_SYNTAX, 1, 6, "unfinished string" },
		/* arguments */
		{ "sphere(r = 0);", VC_ERR_RANGE, 1, 1, "sphere: radius must be > 0" },
		{ "sphere(d = -2);", VC_ERR_RANGE, 1, 1, "sphere: radius must be > 0" },
		{ "sphere(r = -nan);", VC_ERR_RANGE, 1, 12,
		  "sphere: 'r' must be finite near '-nan'" },
		{ "sphere(r = true);", VC_ERR_SYNTAX, 1, 12,
		  "sphere: 'r' must be a number near 'true'" },
		{ "cube(size = [1, 2]);", VC_ERR_SYNTAX, 1, 13,
		  "cube: 'size' must be a number or [x, y, z] near '[1, 2]'" },
		{ "cube(size = [inf, inf, inf]);", VC_ERR_SYNTAX, 1, 13,
		  "cube: 'size' must be a number or [x, y, z] near '[inf, inf, inf]'" },
		{ "cube([1, 0, 1]);", VC_ERR_RANGE, 1, 1,
		  "cube: size must be > 0 on every axis" },
		{ "cube(1, center = 1);", VC_ERR_SYNTAX, 1, 18,
		  "cube: 'center' must be true or false near '1'" },
		{ "cylinder(h = 1, r1 = 0, r2 = 0);", VC_ERR_RANGE, 1, 1,
		  "cylinder: radii must be >= 0 and not both 0" },
		{ "cylinder(h = 1, r1 = -1, r2 = 1);", VC_ERR_RANGE, 1, 1,
		  "cylinder: radii must be >= 0 and not both 0" },
		{ "cylinder(h = -1, r = 1);", VC_ERR_RANGE, 1, 1,
		  "cylinder: height must be > 0" },
		{ "sphere(r = 1, foo = 2);", VC_ERR_SYNTAX, 1, 15,
		  "sphere: unknown argument 'foo'" },
		{ "sphere(1, 2);", VC_ERR_SYNTAX, 1, 11,
		  "sphere: too many arguments near '2'" },
		{ "sphere(1, r = 2);", VC_ERR_SYNTAX, 1, 11,
		  "sphere: argument 'r' given twice" },
		{ "union(a = 1) cube(1);", VC_ERR_SYNTAX, 1, 7,
		  "union: unknown argument 'a'" },
		{ "group(1) cube(1);", VC_ERR_SYNTAX, 1, 7,
		  "group: too many arguments near '1'" },
		{ "color(\"red\") cube(1);", VC_ERR_SYNTAX, 1, 7,
		  "color: colour names are not supported, only [r, g, b, a] near '\"red\"'" },
		{ "color([1, 0]) cube(1);", VC_ERR_SYNTAX, 1, 7,
		  "color: 'c' must be [r, g, b] or [r, g, b, a] near '[1, 0]'" },
		{ "multmatrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]) "
		  "cube(1);", VC_ERR_RANGE, 1, 55,
		  "multmatrix: the last row must be [0, 0, 0, 1] near '[0, 0, 1, 1]'" },
		{ "multmatrix([[1, 0, 0], [0, 1, 0]]) cube(1);", VC_ERR_SYNTAX, 1, 12,
		  "multmatrix: 'm' must be a 4x4 matrix of finite numbers near "
		  "'[[1, 0, 0], [0, 1, 0]]'" },
		{ "multmatrix([[1, 0, 0, 0], [0, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) "
		  "cube(1);", VC_ERR_SYNTAX, 1, 78, "model has no solids" },
		/* nothing left */
		{ "", VC_ERR_SYNTAX, 1, 1, "model has no solids" },
		{ "group();\n", VC_ERR_SYNTAX, 2, 1, "model has no solids" },
		{ "%cube(1); *cube(2); intersection() { cube(1); group(); }",
		  VC_ERR_SYNTAX, 1, 57, "model has no solids" },
	};
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
		osc_err(cases[i].text, cases[i].st, cases[i].line, cases[i].col,
		        cases[i].msg);

	/* inside '%' and '*' anything parseable goes, even a bad argument */
	vc_scene *s = osc("%hull() { cube(1); } *minkowski(); %sphere(r = -1);\n"
	                  "%color(\"red\") cube(1); cube(1);");
	vc_scene_destroy(s);
}

/* ---- extrusions, facets, refusals (issue 13) ----------------------------- */

/* The half-space through a, b and c facing away from the point in. */
static vc_solid plane3(vc_scene *s, const double a[3], const double b[3],
                       const double c[3], const double in[3])
{
	double u[3], v[3], n[3];
	for (int i = 0; i < 3; i++)
		u[i] = b[i] - a[i], v[i] = c[i] - a[i];
	n[0] = u[1] * v[2] - u[2] * v[1];
	n[1] = u[2] * v[0] - u[0] * v[2];
	n[2] = u[0] * v[1] - u[1] * v[0];
	double d = n[0] * a[0] + n[1] * a[1] + n[2] * a[2];
	if (n[0] * in[0] + n[1] * in[1] + n[2] * in[2] > d) {
		for (int i = 0; i < 3; i++)
			n[i] = -n[i];
		d = -d;
	}
	vc_solid h;
	assert_int_equal(vc_halfspace(s, n, d, &h), VC_OK);
	return h;
}

static vc_solid meet(vc_scene *s, const vc_solid *k, size_t n)
{
	vc_solid r;
	assert_int_equal(vc_csg_n(s, VC_INTERSECTION, k, n, &r), VC_OK);
	return r;
}

static vc_solid moved(vc_scene *s, vc_solid a, double x, double y, double z)
{
	const double v[3] = { x, y, z };
	vc_solid r;
	assert_int_equal(vc_translate(s, a, v, &r), VC_OK);
	return r;
}

static vc_solid box(vc_scene *s, double x0, double y0, double z0, double x1,
                    double y1, double z1)
{
	const double lo[3] = { x0, y0, z0 }, hi[3] = { x1, y1, z1 };
	vc_solid r;
	assert_int_equal(vc_box(s, lo, hi, &r), VC_OK);
	return r;
}

static vc_solid round_z(vc_scene *s, double z0, double z1, double r0, double r1)
{
	const double a[3] = { 0, 0, z0 }, b[3] = { 0, 0, z1 };
	vc_solid r;
	assert_int_equal(r0 == r1 ? vc_cylinder(s, a, b, r0, &r)
	                          : vc_cone(s, a, b, r0, r1, &r), VC_OK);
	return r;
}

static vc_solid op2(vc_scene *s, vc_op op, vc_solid a, vc_solid b)
{
	vc_solid r;
	assert_int_equal(vc_csg(s, op, a, b, &r), VC_OK);
	return r;
}

/* The twin built by hand is seen by the model's camera; depths agree,
 * surface IDs are not compared (the twins are built otherwise). */
static void compare_built(vc_scene *model, vc_scene *twin, int maxdiff,
                          const char *what)
{
	vc_info in;
	info_of(model, &in);
	assert_int_equal(vc_scene_compile(twin), VC_OK);
	assert_int_equal(vc_set_camera(twin, in.eye, in.target, in.up, in.fov),
	                 VC_OK);
	compare_rays_ids(model, twin, 1e-9, maxdiff, 0, what);
}

/* nut.scad: the box minus OpenSCAD's hexagonal prism (sides at 30 + 60 j
 * degrees, 5 cos 30 from the axis) minus its 8-sided sphere (4 rings of
 * 8 vertices at polar angles 22.5 + 45 i; the faces through three of
 * them); with --facets exact, a cylinder and a sphere instead. */
static void test_facets(void **state)
{
	(void)state;
	vc_scene *m = load_auto("nut.csg"), *t = vc_scene_new();
	assert_non_null(t);
	const double deg = PI / 180, o[3] = { 0, 0, 0 };
	vc_solid k[64];
	size_t n = 0;
	for (int j = 0; j < 6; j++) {
		const double nn[3] = { cos((60 * j + 30) * deg), sin((60 * j + 30) * deg), 0 };
		assert_int_equal(vc_halfspace(t, nn, 5 * cos(30 * deg), &k[n++]), VC_OK);
	}
	k[n++] = box(t, -20, -20, -10, 20, 20, 10);
	const vc_solid hex = meet(t, k, n);
	double v[4][8][3];
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 8; j++) {
			const double ph = (22.5 + 45 * i) * deg, az = 45 * j * deg;
			v[i][j][0] = 3 * sin(ph) * cos(az);
			v[i][j][1] = 3 * sin(ph) * sin(az);
			v[i][j][2] = 3 * cos(ph);
		}
	n = 0;
	k[n++] = plane3(t, v[0][0], v[0][1], v[0][2], o);
	k[n++] = plane3(t, v[3][0], v[3][1], v[3][2], o);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 8; j++)
			k[n++] = plane3(t, v[i][j], v[i][(j + 1) % 8], v[i + 1][j], o);
	const vc_solid ball = moved(t, meet(t, k, n), 0, 0, 2);
	const vc_solid parts[3] = { box(t, -10, -10, -4, 10, 10, 4), hex, ball };
	vc_solid nut;
	assert_int_equal(vc_csg_n(t, VC_DIFFERENCE, parts, 3, &nut), VC_OK);
	assert_int_equal(vc_object(t, nut, VC_NO_MATERIAL), VC_OK);
	vc_info in;
	info_of(m, &in);
	assert_int_equal(in.cylinders + in.spheres + in.cones, 0);
	compare_built(m, t, 0, "nut");
	vc_scene_destroy(m);
	vc_scene_destroy(t);

	/* the count decides, whatever sets it: the pentagonal prism (sides at
	 * 72 j + 36 degrees, 1.5 cos 36 from the axis) when $fn asks for 5
	 * sides and when OpenSCAD's defaults ($fs 2 at r 1.5) make them */
	load_facets = VC_FACETS_AUTO;
	static const char *const pent[] = {
		"cylinder(h = 2, r1 = 1.5, r2 = 1.5, center = false, $fn = 5, "
		"$fa = 12, $fs = 2);",
		"cylinder(h = 2, r1 = 1.5, r2 = 1.5, center = false, $fn = 0, "
		"$fa = 12, $fs = 2);",
	};
	for (int p = 0; p < 2; p++) {
		m = osc(pent[p]);
		t = vc_scene_new();
		assert_non_null(t);
		n = 0;
		for (int j = 0; j < 5; j++) {
			const double nn[3] = { cos((72 * j + 36) * deg), sin((72 * j + 36) * deg), 0 };
			assert_int_equal(vc_halfspace(t, nn, 1.5 * cos(36 * deg), &k[n++]), VC_OK);
		}
		k[n++] = box(t, -2, -2, 0, 2, 2, 2);
		assert_int_equal(vc_object(t, meet(t, k, n), VC_NO_MATERIAL), VC_OK);
		compare_built(m, t, 0, pent[p]);
		vc_scene_destroy(m);
		vc_scene_destroy(t);
	}
	/* the threshold: 12 sides or fewer are planes, 13 or more the
	 * quadric, by $fn, $fa (360 / 30 = 12, 360 / 29 -> 13) or $fs
	 * (r 2: 2 pi 2 / 2 -> 7; r 5 at $fs 2.4: 13.09 -> 14) */
	static const struct { const char *text; int64_t quadrics; } th[] = {
		{ "cylinder(h = 2, r1 = 1.5, r2 = 1.5, $fn = 0, $fa = 12, $fs = 2);", 0 },
		{ "sphere(r = 1, $fn = 0, $fa = 12, $fs = 2);", 0 },
		{ "sphere(r = 2, $fn = 0, $fa = 12, $fs = 2);", 0 },
		{ "sphere(r = 5, $fn = 0, $fa = 12, $fs = 2.4);", 1 },
		{ "cylinder(h = 1, r = 5, $fn = 0, $fa = 12, $fs = 2);", 1 },
		{ "cylinder(h = 1, r = 50, $fn = 0, $fa = 30, $fs = 2);", 0 },
		{ "cylinder(h = 1, r = 50, $fn = 0, $fa = 29, $fs = 2);", 1 },
		{ "sphere(r = 1, $fn = 12, $fa = 12, $fs = 2);", 0 },
		{ "sphere(r = 1, $fn = 13, $fa = 12, $fs = 2);", 1 },
		{ "cylinder(h = 1, r = 1, $fn = 12.9, $fa = 12, $fs = 2);", 0 },
		/* Old_example004's sphere: the 30 sides of $fa's cap, set by no
		 * count of the model's, the true sphere */
		{ "sphere(r = 20, $fn = 0, $fa = 12, $fs = 2);", 1 },
	};
	for (size_t i = 0; i < sizeof th / sizeof th[0]; i++) {
		m = osc(th[i].text);
		info_of(m, &in);
		if (in.cylinders + in.spheres != th[i].quadrics)
			fail_msg("%s: %lld quadrics", th[i].text,
			         (long long)(in.cylinders + in.spheres));
		vc_scene_destroy(m);
	}
	/* a $fn that is not a number is OpenSCAD's $fa and $fs count (5
	 * sides at r 1), not 3 */
	vc_info ia, ib;
	m = osc("sphere(r = 1, $fn = -nan, $fa = 12, $fs = 2);");
	info_of(m, &ia);
	vc_scene_destroy(m);
	m = osc("sphere(r = 1, $fn = 5);");
	info_of(m, &ib);
	vc_scene_destroy(m);
	assert_int_equal(ia.planes, ib.planes);
	assert_int_equal(ia.primitives, ib.primitives);
	load_facets = VC_FACETS_EXACT;

	/* the true quadrics, forced or above 12 sides; OpenSCAD's polygons,
	 * forced */
	load_facets = VC_FACETS_EXACT;
	m = load("nut.csg");
	info_of(m, &in);
	assert_int_equal(in.cylinders, 1);
	assert_int_equal(in.spheres, 1);
	vc_scene_destroy(m);
	m = osc("cylinder(r = 1, h = 1, $fn = 13); sphere(1, $fa = 60);");
	info_of(m, &in);
	assert_int_equal(in.cylinders + in.spheres, 2);
	vc_scene_destroy(m);
	load_facets = VC_FACETS_OPENSCAD;
	/* r = 1: 5 fragments ($fs 2); a pyramid: 5 sides and the bounding
	 * box (6 planes), whose base is the pyramid's */
	m = osc("cylinder(r1 = 1, r2 = 0, h = 1);");
	load_facets = VC_FACETS_EXACT;
	info_of(m, &in);
	assert_int_equal(in.cones, 0);
	assert_int_equal(in.planes, 11);
	vc_scene_destroy(m);
}

/* extrude.scad: the L (two boxes), the tapered square (its sides through
 * the corners at the bottom and the halved corners at the top) minus
 * the hole (a cone of radii 2 and 1 sheared by the taper:
 * x += 5 f(z), f = 0.75 - z / 12), and the widening disc (a cone of
 * radii 3 and 4.5 sheared by x, y += 3 f(z), f = 1 + z / 8). */
static void test_extrude(void **state)
{
	(void)state;
	/* a polygon of no points is nothing (and reads no points array) */
	vc_scene_destroy(osc("linear_extrude(height = 1) polygon(points = []); cube(1);"));
	vc_scene *m = load_auto("extrude.csg"), *t = vc_scene_new();
	assert_non_null(t);
	vc_solid ell = op2(t, VC_UNION, box(t, 0, 0, 0, 10, 3, 5),
	                   box(t, 0, 0, 0, 3, 12, 5));
	assert_int_equal(vc_object(t, ell, VC_NO_MATERIAL), VC_OK);
	const double in[3] = { 2, 2, 0 };
	const double c[4][3] = { { 0, 0, -3 }, { 10, 0, -3 }, { 10, 10, -3 }, { 0, 10, -3 } };
	vc_solid k[6];
	for (int i = 0; i < 4; i++) {
		const double *a = c[i], *b = c[(i + 1) % 4];
		const double top[3] = { a[0] / 2, a[1] / 2, 3 };
		k[i] = plane3(t, a, b, top, in);
	}
	k[4] = box(t, -1, -1, -3, 11, 11, 3);
	const double shear[12] = { 1, 0, -5.0 / 12, 3.75, 0, 1, -5.0 / 12, 3.75,
	                           0, 0, 1, 0 };
	vc_solid hole, taper;
	assert_int_equal(vc_transform(t, round_z(t, -3, 3, 2, 1), shear, &hole), VC_OK);
	taper = op2(t, VC_DIFFERENCE, meet(t, k, 5), hole);
	assert_int_equal(vc_object(t, moved(t, taper, 15, 0, 0), VC_NO_MATERIAL), VC_OK);
	const double shear2[12] = { 1, 0, 3.0 / 8, 3, 0, 1, 3.0 / 8, 3, 0, 0, 1, 0 };
	vc_solid disc;
	assert_int_equal(vc_transform(t, round_z(t, 0, 4, 3, 4.5), shear2, &disc), VC_OK);
	assert_int_equal(vc_object(t, moved(t, disc, 0, 20, 0), VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "extrude");
	vc_scene_destroy(m);
	vc_scene_destroy(t);

	/* paths: a square with a square hole holding an island, filled
	 * even-odd; the island's box is framed too */
	m = osc("linear_extrude(height = 1) polygon(points = [[0, 0], [9, 0], "
	        "[9, 9], [0, 9], [2, 2], [7, 2], [7, 7], [2, 7], [4, 4], [5, 4], "
	        "[5, 5], [4, 5]], paths = [[0, 1, 2, 3], [4, 5, 6, 7], "
	        "[8, 9, 10, 11]]);");
	t = vc_scene_new();
	assert_non_null(t);
	assert_int_equal(vc_object(t, op2(t, VC_DIFFERENCE, box(t, 0, 0, 0, 9, 9, 1),
	                                  box(t, 2, 2, -1, 7, 7, 2)), VC_NO_MATERIAL),
	                 VC_OK);
	assert_int_equal(vc_object(t, box(t, 4, 4, 0, 5, 5, 1), VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "paths");
	vc_scene_destroy(m);
	vc_scene_destroy(t);

	/* 2D booleans: the intersection of two squares is the box of their
	 * overlap; a square less a square and united with a third is the
	 * boxes' */
	m = osc("linear_extrude(height = 2) intersection() { square(4); "
	        MOVE(2, 1, 0) "square(4); }\n"
	        MOVE(10, 0, 0) "linear_extrude(height = 1) union() { "
	        "difference() { square(4); square(2); } " MOVE(4, 0, 0)
	        "square([1, 4]); }");
	t = vc_scene_new();
	assert_non_null(t);
	assert_int_equal(vc_object(t, box(t, 2, 1, 0, 4, 4, 2), VC_NO_MATERIAL), VC_OK);
	vc_solid u = op2(t, VC_DIFFERENCE, box(t, 10, 0, 0, 15, 4, 1),
	                 box(t, 9, -1, -1, 12, 2, 2));
	assert_int_equal(vc_object(t, u, VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "2D booleans");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
}

/* revolve.scad: the bottle (cylinder, cone, cylinder, cylinder), the
 * stepped ring (a cylinder minus two), the quarter tube (a tube cut by
 * x >= 0 and y >= 0). */
static void test_revolve(void **state)
{
	(void)state;
	vc_scene *m = load_auto("revolve.csg"), *t = vc_scene_new();
	assert_non_null(t);
	vc_solid b[4] = { round_z(t, 0, 20, 10, 10), round_z(t, 20, 28, 10, 4),
	                  round_z(t, 28, 34, 4, 4), round_z(t, 34, 36, 5, 5) };
	vc_solid bottle, ring, tube, q[3];
	assert_int_equal(vc_csg_n(t, VC_UNION, b, 4, &bottle), VC_OK);
	assert_int_equal(vc_object(t, bottle, VC_NO_MATERIAL), VC_OK);
	vc_solid r[3] = { round_z(t, 0, 10, 10, 10), round_z(t, 2, 11, 8, 8),
	                  round_z(t, -1, 11, 5, 5) };
	assert_int_equal(vc_csg_n(t, VC_DIFFERENCE, r, 3, &ring), VC_OK);
	assert_int_equal(vc_object(t, moved(t, ring, 0, 30, 0), VC_NO_MATERIAL), VC_OK);
	tube = op2(t, VC_DIFFERENCE, round_z(t, 0, 3, 10, 10), round_z(t, -1, 4, 5, 5));
	const double nx[3] = { -1, 0, 0 }, ny[3] = { 0, -1, 0 };
	q[0] = tube;
	assert_int_equal(vc_halfspace(t, nx, 0, &q[1]), VC_OK);
	assert_int_equal(vc_halfspace(t, ny, 0, &q[2]), VC_OK);
	assert_int_equal(vc_object(t, moved(t, meet(t, q, 3), 30, 0, 0),
	                           VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "revolve");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	/* a torus: a circle's profile is OpenSCAD's polygon of it, here the
	 * diamond |x - 5| + |z| <= 1 ($fn = 4), its 48 fragments the true
	 * revolution: the two cones outside less the two inside */
	m = osc("rotate_extrude($fn = 48) " MOVE(5, 0, 0) "circle(1, $fn = 4);");
	t = vc_scene_new();
	assert_non_null(t);
	vc_solid o = op2(t, VC_UNION, round_z(t, 0, 1, 6, 5), round_z(t, -1, 0, 5, 6));
	vc_solid in = op2(t, VC_UNION, round_z(t, 0, 1, 4, 5), round_z(t, -1, 0, 5, 4));
	assert_int_equal(vc_object(t, op2(t, VC_DIFFERENCE, o, in), VC_NO_MATERIAL),
	                 VC_OK);
	compare_built(m, t, 2, "diamond torus");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
}

/* The warnings of a read, one line each. */
typedef struct warnings {
	char text[1024];
	int n;
} warnings;

static void collect(void *ctx, const char *file, int line, int col,
                    const char *message)
{
	warnings *w = ctx;
	size_t len = strlen(w->text);
	snprintf(w->text + len, sizeof w->text - len, "%s:%d:%d: %s\n", file, line,
	         col, message);
	w->n++;
}

static vc_scene *osc_warned(const char *text, int skip, warnings *w)
{
	vc_openscad_options oo;
	vc_openscad_options_default(&oo);
	oo.skip_unsupported = skip;
	oo.facets = VC_FACETS_EXACT;
	oo.warn = collect;
	oo.warn_ctx = w;
	memset(w, 0, sizeof *w);
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	vc_status st = vc_scene_parse_openscad_v2(s, text, strlen(text), "w.csg", &oo);
	if (st != VC_OK)
		fail_msg("%s: %s", text, vc_scene_error(s)->message);
	return s;
}

/* The prism over z0..z1 of the regular n-gon whose sides face azimuths
 * a0 + 360 j / n at distance d from the axis. */
static vc_solid ngon_prism(vc_scene *s, int n, double a0, double d, double z0,
                           double z1)
{
	vc_solid k[16];
	for (int j = 0; j < n; j++) {
		const double a = (a0 + 360.0 * j / n) * PI / 180;
		const double nn[3] = { cos(a), sin(a), 0 };
		assert_int_equal(vc_halfspace(s, nn, d, &k[j]), VC_OK);
	}
	k[n] = box(s, -2 * d, -2 * d, z0, 2 * d, 2 * d, z1);
	return meet(s, k, (size_t)n + 1);
}

/* The counts of quadrics of a model under a facets rule. */
static int64_t quadrics(const char *text, vc_facets facets)
{
	load_facets = facets;
	vc_scene *m = osc(text);
	load_facets = VC_FACETS_EXACT;
	vc_info in;
	info_of(m, &in);
	vc_scene_destroy(m);
	return in.cylinders + in.cones + in.spheres;
}

/* revolve_facets.scad: OpenSCAD revolves in fragments, its vertices at
 * 180 - 360 j / n for a whole turn (it begins on -x) and j angle / n
 * for a part of one: the ring of 5 is the pentagonal prism minus the
 * smaller one, sides facing 72 j at cos 36 of the radii 3 and 2; the
 * quarter of a profile at x <= 0 is the octagonal ring (sides facing
 * 22.5 + 45 j) where x <= 0 and y <= 0.  The facets rule counts the
 * revolution's fragments as a circle's of the profile's largest |x|. */
static void test_revolve_facets(void **state)
{
	(void)state;
	vc_scene *m = load_auto("revolve_facets.csg"), *t = vc_scene_new();
	assert_non_null(t);
	const double c36 = cos(36 * PI / 180), c22 = cos(22.5 * PI / 180);
	vc_solid ring5 = op2(t, VC_DIFFERENCE, ngon_prism(t, 5, 0, 3 * c36, 0, 2),
	                     ngon_prism(t, 5, 0, 2 * c36, -1, 3));
	assert_int_equal(vc_object(t, ring5, VC_NO_MATERIAL), VC_OK);
	vc_solid q[3];
	q[0] = op2(t, VC_DIFFERENCE, ngon_prism(t, 8, 22.5, 3 * c22, 0, 1),
	           ngon_prism(t, 8, 22.5, 2 * c22, -1, 2));
	const double px[3] = { 1, 0, 0 }, py[3] = { 0, 1, 0 };
	assert_int_equal(vc_halfspace(t, px, 0, &q[1]), VC_OK);
	assert_int_equal(vc_halfspace(t, py, 0, &q[2]), VC_OK);
	assert_int_equal(vc_object(t, moved(t, meet(t, q, 3), 0, 10, 0),
	                           VC_NO_MATERIAL), VC_OK);
	vc_info in;
	info_of(m, &in);
	assert_int_equal(in.cylinders + in.cones, 0);
	compare_built(m, t, 0, "revolve_facets");
	vc_scene_destroy(m);
	vc_scene_destroy(t);

	/* the rule, on the count of the whole profile, not of each piece;
	 * a part of a turn counted as the whole circle */
	static const struct { const char *text; vc_facets f; int64_t quadrics; } th[] = {
		/* 2 pi 3 / $fs 2 -> 10 fragments: planes */
		{ "rotate_extrude($fn = 0, $fa = 12, $fs = 2) "
		  "multmatrix([[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) "
		  "square(size = [1, 1]);", VC_FACETS_AUTO, 0 },
		/* the same piece with another reaching x = 5: 16 fragments,
		 * so both pieces round */
		{ "rotate_extrude($fn = 0, $fa = 12, $fs = 2) { "
		  "multmatrix([[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) "
		  "square(size = [1, 1]); "
		  "multmatrix([[1, 0, 0, 4], [0, 1, 0, 3], [0, 0, 1, 0], [0, 0, 0, 1]]) "
		  "square(size = [1, 1]); }", VC_FACETS_AUTO, 4 },
		{ "rotate_extrude($fn = 12) polygon(points = [[1, 0], [2, 0], [2, 1]]);",
		  VC_FACETS_AUTO, 0 },
		{ "rotate_extrude($fn = 13) polygon(points = [[1, 0], [2, 0], [2, 1]]);",
		  VC_FACETS_AUTO, 2 },
		{ "rotate_extrude($fn = 6) polygon(points = [[1, 0], [2, 0], [2, 1]]);",
		  VC_FACETS_EXACT, 2 },
		{ "rotate_extrude($fn = 100) polygon(points = [[1, 0], [2, 0], [2, 1]]);",
		  VC_FACETS_OPENSCAD, 0 },
		{ "rotate_extrude(angle = 30, $fn = 13) square(1);", VC_FACETS_AUTO, 1 },
		{ "rotate_extrude(angle = 30, $fn = 12) square(1);", VC_FACETS_AUTO, 0 },
	};
	for (size_t i = 0; i < sizeof th / sizeof th[0]; i++) {
		const int64_t got = quadrics(th[i].text, th[i].f);
		if (got != th[i].quadrics)
			fail_msg("%s: %lld quadrics", th[i].text, (long long)got);
	}

	/* the true revolution of a profile at x <= 0 is that of the mirrored
	 * one, whole or from -x on */
	static const char *const mirrored[][2] = {
		{ "rotate_extrude() polygon(points = [[-4, 0], [-2, 0], [-2, 1], [-3, 3]]);",
		  "rotate_extrude() polygon(points = [[4, 0], [3, 3], [2, 1], [2, 0]]);" },
		{ "rotate_extrude(angle = 60) polygon(points = [[-4, 0], [-2, 0], [-2, 1]]);",
		  "multmatrix([[-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) "
		  "rotate_extrude(angle = 60) polygon(points = [[4, 0], [2, 1], [2, 0]]);" },
	};
	for (size_t i = 0; i < sizeof mirrored / sizeof mirrored[0]; i++) {
		m = osc(mirrored[i][0]);
		t = osc(mirrored[i][1]);
		compare_rays_ids(m, t, 1e-9, 0, 0, mirrored[i][0]);
		vc_scene_destroy(m);
		vc_scene_destroy(t);
	}
	osc_err("rotate_extrude() polygon(points = [[-1, 0], [2, 0], [2, 1]]);",
	        VC_ERR_RANGE, 1, 18, "rotate_extrude: the profile must not cross "
	        "the axis (every x >= 0, or every x <= 0)");

	/* more fragments than vecino builds: refused by name */
	warnings w;
	vc_openscad_options oo;
	vc_openscad_options_default(&oo);
	oo.facets = VC_FACETS_OPENSCAD;
	oo.skip_unsupported = 1;
	oo.warn = collect;
	oo.warn_ctx = &w;
	memset(&w, 0, sizeof w);
	static const char big[] = "rotate_extrude($fn = 5000) square(1); cube(1);";
	m = vc_scene_new();
	assert_non_null(m);
	assert_int_equal(vc_scene_parse_openscad_v2(m, big, strlen(big), "w.csg", &oo),
	                 VC_OK);
	assert_string_equal(w.text, "w.csg:1:1: skipped unsupported OpenSCAD construct "
	                    "'rotate_extrude' in more "
	                    "than 1000 fragments\n");
	vc_scene_destroy(m);
}

/* --skip-unsupported: every construct left out is named at its place and
 * the rest renders; a singular matrix drops its solid with a warning;
 * render() is its children. */
static void test_skip(void **state)
{
	(void)state;
	warnings w;
	vc_info in;
	vc_scene *s = osc_warned("text(\"a\", direction = \"ttb\"); cube(1);\n"
	                         "resize(newsize = 1); difference() { sphere(2); "
	                         "text(\"b\", direction = \"btt\"); }", 1, &w);
	info_of(s, &in);
	assert_int_equal(in.objects, 2);
	assert_int_equal(in.spheres, 1);
	assert_string_equal(w.text,
	    "w.csg:1:1: skipped unsupported OpenSCAD construct 'text' with a "
	    "vertical direction\n"
	    "w.csg:2:1: skipped unsupported OpenSCAD construct 'resize'\n"
	    "w.csg:2:48: skipped unsupported OpenSCAD construct 'text' with a "
	    "vertical direction\n");
	vc_scene_destroy(s);

	s = osc_warned("multmatrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 0], "
	               "[0, 0, 0, 1]]) cube(1);\nsphere(1);", 0, &w);
	info_of(s, &in);
	assert_int_equal(in.primitives, 1);
	assert_int_equal(in.spheres, 1);
	assert_string_equal(w.text, "w.csg:1:1: multmatrix: the matrix is singular: "
	                    "its solid is flattened to nothing and left out\n");
	/* the refusal it turned into a warning leaves no error behind (the
	 * OpenSCAD fuzzer found the record still saying "singular") */
	assert_int_equal(vc_scene_error(s)->status, VC_OK);
	assert_string_equal(vc_scene_error(s)->message, "");
	vc_scene_destroy(s);
	/* OpenSCAD's preview still frames the flattened part (the box of
	 * x 10..14, y 0, z 0..4 with the cube's 0..2): its box carried flat,
	 * through the colour and the union above it too */
	s = osc_warned("union() { multmatrix([[1, 0, 0, 10], [0, 0, 0, 0], "
	               "[0, 0, 1, 0], [0, 0, 0, 1]]) color([1, 0, 0]) cube(4); }\n"
	               "cube(2);", 0, &w);
	info_of(s, &in);
	assert_int_equal(in.primitives, 1);
	assert_near(in.target[0], 7, 1e-12);
	assert_near(in.target[1], 1, 1e-12);
	assert_near(in.target[2], 2, 1e-12);
	vc_scene_destroy(s);

	/* 2D outside an extrusion: 1 thick about z = 0, as OpenSCAD's
	 * preview shows it; framed as that slab */
	s = osc_warned("multmatrix([[1, 0, 0, 5], [0, 1, 0, 0], [0, 0, 1, 0], "
	               "[0, 0, 0, 1]]) square(2);", 0, &w);
	vc_scene *t = vc_scene_new();
	assert_non_null(t);
	assert_int_equal(vc_object(t, box(t, 5, 0, -0.5, 7, 2, 0.5), VC_NO_MATERIAL),
	                 VC_OK);
	compare_built(s, t, 0, "flat square");
	info_of(s, &in);
	assert_near(in.target[0], 6, 1e-12);
	assert_near(in.target[2], 0, 1e-12);
	vc_scene_destroy(s);
	vc_scene_destroy(t);

	/* --look openscad: OpenSCAD's yellow and its green for the cut, on
	 * its background; a 2D difference cuts no face (OpenSCAD meshes the
	 * extrusion whole) */
	vc_openscad_options oo;
	vc_openscad_options_default(&oo);
	oo.look = VC_LOOK_OPENSCAD;
	const char *cut = "difference() { cube(2); sphere(1.2); }\n"
	                  "linear_extrude(height = 1) difference() { square(5); circle(1); }";
	s = vc_scene_new();
	assert_non_null(s);
	assert_int_equal(vc_scene_parse_openscad_v2(s, cut, strlen(cut), "l.csg", &oo),
	                 VC_OK);
	info_of(s, &in);
	assert_int_equal(in.materials, 2);
	buffers bl;
	render(s, &bl, 64, 48);
	/* the background, OpenSCAD's ffffe5, in linear light */
	assert_near(bl.fb.rgba[0], 1, 1e-6);
	assert_near(bl.fb.rgba[2], pow((0xe5 / 255.0 + 0.055) / 1.055, 2.4), 1e-6);
	buffers_free(&bl);
	vc_scene_destroy(s);
	/* seen from above, the bowl a sphere cuts in a cube's top shows the
	 * green (more green than red: 9dcb51), the rest the yellow (f9d72c);
	 * the disc cut from an extruded square shows none */
	static const struct { const char *text; int green; } bowl[] = {
		{ "multmatrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -1], [0, 0, 0, 1]]) "
		  "difference() { cube(2, center = true); "
		  "multmatrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, 0, 1]]) "
		  "sphere(0.8); }", 1 },
		{ "linear_extrude(height = 1) difference() { square(2, center = true); "
		  "circle(0.8); }", 0 },
	};
	for (size_t i = 0; i < sizeof bowl / sizeof bowl[0]; i++) {
		s = vc_scene_new();
		assert_non_null(s);
		assert_int_equal(vc_scene_parse_openscad_v2(s, bowl[i].text,
		                                            strlen(bowl[i].text),
		                                            "b.csg", &oo), VC_OK);
		const double eye[3] = { 0, 0, 10 }, at[3] = { 0, 0, 0 }, up[3] = { 0, 1, 0 };
		assert_int_equal(vc_set_camera(s, eye, at, up, 30), VC_OK);
		render(s, &bl, 64, 48);
		int green = 0, yellow = 0;
		for (int p = 0; p < 64 * 48; p++)
			if (bl.fb.id[p] >= 0) {
				green += bl.fb.rgba[4 * p + 1] > bl.fb.rgba[4 * p];
				yellow += bl.fb.rgba[4 * p] > bl.fb.rgba[4 * p + 1];
			}
		if (!(yellow > 100) || (green > 50) != bowl[i].green)
			fail_msg("cut colour %zu: %d green, %d yellow", i, green, yellow);
		buffers_free(&bl);
		vc_scene_destroy(s);
	}

	s = osc_warned("render(convexity = 2) difference() { cube(2); sphere(1); }",
	               0, &w);
	info_of(s, &in);
	assert_int_equal(in.primitives, 2);
	assert_int_equal(in.csg_nodes, 1);
	assert_int_equal(w.n, 0);
	vc_scene_destroy(s);
}

static vc_solid ball_at(vc_scene *s, double x, double y, double z, double r)
{
	const double c[3] = { x, y, z };
	vc_solid b;
	assert_int_equal(vc_sphere(s, c, r, &b), VC_OK);
	return b;
}

static vc_solid rod_of(vc_scene *s, const double a[3], const double b[3],
                       double ra, double rb)
{
	vc_solid r;
	assert_int_equal(ra == rb ? vc_cylinder(s, a, b, ra, &r)
	                          : vc_cone(s, a, b, ra, rb, &r), VC_OK);
	return r;
}

/* The box lo..hi grown by r, by hand: three boxes each grown along one
 * axis, a cylinder on each of the 12 edges, a ball on each corner. */
static vc_solid rounded_box(vc_scene *s, const double lo[3], const double hi[3],
                            double r)
{
	vc_solid k[3 + 12 + 8], out;
	size_t n = 0;
	for (int a = 0; a < 3; a++) {
		double l[3], h[3];
		for (int i = 0; i < 3; i++)
			l[i] = lo[i] - (i == a ? r : 0), h[i] = hi[i] + (i == a ? r : 0);
		assert_int_equal(vc_box(s, l, h, &k[n++]), VC_OK);
	}
	for (int c = 0; c < 8; c++) {
		const double p[3] = { c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1],
		                      c & 4 ? hi[2] : lo[2] };
		k[n++] = ball_at(s, p[0], p[1], p[2], r);
		for (int a = 0; a < 3; a++)
			if (!(c & (1 << a))) {
				double q[3] = { p[0], p[1], p[2] };
				q[a] = hi[a];
				k[n++] = rod_of(s, p, q, r, r);
			}
	}
	assert_int_equal(vc_csg_n(s, VC_UNION, k, n, &out), VC_OK);
	return out;
}

/* hull.scad: the rounded box, the capsule (the cone tangent to both
 * balls: it touches each r sin(a) along the axis from its centre, with
 * radius r cos(a), sin(a) = (r1 - r2) / d), the rounded plate and slab
 * (flat rounded boxes), and the hull of two cubes, whose 12 faces are
 * the cubes' 6 outer ones and 6 slanted ones, in their bounding box. */
static void test_hull(void **state)
{
	(void)state;
	vc_scene *m = load_auto("hull.csg"), *t = vc_scene_new();
	assert_non_null(t);
	const double lo[3] = { 0, 0, 0 }, hi[3] = { 20, 15, 10 };
	assert_int_equal(vc_object(t, rounded_box(t, lo, hi, 2), VC_NO_MATERIAL), VC_OK);
	const double c1[3] = { 0, 30, 0 }, c2[3] = { 20, 30, 5 };
	const double d = sqrt(20 * 20 + 5 * 5), sa = 1.5 / d, ca = sqrt(1 - sa * sa);
	double a[3], b[3];
	for (int i = 0; i < 3; i++) {
		a[i] = c1[i] + 3 * sa * (c2[i] - c1[i]) / d;
		b[i] = c2[i] + 1.5 * sa * (c2[i] - c1[i]) / d;
	}
	vc_solid cap[3] = { ball_at(t, 0, 30, 0, 3), ball_at(t, 20, 30, 5, 1.5),
	                    rod_of(t, a, b, 3 * ca, 1.5 * ca) }, capsule;
	assert_int_equal(vc_csg_n(t, VC_UNION, cap, 3, &capsule), VC_OK);
	assert_int_equal(vc_object(t, capsule, VC_NO_MATERIAL), VC_OK);
	/* a plate rounded in x and y only: the box grown by 2 in z too, cut
	 * to its height */
	const double plo[3] = { 0, -20, 0 }, phi[3] = { 10, -15, 3 };
	const double slo[3] = { 30, -20, 0 }, shi[3] = { 40, -14, 4 };
	assert_int_equal(vc_object(t, op2(t, VC_INTERSECTION, rounded_box(t, plo, phi, 2),
	                                  box(t, -5, -25, 0, 15, -10, 3)),
	                           VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_object(t, op2(t, VC_INTERSECTION, rounded_box(t, slo, shi, 2),
	                                  box(t, 25, -25, 0, 45, -10, 4)),
	                           VC_NO_MATERIAL), VC_OK);
	vc_info in;
	info_of(m, &in);
	compare_built(m, t, 0, "hull");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	m = osc("hull() { cube(5); multmatrix([[1, 0, 0, 5], [0, 1, 0, 5], "
	        "[0, 0, 1, 5], [0, 0, 0, 1]]) cube(3); }");
	info_of(m, &in);
	assert_int_equal(in.primitives, 12 + 1);  /* and the bounding box */
	assert_int_equal(in.planes, 12 + 6);
	vc_scene_destroy(m);
	/* the hull of two circles, extruded: two discs and the band between
	 * their outer tangents, which touch the circles where the normal is
	 * (-sin a, +-cos a), sin a = (r2 - r1) / d = 0.2 */
	m = osc("linear_extrude(height = 2) hull() { circle(1, $fn = 48); "
	        MOVE(5, 0, 0) "circle(2, $fn = 48); }");
	t = vc_scene_new();
	assert_non_null(t);
	const double tc = sqrt(0.96);
	const double nt[3] = { -0.2, tc, 0 }, nb[3] = { -0.2, -tc, 0 };
	const double nl[3] = { -1, 0, 0 }, nr[3] = { 1, 0, 0 };
	vc_solid band[5], pieces[3], stadium;
	assert_int_equal(vc_halfspace(t, nt, 1, &band[0]), VC_OK);
	assert_int_equal(vc_halfspace(t, nb, 1, &band[1]), VC_OK);
	assert_int_equal(vc_halfspace(t, nl, 0.2, &band[2]), VC_OK);
	assert_int_equal(vc_halfspace(t, nr, 4.6, &band[3]), VC_OK);
	band[4] = box(t, -1, -3, 0, 6, 3, 2);
	pieces[0] = meet(t, band, 5);
	pieces[1] = round_z(t, 0, 2, 1, 1);
	pieces[2] = moved(t, round_z(t, 0, 2, 2, 2), 5, 0, 0);
	assert_int_equal(vc_csg_n(t, VC_UNION, pieces, 3, &stadium), VC_OK);
	assert_int_equal(vc_object(t, stadium, VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "hull of two circles");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
}

/* The hull of n points (3 doubles each) the slow way: every plane
 * through three of them with none above, in a box around them. */
static vc_solid hull_by_triples(vc_scene *t, const double *p, int n)
{
	vc_solid *k = malloc((size_t)(n * n * n / 3 + 1) * sizeof *k);
	assert_non_null(k);
	double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
	for (int i = 0; i < n; i++)
		for (int c = 0; c < 3; c++)
			lo[c] = fmin(lo[c], p[3 * i + c] - 1), hi[c] = fmax(hi[c], p[3 * i + c] + 1);
	size_t nk = 0;
	k[nk++] = box(t, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
	for (int i = 0; i < n; i++)
	for (int j = i + 1; j < n; j++)
	for (int l = j + 1; l < n; l++) {
		const double *a = p + 3 * i, *b = p + 3 * j, *c = p + 3 * l;
		double u[3], v[3], nn[3];
		for (int e = 0; e < 3; e++)
			u[e] = b[e] - a[e], v[e] = c[e] - a[e];
		nn[0] = u[1] * v[2] - u[2] * v[1];
		nn[1] = u[2] * v[0] - u[0] * v[2];
		nn[2] = u[0] * v[1] - u[1] * v[0];
		const double len = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
		if (len < 1e-9)
			continue;
		for (int e = 0; e < 3; e++)
			nn[e] /= len;
		const double d = nn[0] * a[0] + nn[1] * a[1] + nn[2] * a[2];
		int above = 0, below = 0;
		for (int q = 0; q < n && !(above && below); q++) {
			const double h = nn[0] * p[3 * q] + nn[1] * p[3 * q + 1] + nn[2] * p[3 * q + 2] - d;
			above |= h > 1e-9, below |= h < -1e-9;
		}
		if (above && below)
			continue;
		const double sg = above ? -1 : 1, m[3] = { sg * nn[0], sg * nn[1], sg * nn[2] };
		assert_int_equal(vc_halfspace(t, m, sg * d, &k[nk++]), VC_OK);
	}
	vc_solid r = meet(t, k, nk);
	free(k);
	return r;
}

/* Hulls of many points, wrapped face by face: the minkowski sum of a box
 * and the 7-sided sphere(2) of OpenSCAD's defaults (4 rings of 7, 224
 * sums of vertices, more than the 200 the hull once took) and the hull
 * of 150 points, half of them on a sphere and half inside it, against
 * the same hulls found by trying every triple of points. */
static void test_hull_wrapped(void **state)
{
	(void)state;
	const double deg = PI / 180;
	static double p[224 * 3];
	int n = 0;
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 7; j++) {
			const double ph = (i + 0.5) * 180.0 / 4 * deg, az = 360.0 * j / 7 * deg;
			for (int c = 0; c < 8; c++, n++) {
				p[3 * n] = 2 * sin(ph) * cos(az) + (c & 1 ? 20 : 0);
				p[3 * n + 1] = 2 * sin(ph) * sin(az) + (c & 2 ? 15 : 0);
				p[3 * n + 2] = 2 * cos(ph) + (c & 4 ? 10 : 0);
			}
		}
	load_facets = VC_FACETS_AUTO;
	vc_scene *m = osc("minkowski() { cube([20, 15, 10]); sphere(r = 2, $fn = 0, "
	                  "$fa = 12, $fs = 2); }");
	load_facets = VC_FACETS_EXACT;
	vc_scene *t = vc_scene_new();
	assert_non_null(t);
	assert_int_equal(vc_object(t, hull_by_triples(t, p, n), VC_NO_MATERIAL), VC_OK);
	vc_info in;
	info_of(m, &in);
	assert_int_equal(in.spheres + in.cylinders, 0);
	compare_built(m, t, 0, "box + 7-sided ball");
	vc_scene_destroy(m);
	vc_scene_destroy(t);

	/* 150 points from a fixed generator, as text */
	char *text = malloc(150 * 80 + 100);
	assert_non_null(text);
	size_t len = (size_t)sprintf(text, "hull() { polyhedron(points = [");
	uint32_t x = 12345;
	for (n = 0; n < 150; n++) {
		double v[3];
		for (int c = 0; c < 3; c++) {
			x = x * 1103515245u + 12345u;
			v[c] = ((x >> 8) & 0xffff) / 32768.0 - 1;
		}
		const double r = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 1e-3;
		for (int c = 0; c < 3; c++)
			p[3 * n + c] = round((n & 1 ? 10 * v[c] / r : 7 * v[c]) * 1000) / 1000;
		len += (size_t)sprintf(text + len, "%s[%.3f, %.3f, %.3f]", n ? ", " : "",
		                       p[3 * n], p[3 * n + 1], p[3 * n + 2]);
	}
	sprintf(text + len, "], faces = [[0, 1, 2]]); }");
	m = osc(text);
	free(text);
	t = vc_scene_new();
	assert_non_null(t);
	assert_int_equal(vc_object(t, hull_by_triples(t, p, n), VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "150 points");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
}

/* tests/openscad/name read with its full path as the name, so that its
 * imports are found beside it. */
static vc_scene *load_beside(const char *name, const char *text, vc_status want,
                             const char *message)
{
	const char *root = getenv("VECINO_SRC");
	char path[1024];
	size_t len;
	snprintf(path, sizeof path, "%s/tests/openscad/%s", root ? root : ".", name);
	char *own = text ? NULL : read_model(name, &len);
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	const char *t = text ? text : own;
	vc_status st = vc_scene_parse_openscad(s, t, strlen(t), path);
	free(own);
	if (st != want || (message && strcmp(vc_scene_error(s)->message, message)))
		fail_msg("%s: status %d: %s", name, (int)st, vc_scene_error(s)->message);
	return s;
}

/* holed.stl's twin, h high: the box 0..10 x 0..10 x 0..h less the notch
 * of OpenSCAD's octagonal cylinder of radius 2 about the z axis (its
 * corners (2, 0), (1.41421, 1.41421), (0, 2), as the STL writes them). */
static vc_solid holed_twin(vc_scene *t, double h)
{
	const double q0[3] = { 2, 0, 0 }, q1[3] = { 1.41421, 1.41421, 0 };
	const double q2[3] = { 0, 2, 0 }, up0[3] = { 2, 0, 1 }, up1[3] = { 1.41421, 1.41421, 1 };
	const double o[3] = { 0, 0, 0 };
	vc_solid hole[3] = { plane3(t, q0, q1, up0, o), plane3(t, q1, q2, up1, o),
	                     box(t, -1, -1, -1, 3, 3, h + 1) };
	return op2(t, VC_DIFFERENCE, box(t, 0, 0, 0, 10, 10, h), meet(t, hole, 3));
}

#define L_POINTS "[[0, 0, 0], [4, 0, 0], [4, 1, 0], [1, 1, 0], [1, 3, 0], " \
	"[0, 3, 0], [0, 0, 2], [4, 0, 2], [4, 1, 2], [1, 1, 2], [1, 3, 2], [0, 3, 2]]"

/* A polyhedron of n x n unit squares of heights 5 to 8 (each split into
 * two triangles) over a flat bottom at 0, closed by its four sides: not
 * convex; the caller frees the text. */
static char *terrain(int n)
{
	size_t size = 64 * (size_t)(n + 1) * (size_t)(n + 1) * 8, len = 0;
	char *t = malloc(size);
	assert_non_null(t);
	len += (size_t)snprintf(t + len, size - len, "polyhedron(points = [");
	unsigned r = 12345;
	for (int b = 0; b < 2; b++)
		for (int i = 0; i <= n; i++)
			for (int j = 0; j <= n; j++) {
				r = r * 1103515245u + 12345u;
				len += (size_t)snprintf(t + len, size - len, "%s[%d, %d, %g]",
				                        b || i || j ? ", " : "", i, j,
				                        b ? 0.0 : 5 + (double)(r >> 16 & 1023) / 341);
			}
	len += (size_t)snprintf(t + len, size - len, "], faces = [");
	const int base = (n + 1) * (n + 1);
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++) {
			const int a = i * (n + 1) + j, b = a + n + 1, c = b + 1, d = a + 1;
			len += (size_t)snprintf(t + len, size - len, "%s[%d, %d, %d], [%d, %d, %d], "
			                        "[%d, %d, %d], [%d, %d, %d]", i || j ? ", " : "",
			                        a, c, b, a, d, c, base + a, base + b, base + c,
			                        base + a, base + c, base + d);
		}
	for (int k = 0; k < 4 * n; k++) {  /* the rim, once round */
		int p[2];
		for (int e = 0; e < 2; e++) {
			const int q = (k + e) % (4 * n);
			const int i = q < n ? q : q < 2 * n ? n : q < 3 * n ? 3 * n - q : 0;
			const int j = q < n ? 0 : q < 2 * n ? q - n : q < 3 * n ? n : 4 * n - q;
			p[e] = i * (n + 1) + j;
		}
		len += (size_t)snprintf(t + len, size - len, ", [%d, %d, %d, %d]", p[0],
		                        p[1], base + p[1], base + p[0]);
	}
	snprintf(t + len, size - len, "]);");
	return t;
}

/* mesh.scad: the pyramid (its base and four sides through the apex, in
 * its box), the box of the STL and the box of the OFF; the STL cube with
 * a hole is refused, and a DXF outline. */
static void test_mesh(void **state)
{
	(void)state;
	vc_scene *m = load_beside("mesh.csg", NULL, VC_OK, NULL), *t = vc_scene_new();
	assert_non_null(t);
	const double c[4][3] = { { 10, 0, 0 }, { 0, 10, 0 }, { -10, 0, 0 }, { 0, -10, 0 } };
	const double apex[3] = { 0, 0, 10 }, in[3] = { 0, 0, 1 };
	vc_solid k[5];
	for (int i = 0; i < 4; i++)
		k[i] = plane3(t, c[i], c[(i + 1) % 4], apex, in);
	k[4] = box(t, -10, -10, 0, 10, 10, 10);
	assert_int_equal(vc_object(t, meet(t, k, 5), VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_object(t, box(t, 20, 0, 0, 24, 3, 2), VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_object(t, box(t, 30, 0, 0, 34, 3, 2), VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "mesh");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	/* holed.stl, not convex: the cube 0..10 less OpenSCAD's octagonal
	 * cylinder of radius 2 about its z edge (corners (2, 0), (1.41421,
	 * 1.41421), (0, 2), as the STL writes them), imported by OpenSCAD's
	 * own export of a model importing it (holed.scad, holed.csg) */
	m = load_beside("holed.csg", NULL, VC_OK, NULL);
	t = vc_scene_new();
	assert_non_null(t);
	assert_int_equal(vc_object(t, holed_twin(t, 10), VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "holed.stl");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	/* an L-shaped prism as a polyhedron, faces wound as OpenSCAD winds
	 * them: two convex cells, against two boxes */
	m = osc("polyhedron(points = " L_POINTS ", faces = [[5, 4, 3, 2, 1, 0], [6, 7, 8, 9, "
	        "10, 11], [0, 1, 7, 6], [1, 2, 8, 7], [2, 3, 9, 8], [3, 4, 10, 9], "
	        "[4, 5, 11, 10], [5, 0, 6, 11]]);");
	t = vc_scene_new();
	assert_non_null(t);
	assert_int_equal(vc_object(t, op2(t, VC_UNION, box(t, 0, 0, 0, 4, 1, 2),
	                                  box(t, 0, 1, 0, 1, 3, 2)), VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "L polyhedron");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	/* a mesh too big for its cells is refused at once: a closed terrain
	 * of 50 x 50 squares of uneven heights */
	char *big = terrain(50);
	vc_scene_destroy(load_beside("big.csg", big, VC_ERR_SYNTAX,
	                             "unsupported OpenSCAD construct 'polyhedron' "
	                             "that would take more than 30000 half-spaces as "
	                             "convex cells"));
	free(big);
	big = terrain(6);  /* and a small one renders, as its columns */
	m = load_beside("big.csg", big, VC_OK, NULL);
	free(big);
	vc_info in6;
	info_of(m, &in6);
	assert_true(in6.primitives > 36);
	vc_scene_destroy(m);
	/* a convex polyhedron of many points, a prism of 400 sides: its faces'
	 * planes, against the 400 half-spaces of the sides by hand */
	{
		const int n = 400;
		size_t size = 64 * 1024, len = 0;
		char *txt = malloc(size);
		assert_non_null(txt);
		len += (size_t)snprintf(txt + len, size - len, "polyhedron(points = [");
		for (int z = 0; z < 2; z++)
			for (int j = 0; j < n; j++)
				len += (size_t)snprintf(txt + len, size - len, "%s[%.17g, %.17g, %d]",
				                        z || j ? ", " : "", cos(2 * PI * j / n),
				                        sin(2 * PI * j / n), z);
		len += (size_t)snprintf(txt + len, size - len, "], faces = [[");
		for (int j = n - 1; j >= 0; j--)
			len += (size_t)snprintf(txt + len, size - len, "%s%d", j < n - 1 ? ", " : "", j);
		len += (size_t)snprintf(txt + len, size - len, "], [");
		for (int j = 0; j < n; j++)
			len += (size_t)snprintf(txt + len, size - len, "%s%d", j ? ", " : "", n + j);
		len += (size_t)snprintf(txt + len, size - len, "]");
		for (int j = 0; j < n; j++)
			len += (size_t)snprintf(txt + len, size - len, ", [%d, %d, %d, %d]", j,
			                        (j + 1) % n, n + (j + 1) % n, n + j);
		snprintf(txt + len, size - len, "]);");
		m = osc(txt);
		free(txt);
		t = vc_scene_new();
		assert_non_null(t);
		vc_solid k[401];
		for (int j = 0; j < n; j++) {
			const double a = 2 * PI * (j + 0.5) / n;
			const double nn[3] = { cos(a), sin(a), 0 };
			assert_int_equal(vc_halfspace(t, nn, cos(PI / n), &k[j]), VC_OK);
		}
		k[n] = box(t, -1, -1, 0, 1, 1, 1);
		assert_int_equal(vc_object(t, meet(t, k, 401), VC_NO_MATERIAL), VC_OK);
		compare_built(m, t, 0, "400-gon prism");
		vc_scene_destroy(m);
		vc_scene_destroy(t);
	}
	/* the L with one face turned, and without one */
	vc_scene_destroy(load_beside("h.csg", "polyhedron(points = " L_POINTS ", "
	        "faces = [[5, 4, 3, 2, 1, 0], [6, 7, 8, 9, 10, 11], [6, 7, 1, 0], "
	        "[1, 2, 8, 7], [2, 3, 9, 8], [3, 4, 10, 9], [4, 5, 11, 10], "
	        "[5, 0, 6, 11]]);", VC_ERR_SYNTAX,
	        "unsupported OpenSCAD construct 'polyhedron' whose faces do not "
	        "wind alike (an edge both faces run the same way)"));
	vc_scene_destroy(load_beside("h.csg", "polyhedron(points = " L_POINTS ", "
	        "faces = [[5, 4, 3, 2, 1, 0], [6, 7, 8, 9, 10, 11], [0, 1, 7, 6], "
	        "[1, 2, 8, 7], [2, 3, 9, 8], [3, 4, 10, 9], [4, 5, 11, 10]]);",
	        VC_ERR_SYNTAX, "unsupported OpenSCAD construct 'polyhedron' that "
	        "is not closed (an edge of one face)"));
	vc_scene_destroy(load_beside("h.csg", "import(file = \"a.svg\");",
	                             VC_ERR_SYNTAX, "unsupported OpenSCAD construct "
	                             "'import' of a file other than STL, OFF or DXF "
	                             "(an SVG outline)"));
	vc_scene_destroy(load_beside("h.csg", "import(file = \"missing.stl\");",
	                             VC_ERR_IO, NULL));
}

/* render() is one mesh in OpenSCAD's preview, so what a difference
 * inside it subtracts does not come back into the frame when the
 * render() is itself subtracted (Old_example016): the frame is the
 * outer cube's, as for the cube alone. */
static void test_render_frame(void **state)
{
	(void)state;
	vc_scene *m = osc("difference() { cube(size = [65, 28, 28], center = true); "
	                  "render(convexity = 12) difference() { multmatrix([[1, 0, 0, "
	                  "0], [0, 1, 0, 0], [0, 0, 1, 7.5], [0, 0, 0, 1]]) cube(size = "
	                  "[60, 28, 14], center = true); cube(size = [8, 32, 32], center "
	                  "= true); } }");
	vc_scene *t = osc("cube(size = [65, 28, 28], center = true);");
	vc_info a, b;
	info_of(m, &a);
	info_of(t, &b);
	for (int i = 0; i < 3; i++) {
		assert_true(fabs(a.eye[i] - b.eye[i]) < 1e-9 * fabs(b.eye[i]) + 1e-12);
		assert_true(fabs(a.target[i] - b.target[i]) < 1e-12);
	}
	vc_scene_destroy(m);
	vc_scene_destroy(t);
}

/* An offset's frame is that of the shape it makes: shrunk, or with
 * mitred corners reaching past the grown box, as the same polygon
 * written out. */
static void test_offset_frame(void **state)
{
	(void)state;
	static const char *const pair[][2] = {
		{ "linear_extrude(height = 1) offset(delta = -1) square(size = [4, 4]);",
		  "linear_extrude(height = 1) polygon(points = [[1, 1], [3, 1], [3, 3], "
		  "[1, 3]]);" },
		{ "linear_extrude(height = 1) offset(delta = 1) polygon(points = [[0, 0], "
		  "[4, 0], [0, 4]]);",
		  "linear_extrude(height = 1) polygon(points = [[-1, -1], [6.414213562373095, "
		  "-1], [-1, 6.414213562373095]]);" },
		{ "linear_extrude(height = 1) offset(r = -1) circle(r = 3, $fn = 40);",
		  "linear_extrude(height = 1) circle(r = 2, $fn = 40);" },
	};
	for (size_t k = 0; k < sizeof pair / sizeof pair[0]; k++) {
		vc_scene *m = osc(pair[k][0]), *t = osc(pair[k][1]);
		vc_info a, b;
		info_of(m, &a);
		info_of(t, &b);
		for (int i = 0; i < 3; i++)
			if (!(fabs(a.eye[i] - b.eye[i]) < 1e-9 * fabs(b.eye[i]) + 1e-9
			      && fabs(a.target[i] - b.target[i]) < 1e-9))
				fail_msg("%s: eye %g target %g, polygon's %g %g", pair[k][0],
				         a.eye[i], a.target[i], b.eye[i], b.target[i]);
		vc_scene_destroy(m);
		vc_scene_destroy(t);
	}
}

/* offset(r) where the facets rule makes OpenSCAD's arcs polygons: the
 * corners of OpenSCAD's offset (Clipper's round joins), against the
 * polygons OpenSCAD 2021.01 exports for the same offsets (its DXF, 6
 * digits): r 1.75 at its defaults is 6 fragments, one step a square
 * corner (the count on its last bit: 1.5 steps); $fn 8 two; a triangle
 * at r 2 (7 fragments) as many as its corners turn.  With --facets
 * exact the corners are round: true discs (cylinders). */
static void test_offset_facets(void **state)
{
	(void)state;
	static const char *const pair[][2] = {
		{ "linear_extrude(height = 1) offset(r = 1.75, $fn = 0, $fa = 12, $fs = 2) "
		  "square(size = [4, 4]);",
		  "linear_extrude(height = 1) polygon(points = [[5.75, 0], [5.75, 4], "
		  "[4, 5.75], [0, 5.75], [-1.75, 4], [-1.75, 0], [0, -1.75], [4, -1.75]]);" },
		{ "linear_extrude(height = 1) offset(r = 1, $fn = 8) square(size = [4, 4]);",
		  "linear_extrude(height = 1) polygon(points = [[4.70711, -0.707108], [5, 0], "
		  "[5, 4], [4.70711, 4.70711], [4, 5], [0, 5], [-0.707108, 4.70711], [-1, 4], "
		  "[-1, 0], [-0.707108, -0.707108], [0, -1], [4, -1]]);" },
		{ "linear_extrude(height = 1) offset(r = 2, $fn = 0, $fa = 12, $fs = 2) "
		  "polygon(points = [[0, 0], [8, 0], [2, 5]]);",
		  "linear_extrude(height = 1) polygon(points = [[9.56366, -1.24698], "
		  "[9.94986, 0.445038], [9.28036, 1.53644], [3.28036, 6.53644], "
		  "[1.59706, 6.95898], [0.143051, 5.74278], [-1.85695, 0.742783], "
		  "[-1.73853, -0.988708], [0, -2], [8, -2]]);" },
	};
	for (size_t k = 0; k < sizeof pair / sizeof pair[0]; k++) {
		load_facets = VC_FACETS_AUTO;
		vc_scene *m = osc(pair[k][0]), *t = osc(pair[k][1]);
		load_facets = VC_FACETS_EXACT;
		vc_info in;
		info_of(m, &in);
		assert_int_equal(in.cylinders, 0);
		/* the exported points' 6 digits: depths within 1e-5, a pixel on
		 * an edge may go either way */
		compare_rays_ids(m, t, 1e-5, 2, 0, pair[k][0]);
		vc_scene_destroy(m);
		vc_scene_destroy(t);
		m = osc(pair[k][0]);
		info_of(m, &in);
		assert_true(in.cylinders > 0);
		vc_scene_destroy(m);
	}
}

/* offset() of shapes that are not one convex polygon or circle: the
 * outline of the union of the children, offset as OpenSCAD's Clipper
 * does it (round joins in its steps, mitres, square cuts; shrinking
 * takes the strips away).  Each against the polygon OpenSCAD 2021.01
 * exports as DXF for the same 2D shape, text among them (its LINE
 * entities chained into paths, filled even-odd); the facets rule does
 * not change them. */
static void test_offset_outline(void **state)
{
	(void)state;
	static const char *const pair[][2] = {
		/* offset(r = 1) polygon([[0,0],[10,0],[10,3],[3,3],[3,8],[0,8]]); */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { offset(r = 1, $fn = 0, $fa = 12, $fs"
		  " = 2) { polygon(points = [[0, 0], [10, 0], [10, 3], [3, 3], [3, 8], "
		  "[0, 8]], paths = undef, convexity = 1); } }",
		  "linear_extrude(height = 1) polygon(points = [[11, 0], [11, 3], [10, "
		  "4], [4, 4], [4, 8], [3, 9], [0, 9], [-1, 8], [-1, 0], [0, -1], [10, "
		  "-1]], paths = [[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]]);" },
		/* offset(r = 1, $fn = 16) polygon([[0,0],[10,0],[10,3],[3,3],[3,8],[0,8]]); */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { offset(r = 1, $fn = 16, $fa = 12, "
		  "$fs = 2) { polygon(points = [[0, 0], [10, 0], [10, 3], [3, 3], [3, 8],"
		  " [0, 8]], paths = undef, convexity = 1); } }",
		  "linear_extrude(height = 1) polygon(points = [[10.3827, -0.923874], "
		  "[10.7071, -0.707108], [10.9239, -0.38269], [11, 0], [11, 3], [10.9239,"
		  " 3.38269], [10.7071, 3.70711], [10.3827, 3.92387], [10, 4], [4, 4], "
		  "[4, 8], [3.92387, 8.38269], [3.70711, 8.70711], [3.38269, 8.92387], "
		  "[3, 9], [0, 9], [-0.38269, 8.92387], [-0.707108, 8.70711], [-0.923874,"
		  " 8.38269], [-1, 8], [-1, 0], [-0.923874, -0.38269], [-0.707108, "
		  "-0.707108], [-0.38269, -0.923874], [0, -1], [10, -1]], paths = [[0, 1,"
		  " 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, "
		  "21, 22, 23, 24, 25]]);" },
		/* offset(delta = 1) polygon([[0,0],[10,0],[10,3],[3,3],[3,8],[0,8]]); */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { offset(delta = 1, chamfer = false, "
		  "$fn = 0, $fa = 12, $fs = 2) { polygon(points = [[0, 0], [10, 0], [10, "
		  "3], [3, 3], [3, 8], [0, 8]], paths = undef, convexity = 1); } }",
		  "linear_extrude(height = 1) polygon(points = [[11, 4], [4, 4], [4, 9], "
		  "[-1, 9], [-1, -1], [11, -1]], paths = [[0, 1, 2, 3, 4, 5]]);" },
		/* offset(delta = 1, chamfer = true) polygon([[0,0],[10,0],[10,3],[3,3],[3,8],[0,8]]); */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { offset(delta = 1, chamfer = true, "
		  "$fn = 0, $fa = 12, $fs = 2) { polygon(points = [[0, 0], [10, 0], [10, "
		  "3], [3, 3], [3, 8], [0, 8]], paths = undef, convexity = 1); } }",
		  "linear_extrude(height = 1) polygon(points = [[11, -0.414215], [11, "
		  "3.41422], [10.4142, 4], [4, 4], [4, 8.41422], [3.41422, 9], "
		  "[-0.414215, 9], [-1, 8.41422], [-1, -0.414215], [-0.414215, -1], "
		  "[10.4142, -1]], paths = [[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]]);" },
		/* offset(r = -1, $fn = 12) polygon([[0,0],[10,0],[10,3],[3,3],[3,8],[0,8]]); */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { offset(r = -1, $fn = 12, $fa = 12, "
		  "$fs = 2) { polygon(points = [[0, 0], [10, 0], [10, 3], [3, 3], [3, 8],"
		  " [0, 8]], paths = undef, convexity = 1); } }",
		  "linear_extrude(height = 1) polygon(points = [[9, 2], [3, 2], [2.5, "
		  "2.13397], [2.13397, 2.5], [2, 3], [2, 7], [1, 7], [1, 1], [9, 1]], "
		  "paths = [[0, 1, 2, 3, 4, 5, 6, 7, 8]]);" },
		/* offset(delta = -0.5) difference() { square(10); translate([3,3]) square(4); } */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { offset(delta = -0.5, chamfer = "
		  "false, $fn = 0, $fa = 12, $fs = 2) { difference() { square(size = [10,"
		  " 10], center = false); multmatrix([[1, 0, 0, 3], [0, 1, 0, 3], [0, 0, "
		  "1, 0], [0, 0, 0, 1]]) { square(size = [4, 4], center = false); } } } }",
		  "linear_extrude(height = 1) polygon(points = [[9.5, 9.5], [0.5, 9.5], "
		  "[0.5, 0.5], [9.5, 0.5], [2.5, 2.5], [2.5, 7.5], [7.5, 7.5], [7.5, "
		  "2.5]], paths = [[0, 1, 2, 3], [4, 5, 6, 7]]);" },
		/* offset(r = 1.5, $fn = 16) difference() { square(10); translate([3,3]) square(4); } */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { offset(r = 1.5, $fn = 16, $fa = 12, "
		  "$fs = 2) { difference() { square(size = [10, 10], center = false); "
		  "multmatrix([[1, 0, 0, 3], [0, 1, 0, 3], [0, 0, 1, 0], [0, 0, 0, 1]]) {"
		  " square(size = [4, 4], center = false); } } } }",
		  "linear_extrude(height = 1) polygon(points = [[10.574, -1.38582], "
		  "[11.0607, -1.06065], [11.3858, -0.57402], [11.5, 0], [11.5, 10], "
		  "[11.3858, 10.574], [11.0607, 11.0607], [10.574, 11.3858], [10, 11.5], "
		  "[0, 11.5], [-0.57402, 11.3858], [-1.06065, 11.0607], [-1.38582, "
		  "10.574], [-1.5, 10], [-1.5, 0], [-1.38582, -0.57402], [-1.06065, "
		  "-1.06065], [-0.57402, -1.38582], [0, -1.5], [10, -1.5], [4.5, 4.5], "
		  "[4.5, 5.5], [5.5, 5.5], [5.5, 4.5]], paths = [[0, 1, 2, 3, 4, 5, 6, 7,"
		  " 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19], [20, 21, 22, 23]]);" },
		/* offset(r = 1.2) { square([4,10]); translate([6,0]) square([4,10]); } */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { offset(r = 1.2, $fn = 0, $fa = 12, "
		  "$fs = 2) { square(size = [4, 10], center = false); multmatrix([[1, 0, "
		  "0, 6], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) { square(size = [4, "
		  "10], center = false); } } }",
		  "linear_extrude(height = 1) polygon(points = [[5, -0.199997], [6, "
		  "-1.2], [10, -1.2], [11.2, 0], [11.2, 10], [10, 11.2], [6, 11.2], [5, "
		  "10.2], [4, 11.2], [0, 11.2], [-1.2, 10], [-1.2, 0], [0, -1.2], [4, "
		  "-1.2]], paths = [[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13]]);" },
		/* offset(r = -1.2, $fn = 20) union() { square([4,10]); translate([3.9,4]) square([4,2]); translate([7.8,0]) square([4,10]); } */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { offset(r = -1.2, $fn = 20, $fa = 12,"
		  " $fs = 2) { union() { square(size = [4, 10], center = false); "
		  "multmatrix([[1, 0, 0, 3.9], [0, 1, 0, 4], [0, 0, 1, 0], [0, 0, 0, 1]])"
		  " { square(size = [4, 2], center = false); } multmatrix([[1, 0, 0, "
		  "7.8], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) { square(size = [4, "
		  "10], center = false); } } } }",
		  "linear_extrude(height = 1) polygon(points = [[10.6, 8.8], [8.99998, "
		  "8.8], [8.99998, 6], [8.94125, 5.62918], [8.77081, 5.29466], [8.50533, "
		  "5.02917], [8.44806, 5], [8.50533, 4.97083], [8.77081, 4.70534], "
		  "[8.94125, 4.37082], [8.99998, 4], [8.99998, 1.2], [10.6, 1.2], [2.8, "
		  "4], [2.85873, 4.37082], [3.02917, 4.70534], [3.29466, 4.97083], "
		  "[3.35193, 5], [3.29466, 5.02917], [3.02917, 5.29466], [2.85873, "
		  "5.62918], [2.8, 6], [2.8, 8.8], [1.2, 8.8], [1.2, 1.2], [2.8, 1.2]], "
		  "paths = [[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12], [13, 14, 15, 16, "
		  "17, 18, 19, 20, 21, 22, 23, 24, 25]]);" },
		/* offset(r = -1) offset(delta = 1) polygon([[0,0],[10,0],[10,3],[3,3],[3,8],[0,8]]); */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { offset(r = -1, $fn = 0, $fa = 12, "
		  "$fs = 2) { offset(delta = 1, chamfer = false, $fn = 0, $fa = 12, $fs ="
		  " 2) { polygon(points = [[0, 0], [10, 0], [10, 3], [3, 3], [3, 8], [0, "
		  "8]], paths = undef, convexity = 1); } } }",
		  "linear_extrude(height = 1) polygon(points = [[10, 3], [4, 3], [3, 4], "
		  "[3, 8], [0, 8], [0, 0], [10, 0]], paths = [[0, 1, 2, 3, 4, 5, 6]]);" },
		/* offset(r = 0.7, $fn = 8) polygon([for (i=[0:9]) (i%2 ? 2 : 5) * [cos(36*i), sin(36*i)]]); */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { offset(r = 0.7, $fn = 8, $fa = 12, "
		  "$fs = 2) { polygon(points = [[5, 0], [1.61803, 1.17557], [1.54508, "
		  "4.75528], [-0.618034, 1.90211], [-4.04508, 2.93893], [-2, 0], "
		  "[-4.04508, -2.93893], [-0.618034, -1.90211], [1.54508, -4.75528], "
		  "[1.61803, -1.17557]], paths = undef, convexity = 1); } }",
		  "linear_extrude(height = 1) polygon(points = [[1.96797, -5.3131], "
		  "[2.24493, -4.76955], [2.30797, -1.67683], [5.22983, -0.661194], "
		  "[5.63005, -0.305023], [5.66119, 0.229828], [5.22983, 0.661194], "
		  "[2.30797, 1.67683], [2.24493, 4.76955], [2.02986, 5.26024], [1.53081, "
		  "5.45514], [0.987259, 5.17818], [-0.881561, 2.71317], [-3.84238, "
		  "3.60893], [-4.3755, 3.55602], [-4.71509, 3.14162], [-4.61966, "
		  "2.53909], [-2.85281, 0], [-4.61966, -2.53909], [-4.73409, -3.06248], "
		  "[-4.4449, -3.5135], [-3.84238, -3.60893], [-0.881561, -2.71317], "
		  "[0.987259, -5.17818], [1.44968, -5.44875]], paths = [[0, 1, 2, 3, 4, "
		  "5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23,"
		  " 24]]);" },
		/* offset(delta = 2, chamfer = true) intersection() { circle(6, $fn = 7); rotate(10) square(8, center = true); } */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { offset(delta = 2, chamfer = true, "
		  "$fn = 0, $fa = 12, $fs = 2) { intersection() { circle($fn = 7, $fa = "
		  "12, $fs = 2, r = 6); multmatrix([[0.984808, -0.173648, 0, 0], "
		  "[0.173648, 0.984808, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) { square(size"
		  " = [8, 8], center = true); } } } }",
		  "linear_extrude(height = 1) polygon(points = [[5.24202, -5.16824], "
		  "[6.01175, -4.58519], [6.51947, -3.53079], [6.60536, -2.90829], "
		  "[5.07039, 5.79695], [3.71317, 6.74728], [-5.18661, 5.17801], "
		  "[-5.64355, 4.97182], [-6.30632, 4.44324], [-6.69484, 3.41573], "
		  "[-5.21378, -4.98381], [-4.84038, -5.61232], [-3.83983, -6.4102], "
		  "[-3.00581, -6.62256]], paths = [[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11,"
		  " 12, 13]]);" },
		/* offset(r = 0.3, $fn = 8) text("Ao", size = 5, font = "DejaVu Sans"); */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { offset(r = 0.3, $fn = 8, $fa = 12, "
		  "$fs = 2) { text(text = \"Ao\", size = 5, spacing = 1, font = \"DejaVu "
		  "Sans\", direction = \"ltr\", language = \"en\", script = \"Latn\", halign = "
		  "\"left\", valign = \"baseline\", $fn = 8, $fa = 12, $fs = 2); } }",
		  "linear_extrude(height = 1) polygon(points = [[0.988571, -0.212128], "
		  "[1.05916, -0.100357], [1.44945, 0.999191], [3.30759, 0.999191], "
		  "[3.69788, -0.100357], [3.85164, -0.270874], [3.98059, -0.300003], "
		  "[4.69264, -0.300003], [4.90477, -0.212128], [4.97298, 0.106842], "
		  "[3.04367, 5.16924], [2.88602, 5.33617], [2.76334, 5.3624], [1.98689, "
		  "5.3624], [1.77477, 5.27452], [1.70662, 5.16939], [-0.226028, "
		  "0.106995], [-0.219589, -0.122528], [0.054245, -0.300003], [0.776443, "
		  "-0.300003], [1.8748, 2.16879], [2.37395, 3.52217], [2.87491, 2.16879],"
		  " [6.6998, -0.394318], [7.42624, -0.261673], [7.54782, -0.209885], "
		  "[8.09964, 0.188065], [8.1868, 0.286392], [8.5352, 0.917435], [8.56969,"
		  " 1.02097], [8.68584, 1.85292], [8.68585, 1.93578], [8.5697, 2.76981], "
		  "[8.53516, 2.8735], [8.18675, 3.50412], [8.09929, 3.60263], [7.54747, "
		  "3.99934], [7.42607, 4.0509], [6.69963, 4.18314], [6.59233, 4.18317], "
		  "[5.8638, 4.05093], [5.74217, 3.99928], [5.19077, 3.60257], [5.10315, "
		  "3.50371], [4.75604, 2.87309], [4.72171, 2.76964], [4.60602, 1.93561], "
		  "[4.60603, 1.85307], [4.72173, 1.02112], [4.756, 0.917847], [5.1031, "
		  "0.286804], [5.1904, 0.188126], [5.74181, -0.209824], [5.86363, "
		  "-0.261703], [6.59216, -0.394348], [6.33203, 0.803894], [6.09503, "
		  "1.00653], [5.92558, 1.36845], [5.86304, 1.89426], [5.92592, 2.41992], "
		  "[6.09641, 2.78192], [6.3342, 2.98497], [6.64543, 3.05284], [6.9539, "
		  "2.98462], [7.19164, 2.77934], [7.36259, 2.41571], [7.42538, 1.89433], "
		  "[7.36258, 1.371], [7.19179, 1.00804], [6.95436, 0.803909], [6.64543, "
		  "0.735886]], paths = [[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, "
		  "14, 15, 16, 17, 18, 19], [20, 21, 22], [23, 24, 25, 26, 27, 28, 29, "
		  "30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, "
		  "47, 48, 49, 50, 51, 52, 53, 54], [55, 56, 57, 58, 59, 60, 61, 62, 63, "
		  "64, 65, 66, 67, 68, 69, 70]]);" },
		/* a convex sliver's mitre, 50 times delta past its tip (its clip
		 * box once cut it short) */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { offset(delta = 1, chamfer = false, "
		  "$fn = 0, $fa = 12, $fs = 2) { polygon(points = [[0, 0], [10, 0.2], [0,"
		  " 0.4]], paths = undef, convexity = 1); } }",
		  "linear_extrude(height = 1) polygon(points = [[60.0108, 0.199997], [-1,"
		  " 1.4202], [-1, -1.0202]], paths = [[0, 1, 2]]);" },
		/* a square offset under an uneven scale: its corners round in its
		 * own frame, elliptical after the scale */
		{ "linear_extrude(height = 1, center = false, convexity = 1, scale = [1, "
		  "1], $fn = 0, $fa = 12, $fs = 2) { multmatrix([[3, 0, 0, 0], [0, 1, 0, "
		  "0], [0, 0, 1, 0], [0, 0, 0, 1]]) { offset(r = 1, $fn = 12, $fa = 12, "
		  "$fs = 2) { square(size = [4, 4], center = false); } } }",
		  "linear_extrude(height = 1) polygon(points = [[13.5, -0.866028], "
		  "[14.5981, -0.5], [15, 0], [15, 4], [14.5981, 4.5], [13.5, 4.86603], "
		  "[12, 5], [0, 5], [-1.5, 4.86603], [-2.59808, 4.5], [-3, 4], [-3, 0], "
		  "[-2.59808, -0.5], [-1.5, -0.866028], [0, -1], [12, -1]], paths = [[0, "
		  "1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]]);" },
	};
	for (size_t k = 0; k < sizeof pair / sizeof pair[0]; k++)
		for (int f = 0; f < 2; f++) {
			load_facets = f ? VC_FACETS_EXACT : VC_FACETS_AUTO;
			vc_scene *m = osc(pair[k][0]);
			load_facets = VC_FACETS_EXACT;
			vc_scene *t = osc(pair[k][1]);
			/* the exported points' 6 digits */
			compare_rays_ids(m, t, 1e-5, 2, 0, pair[k][0]);
			vc_scene_destroy(m);
			vc_scene_destroy(t);
		}
}

/* minkowski() of two boxes (a box), and of a convex solid and an
 * upright round cylinder: the solid swept along the axis, grown by the disc.  A box and a cylinder
 * of radius 5 (16 fragments: round) is the rounded plate, two boxes and
 * four cylinders at its corners; a pyramid's slanted edges sweep
 * sheared cylinders: against the same sum with OpenSCAD's 60-sided
 * cylinder (the hull of every sum of vertices), within its sides'
 * 0.14% of the radius. */
static void test_minkowski_cylinder(void **state)
{
	(void)state;
	/* two boxes: the box of the sums of their corners */
	vc_scene *bm = osc("minkowski() { cube(size = [2, 3, 4]); "
	                   MOVE(1, 0, 0) "cube(size = [1, 0.5, 2], center = true); }");
	vc_scene *bt = vc_scene_new();
	assert_non_null(bt);
	assert_int_equal(vc_object(bt, box(bt, 0.5, -0.25, -1, 3.5, 3.25, 5),
	                           VC_NO_MATERIAL), VC_OK);
	compare_built(bm, bt, 0, "minkowski of two boxes");
	vc_scene_destroy(bm);
	vc_scene_destroy(bt);
	load_facets = VC_FACETS_AUTO;
	vc_scene *m = osc("minkowski() { cube(size = [10, 6, 2]); "
	                  "cylinder(h = 1, r1 = 5, r2 = 5, center = false, $fn = 0, "
	                  "$fa = 12, $fs = 2); }");
	load_facets = VC_FACETS_EXACT;
	vc_scene *t = vc_scene_new();
	assert_non_null(t);
	vc_solid k[6] = { box(t, 0, -5, 0, 10, 11, 3), box(t, -5, 0, 0, 15, 6, 3),
	                  moved(t, round_z(t, 0, 3, 5, 5), 0, 0, 0),
	                  moved(t, round_z(t, 0, 3, 5, 5), 10, 0, 0),
	                  moved(t, round_z(t, 0, 3, 5, 5), 0, 6, 0),
	                  moved(t, round_z(t, 0, 3, 5, 5), 10, 6, 0) };
	vc_solid plate;
	assert_int_equal(vc_csg_n(t, VC_UNION, k, 6, &plate), VC_OK);
	assert_int_equal(vc_object(t, plate, VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "rounded plate");
	vc_scene_destroy(m);
	vc_scene_destroy(t);

	static const char pyramid[] =
		"minkowski() { polyhedron(points = [[0, 0, 0], [8, 0, 0], [0, 8, 0], "
		"[2, 2, 6]], faces = [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]]); "
		"cylinder(h = 1, r1 = 4, r2 = 4, center = false, $fn = 60); }";
	load_facets = VC_FACETS_EXACT;
	m = osc(pyramid);
	load_facets = VC_FACETS_OPENSCAD;
	t = osc(pyramid);
	load_facets = VC_FACETS_EXACT;
	vc_info in;
	info_of(m, &in);
	assert_true(in.cylinders >= 3);  /* the slanted edges, at least */
	compare_rays_ids(m, t, 2e-3, 40, 0, "pyramid + cylinder");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
}

/* projection() of meshes: the section (cut) and the shadow of
 * holed.stl, the cube less a notch along its z edge, both the square
 * less the notch; the shadow of the L polyhedron; a cube's section.
 * Extruded 1 high, against boxes and planes. */
static void test_projection(void **state)
{
	(void)state;
	static const char *const holed[2] = {
		"linear_extrude(height = 1) projection(cut = true) multmatrix([[1, 0, 0, "
		"0], [0, 1, 0, 0], [0, 0, 1, -5], [0, 0, 0, 1]]) import(file = \"holed.stl\");",
		"linear_extrude(height = 1) projection() import(file = \"holed.stl\");"
	};
	for (int k = 0; k < 2; k++) {
		vc_scene *m = load_beside("p.csg", holed[k], VC_OK, NULL), *t = vc_scene_new();
		assert_non_null(t);
		assert_int_equal(vc_object(t, holed_twin(t, 1), VC_NO_MATERIAL), VC_OK);
		compare_built(m, t, 0, k ? "shadow" : "section");
		vc_scene_destroy(m);
		vc_scene_destroy(t);
	}
	/* the L prism's shadow, turned on its side first: its side faces
	 * look up, and their union is the 4 x 2 and 1 x 2 rectangles */
	vc_scene *m = osc("linear_extrude(height = 1) projection() multmatrix([[1, 0, "
	                  "0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]]) "
	                  "polyhedron(points = " L_POINTS ", faces = [[5, 4, 3, 2, 1, "
	                  "0], [6, 7, 8, 9, 10, 11], [0, 1, 7, 6], [1, 2, 8, 7], [2, 3, "
	                  "9, 8], [3, 4, 10, 9], [4, 5, 11, 10], [5, 0, 6, 11]]);");
	vc_scene *t = vc_scene_new();
	assert_non_null(t);
	assert_int_equal(vc_object(t, box(t, 0, -2, 0, 4, 0, 1), VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "L shadow");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	/* a cube cut through its middle */
	m = osc("linear_extrude(height = 1) projection(cut = true) multmatrix([[1, 0, "
	        "0, 0], [0, 1, 0, 0], [0, 0, 1, -1], [0, 0, 0, 1]]) cube([4, 3, 2]);");
	t = vc_scene_new();
	assert_non_null(t);
	assert_int_equal(vc_object(t, box(t, 0, 0, 0, 4, 3, 1), VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "cube section");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	vc_scene_destroy(load_beside("p.csg", "projection() sphere(1);", VC_ERR_SYNTAX,
	                             "unsupported OpenSCAD construct 'projection' of a "
	                             "construct other than meshes, cubes, unions and "
	                             "moves"));
}

/* surface(): flat.dat, heights 2 on a 3 x 3 grid, centred: the box
 * from the bottom at 0 (the least of 0 and 2 - 1) to 2; bump.dat, a
 * height of 3 in the middle of zeros, cut at 1.5: the octagon through
 * the middles of the edges to the top and two thirds of the way to the
 * cells' centres (at 3 / 4), as OpenSCAD's DXF export of it has it. */
static void test_surface(void **state)
{
	(void)state;
	vc_scene *m = load_beside("s.csg", "surface(file = \"flat.dat\", center = true);",
	                          VC_OK, NULL);
	vc_scene *t = vc_scene_new();
	assert_non_null(t);
	assert_int_equal(vc_object(t, box(t, -1, -1, 0, 1, 1, 2), VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "flat surface");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	m = load_beside("s.csg", "linear_extrude(height = 1) projection(cut = true) "
	                "multmatrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -1.5], [0, 0, "
	                "0, 1]]) surface(file = \"bump.dat\");", VC_OK, NULL);
	t = osc("linear_extrude(height = 1) polygon(points = [[0.5, 1], "
	        "[0.66666666666666663, 0.66666666666666663], [1, 0.5], "
	        "[1.3333333333333333, 0.66666666666666663], [1.5, 1], "
	        "[1.3333333333333333, 1.3333333333333333], [1, 1.5], "
	        "[0.66666666666666663, 1.3333333333333333]]);");
	compare_rays_ids(m, t, 1e-9, 0, 0, "bump section");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	/* the bump as a solid: not convex, its cells */
	m = load_beside("s.csg", "surface(file = \"bump.dat\");", VC_OK, NULL);
	vc_info in;
	info_of(m, &in);
	assert_true(in.primitives > 4);
	vc_scene_destroy(m);
	vc_scene_destroy(load_beside("s.csg", "surface(file = \"text.csg\");",
	                             VC_ERR_SYNTAX, "surface: 'text.csg' holds no grid "
	                             "of heights 2 x 2 or more"));
}

/* text.scad: text() of DejaVu Sans, regular and bold, with curves
 * (16 fragments: 3 pieces a curve), holes (e, o, 8, B), alignments,
 * spacing, kerning and a ligature, against OpenSCAD's own polygons of
 * the same text (text.dxf, its DXF export of text2d.scad), extruded
 * alike: the same points to the DXF's 6 digits. */
static void test_text(void **state)
{
	(void)state;
	vc_scene *m = load_beside("text.csg", NULL, VC_OK, NULL);
	vc_scene *t = load_beside("t.csg", "linear_extrude(height = 2) "
	                          "import(file = \"text.dxf\");", VC_OK, NULL);
	compare_rays_ids(m, t, 1e-6, 0, 0, "text");
	vc_info a, b;
	info_of(m, &a);
	info_of(t, &b);
	for (int i = 0; i < 3; i++)  /* the same frame, to the DXF's digits */
		assert_true(fabs(a.target[i] - b.target[i]) < 1e-4);
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	/* no glyphs, no solid; a vertical direction is refused */
	vc_scene_destroy(load_beside("t.csg", "linear_extrude(height = 1) "
	                             "text(text = \"\"); cube(1);", VC_OK, NULL));
	vc_scene_destroy(load_beside("t.csg", "linear_extrude(height = 1) "
	                             "text(text = \"ab\", direction = \"ttb\");",
	                             VC_ERR_SYNTAX, "unsupported OpenSCAD construct "
	                             "'text' with a vertical direction"));
	vc_scene_destroy(load_beside("t.csg", "text(text = 3);", VC_ERR_SYNTAX,
	                             "text: 'text' must be a string near '3'"));
	vc_scene_destroy(load_beside("t.csg", "text(text = \"oo\", $fn = 1e9);",
	                             VC_ERR_LIMIT, "text: more than 32768 points "
	                             "(each curve in 32768 pieces)"));
}

/* dxf.scad: outline.dxf's layer L, an L missing its last side (closed by
 * the import), and layer sq, a square of sides running either way. */
static void test_dxf(void **state)
{
	(void)state;
	vc_scene *m = load_beside("dxf.csg", NULL, VC_OK, NULL), *t = vc_scene_new();
	assert_non_null(t);
	assert_int_equal(vc_object(t, op2(t, VC_UNION, box(t, 0, 0, 0, 10, 3, 2),
	                                  box(t, 0, 0, 0, 3, 12, 2)), VC_NO_MATERIAL),
	                 VC_OK);
	assert_int_equal(vc_object(t, box(t, 20, 0, 0, 24, 4, 1), VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "dxf");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	/* blocks.dxf: the block sq, the square (1, 1)..(2, 2), inserted as
	 * it is and at (5, 0) scaled by 2 and turned by 90 degrees, which
	 * OpenSCAD (its DXF export of the import) makes (1, 2)..(3, 4): the
	 * block's base point is not subtracted */
	m = load_beside("b.csg", "linear_extrude(height = 1) "
	                "import(file = \"blocks.dxf\");", VC_OK, NULL);
	t = vc_scene_new();
	assert_non_null(t);
	assert_int_equal(vc_object(t, op2(t, VC_UNION, box(t, 1, 1, 0, 2, 2, 1),
	                                  box(t, 1, 2, 0, 3, 4, 1)), VC_NO_MATERIAL),
	                 VC_OK);
	compare_built(m, t, 0, "dxf blocks");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
}

/* Each pair of arguments (put into fmt's %s) makes as many primitives and
 * CSG nodes: the same slices. */
static void same_counts(const char *fmt, const char *const (*same)[2], size_t n)
{
	for (size_t i = 0; i < n; i++) {
		vc_info in[2];
		for (int k = 0; k < 2; k++) {
			char text[256];
			snprintf(text, sizeof text, fmt, same[i][k]);
			vc_scene *m = osc(text);
			info_of(m, &in[k]);
			vc_scene_destroy(m);
		}
		if (in[0].primitives != in[1].primitives || in[0].csg_nodes != in[1].csg_nodes)
			fail_msg("%s: %lld primitives, %s: %lld", same[i][0],
			         (long long)in[0].primitives, same[i][1],
			         (long long)in[1].primitives);
	}
}

/* twist, by slices: a square turned 90 degrees clockwise in 4 slices is
 * 4 hulls, each its box and the 8 planes through a side of one end and
 * the other end's farthest corner; the vertical ray through a corner of
 * the bottom square meets the bottom cap (the first slice holds it), and
 * the framed box is that of the slices' corners, whose widest turn is 45
 * degrees (half the diagonal, 5 sqrt 2, about the centre). */
static void test_twist(void **state)
{
	(void)state;
	vc_scene *m = osc("linear_extrude(height = 8, center = true, twist = 90, "
	                  "slices = 4) square(10, center = true);");
	vc_info in;
	info_of(m, &in);
	assert_int_equal(in.primitives, 4 * (1 + 8));
	assert_int_equal(in.csg_nodes, 4 * 8 + 3);
	assert_near(in.target[0], 0, 1e-12);
	assert_near(in.target[2], 0, 1e-12);
	vc_scene_destroy(m);
	m = osc("linear_extrude(height = 8, twist = 90, slices = 4) "
	        "square(10, center = true);");
	csg_scratch w;
	memset(&w, 0, sizeof w);
	assert_int_equal(csg_scratch_init(m, &w), VC_OK);
	info_of(m, &in);
	const double o[3] = { 4.9, 4.9, -10 }, d[3] = { 0, 0, 1 };
	csg_hit h;
	assert_true(csg_first_hit(m, &w, o, d, in.tolerance, INFINITY, &h));
	assert_near(h.t, 10, 1e-9);
	const double o2[3] = { 0, 0, 20 }, d2[3] = { 0, 0, -1 };
	assert_true(csg_first_hit(m, &w, o2, d2, in.tolerance, INFINITY, &h));
	assert_near(h.t, 12, 1e-9);
	csg_scratch_free(m, &w);
	vc_scene_destroy(m);
	/* OpenSCAD's count of slices: |twist| / 360 $fn, $fn not rounded
	 * (4.5: 5 slices, not 4); one per 120 degrees at least; |twist| /
	 * $fa without $fn */
	static const char *const same[][2] = {
		{ "twist = 360, $fn = 4.5", "twist = 360, slices = 5" },
		{ "twist = 360, $fn = 1", "twist = 360, slices = 3" },
		{ "twist = 90, $fn = 0, $fa = 12, $fs = 2", "twist = 90, slices = 8" },
	};
	same_counts("linear_extrude(height = 8, %s) square(10, center = true);",
	            same, sizeof same / sizeof same[0]);
	m = osc("linear_extrude(height = 8, twist = 360, slices = 4) square(10, center = true);");
	info_of(m, &in);
	assert_int_equal(in.primitives, 4 * (1 + 8));
	vc_scene_destroy(m);
	/* slices given are OpenSCAD's, even one for a whole turn: its top is
	 * its bottom, and the slice the straight prism */
	m = osc("linear_extrude(height = 8, twist = 360, slices = 1) square(10);");
	vc_scene *t = vc_scene_new();
	assert_non_null(t);
	assert_int_equal(vc_object(t, box(t, 0, 0, 0, 10, 10, 8), VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "one slice for a whole turn");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	/* twist.scad: sides that fold inwards (one near the axis, the L's
	 * pocket, a hole's), against OpenSCAD's own mesh of it (twist.stl);
	 * the slices' hulls alone differ in depth there */
	m = load_beside("twist.csg", NULL, VC_OK, NULL);
	t = load_beside("t.csg", "import(file = \"twist.stl\");", VC_OK,
	                          NULL);
	compare_rays_ids(m, t, 1e-5, 2, 0, "twist folds");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	/* a 2D union twisted: from its outline, as OpenSCAD meshes it
	 * (twist_bool.stl) */
	m = load_beside("twist_bool.csg", NULL, VC_OK, NULL);
	t = load_beside("t.csg", "import(file = \"twist_bool.stl\");", VC_OK,
	                NULL);
	compare_rays_ids(m, t, 1e-5, 2, 0, "twisted union");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
}

/* linear_extrude scaled unevenly in x and y: built in slices as OpenSCAD
 * meshes it, each slice the hull of its ends less the folds of its
 * sides.  scale.scad, scale_fan.scad and scale_bool.scad against
 * OpenSCAD's own meshes of them (their .stl); a
 * box scaled [2, 0.5] against its four planes by hand; OpenSCAD's slice
 * count ($fn, else the diagonal of the farthest move over $fs); a round
 * circle is OpenSCAD's polygon there; a projection is refused by name. */
static void test_scale(void **state)
{
	(void)state;
	vc_scene *m = load_beside("scale.csg", NULL, VC_OK, NULL);
	vc_scene *t = load_beside("t.csg", "import(file = \"scale.stl\");", VC_OK,
	                          NULL);
	compare_rays_ids(m, t, 1e-5, 2, 0, "scaled unevenly");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	/* the frustum of a 4 x 6 box, 10 high, its top 8 x 3 */
	m = osc("linear_extrude(height = 10, scale = [2, 0.5]) square([4, 6], "
	        "center = true);");
	t = vc_scene_new();
	assert_non_null(t);
	const double pl[6][4] = { { 1, 0, -0.2, 2 }, { -1, 0, -0.2, 2 },
	                          { 0, 1, 0.15, 3 }, { 0, -1, 0.15, 3 },
	                          { 0, 0, 1, 10 }, { 0, 0, -1, 0 } };
	vc_solid k[6], f;
	for (int i = 0; i < 6; i++) {
		const double l = sqrt(pl[i][0] * pl[i][0] + pl[i][1] * pl[i][1]
		                      + pl[i][2] * pl[i][2]);
		const double n[3] = { pl[i][0] / l, pl[i][1] / l, pl[i][2] / l };
		assert_int_equal(vc_halfspace(t, n, pl[i][3] / l, &k[i]), VC_OK);
	}
	assert_int_equal(vc_csg_n(t, VC_INTERSECTION, k, 6, &f), VC_OK);
	assert_int_equal(vc_object(t, f, VC_NO_MATERIAL), VC_OK);
	compare_built(m, t, 0, "box scaled [2, 0.5]");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	/* the counts: ceil(sqrt(4^2 + 0.5^2 + 10^2) / 2) = 6 for the triangle,
	 * $fn, one for no move at all (the 2^-20 of OpenSCAD's grid) */
	static const char *const same[][2] = {
		{ "scale = [2, 0.5]", "scale = [2, 0.5], slices = 6" },
		{ "scale = [2, 0.5], $fn = 7", "scale = [2, 0.5], slices = 7" },
		{ "scale = [2, 0.5], $fs = 1", "scale = [2, 0.5], slices = 11" },
	};
	same_counts("linear_extrude(height = 10, %s) polygon([[0, 0], [4, 1], "
	            "[1, 3]]);", same, sizeof same / sizeof same[0]);
	vc_info in;
	load_facets = VC_FACETS_AUTO;
	m = osc("linear_extrude(height = 10, scale = [2, 1]) circle(5);");
	load_facets = VC_FACETS_EXACT;
	info_of(m, &in);
	assert_int_equal(in.cylinders + in.cones, 0);
	vc_scene_destroy(m);
	/* against OpenSCAD's meshes: a slice whose quads do not bound its
	 * hull (a fan of wedges), a 2D difference (its outline's crossings) */
	static const char *const mesh[][2] = {
		{ "scale_fan.csg", "import(file = \"scale_fan.stl\");" },
		{ "scale_bool.csg", "import(file = \"scale_bool.stl\");" },
	};
	for (size_t i = 0; i < sizeof mesh / sizeof mesh[0]; i++) {
		m = load_beside(mesh[i][0], NULL, VC_OK, NULL);
		t = load_beside("t.csg", mesh[i][1], VC_OK, NULL);
		compare_rays_ids(m, t, 1e-5, 2, 0, mesh[i][0]);
		vc_scene_destroy(m);
		vc_scene_destroy(t);
	}
	osc_err("linear_extrude(height = 3, scale = [1, 2]) projection() cube(1);",
	        VC_ERR_SYNTAX, 1, 1, "unsupported OpenSCAD construct "
	        "'linear_extrude' scaled unevenly, of an import or a projection");
}

/* Rays straight down on a grid of step h over x0..x1, y0..y1 from z =
 * 100, offset from round numbers so that few graze a side: both scenes
 * hit or miss alike (but on at most maxdiff rays, where a mesh's rounded
 * corners move a side), at depths within 1e-6; extrusions seen from above
 * are their 2D regions. */
static void compare_down(vc_scene *a, vc_scene *b, const double box[4], double h,
                         int maxdiff, const char *what)
{
	vc_info in[2];
	csg_scratch w[2];
	scratch_pair(a, b, in, w);
	int hits = 0, misses = 0, diff = 0;
	const double d[3] = { 0, 0, -1 };
	for (double y = box[1] + 0.0123; y < box[3]; y += h)
		for (double x = box[0] + 0.0071; x < box[2]; x += h) {
			const double o[3] = { x, y, 100 };
			csg_hit ha, hb;
			bool fa = csg_first_hit(a, &w[0], o, d, in[0].tolerance, INFINITY, &ha);
			bool fb = csg_first_hit(b, &w[1], o, d, in[1].tolerance, INFINITY, &hb);
			if (fa != fb) {
				if (++diff > maxdiff)
					fail_msg("%s: at %g %g: hit %d vs %d", what, x, y, fa, fb);
				continue;
			}
			hits += fa, misses += !fa;
			if (fa && !(fabs(ha.t - hb.t) <= 1e-6))
				fail_msg("%s: at %g %g: depth %.17g vs %.17g", what, x, y, ha.t, hb.t);
		}
	if (hits < 100 || misses < 100)
		fail_msg("%s: %d hits and %d misses", what, hits, misses);
	csg_scratch_free(a, &w[0]);
	csg_scratch_free(b, &w[1]);
}

/* polygon() paths that cross: filled even-odd, as OpenSCAD fills them
 * before anything else sees them, offset() too.  cross.scad (a
 * pentagram offset both ways, two crossing paths offset, a zigzag
 * closed across itself offset three times) against OpenSCAD's own mesh
 * of it (cross.stl), from above and through the default view; the fills
 * alone (which touch themselves where the paths cross, so OpenSCAD has
 * no mesh of them) against their pieces: a bowtie's two triangles, a
 * pentagram's star less its middle, two crossing paths' difference. */
static void test_cross(void **state)
{
	(void)state;
	vc_scene *m = load_beside("cross.csg", NULL, VC_OK, NULL);
	vc_scene *t = load_beside("t.csg", "import(file = \"cross.stl\");", VC_OK,
	                          NULL);
	const double box[4] = { -4, -5, 30, 16 };
	compare_down(m, t, box, 0.1, 8, "crossing paths offset");
	compare_rays_ids(m, t, 1e-5, 2, 0, "crossing paths offset");
	vc_scene_destroy(m);
	vc_scene_destroy(t);
	/* the pentagram's points and the corners of its middle */
	char star[600], pieces[1600], text[2400];
	const double pi = 3.14159265358979323846, ri = 3 * cos(0.4 * pi) / cos(0.2 * pi);
	int at = snprintf(star, sizeof star, "polygon([");
	int bt = snprintf(pieces, sizeof pieces, "difference() { polygon([");
	for (int i = 0; i < 5; i++) {
		const double a = (90 + 144 * i) * pi / 180, b = (90 + 72 * i) * pi / 180;
		const double c = (126 + 72 * i) * pi / 180;
		at += snprintf(star + at, sizeof star - (size_t)at, "%s[%.17g, %.17g]",
		               i ? ", " : "", 3 * cos(a), 3 * sin(a));
		bt += snprintf(pieces + bt, sizeof pieces - (size_t)bt,
		               "%s[%.17g, %.17g], [%.17g, %.17g]", i ? ", " : "",
		               3 * cos(b), 3 * sin(b), ri * cos(c), ri * sin(c));
	}
	snprintf(star + at, sizeof star - (size_t)at, "]);");
	bt += snprintf(pieces + bt, sizeof pieces - (size_t)bt, "]); polygon([");
	for (int i = 0; i < 5; i++) {
		const double c = (126 + 72 * i) * pi / 180;
		bt += snprintf(pieces + bt, sizeof pieces - (size_t)bt, "%s[%.17g, %.17g]",
		               i ? ", " : "", ri * cos(c), ri * sin(c));
	}
	snprintf(pieces + bt, sizeof pieces - (size_t)bt, "]); }");
	const char *const fills[][2] = {
		{ "polygon([[0, 0], [4, 4], [4, 0], [0, 4]]);",
		  "polygon([[0, 0], [2, 2], [0, 4]]); polygon([[4, 4], [2, 2], [4, 0]]);" },
		{ "polygon(points = [[0, 0], [3, 0], [3, 3], [0, 3], [1, 1], [5, 1], "
		  "[5, 2], [1, 2]], paths = [[0, 1, 2, 3], [4, 5, 6, 7]]);",
		  "difference() { square(3); " MOVE(1, 1, 0) "square([2, 1]); } "
		  MOVE(3, 1, 0) "square([2, 1]);" },
		{ star, pieces },
	};
	static const double boxes[][4] = { { -1, -1, 5, 5 }, { -1, -1, 6, 4 },
	                                   { -4, -4, 4, 4 } };
	for (size_t i = 0; i < sizeof fills / sizeof fills[0]; i++) {
		snprintf(text, sizeof text, "linear_extrude(height = 2) { %s }", fills[i][0]);
		m = osc(text);
		snprintf(text, sizeof text, "linear_extrude(height = 2) { %s }", fills[i][1]);
		t = osc(text);
		compare_down(m, t, boxes[i], 0.05, 2, fills[i][0]);
		vc_scene_destroy(m);
		vc_scene_destroy(t);
	}
}

/* What --light and --background do to an OpenSCAD model (vecino(1);
 * the command line calls vc_add_light() and vc_set_background() on the
 * parsed model, src/cli/load.c): a model has no lights and is lit from
 * the eye, so a sphere seen from above is as bright on its left as on
 * its right; a light added far to the +x side replaces the eye's, so
 * the right is lit and the left gets the ambient light only, darker
 * than the eye's light left it; a red light lights the right red; the
 * background is the colour given, over the look's too. */
static void test_light(void **state)
{
	(void)state;
	const double eye[3] = { 0, 0, 10 }, at[3] = { 0, 0, 0 }, up[3] = { 0, 1, 0 };
	const double lpos[3] = { 100, 0, 10 }, white[3] = { 1, 1, 1 }, red[3] = { 1, 0, 0 };
	const double bg[3] = { 0.2, 0.4, 0.6 };
	float rgb[3][2][3];  /* by lighting (eye, white, red): left, right */
	for (int k = 0; k < 3; k++) {
		vc_scene *s = osc("sphere(1);");
		assert_int_equal(vc_set_camera(s, eye, at, up, 30), VC_OK);
		if (k > 0)
			assert_int_equal(vc_add_light(s, lpos, k == 1 ? white : red), VC_OK);
		buffers b;
		render(s, &b, 64, 48);
		for (int side = 0; side < 2; side++) {
			const int p = 24 * 64 + (side ? 37 : 26);
			assert_true(b.fb.id[p] >= 0);
			for (int c = 0; c < 3; c++)
				rgb[k][side][c] = b.fb.rgba[4 * p + c];
		}
		buffers_free(&b);
		vc_scene_destroy(s);
	}
	/* the eye's light: both sides alike, and lit */
	for (int c = 0; c < 3; c++)
		assert_near(rgb[0][0][c], rgb[0][1][c], 1e-5);
	/* the light at +x: the right lit, the left darker than under the eye */
	if (!(rgb[1][1][1] > 2 * rgb[1][0][1]) || !(rgb[1][0][1] < 0.8 * rgb[0][0][1])
	    || !(rgb[1][0][1] > 0))
		fail_msg("--light: left %g right %g, under the eye's %g", rgb[1][0][1],
		         rgb[1][1][1], rgb[0][0][1]);
	/* a red one: the right red, the left as under the white one */
	if (!(rgb[2][1][0] > rgb[2][1][1] + 0.1) || fabs(rgb[2][1][0] - rgb[1][1][0]) > 1e-5)
		fail_msg("--light red: right %g %g %g", rgb[2][1][0], rgb[2][1][1], rgb[2][1][2]);
	for (int c = 0; c < 3; c++)
		assert_near(rgb[2][0][c], rgb[1][0][c], 1e-5);
	/* --background, with the default look and over OpenSCAD's */
	for (int look = 0; look < 2; look++) {
		vc_openscad_options oo;
		vc_openscad_options_default(&oo);
		oo.look = look ? VC_LOOK_OPENSCAD : VC_LOOK_VECINO;
		vc_scene *s = vc_scene_new();
		assert_non_null(s);
		assert_int_equal(vc_scene_parse_openscad_v2(s, "sphere(1);", 10, "b.csg", &oo),
		                 VC_OK);
		assert_int_equal(vc_set_background(s, bg), VC_OK);
		buffers b;
		render(s, &b, 64, 48);
		assert_true(b.fb.id[0] < 0 && b.fb.id[24 * 64 + 32] >= 0);
		for (int c = 0; c < 3; c++)
			assert_near(b.fb.rgba[c], bg[c], 1e-6);
		assert_false(fabs(b.fb.rgba[4 * (24 * 64 + 32)] - bg[0]) < 1e-3
		             && fabs(b.fb.rgba[4 * (24 * 64 + 32) + 2] - bg[2]) < 1e-3);
		buffers_free(&b);
		vc_scene_destroy(s);
	}
}

/* --floor (vc_openscad_options' floor): the half-space below z, of its
 * own colour, under a rounded box whose bottom face it shares (the box's
 * grey has no material, the floor's is blue) and under one it does not
 * touch; the camera frames the model alone, as without a floor. */
static void test_floor(void **state)
{
	(void)state;
	static const char model[] =
	    "minkowski() {\n cube(size = [2, 2, 1], center = false);\n"
	    " sphere(r = 1, $fn = 48);\n}\n";
	const double z[2] = { -1, -1.5 };
	double o0[3], d0[3];
	for (int k = 0; k < 3; k++) {
		vc_openscad_options oo;
		vc_openscad_options_default(&oo);
		oo.has_floor = k > 0;
		oo.floor[0] = k > 0 ? z[k - 1] : 0;
		oo.floor[1] = 0.2;
		oo.floor[2] = 0.3;
		oo.floor[3] = 0.9;
		vc_scene *s = vc_scene_new();
		assert_non_null(s);
		assert_int_equal(vc_scene_parse_openscad_v2(s, model, sizeof model - 1,
		                                            "floor.csg", &oo), VC_OK);
		buffers b;
		render(s, &b, 64, 48);
		double o[3], d[3];
		assert_int_equal(vc_pixel_ray(s, 32, 24, o, d), VC_OK);
		if (k == 0) {
			memcpy(o0, o, sizeof o);
			memcpy(d0, d, sizeof d);
		}
		assert_memory_equal(o, o0, sizeof o);
		assert_memory_equal(d, d0, sizeof d);
		/* the model in the middle grey, the corners floor or background */
		const float *mid = &b.fb.rgba[4 * (24 * 64 + 32)];
		assert_true(b.fb.id[24 * 64 + 32] >= 0);
		assert_near(mid[0], mid[2], 1e-6);
		long blue = 0;
		for (int y = 40; y < 48; y++)
			for (int x = 0; x < 64; x += 63) {
				int i = y * 64 + x;
				const float *c = &b.fb.rgba[4 * i];
				if (k == 0) {
					assert_true(b.fb.id[i] < 0);
					continue;
				}
				if (!(b.fb.id[i] >= 0 && c[2] > 2 * c[0] && c[2] > c[1]))
					fail_msg("floor at %g: pixel (%d, %d) id %d is %g %g %g, "
					         "not the floor's blue", z[k - 1], x, y,
					         (int)b.fb.id[i], c[0], c[1], c[2]);
				blue++;
			}
		assert_true(k == 0 || blue == 16);
		buffers_free(&b);
		vc_scene_destroy(s);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_counts),
		cmocka_unit_test(test_floor),
		cmocka_unit_test(test_twin_primitives),
		cmocka_unit_test(test_twin_csg),
		cmocka_unit_test(test_twin_modifiers),
		cmocka_unit_test(test_twin_root),
		cmocka_unit_test(test_twin_empty),
		cmocka_unit_test(test_twin_transforms),
		cmocka_unit_test(test_camera),
		cmocka_unit_test(test_colors),
		cmocka_unit_test(test_forms),
		cmocka_unit_test(test_file_entry),
		cmocka_unit_test(test_alloc_failures),
		cmocka_unit_test(test_limits),
		cmocka_unit_test(test_background_failure),
		cmocka_unit_test(test_vector_depth),
		cmocka_unit_test(test_multmatrix_conditioning),
		cmocka_unit_test(test_errors),
		cmocka_unit_test(test_facets),
		cmocka_unit_test(test_revolve_facets),
		cmocka_unit_test(test_offset_facets),
		cmocka_unit_test(test_offset_outline),
		cmocka_unit_test(test_minkowski_cylinder),
		cmocka_unit_test(test_extrude),
		cmocka_unit_test(test_revolve),
		cmocka_unit_test(test_skip),
		cmocka_unit_test(test_hull),
		cmocka_unit_test(test_hull_wrapped),
		cmocka_unit_test(test_offset_frame),
		cmocka_unit_test(test_mesh),
		cmocka_unit_test(test_dxf),
		cmocka_unit_test(test_text),
		cmocka_unit_test(test_render_frame),
		cmocka_unit_test(test_projection),
		cmocka_unit_test(test_surface),
		cmocka_unit_test(test_twist),
		cmocka_unit_test(test_scale),
		cmocka_unit_test(test_cross),
		cmocka_unit_test(test_light),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
