/*
 * worker.c - a rank's renderer: it keeps DIST_PREFETCH requests out, and
 * renders each unit rank 0 sends with a vc_tiles handle of the unit's
 * frame (made anew when the frame changes, as the camera turns), on the
 * rank's threads; the pixels go back with the counters, and the message
 * asks for the next unit.  On rank 0 this runs on a thread of its own
 * beside the queue (MPI_THREAD_MULTIPLE).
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

typedef struct renderer {
	const dist_run *run;
	vc_render_options ro;
	vc_tiles *tiles;
	int frame;                   /* the frame tiles was made for; -1 */
	cli_rig rig;
	void *buf;
	size_t cap;
} renderer;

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

/* Renders unit u into r's buffer; head gets the counters or the failure. */
static void render_unit(renderer *r, const dist_unit *u, dist_head *head)
{
	const options *o = r->run->o;
	size_t bytes = dist_pixel_bytes(o, u->w, u->h);
	head->unit = *u;
	if (bytes > r->cap) {
		free(r->buf);
		r->buf = malloc(bytes);
		r->cap = r->buf ? bytes : 0;
	}
	vc_status st = r->buf ? set_frame(r, u->frame) : VC_ERR_NOMEM;
	if (!st) {
		vc_framebuffer fb = dist_unpack(o, u->w, u->h, r->buf);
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
	dist_head head;
	memset(&head, 0, sizeof head);
	head.kind = HEAD_REQUEST;
	head.want = run->o->threads > 0 ? run->o->threads : omp_get_max_threads();
	int rc = 0, waiting = 0;
	for (int i = 0; i < DIST_PREFETCH; i++, waiting++)
		if (dist_send(&head, sizeof head, 0, TAG_HEAD, run->comm))
			break;
	while (waiting > 0 && !cli_interrupted()) {
		dist_unit u;
		if (dist_recv(&u, sizeof u, 0, TAG_UNIT, run->comm))
			break;
		waiting--;
		if (u.frame < 0)
			continue;  /* a stop: the other answers still come */
		if (rc) {
			/* failed before: no more renders, only answers */
			head.kind = HEAD_FAILED;
			head.unit = u;
		} else
			render_unit(&r, &u, &head);
		if (head.kind == HEAD_FAILED && !rc)
			rc = head.rc;
		if (dist_send(&head, sizeof head, 0, TAG_HEAD, run->comm))
			break;
		waiting++;
		if (head.kind == HEAD_RESULT &&
		    dist_send(r.buf, dist_pixel_bytes(run->o, u.w, u.h), 0,
		              TAG_PIXELS, run->comm))
			break;
	}
	vc_tiles_destroy(r.tiles);
	free(r.buf);
	if (!rc && cli_interrupted())
		rc = 128 + cli_interrupted();
	return rc;
}
