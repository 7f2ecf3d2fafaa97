/*
 * test_robust_far.c - accuracy does not depend on where the world origin
 * is (issue 10, "Accuracy far from the origin").
 *
 * Every scene of scenes/paper/ and every hard case of tests/hard/hard.c
 * (its scene texts, reused by including that file) is moved by the map
 * p -> k p + T with k in {1e-3, 1, 1e3} and |T| in {0, 1e6, 1e8}, the
 * camera and the lights moved with it, and rendered exactly (schedule
 * 000); so are the issue's own examples, a small part 8e-5 and 8e-3
 * across placed at (1e8, 1e8, 1e8) and seen from close by.  Each pixel
 * must show the same surface ID as the scene where it was written, at the
 * same depth (divided by k), except where the ray passes within a few
 * ulps of an edge: the moved scene's coordinates are rounded to ulp(|T|),
 * so its edges are where the original's are only to that precision.  With
 * delta = 4 ulp(extent of the moved scene) / k (in the original's units),
 * a pixel that differs counts as an *edge* pixel when either scene's hit
 * lies within delta of a second surface of the original (an edge, or two
 * surfaces closer there than the moved coordinates can tell apart, as
 * near the circle where a sphere meets a cylinder tangentially), or when
 * one of the original's rays moved by delta along or across the ray gives
 * the moved scene's answer (a silhouette, an eye on a surface); otherwise
 * it is *wrong*.  Maps whose coordinates cannot resolve the scene to 1/250
 * of its size are skipped (a scene 2e-9 across at 1e8).  The test fails
 * on any wrong pixel and prints both counts for every scene and map.
 * Images are rendered at 49 x 49 (the 97 x 97 hard cases), about
 * 200 x 200 (larger ones) and 160 x 120 (paper).
 */
#define main hard_main
#include "hard/hard.c"
#undef main

#include "vecino.h"

static int total_edge;
static long total_px;

static double maxabs3(const double v[3])
{
	return fmax(fabs(v[0]), fmax(fabs(v[1]), fabs(v[2])));
}

/* A copy of s0's records (s0 parsed and compiled) with every object, the
 * camera and the lights moved by p -> k p + T; compiled.  NULL when the
 * moved scene is refused. */
static vc_scene *moved(const vc_scene *s0, double k, const double T[3],
                       char *why, size_t wn)
{
	vc_scene *s = vc_scene_new();
	if (!s)
		return NULL;
	s->bn = vc__alloc(s, sizeof(bnode) * (size_t)s0->nbn);
	s->bparam = vc__alloc(s, sizeof(double) * (size_t)s0->nbparam);
	s->mat = vc__alloc(s, sizeof(material) * (size_t)(s0->nmat + 1));
	s->obj = vc__alloc(s, sizeof(bobject) * (size_t)s0->nobj);
	if (!s->bn || !s->bparam || !s->mat || !s->obj) {
		vc_scene_destroy(s);
		return NULL;
	}
	memcpy(s->bn, s0->bn, sizeof(bnode) * (size_t)s0->nbn);
	s->nbn = s->capbn = s0->nbn;
	memcpy(s->bparam, s0->bparam, sizeof(double) * (size_t)s0->nbparam);
	s->nbparam = s->capbparam = s0->nbparam;
	if (s0->nmat > 0)
		memcpy(s->mat, s0->mat, sizeof(material) * (size_t)s0->nmat);
	s->nmat = s0->nmat;
	s->capmat = s0->nmat + 1;
	memcpy(s->obj, s0->obj, sizeof(bobject) * (size_t)s0->nobj);
	s->nobj = s->capobj = s0->nobj;
	double m[12] = { k, 0, 0, T[0], 0, k, 0, T[1], 0, 0, k, T[2] };
	for (int32_t i = 0; i < s->nobj; i++) {
		vc_solid x;
		if (vc_transform(s, s->obj[i].solid, m, &x)) {
			snprintf(why, wn, "transform: %s", vc_scene_error(s)->message);
			vc_scene_destroy(s);
			return NULL;
		}
		s->obj[i].solid = x;
	}
	for (int32_t i = 0; i < s0->nlights; i++) {
		double p[3], c[3];
		for (int j = 0; j < 3; j++) {
			p[j] = k * s0->lights[i].pos[j] + T[j];
			c[j] = s0->lights[i].color[j];
		}
		vc_add_light(s, p, c);
	}
	double eye[3], tg[3];
	for (int j = 0; j < 3; j++) {
		eye[j] = k * s0->cam.eye[j] + T[j];
		tg[j] = k * s0->cam.target[j] + T[j];
	}
	if (vc_set_camera(s, eye, tg, s0->cam.up, s0->cam.fov) ||
	    vc_set_image(s, s0->width, s0->height) || vc_scene_compile(s)) {
		snprintf(why, wn, "%s", vc_scene_error(s)->message);
		vc_scene_destroy(s);
		return NULL;
	}
	return s;
}

typedef struct frame {
	vc_framebuffer fb;
} frame;

static bool render(const vc_scene *s, frame *f)
{
	size_t n = (size_t)s->width * (size_t)s->height;
	f->fb.width = s->width;
	f->fb.height = s->height;
	f->fb.rgba = malloc(sizeof(float) * 4 * n);
	f->fb.depth = malloc(sizeof(float) * n);
	f->fb.normal = malloc(sizeof(float) * 3 * n);
	f->fb.id = malloc(sizeof(int32_t) * n);
	if (!f->fb.rgba || !f->fb.depth || !f->fb.normal || !f->fb.id)
		return false;
	vc_render_options o;
	vc_render_options_default(&o);
	return vc_render(s, &o, &f->fb, NULL) == VC_OK;
}

static void frame_free(frame *f)
{
	free(f->fb.rgba);
	free(f->fb.depth);
	free(f->fb.normal);
	free(f->fb.id);
}

/* Whether a hit (id, depth t) agrees with the expected (id0, t0) seen at
 * |n.d| = cosi, positions known to delta. */
static bool agrees(int32_t id, double t, int32_t id0, double t0, double cosi,
                   double delta)
{
	if (id != id0)
		return false;
	if (id < 0)
		return true;
	return fabs(t - t0) <= 1e-5 * t0 + 16 * delta / fmax(cosi, 1e-3);
}

/* Whether point p lies within delta of a surface of s0 other than id (to
 * first order, |f| / |grad f|). */
static bool near_other(const vc_scene *s0, const double p[3], int32_t id,
                       double delta)
{
	for (int32_t i = 0; i < s0->nsurf; i++) {
		if (i == id)
			continue;
		double g[3];
		quad_gradient(&s0->surf[i], p, g);
		if (fabs(quad_eval(&s0->surf[i], p)) <= delta * v3_len(g))
			return true;
	}
	return false;
}

/* Compares s1 (s0 moved by k, T) with s0 pixel by pixel; returns the
 * wrong pixels and adds the edge pixels to *edge. */
static int compare(const char *name, const vc_scene *s0, const frame *r0,
                   double k, const double T[3], int *edge)
{
	char why[256] = "";
	vc_scene *s1 = moved(s0, k, T, why, sizeof why);
	if (!s1) {
		printf("FAIL %-28s k %-6g |T| %-6g: the moved scene is refused: %s\n",
		       name, k, v3_len(T), why);
		return 1;
	}
	double ext = fmax(s0->bounds.r + maxabs3(s0->bounds.c),
	                  maxabs3(s0->cam.eye));
	double delta = 4 * ulp(maxabs3(T) + k * ext) / k;
	if (s0->bounds.r < 1000 * delta) {
		/* the moved coordinates cannot resolve the scene to 1/250 of
		 * its size: nothing to compare */
		printf("skip %-28s k %-6g |T| %-6g: size %g, coordinates resolved "
		       "to %g\n", name, k, v3_len(T), k * s0->bounds.r, k * delta);
		vc_scene_destroy(s1);
		return 0;
	}
	const frame f0 = *r0;
	frame f1;
	memset(&f1, 0, sizeof f1);
	csg_scratch w, w1;
	if (!render(s1, &f1) || csg_scratch_init(s0, &w) ||
	    csg_scratch_init(s1, &w1)) {
		printf("FAIL %s: render\n", name);
		exit(2);
	}
	int wrong = 0, ne = 0;
	size_t n = (size_t)s0->width * (size_t)s0->height;
	for (size_t i = 0; i < n; i++) {
		int32_t id0 = f0.fb.id[i], id1 = f1.fb.id[i];
		double t0 = f0.fb.depth[i], t1 = f1.fb.depth[i] / k;
		const float *nf = &f0.fb.normal[3 * i];
		int x = (int)(i % (size_t)s0->width), y = (int)(i / (size_t)s0->width);
		double o[3], d[3];
		vc_pixel_ray(s0, x, y, o, d);
		double cosi = fabs(nf[0] * d[0] + nf[1] * d[1] + nf[2] * d[2]);
		if (agrees(id1, t1, id0, t0, cosi, delta))
			continue;
		/* either hit within delta of a second surface: an edge, or two
		 * surfaces closer there than the moved scene can tell apart
		 * (the hit points from the exact traces, in double; the moved
		 * one's taken back to the original's coordinates) */
		csg_hit h0, h1;
		double o1[3], d1[3], p0[3], p1[3];
		vc_pixel_ray(s1, x, y, o1, d1);
		bool hit0 = csg_first_hit(s0, &w, o, d, s0->tol, INFINITY, &h0);
		bool hit1 = csg_first_hit(s1, &w1, o1, d1, s1->tol, INFINITY, &h1);
		if (hit0)
			v3_madd(p0, o, h0.t, d);
		if (hit1) {
			v3_madd(p1, o1, h1.t, d1);
			for (int j = 0; j < 3; j++)
				p1[j] = (p1[j] - T[j]) / k;
		}
		if ((hit0 && near_other(s0, p0, h0.surf, delta)) ||
		    (hit1 && near_other(s0, p1, h1.surf, delta))) {
			ne++;
			continue;
		}
		/* the original scene's ray moved by delta across or along */
		double u[3], v[3], a[3] = { 1, 0, 0 };
		if (fabs(d[0]) > 0.6)
			v3_set(a, 0, 1, 0);
		v3_cross(u, d, a);
		v3_normalize(u);
		v3_cross(v, d, u);
		bool near_edge = false;
		for (int j = 0; j < 10 && !near_edge; j++) {
			double off[3], oo[3];
			if (j < 8) {
				double ang = j * (3.14159265358979323846 / 4);
				v3_scale(off, u, cos(ang));
				v3_madd(off, off, sin(ang), v);
			} else {
				v3_scale(off, d, j == 8 ? 1 : -1);
			}
			v3_madd(oo, o, delta, off);
			csg_hit h;
			bool hit = csg_first_hit(s0, &w, oo, d, s0->tol, INFINITY, &h);
			double along = j == 8 ? delta : j == 9 ? -delta : 0;
			near_edge = agrees(id1, t1, hit ? h.surf : -1,
			                   hit ? h.t + along : 0, cosi, delta);
		}
		if (near_edge) {
			ne++;
		} else {
			if (wrong < 3)
				printf("  %s k %g |T| %g: pixel (%d,%d) id %d depth %.9g, "
				       "at the origin id %d depth %.9g\n", name, k, v3_len(T),
				       x, y, id1, t1, id0, t0);
			wrong++;
		}
	}
	printf("%s %-28s k %-6g |T| %-6g: %d wrong, %d edge of %zu pixels\n",
	       wrong ? "FAIL" : "ok  ", name, k, v3_len(T), wrong, ne, n);
	total_px += (long)n;
	*edge += ne;
	csg_scratch_free(s0, &w);
	csg_scratch_free(s1, &w1);
	frame_free(&f1);
	vc_scene_destroy(s1);
	return wrong;
}

/* Every map of the test on one scene text. */
static int run_text(const char *name, const char *text, size_t len, int w,
                    int h)
{
	vc_scene *s0 = vc_scene_new();
	if (!s0 || vc_scene_parse(s0, text, len, name)) {
		printf("FAIL %s: parse: %s\n", name, vc_scene_error(s0)->message);
		vc_scene_destroy(s0);
		return 1;
	}
	if (w > 0)
		vc_set_image(s0, w, h);
	else if (s0->width == 97 && s0->height == 97)
		vc_set_image(s0, 49, 49);  /* the centre ray stays the centre's */
	else if ((long)s0->width * s0->height > 40000) {
		/* large pictures at about 200 x 200 */
		double f = sqrt(40000.0 / ((double)s0->width * s0->height));
		int nw = (int)(s0->width * f), nh = (int)(s0->height * f);
		vc_set_image(s0, nw > 0 ? nw : 1, nh > 0 ? nh : 1);
	}
	/* 10,000 nested spheres take seconds to compile (every pair of their
	 * envelopes overlaps, and merge.c compares them): one map only */
	bool big = s0->nprims > 1000;
	frame f0;
	memset(&f0, 0, sizeof f0);
	if (!render(s0, &f0)) {
		printf("FAIL %s: render\n", name);
		exit(2);
	}
	static const double ks[] = { 1e-3, 1, 1e3 };
	static const double Ts[] = { 0, 1e6, 1e8 };
	int wrong = 0;
	clock_t c0 = clock();
	for (int a = 0; a < 3; a++)
		for (int b = 0; b < 3; b++) {
			if ((ks[a] == 1 && Ts[b] == 0) ||
			    (big && (Ts[b] != 1e8 || ks[a] != 1e3)))
				continue;
			/* not along a diagonal, so every coordinate differs */
			double T[3] = { 0.8 * Ts[b], -0.48 * Ts[b], 0.36 * Ts[b] };
			int e = 0;
			wrong += compare(name, s0, &f0, ks[a], T, &e);
			total_edge += e;
		}
	frame_free(&f0);
	vc_scene_destroy(s0);
	if (getenv("FAR_TIMES"))
		printf("  %s: %.2f s\n", name, (double)(clock() - c0) / CLOCKS_PER_SEC);
	return wrong;
}

/* The part: a flange with a boss, a rib, a dome, a bore, a bolt
 * hole and a countersink, 1 across, to be shrunk and moved away. */
static const char part[] =
	"image 97 97\n"
	"camera { eye 1.2 -1.5 1.1 target 0 0 0.15 up 0 0 1 fov 40 }\n"
	"light { position 3 -2 4 }\n"
	"object difference {\n"
	"  union {\n"
	"    cylinder { from 0 0 0 to 0 0 0.1 radius 0.5 }\n"
	"    cylinder { from 0 0 0.1 to 0 0 0.4 radius 0.2 }\n"
	"    box { min -0.05 -0.45 0.1 max 0.05 0.45 0.2 }\n"
	"    sphere { center 0 0 0.4 radius 0.15 }\n"
	"  }\n"
	"  cylinder { from 0 0 -1 to 0 0 1 radius 0.08 }\n"
	"  cylinder { from 0.35 0 -1 to 0.35 0 1 radius 0.05 }\n"
	"  cone { from -0.35 0 0.12 to -0.35 0 -0.02 radius 0.06 0 }\n"
	"}\n";

static int run_part(double k, double at)
{
	vc_scene *s0 = vc_scene_new();
	if (!s0 || vc_scene_parse(s0, part, sizeof part - 1, "part")) {
		printf("FAIL part: parse\n");
		return 1;
	}
	double T[3] = { at, at, at };
	frame f0;
	memset(&f0, 0, sizeof f0);
	if (!render(s0, &f0)) {
		printf("FAIL part: render\n");
		exit(2);
	}
	int e = 0, wrong = compare("part", s0, &f0, k, T, &e);
	total_edge += e;
	frame_free(&f0);
	vc_scene_destroy(s0);
	return wrong;
}

static char *read_text(const char *path, size_t *len)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return NULL;
	char *p = NULL;
	size_t n = 0, cap = 0;
	for (;;) {
		if (n + 4096 > cap) {
			cap = 2 * cap + 4096;
			char *q = realloc(p, cap);
			if (!q)
				break;
			p = q;
		}
		size_t k = fread(p + n, 1, cap - n, f);
		n += k;
		if (k == 0)
			break;
	}
	fclose(f);
	*len = n;
	return p;
}

int main(void)
{
	const char *src = getenv("VECINO_SRC");
	int wrong = 0;
	/* the examples first */
	wrong += run_part(8e-5, 1e8);
	wrong += run_part(8e-3, 1e8);
	static const char *const paper[] = {
		"ansi", "botella", "decaucho", "dif_cilin", "empaque"
	};
	for (int i = 0; i < 5; i++) {
		char path[4096];
		snprintf(path, sizeof path, "%s/scenes/paper/%s.scn", src ? src : ".",
		         paper[i]);
		size_t len = 0;
		char *text = read_text(path, &len);
		if (!text) {
			printf("FAIL cannot read %s\n", path);
			return 1;
		}
		wrong += run_text(paper[i], text, len, 160, 120);
		free(text);
	}
	for (size_t ci = 0; ci < NCASES; ci++) {
		/* 10,000 nested spheres: every pair of envelopes overlaps, and
		 * each compile compares them all (seconds); hard.c has it */
		if (!strcmp(cases[ci].name, "csg-chain-right")) {
			printf("skip %-28s (each compile takes seconds)\n",
			       cases[ci].name);
			continue;
		}
		sbuf b;
		sb_init(&b);
		cases[ci].npr = 0;
		cases[ci].scene(&cases[ci], &b);
		wrong += run_text(cases[ci].name, b.p, b.n, 0, 0);
		free(b.p);
	}
	printf("far from the origin: %d wrong and %d edge pixels of %ld\n", wrong,
	       total_edge, total_px);
	return wrong ? 1 : 0;
}
