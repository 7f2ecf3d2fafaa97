/*
 * dist.h - what the files of vecino-mpi share: the vecino command spread
 * over the ranks of MPI (built with `make MPI=1`).  It is the command of
 * src/cli/ (cli.h) with its main() replaced: the same options, the same
 * stages, the same messages; these files add the ranks.
 *
 *   main.c    the start: options on every rank, the scene read by rank 0
 *             and broadcast, compiled on every rank, the end
 *   master.c  rank 0's work queue: units of tiles handed out on request,
 *             their pixels put in place, each picture written (streamed
 *             band by band when the command would stream it)
 *   worker.c  every rank's renderer (rank 0's on a thread of its own):
 *             asks for units, renders them with vc_tiles, sends them back
 *   wire.c    the messages between them, and waiting for them without
 *             spinning a core
 *
 * The protocol.  A worker sends DIST_PREFETCH requests, then one message
 * per unit it rendered (its header, then its pixels), each of which asks
 * for another unit; rank 0 answers every request with a unit or a stop,
 * in order.  A worker ends when every request it sent is answered.
 */
#ifndef VC_DIST_H
#define VC_DIST_H

#include <mpi.h>

#include "cli/cli.h"

enum { TAG_HEAD = 1, TAG_PIXELS, TAG_UNIT };

/* The pause between polls of a waiting rank: short beside a tile
 * (milliseconds), long enough that waiting costs next to nothing. */
#define DIST_POLL_NS 100000L

/* A unit's render time a worker aims at, by the tiles it asks for (as
 * many as its threads at least, DIST_MAX_WANT at most; a unit never
 * passes the end of its tile row). */
#define DIST_UNIT_SECONDS 0.01
enum { DIST_MAX_WANT = 64 };

/* Requests a worker keeps out, so that its next unit is there when it
 * finishes one. */
enum { DIST_PREFETCH = 2 };

/* A unit: a run of tiles of one tile row of one frame, (x, y) its
 * top-left pixel.  frame < 0: stop. */
typedef struct dist_unit {
	int32_t frame, x, y, w, h;
	int32_t tiles;               /* in the run */
} dist_unit;

enum { HEAD_REQUEST, HEAD_RESULT, HEAD_FAILED };

/* A worker's message to rank 0; HEAD_RESULT's pixels follow. */
typedef struct dist_head {
	int32_t kind;
	int32_t want;                /* tiles it asks for next (worker.c) */
	int32_t rc;                  /* HEAD_FAILED: exit status */
	dist_unit unit;              /* the unit it answers */
	double setup_seconds;        /* for the log: the frame's vc_tiles_new */
	double wait_seconds;         /* ... the wait for the unit */
	vc_status st;                /* ... the render's status */
	vc_stats stats;              /* HEAD_RESULT: the unit's counters */
} dist_head;

/* What every rank knows of the run. */
typedef struct dist_run {
	MPI_Comm comm;
	int rank, size;
	const options *o;
	int width, height;           /* of every frame */
	int frames;                  /* 1 for one picture */
	int tile, columns, rows;     /* the grid of the first frame's tiles */
	vc_scene *scene;             /* this rank's copy */
	double compile_seconds;      /* this rank's read + parse + compile */
	double compile_max;          /* ... the longest of any rank's */
	double bcast_seconds;        /* the scene's broadcast, at rank 0 */
	double t0;                   /* MPI_Wtime() at the start */
	size_t scene_bytes;
	FILE *log;                   /* rank 0: VECINO_MPI_LOG, or NULL */
} dist_run;

/* ---- wire.c ------------------------------------------------------------ */

/* Bytes of the pixels of a w x h unit with o's AOVs. */
size_t dist_pixel_bytes(const options *o, int w, int h);

/* A w x h framebuffer over buf (dist_pixel_bytes() of it), with o's AOVs. */
vc_framebuffer dist_unpack(const options *o, int w, int h, void *buf);

/* Waits for req, polling, so that a waiting rank leaves the core to those
 * that render; returns non-zero if a signal came meanwhile (the request
 * is then still pending). */
int dist_wait(MPI_Request *req, MPI_Status *status);

/* Blocking sends and receives through dist_wait. */
int dist_send(const void *buf, size_t bytes, int dest, int tag, MPI_Comm comm);
int dist_recv(void *buf, size_t bytes, int src, int tag, MPI_Comm comm);

/* ---- worker.c ---------------------------------------------------------- */

/* Renders units for rank 0 until it says stop.  0, or the exit status of
 * this rank's failure (told to rank 0 as well). */
int dist_work(const dist_run *run);

/* ---- master.c ---------------------------------------------------------- */

/* Rank 0: hands out every unit of every frame, writes the pictures and
 * prints the --stats; returns the exit status.  *clean tells whether
 * every rank had all its answers (then each ends by itself); otherwise
 * (a signal, a failure of MPI's) main.c ends them. */
int dist_serve(const dist_run *run, int *clean);

#endif
