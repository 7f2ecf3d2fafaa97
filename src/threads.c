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

int thr_writer(void)
{
	int n = omp_get_max_threads();
	if (omp_in_parallel())
		return 1;
	return n < VC_THREAD_LIMIT ? n : VC_THREAD_LIMIT;
}

typedef struct pool {
	int n, threads;
	void (*fn)(void *ctx, int i, int thread);
	void *ctx;
} pool;

typedef struct pool_arg {
	pool *p;
	int thread;
} pool_arg;

/* Thread k's share: every threads-th i from k.  Fixed, not first come
 * first served, so that what each thread allocates (its own buffers, the
 * libraries' below it) is the same in every run. */
static void *pool_work(void *arg)
{
	pool_arg *a = arg;
	pool *p = a->p;
	for (int i = a->thread; i < p->n; i += p->threads)
		p->fn(p->ctx, i, a->thread);
	return NULL;
}

void thr_run(int threads, int n, void (*fn)(void *ctx, int i, int thread),
             void *ctx)
{
	pool p;
	pthread_t t[VC_THREAD_LIMIT];
	pool_arg arg[VC_THREAD_LIMIT];
	int made = 0;

	if (threads > n)
		threads = n;
	if (threads > VC_THREAD_LIMIT)
		threads = VC_THREAD_LIMIT;
	p.n = n;
	p.fn = fn;
	p.ctx = ctx;
	p.threads = threads > 1 ? threads : 1;
	for (int k = 0; k < p.threads; k++) {
		arg[k].p = &p;
		arg[k].thread = k;
	}
	while (made < p.threads - 1 &&
	       pthread_create(&t[made], NULL, pool_work, &arg[made + 1]) == 0)
		made++;
	/* the shares of the threads that could not be created, here */
	for (int k = made + 1; k < p.threads; k++)
		pool_work(&arg[k]);
	pool_work(&arg[0]);
	for (int k = 0; k < made; k++)
		pthread_join(t[k], NULL);
}
