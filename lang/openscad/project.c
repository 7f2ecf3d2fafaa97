/*
 * project.c - projection() of planar solids onto z = 0, exactly, as a 2D
 * shape: its subtree's meshes (polyhedra, STL and OFF imports, height
 * maps, cubes)
 * under unions, moves and colours, carried to the projection's frame.
 *
 * cut = true: each face crossing z = 0 leaves a segment there (a point
 * counts as above when z > 0, so that a vertex on the plane is met once
 * by each of its edges), the segments chained into loops and filled
 * even-odd, as a DXF outline is.  cut = false: the shadow, the union of
 * the faces that look up (+z, outward), each a convex polygon once
 * flattened; the faces of a closed mesh that look up cover its shadow.
 * Round solids and CSG other than unions have no polygonal projection
 * here and are refused.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

static const osc_params params_projection = { { "cut", "convexity" }, 1 };

/* The 2D loops being made: points, counts, groups. */
typedef struct loops {
	double *xy; size_t n, size;
	int32_t *count, *group; size_t nloop, csize, gsize;
	double *seg; size_t nseg, segsize;  /* cut segments, 4 doubles each */
} loops;

/* A subtree node waiting, with its matrix. */
typedef struct pframe {
	int32_t ni;
	double m[12];
} pframe;

static void carry(const double m[12], const double *p, double q[3])
{
	for (int i = 0; i < 3; i++)
		q[i] = m[4 * i] * p[0] + m[4 * i + 1] * p[1] + m[4 * i + 2] * p[2] + m[4 * i + 3];
}

/* A flattened face (k points, x y z) that looks up, as its own loop. */
static int up_face(loops *L, const double *q, int32_t k)
{
	if (!lex_grow((void **)&L->xy, &L->size, 2 * (L->n + (size_t)k), sizeof *L->xy)
	    || !lex_grow((void **)&L->count, &L->csize, L->nloop + 1, sizeof *L->count)
	    || !lex_grow((void **)&L->group, &L->gsize, L->nloop + 1, sizeof *L->group))
		return 0;
	for (int32_t j = 0; j < k; j++)
		L->xy[2 * (L->n + (size_t)j)] = q[3 * j], L->xy[2 * (L->n + (size_t)j) + 1] = q[3 * j + 1];
	L->n += (size_t)k;
	L->count[L->nloop] = k;
	L->group[L->nloop] = (int32_t)L->nloop;
	L->nloop++;
	return 1;
}

/* The segment a face (k points) leaves on z = 0, if it crosses. */
static int cut_face(loops *L, const double *q, int32_t k)
{
	double s[4];
	int got = 0;
	for (int32_t j = 0; j < k && got < 2; j++) {
		const double *a = q + 3 * j, *b = q + 3 * ((j + 1) % k);
		if ((a[2] > 0) == (b[2] > 0))
			continue;
		const double t = a[2] / (a[2] - b[2]);
		s[2 * got] = a[0] + t * (b[0] - a[0]);
		s[2 * got + 1] = a[1] + t * (b[1] - a[1]);
		got++;
	}
	if (got < 2 || (s[0] == s[2] && s[1] == s[3]))
		return 1;
	if (!lex_grow((void **)&L->seg, &L->segsize, 4 * (L->nseg + 1), sizeof *L->seg))
		return 0;
	memcpy(L->seg + 4 * L->nseg++, s, sizeof s);
	return 1;
}

/* A mesh's points (np) and flat convex outward faces (nf ints) under m,
 * cut or flattened into L.  0 when memory is short. */
static int mesh_into(loops *L, const double m[12], const double *p, size_t np,
                     const int32_t *f, size_t nf, int cut)
{
	(void)np;
	const double det = m[0] * (m[5] * m[10] - m[6] * m[9])
	                 - m[1] * (m[4] * m[10] - m[6] * m[8])
	                 + m[2] * (m[4] * m[9] - m[5] * m[8]);
	double *q = NULL;
	size_t qsize = 0;
	int ok = 1;
	for (size_t i = 0; i < nf && ok; i += 1 + (size_t)f[i]) {
		const int32_t k = f[i];
		if (!(ok = lex_grow((void **)&q, &qsize, 3 * (size_t)k, sizeof *q)))
			break;
		for (int32_t j = 0; j < k; j++)
			carry(m, p + 3 * f[i + 1 + (size_t)j], q + 3 * j);
		if (cut) {
			ok = cut_face(L, q, k);
			continue;
		}
		double nz = 0;  /* the flattened face's signed area, twice */
		for (int32_t j = 0; j < k; j++) {
			const double *a = q + 3 * j, *b = q + 3 * ((j + 1) % k);
			nz += a[0] * b[1] - a[1] * b[0];
		}
		if ((det < 0 ? -nz : nz) > 0)
			ok = up_face(L, q, k);
	}
	free(q);
	return ok;
}

/* A mesh leaf (polyhedron, import, cube) made ready: welded, closed,
 * outward (faces.c); *why for one that is not a closed solid. */
static vc_status leaf_mesh(osc_parser *P, int32_t ni, double **p, size_t *np,
                           int32_t **f, size_t *nf, const char **why)
{
	const osc_node *nd = &P->node[ni];
	int32_t *raw = NULL;
	size_t nraw = 0;
	vc_status st = VC_OK;
	*p = NULL, *f = NULL, *np = *nf = 0, *why = NULL;
	if (osc_construct(nd) == K_CUBE) {
		static const int32_t box[30] = { 4, 0, 2, 3, 1, 4, 4, 5, 7, 6, 4, 0, 1, 5, 4,
		                                 4, 2, 6, 7, 3, 4, 0, 4, 6, 2, 4, 1, 3, 7, 5 };
		double lo[3], hi[3];
		if ((st = osc_cube_args(P, nd, lo, hi)) != VC_OK)
			return st;
		if (!(*p = malloc(24 * sizeof **p)) || !(raw = malloc(sizeof box))) {
			free(*p), *p = NULL;
			return osc_no_memory(P);
		}
		for (int c = 0; c < 8; c++)
			for (int a = 0; a < 3; a++)
				(*p)[3 * c + a] = c >> a & 1 ? hi[a] : lo[a];
		memcpy(raw, box, sizeof box);
		*np = 8, nraw = 30;
	} else {
		int refused;
		if ((st = osc_mesh_read(P, ni, p, np, &raw, &nraw, &refused)) != VC_OK
		    || refused) {
			*why = refused ? "of a mesh vecino does not read" : NULL;
			free(raw);
			return st;
		}
	}
	double bad[6];
	if (!osc_mesh_faces(*p, np, raw, nraw, f, nf, why, bad))
		st = osc_no_memory(P);
	free(raw);
	return st;
}

/* The subtree's meshes into L; *why for what cannot be projected. */
static vc_status gather(osc_parser *P, int32_t ni, int cut, loops *L,
                        const char **why)
{
	static const double id[12] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
	pframe *stack = NULL;
	size_t n = 0, size = 0;
	vc_status st = VC_OK;
	*why = NULL;
	if (!lex_grow((void **)&stack, &size, 1, sizeof *stack))
		return osc_no_memory(P);
	stack[n].ni = ni;
	memcpy(stack[n++].m, id, sizeof id);
	while (n > 0 && st == VC_OK && !*why) {
		const pframe fr = stack[--n];
		const osc_node *nd = &P->node[fr.ni];
		double m[12];
		memcpy(m, fr.m, sizeof m);
		const int kind = fr.ni == ni ? K_UNION : osc_construct(nd);
		switch (kind) {
		case K_MULTMATRIX: {
			double mm[12];
			if ((st = osc_get_matrix(P, nd, mm)) != VC_OK)
				break;
			osc_mat_mul(m, fr.m, mm);
		}
			/* fall through */
		case K_UNION: case K_COLOR: case K_RENDER:
			for (int32_t ci = nd->child; ci >= 0; ci = P->node[ci].next) {
				if (P->node[ci].mods & (MOD_DISABLE | MOD_BACKGROUND))
					continue;
				if (!lex_grow((void **)&stack, &size, n + 1, sizeof *stack)) {
					st = osc_no_memory(P);
					break;
				}
				stack[n].ni = ci;
				memcpy(stack[n++].m, m, sizeof m);
			}
			break;
		case K_CUBE: case K_POLYHEDRON: case K_IMPORT: case K_SURFACE: {
			double *p;
			int32_t *f;
			size_t np, nf;
			if (kind == K_IMPORT && osc_import_2d(P, nd)) {
				*why = "of a 2D object";
				break;
			}
			if ((st = leaf_mesh(P, fr.ni, &p, &np, &f, &nf, why)) == VC_OK
			    && !*why && !mesh_into(L, m, p, np, f, nf, cut))
				st = osc_no_memory(P);
			free(p);
			free(f);
			break;
		}
		default:
			*why = "of a construct other than meshes, cubes, unions and moves";
			break;
		}
	}
	free(stack);
	return st;
}

vc_status osc_build_projection(osc_parser *P, int32_t ni)
{
	const osc_node *nd = &P->node[ni];
	int32_t v[OSC_MAXPARAM];
	int cut = 0;
	vc_status st;
	P->has = 0;
	P->result = NOTHING;
	osc_box_empty(&P->resbox);
	if ((st = osc_bind(P, nd, &params_projection, v)) != VC_OK
	    || (st = osc_get_bool(P, nd, "cut", v[0], &cut)) != VC_OK)
		return st;
	loops L;
	memset(&L, 0, sizeof L);
	const char *why;
	st = gather(P, ni, cut, &L, &why);
	if (st == VC_OK && why)
		st = osc_refuse(P, ni, why);
	else if (st == VC_OK && cut && L.nseg > 0) {
		double *xy;
		int32_t *count, nloops;
		if (!osc_chain_segments(L.seg, L.nseg, &xy, &count, &nloops))
			st = osc_no_memory(P);
		else {
			free(L.xy), free(L.count);
			L.xy = xy, L.count = count, L.nloop = (size_t)nloops;
			L.n = 0;
			for (int32_t k = 0; k < nloops; k++)
				L.n += (size_t)count[k];
		}
	}
	if (st == VC_OK && !why && L.nloop > 0) {
		double lo[2] = { HUGE_VAL, HUGE_VAL }, hi[2] = { -HUGE_VAL, -HUGE_VAL };
		for (size_t i = 0; i < L.n; i++)
			for (int c = 0; c < 2; c++)
				lo[c] = fmin(lo[c], L.xy[2 * i + c]), hi[c] = fmax(hi[c], L.xy[2 * i + c]);
		st = osc_loops_shape(P, nd, L.xy, L.count, cut ? NULL : L.group,
		                     (int32_t)L.nloop, lo, hi);
	}
	free(L.xy);
	free(L.count);
	free(L.group);
	free(L.seg);
	return st;
}
