/*
 * test_robust_threads.c - vc_render's thread count (issue 10, item 2):
 * negative counts and counts above VC_THREAD_LIMIT (1024, vecino(3)) are
 * VC_ERR_RANGE instead of a silent default or a crash; counts within the
 * bound render the same picture as one thread; and where the system lets
 * the process start only a few threads (RLIMIT_NPROC, `ulimit -u`), the
 * render uses as many as it can start and returns VC_OK, where libgomp
 * used to print an error and call exit(1) from inside the library.
 */
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "internal.h"
#include "testutil.h"

#define W 64
#define H 48

static vc_scene *scene(void)
{
	static const char text[] =
		"image 64 48\n"
		"camera { eye 4 -6 4 target 0 0 0 }\n"
		"shadows\n"
		"light { position 5 -3 8 }\n"
		"object difference { box { min -1 -1 -1 max 1 1 1 }\n"
		"  sphere { center 0 0 1 radius 0.8 } }\n"
		"object plane { normal 0 0 1 offset -1 }\n";
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	assert_int_equal(vc_scene_parse(s, text, sizeof text - 1, "t"), VC_OK);
	return s;
}

static vc_status render(const vc_scene *s, int threads, float *rgba,
                        vc_stats *st)
{
	vc_framebuffer fb;
	memset(&fb, 0, sizeof fb);
	fb.width = W;
	fb.height = H;
	fb.rgba = rgba;
	vc_render_options o;
	vc_render_options_default(&o);
	o.threads = threads;
	o.tile = 16;
	return vc_render(s, &o, &fb, st);
}

/* First, before any parallel region of this process: a child limited to
 * 3 threads (processes) of its user renders with 16. */
static void test_nproc_limit(void **state)
{
	(void)state;
	vc_scene *s = scene();
	fflush(stdout);
	pid_t pid = fork();
	assert_true(pid >= 0);
	if (pid == 0) {
		/* root is not held to RLIMIT_NPROC: become nobody first */
		if (getuid() == 0 && (setgid(65534) || setuid(65534)))
			_exit(4);
		if (getuid() == 0)
			_exit(4);
		struct rlimit rl = { 3, 3 };
		if (setrlimit(RLIMIT_NPROC, &rl))
			_exit(4);
		static float rgba[4 * W * H];
		vc_stats st;
		vc_status r = render(s, 16, rgba, &st);
		if (r != VC_OK)
			_exit(2);
		_exit(st.threads >= 1 && st.threads <= 3 ? 0 : 3);
	}
	int ws = 0;
	assert_int_equal(waitpid(pid, &ws, 0), pid);
	if (WIFEXITED(ws) && WEXITSTATUS(ws) == 4) {
		/* not root and the user's own processes unknown: the limit
		 * cannot be set low enough to mean anything */
		print_message("skipped: cannot run the child as another user\n");
	} else {
		if (!WIFEXITED(ws))
			fail_msg("the child died of signal %d", WTERMSIG(ws));
		if (WEXITSTATUS(ws) != 0)
			fail_msg("the child exited with %d (1: libgomp's exit, 2: not "
			         "VC_OK, 3: more threads than the limit)",
			         WEXITSTATUS(ws));
	}
	vc_scene_destroy(s);
}

static void test_threads_range(void **state)
{
	(void)state;
	vc_scene *s = scene();
	float *rgba = malloc(sizeof(float) * 4 * W * H);
	assert_non_null(rgba);
	vc_stats st;
	assert_int_equal(render(s, -1, rgba, &st), VC_ERR_RANGE);
	assert_int_equal(render(s, -1000000, rgba, &st), VC_ERR_RANGE);
	assert_int_equal(render(s, 100000, rgba, &st), VC_ERR_RANGE);
	assert_int_equal(render(s, 1025, rgba, &st), VC_ERR_RANGE);
	assert_int_equal(render(s, 0x7fffffff, rgba, &st), VC_ERR_RANGE);
	assert_int_equal(render(s, 1, rgba, &st), VC_OK);
	assert_int_equal(st.threads, 1);
	free(rgba);
	vc_scene_destroy(s);
}

/* Many more threads than cores: the same bytes as one thread. */
static void test_many_threads(void **state)
{
	(void)state;
	vc_scene *s = scene();
	float *a = malloc(sizeof(float) * 4 * W * H);
	float *b = malloc(sizeof(float) * 4 * W * H);
	assert_non_null(a);
	assert_non_null(b);
	vc_stats st;
	assert_int_equal(render(s, 1, a, &st), VC_OK);
	assert_int_equal(render(s, 48, b, &st), VC_OK);
	assert_true(st.threads >= 1 && st.threads <= 48);
	assert_memory_equal(a, b, sizeof(float) * 4 * W * H);
	assert_int_equal(render(s, 0, b, &st), VC_OK);
	assert_memory_equal(a, b, sizeof(float) * 4 * W * H);
	free(a);
	free(b);
	vc_scene_destroy(s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_nproc_limit),
		cmocka_unit_test(test_threads_range),
		cmocka_unit_test(test_many_threads),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
