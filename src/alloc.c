/*
 * alloc.c - every allocation of a scene and its renders goes through the
 * scene's allocator hook (vecino.h, vc_alloc_fn).  At the bottom of the
 * library's layers: it leans on nothing but the hook.
 */
#include <stdint.h>

#include "internal.h"

void *vc__alloc(const vc_scene *s, size_t n)
{
	return s->alloc(s->ud, NULL, 0, n ? n : 1);
}

void *vc__realloc(const vc_scene *s, void *p, size_t old, size_t n)
{
	return s->alloc(s->ud, p, old, n ? n : 1);
}

void vc__free(const vc_scene *s, void *p, size_t n)
{
	if (p)
		s->alloc(s->ud, p, n, 0);
}

bool vc__grow(const vc_scene *s, void **arr, int32_t *cap, int32_t need,
              size_t elem)
{
	if (need <= *cap)
		return true;
	if (need > INT32_MAX / 2)
		return false;
	int32_t ncap = *cap ? *cap : 8;
	while (ncap < need)
		ncap *= 2;
	if ((size_t)ncap > SIZE_MAX / elem)
		return false;
	void *p = vc__realloc(s, *arr, (size_t)*cap * elem, (size_t)ncap * elem);
	if (!p)
		return false;
	*arr = p;
	*cap = ncap;
	return true;
}
