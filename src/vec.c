/* vec.c - the affine-map helpers of vec.h that are too big to inline. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "vec.h"

/* ilogb(x) for finite non-zero x, from the exponent bits when x is
 * normal: the libm call was a fifth of compiling a million spheres. */
static int exponent_of(double x)
{
	uint64_t b;
	memcpy(&b, &x, sizeof b);
	int e = (int)(b >> 52 & 0x7ff);
	return e != 0 ? e - 1023 : ilogb(x);
}


/* v3_normalize where the square of the length over- or underflows, or
 * is 0 or not a number. */
double v3_normalize_far(double a[3])
{
	double m = fmax(fabs(a[0]), fmax(fabs(a[1]), fabs(a[2])));
	if (!(m > 0) || !isfinite(m))
		return m > 0 || m != m ? m : 0;
	int e = ilogb(m);
	double b[3] = { scalbn(a[0], -e), scalbn(a[1], -e), scalbn(a[2], -e) };
	double lb = v3_len(b);
	v3_scale(a, b, 1.0 / lb);
	return scalbn(lb, e);
}

void m34_identity(double m[12])
{
	static const double id[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
	memcpy(m, id, sizeof id);
}

void m34_mul(double r[12], const double a[12], const double b[12])
{
	/* the sums in the order of the loops they were written as (from
	 * 0.0, or the translation, then k = 0, 1, 2), spelt out: the loops
	 * with their test of the last column cost four times as much */
	double t[12];
	for (int i = 0; i < 3; i++) {
		const double *ai = &a[i * 4];
		for (int j = 0; j < 3; j++) {
			double v = 0.0;
			v += ai[0] * b[j];
			v += ai[1] * b[4 + j];
			v += ai[2] * b[8 + j];
			t[i * 4 + j] = v;
		}
		double v = ai[3];
		v += ai[0] * b[3];
		v += ai[1] * b[7];
		v += ai[2] * b[11];
		t[i * 4 + 3] = v;
	}
	memcpy(r, t, sizeof t);
}

int m34_invert(double r[12], const double m[12])
{
	/* Each row scaled by a power of two (exactly) so that its largest
	 * entry lies in [1, 2): the cofactors and the determinant neither
	 * overflow nor underflow whatever the map's scale, and the inverse of
	 * the scaled map gives the map's by scaling its columns back. */
	double q[9];
	int ex[3];
	for (int i = 0; i < 3; i++) {
		const double *row = &m[i * 4];
		double mx = fmax(fabs(row[0]), fmax(fabs(row[1]), fabs(row[2])));
		if (!(mx > 0) || !isfinite(mx) || !isfinite(row[3]))
			return 0;
		ex[i] = exponent_of(mx);
		for (int j = 0; j < 3; j++)
			q[i * 3 + j] = times_pow2(row[j], -ex[i]);
	}
	double a = q[0], b = q[1], c = q[2];
	double d = q[3], e = q[4], f = q[5];
	double g = q[6], h = q[7], i = q[8];
	double A = e * i - f * h, B = f * g - d * i, C = d * h - e * g;
	double det = a * A + b * B + c * C;
	/* Singular in doubles: a volume factor det(M) = det(D M) 2^-sum(ex)
	 * below the least normal double (DBL_MIN = 2^-1022), as for a
	 * uniform scale under 1e-102.  No upper bound: a scale of 1e300 is
	 * invertible, the scene's extent refuses what it makes too large. */
	if (!(fabs(det) > 0) || !isfinite(det) ||
	    exponent_of(det) + ex[0] + ex[1] + ex[2] < -1022)
		return 0;
	double k = 1.0 / det;
	double t[12];
	t[0] = A * k;  t[1] = (c * h - b * i) * k;  t[2] = (b * f - c * e) * k;
	t[4] = B * k;  t[5] = (a * i - c * g) * k;  t[6] = (c * d - a * f) * k;
	t[8] = C * k;  t[9] = (b * g - a * h) * k;  t[10] = (a * e - b * d) * k;
	/* inverse of D M is M^-1 D^-1: column j of it times 2^-ex[j] */
	for (int row = 0; row < 3; row++)
		for (int j = 0; j < 3; j++)
			t[row * 4 + j] = times_pow2(t[row * 4 + j], -ex[j]);
	for (int row = 0; row < 3; row++) {
		const double *w = &t[row * 4];
		t[row * 4 + 3] = -(w[0] * m[3] + w[1] * m[7] + w[2] * m[11]);
	}
	for (int j = 0; j < 12; j++)
		if (!isfinite(t[j]))
			return 0;
	/* Conditioning, relatively: the inverse must give the identity back.
	 * Independent of the map's scale, exact for diagonal maps and for
	 * shears whose inverse is exact; a map squashing space by 1e-20
	 * relative misses it by far. */
	for (int row = 0; row < 3; row++)
		for (int j = 0; j < 3; j++) {
			double v = t[row * 4] * m[j] + t[row * 4 + 1] * m[4 + j] +
			           t[row * 4 + 2] * m[8 + j];
			if (!(fabs(v - (row == j)) <= 1e-8))
				return 0;
		}
	for (int j = 0; j < 12; j++)
		r[j] = t[j];
	return 1;
}

double m34_norm2(const double m[12])
{
	/* Largest eigenvalue of S = L^T L by cyclic Jacobi rotations.  The
	 * closed (trigonometric) form loses half the digits when the two
	 * largest eigenvalues nearly coincide, and can then fall below the
	 * true value by 1e-9 relative; Jacobi keeps every eigenvalue within a
	 * few ulps of the largest whatever their spacing. */
	double s[3][3];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			s[i][j] = m[i] * m[j] + m[4 + i] * m[4 + j] +
			          m[8 + i] * m[8 + j];
	for (int sweep = 0; sweep < 16; sweep++) {
		double off = s[0][1] * s[0][1] + s[0][2] * s[0][2] +
		             s[1][2] * s[1][2];
		double dia = s[0][0] * s[0][0] + s[1][1] * s[1][1] +
		             s[2][2] * s[2][2];
		if (!(off > 1e-36 * dia))
			break;
		for (int p = 0; p < 2; p++)
			for (int q = p + 1; q < 3; q++) {
				if (s[p][q] == 0)
					continue;
				/* the rotation that zeroes s[p][q], by its smaller
				 * angle (Rutishauser's form) */
				double th = (s[q][q] - s[p][p]) / (2 * s[p][q]);
				double t = 1 / (fabs(th) + sqrt(th * th + 1));
				if (th < 0)
					t = -t;
				if (!isfinite(th))
					t = 0.5 / th;
				double c = 1 / sqrt(t * t + 1), sn = t * c;
				for (int k = 0; k < 3; k++) {
					double x = s[k][p], y = s[k][q];
					s[k][p] = c * x - sn * y;
					s[k][q] = sn * x + c * y;
				}
				for (int k = 0; k < 3; k++) {
					double x = s[p][k], y = s[q][k];
					s[p][k] = c * x - sn * y;
					s[q][k] = sn * x + c * y;
				}
			}
	}
	double lmax = fmax(0.0, fmax(s[0][0], fmax(s[1][1], s[2][2])));
	return sqrt(lmax) * (1 + 1e-12);
}
