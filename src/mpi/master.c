/*
 * master.c - rank 0's work queue.  The units are the runs of tiles of
 * each tile row of each frame, in order (frame, row, column), as long as
 * the rank that asks wants (its threads, or more when its tiles are
 * fast: worker.c): a rank that renders slowly asks less often, so none
 * waits for another.  A
 * sequence keeps a few frames in flight at once, so that ranks go on to
 * the next frame while the last tiles of one are rendered elsewhere.
 *
 * Each frame is assembled as the single-process command would write it:
 * the whole picture in memory, written when its last tile is in, or,
 * when the command would stream it (cli_streamed()), its writer opened at
 * the frame's first unit and fed every band of tile rows once it and all
 * above it are in.  Frames are finished in order; --stats is printed for
 * each, its counters summed over the units (the same totals as one
 * process), its seconds the frame's wall time.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <omp.h>

#include "dist.h"

/* A unit's pixels on their way to rank 0. */
typedef struct pending {
	dist_head head;
	void *buf;
} pending;

/* A frame in flight. */
typedef struct slot {
	int frame;                   /* -1: free */
	options fo;                  /* o with this frame's output name */
	char name[4096];
	long tiles_left;             /* not yet back */
	vc_framebuffer fb;           /* the whole picture (not streamed) */
	cli_stream stream;           /* streamed: its writer */
	int open;                    /* the writer is open */
	void **band;                 /* streamed: each tile row's pixels */
	int *band_left;              /* ... its tiles not yet back */
	int next_band;               /* the first band not yet written */
	vc_stats stats;
	double t0, t1;               /* first unit out, last one back */
} slot;

typedef struct master {
	const dist_run *run;
	const options *o;
	int streamed;
	int window;                  /* frames in flight at most */
	slot *slots;                 /* frame f in slots[f % window] */
	int frame, row, col;         /* the next unit's first tile */
	int oldest;                  /* the first frame not finished */
	int max_run;                 /* tiles in a unit at most */
	int failed;                  /* the exit status, once failed */
	/* per rank: requests received and answered, units given */
	long *heads, *answered, *given;
	int *threads;                /* the most a rank's unit used */
	int *want;                   /* of its deferred requests */
	int *queue, qhead, qlen;     /* requests waiting for a unit, in order:
	                                a ring of size * DIST_PREFETCH */
	cli_bar bar;                 /* over every tile of the job */
	long tiles_done;
} master;

static slot *slot_of(master *m, int frame)
{
	return &m->slots[frame % m->window];
}

static void free_slot(master *m, slot *sl)
{
	if (sl->open)
		vc_writer_abort(sl->stream.w);
	if (sl->band)
		for (int r = 0; r < m->run->rows; r++)
			free(sl->band[r]);
	free(sl->band);
	free(sl->band_left);
	cli_free_frame(&sl->fb);
	memset(sl, 0, sizeof *sl);
	sl->frame = -1;
}

/* Readies the slot of frame f, at its first unit: the name, and the
 * picture's buffers or its writer.  0, or the exit status. */
static int open_slot(master *m, int f)
{
	const dist_run *run = m->run;
	slot *sl = slot_of(m, f);
	cli_bar_clear(&m->bar);  /* what follows may print */
	memset(sl, 0, sizeof *sl);
	sl->frame = f;
	sl->fo = *m->o;
	sl->tiles_left = (long)run->columns * run->rows;
	sl->t0 = MPI_Wtime();
	if (m->o->frames > 0) {
		if (cli_frame_name(m->o->out, f, sl->name, sizeof sl->name) != 0) {
			fprintf(stderr, "vecino: the name of frame %d is too long\n", f);
			return 1;
		}
		sl->fo.out = sl->name;
	}
	if (!m->streamed)
		return cli_alloc_frame(m->o, run->width, run->height, &sl->fb);
	sl->band = calloc((size_t)run->rows, sizeof *sl->band);
	sl->band_left = malloc(sizeof *sl->band_left * (size_t)run->rows);
	if (!sl->band || !sl->band_left) {
		fprintf(stderr, "vecino: out of memory\n");
		return 1;
	}
	for (int r = 0; r < run->rows; r++)
		sl->band_left[r] = run->columns;
	if (cli_stream_open(&sl->fo, run->width, run->height, &sl->stream))
		return 1;
	sl->open = 1;
	return 0;
}

/* Ends the run with status rc (the message printed): no more units, and
 * every open picture or writer thrown away. */
static void fail(master *m, int rc)
{
	if (!m->failed)
		m->failed = rc;
	for (int i = 0; i < m->window; i++)
		if (m->slots[i].frame >= 0)
			free_slot(m, &m->slots[i]);
}

/* The next unit for a rank that asks for want tiles: 1 with *u, 0 when
 * it must wait for a frame to finish, -1 when there are no more. */
static int next_unit(master *m, int want, dist_unit *u)
{
	const dist_run *run = m->run;
	if (m->failed || m->frame >= run->frames)
		return -1;
	if (m->frame >= m->oldest + m->window)
		return 0;
	if (m->row == 0 && m->col == 0) {
		int rc = open_slot(m, m->frame);
		if (rc) {
			fail(m, rc);
			return -1;
		}
	}
	/* at most a quarter of a frame's share of a rank in one unit, so
	 * that every rank has units however fast the tiles */
	int share = (int)((long)run->columns * run->rows / (4L * run->size));
	int n = want < 1 ? 1 : want > m->max_run ? m->max_run : want;
	if (n > share)
		n = share > 1 ? share : 1;
	if (n > run->columns - m->col)
		n = run->columns - m->col;
	u->frame = m->frame;
	u->x = m->col * run->tile;
	u->y = m->row * run->tile;
	u->w = u->x + n * run->tile < run->width ? n * run->tile : run->width - u->x;
	u->h = u->y + run->tile < run->height ? run->tile : run->height - u->y;
	u->tiles = n;
	if ((m->col += n) == run->columns) {
		m->col = 0;
		if (++m->row == run->rows) {
			m->row = 0;
			m->frame++;
		}
	}
	return 1;
}

/* Answers rank src's request: a unit, a stop, or later (queued). */
static void answer(master *m, int src, int want)
{
	dist_unit u;
	int got = next_unit(m, want, &u);
	if (got == 0) {
		m->want[src] = want;
		m->queue[(m->qhead + m->qlen++) % (m->run->size * DIST_PREFETCH)] = src;
		return;
	}
	if (got < 0)
		memset(&u, 0, sizeof u), u.frame = -1;
	else
		m->given[src]++;
	m->answered[src]++;
	/* a unit is a few ints: it goes out at once (eagerly) */
	MPI_Send(&u, (int)sizeof u, MPI_BYTE, src, TAG_UNIT, m->run->comm);
}

/* Copies the unit's pixels, fb (from the unit's top-left), into to, whose
 * first row is picture row y0. */
static void place(const dist_unit *u, const vc_framebuffer *fb,
                  const vc_framebuffer *to, int y0)
{
	for (int r = 0; r < u->h; r++) {
		size_t at = (size_t)(u->y - y0 + r) * (size_t)to->width + (size_t)u->x;
		size_t from = (size_t)r * (size_t)u->w, n = (size_t)u->w;
		memcpy(to->rgba + 4 * at, fb->rgba + 4 * from, 4 * n * sizeof(float));
		if (to->depth)
			memcpy(to->depth + at, fb->depth + from, n * sizeof(float));
		if (to->normal)
			memcpy(to->normal + 3 * at, fb->normal + 3 * from,
			       3 * n * sizeof(float));
		if (to->id)
			memcpy(to->id + at, fb->id + from, n * sizeof(int32_t));
	}
}

/* Streamed: writes the bands of sl that are complete, in order. */
static int write_bands(master *m, slot *sl)
{
	const dist_run *run = m->run;
	while (sl->next_band < run->rows && sl->band_left[sl->next_band] == 0) {
		int r = sl->next_band;
		int y = r * run->tile;
		int h = y + run->tile < run->height ? run->tile : run->height - y;
		vc_framebuffer band = dist_unpack(m->o, run->width, h, sl->band[r]);
		/* the signals wait, as for a write of the whole picture */
		cli_hold_signals(1);
		int stop = cli_stream_rows(&sl->stream, &band, y);
		cli_hold_signals(0);
		free(sl->band[r]);
		sl->band[r] = NULL;
		sl->next_band++;
		if (stop)
			return 1;
	}
	return 0;
}

/* Puts a unit's pixels, buf, in its frame. */
static int take(master *m, const dist_unit *u, const vc_stats *st, void *buf)
{
	const dist_run *run = m->run;
	slot *sl = slot_of(m, u->frame);
	vc_framebuffer fb = dist_unpack(m->o, u->w, u->h, buf);
	vc_stats_add(&sl->stats, st);
	if (!m->streamed)
		place(u, &fb, &sl->fb, 0);
	else {
		int r = u->y / run->tile;
		if (!sl->band[r]) {
			sl->band[r] = malloc(dist_pixel_bytes(m->o, run->width, u->h));
			if (!sl->band[r]) {
				cli_bar_clear(&m->bar);
				fprintf(stderr, "vecino: out of memory\n");
				return 1;
			}
		}
		vc_framebuffer band = dist_unpack(m->o, run->width, u->h, sl->band[r]);
		place(u, &fb, &band, u->y);
		sl->band_left[r] -= u->tiles;
		if (write_bands(m, sl)) {
			/* the writer failed: its close says why */
			double s;
			cli_bar_clear(&m->bar);
			sl->open = 0;
			return cli_stream_close(&sl->fo, &sl->stream, &s);
		}
	}
	if ((sl->tiles_left -= u->tiles) == 0)
		sl->t1 = MPI_Wtime();
	return 0;
}

/* Writes the frames that are complete, oldest first, and prints their
 * --stats.  0, or the exit status. */
static int finish_frames(master *m)
{
	const dist_run *run = m->run;
	while (m->oldest < m->frame) {  /* only a frame handed out whole */
		slot *sl = slot_of(m, m->oldest);
		if (sl->frame != m->oldest || sl->tiles_left > 0)
			return 0;
		cli_bar_clear(&m->bar);
		double write_s = 0;
		int rc;
		if (m->streamed) {
			sl->open = 0;
			rc = cli_stream_close(&sl->fo, &sl->stream, &write_s);
		} else
			rc = cli_write(&sl->fo, &sl->fb, &write_s);
		if (rc)
			return rc;
		sl->stats.seconds = sl->t1 - sl->t0;
		sl->stats.threads = 0;
		for (int r = 0; r < run->size; r++)
			sl->stats.threads += m->threads[r];
		cli_print_stats(&sl->fo, &sl->stats, run->width, run->height, write_s);
		if (run->log)
			fprintf(run->log, "frame frame=%d seconds=%.6f write_seconds=%.6f "
			        "at=%.6f\n", sl->frame, sl->stats.seconds, write_s,
			        MPI_Wtime() - run->t0);
		free_slot(m, sl);
		m->oldest++;
	}
	return 0;
}

/* Answers the queued requests that can be answered now. */
static void serve_queue(master *m)
{
	while (m->qlen > 0) {
		int src = m->queue[m->qhead];
		if (!m->failed && m->frame < m->run->frames &&
		    m->frame >= m->oldest + m->window)
			return;
		m->qhead = (m->qhead + 1) % (m->run->size * DIST_PREFETCH);
		m->qlen--;
		answer(m, src, m->want[src]);
	}
}

/* Whether every rank has had every answer it waits for. */
static int all_answered(const master *m)
{
	for (int r = 0; r < m->run->size; r++)
		if (m->heads[r] != DIST_PREFETCH + m->given[r] ||
		    m->answered[r] != m->heads[r])
			return 0;
	return 1;
}

/* Frames in flight: enough that every rank has units while a frame's
 * last tiles are out, within half the memory for whole pictures. */
static int frames_window(const dist_run *run, int streamed)
{
	const options *o = run->o;
	int threads = o->threads > 0 ? o->threads : omp_get_max_threads();
	double out = (double)run->size * (DIST_PREFETCH + 1) * threads;
	double per_frame = (double)run->columns * run->rows;
	double w = 1 + out / per_frame + 1;
	if (!streamed) {
		double bytes = (double)dist_pixel_bytes(o, run->width, run->height) + 16.0 * run->width * run->height;
		long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
		if (pages > 0 && page > 0 && w * bytes > 0.5 * (double)pages * (double)page)
			w = 0.5 * (double)pages * (double)page / bytes;
	}
	if (w > run->frames)
		w = run->frames;
	if (w > 64)
		w = 64;
	return w < 1 ? 1 : (int)w;
}

static void free_master(master *m)
{
	if (m->slots)
		for (int i = 0; i < m->window; i++)
			if (m->slots[i].frame >= 0)
				free_slot(m, &m->slots[i]);
	free(m->slots);
	free(m->heads);
	free(m->answered);
	free(m->given);
	free(m->threads);
	free(m->want);
	free(m->queue);
}

int dist_serve(const dist_run *run, int *clean)
{
	master m;
	memset(&m, 0, sizeof m);
	m.run = run;
	m.o = run->o;
	m.streamed = cli_streamed(run->o, run->width, run->height);
	m.window = frames_window(run, m.streamed);
	/* a unit's pixels go in one message, whose size MPI counts in ints */
	size_t per_tile = dist_pixel_bytes(run->o, run->tile, run->tile);
	m.max_run = per_tile > 0 ? (int)((1u << 30) / per_tile) : 1;
	if (m.max_run < 1) {
		fprintf(stderr, "vecino: a tile of %d pixels a side is too large "
		        "to send between ranks\n", run->tile);
		m.failed = 1;
	}
	size_t n = (size_t)run->size;
	m.slots = malloc(sizeof *m.slots * (size_t)m.window);
	m.heads = calloc(n, sizeof *m.heads);
	m.answered = calloc(n, sizeof *m.answered);
	m.given = calloc(n, sizeof *m.given);
	m.threads = calloc(n, sizeof *m.threads);
	m.want = calloc(n, sizeof *m.want);
	/* a rank has at most DIST_PREFETCH requests out */
	m.queue = calloc(n * DIST_PREFETCH, sizeof *m.queue);
	if (!m.slots || !m.heads || !m.answered || !m.given || !m.threads ||
	    !m.want || !m.queue) {
		fprintf(stderr, "vecino: out of memory\n");
		free_master(&m);
		*clean = 0;
		return 1;
	}
	for (int i = 0; i < m.window; i++)
		m.slots[i].frame = -1;
	cli_bar_start(&m.bar, m.o);
	long total = (long)run->columns * run->rows * run->frames;

	/* the header being received, then the pixels on their way: req[0]
	 * for the header, req[1 + i] for pend[i] */
	int npend = 0, cpend = 2 * run->size;
	pending *pend = malloc(sizeof *pend * (size_t)cpend);
	MPI_Request *req = malloc(sizeof *req * (size_t)(cpend + 1));
	if (!pend || !req) {
		fprintf(stderr, "vecino: out of memory\n");
		free(pend);
		free(req);
		free_master(&m);
		*clean = 0;
		return 1;
	}
	dist_head head;
	MPI_Irecv(&head, (int)sizeof head, MPI_BYTE, MPI_ANY_SOURCE, TAG_HEAD,
	          run->comm, &req[0]);
	int broken = 0;
	while (!broken && (!all_answered(&m) || npend > 0)) {
		int idx = MPI_UNDEFINED, flag = 0;
		MPI_Status status;
		/* pixels first, so that what came is put away before more comes */
		if (npend > 0)
			MPI_Testany(npend, req + 1, &idx, &flag, MPI_STATUS_IGNORE);
		if (flag && idx != MPI_UNDEFINED)
			idx++;
		else if (req[0] != MPI_REQUEST_NULL) {
			MPI_Test(&req[0], &flag, &status);
			idx = flag ? 0 : MPI_UNDEFINED;
		}
		if (!flag || idx == MPI_UNDEFINED) {
			if (cli_interrupted())
				break;  /* main.c ends every rank */
			struct timespec ts = { 0, DIST_POLL_NS };
			nanosleep(&ts, NULL);
			continue;
		}
		if (idx > 0) {
			/* a unit's pixels are in */
			pending *pd = &pend[idx - 1];
			const dist_unit *u = &pd->head.unit;
			int rc = m.failed ? 0 : take(&m, u, &pd->head.stats, pd->buf);
			if (rc)
				fail(&m, rc);
			else if (!m.failed)
				cli_bar_draw(&m.bar, m.tiles_done += u->tiles, total);
			free(pd->buf);
			*pd = pend[npend - 1];
			req[idx] = req[npend];
			npend--;
			if (!m.failed && (rc = finish_frames(&m)) != 0)
				fail(&m, rc);
			serve_queue(&m);
			continue;
		}
		int src = status.MPI_SOURCE;
		m.heads[src]++;
		if (head.kind == HEAD_RESULT) {
			const dist_unit *u = &head.unit;
			size_t bytes = dist_pixel_bytes(m.o, u->w, u->h);
			if (npend == cpend) {
				/* eager sends complete at once: a fast rank may have
				 * several on their way */
				pending *np = realloc(pend, sizeof *pend * (size_t)(2 * cpend));
				if (np)
					pend = np;
				MPI_Request *nr = np ? realloc(req, sizeof *req *
				                               (size_t)(2 * cpend + 1)) : NULL;
				if (nr) {
					req = nr;
					cpend *= 2;
				}
			}
			pending *pd = &pend[npend];
			pd->buf = npend < cpend ? malloc(bytes) : NULL;
			if (!pd->buf) {
				fprintf(stderr, "vecino: out of memory\n");
				broken = 1;
				break;
			}
			pd->head = head;
			MPI_Irecv(pd->buf, (int)bytes, MPI_BYTE, src, TAG_PIXELS,
			          run->comm, &req[1 + npend]);
			npend++;
			if (head.stats.threads > m.threads[src])
				m.threads[src] = head.stats.threads;
			if (run->log)
				fprintf(run->log, "unit rank=%d frame=%d x=%d y=%d w=%d "
				        "h=%d tiles=%d seconds=%.6f setup=%.6f wait=%.6f "
				        "rays=%llu bytes=%zu at=%.6f\n", src, u->frame, u->x,
				        u->y, u->w, u->h, u->tiles, head.stats.seconds,
				        head.setup_seconds, head.wait_seconds,
				        (unsigned long long)head.stats.rays, bytes,
				        MPI_Wtime() - run->t0);
		} else if (head.kind == HEAD_FAILED && !m.failed) {
			cli_bar_clear(&m.bar);
			if (head.rc > 128)
				fprintf(stderr, "vecino: rank %d was interrupted\n", src);
			else
				fprintf(stderr, "vecino: rank %d: render failed: %s\n", src,
				        vc_status_str(head.st));
			fail(&m, head.rc);
		}
		/* the next unit goes out at once: it needs no pixel of this one */
		answer(&m, src, head.want);
		serve_queue(&m);
		if (!all_answered(&m))
			MPI_Irecv(&head, (int)sizeof head, MPI_BYTE, MPI_ANY_SOURCE,
			          TAG_HEAD, run->comm, &req[0]);
		else
			req[0] = MPI_REQUEST_NULL;
	}
	if (req[0] != MPI_REQUEST_NULL) {
		MPI_Cancel(&req[0]);
		MPI_Wait(&req[0], MPI_STATUS_IGNORE);
	}
	for (int i = 0; i < npend; i++)
		free(pend[i].buf);  /* left only when every rank is ended */
	free(pend);
	free(req);
	cli_bar_clear(&m.bar);
	int rc = m.failed;
	if (cli_interrupted()) {
		fail(&m, 128 + cli_interrupted());
		rc = cli_report_interrupt(NULL);
	}
	*clean = all_answered(&m) && !broken && npend == 0;
	if (!rc && !*clean)
		rc = 1;
	free_master(&m);
	return rc;
}
