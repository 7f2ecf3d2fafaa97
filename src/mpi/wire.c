/*
 * wire.c - the bytes between the ranks: a unit's pixels laid out buffer
 * after buffer (RGBA, then depth, normal and id as the AOVs ask), and
 * waiting for a message.  Open MPI's blocking calls spin a core while
 * they wait; rank 0's queue waits most of the time, and on a machine
 * with more ranks than cores that spinning would take the core from a
 * rank that renders, so every wait here polls and sleeps a little.
 */
#include <limits.h>
#include <string.h>
#include <time.h>

#include "dist.h"

size_t dist_pixel_bytes(const options *o, int w, int h)
{
	size_t n = (size_t)w * (size_t)h;
	return n * (4 * sizeof(float) + (o->aov_z ? sizeof(float) : 0) +
	            (o->aov_normal ? 3 * sizeof(float) : 0) +
	            (o->aov_id ? sizeof(int32_t) : 0));
}

vc_framebuffer dist_unpack(const options *o, int w, int h, void *buf)
{
	size_t n = (size_t)w * (size_t)h;
	char *p = buf;
	vc_framebuffer fb = { w, h, NULL, NULL, NULL, NULL };
	fb.rgba = (float *)(void *)p;
	p += 4 * n * sizeof(float);
	if (o->aov_z) {
		fb.depth = (float *)(void *)p;
		p += n * sizeof(float);
	}
	if (o->aov_normal) {
		fb.normal = (float *)(void *)p;
		p += 3 * n * sizeof(float);
	}
	if (o->aov_id)
		fb.id = (int32_t *)(void *)p;
	return fb;
}

int dist_wait(MPI_Request *req, MPI_Status *status)
{
	for (;;) {
		int flag = 0;
		MPI_Test(req, &flag, status ? status : MPI_STATUS_IGNORE);
		if (flag)
			return 0;
		if (cli_interrupted())
			return 1;
		struct timespec ts = { 0, DIST_POLL_NS };
		nanosleep(&ts, NULL);
	}
}

/* MPI counts are ints: a unit's pixels stay far below 2 GiB (a run of
 * tiles of one tile row), and the scene text is sent in pieces. */
int dist_send(const void *buf, size_t bytes, int dest, int tag, MPI_Comm comm)
{
	MPI_Request req;
	MPI_Isend(buf, (int)bytes, MPI_BYTE, dest, tag, comm, &req);
	return dist_wait(&req, NULL);
}

int dist_recv(void *buf, size_t bytes, int src, int tag, MPI_Comm comm)
{
	MPI_Request req;
	MPI_Irecv(buf, (int)bytes, MPI_BYTE, src, tag, comm, &req);
	return dist_wait(&req, NULL);
}
