/*
 * embed.c - vecino through its C API alone, without scene text: a block
 * with a round hole through it, turned a little and standing on a floor,
 * lit by one light, rendered into buffers that the program owns and
 * written as a PNG.
 *
 * usage: embed out.png
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "vecino.h"

#define WIDTH  320
#define HEIGHT 240

/* Whether st is VC_OK; otherwise says which call failed and why.  Pass
 * the scene for the calls that record their errors on it (building,
 * settings, compile), NULL for the others (schedules, render, writers). */
static int ok(const vc_scene *s, vc_status st, const char *what)
{
	if (st == VC_OK)
		return 1;
	const vc_error *e = s ? vc_scene_error(s) : NULL;
	const char *msg = e && e->message[0] ? e->message : "";
	fprintf(stderr, "embed: %s: %s%s%s\n", what, vc_status_str(st),
	        msg[0] ? ": " : "", msg);
	return 0;
}

int main(int argc, char **argv)
{
	static const double lo[3] = { -1, -0.6, 0 }, hi[3] = { 1, 0.6, 1.2 };
	static const double from[3] = { 0, -1, 0.6 }, to[3] = { 0, 1, 0.6 };
	static const double turn[3] = { 0, 0, 25 }, zdir[3] = { 0, 0, 1 };
	static const double red[3] = { 0.8, 0.25, 0.15 };
	static const double grey[3] = { 0.7, 0.7, 0.7 };
	static const double lamp[3] = { 4, -5, 7 }, white[3] = { 1, 1, 1 };
	static const double eye[3] = { 3.2, -4.5, 2 };
	static const double target[3] = { 0, 0, 0.5 };
	vc_solid block, hole, part, turned, ground;
	vc_material paint, dull;
	vc_render_options opt;
	vc_framebuffer fb = { WIDTH, HEIGHT, NULL, NULL, NULL, NULL };
	vc_stats stats;
	int rc = 1;

	if (argc != 2) {
		fprintf(stderr, "usage: embed out.png\n");
		return 2;
	}
	vc_scene *s = vc_scene_new();
	if (!s) {
		fprintf(stderr, "embed: out of memory\n");
		return 1;
	}

	/* The solids: a block minus a cylinder along y, turned 25 degrees
	 * about z; the floor is the half-space z <= 0. */
	if (!ok(s, vc_box(s, lo, hi, &block), "vc_box") ||
	    !ok(s, vc_cylinder(s, from, to, 0.4, &hole), "vc_cylinder") ||
	    !ok(s, vc_csg(s, VC_DIFFERENCE, block, hole, &part), "vc_csg") ||
	    !ok(s, vc_rotate(s, part, turn, &turned), "vc_rotate") ||
	    !ok(s, vc_halfspace(s, zdir, 0, &ground), "vc_halfspace"))
		goto out;

	/* Materials (colour, ambient and diffuse factors), the objects, and
	 * the settings; the rest keeps its defaults. */
	if (!ok(s, vc_material_new(s, red, 1, 1, &paint), "vc_material_new") ||
	    !ok(s, vc_material_new(s, grey, 1, 1, &dull), "vc_material_new") ||
	    !ok(s, vc_object(s, turned, paint), "vc_object") ||
	    !ok(s, vc_object(s, ground, dull), "vc_object") ||
	    !ok(s, vc_add_light(s, lamp, white), "vc_add_light") ||
	    !ok(s, vc_set_camera(s, eye, target, zdir, 35), "vc_set_camera") ||
	    !ok(s, vc_set_image(s, WIDTH, HEIGHT), "vc_set_image") ||
	    !ok(s, vc_set_shadows(s, 1), "vc_set_shadows") ||
	    !ok(s, vc_scene_compile(s), "vc_scene_compile"))
		goto out;

	/* The pixels belong to the program: colour, and the surface ID of
	 * each pixel as an AOV. */
	fb.rgba = malloc(sizeof(float) * 4 * WIDTH * HEIGHT);
	fb.id = malloc(sizeof(int32_t) * WIDTH * HEIGHT);
	if (!fb.rgba || !fb.id) {
		fprintf(stderr, "embed: out of memory\n");
		goto out;
	}

	/* Successive doubling, schedule 310: the coarse lattice exact, three
	 * levels of neighbourhood + inclusion, one of neighbourhood alone;
	 * every core. */
	vc_render_options_default(&opt);
	if (!ok(NULL, vc_schedule_parse("310", &opt.schedule),
	        "vc_schedule_parse") ||
	    !ok(NULL, vc_render(s, &opt, &fb, &stats), "vc_render") ||
	    !ok(NULL, vc_write_png(argv[1], &fb, 0), "vc_write_png"))
		goto out;

	long misses = 0;
	for (long i = 0; i < (long)WIDTH * HEIGHT; i++)
		misses += fb.id[i] < 0;
	printf("embed: wrote %s, %dx%d, %llu primary rays, %ld background "
	       "pixels\n", argv[1], WIDTH, HEIGHT,
	       (unsigned long long)stats.rays, misses);
	rc = 0;
out:
	free(fb.rgba);
	free(fb.id);
	vc_scene_destroy(s);
	return rc;
}
