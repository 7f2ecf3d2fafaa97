/*
 * threads.c - a bound on the threads of a render that the system can
 * start.  libgomp calls exit(1) from inside a parallel region when
 * pthread_create fails (under `ulimit -u`, or short of memory for
 * stacks), and a library must not end its caller; so before a render asks
 * OpenMP for n threads, n - 1 threads are created here first, held until
 * all exist, and released: the team is as large as the system allowed
 * just now.  Threads libgomp keeps from an earlier region count against
 * the limit too, so the probe errs on the safe side.
 */
#include <pthread.h>
#include <sys/resource.h>

#include <omp.h>

#include "threads.h"

typedef struct gate {
	pthread_mutex_t mu;
	pthread_cond_t cv;
	int open;
} gate;

static void *hold(void *arg)
{
	gate *g = arg;
	pthread_mutex_lock(&g->mu);
	while (!g->open)
		pthread_cond_wait(&g->cv, &g->mu);
	pthread_mutex_unlock(&g->mu);
	return NULL;
}

int thr_startable(int want)
{
	if (want <= 1)
		return 1;
	if (want > VC_THREAD_LIMIT)
		want = VC_THREAD_LIMIT;
	int lim = omp_get_thread_limit();
	if (lim >= 1 && want > lim)
		want = lim;
	struct rlimit rl;
	if (getrlimit(RLIMIT_NPROC, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY &&
	    rl.rlim_cur < (rlim_t)want)
		want = rl.rlim_cur >= 1 ? (int)rl.rlim_cur : 1;
	if (want <= 1)
		return 1;
	gate g;
	pthread_t t[VC_THREAD_LIMIT];
	if (pthread_mutex_init(&g.mu, NULL))
		return 1;
	if (pthread_cond_init(&g.cv, NULL)) {
		pthread_mutex_destroy(&g.mu);
		return 1;
	}
	g.open = 0;
	int made = 0;
	while (made < want - 1 && pthread_create(&t[made], NULL, hold, &g) == 0)
		made++;
	pthread_mutex_lock(&g.mu);
	g.open = 1;
	pthread_cond_broadcast(&g.cv);
	pthread_mutex_unlock(&g.mu);
	for (int i = 0; i < made; i++)
		pthread_join(t[i], NULL);
	pthread_cond_destroy(&g.cv);
	pthread_mutex_destroy(&g.mu);
	return made + 1;
}
