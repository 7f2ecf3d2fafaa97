/*
 * worker.c - a rank's renderer: it keeps DIST_PREFETCH requests out, and
 * renders each unit rank 0 sends with a vc_tiles handle of the unit's
 * frame (made anew when the frame changes, as the camera turns), on the
 * rank's threads; the pixels go back with the counters, and the message
 * asks for the next unit.  The sends do not wait: a unit renders into one
 * of two outboxes while the other one's pixels are still on their way
 * (rank 0 takes them when its queue gets to them).  On rank 0 this runs on
 * a thread of its own beside the queue (MPI_THREAD_MULTIPLE).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>

#include "dist.h"

/* The progress callback of a unit: a signal stops it between tiles. */
static int check_interrupt(void *ctx, long done, long total)
{
	(void)ctx;
	(void)done;
	(void)total;
	return cli_interrupted() != 0;
}

/* A message on its way to rank 0: its header, its pixels. */
typedef struct outbox {
	dist_head head;
	void *buf;
	size_t cap;
	MPI_Request req[2];
	int sent;                    /* requests in req to complete */
} outbox;

typedef struct renderer {
	const dist_run *run;
	vc_render_options ro;
	vc_tiles *tiles;
	int frame;                   /* the frame tiles was made for; -1 */
	cli_rig rig;
	outbox box[2];
	int next;                    /* the outbox of the next unit */
} renderer;

/* Waits until b's message is out, so that b may be written again; non-zero
 * when a signal came first. */
static int drain(outbox *b)
{
	for (int i = 0; i < b->sent; i++)
		if (dist_wait(&b->req[i], NULL))
			return 1;
	b->sent = 0;
	return 0;
}

/* Sends b: its header, and with a result its pixels. */
static void post(const dist_run *run, outbox *b, size_t bytes)
{
	MPI_Isend(&b->head, (int)sizeof b->head, MPI_BYTE, 0, TAG_HEAD, run->comm,
	          &b->req[0]);
	b->sent = 1;
	if (b->head.kind == HEAD_RESULT)
		MPI_Isend(b->buf, (int)bytes, MPI_BYTE, 0, TAG_PIXELS, run->comm,
		          &b->req[b->sent++]);
}

/* Makes r ready for frame f: the camera and lights of f, a new handle. */
static vc_status set_frame(renderer *r, int f)
{
	const dist_run *run = r->run;
	if (r->tiles && r->frame == f)
		return VC_OK;
	vc_tiles_destroy(r->tiles);
	r->tiles = NULL;
	/* frames.c prints its failures; rank 0 prints for every rank, so a
	 * worker that fails only says so through its status */
	if (run->o->frames > 0 && cli_frames_set(run->scene, run->o, &r->rig, f))
		return VC_ERR_RANGE;
	r->frame = f;
	return vc_tiles_new(&r->tiles, run->scene, &r->ro);
}

/* Renders unit u into outbox b; its header gets the counters or the
 * failure. */
static void render_unit(renderer *r, const dist_unit *u, outbox *b)
{
	const options *o = r->run->o;
	dist_head *head = &b->head;
	size_t bytes = dist_pixel_bytes(o, u->w, u->h);
	head->unit = *u;
	if (bytes > b->cap) {
		free(b->buf);
		b->buf = malloc(bytes);
		b->cap = b->buf ? bytes : 0;
	}
	double t0 = MPI_Wtime();
	vc_status st = b->buf ? set_frame(r, u->frame) : VC_ERR_NOMEM;
	head->setup_seconds = MPI_Wtime() - t0;
	if (!st) {
		vc_framebuffer fb = dist_unpack(o, u->w, u->h, b->buf);
		st = vc_tiles_render(r->tiles, u->x, u->y, &fb, &head->stats);
	}
	if (st == VC_ERR_CANCELLED || cli_interrupted()) {
		head->kind = HEAD_FAILED;
		head->rc = 128 + cli_interrupted();
		head->st = VC_ERR_CANCELLED;
	} else if (st) {
		head->kind = HEAD_FAILED;
		head->rc = 1;
		head->st = st;
	} else
		head->kind = HEAD_RESULT;
}

/* The tiles to ask for next: enough for DIST_UNIT_SECONDS at the pace of
 * the unit just rendered, a multiple of the threads, so that a unit of
 * fast tiles is not mostly messages (and rank 0's answers, late on a
 * loaded machine, do not starve the rank). */
static int next_want(const dist_head *h, int threads)
{
	double per_tile = h->stats.seconds / (h->unit.tiles > 0 ? h->unit.tiles : 1);
	double n = per_tile > 0 ? DIST_UNIT_SECONDS / per_tile : DIST_MAX_WANT;
	int want = n >= DIST_MAX_WANT ? DIST_MAX_WANT : (int)n;
	want = (want + threads - 1) / threads * threads;
	return want < threads ? threads : want;
}

int dist_work(const dist_run *run)
{
	renderer r;
	memset(&r, 0, sizeof r);
	r.run = run;
	r.frame = -1;
	cli_render_options(run->o, &r.ro);
	r.ro.progress = check_interrupt;
	if (run->o->frames > 0) {
		vc_info info;
		vc_scene_info(run->scene, &info);
		/* rank 0 checked this before any unit went out */
		if (cli_frames_init(run->scene, &info, &r.rig) != 0)
			return 1;
	}
	dist_head request;
	memset(&request, 0, sizeof request);
	request.kind = HEAD_REQUEST;
	int threads = run->o->threads > 0 ? run->o->threads
	                                  : omp_get_max_threads();
	request.want = threads;
	int rc = 0, waiting = 0, stopped = 0;
	for (int i = 0; i < DIST_PREFETCH; i++, waiting++)
		if (dist_send(&request, sizeof request, 0, TAG_HEAD, run->comm)) {
			stopped = 1;
			break;
		}
	while (!stopped && waiting > 0 && !cli_interrupted()) {
		dist_unit u;
		double t0 = MPI_Wtime();
		if (dist_recv(&u, sizeof u, 0, TAG_UNIT, run->comm))
			break;
		waiting--;
		if (u.frame < 0)
			continue;  /* a stop: the other answers still come */
		outbox *box = &r.box[r.next];
		r.next ^= 1;
		if (drain(box))
			break;
		box->head = request;
		box->head.wait_seconds = MPI_Wtime() - t0;
		if (rc) {
			/* failed before: no more renders, only answers */
			box->head.kind = HEAD_FAILED;
			box->head.rc = rc;
			box->head.unit = u;
		} else
			render_unit(&r, &u, box);
		if (box->head.kind == HEAD_FAILED && !rc)
			rc = box->head.rc;
		else if (box->head.kind == HEAD_RESULT)
			box->head.want = request.want = next_want(&box->head, threads);
		post(run, box, dist_pixel_bytes(run->o, u.w, u.h));
		waiting++;
	}
	/* the last messages out before their buffers go; a signal leaves
	 * them, as main.c then ends every rank */
	for (int i = 0; i < 2; i++) {
		if (!cli_interrupted())
			drain(&r.box[i]);
		free(r.box[i].buf);
	}
	vc_tiles_destroy(r.tiles);
	if (!rc && cli_interrupted())
		rc = 128 + cli_interrupted();
	return rc;
}
