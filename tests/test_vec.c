/*
 * test_vec.c - the vector and affine-map helpers of vec.h: products and
 * inverses of random maps checked against the identity, singular maps
 * rejected, the spectral norm bound checked against a brute-force search
 * and against maps whose singular values are known by construction, and
 * the small vector operations on hand-worked values.
 */
#include <float.h>
#include <string.h>

#include "testutil.h"
#include "vec.h"

/* Largest |a_ij - b_ij| over the linear parts and, separately scaled, the
 * translations. */
static double lin_diff(const double a[12], const double b[12])
{
	double worst = 0;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			worst = fmax(worst, fabs(a[i * 4 + j] - b[i * 4 + j]));
	return worst;
}

static void check_identity(const double m[12], double eps, double tscale)
{
	double id[12];
	m34_identity(id);
	double d = lin_diff(m, id);
	if (!(d <= eps))
		fail_msg("linear part differs from I by %g (limit %g)", d, eps);
	for (int i = 0; i < 3; i++)
		if (!(fabs(m[i * 4 + 3]) <= eps * tscale))
			fail_msg("translation %d is %g (limit %g)", i, m[i * 4 + 3],
			         eps * tscale);
}

/* ---- m34_identity / m34_mul ---------------------------------------------- */

static void test_identity(void **state)
{
	(void)state;
	double m[12];
	memset(m, 0x55, sizeof m);
	m34_identity(m);
	static const double want[12] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
	assert_memory_equal(m, want, sizeof want);
}

/* Hand-worked: a = translate(1,2,3), b = scale(2,3,4).  a b maps p to
 * (2x+1, 3y+2, 4z+3); b a maps p to (2(x+1), 3(y+2), 4(z+3)). */
static void test_mul_hand(void **state)
{
	(void)state;
	double a[12] = { 1, 0, 0, 1, 0, 1, 0, 2, 0, 0, 1, 3 };
	double b[12] = { 2, 0, 0, 0, 0, 3, 0, 0, 0, 0, 4, 0 };
	double ab[12], ba[12];
	m34_mul(ab, a, b);
	m34_mul(ba, b, a);
	static const double want_ab[12] = { 2, 0, 0, 1, 0, 3, 0, 2, 0, 0, 4, 3 };
	static const double want_ba[12] = { 2, 0, 0, 2, 0, 3, 0, 6, 0, 0, 4, 12 };
	assert_memory_equal(ab, want_ab, sizeof want_ab);
	assert_memory_equal(ba, want_ba, sizeof want_ba);

	/* a non-diagonal product: a rotation of 90 degrees about z after a
	 * shear x += y, and a translation that the rotation turns */
	double rz[12] = { 0, -1, 0, 5, 1, 0, 0, 6, 0, 0, 1, 7 };
	double sh[12] = { 1, 1, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0 };
	double r[12];
	m34_mul(r, rz, sh);
	/* rz (sh p) = rz (x + y + 1, y, z) = (-y + 5, x + y + 1 + 6, z + 7) */
	static const double want_r[12] = { 0, -1, 0, 5, 1, 1, 0, 7, 0, 0, 1, 7 };
	assert_memory_equal(r, want_r, sizeof want_r);
}

/* (a b) p == a (b p) for random maps and points, including when the result
 * aliases an operand (scene.c composes rotations in place). */
static void test_mul_random(void **state)
{
	(void)state;
	uint64_t rng = 0x9E3779B97F4A7C15ull;
	for (int it = 0; it < 2000; it++) {
		double a[12], b[12], ab[12], p[3], q1[3], q2[3], tmp[3];
		tu_affine(&rng, a, 0.1, 10, 100, NULL);
		tu_affine(&rng, b, 0.1, 10, 100, NULL);
		for (int k = 0; k < 3; k++)
			p[k] = tu_uniform(&rng, -50, 50);
		m34_mul(ab, a, b);
		m34_point(q1, ab, p);
		m34_point(tmp, b, p);
		m34_point(q2, a, tmp);
		double sc = 1e-12 * (100 * 100 + 10 * 100 + 100);
		for (int k = 0; k < 3; k++)
			assert_near(q1[k], q2[k], sc);

		double alias[12];
		memcpy(alias, b, sizeof alias);
		m34_mul(alias, a, alias);
		assert_memory_equal(alias, ab, sizeof ab);
		memcpy(alias, a, sizeof alias);
		m34_mul(alias, alias, b);
		assert_memory_equal(alias, ab, sizeof ab);
	}
}

/* ---- m34_invert ----------------------------------------------------------- */

static void test_invert_hand(void **state)
{
	(void)state;
	/* p' = (2x + 1, 4y - 2, -8z + 3): inverse ((x-1)/2, (y+2)/4, (3-z)/8) */
	double m[12] = { 2, 0, 0, 1, 0, 4, 0, -2, 0, 0, -8, 3 };
	double inv[12];
	assert_int_equal(m34_invert(inv, m), 1);
	static const double want[12] = { 0.5, 0, 0, -0.5, 0, 0.25, 0, 0.5,
	                                 0, 0, -0.125, 0.375 };
	for (int i = 0; i < 12; i++)
		assert_near(inv[i], want[i], 0);

	/* a rotation's inverse is its transpose */
	double rz[12] = { 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0 };
	assert_int_equal(m34_invert(inv, rz), 1);
	static const double want_rz[12] = { 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0 };
	for (int i = 0; i < 12; i++)
		assert_near(inv[i], want_rz[i], 0);

	/* in place */
	double a[12] = { 2, 0, 0, 1, 0, 4, 0, -2, 0, 0, -8, 3 };
	assert_int_equal(m34_invert(a, a), 1);
	for (int i = 0; i < 12; i++)
		assert_near(a[i], want[i], 0);
}

/* M inv(M) = inv(M) M = I within 1e-12 for random maps whose condition
 * number is at most 100 (singular values in [0.1, 10]); the translation is
 * checked relative to its size.  Also p = inv(M) (M p). */
static void test_invert_random(void **state)
{
	(void)state;
	uint64_t rng = 12345;
	for (int it = 0; it < 20000; it++) {
		double m[12], inv[12], r[12], s[3];
		double tmax = it % 2 ? 1000 : 1;
		tu_affine(&rng, m, 0.1, 10, tmax, s);
		assert_int_equal(m34_invert(inv, m), 1);
		m34_mul(r, m, inv);
		check_identity(r, 1e-12, tmax);
		m34_mul(r, inv, m);
		check_identity(r, 1e-12, tmax);
		double p[3], q[3], back[3];
		for (int k = 0; k < 3; k++)
			p[k] = tu_uniform(&rng, -10, 10);
		m34_point(q, m, p);
		m34_point(back, inv, q);
		for (int k = 0; k < 3; k++)
			assert_near(back[k], p[k], 1e-12 * (10 + tmax * 10));
	}
	/* general random matrices too, against the bound cond * eps */
	for (int it = 0; it < 20000; it++) {
		double m[12], inv[12], r[12];
		for (int i = 0; i < 12; i++)
			m[i] = tu_uniform(&rng, -1, 1);
		if (!m34_invert(inv, m))
			continue;
		double na = 0, ni = 0;
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++) {
				na = fmax(na, fabs(m[i * 4 + j]));
				ni = fmax(ni, fabs(inv[i * 4 + j]));
			}
		double cond = 9 * na * ni;
		if (cond > 1e6)
			continue;
		m34_mul(r, m, inv);
		check_identity(r, 64 * DBL_EPSILON * cond, 1 + ni);
	}
}

/* Uniform scale does not matter: the test is relative. */
static void test_invert_scale_free(void **state)
{
	(void)state;
	const double ks[] = { 1e-100, 1e-30, 1e-6, 1, 1e6, 1e30, 1e90 };
	for (size_t i = 0; i < sizeof ks / sizeof ks[0]; i++) {
		double k = ks[i];
		double m[12] = { k, 0, 0, 1, 0, 2 * k, 0, 0, 0, 0.5 * k, k, 0 };
		double inv[12], r[12];
		assert_int_equal(m34_invert(inv, m), 1);
		m34_mul(r, m, inv);
		check_identity(r, 1e-15, 1);
		assert_near(inv[0], 1 / k, 1e-15 / k);
	}
}

static void test_invert_singular(void **state)
{
	(void)state;
	double inv[12];
	/* zero scale on one axis, each axis in turn */
	for (int ax = 0; ax < 3; ax++) {
		double m[12] = { 2, 0, 0, 1, 0, 3, 0, 2, 0, 0, 4, 3 };
		m[ax * 5] = 0;
		memset(inv, 0x7f, sizeof inv);
		double keep[12];
		memcpy(keep, inv, sizeof keep);
		assert_int_equal(m34_invert(inv, m), 0);
		/* a rejected inverse leaves the output alone */
		assert_memory_equal(inv, keep, sizeof keep);
	}
	double zero[12] = { 0 };
	assert_int_equal(m34_invert(inv, zero), 0);
	/* rank 2: the third row is the sum of the first two */
	double r2[12] = { 1, 2, 3, 0, 4, 5, 6, 0, 5, 7, 9, 0 };
	assert_int_equal(m34_invert(inv, r2), 0);
	/* rank 1 */
	double r1[12] = { 1, 2, 3, 0, 2, 4, 6, 0, -3, -6, -9, 0 };
	assert_int_equal(m34_invert(inv, r1), 0);
	/* a rotation with one axis squashed to 1e-20 relative */
	uint64_t rng = 99;
	for (int it = 0; it < 100; it++) {
		double a[12], b[12], m[12];
		tu_rotation(&rng, a);
		tu_rotation(&rng, b);
		double d[12] = { 3, 0, 0, 0, 0, 1e-20 * 3, 0, 0, 0, 0, 3, 0 };
		m34_mul(m, d, b);
		m34_mul(m, a, m);
		assert_int_equal(m34_invert(inv, m), 0);
	}
	/* non-finite entries */
	double nf[12] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
	nf[5] = INFINITY;
	assert_int_equal(m34_invert(inv, nf), 0);
	nf[5] = NAN;
	assert_int_equal(m34_invert(inv, nf), 0);
}

/* ---- m34_norm2 ------------------------------------------------------------ */

static double mv_len(const double m[12], const double v[3])
{
	double r[3];
	m34_vector(r, m, v);
	return v3_len(r);
}

/* A lower bound of max |M v| over unit v: the best of many random unit
 * vectors (*sampled), then that vector polished by the power method with
 * S^(2^k), S = M^T M, squared 60 times; |M v| at the polished v is
 * attained, so still a lower bound, and it converges whatever the gap
 * between the two largest singular values. */
static double brute_norm(uint64_t *rng, const double m[12], double *sampled)
{
	double best = 0, bv[3] = { 1, 0, 0 };
	for (int i = 0; i < 4000; i++) {
		double v[3];
		tu_unit(rng, v);
		double l = mv_len(m, v);
		if (l > best) {
			best = l;
			v3_copy(bv, v);
		}
	}
	*sampled = best;
	double p[3][3], q[3][3];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			p[i][j] = m[i] * m[j] + m[4 + i] * m[4 + j] + m[8 + i] * m[8 + j];
	for (int it = 0; it < 60; it++) {
		double big = 0;
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++) {
				q[i][j] = p[i][0] * p[0][j] + p[i][1] * p[1][j] +
				          p[i][2] * p[2][j];
				big = fmax(big, fabs(q[i][j]));
			}
		if (!(big > 0))
			return best;
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				p[i][j] = q[i][j] / big;
	}
	for (int round = 0; round < 3; round++) {
		double v[3];
		for (int i = 0; i < 3; i++)
			v[i] = p[i][0] * bv[0] + p[i][1] * bv[1] + p[i][2] * bv[2];
		if (!(v3_normalize(v) > 0))
			break;
		v3_copy(bv, v);
		best = fmax(best, mv_len(m, bv));
	}
	return best;
}

static void test_norm2_brute(void **state)
{
	(void)state;
	uint64_t rng = 777;
	for (int it = 0; it < 400; it++) {
		double m[12];
		if (it % 2) {
			for (int i = 0; i < 12; i++)
				m[i] = tu_uniform(&rng, -3, 3);
		} else {
			tu_affine(&rng, m, 0.01, 100, 5, NULL);
		}
		double sampled, polished = brute_norm(&rng, m, &sampled);
		double n = m34_norm2(m);
		if (!(n >= polished))
			fail_msg("norm2 %.17g below a reached |Mv| %.17g", n, polished);
		if (!(n <= polished * (1 + 1e-9)))
			fail_msg("norm2 %.17g above max |Mv| %.17g by more than 1e-9",
			         n, polished);
		assert_true(sampled <= polished);
	}
}

/* R1 diag(s) R2 has spectral norm max |s_i| exactly: check the bound, with
 * repeated and nearly repeated singular values (the trigonometric method's
 * awkward cases). */
static void test_norm2_known(void **state)
{
	(void)state;
	uint64_t rng = 4242;
	const double sets[][3] = {
		{ 3, 2, 1 }, { 2, 2, 2 }, { 5, 5, 1 }, { 1, 5, 5 }, { 7, 1e-3, 1e-3 },
		{ 1, 1 + 1e-9, 1 - 1e-9 }, { 1e-8, 1e-8, 1e-8 }, { 1e8, 1, 1e-8 },
		{ 0.3, -4, 2 },
	};
	for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++) {
		double want = fmax(fabs(sets[k][0]),
		                   fmax(fabs(sets[k][1]), fabs(sets[k][2])));
		/* axis-aligned first: the p1 == 0 path */
		double d[12] = { sets[k][0], 0, 0, 9, 0, sets[k][1], 0, 9,
		                 0, 0, sets[k][2], 9 };
		double n = m34_norm2(d);
		assert_true(n >= want);
		assert_true(n <= want * (1 + 1e-9));
		for (int it = 0; it < 200; it++) {
			double a[12], b[12], m[12];
			tu_rotation(&rng, a);
			tu_rotation(&rng, b);
			m34_mul(m, d, b);
			m34_mul(m, a, m);
			n = m34_norm2(m);
			/* rounding of the product: a few ulps of the largest value */
			if (!(n >= want * (1 - 1e-14)))
				fail_msg("set %zu: norm2 %.17g < %.17g", k, n, want);
			if (!(n <= want * (1 + 1e-9)))
				fail_msg("set %zu: norm2 %.17g > %.17g", k, n, want);
			double sampled, polished = brute_norm(&rng, m, &sampled);
			assert_true(n >= polished);
		}
	}
	double zero[12] = { 0 };
	assert_true(m34_norm2(zero) >= 0);
	assert_true(m34_norm2(zero) < 1e-100);
}

/* The two largest singular values nearly equal (relative gap 1e-16 to
 * 1): the closed trigonometric form loses half its digits there and fell
 * up to 3e-9 below the true norm, which is then no bound at all. */
static void test_norm2_near_double(void **state)
{
	(void)state;
	uint64_t rng = 5150;
	for (int it = 0; it < 20000; it++) {
		double a[12], b[12], m[12];
		tu_rotation(&rng, a);
		tu_rotation(&rng, b);
		double k = tu_uniform(&rng, 1, 10);
		double gap = pow(10, -tu_uniform(&rng, 0, 16));
		double d[12] = { k, 0, 0, 0, 0, k * (1 + gap), 0, 0,
		                 0, 0, tu_uniform(&rng, 0, k), 0 };
		m34_mul(m, d, b);
		m34_mul(m, a, m);
		double want = k * (1 + gap), n = m34_norm2(m);
		if (!(n >= want * (1 - 1e-14)) || !(n <= want * (1 + 1e-9)))
			fail_msg("gap %g: norm2 %.17g, singular value %.17g", gap, n,
			         want);
	}
}

/* ---- small vector operations ---------------------------------------------- */

static void test_vector_basics(void **state)
{
	(void)state;
	double x[3] = { 1, 0, 0 }, y[3] = { 0, 1, 0 }, z[3] = { 0, 0, 1 }, r[3];
	v3_cross(r, x, y);
	assert_memory_equal(r, z, sizeof z);
	v3_cross(r, y, z);
	assert_memory_equal(r, x, sizeof x);
	v3_cross(r, z, x);
	assert_memory_equal(r, y, sizeof y);
	v3_cross(r, y, x);
	assert_near(r[2], -1, 0);

	double a[3] = { 1, 2, 3 }, b[3] = { 4, -5, 6 };
	/* (2*6 - 3*(-5), 3*4 - 1*6, 1*(-5) - 2*4) = (27, 6, -13) */
	v3_cross(r, a, b);
	assert_near(r[0], 27, 0);
	assert_near(r[1], 6, 0);
	assert_near(r[2], -13, 0);
	assert_near(v3_dot(r, a), 0, 0);
	assert_near(v3_dot(r, b), 0, 0);
	assert_near(v3_dot(a, b), 4 - 10 + 18, 0);
	/* the result may alias an operand */
	double c[3] = { 1, 2, 3 };
	v3_cross(c, c, b);
	assert_memory_equal(c, r, sizeof r);
	double d[3] = { 4, -5, 6 };
	v3_cross(d, a, d);
	assert_memory_equal(d, r, sizeof r);
	v3_cross(r, a, a);
	assert_near(v3_len(r), 0, 0);

	double v[3] = { 3, 4, 12 };
	assert_near(v3_len(v), 13, 0);
	assert_near(v3_normalize(v), 13, 0);
	assert_near(v[0], 3.0 / 13, 1e-16);
	assert_near(v[1], 4.0 / 13, 1e-16);
	assert_near(v[2], 12.0 / 13, 1e-16);
	assert_near(v3_len(v), 1, 1e-15);
	double zv[3] = { 0, 0, 0 };
	assert_near(v3_normalize(zv), 0, 0);
	assert_near(zv[0], 0, 0);
	assert_near(zv[1], 0, 0);
	assert_near(zv[2], 0, 0);

	double p[3] = { 1, 1, 1 }, q[3] = { 4, 5, 13 };
	assert_near(v3_dist(p, q), 13, 0);
	v3_madd(r, p, 2, q);
	assert_near(r[0], 9, 0);
	assert_near(r[1], 11, 0);
	assert_near(r[2], 27, 0);
	assert_true(v3_finite(p));
	q[1] = NAN;
	assert_false(v3_finite(q));
	q[1] = -INFINITY;
	assert_false(v3_finite(q));
}

/* m34_vector ignores the translation, m34_point applies it, and
 * m34_tvector is the transpose: (M v).w == v.(M^T w). */
static void test_map_vectors(void **state)
{
	(void)state;
	double m[12] = { 1, 2, 3, 10, 4, 5, 6, 20, 7, 8, 9, 30 };
	double v[3] = { 1, -1, 2 }, r[3];
	m34_vector(r, m, v);
	assert_near(r[0], 1 - 2 + 6, 0);
	assert_near(r[1], 4 - 5 + 12, 0);
	assert_near(r[2], 7 - 8 + 18, 0);
	m34_point(r, m, v);
	assert_near(r[0], 15, 0);
	assert_near(r[1], 31, 0);
	assert_near(r[2], 47, 0);
	m34_tvector(r, m, v);
	assert_near(r[0], 1 - 4 + 14, 0);
	assert_near(r[1], 2 - 5 + 16, 0);
	assert_near(r[2], 3 - 6 + 18, 0);
	/* aliasing */
	double a[3] = { 1, -1, 2 };
	m34_point(a, m, a);
	assert_near(a[2], 47, 0);

	uint64_t rng = 31337;
	for (int it = 0; it < 1000; it++) {
		double mm[12], x[3], w[3], mx[3], mtw[3];
		tu_affine(&rng, mm, 0.1, 10, 10, NULL);
		tu_unit(&rng, x);
		tu_unit(&rng, w);
		m34_vector(mx, mm, x);
		m34_tvector(mtw, mm, w);
		assert_near(v3_dot(mx, w), v3_dot(x, mtw), 1e-13);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_identity),
		cmocka_unit_test(test_mul_hand),
		cmocka_unit_test(test_mul_random),
		cmocka_unit_test(test_invert_hand),
		cmocka_unit_test(test_invert_random),
		cmocka_unit_test(test_invert_scale_free),
		cmocka_unit_test(test_invert_singular),
		cmocka_unit_test(test_norm2_brute),
		cmocka_unit_test(test_norm2_known),
		cmocka_unit_test(test_norm2_near_double),
		cmocka_unit_test(test_vector_basics),
		cmocka_unit_test(test_map_vectors),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
