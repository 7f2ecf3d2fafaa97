/*
 * test_lang_stack.c - both readers on a thread's stack: the scene parser
 * (vc_scene_parse) and the OpenSCAD reader (vc_scene_parse_openscad),
 * called from a pthread whose stack is 256 KiB, 1 MiB or 8 MiB, on texts
 * nested up to their limit of 20,000 levels and beyond it.  Within the
 * limit the text must read; beyond it the error must be the limit's, at
 * its place.  A reader that recursed per level would overflow the small
 * stacks: the process dies, and the test with it.
 *
 * The stack is the test's own buffer, filled with a pattern before the
 * run, so that the bytes the readers touched can be counted afterwards:
 * the high-water mark must stay within the budget that lang/GRAMMAR.md
 * documents (LANG_STACK_BUDGET).
 */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vecino.h"

/* What lang/GRAMMAR.md ("Limits") promises either reader needs of the C
 * stack at any nesting, sanitizer builds included, compiling included. */
#define LANG_STACK_BUDGET ((size_t)128 << 10)

#define PATTERN 0xa5

/* A text made of head, n copies of open, mid, n copies of close, tail;
 * caller frees. */
static char *nest(const char *head, const char *open, size_t n,
                  const char *mid, const char *close, const char *tail)
{
	size_t lh = strlen(head), lo = strlen(open), lm = strlen(mid),
	       lc = strlen(close), lt = strlen(tail);
	char *s = malloc(lh + n * (lo + lc) + lm + lt + 1), *p = s;
	assert_non_null(s);
	memcpy(p, head, lh), p += lh;
	for (size_t i = 0; i < n; i++)
		memcpy(p, open, lo), p += lo;
	memcpy(p, mid, lm), p += lm;
	for (size_t i = 0; i < n; i++)
		memcpy(p, close, lc), p += lc;
	memcpy(p, tail, lt + 1);
	return s;
}

/* One parse, run on the thread: the inputs, and what came back. */
typedef struct job {
	const char *text;
	int openscad;
	vc_status st;
	int line, col;
	char msg[128];
	int64_t primitives;
} job;

static void *run(void *arg)
{
	job *j = arg;
	vc_scene *s = vc_scene_new();
	if (!s) {
		j->st = VC_ERR_NOMEM;
		return NULL;
	}
	size_t len = strlen(j->text);
	j->st = j->openscad ? vc_scene_parse_openscad(s, j->text, len, "deep")
	                    : vc_scene_parse(s, j->text, len, "deep");
	const vc_error *e = vc_scene_error(s);
	j->line = e->line;
	j->col = e->col;
	snprintf(j->msg, sizeof j->msg, "%s", e->message ? e->message : "");
	vc_info in;
	j->primitives = j->st == VC_OK && vc_scene_info(s, &in) == VC_OK
	              ? in.primitives : -1;
	vc_scene_destroy(s);
	return NULL;
}

/* Runs j on a thread with a stack of size bytes; the bytes of it used. */
static size_t run_on_stack(job *j, size_t size)
{
	unsigned char *stack = malloc(size);
	assert_non_null(stack);
	memset(stack, PATTERN, size);
	pthread_attr_t attr;
	pthread_t th;
	assert_int_equal(pthread_attr_init(&attr), 0);
	assert_int_equal(pthread_attr_setstack(&attr, stack, size), 0);
	assert_int_equal(pthread_create(&th, &attr, run, j), 0);
	assert_int_equal(pthread_join(th, NULL), 0);
	pthread_attr_destroy(&attr);
	/* the stack grows down: the lowest byte changed marks the depth */
	size_t low = 0;
	while (low < size && stack[low] == PATTERN)
		low++;
	free(stack);
	return size - low;
}

static const size_t stack_sizes[] = { 256 << 10, 1 << 20, 8 << 20 };

/* The most stack any run used, printed at the end. */
static size_t most_used;

/* Reads text (the OpenSCAD reader when openscad) on every stack size:
 * the status must be st, the primitives prims when st is VC_OK, else
 * the error line:col: msg; and the stack used within the budget. */
static void expect(const char *text, int openscad, vc_status st,
                   int64_t prims, int line, int col, const char *msg)
{
	for (size_t i = 0; i < sizeof stack_sizes / sizeof stack_sizes[0]; i++) {
		job j = { text, openscad, VC_OK, 0, 0, "", 0 };
		size_t used = run_on_stack(&j, stack_sizes[i]);
		if (j.st != st || (st == VC_OK && j.primitives != prims)
		    || (st != VC_OK && (j.line != line || j.col != col
		                        || strcmp(j.msg, msg) != 0)))
			fail_msg("%zu KiB stack: status %d, %lld primitives, %d:%d: "
			         "'%s'; expected %d", stack_sizes[i] >> 10, j.st,
			         (long long)j.primitives, j.line, j.col, j.msg, st);
		most_used = used > most_used ? used : most_used;
		if (used > LANG_STACK_BUDGET)
			fail_msg("%zu KiB stack: %zu bytes used, budget %zu",
			         stack_sizes[i] >> 10, used, LANG_STACK_BUDGET);
	}
}

/* The text must read, with prims primitives. */
static void reads(const char *text, int openscad, int64_t prims)
{
	expect(text, openscad, VC_OK, prims, 0, 0, NULL);
}

/* The text must fail with st at line:col, msg. */
static void refused(const char *text, int openscad, vc_status st, int line,
                    int col, const char *msg)
{
	expect(text, openscad, st, 0, line, col, msg);
}

/* ---- the scene language ------------------------------------------------ */

static void test_scene_unions(void **state)
{
	(void)state;
	/* 'union { ' * 9999, the case, and the limit itself */
	char *t = nest("object ", "union { ", 9999, "sphere {}", " }", "");
	reads(t, 0, 1);
	free(t);
	t = nest("object ", "union { ", 19999, "sphere {}", " }", "");
	reads(t, 0, 1);
	free(t);
	/* the 20,001st solid is refused where it starts */
	t = nest("object ", "union { ", 20000, "sphere {}", " }", "");
	refused(t, 0, VC_ERR_LIMIT, 1, 7 + 8 * 20000 + 1,
	        "nesting too deep (limit 20000)");
	free(t);
	t = nest("object ", "union { ", 200000, "sphere {}", " }", "");
	refused(t, 0, VC_ERR_LIMIT, 1, 7 + 8 * 20000 + 1,
	        "nesting too deep (limit 20000)");
	free(t);
}

static void test_scene_mixed(void **state)
{
	(void)state;
	/* every level a CSG block with items and a second child, on lines of
	 * their own */
	char *t = nest("solid s = ", "difference {\n translate 1 0 0\n",
	               19999, "box {}", " sphere { radius 0.1 } }\n",
	               "object s\n");
	reads(t, 0, 20000);
	free(t);
	/* an unclosed block deep inside names its opener */
	t = nest("object ", "intersection {\n", 15000, "cone { from 0 0 0 to 0 0 1 radius 1 0 }",
	         "}\n", "");
	t[strlen(t) - 2] = ' ';  /* the outermost '}' */
	refused(t, 0, VC_ERR_SYNTAX, 30001, 1,
	        "'}' expected (to close '{' at line 1 col 21) near <eof>");
	free(t);
}

/* ---- OpenSCAD ---------------------------------------------------------- */

static void test_openscad_calls(void **state)
{
	(void)state;
	char *t = nest("", "group(){", 19999, "cube(1);", "}", "");
	reads(t, 1, 1);
	free(t);
	t = nest("", "group(){", 20000, "cube(1);", "}", "");
	refused(t, 1, VC_ERR_LIMIT, 1, 8 * 20000 + 1,
	        "nesting too deep (limit 20000)");
	free(t);
	/* a child without braces, and the reader's issue case of 7,500 */
	t = nest("", "multmatrix([[1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]]) ",
	         7500, "sphere(4);", "", "");  /* 13 sides: the true sphere */
	reads(t, 1, 1);
	free(t);
	/* differences and intersections deep, the framing walk too; every
	 * level moved, so that no faces coincide (merging 20,000 coincident
	 * faces is slow, and not what is tested here) */
	t = nest("", "multmatrix([[1,0,0,0.37],[0,1,0,0.37],[0,0,1,0.37],"
	         "[0,0,0,1]]) difference(){cube(2);intersection(){", 6600,
	         "sphere(1, $fn = 30);", "cube(3);}}", "");
	reads(t, 1, 2 * 6600 + 1);
	free(t);
	/* '%' parts deep, measured only, and one deep inside that fails */
	t = nest("cube(1);", "%group(){", 19998, "sphere(-1);", "}", "");
	reads(t, 1, 1);
	free(t);
}

static void test_openscad_vectors(void **state)
{
	(void)state;
	/* 20,000 nested vectors are allowed, a number inside them too */
	char *t = nest("cube(", "[", 20000, "1", "]", ");");
	refused(t, 1, VC_ERR_SYNTAX, 1, 6, "cube: 'size' must be a number or "
	        "[x, y, z] near '[[[[[[[[[[[[[[[[[[[[[[[[[[[[[...'");
	free(t);
	/* the 20,001st '[' is refused where it stands */
	t = nest("cube(", "[", 20001, "1", "]", ");");
	refused(t, 1, VC_ERR_LIMIT, 1, 6 + 20000,
	        "nesting too deep (limit 20000)");
	free(t);
	t = nest("cube(", "[\n", 300000, "", "]", ");");
	refused(t, 1, VC_ERR_LIMIT, 20001, 1, "nesting too deep (limit 20000)");
	free(t);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_scene_unions),
		cmocka_unit_test(test_scene_mixed),
		cmocka_unit_test(test_openscad_calls),
		cmocka_unit_test(test_openscad_vectors),
	};
	int failed = cmocka_run_group_tests(tests, NULL, NULL);
	printf("most stack used by a parse: %zu bytes (budget %zu)\n", most_used,
	       LANG_STACK_BUDGET);
	return failed;
}
