/*
 * test_exact.c - the default schedule (exact doubling) against 000 on
 * every scene of scenes/ and scenes/paper/: the same colour, depth, normal
 * and surface ID in every pixel, bit for bit, at an odd size, at 1920 x
 * 1080, at 1 and 2 threads, with the scene's shadows and without, and with
 * tiles that cut the lattice (the thin-feature family is in tests/hard);
 * and scenes made against the block certificate, which settles whole 16 x
 * 16 and 4 x 4 squares at once: what hides inside a square that its
 * corners cannot see, at every phase, near and far from the origin.
 */
#include <dirent.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vecino.h"

static uint64_t certified(const vc_stats *st)
{
	uint64_t c = 0;
	for (int l = 0; l <= st->levels; l++)
		c += st->level[l].certified;
	return c;
}

static uint64_t block_certified(const vc_stats *st)
{
	uint64_t c = 0;
	for (int l = 0; l <= st->levels; l++)
		c += st->level[l].block_certified;
	return c;
}

static vc_scene *parse(const char *name, const char *text)
{
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	if (vc_scene_parse(s, text, strlen(text), name))
		fail_msg("%s: %s", name, vc_scene_error(s)->message);
	return s;
}

static uint64_t blocks_settled, lit_settled, dark_settled, all_settled;

/* Renders s with 000 and the default at w x h and compares. */
static void compare(const char *name, vc_scene *s, int w, int h, int threads,
                    int shadows, int tile, uint64_t *cert)
{
	assert_int_equal(vc_set_image(s, w, h), VC_OK);
	vc_framebuffer a, b;
	vc_stats sa, sb;
	tu_fb_new(&a, w, h);
	tu_fb_new(&b, w, h);
	vc_render_options o;
	vc_render_options_default(&o);
	o.threads = threads;
	o.shadows = shadows;
	o.tile = tile;
	assert_int_equal(vc_render(s, &o, &b, &sb), VC_OK);
	memset(&o.schedule, 0, sizeof o.schedule);
	assert_int_equal(vc_render(s, &o, &a, &sa), VC_OK);
	size_t bad = tu_fb_differ(&a, &b);
	if (bad)
		fail_msg("%s %dx%d, %d threads, shadows %d, tile %d: %zu pixels "
		         "differ from 000", name, w, h, threads, shadows, tile, bad);
	*cert += certified(&sb);
	blocks_settled += block_certified(&sb);
	all_settled += certified(&sb);
	lit_settled += sb.shadow_certified;
	dark_settled += sb.shadow_dark;
	tu_fb_free(&a);
	tu_fb_free(&b);
}

static void each_scene(const char *dir, bool big)
{
	const char *src = getenv("VECINO_SRC");
	char path[4096];
	snprintf(path, sizeof path, "%s/%s", src ? src : ".", dir);
	DIR *dp = opendir(path);
	assert_non_null(dp);
	struct dirent *e;
	int n = 0;
	while ((e = readdir(dp))) {
		size_t len = strlen(e->d_name);
		if (len < 5 || strcmp(e->d_name + len - 4, ".scn"))
			continue;
		char file[4096 + 512];
		snprintf(file, sizeof file, "%s/%s", path, e->d_name);
		vc_scene *s = tu_load(file);
		uint64_t cert = 0;
		compare(e->d_name, s, 333, 197, 2, -1, 0, &cert);
		compare(e->d_name, s, 333, 197, 1, 0, 0, &cert);
		compare(e->d_name, s, 257, 129, 2, 1, 37, &cert);
		if (big)
			compare(e->d_name, s, 1920, 1080, 2, -1, 0, &cert);
		/* the certificate did take most pixels somewhere */
		assert_true(cert > 0);
		vc_scene_destroy(s);
		n++;
	}
	closedir(dp);
	assert_true(n >= 5);
}

static void scenes_dir(void **state)
{
	(void)state;
	each_scene("scenes", false);
}

static void paper_objects(void **state)
{
	(void)state;
	each_scene("scenes/paper", true);
}

/* The camera (up z, eye and target) and one light of a maker's scene,
 * all moved by off, into buf; the count written. */
static size_t scene_head(char *buf, size_t cap, const double eye[3],
                         const double at[3], double fov,
                         const double light[3], double off)
{
	int n = snprintf(buf, cap,
	                 "camera { eye %g %g %g  target %g %g %g  up 0 0 1  fov %g }\n"
	                 "light { position %g %g %g }\n",
	                 eye[0] + off, eye[1] + off, eye[2] + off, at[0] + off,
	                 at[1] + off, at[2] + off, fov, light[0] + off,
	                 light[1] + off, light[2] + off);
	return n > 0 && (size_t)n < cap ? (size_t)n : cap - 1;
}

/* A wall, a plate with holes (far walls seen through their openings:
 * second roots), a rounded bar (tangent cylinders), two boxes of two
 * colours whose front faces merge into one surface, and, in front of the
 * wall, specks that no coarse point sees: spheres of 0.3 to 3 pixels,
 * poles and wires of 1 pixel, a box edge-on, each shifted by a fraction
 * k / 16 of the coarse stride so that every phase is met; the whole
 * moved by off. */
static void adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.4;
	static const double eye[3] = { 0, -12, 5 }, at[3] = { 0, 0, -1 },
	                    light[3] = { 8, -10, 10 };
	size_t n = scene_head(buf, cap, eye, at, 40, light, off);
	snprintf(buf + n, cap - n,
	         "object box { min -6 3 -4  max 6 3.5 4  translate %g %g %g }\n"
	         "object difference { box { min -3 -1 -3.2  max -0.5 1 -2.6 }\n"
	         "  cylinder { from -2.3 0 -4  to -2.3 0 0  radius 0.31 }\n"
	         "  cylinder { from -1.4 0 -4  to -1.4 0 0  radius 0.17 }\n"
	         "  translate %g %g %g }\n"
	         "object union { box { min 0.5 -0.5 -3  max 3 0.5 -2.5 }\n"
	         "  cylinder { from 0.5 0 -2.5  to 3 0 -2.5  radius 0.5 }\n"
	         "  translate %g %g %g }\n"
	         "object union { sphere { center %g 2 1  radius 0.012 }\n"
	         "  sphere { center %g 2 0  radius 0.03 }\n"
	         "  sphere { center %g 2 -1  radius 0.06 }\n"
	         "  cylinder { from %g 2.5 -4  to %g 2.5 4  radius 0.01 }\n"
	         "  cylinder { from -6 2.5 %g  to 6 2.5 %g  radius 0.01 }\n"
	         "  box { min %g 0 1.5  max %g 2.9 2.5 }\n"
	         "  translate %g %g %g }\n"
	         "object box { min -5.5 -0.3 1.2  max -3.5 0.3 2.2"
	         "  translate %g %g %g } { color 0.9 0.2 0.1 }\n"
	         "object box { min -3.5 -0.3 1.2  max -1.5 0.3 2.2"
	         "  translate %g %g %g } { color 0.1 0.8 0.2 }\n",
	         off, off, off, off, off, off, off, off, off, -2.9 + ph, 0.1 + ph,
	         2.3 + ph, -4.1 + ph, -4.1 + ph, 3.3 + ph, 3.3 + ph, 4.2 + ph,
	         4.22 + ph, off, off, off, off, off, off, off, off, off);
}

/* Renders each of 16 phases of a scene maker at three offsets from the
 * origin, at two sizes and tilings, against 000; the proof the scenes are
 * made against must settle at least need of what *settled counts (at the
 * farthest offset need_far: the proofs' margins grow with the
 * coordinates). */
typedef void (*scene_maker)(char *buf, size_t cap, int k, double off);

static void each_phase(const char *what, scene_maker make, int shadows,
                       const uint64_t *settled, uint64_t need,
                       uint64_t need_far)
{
	static const double offs[3] = { 0, 1e5, -3e6 };
	for (int i = 0; i < 3; i++)
		for (int k = 0; k < 16; k++) {
			char text[4096], name[64];
			make(text, sizeof text, k, offs[i]);
			snprintf(name, sizeof name, "%s-%d-%d", what, i, k);
			vc_scene *s = parse(name, text);
			uint64_t cert = 0;
			blocks_settled = lit_settled = dark_settled = all_settled = 0;
			compare(name, s, 256, 192, 2, shadows ? 1 : -1, 0, &cert);
			compare(name, s, 203, 157, 1, shadows, 64, &cert);
			/* the floors below come from these counts */
			if (getenv("VC_SETTLED"))
				print_message("%s %llu\n", name, (unsigned long long)*settled);
			if (*settled < (i < 2 ? need : need_far))
				fail_msg("%s: only %llu settled by the proofs", name,
				         (unsigned long long)*settled);
			vc_scene_destroy(s);
		}
}

static void block_adversaries(void **state)
{
	(void)state;
	/* the wall and the plate are settled by blocks */
	each_phase("adversary", adversary, 0, &blocks_settled, 2000, 2000);
}

/* Scenes made against the shadow certificate, which proves a settled
 * block's shadow rays all reach a light: thin occluders between the light
 * and a wall whose shadows are narrower than a pixel, at every phase; a
 * light grazing the wall, one just off it, one inside a solid; curved
 * faces lit past their terminator; a box on the wall, its back face the
 * wall's; the whole moved by off. */
static void shadow_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.4;
	snprintf(buf, cap,
	         "camera { eye %g %g %g  target %g %g %g  up 0 0 1  fov 40 }\n"
	         "light { position %g %g %g }\n"
	         "light { position %g %g %g  color 0.3 0.3 0.3 }\n"
	         "light { position %g %g %g  color 0.2 0.2 0.2 }\n"
	         "light { position %g %g %g  color 0.2 0.2 0.2 }\n"
	         "object box { min -6 3 -4  max 6 3.5 4  translate %g %g %g }\n"
	         "object union { cylinder { from %g 1.5 -4  to %g 1.5 4  radius 0.01 }\n"
	         "  cylinder { from %g 1.2 -4  to %g 1.2 4  radius 0.03 }\n"
	         "  cylinder { from -6 2 %g  to 6 2 %g  radius 0.008 }\n"
	         "  sphere { center %g 2.2 %g  radius 0.02 }\n"
	         "  box { min %g 1 -3.5  max %g 2.8 -2.5 }\n"
	         "  translate %g %g %g }\n"
	         "object sphere { center -3.5 0 -2  radius 1  translate %g %g %g }\n"
	         "object cylinder { from 3.5 0 -3.5  to 3.5 0 -1  radius 0.8"
	         "  translate %g %g %g }\n"
	         "object box { min -0.4 -2 -4  max 0.4 -1 -3.4  translate %g %g %g }\n"
	         "object box { min %g 2.2 0.5  max %g 3 1.5  translate %g %g %g }\n",
	         off, -12 + off, 5 + off, off, off, -1 + off,
	         8 + off, -10 + off, 10 + off,
	         -5 + off, 2.999 + off, 3 + off,
	         5 + off, 2.95 + off, -3.9 + off,
	         off, -1.5 + off, -3.7 + off,
	         off, off, off,
	         -2.2 + ph, -2.2 + ph, 1.3 + ph, 1.3 + ph, 0.7 + ph, 0.7 + ph,
	         2.9 + ph, 1.1 + ph, 1.6 + ph, 1.61 + ph,
	         off, off, off, off, off, off, off, off, off, off, off, off,
	         3.5 + ph, 4.5 + ph, off, off, off);
}

static void shadow_adversaries(void **state)
{
	(void)state;
	/* the lit wall's shadow rays are settled by shadow proofs */
	each_phase("shadow-adversary", shadow_adversary, 1, &lit_settled, 20000,
	           20000);
}

/* Scenes made against the dark proof, which takes a shadow ray as
 * blocked by one root of the surface that blocked the light's last ray:
 * a floor under an awning pierced by holes and a slit of a pixel or two
 * (the light through them lands between rays that prove dark, at every
 * phase); a pole thinner than a pixel; an open tube whose inner wall
 * shadows itself (the root is of the ray's own surface); a light level
 * with the awning's top, its rays grazing the face; a light inside the
 * awning, just under the top, whose rays from above cross the top within
 * the window's end of it; a light inside the floor half a tolerance
 * under its top, whose steep rays (from a ball above it, low in the
 * picture, rendered after the rest) cross the top within the window's
 * end, and grazing ones (from the pole and the tube) farther; the whole
 * moved by off. */
static void dark_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.3;
	snprintf(buf, cap,
	         "camera { eye %g %g %g  target %g %g %g  up 0 0 1  fov 45 }\n"
	         "light { position %g %g %g }\n"
	         "light { position %g %g %g  color 0.3 0.3 0.3 }\n"
	         "light { position %g %g %.17g  color 0.2 0.2 0.2 }\n"
	         "light { position %g %g %.17g  color 0.2 0.2 0.2 }\n"
	         "object union { box { min -8 -8 -0.5  max 8 8 0 }\n"
	         "sphere { center 0 -7 3  radius 0.5 }\n"
	         "difference { box { min -5 -1 3  max 4 4 3.1 }\n"
	         "  cylinder { from %g 1 2.9  to %g 1 3.2  radius 0.02 }\n"
	         "  cylinder { from %g 2 2.9  to %g 2 3.2  radius 0.05 }\n"
	         "  box { min %g -0.5 2.9  max %g 3.5 3.2 } }\n"
	         "cylinder { from %g -3 0  to %g -3 5  radius 0.01 }\n"
	         "box { min 1 -4 3.1  max 1.6 -3.4 3.4 }\n"
	         "difference { cylinder { from -4 -3 0.8  to 0 -3 0.8  radius 0.8 }\n"
	         "  cylinder { from -4.5 -3 0.8  to 0.5 -3 0.8  radius 0.7 }\n"
	         "  plane { normal 0 0 -1  offset -1.2 } }\n"
	         "translate %g %g %g }\n",
	         off, -11 + off, 9 + off, off, off, off,
	         3 + off, -2 + off, 12 + off,
	         -9 + off, 1.5 + off, 3.1 + off,
	         0.5 + off, 1 + off, 3.1 - 1e-9 + off,
	         off, -7 + off, -5e-9 + off,
	         -2 + ph, -2 + ph, ph, ph, 1.5 + ph, 1.53 + ph,
	         2.5 + ph, 2.5 + ph,
	         off, off, off);
}

static void dark_adversaries(void **state)
{
	(void)state;
	/* the shadowed floor's rays are settled by dark proofs */
	each_phase("dark-adversary", dark_adversary, 1, &dark_settled, 30000,
	           10000);
}

/* Scenes made against the shadow certificate's cut proof, which lets a
 * half-space keep the light's rays off the part of a box it cuts away:
 * ribs (boxes cut by slanted planes) on a floor, lit over their cut-off
 * corners, so that the rays to the floor beside them cross the box but
 * not the rib, the slanted edges' shadows at every phase; a wedge thinner
 * than a pixel at its toe; the whole moved by off. */
static void rib_shadow_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.3;
	snprintf(buf, cap,
	         "camera { eye %g %g %g  target %g %g %g  up 0 0 1  fov 40 }\n"
	         "light { position %g %g %g }\n"
	         "light { position %g %g %g  color 0.3 0.3 0.3 }\n"
	         "object union { box { min -6 -6 -0.5  max 6 6 0 }\n"
	         "  intersection { box { min -3 -0.15 0  max 0 0.15 2 }\n"
	         "    plane { normal 1 0 0.7  offset %g } }\n"
	         "  intersection { box { min 1 -2 0  max 1.3 2 1.8 }\n"
	         "    plane { normal 0 1 0.9  offset %g } }\n"
	         "  intersection { box { min -2 2 0  max 2 2.2 1.5 }\n"
	         "    plane { normal 0 -1 1  offset %g } }\n"
	         "  translate %g %g %g }\n",
	         off, -9 + off, 7 + off, off, off, off,
	         6 + off, -1 + off, 8 + off,
	         -5 + off, 3 + off, 4 + off,
	         -0.5 + ph, 1 + ph, -0.8 + ph,
	         off, off, off);
}

static void rib_shadow_adversaries(void **state)
{
	(void)state;
	/* the floor beside the ribs is settled by shadow proofs (without the
	 * cut proof 84,192 at phase 0, 49,515 far out) */
	each_phase("rib-shadow", rib_shadow_adversary, 1, &lit_settled, 85000,
	           49900);
}

/* A tube along x with its front upper quarter cut away by a window
 * (an intersection of two planes and a sphere) that holds the eye: the
 * bore's far wall (a cylinder's second root) and the cut faces (the
 * window's planes) are seen through solid that only the window carves
 * away.  Inside the bore, behind the window, a pole, a wire and a speck
 * no coarse point sees, at every phase k / 16 of the coarse stride; a
 * wall behind as a second object; the whole moved by off. */
static void carved_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.4;
	static const double eye[3] = { 0, -12, 5 }, at[3] = { 0, 0, -1 },
	                    light[3] = { 8, -10, 10 };
	size_t n = scene_head(buf, cap, eye, at, 40, light, off);
	snprintf(buf + n, cap - n,
	         "object box { min -6 3 -4  max 6 3.5 4  translate %g %g %g }\n"
	         "object difference {\n"
	         "  union {\n"
	         "    difference { cylinder { from -4 0.8 0  to 4 0.8 0  radius 2 }\n"
	         "      cylinder { from -4.5 0.8 0  to 4.5 0.8 0  radius 1.7 } }\n"
	         "    cylinder { from %g 1.2 -1.6  to %g 1.2 1.6  radius 0.01 }\n"
	         "    cylinder { from -3 1 %g  to 3 1 %g  radius 0.008 }\n"
	         "    sphere { center %g 1.5 0.5  radius 0.02 }\n"
	         "  }\n"
	         "  intersection { plane { normal 0 1 0  offset 0.8 }\n"
	         "    plane { normal 0 0 -1  offset 0 }\n"
	         "    sphere { center 0 -6 4  radius 30 } }\n"
	         "  translate %g %g %g }\n",
	         off, off, off, ph - 1.3, ph - 1.3, ph - 0.5, ph - 0.5, ph - 1, off,
	         off, off);
}

/* A tube standing on a wall, its near quarter cut away by a box the eye
 * is outside of: the inside of the tube's far half and the cut faces are
 * seen through what the box carves away.  A rod across the opening just
 * outside the box, a pole inside the tube, a speck in the cut, none of
 * which a coarse point sees, at every phase k / 16 of the coarse stride;
 * the whole moved by off. */
static void cut_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.4;
	static const double eye[3] = { 6, -9, 5 }, at[3] = { 0, 0, 0 },
	                    light[3] = { 4, -8, 9 };
	size_t n = scene_head(buf, cap, eye, at, 35, light, off);
	snprintf(buf + n, cap - n,
	         "object box { min -4 3 -3  max 4 3.5 4  translate %g %g %g }\n"
	         "object difference {\n"
	         "  union { difference { cylinder { from 0 0 -2  to 0 0 2.5  radius 1.6 }\n"
	         "      cylinder { from 0 0 -1.7  to 0 0 3  radius 1.35 } }\n"
	         "    cylinder { from %g -1.3 -1.5  to %g -1.3 1.5  radius 0.012 }\n"
	         "    cylinder { from %g 0.5 -1.6  to %g 0.5 2  radius 0.01 }\n"
	         "    sphere { center %g -0.7 0  radius 0.02 } }\n"
	         "  box { min -2 -2 -1  max 2 0 3 }\n"
	         "  translate %g %g %g }\n",
	         off, off, off, ph - 0.8, ph - 0.8, ph - 0.6, ph - 0.6, ph - 0.3,
	         off, off, off);
}

/* botella's shoulder: a cylinder, a cone narrowing from it and a neck,
 * hollowed by a narrower cone, seen from above the cone's apex, so that
 * the rays to the shoulder pass the plane of its apex first.  Before the
 * shoulder a pole, a speck just off it and a wire around it, none of
 * which a coarse point sees, at every phase k / 16 of the coarse stride;
 * the whole moved by off. */
static void shoulder_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.3;
	static const double eye[3] = { 8, -10.5, 9 }, at[3] = { 0, 0, 3.2 },
	                    light[3] = { -5, -9, 10 };
	size_t n = scene_head(buf, cap, eye, at, 14, light, off);
	snprintf(buf + n, cap - n,
	         "object difference {\n"
	         "  union { cylinder { from 0 0 2  to 0 0 3  radius 1 }\n"
	         "    cone { from 0 0 3  to 0 0 4  radius 1 0.36 }\n"
	         "    cylinder { from 0 0 3.9  to 0 0 5  radius 0.36 }\n"
	         "    cylinder { from %g -1.2 2.6  to %g -1.2 4.2  radius 0.01 }\n"
	         "    sphere { center %g -0.75 3.45  radius 0.02 }\n"
	         "    cylinder { from -1.2 %g 3.3  to 1.2 %g 3.3  radius 0.008 } }\n"
	         "  cone { from 0 0 2.9  to 0 0 3.95  radius 0.9 0.25 }\n"
	         "  translate %g %g %g }\n",
	         ph - 0.3, ph - 0.3, ph - 0.2, -0.85 - ph / 3, -0.85 - ph / 3,
	         off, off, off);
}

/* A cup as botella's body: a tube with a floor, its near quarter cut
 * away by a box the eye is outside of, so that the floor inside (the
 * inner cylinder's cap, seen from above) is reached through the box and
 * then the bore.  On the floor a pole, a speck just above it and a wire
 * across it, none of which a coarse point sees, at every phase k / 16 of
 * the coarse stride; the whole moved by off. */
static void cup_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.4;
	static const double eye[3] = { 5, -7, 8 }, at[3] = { 0, 0, 0.5 },
	                    light[3] = { -5, -9, 10 };
	size_t n = scene_head(buf, cap, eye, at, 30, light, off);
	snprintf(buf + n, cap - n,
	         "object difference {\n"
	         "  union { difference { cylinder { from 0 0 0  to 0 0 3  radius 1.6 }\n"
	         "      cylinder { from 0 0 0.45  to 0 0 3.5  radius 1.4 } }\n"
	         "    cylinder { from %g -0.2 0.45  to %g -0.2 0.9  radius 0.01 }\n"
	         "    sphere { center %g 0.3 0.5  radius 0.02 }\n"
	         "    cylinder { from -1.2 %g 0.46  to 1.2 %g 0.46  radius 0.008 } }\n"
	         "  box { min 0 -2 -0.5  max 2 0 4 }\n"
	         "  rotate 0 0 -20  translate %g %g %g }\n",
	         ph - 0.5, ph - 0.5, ph - 0.4, ph - 0.6, ph - 0.6, off, off, off);
}

/* Ribs on a plate as ansi's: a box cut by one slanted plane, whose face
 * is seen through the part of the box the plane cuts off; a pole through
 * that part, a speck just before the face and a wire along it, none of
 * which a coarse point sees, at every phase k / 16 of the coarse stride;
 * the whole moved by off. */
static void rib_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.4;
	static const double eye[3] = { 5, -7, 5 }, at[3] = { 0, 0, 0.8 },
	                    light[3] = { 6, -5, 9 };
	size_t n = scene_head(buf, cap, eye, at, 35, light, off);
	snprintf(buf + n, cap - n,
	         "object union {\n"
	         "  box { min -3 -2 -0.3  max 3 2 0 }\n"
	         "  intersection { box { min -2.5 -0.2 0  max 2.5 0.2 2.5 }\n"
	         "    plane { normal 0.6 0 1  offset 1.2 } }\n"
	         "  intersection { box { min -0.2 -1.8 0  max 0.2 1.8 2 }\n"
	         "    plane { normal 0 -0.8 1  offset 0.9 } }\n"
	         "  cylinder { from %g -0.3 0  to %g 0.3 2.5  radius 0.012 }\n"
	         "  sphere { center %g 0 %g  radius 0.02 }\n"
	         "  cylinder { from -2 -0.25 %g  to 2 -0.25 %g  radius 0.008 }\n"
	         "  translate %g %g %g }\n",
	         ph + 0.4, ph + 0.4, ph - 0.5, 1.55 - 0.3 * ph, 0.8 + ph, 0.8 + ph,
	         off, off, off);
}

/* A plate with a hub and two ribs as ansi's, seen so that the plate top
 * behind each rib is reached over the part of the rib's box its slanted
 * plane cuts off; there, on the plate, a pole, a speck just above it and
 * a wire along the rib; in the open, a speck of a rib (a tiny box cut by
 * a plane the eye is outside of); none of which a coarse point sees, at
 * every phase k / 16 of the coarse stride; the whole moved by off. */
static void behind_rib_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.4;
	static const double eye[3] = { 7.2, -9.5, 8.4 }, at[3] = { 0, 0, 0.85 },
	                    light[3] = { 9, -6, 14 };
	size_t n = scene_head(buf, cap, eye, at, 28, light, off);
	snprintf(buf + n, cap - n,
	         "object union {\n"
	         "  box { min -3 -3 0  max 3 3 0.6 }\n"
	         "  cylinder { from 0 0 0.3  to 0 0 2.6  radius 1.25 }\n"
	         "  intersection { box { min 0.9 -0.16 0.3  max 2.35 0.16 2.2 }\n"
	         "    plane { normal 1.6 0 1.1  offset 4.42 } }\n"
	         "  intersection { box { min -0.16 -2.35 0.3  max 0.16 -0.9 2.2 }\n"
	         "    plane { normal 0 -1.6 1.1  offset 4.42 } }\n"
	         "  cylinder { from %g 0.45 0.6  to %g 0.45 0.9  radius 0.01 }\n"
	         "  sphere { center %g 0.6 0.65  radius 0.02 }\n"
	         "  cylinder { from 1.6 %g 0.61  to 2.6 %g 0.61  radius 0.008 }\n"
	         "  cylinder { from -0.45 %g 0.6  to -0.45 %g 0.9  radius 0.01 }\n"
	         "  sphere { center -0.6 %g 0.65  radius 0.02 }\n"
	         "  cylinder { from %g -2.6 0.61  to %g -1.6 0.61  radius 0.008 }\n"
	         "  intersection { box { min %g -2.5 0.6  max %g -2.49 0.66 }\n"
	         "    plane { normal 0.4 0 1  offset %g } }\n"
	         "  rotate 0 0 -12  translate %g %g %g }\n",
	         2 + ph, 2 + ph, 2.1 + ph, 0.35 + ph / 4, 0.35 + ph / 4,
	         -1.9 - ph, -1.9 - ph, -2.1 - ph, -0.35 - ph / 4, -0.35 - ph / 4,
	         ph - 2.4, ph - 2.37, 0.63 + 0.4 * (ph - 2.385),
	         off, off, off);
}

/* dif_cilin's shell, a capsule minus a thinner capsule, with one round
 * end cut open (open) or not, the things inside it, and a window holding
 * the eye cut into it; the whole moved by off. */
static void capsule_scene(char *buf, size_t cap, double off, bool open,
                          const char *inside)
{
	static const double eye[3] = { 5.5, -8, 5.5 }, at[3] = { 0, 0, 0 },
	                    light[3] = { 9, -2, 9 };
	size_t n = scene_head(buf, cap, eye, at, 32, light, off);
	snprintf(buf + n, cap - n,
	         "object difference {\n"
	         "  union { %sdifference {\n"
	         "      union { cylinder { from -2 0 0  to 2 0 0  radius 1 }\n"
	         "        sphere { center -2 0 0  radius 1 }\n"
	         "        sphere { center 2 0 0  radius 1 } }\n"
	         "      union { cylinder { from -2 0 0  to 2 0 0  radius 0.8 }\n"
	         "        sphere { center -2 0 0  radius 0.8 }\n"
	         "        sphere { center 2 0 0  radius 0.8 } } }\n"
	         "%s%s }\n"
	         "  intersection { plane { normal 1 0 0  offset 1 }\n"
	         "    plane { normal 0 -1 0  offset 0 }\n"
	         "    plane { normal 0 0 -1  offset 0 } }\n"
	         "  rotate 0 0 165  translate %g %g %g }\n",
	         open ? "intersection { " : "",
	         open ? "      plane { normal -1 0 0  offset 2.45 } }\n" : "",
	         inside, off, off, off);
}

/* That shell closed, so the far walls of the inner capsule's round ends
 * are reached through the window and then the bore; in the hollow, a
 * pole by one end and a speck, none of which a coarse point sees, at
 * every phase k / 16 of the coarse stride; the whole moved by off. */
static void capsule_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.4;
	char inside[256];
	snprintf(inside, sizeof inside,
	         "    cylinder { from %g 0.3 -0.7  to %g 0.3 0.7  radius 0.01 }\n"
	         "    sphere { center %g 0.2 -0.3  radius 0.02 }",
	         2.1 + ph, 2.1 + ph, ph - 1.7);
	capsule_scene(buf, cap, off, false, inside);
}

/* The shell with one round end cut open by a plane the eye is outside
 * of, as dif_cilin's: the bore's far wall is seen along the axis
 * through the opening and the inner round end, and past the rim of the
 * opening the rays go through the shell; in the bore a pole across it and
 * a speck by the far wall, none of which a coarse point sees, at every
 * phase k / 16 of the coarse stride; the whole moved by off. */
static void open_capsule_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.4;
	char inside[256];
	snprintf(inside, sizeof inside,
	         "    cylinder { from %g -0.7 0  to %g 0.7 0  radius 0.01 }\n"
	         "    sphere { center %g 0.3 -0.5  radius 0.02 }",
	         ph - 1.6, ph - 1.6, ph + 0.5);
	capsule_scene(buf, cap, off, true, inside);
}

static void carved_adversaries(void **state)
{
	(void)state;
	/* the bore's far wall is settled by blocks through the window: near
	 * the origin about 38,000 points, 27,000 without the window's proof */
	each_phase("carved-adversary", carved_adversary, 0, &blocks_settled,
	           33000, 15000);
	/* ... and through a cut the eye is outside of: near the origin about
	 * 41,500 points, 34,500 without that proof */
	each_phase("cut-adversary", cut_adversary, 0, &blocks_settled, 38000,
	           32000);
	/* a cone's nappe seen from above its apex: near the origin and at
	 * 1e5 at least 34,190 points, at most 30,404 without cones in the
	 * block proof (at -3e6, 14,262 either way: the roots lose the digits) */
	each_phase("shoulder-adversary", shoulder_adversary, 0, &blocks_settled,
	           33000, 14000);
	/* ... and through such a cut, then a bore, to its floor: at 1e5 from
	 * the origin about 25,700 points, 23,700 without that proof (18,700
	 * and 17,550 at -3e6) */
	each_phase("cup-adversary", cup_adversary, 0, &blocks_settled, 25000,
	           18000);
	/* ... and through a window and then a bore: at 1e5 from the origin
	 * about 29,960 points, at most 29,420 without a hull outside a sphere
	 * decided by a tangent plane (13,160 and 12,943 at -3e6), 29,004
	 * without the chord's part past the bore's end held by its round end,
	 * 28,854 without the window's proof */
	each_phase("capsule-adversary", capsule_adversary, 0, &blocks_settled,
	           29700, 13050);
	/* ... and along its bore, through an open end: at 1e5 from the origin
	 * about 29,420 points, 28,926 at most without a hull outside a sphere
	 * decided by a tangent plane, 28,645 without that hold (12,830, 12,689
	 * and 12,569 at -3e6) */
	each_phase("open-capsule-adversary", open_capsule_adversary, 0,
	           &blocks_settled, 29200, 12750);
	/* ... and outside one plane, out of which the tree is out: near the
	 * origin about 38,000 points, 35,800 without that proof */
	each_phase("rib-adversary", rib_adversary, 0, &all_settled, 37000,
	           12700);
	/* ... and behind it, over its cut-off part: near the origin about
	 * 43,300 points, 42,000 without that proof (46,400 and 44,900 at 1e5,
	 * 33,600 and 33,200 at -3e6) */
	each_phase("behind-rib-adversary", behind_rib_adversary, 0,
	           &blocks_settled, 43000, 33450);
}

/* A scene made against the shadow proofs through a cut: a wall on a floor
 * with a window cut through it (a box of planes, moved by the phase) and
 * a slot thinner than a pixel beside it, lit through them from the front;
 * a pole across the window casts its shadow on the sill; the whole moved
 * by off.  Its proved pixels are mostly the wall's and the floor's, which
 * need no carving part (the same count without it): against 000 it tests
 * that nothing is proved lit through the window wrongly. */
static void window_shadow_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.3;
	snprintf(buf, cap,
	         "camera { eye %g %g %g  target %g %g %g  up 0 0 1  fov 40 }\n"
	         "light { position %g %g %g }\n"
	         "object union { box { min -6 -6 -0.5  max 6 6 0 }\n"
	         "  difference { box { min -3 0 0  max 3 0.6 3 }\n"
	         "    box { min %g -1 1  max %g 2 2 }\n"
	         "    box { min %g -1 0.5  max %g 2 2.5 } }\n"
	         "  cylinder { from %g -0.5 1  to %g -0.5 2  radius 0.01 }\n"
	         "  translate %g %g %g }\n",
	         1.5 + off, -8 + off, 3 + off, off, 1 + off, 1 + off,
	         -1 + off, -5 + off, 4.5 + off,
	         -1 + ph, 1 + ph, 1.8 + ph, 1.82 + ph, 0.3 + ph, 0.3 + ph,
	         off, off, off);
}

/* With shadows on: the window's scene (near the origin about 52,500
 * points settled by shadow proofs, with or without the carving part; at
 * -3e6 none: the margins grow), and the capsule's, whose cut faces are
 * lit through its window (2,426 near the origin, 2,278 without the
 * carving part). */
static void carved_shadows(void **state)
{
	(void)state;
	each_phase("window-shadow", window_shadow_adversary, 1, &lit_settled,
	           50000, 0);
	each_phase("capsule-shadow", capsule_adversary, 1, &lit_settled, 2400,
	           1800);
}

/* A plate with four round holes and a slot over the background, seen at
 * an angle: the background through the holes is proved by blocks (what
 * the rays meet of the plate lies inside the holes' cylinders).  Through
 * the holes, a wire across one, a pole in another, a speck just behind
 * the plate and a bar below it; beside a disc's rim, where the background
 * is proved past its cap, a wire; none of which a coarse point sees, at
 * every phase k / 16 of the coarse stride; the whole moved by off. */
static void hole_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.3;
	static const double eye[3] = { 0, -8, 7 }, at[3] = { 0, 0, 0 },
	                    light[3] = { 6, -6, 9 };
	size_t n = scene_head(buf, cap, eye, at, 40, light, off);
	snprintf(buf + n, cap - n,
	         "object difference {\n"
	         "  union { box { min -5 -2 0  max 5 2 0.2 }\n"
	         "    cylinder { from -4 %g 0.1  to -2 %g 0.1  radius 0.01 }\n"
	         "    cylinder { from %g 0.3 -1  to %g 0.3 1  radius 0.012 }\n"
	         "    sphere { center %g 0 -0.2  radius 0.02 }\n"
	         "    box { min -5 %g -1.2  max 5 %g -1.19 } }\n"
	         "  cylinder { from -3 0 -2  to -3 0 2  radius 1.2 }\n"
	         "  cylinder { from -0.2 0 -2  to -0.2 0 2  radius 1.1 }\n"
	         "  cylinder { from 2.4 0 -2  to 2.4 0 2  radius 1 }\n"
	         "  box { min 4 -1.5 -1  max 4.5 1.5 1 }\n"
	         "  translate %g %g %g }\n"
	         "object union { cylinder { from 3 -3.3 -0.6  to 3 -3.3 -0.4  radius 0.6 }\n"
	         "  cylinder { from 2 %g -0.5  to 4 %g -0.5  radius 0.01 }\n"
	         "  translate %g %g %g }\n",
	         ph - 0.2, ph - 0.2, ph - 0.5, ph - 0.5, 2.3 + ph, ph - 0.6,
	         ph - 0.59, off, off, off, -3.92 - ph / 3, -3.92 - ph / 3, off, off,
	         off);
}

/* A plate with round bores as empaque's, the bores' cylinders reaching
 * above it, seen so that the bores' far walls show: the rays' chords
 * through a bore's cylinder start above the plate.  There, inside the
 * cylinders but above their ends, a speck, a wire across a bore and a
 * pole; in one bore, as another object, a wire across it; none of which a
 * coarse point sees, at every phase k / 16 of the coarse stride; the
 * whole moved by off. */
static void bore_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.3;
	static const double eye[3] = { 6.5, -9, 9 }, at[3] = { 0, 0, 0 },
	                    light[3] = { 6, -8, 12 };
	size_t n = scene_head(buf, cap, eye, at, 12, light, off);
	snprintf(buf + n, cap - n,
	         "object difference {\n"
	         "  union { box { min -4.5 -1.8 0  max 4.5 1.8 0.15 }\n"
	         "    sphere { center %g 0.2 0.9  radius 0.02 }\n"
	         "    cylinder { from -0.5 %g 0.85  to 0.5 %g 0.85  radius 0.008 }\n"
	         "    cylinder { from %g 0.3 0.75  to %g 0.3 1.2  radius 0.01 } }\n"
	         "  cylinder { from -3 0 -0.5  to -3 0 0.7  radius 0.9 }\n"
	         "  cylinder { from 0 0 -0.5  to 0 0 0.7  radius 0.9 }\n"
	         "  cylinder { from 3 0 -0.5  to 3 0 0.7  radius 0.9 }\n"
	         "  rotate 0 0 18  translate %g %g %g }\n"
	         "object cylinder { from 2.2 %g 0.07  to 3.8 %g 0.07  radius 0.008"
	         "  rotate 0 0 18  translate %g %g %g }\n",
	         ph - 3.1, ph - 0.2, ph - 0.2, 3.2 - ph, 3.2 - ph, off, off, off,
	         ph + 0.1, ph + 0.1, off, off, off);
}

/* A hub as ansi's, standing on a plate, seen from above: the background
 * beyond the far rims of its top and of the plate is reached past their
 * top planes, which the eye is outside of.  Just beyond the hub's rim and
 * below its top a wire, a speck and a pole, beyond the plate's rim a wire;
 * none of which a coarse point sees, at every phase k / 16 of the coarse
 * stride; the whole moved by off. */
static void rim_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.3;
	static const double eye[3] = { 7.2, -9.5, 8.4 }, at[3] = { 0, 0, 1.2 },
	                    light[3] = { 9, -6, 14 };
	size_t n = scene_head(buf, cap, eye, at, 24, light, off);
	snprintf(buf + n, cap - n,
	         "object union { cylinder { from 0 0 0  to 0 0 0.6  radius 3 }\n"
	         "  cylinder { from 0 0 0.3  to 0 0 2.6  radius 1.25 }\n"
	         "  cylinder { from -1.5 %g 2.5  to 0 %g 2.5  radius 0.008 }\n"
	         "  sphere { center %g 1.3 2.45  radius 0.02 }\n"
	         "  cylinder { from %g 1.35 2.2  to %g 1.35 2.55  radius 0.01 }\n"
	         "  cylinder { from -2 %g 0.5  to 1 %g 0.5  radius 0.008 }\n"
	         "  translate %g %g %g }\n",
	         1.3 + ph, 1.3 + ph, ph - 0.6, ph - 0.2, ph - 0.2, 3.05 + ph,
	         3.05 + ph, off, off, off);
}

/* Round solids alone against the background, seen from above their
 * middles: a post, a ball and a cone, each within its box, whose corners
 * reach past its silhouette, where no plane, envelope or box keeps the
 * rays off.  Just outside the silhouettes a pole, a speck and a wire,
 * none of which a coarse point sees, at every phase k / 16 of the coarse
 * stride; the whole moved by off. */
static void silhouette_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.3;
	static const double eye[3] = { 5, -9, 6 }, at[3] = { 0, 0, 1 },
	                    light[3] = { 8, -6, 12 };
	size_t n = scene_head(buf, cap, eye, at, 30, light, off);
	snprintf(buf + n, cap - n,
	         "object union { cylinder { from -2.5 0 0  to -2.5 0 3  radius 1 }\n"
	         "  sphere { center 0.3 0.5 1.5  radius 1 }\n"
	         "  cone { from 2.6 0 0  to 2.6 0 3  radius 1 0.2 }\n"
	         "  cylinder { from %g -0.4 0  to %g -0.4 3  radius 0.01 }\n"
	         "  sphere { center %g 0.5 2.55  radius 0.02 }\n"
	         "  cylinder { from 3.3 %g 0.5  to 3.3 %g 2.5  radius 0.008 }\n"
	         "  translate %g %g %g }\n",
	         -1.55 + ph, -1.55 + ph, 0.3 + ph, ph - 0.15, ph - 0.15, off, off,
	         off);
}

/* A funnel, one cone hollowed by another whose open top reaches above
 * it, seen from above: the inner cone's far wall, its second root, is
 * reached through the opening.  In the hollow a pole, a speck by the far
 * wall and a wire across it, none of which a coarse point sees, at every
 * phase k / 16 of the coarse stride; the whole moved by off. */
static void funnel_adversary(char *buf, size_t cap, int k, double off)
{
	double ph = k / 16.0 * 0.3;
	static const double eye[3] = { 4, -7, 8 }, at[3] = { 0, 0, 1 },
	                    light[3] = { -4, -6, 12 };
	size_t n = scene_head(buf, cap, eye, at, 30, light, off);
	snprintf(buf + n, cap - n,
	         "object difference {\n"
	         "  union { cone { from 0 0 0  to 0 0 2  radius 0.4 1.6 }\n"
	         "    cylinder { from %g 0.3 0.6  to %g 0.3 1.9  radius 0.01 }\n"
	         "    sphere { center %g 0.9 1.6  radius 0.02 }\n"
	         "    cylinder { from -1 %g 1.2  to 1 %g 1.2  radius 0.008 } }\n"
	         "  cone { from 0 0 0.1  to 0 0 2.1  radius 0.3 1.55 }\n"
	         "  translate %g %g %g }\n",
	         ph - 0.3, ph - 0.3, ph - 0.2, ph + 0.3, ph + 0.3, off, off, off);
}

static void hole_adversaries(void **state)
{
	(void)state;
	/* the background through the holes is settled by blocks: near the
	 * origin about 16,000 points, 11,800 without the holes' proof */
	each_phase("hole-adversary", hole_adversary, 0, &blocks_settled, 14000,
	           4500);
	/* ... and beyond a rim seen from above: at 1e5 from the origin about
	 * 51,300 points, 51,063 at most without that proof (near the origin
	 * and at -3e6 the two overlap) */
	each_phase("rim-adversary", rim_adversary, 0, &blocks_settled, 51150,
	           54700);
	/* ... and a bore's far wall, the chords starting above the plate:
	 * about 68,500 points near the origin (some 200 fewer without that
	 * proof); taking those chords without their test loses 12 pixels */
	each_phase("bore-adversary", bore_adversary, 0, &blocks_settled, 68000,
	           65500);

}

static void round_adversaries(void **state)
{
	(void)state;
	/* the background beside round silhouettes, settled by blocks: near
	 * the origin about 36,000 points, at most 28,900 without the proof by
	 * pieces (24,000 and 19,500 at -3e6) */
	each_phase("silhouette-adversary", silhouette_adversary, 0,
	           &blocks_settled, 35000, 23000);
	/* a cone's far wall through its open end: near the origin about
	 * 37,050 points, 33,020 without cones' second roots in the block
	 * proof, 29,700 without the proof by pieces (12,690, 11,600 and 8,370
	 * at -3e6) */
	each_phase("funnel-adversary", funnel_adversary, 0, &blocks_settled,
	           36000, 12500);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(scenes_dir),
		cmocka_unit_test(paper_objects),
		cmocka_unit_test(block_adversaries),
		cmocka_unit_test(shadow_adversaries),
		cmocka_unit_test(dark_adversaries),
		cmocka_unit_test(rib_shadow_adversaries),
		cmocka_unit_test(carved_shadows),
		cmocka_unit_test(carved_adversaries),
		cmocka_unit_test(hole_adversaries),
		cmocka_unit_test(round_adversaries),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
