/*
 * spatial.c - the pairs of touching spheres through a hierarchy of hashed
 * grids.  A sphere goes into the one cell of its level that holds its
 * centre, the level's cells being at least twice its radius (and the
 * tolerance) and at most four times; a sphere then meets only spheres of
 * its own or a coarser level whose centres lie in the 3 x 3 x 3 cells
 * around its own centre, at most.
 * Each pair is seen once, from its finer member (or the lower position
 * within one level), so the work is the spheres times the levels above
 * them, plus the pairs; an x-sweep was quadratic whenever many spheres
 * shared an x-range (a row along y).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "spatial.h"
#include "vec.h"

typedef struct cellkey {
	int64_t ix, iy, iz;
	int32_t level;
} cellkey;

typedef struct grid {
	cellkey *key;      /* per slot */
	int32_t *head;     /* first sphere of the slot's cell, -1 when empty */
	uint32_t mask;     /* slots - 1 */
	int32_t *next;     /* per sphere: the next one in its cell */
	int32_t *level;    /* per sphere */
	const bool *mark;  /* per sphere, or NULL: all marked */
} grid;

static uint32_t hash_key(const cellkey *k)
{
	uint64_t h = (uint64_t)k->ix * 0x9e3779b97f4a7c15u;
	h ^= (uint64_t)k->iy * 0xc2b2ae3d27d4eb4fu + (h >> 29);
	h ^= (uint64_t)k->iz * 0x165667b19e3779f9u + (h >> 31);
	h ^= (uint64_t)(uint32_t)k->level * 0x27d4eb2f165667c5u;
	h ^= h >> 32;
	return (uint32_t)h;
}

static bool same_key(const cellkey *a, const cellkey *b)
{
	return a->ix == b->ix && a->iy == b->iy && a->iz == b->iz &&
	       a->level == b->level;
}

/* The slot of cell k: its own, or the empty one where it would go. */
static uint32_t find_slot(const grid *g, const cellkey *k)
{
	uint32_t i = hash_key(k) & g->mask;
	while (g->head[i] >= 0 && !same_key(&g->key[i], k))
		i = (i + 1) & g->mask;
	return i;
}

/* The level of a sphere: the exponent of the smallest power of two above
 * 2 max(r, tol), raised until every centre coordinate is within
 * 2^50 cells of 0 so that the cell numbers are exact integers. */
static int32_t level_of(const sphere_env *e, double tol)
{
	double m = fmax(fmax(e->r, tol), 1e-300);
	int ex;
	frexp(2 * m, &ex);
	double c = fmax(fabs(e->c[0]), fmax(fabs(e->c[1]), fabs(e->c[2])));
	if (c > 0) {
		int ec;
		frexp(c, &ec);
		if (ex < ec - 50)
			ex = ec - 50;
	}
	return ex;
}

static cellkey cell_of(const double p[3], int32_t level)
{
	cellkey k;
	k.ix = (int64_t)floor(times_pow2(p[0], -level));
	k.iy = (int64_t)floor(times_pow2(p[1], -level));
	k.iz = (int64_t)floor(times_pow2(p[2], -level));
	k.level = level;
	return k;
}

static bool marked(const grid *g, int32_t i)
{
	return !g->mark || g->mark[i];
}

/* The first and last cells of level that sphere i can touch a sphere of
 * radius rmax in: a little more than the reach, for the roundings of the
 * cells. */
static void reach_cells(const sphere_env *env, int32_t i, int32_t level,
                        double rmax, double tol, cellkey *a, cellkey *b)
{
	double reach = (env[i].r + rmax + tol) * (1 + 1e-9);
	double lo[3], hi[3];
	for (int k = 0; k < 3; k++) {
		lo[k] = env[i].c[k] - reach;
		hi[k] = env[i].c[k] + reach;
	}
	*a = cell_of(lo, level);
	*b = cell_of(hi, level);
}

/* Reports the partners of sphere i among the spheres of one level at or
 * above its own: marked ones, and unmarked ones too when i is marked.  In
 * one level a pair is reported from its marked member, or from the lower
 * position when both are. */
static void query(const grid *g, const sphere_env *env, int32_t i,
                  int32_t level, double rmax, double tol, spatial_fn fn,
                  void *ctx)
{
	bool mi = marked(g, i);
	cellkey a, b, k;
	reach_cells(env, i, level, rmax, tol, &a, &b);
	k.level = level;
	for (k.ix = a.ix; k.ix <= b.ix; k.ix++)
		for (k.iy = a.iy; k.iy <= b.iy; k.iy++)
			for (k.iz = a.iz; k.iz <= b.iz; k.iz++)
				for (int gm = 0; gm < 2; gm++) {
					/* the marked spheres' cell, then the others' */
					if (gm == 1 && (!mi || !g->mark))
						break;
					k.level = level * 2 + gm;
					uint32_t sl = find_slot(g, &k);
					for (int32_t j = g->head[sl]; j >= 0; j = g->next[j]) {
						bool mj = marked(g, j);
						if (j == i || (level == g->level[i] &&
						               (mi && mj ? j < i : !mi)))
							continue;
						if (v3_dist(env[i].c, env[j].c) <=
						    (env[i].r + env[j].r + tol) * (1 + 1e-9))
							fn(ctx, i, j);
					}
				}
}

/* query() when every sphere is marked, as merge.c's search by keys has
 * them: a pair within one level is reported from the member whose cell
 * comes first (in the order of ix, iy, iz), or from the lower position
 * in one cell, so only the cells from the sphere's own on are looked in,
 * about half of them. */
static void query_all(const grid *g, const sphere_env *env, int32_t i,
                      int32_t level, double rmax, double tol, spatial_fn fn,
                      void *ctx)
{
	bool own_level = level == g->level[i];
	cellkey a, b, k;
	reach_cells(env, i, level, rmax, tol, &a, &b);
	/* sphere i's numbers, kept out of memory the callback may write,
	 * and squared distances: the margin of 1e-9 dwarfs their roundings */
	const double cx = env[i].c[0], cy = env[i].c[1], cz = env[i].c[2];
	const double ri = env[i].r + tol;
	cellkey own = cell_of(env[i].c, level);
	if (own_level)
		a.ix = own.ix;  /* the cells before are all behind */
	k.level = level * 2;
	for (k.ix = a.ix; k.ix <= b.ix; k.ix++)
		for (k.iy = a.iy; k.iy <= b.iy; k.iy++) {
			if (own_level && k.ix == own.ix && k.iy < own.iy)
				continue;
			for (k.iz = a.iz; k.iz <= b.iz; k.iz++) {
				bool mine = own_level && k.ix == own.ix &&
				            k.iy == own.iy;
				if (mine && k.iz < own.iz)
					continue;
				mine = mine && k.iz == own.iz;
				uint32_t sl = find_slot(g, &k);
				for (int32_t j = g->head[sl]; j >= 0; j = g->next[j]) {
					if (mine && j <= i)
						continue;
					double dx = cx - env[j].c[0], dy = cy - env[j].c[1],
					       dz = cz - env[j].c[2];
					double reach = (ri + env[j].r) * (1 + 1e-9);
					if (dx * dx + dy * dy + dz * dz <= reach * reach)
						fn(ctx, i, j);
				}
			}
		}
}

vc_status spatial_pairs(vc_scene *s, const sphere_env *env, int32_t n,
                        const bool *mark, double tol, spatial_fn fn,
                        void *ctx)
{
	if (n < 2)
		return VC_OK;
	uint32_t slots = 2;
	while (slots < 2 * (uint32_t)n)
		slots *= 2;
	grid g;
	g.mask = slots - 1;
	g.mark = mark;
	g.key = vc__alloc(s, sizeof(cellkey) * slots);
	g.head = vc__alloc(s, sizeof(int32_t) * slots);
	g.next = vc__alloc(s, sizeof(int32_t) * (size_t)n);
	g.level = vc__alloc(s, sizeof(int32_t) * (size_t)n);
	int32_t *levels = vc__alloc(s, sizeof(int32_t) * (size_t)n);
	double *rmax = vc__alloc(s, sizeof(double) * (size_t)n);
	int32_t *at = NULL;   /* per level from the least: its place in levels */
	size_t span = 0;
	vc_status st = VC_OK;
	if (!g.key || !g.head || !g.next || !g.level || !levels || !rmax) {
		st = vc_scene_fail(s, VC_ERR_NOMEM, NULL, 0, 0, "out of memory");
		goto out;
	}
	memset(g.head, 0xff, sizeof(int32_t) * slots);
	for (int32_t i = 0; i < n; i++) {
		g.level[i] = level_of(&env[i], tol);
		/* the marked and the unmarked spheres of a cell apart: the
		 * level's even and odd numbers */
		cellkey k = cell_of(env[i].c, g.level[i]);
		k.level = g.level[i] * 2 + !marked(&g, i);
		uint32_t sl = find_slot(&g, &k);
		g.key[sl] = k;
		g.next[i] = g.head[sl];
		g.head[sl] = i;
	}
	/* the distinct levels, ascending: exponents of doubles, within a
	 * few thousand of each other, so counted rather than sorted */
	int32_t lmin = g.level[0], lmax = g.level[0];
	for (int32_t i = 1; i < n; i++) {
		lmin = g.level[i] < lmin ? g.level[i] : lmin;
		lmax = g.level[i] > lmax ? g.level[i] : lmax;
	}
	span = (size_t)((int64_t)lmax - lmin) + 1;
	at = vc__alloc(s, sizeof(int32_t) * span);
	if (!at) {
		st = vc_scene_fail(s, VC_ERR_NOMEM, NULL, 0, 0, "out of memory");
		goto out;
	}
	for (size_t k = 0; k < span; k++)
		at[k] = -1;
	for (int32_t i = 0; i < n; i++)
		at[g.level[i] - lmin] = 0;
	int32_t nl = 0;
	for (size_t k = 0; k < span; k++)
		if (at[k] == 0) {
			at[k] = nl;
			rmax[nl] = 0;
			levels[nl++] = lmin + (int32_t)k;
		}
	/* each level's largest radius, which is all a query needs of it */
	for (int32_t i = 0; i < n; i++) {
		int32_t l = at[g.level[i] - lmin];
		rmax[l] = fmax(rmax[l], env[i].r);
	}
	for (int32_t i = 0; i < n; i++)
		for (int32_t l = 0; l < nl; l++)
			if (levels[l] >= g.level[i])
				(mark ? query : query_all)(&g, env, i, levels[l],
				                           rmax[l], tol, fn, ctx);
out:
	vc__free(s, g.key, sizeof(cellkey) * slots);
	vc__free(s, g.head, sizeof(int32_t) * slots);
	vc__free(s, g.next, sizeof(int32_t) * (size_t)n);
	vc__free(s, g.level, sizeof(int32_t) * (size_t)n);
	vc__free(s, levels, sizeof(int32_t) * (size_t)n);
	vc__free(s, rmax, sizeof(double) * (size_t)n);
	vc__free(s, at, sizeof(int32_t) * span);
	return st;
}
