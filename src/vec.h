/* vec.h - small inline vector and affine-map helpers, in double. */
#ifndef VC_VEC_H
#define VC_VEC_H

#include <math.h>
#include <stdint.h>
#include <string.h>

/* x 2^k, which is scalbn(x, k) and ldexp(x, k): a product by a power of
 * two that is a normal double rounds once, as they do, without a libm
 * call (they were a fifth of compiling a million spheres). */
static inline double times_pow2(double x, int k)
{
	if (k < -1022 || k > 1023)
		return scalbn(x, k);
	uint64_t b = (uint64_t)(k + 1023) << 52;
	double p;
	memcpy(&p, &b, sizeof p);
	return x * p;
}

static inline void v3_set(double r[3], double x, double y, double z)
{
	r[0] = x; r[1] = y; r[2] = z;
}
static inline void v3_copy(double r[3], const double a[3])
{
	r[0] = a[0]; r[1] = a[1]; r[2] = a[2];
}
static inline void v3_add(double r[3], const double a[3], const double b[3])
{
	r[0] = a[0] + b[0]; r[1] = a[1] + b[1]; r[2] = a[2] + b[2];
}
static inline void v3_sub(double r[3], const double a[3], const double b[3])
{
	r[0] = a[0] - b[0]; r[1] = a[1] - b[1]; r[2] = a[2] - b[2];
}
static inline void v3_scale(double r[3], const double a[3], double k)
{
	r[0] = a[0] * k; r[1] = a[1] * k; r[2] = a[2] * k;
}
/* r = a + k b */
static inline void v3_madd(double r[3], const double a[3], double k,
                           const double b[3])
{
	r[0] = a[0] + k * b[0]; r[1] = a[1] + k * b[1]; r[2] = a[2] + k * b[2];
}
static inline double v3_dot(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline void v3_cross(double r[3], const double a[3], const double b[3])
{
	double x = a[1] * b[2] - a[2] * b[1];
	double y = a[2] * b[0] - a[0] * b[2];
	double z = a[0] * b[1] - a[1] * b[0];
	r[0] = x; r[1] = y; r[2] = z;
}
static inline double v3_len(const double a[3])
{
	return sqrt(v3_dot(a, a));
}
static inline double v3_dist(const double a[3], const double b[3])
{
	double d[3];
	v3_sub(d, a, b);
	return v3_len(d);
}
/* Normalises a in place; returns its former length (0 leaves it alone,
 * and so does a non-finite component, returning a non-finite length).
 * Lengths whose squares would overflow or underflow (1e-300, 1e300) are
 * taken after an exact scaling by a power of two. */
double v3_normalize_far(double a[3]);
/* the common case inline, the rest (vec.c) out of line: whole, GCC calls
 * it out of line, and its loads of a wait on the caller's stores */
static inline double v3_normalize(double a[3])
{
	double l = v3_len(a);
	if (!(l > 1e-150 && l < 1e150))
		return v3_normalize_far(a);
	v3_scale(a, a, 1.0 / l);
	return l;
}
static inline int v3_finite(const double a[3])
{
	return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]);
}

/* Affine maps are row-major 3x4: p' = M p + t, t in column 3. */
static inline void m34_point(double r[3], const double m[12], const double p[3])
{
	double x = m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3];
	double y = m[4] * p[0] + m[5] * p[1] + m[6] * p[2] + m[7];
	double z = m[8] * p[0] + m[9] * p[1] + m[10] * p[2] + m[11];
	r[0] = x; r[1] = y; r[2] = z;
}
static inline void m34_vector(double r[3], const double m[12], const double v[3])
{
	double x = m[0] * v[0] + m[1] * v[1] + m[2] * v[2];
	double y = m[4] * v[0] + m[5] * v[1] + m[6] * v[2];
	double z = m[8] * v[0] + m[9] * v[1] + m[10] * v[2];
	r[0] = x; r[1] = y; r[2] = z;
}
/* r = transpose(linear part of m) v: how normals go back from local space */
static inline void m34_tvector(double r[3], const double m[12], const double v[3])
{
	double x = m[0] * v[0] + m[4] * v[1] + m[8] * v[2];
	double y = m[1] * v[0] + m[5] * v[1] + m[9] * v[2];
	double z = m[2] * v[0] + m[6] * v[1] + m[10] * v[2];
	r[0] = x; r[1] = y; r[2] = z;
}

void m34_identity(double m[12]);
/* r = a b (apply b first) */
void m34_mul(double r[12], const double a[12], const double b[12]);
/* Inverse of an affine map; returns 0 (leaving r alone) when it is
 * singular in doubles: its determinant below DBL_MIN, or so ill-
 * conditioned that the computed inverse does not give back the identity
 * to 1e-8, or an inverse beyond the range of doubles.  Scales of 1e-100
 * or 1e300, and shears whose inverse is exact (det 1), pass. */
int m34_invert(double r[12], const double m[12]);
/* Largest singular value of the linear part (an upper bound, tight to
 * about 1e-12 relative). */
double m34_norm2(const double m[12]);

#endif
