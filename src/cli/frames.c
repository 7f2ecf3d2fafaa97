/*
 * frames.c - a sequence from one compiled scene: --frames N --orbit DEG
 * turn the camera about the scene's up axis through its target, DEG
 * degrees in all in N equal steps (frame i at i * DEG / N, so that 360
 * makes a loop without a repeated frame), and --headlight turns the
 * scene's lights with it; the output name's %d or %0Nd is the frame's
 * number, from 0.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

int cli_check_pattern(const char *name)
{
	int conversions = 0;
	for (const char *p = name; *p; p++) {
		if (*p != '%')
			continue;
		if (p[1] == '%') {
			p++;
			continue;
		}
		const char *q = p + 1;
		if (*q == '0')
			q++;
		int digits = 0;
		while (*q >= '0' && *q <= '9' && digits < 3) {
			q++;
			digits++;
		}
		if (*q != 'd')
			return -1;  /* any other conversion is refused */
		conversions++;
		p = q;
	}
	return conversions <= 1 ? conversions : -1;
}

int cli_frame_name(const char *pattern, int frame, char *buf, size_t size)
{
	/* the pattern was checked: one %d-like conversion at most, so it is
	 * a safe format for an int */
	int n = snprintf(buf, size, pattern, frame);
	return n >= 0 && (size_t)n < size ? 0 : -1;
}

/* v turned by angle radians about the unit axis k (Rodrigues). */
static void turn(double out[3], const double v[3], const double k[3],
                 double angle)
{
	double c = cos(angle), s = sin(angle);
	double kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
	double kx[3] = {k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2],
	                k[0] * v[1] - k[1] * v[0]};
	for (int i = 0; i < 3; i++)
		out[i] = v[i] * c + kx[i] * s + k[i] * kv * (1 - c);
}

/* p turned about the axis k through the point at. */
static void turn_about(double out[3], const double p[3], const double at[3],
                       const double k[3], double angle)
{
	double d[3] = {p[0] - at[0], p[1] - at[1], p[2] - at[2]}, r[3];
	turn(r, d, k, angle);
	for (int i = 0; i < 3; i++)
		out[i] = at[i] + r[i];
}

int cli_frames_init(const vc_scene *s, const vc_info *in, cli_rig *rig)
{
	memset(rig, 0, sizeof *rig);
	memcpy(rig->eye, in->eye, sizeof rig->eye);
	memcpy(rig->target, in->target, sizeof rig->target);
	memcpy(rig->up, in->up, sizeof rig->up);
	rig->fov = in->fov;
	double len = sqrt(in->up[0] * in->up[0] + in->up[1] * in->up[1] +
	                  in->up[2] * in->up[2]);
	for (int i = 0; i < 3; i++)
		rig->axis[i] = in->up[i] / len;
	rig->nlights = in->lights < CLI_MAX_LIGHTS ? (int)in->lights
	                                            : CLI_MAX_LIGHTS;
	if (in->lights > CLI_MAX_LIGHTS) {
		fprintf(stderr, "vecino: --headlight turns at most %d lights; "
		        "the scene has %lld\n", CLI_MAX_LIGHTS,
		        (long long)in->lights);
		return 1;
	}
	for (int i = 0; i < rig->nlights; i++)
		if (vc_get_light(s, i, rig->light[i], rig->color[i]) != VC_OK)
			return 1;
	return 0;
}

int cli_frames_set(vc_scene *s, const options *o, const cli_rig *rig,
                   int frame)
{
	double angle = o->frames > 0
	               ? o->orbit * (double)frame / (double)o->frames : 0;
	double a = angle * (3.14159265358979323846 / 180.0), eye[3];
	turn_about(eye, rig->eye, rig->target, rig->axis, a);
	if (vc_set_camera(s, eye, rig->target, rig->up, rig->fov) != VC_OK) {
		fprintf(stderr, "vecino: frame %d: %s\n", frame,
		        vc_scene_error(s)->message);
		return 1;
	}
	for (int i = 0; o->headlight && i < rig->nlights; i++) {
		double p[3];
		turn_about(p, rig->light[i], rig->target, rig->axis, a);
		if (vc_set_light(s, i, p, rig->color[i]) != VC_OK) {
			fprintf(stderr, "vecino: frame %d: %s\n", frame,
			        vc_scene_error(s)->message);
			return 1;
		}
	}
	return 0;
}
