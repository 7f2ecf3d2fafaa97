/*
 * interrupt.c - SIGINT and SIGTERM.  Before the render a signal ends the
 * run at once (nothing is open for writing yet); from the render on it
 * stops the render between tiles, and during the write it is held, so
 * that the write ends whole or never begins.  Exit status 128 + the
 * signal's number.
 */
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

/* SIGINT or SIGTERM, once one has come; 0 before. */
static volatile sig_atomic_t interrupted;

/* Set when the render begins.  Before, vecino only reads, parses and
 * compiles, which cannot stop half way, and has nothing open for writing:
 * a signal ends it at once.  From then on a signal only sets interrupted,
 * which the render polls between tiles and the write waits for. */
static volatile sig_atomic_t deferred;

static void on_signal(int sig)
{
	static const char on_int[] = "vecino: interrupted by SIGINT; nothing written\n";
	static const char on_term[] = "vecino: interrupted by SIGTERM; nothing written\n";
	interrupted = sig;
	if (deferred)
		return;
	/* write() and _exit() are async-signal-safe; stdio is not */
	ssize_t w = sig == SIGINT ? write(STDERR_FILENO, on_int, sizeof on_int - 1)
	                          : write(STDERR_FILENO, on_term, sizeof on_term - 1);
	(void)w;
	_exit(128 + sig);
}

/* Catches SIGINT and SIGTERM, so that a render stops between tiles and
 * nothing is written; the signals stay ignored when they were ignored at
 * start (a background job of a script). */
void cli_catch_signals(void)
{
	static const int sigs[] = { SIGINT, SIGTERM };
	for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
		struct sigaction sa, old;
		if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
			continue;
		memset(&sa, 0, sizeof sa);
		sa.sa_handler = on_signal;
		sigemptyset(&sa.sa_mask);
		sigaction(sigs[i], &sa, NULL);
	}
}

/* Holds (hold != 0) or releases SIGINT and SIGTERM in this thread: held
 * while the picture is written, so that the write ends whole or never
 * begins and no system call of it fails with EINTR. */
void cli_hold_signals(int hold)
{
	sigset_t set;
	sigemptyset(&set);
	sigaddset(&set, SIGINT);
	sigaddset(&set, SIGTERM);
	pthread_sigmask(hold ? SIG_BLOCK : SIG_UNBLOCK, &set, NULL);
}

/* The message and exit status of an interrupted run. */
int cli_report_interrupt(const char *written)
{
	const char *name = interrupted == SIGINT ? "SIGINT" : "SIGTERM";
	if (written)
		fprintf(stderr, "vecino: interrupted by %s after '%s' was written\n",
		        name, written);
	else
		fprintf(stderr, "vecino: interrupted by %s; nothing written\n", name);
	return 128 + interrupted;
}

void cli_defer_signals(void)
{
	deferred = 1;
}

int cli_interrupted(void)
{
	return interrupted;
}
