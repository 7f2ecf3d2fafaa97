/* merge.h - merging coincident surfaces (the tolerance rule). */
#ifndef VC_MERGE_H
#define VC_MERGE_H

#include "internal.h"

/* Fills s->surf with the distinct surfaces among raw[0..nraw) and rewrites
 * s->refs to them; penv holds each primitive's envelope. */
vc_status merge_surfaces(vc_scene *s, const surface *raw, int32_t nraw,
                         const sphere_env *penv);

#endif
