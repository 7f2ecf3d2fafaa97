/*
 * cli.h - what the files of the vecino command share.  The command is not
 * part of the library: it uses the public API (vecino.h) alone, and its
 * shared names carry cli_ so that none meets an internal name of
 * libvecino.a, which it links.
 *
 * main.c runs the stages in order, each in its own file:
 *   args.c       the command line -> options (and --help, --version)
 *   output.c     where the picture goes and in which format; the write
 *   load.c       the scene text -> a compiled scene with the overrides
 *   frame.c      the pixel buffers and the render, with its progress bar
 *   frames.c     a sequence: the orbiting camera and lights, the names
 *   interrupt.c  the termination signals: stop the render, hold the write
 *   report.c     --info and --stats
 *   material.c   --material
 *
 * vecino-mpi (make MPI=1, src/mpi/dist.h) is these files with another
 * main.c, which runs the same stages over the ranks of MPI.
 *
 * A function that can end the run returns 0 to go on, or the exit status
 * (cli_parse_args() -1 to go on, as --help ends the run with 0).
 */
#ifndef VC_CLI_H
#define VC_CLI_H

#include <time.h>

#include "vecino.h"

enum { EXIT_USAGE = 2 };
enum { STATS_NONE, STATS_TEXT, STATS_JSON };
enum { FMT_AUTO, FMT_PNG, FMT_EXR };
enum { IN_AUTO, IN_SCN, IN_OPENSCAD };  /* the scene parser */

typedef struct options {
	const char *scene;      /* path, or NULL / "-" for standard input */
	const char *out;        /* path, or "-" for standard output */
	int to_stdout;          /* out is "-" or names standard output */
	int format;             /* FMT_AUTO until cli_choose_output() */
	int input;              /* IN_AUTO: from the scene's extension */
	int width, height;
	int shadows;            /* -1 as the scene says */
	int aov_z, aov_normal, aov_id;
	int info, stats, png16;  /* stats: STATS_NONE, _TEXT or _JSON */
	unsigned exr_flags;     /* --exr-compression, --exr-float */
	int exr_opts;           /* one of them was given */
	int frames;             /* --frames N; 0: one picture, out as it is */
	double orbit;           /* --orbit: degrees turned over the frames */
	int headlight;          /* the lights turn with the camera */
	int stream;             /* --no-stream: -1, the picture whole */
	int quiet;              /* no progress bar */
	int threads, tile;
	int sweeps, quadratic;   /* the paper's future work, for lossy codes */
	int aa;                 /* --aa: samples a side at most */
	double aa_threshold;
	int aa_filter, aa_uniform, aa_strict;
	int transparent;        /* -1 as the scene says */
	vc_schedule schedule;
	int auto_schedule;
	double eye[3], target[3], up[3], fov;
	int have_eye, have_target, have_up, have_fov;
	int skip_unsupported;   /* OpenSCAD: render the rest, listing them */
	vc_facets facets;       /* OpenSCAD: circles as polygons or true */
	vc_look look;           /* OpenSCAD: its preview's colours */
	vc_optics optics;       /* OpenSCAD: --material, when have_optics */
	int have_optics;
	double background[3];   /* linear RGB, when have_background */
	int have_background;
	double light[8][6];     /* --light: position, colour */
	int nlights;
	double floor[4];        /* --floor: its height z, its colour */
	int have_floor;
} options;

/* ---- args.c ------------------------------------------------------------ */

/* Fills o (zeroed first) from the command line; -1 to go on. */
int cli_parse_args(int argc, char **argv, options *o);

/* Prints "vecino: " fmt (with arg) and the --help hint; returns EXIT_USAGE. */
int cli_usage_error(const char *fmt, const char *arg);

/* ---- material.c -------------------------------------------------------- */

/* Reads --material's words into o (from vc_optics_default()); 0 for an
 * unknown or repeated keyword, a missing or malformed number, or no
 * keyword.  The values' ranges are vc_material_optics()'s to check. */
int cli_parse_material(const char *spec, vc_optics *o);

/* Whether s ends with suffix, ignoring case. */
int cli_ends_with(const char *s, const char *suffix);

/* ---- output.c ---------------------------------------------------------- */

/* Settles o->out, o->to_stdout and o->format before any work is done. */
int cli_choose_output(options *o);

/* Whether o's writer can take a w x h picture with o's AOVs, so that one
 * it cannot take is refused before any memory or time is spent on it. */
int cli_check_output(const options *o, int w, int h);

/* Writes fb to o->out in o->format, with the signals held; *seconds gets
 * the time the write took.  Returns 0, or the exit status. */
int cli_write(const options *o, const vc_framebuffer *fb, double *seconds);

/* Whether o's w x h picture is rendered streamed, band by band into the
 * writer (the same bytes as whole, at any size): unless --no-stream. */
int cli_streamed(const options *o, int w, int h);

/* Placeholder buffers of a w x h picture with o's AOVs, for the checks
 * and writers that read only which buffers there are. */
vc_framebuffer cli_shape(const options *o, int w, int h);

/* A streamed picture's writer: open, fed band by band through
 * cli_stream_rows (a vc_rows_fn), then closed (renamed into place) with
 * the signals held; a failed band keeps its status for the close's
 * message.  open and close print their errors and return 0 or the exit
 * status; close frees the writer either way, and *seconds gets its time. */
typedef struct cli_stream {
	vc_writer *w;
	vc_status st;   /* of the first failed band */
	int err;        /* errno of that failure, in the thread it failed */
	int sink_err;   /* errno of a failed write to standard output */
} cli_stream;
int cli_stream_open(const options *o, int w, int h, cli_stream *c);
int cli_stream_rows(void *ctx, const vc_framebuffer *rows, int y);
int cli_stream_close(const options *o, cli_stream *c, double *seconds);

/* Renders s streamed into o's output: the writer opened first, each band
 * written as it is done, the file closed (renamed into place) with the
 * signals held; a signal during the render stops it, and nothing is
 * written.  *seconds gets the time of the close.  0, or the exit status. */
int cli_render_stream(const vc_scene *s, const options *o, int w, int h,
                      vc_stats *stats, double *seconds);

/* ---- load.c ------------------------------------------------------------ */

/* Reads and compiles the scene, then applies -W, -H and the camera
 * options.  On 0, *out is the scene (caller destroys it); otherwise the
 * message is printed, nothing is left to free, and the exit status is
 * returned. */
int cli_load_scene(const options *o, vc_scene **out);

/* Opens o's scene (standard input for none or "-"), refusing a
 * directory; *name is its name in messages.  0, or 1 with the message
 * printed. */
int cli_open_scene(const options *o, FILE **in, const char **name);

/* cli_load_scene() from text already read (name as for messages); with
 * quiet, nothing is printed, warnings included, and a failure is 1. */
int cli_scene_from_text(const options *o, const char *text, size_t len,
                        const char *name, int quiet, vc_scene **out);

/* ---- frame.c ----------------------------------------------------------- */

/* Allocates fb's buffers for a w x h image with o's AOVs, refusing one
 * larger than the machine's memory.  Returns 0, or 1 with a message; fb is
 * to be freed with cli_free_frame() either way. */
int cli_alloc_frame(const options *o, int w, int h, vc_framebuffer *fb);
void cli_free_frame(vc_framebuffer *fb);

/* The progress bar: a line on standard error, when it is a terminal and
 * there is no --quiet, redrawn in place at most every 0.1 s with the
 * tiles done and the time left, and wiped by clear (drawn again by the
 * next draw). */
typedef struct cli_bar {
	int bar;                /* draw it */
	struct timespec start;  /* of the render */
	double last;            /* seconds from start to the last redraw; < 0
	                           before the first */
	int shown;              /* characters of the line now on the terminal */
} cli_bar;
void cli_bar_start(cli_bar *b, const options *o);
void cli_bar_draw(cli_bar *b, long done, long total);
void cli_bar_clear(cli_bar *b);

/* The render options o asks for. */
void cli_render_options(const options *o, vc_render_options *ro);

/* Renders s into fb with o's settings; a signal stops it within a row.
 * With rows, streamed (vc_render_rows(), fb only a shape) into rows.
 * Returns 0, or the exit status with its message printed. */
int cli_render(const vc_scene *s, const options *o, const vc_framebuffer *fb,
               vc_rows_fn rows, void *rows_ctx, vc_stats *stats);

/* ---- frames.c ---------------------------------------------------------- */

/* The camera and lights a sequence starts from. */
enum { CLI_MAX_LIGHTS = 64 };
typedef struct cli_rig {
	double eye[3], target[3], up[3], fov;
	double axis[3];                  /* up, of unit length */
	int nlights;
	double light[CLI_MAX_LIGHTS][3], color[CLI_MAX_LIGHTS][3];
} cli_rig;

/* The number of %d or %0Nd conversions in an output name (%% is a
 * percent sign), or -1 for anything else after a '%' or more than one. */
int cli_check_pattern(const char *name);

/* The name of frame number frame; -1 when it does not fit buf. */
int cli_frame_name(const char *pattern, int frame, char *buf, size_t size);

/* Reads the camera in effect (in) and the lights of s.  0, or 1 with a
 * message. */
int cli_frames_init(const vc_scene *s, const vc_info *in, cli_rig *rig);

/* Sets the camera, and with --headlight the lights, of frame number
 * frame.  0, or 1 with a message. */
int cli_frames_set(vc_scene *s, const options *o, const cli_rig *rig,
                   int frame);

/* ---- interrupt.c ------------------------------------------------------- */

/* Catches the termination signals: until cli_defer_signals(), one ends
 * the run at once; after it, one only marks the run as interrupted. */
void cli_catch_signals(void);
void cli_defer_signals(void);

/* The signal that interrupted the run, or 0; and the flag it is in, for
 * the render to read as it goes (vc_render_options.stop). */
int cli_interrupted(void);
const volatile sig_atomic_t *cli_interrupt_flag(void);

/* Holds (hold != 0) or releases the caught signals in this thread. */
void cli_hold_signals(int hold);

/* The message and exit status of an interrupted run; written is the
 * output already written, or NULL. */
int cli_report_interrupt(const char *written);

/* ---- report.c ---------------------------------------------------------- */

void cli_print_info(const vc_info *in);

/* Ends a run whose result is text on standard output (--info, --help,
 * --version) with status rc: when rc is 0 but that text could not be
 * written (a full disk, a closed descriptor), says so and returns 1. */
int cli_flush_stdout(int rc);

/* The --stats report of o->stats's kind (none, text or json). */
void cli_print_stats(const options *o, const vc_stats *st, int w, int h,
                     double write_s);

#endif
