/* compile.h - from the builder's records to the flat arrays (compile.c);
 * only scene.c, above it, calls it. */
#ifndef VC_COMPILE_H
#define VC_COMPILE_H

#include "internal.h"

/* Builds the flat arrays from the builder's records; on failure the error
 * is on the handle and the arrays may be partly built (the caller frees
 * them). */
vc_status vc__compile(vc_scene *s);

#endif
