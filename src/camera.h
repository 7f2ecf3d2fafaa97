/* camera.h - the pinhole camera: pixel -> primary ray. */
#ifndef VC_CAMERA_H
#define VC_CAMERA_H

#include "internal.h"

typedef struct cam_basis {
	double eye[3], u[3], v[3], w[3];
	double sx, sy;       /* image-plane half extents: h * aspect, h */
	int width, height;
} cam_basis;

/* The basis of the scene's camera for a width x height image. */
void cam_setup(const vc_scene *s, int width, int height, cam_basis *c);

/* The ray through image point (x + 0.5, y + 0.5): for integers x, y, the
 * centre of pixel (x, y).  dir has unit length.  This is the mapping that
 * lang/GRAMMAR.md and vecino(5) document. */
void cam_ray(const cam_basis *c, double x, double y, double origin[3],
             double dir[3]);

#endif
