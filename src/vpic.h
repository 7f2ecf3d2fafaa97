/* vpic.h - a streamed render's picture: buffers reserved whole in the
 * address space, given back page by page (huge pages for large ones) as
 * their rows are done. */
#ifndef VC_VPIC_H
#define VC_VPIC_H

#include <stddef.h>

#include "vecino.h"

enum { VPIC_BUFFERS = 4 };  /* rgba, depth, normal, id */

typedef struct vpic {
	void *base[VPIC_BUFFERS];       /* NULL: a buffer not asked for */
	size_t bytes[VPIC_BUFFERS];
	size_t released[VPIC_BUFFERS];  /* bytes from the start given back */
	size_t grain[VPIC_BUFFERS];     /* ... a page or a huge page at a time */
	size_t page;
} vpic;

/* Reserves the buffers shape has (non-NULL pointers, not read) at its
 * size, and points fb (shape's size) at them.  VC_ERR_NOMEM when the
 * address space is short; then nothing is left to unmap. */
vc_status vpic_map(vpic *v, const vc_framebuffer *shape, vc_framebuffer *fb);

/* Gives back the pages of the first pixels pixels (row-major) of every
 * buffer; they read as zeros if touched again. */
void vpic_release(vpic *v, size_t pixels);

/* Unmaps every buffer. */
void vpic_unmap(vpic *v);

#endif
