/* Shared helpers for the cmocka unit tests. */
#ifndef VC_TESTUTIL_H
#define VC_TESTUTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

/* cmocka 1.1.5 has no assert_double_equal: compare doubles with a stated
 * absolute tolerance and print both values when they differ. */
#define assert_near(a, b, eps) do { \
	double a_ = (a), b_ = (b), e_ = (eps); \
	if (!(fabs(a_ - b_) <= e_)) \
		fail_msg("%s = %.17g, expected %.17g (+-%g)", #a, a_, b_, e_); \
} while (0)

/* A small deterministic generator (xorshift64*) for property tests, so a
 * failing case can be replayed from its seed. */
static inline double tu_rand(uint64_t *state)
{
	uint64_t x = *state;
	x ^= x >> 12; x ^= x << 25; x ^= x >> 27;
	*state = x;
	return (double)((x * 2685821657736338717ull) >> 11) * 0x1.0p-53;
}

static inline double tu_uniform(uint64_t *state, double lo, double hi)
{
	return lo + (hi - lo) * tu_rand(state);
}

#endif
