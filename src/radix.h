/* radix.h - a stable sort of (64-bit key, item) pairs, and the keys whose
 * unsigned order is that of doubles. */
#ifndef VC_RADIX_H
#define VC_RADIX_H

#include "internal.h"

typedef struct radix_entry {
	uint64_t h;        /* the key */
	int32_t item;
} radix_entry;

/* Sorts e[0..n) by key, keeping the order of equal ones: by insertion
 * when few, else passes of 8 bits (16 from 65536 entries on).  False
 * when memory is short (e then unchanged). */
bool radix_sort(const vc_scene *s, radix_entry *e, size_t n);

/* A key whose order as an unsigned number is that of the finite double
 * x: negatives' bits flipped, positives' sign bit set; -0 is 0, as the
 * comparison of doubles has it. */
uint64_t radix_key(double x);

#endif
