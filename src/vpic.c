/*
 * vpic.c - the picture of a streamed render (vc_render_rows): each buffer
 * is reserved whole in the address space, so that the tile code writes
 * pixels where it always does, but the memory behind it is only what the
 * tiles in flight touch: once a band of rows has gone to the caller, its
 * pages are handed back to the system.  Linux's MADV_DONTNEED frees them
 * at once (POSIX's posix_madvise may not), and MAP_NORESERVE keeps a
 * picture larger than memory from counting against the commit limit.
 * A buffer of a huge page or more is aligned to huge pages and advised as
 * such, and given back a whole huge page at a time (a part would split
 * it): a 1920x1080 PNG, always streamed, then takes a few dozen faults
 * instead of some 8,000 of 4 KiB, each dear on a virtual machine.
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

#define VPIC_HUGE ((size_t)2 << 20)  /* x86-64's and arm64's (4 KiB) */

/* bytes of address space, aligned to a huge page from one on (*bytes
 * rounded up to whole huge pages) and advised as huge pages; *grain gets
 * what the buffer is given back by.  NULL when the space is short. */
static void *vpic_reserve(size_t *bytes, size_t page, size_t *grain)
{
	const int prot = PROT_READ | PROT_WRITE;
	const int flags = MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE;
	*grain = page;
#ifdef MADV_HUGEPAGE
	if (*bytes >= VPIC_HUGE && *bytes <= SIZE_MAX - 2 * VPIC_HUGE) {
		size_t want = (*bytes + VPIC_HUGE - 1) / VPIC_HUGE * VPIC_HUGE;
		char *p = mmap(NULL, want + VPIC_HUGE, prot, flags, -1, 0);
		if (p == MAP_FAILED)
			return NULL;
		size_t head = (VPIC_HUGE - (uintptr_t)p % VPIC_HUGE) % VPIC_HUGE;
		if (head > 0)
			munmap(p, head);
		munmap(p + head + want, VPIC_HUGE - head);
		(void)madvise(p + head, want, MADV_HUGEPAGE);
		*bytes = want;
		*grain = VPIC_HUGE;
		return p + head;
	}
#endif
	void *p = mmap(NULL, *bytes, prot, flags, -1, 0);
	return p == MAP_FAILED ? NULL : p;
}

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
		v->grain[b] = v->page;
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
		void *p = vpic_reserve(&v->bytes[b], v->page, &v->grain[b]);
		if (p == NULL) {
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
		size_t end = pixels * vpic_size[b] / v->grain[b] * v->grain[b];
		if (end > v->released[b]) {
			(void)madvise((char *)v->base[b] + v->released[b],
			              end - v->released[b], MADV_DONTNEED);
			v->released[b] = end;
		}
	}
}
