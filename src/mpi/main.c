/*
 * main.c - vecino-mpi: `mpirun -np N vecino-mpi [options] scene -o out`
 * renders as `vecino [options] scene -o out` does, byte for byte, on N
 * ranks.  Every rank reads the options; rank 0 alone prints (help,
 * usage errors, the scene's errors and warnings, --info, --stats),
 * reads the scene (a file or standard input) and broadcasts its bytes;
 * every rank compiles them; then rank 0 hands out the tiles (master.c)
 * while a thread of its own renders beside the other ranks (worker.c).
 *
 * Exit status as vecino's; mpirun returns it.  A rank that fails to
 * compile what rank 0 compiled is named; a signal, or a rank that dies
 * (mpirun then stops the others), ends every rank, leaving no output.
 */
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dist.h"

/* Rank 0's value of *v, on every rank. */
static int share(const dist_run *run, int v)
{
	MPI_Bcast(&v, 1, MPI_INT, 0, run->comm);
	return v;
}

/* The options, parsed on every rank; the others' messages (the same as
 * rank 0's) go nowhere.  -1 to go on, else every rank's exit status. */
static int read_options(dist_run *run, int argc, char **argv, options *o)
{
	int saved = -1;
	if (run->rank != 0) {
		int null = open("/dev/null", O_WRONLY);
		saved = dup(STDERR_FILENO);
		if (null >= 0) {
			/* only rank 0 writes to standard output */
			dup2(null, STDOUT_FILENO);
			dup2(null, STDERR_FILENO);
			close(null);
		}
	}
	int rc = cli_parse_args(argc, argv, o);
	if (rc >= 0)
		rc = cli_flush_stdout(rc);
	else if (run->rank == 0 && !o->info && (rc = cli_choose_output(o)) == 0)
		rc = -1;
	if (saved >= 0) {
		dup2(saved, STDERR_FILENO);
		close(saved);
	}
	return share(run, rc);
}

/* Reads the whole scene on rank 0; *text is the caller's to free.  0, or
 * 1 with the message printed. */
static int read_scene(const options *o, char **text, size_t *len,
                      const char **name)
{
	FILE *in;
	*text = NULL;
	*len = 0;
	if (cli_open_scene(o, &in, name) != 0)
		return 1;
	size_t cap = 0;
	int rc = 0;
	for (;;) {
		if (*len == cap) {
			/* the parsers refuse text over their limit by name;
			 * one byte more than 1 GiB tells them it is over */
			size_t ncap = cap ? 2 * cap : 65536;
			if (cap > (size_t)1 << 30)
				break;
			char *p = realloc(*text, ncap);
			if (!p) {
				fprintf(stderr, "vecino: out of memory\n");
				rc = 1;
				break;
			}
			*text = p;
			cap = ncap;
		}
		size_t got = fread(*text + *len, 1, cap - *len, in);
		*len += got;
		if (got == 0)
			break;
	}
	if (!rc && ferror(in)) {
		fprintf(stderr, "vecino: cannot read '%s': %s\n", *name, strerror(errno));
		rc = 1;
	}
	if (in != stdin)
		fclose(in);
	return rc;
}

/* Sends rank 0's len bytes at *text to every rank (*text allocated on
 * the others; the caller frees it).  0, or 1 when memory is short on
 * some rank. */
static int broadcast(const dist_run *run, char **text, size_t *len)
{
	unsigned long long n = *len;
	MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, run->comm);
	int bad = 0;
	if (run->rank != 0) {
		*len = (size_t)n;
		*text = malloc(n ? (size_t)n : 1);
		bad = !*text;
	}
	int any;
	MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, run->comm);
	if (any) {
		if (run->rank == 0)
			fprintf(stderr, "vecino: a rank has no memory for the scene\n");
		return 1;
	}
	for (size_t at = 0; at < *len;) {
		size_t piece = *len - at < (size_t)1 << 30 ? *len - at : (size_t)1 << 30;
		MPI_Bcast(*text + at, (int)piece, MPI_BYTE, 0, run->comm);
		at += piece;
	}
	return 0;
}

/* Reads, broadcasts and compiles the scene on every rank.  0, or every
 * rank's exit status (the message printed once). */
static int load(dist_run *run, const options *o)
{
	char *text = NULL, *name_buf = NULL;
	size_t len = 0;
	const char *name = "<stdin>";
	double t0 = MPI_Wtime();
	int rc = 0;
	if (run->rank == 0)
		rc = read_scene(o, &text, &len, &name);
	if ((rc = share(run, rc)) != 0) {
		free(text);
		return rc;
	}
	double t1 = MPI_Wtime();
	/* the name too: it is part of the messages and of the parse */
	size_t nlen = strlen(name);
	char *np = (char *)name;
	rc = broadcast(run, &np, &nlen);
	if (!rc) {
		if (run->rank != 0) {
			name_buf = realloc(np, nlen + 1);
			if (name_buf)
				name_buf[nlen] = '\0';
			name = name_buf ? name_buf : "<scene>";
			if (!name_buf)
				free(np);
		}
		rc = broadcast(run, &text, &len);
	}
	run->bcast_seconds = MPI_Wtime() - t1;
	run->scene_bytes = len;
	if (rc) {
		free(text);
		free(name_buf);
		return rc;
	}
	rc = cli_scene_from_text(o, text ? text : "", len, name, run->rank != 0,
	                         &run->scene);
	run->compile_seconds = MPI_Wtime() - t1 - run->bcast_seconds +
	                       (run->rank == 0 ? t1 - t0 : 0);
	free(text);
	free(name_buf);
	MPI_Reduce(&run->compile_seconds, &run->compile_max, 1, MPI_DOUBLE,
	           MPI_MAX, 0, run->comm);
	/* rank 0 printed its own failure; another's it names */
	int *all = run->rank == 0 ? malloc(sizeof(int) * (size_t)run->size) : NULL;
	MPI_Gather(&rc, 1, MPI_INT, all, 1, MPI_INT, 0, run->comm);
	if (run->rank == 0 && rc == 0) {
		for (int r = 1; r < run->size && all && !rc; r++)
			if (all[r]) {
				fprintf(stderr, "vecino: rank %d could not compile the "
				        "scene (out of memory?)\n", r);
				rc = all[r];
			}
		if (!all)
			rc = 1;
	}
	free(all);
	if ((rc = share(run, rc)) != 0) {
		vc_scene_destroy(run->scene);
		run->scene = NULL;
	}
	return rc;
}

/* Rank 0's checks before any tile: the writer takes the size, the
 * sequence's lights, the render options; and the grid of tiles. */
static int check_render(dist_run *run, const options *o)
{
	vc_info info;
	vc_scene_info(run->scene, &info);
	run->width = info.width;
	run->height = info.height;
	run->frames = o->frames > 0 ? o->frames : 1;
	int rc = 0;
	if (run->rank == 0) {
		cli_rig rig;
		rc = cli_check_output(o, info.width, info.height);
		if (!rc && o->frames > 0)
			rc = cli_frames_init(run->scene, &info, &rig);
		vc_render_options ro;
		cli_render_options(o, &ro);
		vc_tiles *t = NULL;
		vc_status st = rc ? VC_OK : vc_tiles_new(&t, run->scene, &ro);
		if (st) {
			fprintf(stderr, "vecino: render failed: %s\n", vc_status_str(st));
			rc = 1;
		}
		vc_tiles_grid(t, &run->tile, &run->columns, &run->rows);
		vc_tiles_destroy(t);
	}
	int grid[3] = { run->tile, run->columns, run->rows };
	MPI_Bcast(grid, 3, MPI_INT, 0, run->comm);
	run->tile = grid[0];
	run->columns = grid[1];
	run->rows = grid[2];
	return share(run, rc);
}

/* VECINO_MPI_LOG=FILE: rank 0 records the run for the scaling model
 * (tests/bench/mpi_model.py): what every rank shares, then a line a unit
 * (master.c), a line a frame, and the end.  A log that cannot be opened
 * is said and skipped: it is not the picture. */
static void open_log(dist_run *run, const options *o)
{
	const char *path = getenv("VECINO_MPI_LOG");
	if (run->rank != 0 || !path || !*path)
		return;
	run->log = fopen(path, "w");
	if (!run->log) {
		fprintf(stderr, "vecino: cannot write the log '%s': %s\n", path,
		        strerror(errno));
		return;
	}
	fprintf(run->log, "run ranks=%d threads=%d width=%d height=%d frames=%d "
	        "tile=%d columns=%d rows=%d pixel_bytes=%zu scene_bytes=%zu "
	        "bcast_seconds=%.6f compile_seconds=%.6f compile_max=%.6f "
	        "start_seconds=%.6f\n", run->size, o->threads, run->width,
	        run->height, run->frames, run->tile, run->columns, run->rows,
	        dist_pixel_bytes(o, 1, 1), run->scene_bytes, run->bcast_seconds,
	        run->compile_seconds, run->compile_max, MPI_Wtime() - run->t0);
}

/* Rank 0's renderer; its failures reach the queue as any rank's do. */
static void *local_worker(void *arg)
{
	dist_work(arg);
	return NULL;
}

/* Renders and writes, every rank its part.  The exit status; *abort when
 * the ranks cannot end by themselves. */
static int render(dist_run *run, int *abort_all)
{
	*abort_all = 0;
	if (run->rank != 0) {
		int rc = dist_work(run);
		if (rc >= 128) {
			/* rank 0 may wait for this rank's answers */
			fprintf(stderr, "vecino: rank %d interrupted\n", run->rank);
			*abort_all = 1;
		}
		return rc;
	}
	pthread_t th;
	int local = pthread_create(&th, NULL, local_worker, run) == 0;
	if (!local) {
		fprintf(stderr, "vecino: cannot start rank 0's renderer\n");
		*abort_all = 1;
		return 1;
	}
	int clean = 0;
	int rc = dist_serve(run, &clean);
	if (!clean || rc >= 128) {
		*abort_all = 1;
		return rc ? rc : 1;
	}
	pthread_join(th, NULL);
	return rc;
}

static int run_ranks(dist_run *run, int argc, char **argv)
{
	options o;
	int rc = read_options(run, argc, argv, &o);
	if (rc >= 0)
		return rc;
	run->o = &o;
	cli_catch_signals();
	if ((rc = load(run, &o)) != 0)
		return rc;
	if (o.info) {
		if (run->rank == 0) {
			vc_info info;
			vc_scene_info(run->scene, &info);
			cli_print_info(&info);
			rc = cli_flush_stdout(0);
		}
	} else if ((rc = check_render(run, &o)) == 0) {
		open_log(run, &o);
		cli_defer_signals();  /* a signal now stops the render between tiles */
		int abort_all;
		rc = render(run, &abort_all);
		if (abort_all) {
			vc_scene_destroy(run->scene);
			MPI_Abort(run->comm, rc ? rc : 1);
		}
	}
	vc_scene_destroy(run->scene);
	if (run->log) {
		fprintf(run->log, "end seconds=%.6f rc=%d\n",
		        MPI_Wtime() - run->t0, rc);
		fclose(run->log);
	}
	return rc;
}

int main(int argc, char **argv)
{
	int provided = 0;
	if (MPI_Init_thread(&argc, &argv, MPI_THREAD_MULTIPLE, &provided) != MPI_SUCCESS) {
		fprintf(stderr, "vecino: MPI does not start\n");
		return 1;
	}
	dist_run run;
	memset(&run, 0, sizeof run);
	MPI_Comm_dup(MPI_COMM_WORLD, &run.comm);
	MPI_Comm_rank(run.comm, &run.rank);
	MPI_Comm_size(run.comm, &run.size);
	run.t0 = MPI_Wtime();
	int rc;
	if (provided < MPI_THREAD_MULTIPLE) {
		/* rank 0 renders on a thread beside its queue */
		if (run.rank == 0)
			fprintf(stderr, "vecino: this MPI cannot serve threads "
			        "(MPI_THREAD_MULTIPLE)\n");
		rc = 1;
	} else
		rc = run_ranks(&run, argc, argv);
	MPI_Comm_free(&run.comm);
	MPI_Finalize();
	return rc;
}
