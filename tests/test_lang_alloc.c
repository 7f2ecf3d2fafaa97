/*
 * test_lang_alloc.c - the OpenSCAD reader when the scene's allocator
 * fails: a model with every construct the reader builds is read once for
 * each allocation N of the scene hook it makes, with the N-th failing.
 * Every failure must come back as VC_ERR_NOMEM with the message "out of
 * memory" (a failure inside the builder is not the model's fault, so no
 * message may blame the model), and the scene must give back every byte.
 */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vecino.h"

/* The allocator's state: which allocation fails, the bytes held. */
typedef struct budget {
	long count, fail_at;
	size_t held;
} budget;

static void *failing_alloc(void *ud, void *ptr, size_t osize, size_t nsize)
{
	budget *b = ud;
	if (nsize == 0) {
		free(ptr);
		b->held -= osize;
		return NULL;
	}
	if (++b->count == b->fail_at)
		return NULL;
	void *p = realloc(ptr, nsize);
	if (p)
		b->held = b->held - osize + nsize;
	return p;
}

static const char model[] =
	"multmatrix([[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n"
	"\tcolor([1, 0.5, 0, 1]) difference() {\n"
	"\t\tcube(size = [2, 2, 2], center = true);\n"
	"\t\tsphere(r = 1.2);\n"
	"\t}\n"
	"}\n"
	"%cylinder(h = 2, r1 = 1, r2 = 0.5);\n"
	"intersection() { cube(1); multmatrix([[2, 0, 0, 0], [0, 1, 0, 0], "
	"[0, 0, 1, 0], [0, 0, 0, 1]]) sphere(1); }\n";

/* Reads text with the N-th allocation failing, for every N until the
 * read succeeds without the failure being reached. */
static void each_failure(const char *text)
{
	long n = 1, failures = 0;
	for (;; n++) {
		budget b = { 0, n, 0 };
		vc_scene *s = vc_scene_new_with_allocator(failing_alloc, &b);
		if (!s) {
			assert_int_equal(b.held, 0);
			failures++;
			continue;
		}
		vc_status st = vc_scene_parse_openscad(s, text, strlen(text),
		                                       "nomem.csg");
		const vc_error *e = vc_scene_error(s);
		if (st != VC_OK) {
			if (st != VC_ERR_NOMEM || strcmp(e->message, "out of memory"))
				fail_msg("allocation %ld failing: status %d, %d:%d: %s", n,
				         st, e->line, e->col, e->message);
			failures++;
		}
		vc_scene_destroy(s);
		assert_int_equal(b.held, 0);
		if (st == VC_OK && b.count < n)
			break;  /* no allocation left to fail */
	}
	assert_true(failures > 10);
}

static void test_openscad_nomem(void **state)
{
	(void)state;
	each_failure(model);
	/* a chain of moves: the builder's arrays grow inside vc_transform */
	char chain[100 * 70 + 16] = "";
	for (int i = 0; i < 100; i++)
		strcat(chain, "multmatrix([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], "
		              "[0, 0, 0, 1]]) ");
	strcat(chain, "cube(1);");
	each_failure(chain);
	/* extrusions: a non-convex polygon's pockets, a sheared disc, a
	 * revolution cut to its wedge, a hexagonal prism */
	each_failure("linear_extrude(height = 2, scale = 0.5) { polygon(points = "
	             "[[0, 0], [4, 0], [4, 1], [1, 1], [1, 4], [0, 4]]); "
	             "multmatrix([[1, 0, 0, 6], [0, 1, 0, 0], [0, 0, 1, 0], "
	             "[0, 0, 0, 1]]) circle(r = 1); }\n"
	             "rotate_extrude(angle = 90) polygon(points = [[1, 0], [3, 0], "
	             "[2, 2]]);\ncylinder(r = 1, h = 1, $fn = 6);");
	/* hulls, sums and offsets: their leaves, faces and pieces */
	each_failure("hull() { sphere(1); multmatrix([[1, 0, 0, 3], [0, 1, 0, 0], "
	             "[0, 0, 1, 0], [0, 0, 0, 1]]) sphere(0.5); }\n"
	             "minkowski() { cube(1); sphere(0.5); }\n"
	             "linear_extrude(height = 1) { offset(r = 1) square(1); "
	             "offset(delta = -0.1, chamfer = true) square(1); }\n"
	             "polyhedron(points = [[1, 0, 0], [0, 1, 0], [-1, 0, 0], "
	             "[0, -1, 0], [0, 0, 1]], faces = [[0, 1, 2, 3], [4, 1, 0], "
	             "[4, 2, 1], [4, 3, 2], [4, 0, 3]]);");
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_openscad_nomem),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
