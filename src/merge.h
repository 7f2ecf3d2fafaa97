/* merge.h - merging coincident surfaces (the tolerance rule). */
#ifndef VC_MERGE_H
#define VC_MERGE_H

#include "internal.h"

/* Fills s->surf with the distinct surfaces among (*raw)[0..nraw) and
 * rewrites s->refs to them; penv holds each primitive's envelope.  The
 * array *raw, of cap surfaces, becomes s->surf (compacted and shrunk) and
 * *raw is set to NULL on success; on failure the caller still owns it. */
vc_status merge_surfaces(vc_scene *s, surface **raw, int32_t nraw,
                         int32_t cap, const sphere_env *penv);

#endif
