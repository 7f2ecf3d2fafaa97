/*
 * test_aa_miss.c - the miss proof of anti-aliasing's sample squares
 * (src/aa_miss.c) against the exact trace: made against it, squares whose
 * four corner rays and centre ray miss but which hold a solid all the
 * same (a pole thinner than the samples' spacing, a cube's vertex between
 * the corners, a sliver of a plate between two flats, a union's thin
 * second part) are never proved; what is proved (background beside a
 * plate cut by a flat, seen down a bore, any sample square of two paper
 * objects at a small size) is missed by every ray of a dense grid over
 * the square.
 */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#include "aa_miss.h"
#include "camera.h"
#include "csg.h"
#include "vec.h"

#define W 64
#define H 48
#define CAMERA "camera { eye 0 -10 0  target 0 0 0  up 0 0 1  fov 40 }\n"

typedef struct fixture {
	vc_scene *s;
	csg_scratch w;
	cam_basis cam;
	prune_ctx pc;
	struct aa_miss *m;
	ptree t;
	int32_t *scratch;
} fixture;

static void setup_scene(fixture *f, vc_scene *s, int w, int h)
{
	f->s = s;
	assert_int_equal(csg_scratch_init(s, &f->w), VC_OK);
	cam_setup(s, w, h, &f->cam);
	assert_int_equal(prune_setup(s, &f->cam, &f->pc), VC_OK);
	f->m = aa_miss_new(s);
	assert_non_null(f->m);
	assert_true(ptree_alloc(s, &f->t, s->nnodes));
	f->scratch = malloc(sizeof(int32_t) * 3 * (size_t)s->nnodes);
	assert_non_null(f->scratch);
	assert_false(csg_in_positive(s, f->cam.eye));
}

static void setup(fixture *f, const char *text)
{
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	if (vc_scene_parse(s, text, strlen(text), "t"))
		fail_msg("%s", vc_scene_error(s)->message);
	setup_scene(f, s, W, H);
}

static void teardown(fixture *f)
{
	free(f->scratch);
	ptree_free(f->s, &f->t);
	aa_miss_free(f->s, f->m);
	prune_free(f->s, &f->pc);
	csg_scratch_free(f->s, &f->w);
	vc_scene_destroy(f->s);
}

/* The proof for r, on the tree pruned to r (as aa.c asks it). */
static bool proved(fixture *f, const prune_rect *r)
{
	prune_tree(&f->pc, f->s->nodes, NULL, f->s->nnodes, r, f->scratch, &f->t);
	return aa_miss_proved(f->m, f->s, &f->pc, &f->cam, f->t.nodes, f->t.n, r);
}

/* Whether the ray at image point (x, y) hits, traced exactly. */
static bool hits(fixture *f, double x, double y)
{
	double o[3], d[3];
	cam_ray(&f->cam, x, y, o, d);
	csg_use_tree(f->s, &f->w, NULL, 0);
	csg_hit h;
	return csg_first_hit_primary(f->s, &f->w, o, d, f->s->tol, INFINITY,
	                             false, &h);
}

/* How many rays of a k x k grid over r, corners included, hit. */
static int grid_hits(fixture *f, const prune_rect *r, int k)
{
	int n = 0;
	for (int j = 0; j < k; j++)
		for (int i = 0; i < k; i++)
			n += hits(f, r->x0 + (r->x1 - r->x0) * i / (k - 1),
			          r->y0 + (r->y1 - r->y0) * j / (k - 1));
	return n;
}

/* The sample square of pixel (x, y) at --aa 4. */
static prune_rect square(double x, double y)
{
	prune_rect r = { x - 0.375, y - 0.375, x + 0.375, y + 0.375 };
	return r;
}

/* The point at distance 10 along the ray of CAMERA at image point
 * (x, y). */
static void camera_point(double x, double y, double p[3])
{
	fixture g;
	setup(&g, CAMERA "object sphere { center 0 40 0  radius 0.1 }\n");
	double o[3], d[3];
	cam_ray(&g.cam, x, y, o, d);
	v3_madd(p, o, 10, d);
	teardown(&g);
}

/* Whether the rays of r's four corners and its centre miss, and yet a
 * ray of a dense grid over it hits: a square made against the proof. */
static bool adversarial(fixture *f, const prune_rect *r)
{
	return !hits(f, r->x0, r->y0) && !hits(f, r->x1, r->y0) &&
	       !hits(f, r->x0, r->y1) && !hits(f, r->x1, r->y1) &&
	       !hits(f, 0.5 * (r->x0 + r->x1), 0.5 * (r->y0 + r->y1)) &&
	       grid_hits(f, r, 65) > 0;
}

static void not_proved_yet_solid(fixture *f, const prune_rect *r)
{
	assert_true(adversarial(f, r));
	assert_false(proved(f, r));
}

/* A pole thinner than the samples' spacing, upright, crossing the square
 * a third of the way from its left side: no corner ray and not the
 * centre's sees it. */
static void thin_pole(void **state)
{
	(void)state;
	double p[3];
	prune_rect r = square(40, 20);
	camera_point(r.x0 + 0.25, 20, p);
	char text[512];
	snprintf(text, sizeof text,
	         CAMERA "object cylinder { from %.17g %.17g -3  to %.17g %.17g 3"
	         "  radius 0.002 }\n", p[0], p[1], p[0], p[1]);
	fixture f;
	setup(&f, text);
	not_proved_yet_solid(&f, &r);
	/* beside it, clear of the pole by a sample's spacing, it is proved */
	prune_rect beside = square(41, 20);
	assert_int_equal(grid_hits(&f, &beside, 17), 0);
	assert_true(proved(&f, &beside));
	teardown(&f);
}

/* A small cube turned to point a vertex at the eye, on the square's
 * corner-to-corner diagonal between the centre and a corner: the corner
 * rays pass beside it. */
static void cube_vertex(void **state)
{
	(void)state;
	double p[3];
	prune_rect r = square(20.5, 30.5);
	camera_point(20.5 + 0.2, 30.5 + 0.2, p);
	char text[512];
	snprintf(text, sizeof text,
	         CAMERA "object box { min -0.01 -0.01 -0.01  max 0.01 0.01 0.01"
	         "  rotate 45 0 0  rotate 0 0 45  translate %.17g %.17g %.17g }\n",
	         p[0], p[1], p[2]);
	fixture f;
	setup(&f, text);
	not_proved_yet_solid(&f, &r);
	teardown(&f);
}

/* The image point of world point p (cam_ray's map inverted; the
 * camera's basis is orthonormal). */
static void image_of(fixture *f, const double p[3], double *x, double *y)
{
	const cam_basis *c = &f->cam;
	double e[3];
	v3_sub(e, p, c->eye);
	double a = v3_dot(e, c->w);
	double sx = v3_dot(e, c->u) / a / c->sx, sy = v3_dot(e, c->v) / a / c->sy;
	*x = (sx + 1) * c->width / 2 - 0.5;
	*y = (1 - sy) * c->height / 2 - 0.5;
}

/* The sample square around world point p's image: missed by a dense
 * grid and proved (clear), or seen by a grid and not proved. */
static void clear_at(fixture *f, const double p[3])
{
	double x, y;
	image_of(f, p, &x, &y);
	prune_rect r = square(x, y);
	assert_int_equal(grid_hits(f, &r, 17), 0);
	assert_true(proved(f, &r));
}

static void seen_at(fixture *f, const double p[3])
{
	double x, y;
	image_of(f, p, &x, &y);
	prune_rect r = square(x, y);
	assert_true(grid_hits(f, &r, 9) > 0);
	assert_false(proved(f, &r));
}

/* A plate (a disc) cut by a flat, looked down on: the rays beside the
 * flat cross the disc only where the flat cut it away, and are proved;
 * a square across the flat's edge is not; nor is one that a sliver of
 * the plate between two flats, thinner than the samples' spacing,
 * crosses between the rows of its corners and its centre. */
#define TOP "camera { eye 0 0 12  target 0 0 0  up 0 1 0  fov 30 }\n"
#define DISC "  cylinder { from 0 0 -0.2  to 0 0 0.2  radius 2 }\n"

static void plate_cut(void **state)
{
	(void)state;
	fixture f;
	setup(&f, TOP "object intersection {\n" DISC
	          "  plane { normal 0 1 0  offset 1 }\n}\n");
	clear_at(&f, (double[3]){ 0.3, 1.6, 0.2 });
	seen_at(&f, (double[3]){ 0.3, 1, 0.2 });
	teardown(&f);
	/* under the eye, so that its walls do not widen it */
	setup(&f, TOP "object intersection {\n" DISC
	          "  plane { normal 0 1 0  offset 0.0015 }\n"
	          "  plane { normal 0 -1 0  offset 0.0015 }\n}\n");
	double x, y, c[3] = { 0.05, 0, 0.2 };
	image_of(&f, c, &x, &y);
	prune_rect sliver = square(x, y + 0.2);
	not_proved_yet_solid(&f, &sliver);
	teardown(&f);
}

/* A plate with a bore, looked down: background through the bore is
 * proved, a square on its wall is not; and a union's thin second part,
 * nearer than its first (a ball the square's rays pass beside, further
 * down), is seen. */
static void bore_and_union(void **state)
{
	(void)state;
	fixture f;
	setup(&f, "camera { eye 0 0 12  target 0 0 0  up 0 1 0  fov 30 }\n"
	          "object difference {\n"
	          "  box { min -2 -2 -0.2  max 2 2 0.2 }\n"
	          "  cylinder { from 0 0 -1  to 0 0 1  radius 0.8 }\n"
	          "}\n"
	          "object union {\n"
	          "  sphere { center 4.03 0.28 -3  radius 0.3 }\n"
	          "  cylinder { from 3 -2 0  to 3 2 0  radius 0.004 }\n"
	          "}\n");
	clear_at(&f, (double[3]){ 0.1, 0.1, 0 });
	seen_at(&f, (double[3]){ 0.8, 0, 0.2 });
	/* the union's thin rod, found between the corners */
	double x, y, u[3] = { 3, 0, 0 };
	image_of(&f, u, &x, &y);
	int tried = 0;
	for (int k = 0; k < 16; k++) {
		prune_rect s = square(x + 0.05 * k - 0.4, y);
		if (!adversarial(&f, &s))
			continue;
		tried++;
		assert_false(proved(&f, &s));
		/* the ball, off the square but not its box, stays in the tree */
		assert_int_equal(f.t.n, 3);
	}
	assert_true(tried > 0);
	teardown(&f);
}

/* Every sample square of two paper objects at 96 x 54 (--aa 4's, and
 * the whole pixel's) whose pruned tree is not empty: each one proved is
 * missed by every ray of a 9 x 9 grid over it, and hundreds are. */
static void paper_sound(void **state)
{
	(void)state;
	static const char *names[] = { "ansi", "botella" };
	const char *src = getenv("VECINO_SRC");
	for (int k = 0; k < 2; k++) {
		char path[4096];
		snprintf(path, sizeof path, "%s/scenes/paper/%s.scn",
		         src ? src : ".", names[k]);
		fixture f;
		setup_scene(&f, tu_load(path), 96, 54);
		int n = 0, bad = 0;
		for (int y = 0; y < 54; y++)
			for (int x = 0; x < 96; x++)
				for (int h = 0; h < 2; h++) {
					double m = h ? 0.5 : 0.375;
					prune_rect r = { x - m, y - m, x + m, y + m };
					/* a tree pruned away is proved by nothing */
					if (!proved(&f, &r) || f.t.n == 0)
						continue;
					n++;
					bad += grid_hits(&f, &r, 9) > 0;
				}
		assert_int_equal(bad, 0);
		assert_true(n > 500);
		teardown(&f);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(thin_pole),
		cmocka_unit_test(cube_vertex),
		cmocka_unit_test(plate_cut),
		cmocka_unit_test(bore_and_union),
		cmocka_unit_test(paper_sound),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
