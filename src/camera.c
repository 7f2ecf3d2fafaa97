/*
 * camera.c - the pinhole camera.  w = normalize(target - eye),
 * u = normalize(w x up), v = u x w, h = tan(fov / 2), a = W / H;
 * pixel (x, y) looks along normalize(w + sx u + sy v) with
 * sx = (2 (x + 0.5) / W - 1) h a and sy = (1 - 2 (y + 0.5) / H) h.
 */
#include <math.h>

#include "camera.h"
#include "vec.h"

void cam_setup(const vc_scene *s, int width, int height, cam_basis *c)
{
	v3_copy(c->eye, s->cam.eye);
	v3_sub(c->w, s->cam.target, s->cam.eye);
	v3_normalize(c->w);
	v3_cross(c->u, c->w, s->cam.up);
	v3_normalize(c->u);
	v3_cross(c->v, c->u, c->w);
	double h = tan(s->cam.fov * (3.14159265358979323846 / 360.0));
	c->sy = h;
	c->sx = h * (double)width / (double)height;
	c->width = width;
	c->height = height;
}

void cam_ray(const cam_basis *c, double x, double y, double origin[3],
             double dir[3])
{
	double sx = (2 * (x + 0.5) / c->width - 1) * c->sx;
	double sy = (1 - 2 * (y + 0.5) / c->height) * c->sy;
	v3_copy(origin, c->eye);
	/* normalised in a local, which stays in registers: through dir, the
	 * loads would wait on these stores */
	double d[3];
	for (int k = 0; k < 3; k++)
		d[k] = (c->w[k] + sx * c->u[k]) + sy * c->v[k];
	v3_normalize(d);
	v3_copy(dir, d);
}

/* The largest pixel coordinate vc_pixel_ray takes: far beyond any image
 * (at most 2^30 pixels), and still small enough that the image-plane
 * offsets neither overflow nor drown the view direction entirely. */
#define PIXEL_LIMIT 1073741824.0  /* 2^30 */

VC_API vc_status vc_pixel_ray(const vc_scene *s, double x, double y,
                              double origin[3], double dir[3])
{
	if (!s || !origin || !dir || !s->compiled)
		return VC_ERR_MISUSE;
	/* also false for NaN */
	if (!(fabs(x) <= PIXEL_LIMIT && fabs(y) <= PIXEL_LIMIT))
		return VC_ERR_RANGE;
	cam_basis c;
	double o[3], d[3];
	cam_setup(s, s->width, s->height, &c);
	cam_ray(&c, x, y, o, d);
	if (!v3_finite(o) || !v3_finite(d) || !(v3_len(d) > 0.5))
		return VC_ERR_RANGE;
	v3_copy(origin, o);
	v3_copy(dir, d);
	return VC_OK;
}
