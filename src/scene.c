/*
 * scene.c - the scene handle and the public builder that the parsers and C
 * programs use alike.  The builder only records; compile.c turns the
 * records into flat arrays.  The top of the library's layers: it leans on
 * compile.c, and on alloc.c and status.c below everything.
 */
/* madvise and MADV_HUGEPAGE are beyond POSIX 2008 (default_alloc). */
#define _DEFAULT_SOURCE

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "compile.h"
#include "internal.h"
#include "vec.h"

/* The block sizes from which default_alloc asks for huge pages. */
#define HUGE_PAGE ((size_t)2 << 20)
#define HUGE_FROM (2 * HUGE_PAGE)

/* Asks for huge pages behind a large block, advising every page it
 * spans.  glibc maps a block this large on its own (or keeps it in its
 * heap past a raised threshold, where the advice marks only the block's
 * pages); advising the whole mapping keeps it one mapping, which
 * realloc's mremap then grows without copying (advice on the inner 2 MiB
 * pages alone split it, and realloc copied).  A compile of 10^6 spheres
 * first touches some 650 MB: in 4 KiB pages 188,863 faults, in 2 MiB
 * pages 54,724, and fewer TLB misses in the merge's hash tables. */
static void advise_huge(void *p, size_t n)
{
#ifdef MADV_HUGEPAGE
	long sz = sysconf(_SC_PAGESIZE);
	uintptr_t page = sz > 0 ? (uintptr_t)sz : 4096;
	uintptr_t lo = (uintptr_t)p & ~(page - 1);
	uintptr_t hi = ((uintptr_t)p + n + page - 1) & ~(page - 1);
	(void)madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
#else
	(void)p; (void)n;
#endif
}

static void *default_alloc(void *ud, void *ptr, size_t osize, size_t nsize)
{
	(void)ud;
	if (nsize == 0) {
		free(ptr);
		return NULL;
	}
	void *p = realloc(ptr, nsize);
	if (p && nsize >= HUGE_FROM && nsize > osize)
		advise_huge(p, nsize);
	return p;
}

VC_API vc_scene *vc_scene_new_with_allocator(vc_alloc_fn alloc, void *ud)
{
	if (!alloc)
		alloc = default_alloc;
	vc_scene *s = alloc(ud, NULL, 0, sizeof *s);
	if (!s)
		return NULL;
	memset(s, 0, sizeof *s);
	s->alloc = alloc;
	s->ud = ud;
	s->err.message = "";
	s->err.file = "";
	s->width = 640;
	s->height = 480;
	s->background[0] = 0.1f;
	s->background[1] = 0.1f;
	s->background[2] = 0.12f;
	s->ambient = 0.1f;
	s->max_depth = VC_DEFAULT_TRACE_DEPTH;
	s->cutoff = (float)VC_DEFAULT_CUTOFF;
	return s;
}

VC_API vc_scene *vc_scene_new(void)
{
	return vc_scene_new_with_allocator(NULL, NULL);
}

static void free_compiled(vc_scene *s)
{
	vc__free(s, s->surf, sizeof(surface) * (size_t)s->nsurf);
	vc__free(s, s->refs, sizeof(surfref) * (size_t)s->nrefs);
	vc__free(s, s->prims, sizeof(prim) * (size_t)s->nprims);
	vc__free(s, s->nodes, sizeof(node) * (size_t)s->nnodes);
	vc__free(s, s->owners, sizeof(int32_t) * (size_t)s->nrefs);
	vc__free(s, s->owner_first, sizeof(int32_t) * ((size_t)s->nsurf + 1));
	s->surf = NULL; s->refs = NULL; s->prims = NULL; s->nodes = NULL;
	s->owners = NULL; s->owner_first = NULL;
	s->nsurf = s->nrefs = s->nprims = s->nnodes = 0;
}

VC_API void vc_scene_destroy(vc_scene *s)
{
	if (!s)
		return;
	free_compiled(s);
	vc__error_free(s);
	vc__free(s, s->bn, sizeof(bnode) * (size_t)s->capbn);
	vc__free(s, s->bparam, sizeof(double) * (size_t)s->capbparam);
	vc__free(s, s->obj, sizeof(bobject) * (size_t)s->capobj);
	vc__free(s, s->mat, sizeof(material) * (size_t)s->capmat);
	vc__free(s, s->lights, sizeof(light) * (size_t)s->caplights);
	s->alloc(s->ud, s, sizeof *s, 0);
}

VC_API const vc_error *vc_scene_error(const vc_scene *s)
{
	return s ? &s->err : NULL;
}

static vc_status fail(vc_scene *s, vc_status st, const char *msg)
{
	return vc_scene_fail(s, st, NULL, 0, 0, msg);
}

/* A colour value (finite, >= 0) as stored: a double beyond the float range
 * would become infinite, so it saturates at VC_COLOR_MAX. */
static float color_value(double v)
{
	return v < VC_COLOR_MAX ? (float)v : (float)VC_COLOR_MAX;
}

/* ---- recording solids -------------------------------------------------- */

static vc_status check_building(vc_scene *s)
{
	if (!s)
		return VC_ERR_MISUSE;
	if (s->compiled)
		return fail(s, VC_ERR_MISUSE, "the scene is compiled: geometry is frozen");
	return VC_OK;
}

/* a + b, but no more than VC_MAX_PRIMITIVES + 1: enough to tell a scene
 * too large, and no overflow however often solids are shared. */
static int64_t add_leaves(int64_t a, int64_t b)
{
	int64_t n = a + b;
	return n > VC_MAX_PRIMITIVES ? VC_MAX_PRIMITIVES + 1 : n;
}

/* Appends node b with its np parameters p (np may be 0). */
static vc_status push_node(vc_scene *s, const bnode *b, const double *p,
                           int np, vc_solid *out)
{
	if (!out)
		return fail(s, VC_ERR_MISUSE, "no place for the result");
	if (!vc__grow(s, (void **)&s->bn, &s->capbn, s->nbn + 1, sizeof(bnode)) ||
	    (np > 0 && (s->nbparam > INT32_MAX - np ||
	                !vc__grow(s, (void **)&s->bparam, &s->capbparam,
	                          s->nbparam + np, sizeof(double)))))
		return fail(s, VC_ERR_NOMEM, "out of memory");
	bnode *n = &s->bn[s->nbn];
	*n = *b;
	n->p = -1;
	if (np > 0) {
		n->p = s->nbparam;
		memcpy(&s->bparam[s->nbparam], p, sizeof(double) * (size_t)np);
		s->nbparam += np;
	}
	/* the children are older nodes: their counts are known */
	if (n->kind == B_CSG)
		n->leaves = add_leaves(s->bn[n->a].leaves, s->bn[n->b].leaves);
	else if (n->kind == B_XFORM || n->kind == B_PAINT)
		n->leaves = s->bn[n->a].leaves;
	else
		n->leaves = 1;
	*out = s->nbn++;
	return VC_OK;
}

static bool valid_solid(const vc_scene *s, vc_solid a)
{
	return a >= 0 && a < s->nbn;
}

static bool all_finite(const double *v, int n)
{
	for (int i = 0; i < n; i++)
		if (!isfinite(v[i]))
			return false;
	return true;
}

/* |v| without the squares' overflow or underflow. */
static double length(const double v[3])
{
	double m = fmax(fabs(v[0]), fmax(fabs(v[1]), fabs(v[2])));
	if (!(m > 0) || !isfinite(m))
		return m;
	double u[3] = { v[0] / m, v[1] / m, v[2] / m };
	return m * v3_len(u);
}

static const char *const kind_name[] = {
	"sphere", "cylinder", "cone", "box", "plane"
};

/* Whether the values a primitive derives from its parameters are numbers:
 * compile divides by radii and lengths. */
static bool derived_finite(uint8_t kind, const double *p)
{
	if (kind == B_SPHERE)
		return isfinite(1 / p[3]);
	if (kind == B_CYLINDER || kind == B_CONE) {
		double w[3] = { p[3] - p[0], p[4] - p[1], p[5] - p[2] };
		double len = length(w);
		if (!(len > 0) || !isfinite(1 / len))
			return false;
		if (kind == B_CYLINDER)
			return isfinite(1 / p[6]);
		return isfinite((p[7] - p[6]) / len);
	}
	return true;
}

static vc_status prim_node(vc_scene *s, uint8_t kind, const double *p, int np,
                           vc_solid *out)
{
	vc_status st = check_building(s);
	if (st)
		return st;
	if (!all_finite(p, np))
		return fail(s, VC_ERR_RANGE, "every number must be finite");
	char msg[96];
	if (kind != B_HALFSPACE)
		for (int i = 0; i < np; i++)
			if (!(fabs(p[i]) <= VC_SCENE_EXTENT)) {
				snprintf(msg, sizeof msg, "%s: coordinates and sizes must "
				         "lie within 1e100", kind_name[kind]);
				return fail(s, VC_ERR_RANGE, msg);
			}
	if (!derived_finite(kind, p)) {
		snprintf(msg, sizeof msg, "%s: too thin or too short for a double "
		         "(a reciprocal overflows)", kind_name[kind]);
		return fail(s, VC_ERR_RANGE, msg);
	}
	bnode b;
	memset(&b, 0, sizeof b);
	b.kind = kind;
	b.a = b.b = -1;
	b.material = -1;
	return push_node(s, &b, p, np, out);
}

VC_API vc_status vc_sphere(vc_scene *s, const double center[3], double radius,
                           vc_solid *out)
{
	if (!s || !center)
		return VC_ERR_MISUSE;
	if (!(radius > 0))
		return fail(s, VC_ERR_RANGE, "sphere: radius must be > 0");
	double p[4] = { center[0], center[1], center[2], radius };
	return prim_node(s, B_SPHERE, p, 4, out);
}

VC_API vc_status vc_cylinder(vc_scene *s, const double from[3],
                             const double to[3], double radius, vc_solid *out)
{
	if (!s || !from || !to)
		return VC_ERR_MISUSE;
	if (!(radius > 0))
		return fail(s, VC_ERR_RANGE, "cylinder: radius must be > 0");
	if (from[0] == to[0] && from[1] == to[1] && from[2] == to[2])
		return fail(s, VC_ERR_RANGE, "cylinder: 'from' and 'to' are the same point");
	double p[7] = { from[0], from[1], from[2], to[0], to[1], to[2], radius };
	return prim_node(s, B_CYLINDER, p, 7, out);
}

VC_API vc_status vc_cone(vc_scene *s, const double from[3], const double to[3],
                         double r0, double r1, vc_solid *out)
{
	if (!s || !from || !to)
		return VC_ERR_MISUSE;
	if (!(r0 >= 0 && r1 >= 0) || (r0 == 0 && r1 == 0))
		return fail(s, VC_ERR_RANGE,
		            "cone: radii must be >= 0 and not both 0");
	if (from[0] == to[0] && from[1] == to[1] && from[2] == to[2])
		return fail(s, VC_ERR_RANGE, "cone: 'from' and 'to' are the same point");
	if (r0 == r1)  /* a cone with equal radii is a cylinder */
		return vc_cylinder(s, from, to, r0, out);
	double p[8] = { from[0], from[1], from[2], to[0], to[1], to[2], r0, r1 };
	return prim_node(s, B_CONE, p, 8, out);
}

VC_API vc_status vc_box(vc_scene *s, const double lo[3], const double hi[3],
                        vc_solid *out)
{
	if (!s || !lo || !hi)
		return VC_ERR_MISUSE;
	for (int i = 0; i < 3; i++)
		if (!(lo[i] < hi[i]))
			return fail(s, VC_ERR_RANGE, "box: 'min' must be below 'max' on every axis");
	double p[6] = { lo[0], lo[1], lo[2], hi[0], hi[1], hi[2] };
	return prim_node(s, B_BOX, p, 6, out);
}

VC_API vc_status vc_halfspace(vc_scene *s, const double normal[3], double offset,
                              vc_solid *out)
{
	if (!s || !normal)
		return VC_ERR_MISUSE;
	if (!v3_finite(normal) || !isfinite(offset))
		return fail(s, VC_ERR_RANGE, "every number must be finite");
	/* zero only when every component is: 1e-300 is a direction too */
	double mx = fmax(fabs(normal[0]), fmax(fabs(normal[1]), fabs(normal[2])));
	if (!(mx > 0))
		return fail(s, VC_ERR_RANGE, "plane: normal must be non-zero");
	/* kept scaled by a power of two (exactly, the same half-space) to a
	 * largest component in [1, 2), so its square neither overflows nor
	 * underflows; the plane's distance from the origin is offset / |n| */
	int e = ilogb(mx);
	double p[4] = { scalbn(normal[0], -e), scalbn(normal[1], -e),
	                scalbn(normal[2], -e), scalbn(offset, -e) };
	if (!(fabs(p[3]) <= VC_SCENE_EXTENT * v3_len(p)))
		return fail(s, VC_ERR_RANGE, "plane: it must pass within 1e100 of "
		            "the origin");
	return prim_node(s, B_HALFSPACE, p, 4, out);
}

VC_API vc_status vc_csg(vc_scene *s, vc_op op, vc_solid a, vc_solid b,
                        vc_solid *out)
{
	vc_status st = check_building(s);
	if (st)
		return st;
	if (op != VC_UNION && op != VC_INTERSECTION && op != VC_DIFFERENCE)
		return fail(s, VC_ERR_MISUSE, "unknown CSG operation");
	if (!valid_solid(s, a) || !valid_solid(s, b))
		return fail(s, VC_ERR_MISUSE, "no such solid");
	bnode n;
	memset(&n, 0, sizeof n);
	n.kind = B_CSG;
	n.op = (uint8_t)op;
	n.a = a;
	n.b = b;
	n.material = -1;
	return push_node(s, &n, NULL, 0, out);
}

VC_API vc_status vc_csg_n(vc_scene *s, vc_op op, const vc_solid *kids, size_t n,
                          vc_solid *out)
{
	vc_status st = check_building(s);
	if (st)
		return st;
	if (!kids || n == 0 || !out)
		return fail(s, VC_ERR_MISUSE, "a CSG operation needs at least one solid");
	/* A left chain: compile rebalances it into a hierarchy. */
	vc_solid acc = kids[0];
	if (!valid_solid(s, acc))
		return fail(s, VC_ERR_MISUSE, "no such solid");
	for (size_t i = 1; i < n; i++) {
		st = vc_csg(s, op, acc, kids[i], &acc);
		if (st)
			return st;
	}
	*out = acc;
	return VC_OK;
}

VC_API vc_status vc_transform(vc_scene *s, vc_solid a, const double m[12],
                              vc_solid *out)
{
	vc_status st = check_building(s);
	if (st)
		return st;
	if (!m || !valid_solid(s, a))
		return fail(s, VC_ERR_MISUSE, "no such solid");
	if (!all_finite(m, 12))
		return fail(s, VC_ERR_RANGE, "every number must be finite");
	double inv[12];
	if (!m34_invert(inv, m))
		return fail(s, VC_ERR_RANGE, "transform is singular (zero scale?)");
	bnode n;
	memset(&n, 0, sizeof n);
	n.kind = B_XFORM;
	n.a = a;
	n.b = -1;
	n.material = -1;
	return push_node(s, &n, m, 12, out);
}

VC_API vc_status vc_translate(vc_scene *s, vc_solid a, const double v[3],
                              vc_solid *out)
{
	if (!s || !v)
		return VC_ERR_MISUSE;
	double m[12];
	m34_identity(m);
	m[3] = v[0]; m[7] = v[1]; m[11] = v[2];
	return vc_transform(s, a, m, out);
}

VC_API vc_status vc_scale(vc_scene *s, vc_solid a, const double k[3],
                          vc_solid *out)
{
	if (!s || !k)
		return VC_ERR_MISUSE;
	if (k[0] == 0 || k[1] == 0 || k[2] == 0)
		return fail(s, VC_ERR_RANGE, "scale: factors must be non-zero");
	double m[12] = { k[0], 0, 0, 0,  0, k[1], 0, 0,  0, 0, k[2], 0 };
	return vc_transform(s, a, m, out);
}

/* Exact values at multiples of 90 degrees, so that rotated boxes keep
 * their faces exactly axis-aligned and coincident faces stay coincident. */
static void sincos_deg(double deg, double *sn, double *cs)
{
	double r = fmod(deg, 360.0);
	if (r < 0)
		r += 360.0;
	if (r == 0) { *sn = 0; *cs = 1; return; }
	if (r == 90) { *sn = 1; *cs = 0; return; }
	if (r == 180) { *sn = 0; *cs = -1; return; }
	if (r == 270) { *sn = -1; *cs = 0; return; }
	double t = r * (3.14159265358979323846 / 180.0);
	*sn = sin(t);
	*cs = cos(t);
}

VC_API vc_status vc_rotate(vc_scene *s, vc_solid a, const double deg[3],
                           vc_solid *out)
{
	if (!s || !deg)
		return VC_ERR_MISUSE;
	if (!all_finite(deg, 3))
		return fail(s, VC_ERR_RANGE, "every number must be finite");
	double sx, cx, sy, cy, sz, cz;
	sincos_deg(deg[0], &sx, &cx);
	sincos_deg(deg[1], &sy, &cy);
	sincos_deg(deg[2], &sz, &cz);
	double rx[12] = { 1, 0, 0, 0,  0, cx, -sx, 0,  0, sx, cx, 0 };
	double ry[12] = { cy, 0, sy, 0,  0, 1, 0, 0,  -sy, 0, cy, 0 };
	double rz[12] = { cz, -sz, 0, 0,  sz, cz, 0, 0,  0, 0, 1, 0 };
	double m[12];
	m34_mul(m, ry, rx);
	m34_mul(m, rz, m);
	return vc_transform(s, a, m, out);
}

static void put_optics(material *m, const vc_optics *o);

static bool valid_material(const vc_scene *s, vc_material m)
{
	return m == VC_NO_MATERIAL || (m >= 0 && m < s->nmat);
}

VC_API vc_status vc_material_new(vc_scene *s, const double color[3],
                                 double ambient, double diffuse, vc_material *out)
{
	if (!s || !color || !out)
		return VC_ERR_MISUSE;
	if (!v3_finite(color) || !isfinite(ambient) || !isfinite(diffuse))
		return fail(s, VC_ERR_RANGE, "every number must be finite");
	if (color[0] < 0 || color[1] < 0 || color[2] < 0 || ambient < 0 || diffuse < 0)
		return fail(s, VC_ERR_RANGE, "material: values must be >= 0");
	if (!vc__grow(s, (void **)&s->mat, &s->capmat, s->nmat + 1, sizeof(material)))
		return fail(s, VC_ERR_NOMEM, "out of memory");
	material *m = &s->mat[s->nmat];
	for (int i = 0; i < 3; i++)
		m->color[i] = color_value(color[i]);
	m->ambient = color_value(ambient);
	m->diffuse = color_value(diffuse);
	vc_optics o;
	vc_optics_default(&o);
	put_optics(m, &o);
	*out = s->nmat++;
	return VC_OK;
}

VC_API void vc_optics_default(vc_optics *o)
{
	if (!o)
		return;
	memset(o, 0, sizeof *o);
	o->shininess = 50;
	o->ior = 1;
}

static bool colour_ok(const double c[3])
{
	return v3_finite(c) && c[0] >= 0 && c[1] >= 0 && c[2] >= 0;
}

static bool any_above_zero(const float c[3])
{
	return c[0] > 0 || c[1] > 0 || c[2] > 0;
}

static void put_optics(material *m, const vc_optics *o)
{
	for (int i = 0; i < 3; i++) {
		m->specular[i] = color_value(o->specular[i]);
		m->reflect[i] = color_value(o->reflection[i]);
		m->transmit[i] = color_value(o->transmission[i]);
		m->absorb[i] = color_value(o->absorption[i]);
	}
	m->shininess = color_value(o->shininess);
	m->ior = o->ior;
	m->fresnel = o->fresnel != 0;
	m->optics = (uint8_t)((any_above_zero(m->specular) ? MAT_SPECULAR : 0) |
	                      (any_above_zero(m->reflect) ? MAT_REFLECT : 0) |
	                      (any_above_zero(m->transmit) ? MAT_TRANSMIT : 0));
}

VC_API vc_status vc_material_optics(vc_scene *s, vc_material m,
                                    const vc_optics *o)
{
	if (!s || !o)
		return VC_ERR_MISUSE;
	if (m < 0 || m >= s->nmat)
		return fail(s, VC_ERR_MISUSE, "no such material");
	if (!colour_ok(o->specular) || !colour_ok(o->reflection) ||
	    !colour_ok(o->transmission) || !colour_ok(o->absorption))
		return fail(s, VC_ERR_RANGE,
		            "material: colours must be finite and >= 0");
	if (!(o->shininess > 0 && o->shininess <= 1e6))
		return fail(s, VC_ERR_RANGE,
		            "material: shininess must be > 0 and at most 1e6");
	if (!(o->ior > 0 && o->ior <= 1e6))
		return fail(s, VC_ERR_RANGE,
		            "material: ior must be > 0 and at most 1e6");
	put_optics(&s->mat[m], o);
	return VC_OK;
}

VC_API vc_status vc_paint(vc_scene *s, vc_solid a, vc_material m, vc_solid *out)
{
	vc_status st = check_building(s);
	if (st)
		return st;
	if (!valid_solid(s, a) || !valid_material(s, m))
		return fail(s, VC_ERR_MISUSE, "no such solid or material");
	bnode n;
	memset(&n, 0, sizeof n);
	n.kind = B_PAINT;
	n.a = a;
	n.b = -1;
	n.material = m;
	return push_node(s, &n, NULL, 0, out);
}

VC_API vc_status vc_object(vc_scene *s, vc_solid a, vc_material m)
{
	vc_status st = check_building(s);
	if (st)
		return st;
	if (!valid_solid(s, a) || !valid_material(s, m))
		return fail(s, VC_ERR_MISUSE, "no such solid or material");
	if (!vc__grow(s, (void **)&s->obj, &s->capobj, s->nobj + 1, sizeof(bobject)))
		return fail(s, VC_ERR_NOMEM, "out of memory");
	s->obj[s->nobj].solid = a;
	s->obj[s->nobj].material = m;
	s->nobj++;
	return VC_OK;
}

/* ---- settings ------------------------------------------------------------ */

VC_API vc_status vc_set_image(vc_scene *s, int w, int h)
{
	if (!s)
		return VC_ERR_MISUSE;
	if (w <= 0 || h <= 0)
		return fail(s, VC_ERR_RANGE, "image size must be positive");
	if ((int64_t)w * h > ((int64_t)1 << 30))
		return fail(s, VC_ERR_LIMIT, "image too large (limit 2^30 pixels)");
	s->width = w;
	s->height = h;
	return VC_OK;
}

VC_API vc_status vc_set_camera(vc_scene *s, const double eye[3],
                               const double target[3], const double up[3],
                               double fov)
{
	if (!s || !eye || !target || !up)
		return VC_ERR_MISUSE;
	if (!v3_finite(eye) || !v3_finite(target) || !v3_finite(up) || !isfinite(fov))
		return fail(s, VC_ERR_RANGE, "every number must be finite");
	if (!(fov > 0 && fov < 180))
		return fail(s, VC_ERR_RANGE, "camera: fov must be between 0 and 180 degrees");
	double w[3], c[3];
	v3_sub(w, target, eye);
	if (!v3_finite(w))
		return fail(s, VC_ERR_RANGE, "camera: eye and target are too far "
		            "apart for a double");
	if (!(v3_normalize(w) > 0))
		return fail(s, VC_ERR_RANGE, "camera: eye and target are the same point");
	double u[3];
	v3_copy(u, up);
	if (!(v3_normalize(u) > 0))
		return fail(s, VC_ERR_RANGE, "camera: up must be non-zero");
	v3_cross(c, w, u);
	if (!(v3_len(c) > 1e-9))
		return fail(s, VC_ERR_RANGE, "camera: up is parallel to the view direction");
	v3_copy(s->cam.eye, eye);
	v3_copy(s->cam.target, target);
	v3_copy(s->cam.up, up);
	s->cam.fov = fov;
	s->cam.set = true;
	return VC_OK;
}

/* A light's position and colour, as vc_add_light and vc_set_light take
 * them. */
static vc_status light_check(vc_scene *s, const double pos[3],
                             const double color[3])
{
	if (!s || !pos || !color)
		return VC_ERR_MISUSE;
	if (!v3_finite(pos) || !v3_finite(color))
		return fail(s, VC_ERR_RANGE, "every number must be finite");
	if (color[0] < 0 || color[1] < 0 || color[2] < 0)
		return fail(s, VC_ERR_RANGE, "light: color must be >= 0");
	return VC_OK;
}

static void light_put(light *l, const double pos[3], const double color[3])
{
	v3_copy(l->pos, pos);
	for (int i = 0; i < 3; i++)
		l->color[i] = color_value(color[i]);
}

VC_API vc_status vc_add_light(vc_scene *s, const double pos[3],
                              const double color[3])
{
	vc_status st = light_check(s, pos, color);
	if (st)
		return st;
	if (!vc__grow(s, (void **)&s->lights, &s->caplights, s->nlights + 1,
	              sizeof(light)))
		return fail(s, VC_ERR_NOMEM, "out of memory");
	light_put(&s->lights[s->nlights++], pos, color);
	return VC_OK;
}

VC_API vc_status vc_get_light(const vc_scene *s, int index, double pos[3],
                              double color[3])
{
	if (!s || !pos || !color)
		return VC_ERR_MISUSE;
	if (index < 0 || index >= s->nlights)
		return VC_ERR_RANGE;
	v3_copy(pos, s->lights[index].pos);
	for (int i = 0; i < 3; i++)
		color[i] = s->lights[index].color[i];
	return VC_OK;
}

VC_API vc_status vc_set_light(vc_scene *s, int index, const double pos[3],
                              const double color[3])
{
	vc_status st = light_check(s, pos, color);
	if (st)
		return st;
	if (index < 0 || index >= s->nlights)
		return fail(s, VC_ERR_RANGE, "light: no light of that index");
	light_put(&s->lights[index], pos, color);
	return VC_OK;
}

VC_API vc_status vc_set_background(vc_scene *s, const double color[3])
{
	if (!s || !color)
		return VC_ERR_MISUSE;
	if (!v3_finite(color) || color[0] < 0 || color[1] < 0 || color[2] < 0)
		return fail(s, VC_ERR_RANGE, "background: color must be finite and >= 0");
	for (int i = 0; i < 3; i++)
		s->background[i] = color_value(color[i]);
	return VC_OK;
}

VC_API vc_status vc_set_ambient(vc_scene *s, double a)
{
	if (!s)
		return VC_ERR_MISUSE;
	if (!isfinite(a) || a < 0)
		return fail(s, VC_ERR_RANGE, "ambient must be finite and >= 0");
	s->ambient = color_value(a);
	return VC_OK;
}

VC_API vc_status vc_set_shadows(vc_scene *s, int on)
{
	if (!s)
		return VC_ERR_MISUSE;
	s->shadows = on != 0;
	return VC_OK;
}

VC_API vc_status vc_set_transparent(vc_scene *s, int on)
{
	if (!s)
		return VC_ERR_MISUSE;
	s->transparent = on != 0;
	return VC_OK;
}

VC_API vc_status vc_set_trace(vc_scene *s, int max_depth, double cutoff)
{
	if (!s)
		return VC_ERR_MISUSE;
	if (max_depth < 0 || max_depth > VC_MAX_TRACE_DEPTH)
		return fail(s, VC_ERR_RANGE, "max_depth must be 0 to 64");
	if (!(cutoff >= 0 && cutoff <= 1e30))
		return fail(s, VC_ERR_RANGE, "cutoff must be finite and >= 0");
	s->max_depth = max_depth;
	s->cutoff = (float)cutoff;
	return VC_OK;
}

VC_API vc_status vc_scene_compile(vc_scene *s)
{
	vc_status st = check_building(s);
	if (st)
		return st;
	if (s->nobj == 0)
		return fail(s, VC_ERR_MISUSE, "scene has no objects");
	/* Shared solids are expanded: a few lines of solids built from
	 * solids can stand for 2^40 primitives.  Refuse before allocating. */
	int64_t leaves = 0;
	for (int32_t i = 0; i < s->nobj; i++)
		leaves = add_leaves(leaves, s->bn[s->obj[i].solid].leaves);
	if (leaves > VC_MAX_PRIMITIVES)
		return fail(s, VC_ERR_LIMIT, "scene too large: more than 1048576 "
		            "primitives once shared solids are expanded");
	st = vc__compile(s);
	if (st) {
		free_compiled(s);
		return st;
	}
	s->compiled = true;
	return VC_OK;
}

VC_API vc_status vc_scene_info(const vc_scene *s, vc_info *out)
{
	if (!s || !out || !s->compiled)
		return VC_ERR_MISUSE;
	memset(out, 0, sizeof *out);
	out->primitives = s->nprims;
	out->planes = s->declared[SURF_PLANE];
	out->spheres = s->declared[SURF_SPHERE];
	out->cylinders = s->declared[SURF_CYLINDER];
	out->cones = s->declared[SURF_CONE];
	out->surfaces = out->planes + out->spheres + out->cylinders + out->cones;
	out->distinct_surfaces = s->nsurf;
	out->csg_nodes = s->csg_nodes;
	out->objects = s->nobj;
	out->lights = s->nlights;
	out->materials = s->nmat;
	out->depth = s->depth;
	out->width = s->width;
	out->height = s->height;
	v3_copy(out->eye, s->cam.eye);
	v3_copy(out->target, s->cam.target);
	v3_copy(out->up, s->cam.up);
	out->fov = s->cam.fov;
	v3_copy(out->center, s->bounds.c);
	out->radius = s->bounds.r;
	out->tolerance = s->tol;
	return VC_OK;
}
