/*
 * mesh.c - polyhedron() and import() of STL or OFF meshes: their points
 * and faces, and, for a closed convex mesh, its solid, the intersection
 * of its face planes (polytope.c); for a closed mesh that is not convex,
 * a union of convex cells (faces.c, cells.c).  SVG outlines are
 * refused.
 */
#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

static const osc_params params_polyhedron = {
	{ "points", "faces", "convexity", "triangles" }, 3
};
static const osc_params params_import = {
	{ "file", "layer", "origin", "scale", "convexity", "timestamp", "center",
	  "dpi" }, 1
};

/* A mesh: points (x, y, z) and faces, each a count then its indices. */
typedef struct mesh {
	double *p; size_t np, psize;
	int32_t *f; size_t nf, fsize;
} mesh;

static int push_point(mesh *m, const double v[3])
{
	if (!lex_grow((void **)&m->p, &m->psize, 3 * (m->np + 1), sizeof *m->p))
		return 0;
	memcpy(m->p + 3 * m->np++, v, 3 * sizeof *v);
	return 1;
}

static int push_index(mesh *m, int32_t i)
{
	if (!lex_grow((void **)&m->f, &m->fsize, m->nf + 1, sizeof *m->f))
		return 0;
	m->f[m->nf++] = i;
	return 1;
}

/* polyhedron(points, faces): the vectors read into m. */
static vc_status read_polyhedron(osc_parser *P, const osc_node *nd, mesh *m)
{
	int32_t v[OSC_MAXPARAM];
	vc_status st;
	if ((st = osc_bind(P, nd, &params_polyhedron, v)) != VC_OK)
		return st;
	const int32_t fv = v[1] >= 0 ? v[1] : v[3];
	if (v[0] < 0 || P->val[v[0]].kind != V_VECTOR || fv < 0
	    || P->val[fv].kind != V_VECTOR)
		return osc_error(P, VC_ERR_SYNTAX, nd->line, nd->col,
		                 "polyhedron: 'points' and 'faces' must be vectors");
	const osc_value *pv = &P->val[v[0]];
	int32_t e = pv->first;
	for (int32_t i = 0; i < pv->n; i++, e = P->val[e].next) {
		double c[3];
		if (!osc_get_numbers(P, e, 3, c))
			return osc_bad_value(P, VC_ERR_SYNTAX, e, nd,
			                     "each point must be [x, y, z]");
		if (!push_point(m, c))
			return osc_no_memory(P);
	}
	for (int32_t fe = P->val[fv].first; fe >= 0; fe = P->val[fe].next) {
		const osc_value *f = &P->val[fe];
		if (f->kind != V_VECTOR)
			return osc_bad_value(P, VC_ERR_SYNTAX, fe, nd,
			                     "each face must be a vector of indices");
		if (!push_index(m, f->n))
			return osc_no_memory(P);
		for (int32_t ie = f->first; ie >= 0; ie = P->val[ie].next) {
			const osc_value *x = &P->val[ie];
			if (x->kind != V_NUMBER || !(x->num >= 0 && x->num < pv->n)
			    || x->num != floor(x->num))
				return osc_bad_value(P, VC_ERR_RANGE, ie, nd,
				                     "a face index must be a point's");
			if (!push_index(m, (int32_t)x->num))
				return osc_no_memory(P);
		}
	}
	return VC_OK;
}

/* The next number of an STL or OFF text at *s, which moves past it. */
static int text_number(const char **s, const char *end, double *out)
{
	const char *p = *s;
	while (p < end && !(isdigit((unsigned char)*p) || *p == '-' || *p == '+' || *p == '.'))
		p++;
	if (p >= end)
		return 0;
	char buf[64];
	size_t n = 0;
	while (p < end && n + 1 < sizeof buf && !isspace((unsigned char)*p))
		buf[n++] = *p++;
	buf[n] = '\0';
	char *stop;
	*out = strtod(buf, &stop);
	*s = p;
	return stop != buf && isfinite(*out);
}

/* STL (ASCII: each 'vertex x y z'; binary: 80 bytes, a count, 50 bytes a
 * triangle) and OFF into m, every triangle its own three points. */
static int parse_mesh(const char *t, size_t len, int off, mesh *m, int *bad)
{
	const char *end = t + len;
	*bad = 0;
	if (off) {
		const char *s = t + 3;
		double nv, nf, ne, c[3];
		if (!text_number(&s, end, &nv) || !text_number(&s, end, &nf)
		    || !text_number(&s, end, &ne) || nv < 0 || nf < 0 || nv > 1e7 || nf > 1e7)
			return *bad = 1, 1;
		for (double i = 0; i < nv; i++) {
			if (!text_number(&s, end, &c[0]) || !text_number(&s, end, &c[1])
			    || !text_number(&s, end, &c[2]))
				return *bad = 1, 1;
			if (!push_point(m, c))
				return 0;
		}
		for (double i = 0; i < nf; i++) {
			double k, x;
			if (!text_number(&s, end, &k) || k < 3 || k > 1e6)
				return *bad = 1, 1;
			if (!push_index(m, (int32_t)k))
				return 0;
			for (double j = 0; j < k; j++) {
				if (!text_number(&s, end, &x) || !(x >= 0 && x < nv))
					return *bad = 1, 1;
				if (!push_index(m, (int32_t)x))
					return 0;
			}
		}
		return 1;
	}
	if (len >= 84 && memcmp(t, "solid", 5) != 0) {
		const unsigned char *u = (const unsigned char *)t;
		const uint32_t n = (uint32_t)u[80] | (uint32_t)u[81] << 8
		                 | (uint32_t)u[82] << 16 | (uint32_t)u[83] << 24;
		if ((size_t)n > (len - 84) / 50)
			return *bad = 1, 1;
		for (uint32_t i = 0; i < n; i++) {
			if (!push_index(m, 3))
				return 0;
			for (int k = 0; k < 3; k++) {
				double c[3];
				for (int a = 0; a < 3; a++) {
					float fl;
					memcpy(&fl, u + 84 + 50 * (size_t)i + 12 + 12 * (size_t)k + 4 * (size_t)a, 4);
					c[a] = fl;
				}
				if (!push_point(m, c) || !push_index(m, (int32_t)m->np - 1))
					return 0;
			}
		}
		return 1;
	}
	int k = 0;
	for (const char *s = t; s && s < end; ) {
		const char *v = strstr(s, "vertex");
		if (!v || v >= end)
			break;
		s = v + 6;
		double c[3];
		if (!text_number(&s, end, &c[0]) || !text_number(&s, end, &c[1])
		    || !text_number(&s, end, &c[2]))
			return *bad = 1, 1;
		if ((k % 3 == 0 && !push_index(m, 3)) || !push_point(m, c)
		    || !push_index(m, (int32_t)m->np - 1))
			return 0;
		k++;
	}
	*bad = k == 0 || k % 3 != 0;
	return 1;
}

/* import(file): an STL or OFF file beside the model (its name relative to
 * the model's directory, as OpenSCAD resolves it) into m; *refused for
 * what vecino does not read. */
static vc_status read_import(osc_parser *P, int32_t ni, mesh *m, int *refused)
{
	const osc_node *nd = &P->node[ni];
	int32_t v[OSC_MAXPARAM];
	vc_status st;
	*refused = 0;
	if ((st = osc_bind(P, nd, &params_import, v)) != VC_OK)
		return st;
	if (v[0] < 0 || P->val[v[0]].kind != V_STRING || P->val[v[0]].len < 2)
		return osc_error(P, VC_ERR_SYNTAX, nd->line, nd->col,
		                 "import: 'file' must be a string");
	const osc_value *fv = &P->val[v[0]];
	const char *name = fv->text + 1;
	const size_t nlen = fv->len - 2;
	const int stl = nlen > 4 && (strncmp(name + nlen - 4, ".stl", 4) == 0
	                             || strncmp(name + nlen - 4, ".STL", 4) == 0);
	const int off = nlen > 4 && (strncmp(name + nlen - 4, ".off", 4) == 0
	                             || strncmp(name + nlen - 4, ".OFF", 4) == 0);
	if (!stl && !off) {
		*refused = 1;
		return osc_refuse(P, ni, "of a file other than STL, OFF or DXF (an "
		                  "SVG outline)");
	}
	char *text = NULL;
	size_t len = 0;
	if ((st = osc_read_beside(P, nd, v[0], &text, &len)) != VC_OK)
		return st;
	double scale = 1;
	if ((st = osc_get_number(P, nd, "scale", v[3], &scale)) != VC_OK) {
		free(text);
		return st;
	}
	int bad;
	if (!parse_mesh(text ? text : "", len, off && len >= 3
	                && memcmp(text, "OFF", 3) == 0, m, &bad))
		st = osc_no_memory(P);
	else if (bad || (off && !(len >= 3 && memcmp(text, "OFF", 3) == 0)))
		st = osc_error(P, VC_ERR_SYNTAX, fv->line, fv->col,
		               "import: '%.*s' is not a mesh vecino can read",
		               (int)nlen, name);
	free(text);
	for (size_t i = 0; i < 3 * m->np; i++)
		m->p[i] *= scale;
	return st;
}

/* The file named by string value vi, relative to the model's directory
 * as OpenSCAD resolves it, read whole (caller frees *text). */
vc_status osc_read_beside(osc_parser *P, const osc_node *nd, int32_t vi,
                          char **text, size_t *len)
{
	*text = NULL;
	*len = 0;
	if (vi < 0 || P->val[vi].kind != V_STRING || P->val[vi].len < 2)
		return osc_error(P, VC_ERR_SYNTAX, nd->line, nd->col,
		                 NAMEF ": 'file' must be a string", NAMEA(nd));
	const osc_value *fv = &P->val[vi];
	const char *name = fv->text + 1;
	const size_t nlen = fv->len - 2;
	const char *slash = strrchr(P->file, '/');
	const size_t dlen = name[0] == '/' || !slash ? 0 : (size_t)(slash - P->file) + 1;
	char *path = malloc(dlen + nlen + 1);
	if (!path)
		return osc_no_memory(P);
	memcpy(path, P->file, dlen);
	memcpy(path + dlen, name, nlen);
	path[dlen + nlen] = '\0';
	FILE *f = fopen(path, "rb");
	vc_status st = VC_OK;
	if (!f || lex_read_all(f, OSC_MAXINPUT, text, len) != VC_OK)
		st = osc_error(P, VC_ERR_IO, fv->line, fv->col, NAMEF ": cannot read "
		               "'%s'", NAMEA(nd), path);
	if (f)
		fclose(f);
	free(path);
	return st;
}

/* Whether every point lies on the inner side of every face's plane (the
 * faces of a closed mesh, wound either way). */
static int convex(const mesh *m)
{
	double ext = 1;
	for (size_t i = 0; i < 3 * m->np; i++)
		ext = fmax(ext, fabs(m->p[i]));
	const double eps = 1e-9 * ext;
	for (size_t i = 0; i < m->nf; i += 1 + (size_t)m->f[i]) {
		const int32_t k = m->f[i];
		double n[3] = { 0, 0, 0 };
		for (int32_t j = 0; j < k; j++) {  /* Newell's normal */
			const double *a = m->p + 3 * m->f[i + 1 + (size_t)j];
			const double *b = m->p + 3 * m->f[i + 1 + (size_t)((j + 1) % k)];
			n[0] += (a[1] - b[1]) * (a[2] + b[2]);
			n[1] += (a[2] - b[2]) * (a[0] + b[0]);
			n[2] += (a[0] - b[0]) * (a[1] + b[1]);
		}
		const double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
		if (!(len > 0))
			continue;  /* a degenerate face says nothing */
		const double *a = m->p + 3 * m->f[i + 1];
		const double d = (n[0] * a[0] + n[1] * a[1] + n[2] * a[2]) / len;
		int above = 0, below = 0;
		for (size_t q = 0; q < m->np; q++) {
			const double e = (n[0] * m->p[3 * q] + n[1] * m->p[3 * q + 1]
			                  + n[2] * m->p[3 * q + 2]) / len - d;
			above |= e > eps, below |= e < -eps;
		}
		if (above && below)
			return 0;
	}
	return 1;
}

/* A polyhedron or imported mesh into m; *refused when it cannot be
 * read. */
static vc_status read_mesh(osc_parser *P, int32_t ni, mesh *m, int *refused)
{
	*refused = 0;
	if (osc_construct(&P->node[ni]) == K_SURFACE) {
		const size_t nref = P->nrefused;
		vc_status st = osc_surface_mesh(P, ni, &m->p, &m->np, &m->f, &m->nf);
		*refused = P->nrefused != nref;
		m->psize = 3 * m->np, m->fsize = m->nf;
		return st;
	}
	return osc_construct(&P->node[ni]) == K_POLYHEDRON
	     ? read_polyhedron(P, &P->node[ni], m)
	     : read_import(P, ni, m, refused);
}

vc_status osc_mesh_read(osc_parser *P, int32_t ni, double **p, size_t *np,
                        int32_t **f, size_t *nf, int *refused)
{
	mesh m = { NULL, 0, 0, NULL, 0, 0 };
	vc_status st = read_mesh(P, ni, &m, refused);
	if (st == VC_OK && !*refused && m.np > OSC_MAXMESH)
		st = osc_refuse(P, ni, "of more than 60000 points"), *refused = 1;
	if (st != VC_OK || *refused) {
		free(m.p), free(m.f);
		m.p = NULL, m.f = NULL, m.np = m.nf = 0;
	}
	*p = m.p, *np = m.np, *f = m.f, *nf = m.nf;
	return st;
}

/* The points of a polyhedron or imported mesh (caller frees *out);
 * *refused when it cannot be read. */
vc_status osc_mesh_points(osc_parser *P, int32_t ni, double **out,
                          size_t *n, int *convex_out, int *refused)
{
	mesh m = { NULL, 0, 0, NULL, 0, 0 };
	vc_status st = read_mesh(P, ni, &m, refused);
	*convex_out = st == VC_OK && convex(&m);
	free(m.f);
	*out = m.p;
	*n = m.np;
	if (st != VC_OK || *refused) {
		free(m.p);
		*out = NULL;
		*n = 0;
	}
	return st;
}

/* A mesh that is not convex: welded, checked closed, and cut into
 * convex cells; what is no closed solid, or too big, is refused. */
static vc_status nonconvex(osc_parser *P, int32_t ni, mesh *m, vc_solid *out)
{
	const osc_node *nd = &P->node[ni];
	int32_t *faces;
	size_t nfaces;
	const char *why;
	double bad[6];
	*out = NOTHING;
	if (!osc_mesh_faces(m->p, &m->np, m->f, m->nf, &faces, &nfaces, &why, bad))
		return osc_no_memory(P);
	if (why) {
		osc_warn(P, nd->line, nd->col, NAMEF ": the edge from (%g, %g, %g) "
		         "to (%g, %g, %g) makes the mesh no closed solid", NAMEA(nd),
		         bad[0], bad[1], bad[2], bad[3], bad[4], bad[5]);
		return osc_refuse(P, ni, why);
	}
	int big;
	vc_status st = osc_mesh_cells(P, nd, m->p, m->np, faces, nfaces, out, &big);
	free(faces);
	if (st == VC_OK && big)
		st = osc_refuse(P, ni, "that would take more than 30000 half-spaces "
		                "as convex cells");
	return st;
}

/* A convex mesh of many faces: the half-spaces of its faces' planes,
 * each facing away from the mean of the points, within the box lo..hi;
 * refused past OSC_MAXCELLS faces. */
static vc_status face_planes(osc_parser *P, const osc_node *nd, const mesh *m,
                             const double lo[3], const double hi[3], vc_solid *out)
{
	size_t nface = 0;
	double c[3] = { 0, 0, 0 };
	for (size_t i = 0; i < m->nf; i += 1 + (size_t)m->f[i])
		nface++;
	if (nface > OSC_MAXCELLS)
		return osc_refuse(P, (int32_t)(nd - P->node), "that would take more than "
		                  "30000 half-spaces as convex cells");
	for (size_t i = 0; i < m->np; i++)
		for (int a = 0; a < 3; a++)
			c[a] += m->p[3 * i + a] / (double)m->np;
	vc_solid *k = malloc((nface + 1) * sizeof *k);
	if (!k)
		return osc_no_memory(P);
	vc_status st = vc_box(P->scene, lo, hi, &k[0]);
	size_t nk = 1;
	for (size_t i = 0; i < m->nf && st == VC_OK; i += 1 + (size_t)m->f[i]) {
		double n[3];
		osc_newell(m->p, m->f + i + 1, m->f[i], n);
		const double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
		if (!(len > 0))
			continue;  /* a face of no area bounds nothing */
		const double *a = m->p + 3 * m->f[i + 1];
		double d = (n[0] * a[0] + n[1] * a[1] + n[2] * a[2]) / len;
		double u[3] = { n[0] / len, n[1] / len, n[2] / len };
		if (u[0] * c[0] + u[1] * c[1] + u[2] * c[2] > d)
			u[0] = -u[0], u[1] = -u[1], u[2] = -u[2], d = -d;
		st = vc_halfspace(P->scene, u, d, &k[nk++]);
	}
	if (st == VC_OK)
		st = vc_csg_n(P->scene, VC_INTERSECTION, k, nk, out);
	free(k);
	return st == VC_OK ? VC_OK : osc_relay(P, st, nd);
}

/* polyhedron or import: a convex mesh as its hull's planes, another as
 * a union of convex cells. */
vc_status osc_build_mesh(osc_parser *P, int32_t ni)
{
	const osc_node *nd = &P->node[ni];
	double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
	mesh m = { NULL, 0, 0, NULL, 0, 0 };
	int refused;
	P->has = 0;
	P->result = NOTHING;
	osc_box_empty(&P->resbox);
	vc_status st = read_mesh(P, ni, &m, &refused);
	if (st != VC_OK || refused || m.np == 0)
		goto done;
	if (m.np > OSC_MAXMESH) {
		st = osc_refuse(P, ni, "of more than 60000 points");
		goto done;
	}
	for (size_t i = 0; i < m.np; i++)
		for (int c = 0; c < 3; c++)
			lo[c] = fmin(lo[c], m.p[3 * i + c]), hi[c] = fmax(hi[c], m.p[3 * i + c]);
	vc_solid s = NOTHING;
	const size_t nref = P->nrefused;
	/* a convex mesh of few points is its hull; of many, its faces' planes */
	const int cvx = !P->ghost && convex(&m);
	if (cvx && m.np <= 3 * OSC_MAXHULL)
		st = osc_convex_solid(P, nd, m.p, (int32_t)(m.np < INT32_MAX ? m.np : INT32_MAX), &s);
	else if (cvx)
		st = face_planes(P, nd, &m, lo, hi, &s);
	else if (!P->ghost)
		st = nonconvex(P, ni, &m, &s);
	if (st != VC_OK || P->nrefused != nref || (!P->ghost && s == NOTHING))
		goto done;
	P->has = 1;
	P->result = s;
	osc_frame_box(P, lo, hi, &P->resbox);
done:
	free(m.p);
	free(m.f);
	return st;
}
