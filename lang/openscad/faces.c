/*
 * faces.c - a mesh made ready to be cut into convex cells (cells.c):
 * its points welded, checked closed and manifold (every edge between
 * exactly two faces, which run along it in opposite directions), turned
 * so that its faces wind counter-clockwise seen from outside (OpenSCAD's
 * polyhedron winds them the other way, STL this way), and each face that
 * is not a flat convex polygon cut into triangles by ear clipping.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

/* For qsort of point indices by their coordinates. */
static const double *sort_pts;

static int cmp_point(const void *a, const void *b)
{
	const double *p = sort_pts + 3 * *(const int32_t *)a;
	const double *q = sort_pts + 3 * *(const int32_t *)b;
	for (int c = 0; c < 3; c++)
		if (p[c] != q[c])
			return p[c] < q[c] ? -1 : 1;
	return 0;
}

/* An edge a -> b of face f, for qsort by its ends. */
typedef struct edge {
	int32_t lo, hi;    /* its ends, lo < hi */
	int dir;           /* 1 when it runs lo -> hi */
} edge;

static int cmp_edge(const void *a, const void *b)
{
	const edge *e = a, *g = b;
	if (e->lo != g->lo)
		return e->lo < g->lo ? -1 : 1;
	return e->hi != g->hi ? (e->hi < g->hi ? -1 : 1) : 0;
}

static void sub3(double r[3], const double *a, const double *b)
{
	r[0] = a[0] - b[0], r[1] = a[1] - b[1], r[2] = a[2] - b[2];
}

/* Newell's normal of the k points of loop idx (not unit). */
void osc_newell(const double *p, const int32_t *idx, int32_t k, double n[3])
{
	n[0] = n[1] = n[2] = 0;
	for (int32_t j = 0; j < k; j++) {
		const double *a = p + 3 * idx[j], *b = p + 3 * idx[(j + 1) % k];
		n[0] += (a[1] - b[1]) * (a[2] + b[2]);
		n[1] += (a[2] - b[2]) * (a[0] + b[0]);
		n[2] += (a[0] - b[0]) * (a[1] + b[1]);
	}
}

/* Whether the loop is flat (within eps of its plane) and convex. */
static int flat_convex(const double *p, const int32_t *idx, int32_t k,
                       double eps)
{
	double n[3];
	osc_newell(p, idx, k, n);
	const double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
	if (!(len > 0))
		return 0;
	const double *a0 = p + 3 * idx[0];
	const double d = (n[0] * a0[0] + n[1] * a0[1] + n[2] * a0[2]) / len;
	for (int32_t j = 0; j < k; j++) {
		const double *a = p + 3 * idx[j], *b = p + 3 * idx[(j + 1) % k];
		const double *c = p + 3 * idx[(j + 2) % k];
		if (fabs((n[0] * a[0] + n[1] * a[1] + n[2] * a[2]) / len - d) > eps)
			return 0;
		double u[3], v[3];
		sub3(u, b, a), sub3(v, c, b);
		const double t = n[0] * (u[1] * v[2] - u[2] * v[1])
		               + n[1] * (u[2] * v[0] - u[0] * v[2])
		               + n[2] * (u[0] * v[1] - u[1] * v[0]);
		if (t < -eps * len)
			return 0;
	}
	return 1;
}

/* Appends a face of k indices to out (count, then the indices). */
static int push_face(int32_t **out, size_t *n, size_t *size,
                     const int32_t *idx, int32_t k)
{
	if (!lex_grow((void **)out, size, *n + 1 + (size_t)k, sizeof **out))
		return 0;
	(*out)[(*n)++] = k;
	memcpy(*out + *n, idx, (size_t)k * sizeof *idx);
	*n += (size_t)k;
	return 1;
}

/* The loop cut into triangles by ear clipping in the plane of its
 * largest normal component (a loop that is not flat, as OpenSCAD
 * triangulates it too); 0 when memory is short. */
static int ears(const double *p, int32_t *idx, int32_t k, int32_t **out,
                size_t *n, size_t *size)
{
	double nn[3];
	osc_newell(p, idx, k, nn);
	int ax = 0;
	for (int c = 1; c < 3; c++)
		if (fabs(nn[c]) > fabs(nn[ax]))
			ax = c;
	const int u = (ax + 1) % 3, v = (ax + 2) % 3;
	const double sgn = nn[ax] < 0 ? -1 : 1;
	while (k > 3) {
		int32_t best = -1;
		for (int32_t j = 0; j < k && best < 0; j++) {
			const double *a = p + 3 * idx[(j + k - 1) % k], *b = p + 3 * idx[j];
			const double *c = p + 3 * idx[(j + 1) % k];
			const double cr = sgn * ((b[u] - a[u]) * (c[v] - b[v])
			                         - (b[v] - a[v]) * (c[u] - b[u]));
			if (cr <= 0)
				continue;  /* a reflex corner is no ear */
			int inside = 0;
			for (int32_t q = 0; q < k && !inside; q++) {
				const double *x = p + 3 * idx[q];
				if (x == a || x == b || x == c)
					continue;
				const double s1 = sgn * ((b[u] - a[u]) * (x[v] - a[v]) - (b[v] - a[v]) * (x[u] - a[u]));
				const double s2 = sgn * ((c[u] - b[u]) * (x[v] - b[v]) - (c[v] - b[v]) * (x[u] - b[u]));
				const double s3 = sgn * ((a[u] - c[u]) * (x[v] - c[v]) - (a[v] - c[v]) * (x[u] - c[u]));
				inside = s1 >= 0 && s2 >= 0 && s3 >= 0;
			}
			if (!inside)
				best = j;
		}
		if (best < 0)
			best = 0;  /* no clean ear (a twisted loop): clip any */
		const int32_t tri[3] = { idx[(best + k - 1) % k], idx[best],
		                         idx[(best + 1) % k] };
		if (!push_face(out, n, size, tri, 3))
			return 0;
		memmove(idx + best, idx + best + 1, (size_t)(k - best - 1) * sizeof *idx);
		k--;
	}
	return push_face(out, n, size, idx, k);
}

/* The mesh's np points welded in place (equal coordinates become one
 * point) and its faces (nf ints: count, then indices) rewritten over the
 * welded points, outward, each a flat convex polygon, into *out; *why
 * says what is wrong with a mesh that is not closed, or 0 on memory. */
int osc_mesh_faces(double *p, size_t *np, const int32_t *f, size_t nf,
                   int32_t **out, size_t *nout, const char **why,
                   double bad[6])
{
	*out = NULL, *nout = 0, *why = NULL;
	size_t osize = 0, n = *np;
	int32_t *order = malloc((n ? n : 1) * sizeof *order);
	int32_t *map = malloc((n ? n : 1) * sizeof *map);
	int32_t *loop = NULL;
	edge *e = NULL;
	int ok = 0;
	if (!order || !map)
		goto done;
	for (size_t i = 0; i < n; i++)
		order[i] = (int32_t)i;
	sort_pts = p;
	qsort(order, n, sizeof *order, cmp_point);
	size_t m = 0;
	for (size_t i = 0; i < n; i++) {
		if (i == 0 || cmp_point(&order[i - 1], &order[i]) != 0)
			m++;
		map[order[i]] = (int32_t)m - 1;
	}
	/* the welded points, in the order of their coordinates */
	double *w = malloc((m ? 3 * m : 1) * sizeof *w);
	if (!w)
		goto done;
	for (size_t i = 0; i < n; i++)
		memcpy(w + 3 * (size_t)map[order[i]], p + 3 * (size_t)order[i],
		       3 * sizeof *p);
	memcpy(p, w, 3 * m * sizeof *p);
	free(w);
	*np = m;
	double ext = 1;
	for (size_t i = 0; i < 3 * m; i++)
		ext = fmax(ext, fabs(p[i]));
	const double eps = 1e-9 * ext;
	/* the faces over the welded points, repeats of a point dropped */
	size_t ne, nloop = 0, loopsize = 0;
	for (size_t i = 0; i < nf; i += 1 + (size_t)f[i]) {
		const int32_t k = f[i];
		if (!lex_grow((void **)&loop, &loopsize, (size_t)k + 1, sizeof *loop))
			goto done;
		nloop = 0;
		for (int32_t j = 0; j < k; j++) {
			const int32_t q = map[f[i + 1 + (size_t)j]];
			if (nloop == 0 || loop[nloop - 1] != q)
				loop[nloop++] = q;
		}
		while (nloop > 1 && loop[nloop - 1] == loop[0])
			nloop--;
		if (nloop < 3)
			continue;  /* a face with no area */
		if (flat_convex(p, loop, (int32_t)nloop, eps)) {
			if (!push_face(out, nout, &osize, loop, (int32_t)nloop))
				goto done;
		} else if (!ears(p, loop, (int32_t)nloop, out, nout, &osize))
			goto done;
	}
	/* every edge between two faces that run along it both ways */
	e = malloc((*nout ? *nout : 1) * sizeof *e);
	if (!e)
		goto done;
	ne = 0;
	double vol = 0;
	for (size_t i = 0; i < *nout; i += 1 + (size_t)(*out)[i]) {
		const int32_t k = (*out)[i], *idx = *out + i + 1;
		for (int32_t j = 0; j < k; j++) {
			const int32_t a = idx[j], b = idx[(j + 1) % k];
			e[ne].lo = a < b ? a : b, e[ne].hi = a < b ? b : a, e[ne].dir = a < b;
			ne++;
		}
		for (int32_t j = 1; j + 1 < k; j++) {  /* signed volume, by fans */
			const double *a = p + 3 * idx[0], *b = p + 3 * idx[j], *c = p + 3 * idx[j + 1];
			vol += a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2])
			     + a[2] * (b[0] * c[1] - b[1] * c[0]);
		}
	}
	qsort(e, ne, sizeof *e, cmp_edge);
	for (size_t i = 0; i < ne && !*why; ) {
		size_t j = i;
		while (j < ne && cmp_edge(&e[i], &e[j]) == 0)
			j++;
		if (j - i != 2 || e[i].dir == e[i + 1].dir) {
			*why = j - i == 1 ? "that is not closed (an edge of one face)"
			     : j - i == 2 ? "whose faces do not wind alike (an edge both "
			                    "faces run the same way)"
			     : "that is not manifold (an edge of more than two faces)";
			memcpy(bad, p + 3 * (size_t)e[i].lo, 3 * sizeof *bad);
			memcpy(bad + 3, p + 3 * (size_t)e[i].hi, 3 * sizeof *bad);
		}
		i = j;
	}
	if (!*why && !(fabs(vol) > 0))
		*why = "that encloses no volume";
	if (!*why && vol < 0)  /* wound inward: turn every face */
		for (size_t i = 0; i < *nout; i += 1 + (size_t)(*out)[i])
			for (int32_t a = 0, b = (*out)[i] - 1; a < b; a++, b--) {
				const int32_t t = (*out)[i + 1 + (size_t)a];
				(*out)[i + 1 + (size_t)a] = (*out)[i + 1 + (size_t)b];
				(*out)[i + 1 + (size_t)b] = t;
			}
	ok = 1;
done:
	free(order);
	free(map);
	free(loop);
	free(e);
	if (!ok || *why) {
		free(*out);
		*out = NULL, *nout = 0;
	}
	return ok;
}
