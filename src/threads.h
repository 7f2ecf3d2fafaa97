/* threads.h - how many threads a render may ask OpenMP for. */
#ifndef VC_THREADS_H
#define VC_THREADS_H

/* The most threads vc_render takes (vecino(3)); more is VC_ERR_RANGE. */
#define VC_THREAD_LIMIT 1024

/* The number of threads, at most want (1 <= want <= VC_THREAD_LIMIT), that
 * a parallel region can start now: bounded by OpenMP's thread limit and by
 * RLIMIT_NPROC, then by as many threads as could actually be created and
 * kept alive side by side a moment ago.  libgomp ends the process when it
 * cannot create a thread, so a render asks it for no more than that; at
 * least 1 (the calling thread itself). */
int thr_startable(int want);

/* The threads an image writer's call may run on: OpenMP's default
 * count, but 1 inside a parallel region (a render's row callback), where
 * the other threads are busy rendering. */
int thr_writer(void);

/* Calls fn(ctx, i, thread) for every i in [0, n), on at most threads
 * threads (the caller's among them, as thread 0; thread < threads):
 * thread k takes every threads-th i from k, the same in every run.  Plain
 * POSIX threads, not OpenMP, so that it also works in a child forked
 * after a parallel region (where libgomp's pool hangs) and nests in one;
 * when a thread cannot be created, the caller does its share. */
void thr_run(int threads, int n, void (*fn)(void *ctx, int i, int thread),
             void *ctx);

#endif
