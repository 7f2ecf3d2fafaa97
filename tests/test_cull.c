/* test_cull.c - the pruned trees of shadow and secondary segments
 * (cull.h): the leaves worth a box test are chosen, rays leaving the
 * floor do not walk it, and on random segments from surface points the
 * first hit and the shadow answer are those of the scene's tree, bit for
 * bit, while the trees walked are smaller. */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#include "camera.h"
#include "cull.h"
#include "vec.h"

/* glass.scn's objects: a floor slab, a hollow bottle cut by a
 * difference, a thin pole and a ball. */
static const char scene[] =
	"camera { eye 6.5 -9.5 7.5  target 0 0.6 2.3  fov 36 }\n"
	"light { position 8 -6 12 }\n"
	"object box { min -6 -5 -0.3  max 6 7 0 }\n"
	"solid outside = union {\n"
	"  cylinder { from 0 0 0  to 0 0 3  radius 1 }\n"
	"  cone { from 0 0 3  to 0 0 3.8  radius 1 0.38 }\n"
	"  cylinder { from 0 0 3.7  to 0 0 4.9  radius 0.38 }\n"
	"}\n"
	"solid inside = union {\n"
	"  cylinder { from 0 0 0.15  to 0 0 3  radius 0.9 }\n"
	"  cone { from 0 0 3  to 0 0 3.72  radius 0.9 0.28 }\n"
	"  cylinder { from 0 0 3.6  to 0 0 5.1  radius 0.28 }\n"
	"}\n"
	"object difference { outside inside }\n"
	"object cylinder { from 2.2 1.6 0  to 2.2 1.6 4.2  radius 0.09 }\n"
	"object sphere { center -2.1 1.2 0.7  radius 0.7 }\n";

typedef struct fixture {
	vc_scene *s;
	csg_scratch w;
	cam_basis cam;
	prune_ctx pc;
	cull c;
} fixture;

static void setup(fixture *f)
{
	f->s = vc_scene_new();
	assert_non_null(f->s);
	assert_int_equal(vc_scene_parse(f->s, scene, strlen(scene), "t"), VC_OK);
	assert_int_equal(csg_scratch_init(f->s, &f->w), VC_OK);
	cam_setup(f->s, 64, 48, &f->cam);
	assert_int_equal(prune_setup(f->s, &f->cam, &f->pc), VC_OK);
	assert_int_equal(cull_build(f->s, &f->pc, &f->c), VC_OK);
}

static void teardown(fixture *f)
{
	cull_free(f->s, &f->c);
	prune_free(f->s, &f->pc);
	csg_scratch_free(f->s, &f->w);
	vc_scene_destroy(f->s);
}

/* How many of the tested leaves are primitives of kind. */
static int tested_kind(const fixture *f, int kind)
{
	int n = 0;
	for (int32_t i = 0; i < f->s->nprims; i++)
		n += f->c.bit[i] >= 0 && f->s->prims[i].kind == kind;
	return n;
}

/* The floor slab and the pole, whose spheres are far wider than they
 * are, get box tests; the ball, whose box is wider than its sphere, does
 * not. */
static void chooses_leaves(void **state)
{
	(void)state;
	fixture f;
	setup(&f);
	assert_true(f.c.n >= 2 && f.c.n <= CULL_MAX);
	assert_int_equal(tested_kind(&f, B_BOX), 1);
	assert_true(tested_kind(&f, B_CYLINDER) >= 1);
	assert_int_equal(tested_kind(&f, B_SPHERE), 0);
	teardown(&f);
}

/* Whether the tree nodes[..root] holds primitive pr. */
static bool holds(const node *nodes, int32_t root, int32_t pr)
{
	if (root < 0)
		return false;
	const node *nd = &nodes[root];
	if (nd->op == N_LEAF)
		return nd->left == pr;
	return holds(nodes, nd->left, pr) || holds(nodes, nd->right, pr);
}

/* A ray leaving the floor's top face upwards does not walk the floor,
 * whose six planes the scene's tree would have it take; not known to
 * start on the floor, it does, the floor's box holding its start. */
static void leaves_its_start(void **state)
{
	(void)state;
	fixture f;
	setup(&f);
	double p[3] = { -4.5, -3.5, 0 }, d[3] = { -0.3, -0.2, 1 };
	v3_normalize(d);
	csg_hit h;
	assert_true(csg_first_hit(f.s, &f.w, (double[3]){ -4.5, -3.5, 5 },
	                          (double[3]){ 0, 0, -1 }, 0, INFINITY, &h));
	int32_t floor = f.s->owners[f.s->owner_first[h.surf]];
	assert_int_equal(f.s->prims[floor].kind, B_BOX);
	int32_t root;
	const node *t = cull_tree(f.s, &f.c, p, d, INFINITY, h.surf, &root);
	assert_false(holds(t, root, floor));
	assert_true(root >= 0);  /* the untested ball and bottle stay */
	t = cull_tree(f.s, &f.c, p, d, INFINITY, -1, &root);
	assert_true(holds(t, root, floor));
	/* downwards, into the floor, it is walked */
	double down[3] = { 0.3, 0.2, -1 };
	v3_normalize(down);
	t = cull_tree(f.s, &f.c, p, down, INFINITY, h.surf, &root);
	assert_true(holds(t, root, floor));
	teardown(&f);
}

/* Random surface points (primary hits from random eyes), random
 * directions: the pruned tree's answers are the scene tree's. */
static void same_answers(void **state)
{
	(void)state;
	fixture f;
	setup(&f);
	uint64_t seed = 0x5eed5eedULL;
	int hits = 0, pruned = 0;
	for (int k = 0; k < 20000; k++) {
		double o[3], d[3];
		for (int i = 0; i < 3; i++)
			o[i] = tu_uniform(&seed, -9, 9);
		o[2] = tu_uniform(&seed, -2, 9);
		double aim[3] = { tu_uniform(&seed, -4, 4), tu_uniform(&seed, -4, 4),
		                  tu_uniform(&seed, -0.5, 5) };
		v3_sub(d, aim, o);
		v3_normalize(d);
		csg_hit h;
		if (!csg_first_hit(f.s, &f.w, o, d, 0, INFINITY, &h))
			continue;
		double p[3], r[3];
		v3_madd(p, o, h.t, d);
		for (int i = 0; i < 3; i++)
			r[i] = tu_uniform(&seed, -1, 1);
		if (!(v3_normalize(r) > 0.1))
			continue;
		hits++;
		uint64_t ta = 0, tb = 0;
		csg_hit a, b;
		memset(&a, 0, sizeof a);
		memset(&b, 0, sizeof b);
		bool fa = csg_first_hit_from(f.s, &f.w, p, r, INFINITY, h.surf, &ta, &a);
		bool fb = cull_first_hit_from(f.s, &f.c, &f.w, p, r, INFINITY, h.surf,
		                              &tb, &b);
		assert_int_equal(fa, fb);
		if (fa) {
			assert_memory_equal(&a.t, &b.t, sizeof a.t);
			assert_int_equal(a.surf, b.surf);
			assert_int_equal(a.side, b.side);
		}
		assert_true(tb <= ta);
		pruned += tb < ta;
		double dist = tu_uniform(&seed, 0.01, 12);
		assert_int_equal(csg_blocked(f.s, &f.w, p, r, dist, h.surf),
		                 cull_blocked(f.s, &f.c, &f.w, p, r, dist, h.surf));
	}
	assert_true(hits > 5000);
	assert_true(pruned > hits / 10);
	teardown(&f);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(chooses_leaves),
		cmocka_unit_test(leaves_its_start),
		cmocka_unit_test(same_answers),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
