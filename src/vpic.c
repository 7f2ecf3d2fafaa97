/*
 * vpic.c - the picture of a streamed render (vc_render_rows): each buffer
 * is reserved whole in the address space, so that the tile code writes
 * pixels where it always does, but the memory behind it is only what the
 * tiles in flight touch: once a band of rows has gone to the caller, its
 * pages are handed back to the system.  Linux's MADV_DONTNEED frees them
 * at once (POSIX's posix_madvise may not), and MAP_NORESERVE keeps a
 * picture larger than memory from counting against the commit limit.
 */
/* MAP_ANONYMOUS, MAP_NORESERVE and madvise are beyond POSIX 2008. */
#define _DEFAULT_SOURCE

#include <stdint.h>
#include <sys/mman.h>
#include <unistd.h>

#include "vpic.h"

/* Bytes a pixel of each buffer: rgba, depth, normal, id. */
static const size_t vpic_size[VPIC_BUFFERS] = {
	4 * sizeof(float), sizeof(float), 3 * sizeof(float), sizeof(int32_t)
};

void vpic_unmap(vpic *v)
{
	for (int b = 0; b < VPIC_BUFFERS; b++)
		if (v->base[b] != NULL)
			munmap(v->base[b], v->bytes[b]);
	for (int b = 0; b < VPIC_BUFFERS; b++)
		v->base[b] = NULL;
}

vc_status vpic_map(vpic *v, const vc_framebuffer *shape, vc_framebuffer *fb)
{
	const void *want[VPIC_BUFFERS] = {
		shape->rgba, shape->depth, shape->normal, shape->id
	};
	size_t px = (size_t)shape->width * (size_t)shape->height;
	long page = sysconf(_SC_PAGESIZE);

	v->page = page > 0 ? (size_t)page : 4096;
	for (int b = 0; b < VPIC_BUFFERS; b++) {
		v->base[b] = NULL;
		v->bytes[b] = 0;
		v->released[b] = 0;
	}
	*fb = *shape;
	for (int b = 0; b < VPIC_BUFFERS; b++) {
		if (want[b] == NULL)
			continue;
		if (px > SIZE_MAX / vpic_size[b]) {
			vpic_unmap(v);
			return VC_ERR_NOMEM;
		}
		v->bytes[b] = px * vpic_size[b];
		void *p = mmap(NULL, v->bytes[b], PROT_READ | PROT_WRITE,
		               MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
		if (p == MAP_FAILED) {
			vpic_unmap(v);
			return VC_ERR_NOMEM;
		}
		v->base[b] = p;
	}
	fb->rgba = v->base[0];
	fb->depth = v->base[1];
	fb->normal = v->base[2];
	fb->id = v->base[3];
	return VC_OK;
}

void vpic_release(vpic *v, size_t pixels)
{
	for (int b = 0; b < VPIC_BUFFERS; b++) {
		if (v->base[b] == NULL)
			continue;
		/* whole pages only: one that straddles the edge still holds
		 * pixels of the next band */
		size_t end = pixels * vpic_size[b] / v->page * v->page;
		if (end > v->released[b]) {
			(void)madvise((char *)v->base[b] + v->released[b],
			              end - v->released[b], MADV_DONTNEED);
			v->released[b] = end;
		}
	}
}
