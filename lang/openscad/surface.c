/*
 * surface.c - surface(): a height map as OpenSCAD 2021.01 meshes it,
 * for mesh.c (a solid, as convex cells) and project.c (its sections).
 *
 * The heights come from a .dat text (rows of numbers; blank lines and
 * lines starting with '#' skipped; a token that is no number ends the
 * reading) or a PNG, whose pixel (x, y) of an image h high is the height
 * 100 / 255 of its luma 0.2126 R + 0.7152 G + 0.0722 B (8-bit values;
 * invert = true takes 1 - luma, as OpenSCAD does) at row h - 1 - y.
 * Height v at row i, column j stands at (j, i, v), moved by half the
 * grid back when centred.  Each cell is four triangles to its centre,
 * at the mean of its corners; the sides go down to the bottom, at the
 * least of 0 and the lowest height less 1, which is one polygon.  Faces
 * run counter-clockwise seen from outside.
 */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <png.h>

#include "osc.h"

static const osc_params params_surface = {
	{ "file", "center", "invert", "convexity", "timestamp" }, 1
};

/* The mesh being made: every face's points its own (welded later). */
typedef struct smesh {
	double *p; size_t np, psize;
	int32_t *f; size_t nf, fsize;
} smesh;

static int vertex(smesh *m, double x, double y, double z)
{
	if (!lex_grow((void **)&m->p, &m->psize, 3 * (m->np + 1), sizeof *m->p)
	    || !lex_grow((void **)&m->f, &m->fsize, m->nf + 1, sizeof *m->f))
		return 0;
	double *q = m->p + 3 * m->np;
	q[0] = x, q[1] = y, q[2] = z;
	m->f[m->nf++] = (int32_t)m->np++;
	return 1;
}

static int face(smesh *m, int32_t k)
{
	if (!lex_grow((void **)&m->f, &m->fsize, m->nf + 1, sizeof *m->f))
		return 0;
	m->f[m->nf++] = k;
	return 1;
}

/* The heights of a .dat text: *rows x *cols, row-major (caller frees);
 * a missing value of a short row is 0, as OpenSCAD's map gives it. */
static double *read_dat(const char *t, size_t len, int32_t *rows, int32_t *cols)
{
	double *v = NULL;
	size_t nv = 0, size = 0;
	int32_t *rowlen = NULL;
	size_t nrow = 0, rsize = 0;
	int32_t most = 0;
	const char *end = t + len;
	int stop = 0;
	while (t < end && !stop) {
		const char *e = memchr(t, '\n', (size_t)(end - t));
		if (!e)
			e = end;
		const char *a = t;
		while (a < e && isspace((unsigned char)*a))
			a++;
		t = e < end ? e + 1 : end;
		if (a == e || *a == '#')
			continue;
		int32_t col = 0;
		while (a < e) {
			while (a < e && (*a == ' ' || *a == '\t' || *a == '\r'))
				a++;
			if (a >= e)
				break;
			char buf[64];
			size_t n = 0;
			while (a < e && !isspace((unsigned char)*a) && n + 1 < sizeof buf)
				buf[n++] = *a++;
			buf[n] = '\0';
			char *stopc;
			const double x = strtod(buf, &stopc);
			if (stopc == buf || *stopc || !isfinite(x)) {
				stop = 1;  /* OpenSCAD stops at a value it cannot read */
				break;
			}
			if (!lex_grow((void **)&v, &size, nv + 1, sizeof *v))
				goto nomem;
			v[nv++] = x;
			col++;
		}
		if (stop && col == 0)
			break;
		if (!lex_grow((void **)&rowlen, &rsize, nrow + 1, sizeof *rowlen))
			goto nomem;
		rowlen[nrow++] = col;
		most = col > most ? col : most;
	}
	double *grid = calloc(nrow * (size_t)most + 1, sizeof *grid);
	if (!grid)
		goto nomem;
	for (size_t r = 0, at = 0; r < nrow; at += (size_t)rowlen[r++])
		memcpy(grid + r * (size_t)most, v + at, (size_t)rowlen[r] * sizeof *v);
	free(v);
	free(rowlen);
	*rows = (int32_t)nrow, *cols = most;
	return grid;
nomem:
	free(v);
	free(rowlen);
	*rows = -1;
	return NULL;
}

/* The heights of a PNG (caller frees); NULL and *rows 0 when libpng
 * cannot read it, -1 when memory is short. */
static double *read_png(const char *t, size_t len, int invert, int32_t *rows,
                        int32_t *cols)
{
	png_image im;
	memset(&im, 0, sizeof im);
	im.version = PNG_IMAGE_VERSION;
	*rows = 0;
	if (!png_image_begin_read_from_memory(&im, t, len))
		return NULL;
	im.format = PNG_FORMAT_RGBA;
	if (im.width > 4096 || im.height > 4096) {
		png_image_free(&im);
		return NULL;
	}
	unsigned char *px = malloc(PNG_IMAGE_SIZE(im));
	double *grid = malloc((size_t)im.width * im.height * sizeof *grid + 1);
	if (!px || !grid) {
		png_image_free(&im);
		free(px), free(grid);
		*rows = -1;
		return NULL;
	}
	if (!png_image_finish_read(&im, NULL, px, 0, NULL)) {
		free(px), free(grid);
		return NULL;
	}
	for (png_uint_32 y = 0; y < im.height; y++)
		for (png_uint_32 x = 0; x < im.width; x++) {
			const unsigned char *q = px + 4 * ((size_t)y * im.width + x);
			const double luma = 0.2126 * q[0] + 0.7152 * q[1] + 0.0722 * q[2];
			grid[(size_t)(im.height - 1 - y) * im.width + x]
			    = 100.0 / 255 * (invert ? 1 - luma : luma);
		}
	free(px);
	*rows = (int32_t)im.height, *cols = (int32_t)im.width;
	return grid;
}

/* OpenSCAD's mesh of the height grid into m. */
static int mesh_of(const double *g, int32_t rows, int32_t cols, int center,
                   smesh *m)
{
	double lo = 0;
	for (size_t i = 0; i < (size_t)rows * (size_t)cols; i++)
		lo = fmin(lo, g[i] - 1);
	const double ox = center ? -(cols - 1) / 2.0 : 0, oy = center ? -(rows - 1) / 2.0 : 0;
#define H(i, j) g[(size_t)(i) * (size_t)cols + (size_t)(j)]
	for (int32_t i = 1; i < rows; i++)
		for (int32_t j = 1; j < cols; j++) {
			const double v1 = H(i - 1, j - 1), v2 = H(i - 1, j), v3 = H(i, j - 1), v4 = H(i, j);
			const double vx = (v1 + v2 + v3 + v4) / 4, cx = ox + j - 0.5, cy = oy + i - 0.5;
			const double c[4][3] = { { ox + j - 1, oy + i - 1, v1 }, { ox + j, oy + i - 1, v2 },
			                         { ox + j, oy + i, v4 }, { ox + j - 1, oy + i, v3 } };
			for (int k = 0; k < 4; k++) {
				const double *a = c[k], *b = c[(k + 1) % 4];
				if (!face(m, 3) || !vertex(m, a[0], a[1], a[2])
				    || !vertex(m, b[0], b[1], b[2]) || !vertex(m, cx, cy, vx))
					return 0;
			}
		}
	/* the four sides, wound as the top's triangles are */
	for (int32_t i = 1; i < rows; i++) {
		if (!face(m, 4) || !vertex(m, ox, oy + i - 1, lo) || !vertex(m, ox, oy + i - 1, H(i - 1, 0))
		    || !vertex(m, ox, oy + i, H(i, 0)) || !vertex(m, ox, oy + i, lo))
			return 0;
		const double x = ox + cols - 1;
		if (!face(m, 4) || !vertex(m, x, oy + i - 1, lo) || !vertex(m, x, oy + i, lo)
		    || !vertex(m, x, oy + i, H(i, cols - 1)) || !vertex(m, x, oy + i - 1, H(i - 1, cols - 1)))
			return 0;
	}
	for (int32_t j = 1; j < cols; j++) {
		if (!face(m, 4) || !vertex(m, ox + j - 1, oy, lo) || !vertex(m, ox + j, oy, lo)
		    || !vertex(m, ox + j, oy, H(0, j)) || !vertex(m, ox + j - 1, oy, H(0, j - 1)))
			return 0;
		const double y = oy + rows - 1;
		if (!face(m, 4) || !vertex(m, ox + j - 1, y, lo) || !vertex(m, ox + j - 1, y, H(rows - 1, j - 1))
		    || !vertex(m, ox + j, y, H(rows - 1, j)) || !vertex(m, ox + j, y, lo))
			return 0;
	}
#undef H
	/* the bottom: the grid's rim at the bottom height, one polygon,
	 * clockwise seen from above (it looks down) */
	if (!face(m, 2 * (rows - 1) + 2 * (cols - 1)))
		return 0;
	for (int32_t i = 0; i < rows - 1; i++)
		if (!vertex(m, ox, oy + i, lo))
			return 0;
	for (int32_t j = 0; j < cols - 1; j++)
		if (!vertex(m, ox + j, oy + rows - 1, lo))
			return 0;
	for (int32_t i = rows - 1; i > 0; i--)
		if (!vertex(m, ox + cols - 1, oy + i, lo))
			return 0;
	for (int32_t j = cols - 1; j > 0; j--)
		if (!vertex(m, ox + j, oy, lo))
			return 0;
	return 1;
}

vc_status osc_surface_mesh(osc_parser *P, int32_t ni, double **p, size_t *np,
                           int32_t **f, size_t *nf)
{
	const osc_node *nd = &P->node[ni];
	int32_t v[OSC_MAXPARAM];
	int center = 0, invert = 0;
	vc_status st;
	*p = NULL, *f = NULL, *np = *nf = 0;
	if ((st = osc_bind(P, nd, &params_surface, v)) != VC_OK
	    || (st = osc_get_bool(P, nd, "center", v[1], &center)) != VC_OK
	    || (st = osc_get_bool(P, nd, "invert", v[2], &invert)) != VC_OK)
		return st;
	char *text;
	size_t len;
	if ((st = osc_read_beside(P, nd, v[0], &text, &len)) != VC_OK)
		return st;
	static const unsigned char sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
	int32_t rows = 0, cols = 0;
	double *g = len >= 8 && memcmp(text, sig, 8) == 0
	          ? read_png(text, len, invert, &rows, &cols)
	          : read_dat(text ? text : "", len, &rows, &cols);
	free(text);
	if (rows < 0)
		return osc_no_memory(P);
	if (!g || rows < 2 || cols < 2) {
		free(g);
		return osc_error(P, VC_ERR_SYNTAX, P->val[v[0]].line, P->val[v[0]].col,
		                 "surface: '%.*s' holds no grid of heights 2 x 2 or more",
		                 (int)P->val[v[0]].len - 2, P->val[v[0]].text + 1);
	}
	if ((double)rows * cols > OSC_MAXMESH / 12.0) {
		free(g);
		return osc_refuse(P, ni, "of more than 5000 heights");
	}
	smesh m = { NULL, 0, 0, NULL, 0, 0 };
	const int ok = mesh_of(g, rows, cols, center, &m);
	free(g);
	if (!ok) {
		free(m.p), free(m.f);
		return osc_no_memory(P);
	}
	*p = m.p, *np = m.np, *f = m.f, *nf = m.nf;
	return VC_OK;
}
