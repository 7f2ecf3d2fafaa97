/*
 * interrupt.c - the termination signals (SIGHUP, SIGINT, SIGQUIT, SIGTERM,
 * SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGXCPU: those whose default
 * action ends a process and that a user or a scheduler sends).  Before the
 * render one ends the run at once (nothing is open for writing yet); from
 * the render on it stops the render within a row of a tile, and during
 * the write it is held, so that the write ends whole or never begins and
 * no temporary file is left.  Exit status 128 + the signal's number.
 */
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

static const struct caught {
	int sig;
	const char *name;
} caught[] = {
	{ SIGHUP, "SIGHUP" }, { SIGINT, "SIGINT" }, { SIGQUIT, "SIGQUIT" },
	{ SIGTERM, "SIGTERM" }, { SIGUSR1, "SIGUSR1" }, { SIGUSR2, "SIGUSR2" },
	{ SIGALRM, "SIGALRM" }, { SIGVTALRM, "SIGVTALRM" }, { SIGXCPU, "SIGXCPU" },
};
enum { NCAUGHT = sizeof caught / sizeof caught[0] };

/* The first caught signal that came; 0 before. */
static volatile sig_atomic_t interrupted;

/* Set when the render begins.  Before, vecino only reads, parses and
 * compiles, which cannot stop half way, and has nothing open for writing:
 * a signal ends it at once.  From then on a signal only sets interrupted,
 * which the render polls row by row and the write waits for. */
static volatile sig_atomic_t deferred;

static const char *signal_name(int sig)
{
	for (size_t i = 0; i < NCAUGHT; i++)
		if (caught[i].sig == sig)
			return caught[i].name;
	return "a signal";
}

static void say(const char *s)
{
	ssize_t w = write(STDERR_FILENO, s, strlen(s));
	(void)w;
}

static void on_signal(int sig)
{
	if (!interrupted)
		interrupted = sig;
	if (deferred)
		return;
	/* write(), strlen() and _exit() are async-signal-safe; stdio is not */
	say("vecino: interrupted by ");
	say(signal_name(sig));
	say("; nothing written\n");
	_exit(128 + sig);
}

/* Catches the signals of the list, so that a render stops within a row
 * and nothing is written; a signal stays ignored when it was ignored at
 * start (a background job of a script, nohup). */
void cli_catch_signals(void)
{
	for (size_t i = 0; i < NCAUGHT; i++) {
		struct sigaction sa, old;
		if (sigaction(caught[i].sig, NULL, &old) == 0 && old.sa_handler == SIG_IGN)
			continue;
		memset(&sa, 0, sizeof sa);
		sa.sa_handler = on_signal;
		sigemptyset(&sa.sa_mask);
		sigaction(caught[i].sig, &sa, NULL);
	}
}

/* Holds (hold != 0) or releases the signals of the list in this thread:
 * held while the picture is written, so that no system call of the write
 * fails with EINTR; one delivered to another thread meanwhile only sets
 * interrupted. */
void cli_hold_signals(int hold)
{
	sigset_t set;
	sigemptyset(&set);
	for (size_t i = 0; i < NCAUGHT; i++)
		sigaddset(&set, caught[i].sig);
	pthread_sigmask(hold ? SIG_BLOCK : SIG_UNBLOCK, &set, NULL);
}

/* The message and exit status of an interrupted run. */
int cli_report_interrupt(const char *written)
{
	const char *name = signal_name(interrupted);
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

const volatile sig_atomic_t *cli_interrupt_flag(void)
{
	return &interrupted;
}
