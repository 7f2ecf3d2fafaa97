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

/* A thread of its own that runs jobs one after the other, in the order
 * they were pushed: a writer's compression behind a streamed render
 * (png.c), so that the render's thread that hands a band in goes back to
 * rendering instead of holding the band lock through a deflate.  At most
 * THR_QUEUE_JOBS jobs wait or run; a push waits while that many do. */
#define THR_QUEUE_JOBS 4
typedef struct thr_queue thr_queue;

/* NULL when there is no memory or no thread for it: the caller then runs
 * its jobs itself. */
thr_queue *thr_queue_new(void);

/* Queues fn(ctx); returns the job's number, 1 for the first. */
long thr_queue_push(thr_queue *q, void (*fn)(void *ctx), void *ctx);

/* Waits until job n and every one before it have run (n <= 0: none);
 * whatever they wrote is then visible to the caller. */
void thr_queue_wait(thr_queue *q, long n);

/* Runs what is queued, ends the thread and frees q; NULL is a no-op. */
void thr_queue_free(thr_queue *q);

#endif
