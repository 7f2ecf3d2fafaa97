/*
 * dxf.c - import() of a DXF outline as a 2D shape: the LINE, LWPOLYLINE,
 * ARC and CIRCLE entities of the ENTITIES section on the layer asked for
 * (all of them for an empty layer), arcs and circles as OpenSCAD's
 * polygons of them ($fn, $fa, $fs of the import), the segments chained
 * into closed loops by their shared ends, filled even-odd (shape2d.c).
 * Points are (x - origin) * scale, as OpenSCAD reads them.  An INSERT
 * of a block (of the BLOCKS section) adds the block's segments scaled,
 * turned and moved by the insertion point; OpenSCAD leaves the block's
 * base point out, and so does vecino.
 * Splines, ellipses, old POLYLINEs and text are not read.
 */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "osc.h"

static const osc_params params_import = {
	{ "file", "layer", "origin", "scale", "convexity", "timestamp", "center",
	  "dpi" }, 1
};

/* Segments, four doubles each. */
typedef struct segs {
	double *s;
	size_t n, size;
} segs;

static int seg(segs *g, double x0, double y0, double x1, double y1)
{
	if (x0 == x1 && y0 == y1)
		return 1;
	if (!lex_grow((void **)&g->s, &g->size, 4 * (g->n + 1), sizeof *g->s))
		return 0;
	double *q = g->s + 4 * g->n++;
	q[0] = x0, q[1] = y0, q[2] = x1, q[3] = y1;
	return 1;
}

/* The arc of centre (cx, cy), radius r, from a0 to a1 degrees
 * (counter-clockwise) as OpenSCAD's polygon of it. */
static int arc(const osc_parser *P, const osc_node *nd, segs *g, double cx,
               double cy, double r, double a0, double a1)
{
	while (a1 <= a0)
		a1 += 360;
	const int full = osc_fragments(P, nd, r);
	int n = (int)ceil(full * (a1 - a0) / 360);
	if (n < 1)
		n = 1;
	for (int i = 0; i < n; i++) {
		const double t0 = a0 + (a1 - a0) * i / n, t1 = a0 + (a1 - a0) * (i + 1) / n;
		if (!seg(g, cx + r * osc_cos_deg(t0), cy + r * osc_sin_deg(t0),
		         cx + r * osc_cos_deg(t1), cy + r * osc_sin_deg(t1)))
			return 0;
	}
	return 1;
}

/* One entity's numbers, as its group codes gave them. */
typedef struct entity {
	char type[16];
	char name[64];          /* a BLOCK's or an INSERT's block name */
	int on;                 /* on the layer asked for */
	double x[2], y[2], r, a[2];
	double sx, sy;          /* an INSERT's scales */
	int flags;
	double *pv; size_t npv, pvsize;  /* LWPOLYLINE vertices */
} entity;

/* A block of the BLOCKS section: its name and segments. */
typedef struct block {
	char name[64];
	segs g;
} block;

typedef struct blocks {
	block *b; size_t n, size;
} blocks;

/* An INSERT: block name's segments, scaled, turned and moved by the
 * insertion point, appended to g. */
static int insert(const blocks *bl, const entity *e, segs *g)
{
	const double c = osc_cos_deg(e->a[0]), s = osc_sin_deg(e->a[0]);
	for (size_t i = 0; i < bl->n; i++) {
		const block *b = &bl->b[i];
		if (strcmp(b->name, e->name) != 0)
			continue;
		for (size_t k = 0; k < b->g.n; k++) {
			double q[4];
			for (int j = 0; j < 2; j++) {
				const double x = b->g.s[4 * k + 2 * j] * e->sx;
				const double y = b->g.s[4 * k + 2 * j + 1] * e->sy;
				q[2 * j] = e->x[0] + c * x - s * y;
				q[2 * j + 1] = e->y[0] + s * x + c * y;
			}
			if (!seg(g, q[0], q[1], q[2], q[3]))
				return 0;
		}
		return 1;
	}
	return 1;  /* no such block: nothing, as OpenSCAD draws nothing */
}

/* The entity read so far, into segments; *other for one that is not
 * read. */
static int flush(const osc_parser *P, const osc_node *nd, const blocks *bl,
                 entity *e, segs *g, int *other)
{
	if (!e->on)
		return 1;
	*other |= strcmp(e->type, "SPLINE") == 0 || strcmp(e->type, "ELLIPSE") == 0
	          || strcmp(e->type, "POLYLINE") == 0;
	if (strcmp(e->type, "INSERT") == 0)
		return insert(bl, e, g);
	if (strcmp(e->type, "LINE") == 0)
		return seg(g, e->x[0], e->y[0], e->x[1], e->y[1]);
	if (strcmp(e->type, "CIRCLE") == 0 && e->r > 0)
		return arc(P, nd, g, e->x[0], e->y[0], e->r, 0, 360);
	if (strcmp(e->type, "ARC") == 0 && e->r > 0)
		return arc(P, nd, g, e->x[0], e->y[0], e->r, e->a[0], e->a[1]);
	if (strcmp(e->type, "LWPOLYLINE") == 0) {
		for (size_t i = 0; i + 1 < e->npv; i++)
			if (!seg(g, e->pv[2 * i], e->pv[2 * i + 1], e->pv[2 * i + 2],
			         e->pv[2 * i + 3]))
				return 0;
		if ((e->flags & 1) && e->npv > 2
		    && !seg(g, e->pv[2 * e->npv - 2], e->pv[2 * e->npv - 1], e->pv[0],
		            e->pv[1]))
			return 0;
	}
	return 1;
}

/* The next line of t (without its end and blanks around) into buf. */
static const char *line(const char *t, const char *end, char *buf, size_t size)
{
	const char *e = t;
	while (e < end && *e != '\n')
		e++;
	const char *a = t, *b = e;
	while (a < b && isspace((unsigned char)*a))
		a++;
	while (b > a && isspace((unsigned char)b[-1]))
		b--;
	size_t n = (size_t)(b - a) < size - 1 ? (size_t)(b - a) : size - 1;
	memcpy(buf, a, n);
	buf[n] = '\0';
	return e < end ? e + 1 : end;
}

/* The entity just read, in the BLOCKS section (section 2): a BLOCK
 * starts block *cur, ENDBLK ends it, another entity goes into it (on
 * every layer: the INSERT's layer counts). */
static int block_entity(const osc_parser *P, const osc_node *nd, blocks *bl,
                        entity *e, long *cur, int *other)
{
	if (strcmp(e->type, "BLOCK") == 0) {
		if (!lex_grow((void **)&bl->b, &bl->size, bl->n + 1, sizeof *bl->b))
			return 0;
		block *b = &bl->b[bl->n];
		memset(b, 0, sizeof *b);
		memcpy(b->name, e->name, sizeof b->name);
		*cur = (long)bl->n++;
		return 1;
	}
	if (strcmp(e->type, "ENDBLK") == 0 || *cur < 0) {
		*cur = -1;
		return 1;
	}
	e->on = 1;
	segs into = bl->b[*cur].g;  /* flush() may read the blocks: a copy */
	const int ok = flush(P, nd, bl, e, &into, other);
	bl->b[*cur].g = into;
	return ok;
}

/* The segments of the DXF text on layer (NULL: every layer). */
static int read_dxf(const osc_parser *P, const osc_node *nd, const char *t,
                    size_t len, const char *layer, size_t llen, segs *g,
                    int *other)
{
	const char *end = t + len;
	char code[32], val[256];
	int section = 0;  /* 1 in ENTITIES, 2 in BLOCKS */
	entity e;
	memset(&e, 0, sizeof e);
	blocks bl = { NULL, 0, 0 };
	long cur = -1;
	int ok = 1, prev2 = 0;
	while (t < end && ok) {
		t = line(t, end, code, sizeof code);
		t = line(t, end, val, sizeof val);
		const int c = atoi(code);
		if (c == 0) {
			if (section == 1)
				ok = flush(P, nd, &bl, &e, g, other);
			else if (section == 2)
				ok = block_entity(P, nd, &bl, &e, &cur, other);
			free(e.pv);
			memset(&e, 0, sizeof e);
			e.sx = e.sy = 1;
			const size_t tl = strlen(val) < sizeof e.type - 1 ? strlen(val)
			                                                  : sizeof e.type - 1;
			memcpy(e.type, val, tl);  /* longer names are no type we read */
			e.type[tl] = '\0';
			e.on = layer == NULL;
			if (strcmp(val, "ENDSEC") == 0)
				section = 0;
			prev2 = strcmp(val, "SECTION") == 0;
			continue;
		}
		if (c == 2 && prev2) {
			section = strcmp(val, "ENTITIES") == 0 ? 1 : strcmp(val, "BLOCKS") == 0 ? 2 : 0;
			prev2 = 0;
			continue;
		}
		if (section == 0)
			continue;
		const double v = atof(val);
		switch (c) {
		case 8:
			e.on = layer == NULL || (strlen(val) == llen && memcmp(val, layer, llen) == 0);
			break;
		case 10:
			if (strcmp(e.type, "LWPOLYLINE") == 0) {
				if (!(ok = lex_grow((void **)&e.pv, &e.pvsize, 2 * (e.npv + 1),
				                    sizeof *e.pv)))
					break;
				e.pv[2 * e.npv++] = v;
				e.pv[2 * e.npv - 1] = 0;
			}
			e.x[0] = v;
			break;
		case 20:
			if (strcmp(e.type, "LWPOLYLINE") == 0 && e.npv > 0)
				e.pv[2 * e.npv - 1] = v;
			e.y[0] = v;
			break;
		case 2:
			if (strlen(val) < sizeof e.name)
				memcpy(e.name, val, strlen(val) + 1);
			break;
		case 41: e.sx = v; break;
		case 42: e.sy = v; break;
		case 11: e.x[1] = v; break;
		case 21: e.y[1] = v; break;
		case 40: e.r = v; break;
		case 50: e.a[0] = v; break;
		case 51: e.a[1] = v; break;
		case 70: e.flags = (int)v; break;
		default: break;
		}
	}
	free(e.pv);
	for (size_t i = 0; i < bl.n; i++)
		free(bl.b[i].g.s);
	free(bl.b);
	return ok;
}

/* Whether point (x, y) ends exactly one segment. */
static int loose_end(const segs *g, double x, double y, double eps)
{
	int n = 0;
	for (size_t b = 0; b < g->n && n < 2; b++) {
		const double *r = g->s + 4 * b;
		n += fabs(r[0] - x) <= eps && fabs(r[1] - y) <= eps;
		n += fabs(r[2] - x) <= eps && fabs(r[3] - y) <= eps;
	}
	return n == 1;
}

/* The segments chained into loops by their shared ends, an open chain
 * followed from a loose end and closed, as OpenSCAD closes it: xy and
 * count, as osc_loops_shape() takes them.  0 when memory is short. */
static int chain(segs *g, double **xy, int32_t **count, int32_t *nloops)
{
	double ext = 1;
	for (size_t i = 0; i < 4 * g->n; i++)
		ext = fmax(ext, fabs(g->s[i]));
	const double eps = 1e-9 * ext;
	unsigned char *used = calloc(g->n + 1, 1);
	*xy = malloc(2 * (2 * g->n + 1) * sizeof **xy);  /* an open chain adds its end */
	*count = malloc((g->n + 1) * sizeof **count);
	*nloops = 0;
	if (!used || !*xy || !*count) {
		free(used);
		return 0;
	}
	size_t np = 0;
	for (size_t k = 0; k < 2 * g->n; k++) {
		/* first the chains from a loose end, then the loops */
		const size_t a = k % g->n;
		if (used[a] || (k < g->n && !loose_end(g, g->s[4 * a], g->s[4 * a + 1], eps)))
			continue;
		used[a] = 1;
		const size_t start = np;
		const double *q = g->s + 4 * a;
		double sx = q[0], sy = q[1], cx = q[2], cy = q[3];
		(*xy)[2 * np] = sx, (*xy)[2 * np + 1] = sy, np++;
		for (;;) {
			if (fabs(cx - sx) <= eps && fabs(cy - sy) <= eps)
				break;
			size_t b = 0;
			int rev = 0;
			for (; b < g->n; b++) {
				if (used[b])
					continue;
				const double *r = g->s + 4 * b;
				if (fabs(r[0] - cx) <= eps && fabs(r[1] - cy) <= eps)
					break;
				if (fabs(r[2] - cx) <= eps && fabs(r[3] - cy) <= eps) {
					rev = 1;
					break;
				}
			}
			if (b == g->n) {  /* open: its last end too */
				(*xy)[2 * np] = cx, (*xy)[2 * np + 1] = cy, np++;
				break;
			}
			used[b] = 1;
			(*xy)[2 * np] = cx, (*xy)[2 * np + 1] = cy, np++;
			const double *r = g->s + 4 * b;
			cx = rev ? r[0] : r[2], cy = rev ? r[1] : r[3];
		}
		if (np - start >= 3)  /* an open chain closes */
			(*count)[(*nloops)++] = (int32_t)(np - start);
		else
			np = start;
	}
	free(used);
	return 1;
}

int osc_chain_segments(const double *s, size_t n, double **xy,
                       int32_t **count, int32_t *nloops)
{
	segs g = { NULL, 0, 0 };
	for (size_t i = 0; i < n; i++)
		if (!seg(&g, s[4 * i], s[4 * i + 1], s[4 * i + 2], s[4 * i + 3])) {
			free(g.s);
			return 0;
		}
	const int ok = chain(&g, xy, count, nloops);
	free(g.s);
	return ok;
}

/* Whether node nd imports a DXF file (a 2D shape). */
int osc_import_2d(const osc_parser *P, const osc_node *nd)
{
	for (int32_t k = 0; k < nd->nargs; k++) {
		const osc_arg *a = &P->arg[nd->arg + k];
		const osc_value *v = &P->val[a->value];
		if (((a->name && a->len == 4 && memcmp(a->name, "file", 4) == 0)
		     || (!a->name && k == 0)) && v->kind == V_STRING && v->len >= 6)
			return strncmp(v->text + v->len - 5, ".dxf", 4) == 0
			       || strncmp(v->text + v->len - 5, ".DXF", 4) == 0;
	}
	return 0;
}

/* import(file = "x.dxf", layer, origin, scale): the outline as a shape. */
vc_status osc_build_dxf(osc_parser *P, const osc_node *nd)
{
	int32_t v[OSC_MAXPARAM];
	double origin[2] = { 0, 0 }, scale = 1;
	vc_status st;
	if ((st = osc_bind(P, nd, &params_import, v)) != VC_OK
	    || (st = osc_get_number(P, nd, "scale", v[3], &scale)) != VC_OK)
		return st;
	if (v[2] >= 0 && !osc_get_numbers(P, v[2], 2, origin))
		return osc_bad_value(P, VC_ERR_SYNTAX, v[2], nd,
		                     "'origin' must be [x, y]");
	const osc_value *lv = v[1] >= 0 && P->val[v[1]].kind == V_STRING
	                    && P->val[v[1]].len > 2 ? &P->val[v[1]] : NULL;
	char *text;
	size_t len;
	if ((st = osc_read_beside(P, nd, v[0], &text, &len)) != VC_OK)
		return st;
	segs g = { NULL, 0, 0 };
	double *xy = NULL;
	int32_t *count = NULL, nloops = 0;
	int other = 0;
	if (!read_dxf(P, nd, text ? text : "", len, lv ? lv->text + 1 : NULL,
	              lv ? lv->len - 2 : 0, &g, &other) || !chain(&g, &xy, &count, &nloops))
		st = osc_no_memory(P);
	free(text);
	if (st == VC_OK && other) {
		free(g.s), free(xy), free(count);
		P->has = 0, P->result = NOTHING;
		osc_box_empty(&P->resbox);
		return osc_refuse(P, (int32_t)(nd - P->node), "of a DXF outline with "
		                  "splines, ellipses or old polylines");
	}
	double lo[2] = { HUGE_VAL, HUGE_VAL }, hi[2] = { -HUGE_VAL, -HUGE_VAL };
	int32_t total = 0;
	for (int32_t k = 0; k < nloops; k++)
		total += count[k];
	for (int32_t i = 0; i < total; i++)
		for (int c = 0; c < 2; c++) {
			xy[2 * i + c] = (xy[2 * i + c] - origin[c]) * scale;
			lo[c] = fmin(lo[c], xy[2 * i + c]), hi[c] = fmax(hi[c], xy[2 * i + c]);
		}
	if (st == VC_OK)
		st = osc_loops_shape(P, nd, xy, count, NULL, nloops, lo, hi);
	free(g.s);
	free(xy);
	free(count);
	return st;
}
