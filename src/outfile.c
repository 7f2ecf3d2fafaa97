/* outfile.c - temporary file + rename, shared by the PNG and EXR writers. */
/* realpath() is XSI, beyond the POSIX base the build asks for. */
#define _XOPEN_SOURCE 700

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "internal.h"
#include "outfile.h"

#define OUT_SUFFIX ".tmp"
#define OUT_RANDOM 6       /* random characters after the suffix */
#define OUT_TRIES 100      /* names tried before giving up */

/* splitmix64's finaliser: spreads the few varying bits of the seed (time,
 * pid, address, attempt) over the whole word. */
static uint64_t out_mix(uint64_t x)
{
	x += 0x9e3779b97f4a7c15u;
	x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9u;
	x = (x ^ (x >> 27)) * 0x94d049bb133111ebu;
	return x ^ (x >> 31);
}

/* Writes OUT_RANDOM name characters for attempt number `attempt` at dst.
 * The name only needs to be unlikely to exist; O_EXCL makes it safe. */
static void out_random_name(char *dst, unsigned attempt)
{
	static const char set[] =
		"abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
	struct timespec ts = {0, 0};
	uint64_t x;
	int i;

	(void)clock_gettime(CLOCK_REALTIME, &ts);
	/* The address of a local differs between threads of one process,
	 * getpid() between processes, the clock and attempt between calls. */
	x = (uint64_t)ts.tv_sec * 1000000007u + (uint64_t)ts.tv_nsec;
	x = out_mix(x ^ ((uint64_t)getpid() << 32) ^ (uint64_t)(uintptr_t)&ts);
	x = out_mix(x + attempt);
	for (i = 0; i < OUT_RANDOM; i++) {
		dst[i] = set[x % (sizeof set - 1)];
		x /= sizeof set - 1;
	}
	dst[OUT_RANDOM] = '\0';
}

/* Not mkstemp(): it creates files with mode 0600, and the renamed image
 * would keep that mode.  open() with 0666 lets the umask decide, as for
 * any other new file. */
vc_status out_open(out_file *of, const char *path)
{
	const char *dest;
	struct stat sb;
	size_t n;
	unsigned attempt;

	of->path = path;
	of->real = NULL;
	of->tmp = NULL;
	of->fd = -1;
	of->direct = 0;
	of->failed = 0;
	if (path == NULL || path[0] == '\0')
		return VC_ERR_MISUSE;
	if (stat(path, &sb) == 0) {
		/* Renaming over a device, a FIFO or a link to one (/dev/null,
		 * /dev/stdout on a pipe) would replace it: write into it. */
		if (!S_ISREG(sb.st_mode)) {
			of->fd = open(path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
			if (of->fd < 0)
				return VC_ERR_IO;
			of->direct = 1;
			return VC_OK;
		}
		/* A regular file, perhaps behind links: the temporary file
		 * goes beside the file itself, which the rename replaces;
		 * the links stay. */
		of->real = realpath(path, NULL);
		if (of->real == NULL)
			return VC_ERR_IO;
	} else if (lstat(path, &sb) == 0) {
		/* A dangling link (/dev/stdout with standard output closed):
		 * not ours to replace. */
		return VC_ERR_IO;
	}
	dest = of->real != NULL ? of->real : path;
	n = strlen(dest);
	if (n > SIZE_MAX - sizeof OUT_SUFFIX - OUT_RANDOM)
		goto fail;
	of->tmp = malloc(n + sizeof OUT_SUFFIX + OUT_RANDOM);
	if (of->tmp == NULL) {
		free(of->real);
		of->real = NULL;
		return VC_ERR_NOMEM;
	}
	memcpy(of->tmp, dest, n);
	memcpy(of->tmp + n, OUT_SUFFIX, sizeof OUT_SUFFIX - 1);
	for (attempt = 0; attempt < OUT_TRIES; attempt++) {
		out_random_name(of->tmp + n + sizeof OUT_SUFFIX - 1, attempt);
		of->fd = open(of->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC,
		              0666);
		if (of->fd >= 0)
			return VC_OK;
		if (errno != EEXIST && errno != EINTR)
			break;
	}
	free(of->tmp);
	of->tmp = NULL;
fail:
	free(of->real);
	of->real = NULL;
	return VC_ERR_IO;
}

int out_write(void *ctx, const void *data, size_t len)
{
	out_file *of = ctx;
	const char *p = data;

	if (of->failed || of->fd < 0)
		return 1;
	while (len > 0) {
		ssize_t w = write(of->fd, p, len);
		if (w < 0) {
			if (errno == EINTR)
				continue;
			of->failed = 1;
			return 1;
		}
		/* write() may store fewer bytes than asked (a signal, a nearly
		 * full disk); the next call reports the error, if any. */
		p += w;
		len -= (size_t)w;
	}
	return 0;
}

vc_status out_finish(out_file *of, vc_status status)
{
	if (of->direct) {
		/* Nothing to commit or remove: the bytes went where they go. */
		if (status == VC_OK && of->failed)
			status = VC_ERR_IO;
		if (close(of->fd) != 0 && status == VC_OK)
			status = VC_ERR_IO;
		of->fd = -1;
		of->direct = 0;
		free(of->real);
		of->real = NULL;
		return status;
	}
	if (of->tmp == NULL)
		return status != VC_OK ? status : VC_ERR_MISUSE;
	if (status == VC_OK && of->failed)
		status = VC_ERR_IO;
	/* fsync before rename: otherwise a crash soon after can leave the
	 * destination renamed but empty on some file systems.  EINVAL means
	 * the file system cannot sync at all, which is not a write error. */
	if (status == VC_OK && fsync(of->fd) != 0 && errno != EINVAL)
		status = VC_ERR_IO;
	/* close() can be where a network file system reports a failed write. */
	if (close(of->fd) != 0 && status == VC_OK)
		status = VC_ERR_IO;
	of->fd = -1;
	if (status == VC_OK &&
	    rename(of->tmp, of->real != NULL ? of->real : of->path) != 0)
		status = VC_ERR_IO;
	if (status != VC_OK)
		(void)unlink(of->tmp);
	free(of->tmp);
	of->tmp = NULL;
	free(of->real);
	of->real = NULL;
	return status;
}
