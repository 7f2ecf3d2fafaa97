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

#endif
