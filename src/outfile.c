/* outfile.c - temporary file + rename, shared by the PNG and EXR writers. */
/* realpath() is XSI, beyond the POSIX base the build asks for. */
#define _XOPEN_SOURCE 700

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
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
#define OUT_ADDED (sizeof OUT_SUFFIX - 1 + OUT_RANDOM)  /* bytes added */
#define OUT_NAME_MAX 255   /* when pathconf() cannot tell */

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

/* Records errno as the reason of the first failure; returns VC_ERR_IO. */
static vc_status out_fail(out_file *of)
{
	if (of->err == 0)
		of->err = errno != 0 ? errno : EIO;
	return VC_ERR_IO;
}

/* The longest file name (NAME_MAX) that the directory dest[0, dirlen)
 * takes; dirlen 0 is the current directory. */
static size_t out_name_max(const char *dest, size_t dirlen)
{
	char *dir = dirlen > 0 ? malloc(dirlen + 1) : NULL;
	long max;

	if (dirlen > 0 && dir == NULL)
		return OUT_NAME_MAX;
	if (dir != NULL) {
		memcpy(dir, dest, dirlen);
		dir[dirlen] = '\0';
	}
	max = pathconf(dir != NULL ? dir : ".", _PC_NAME_MAX);
	free(dir);
	return max > 0 ? (size_t)max : OUT_NAME_MAX;
}

/* The temporary file's name: dest's directory, then dest's file name cut
 * so that OUT_ADDED more bytes still make a name the directory takes (at a
 * character's start in UTF-8), then OUT_SUFFIX; the random characters go
 * at the end, which *rand points to.  NULL, with errno set, when dest's own
 * name is too long or memory is short. */
static char *out_tmp_name(const char *dest, char **rand)
{
	const char *slash = strrchr(dest, '/');
	size_t dirlen = slash != NULL ? (size_t)(slash - dest) + 1 : 0;
	size_t base = strlen(dest) - dirlen;
	size_t max = out_name_max(dest, dirlen), keep = base;
	char *tmp;

	if (base > max) {
		errno = ENAMETOOLONG;
		return NULL;
	}
	if (keep + OUT_ADDED > max) {
		keep = max > OUT_ADDED ? max - OUT_ADDED : 0;
		while (keep > 0 && ((unsigned char)dest[dirlen + keep] & 0xc0) == 0x80)
			keep--;
	}
	tmp = malloc(dirlen + keep + OUT_ADDED + 1);
	if (tmp == NULL) {
		errno = ENOMEM;
		return NULL;
	}
	memcpy(tmp, dest, dirlen + keep);
	memcpy(tmp + dirlen + keep, OUT_SUFFIX, sizeof OUT_SUFFIX - 1);
	*rand = tmp + dirlen + keep + sizeof OUT_SUFFIX - 1;
	return tmp;
}

/* Gives the new file fd what cp(1) keeps of a file it writes over: the
 * owner and group where the process may set them, and the permission
 * bits.  Where the group cannot be kept, the group gets no more than
 * others do, so that no one gains access. */
static void out_keep_attrs(int fd, const struct stat *old)
{
	mode_t mode = old->st_mode & 0777;
	struct stat now;

	/* owner first: a change of owner may clear the mode's set-id bits */
	if (fchown(fd, old->st_uid, old->st_gid) != 0 &&
	    fchown(fd, (uid_t)-1, old->st_gid) != 0) {
		/* not allowed: the file stays the process's own */
	}
	if (fstat(fd, &now) == 0 && now.st_gid != old->st_gid)
		mode &= ~(mode_t)(S_IRWXG & ~((mode & S_IRWXO) << 3));
	if (fchmod(fd, mode) != 0) {
		/* a file system without modes: the umask's mode stays */
	}
}

/* Not mkstemp(): it creates files with mode 0600, and the renamed image
 * would keep that mode.  open() with 0666 lets the umask decide, as for
 * any other new file; an existing destination's mode replaces that. */
vc_status out_open(out_file *of, const char *path)
{
	struct stat sb;
	char *rand;
	int replacing = 0, e;
	unsigned attempt;

	of->path = path;
	of->real = NULL;
	of->tmp = NULL;
	of->fd = -1;
	of->direct = 0;
	of->failed = 0;
	of->err = 0;
	if (path == NULL || path[0] == '\0')
		return VC_ERR_MISUSE;
	if (stat(path, &sb) == 0) {
		/* Renaming over a device, a FIFO or a link to one (/dev/null,
		 * /dev/stdout on a pipe) would replace it: write into it. */
		if (!S_ISREG(sb.st_mode)) {
			of->fd = open(path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
			if (of->fd < 0)
				return out_fail(of);
			of->direct = 1;
			return VC_OK;
		}
		/* A regular file, perhaps behind links: the temporary file
		 * goes beside the file itself, which the rename replaces;
		 * the links stay. */
		of->real = realpath(path, NULL);
		if (of->real == NULL)
			return out_fail(of);
		/* cp and '>' refuse a file the process may not write. */
		if (faccessat(AT_FDCWD, of->real, W_OK, AT_EACCESS) != 0)
			goto fail;
		replacing = 1;
	} else {
		/* A dangling link (/dev/stdout with standard output closed) is
		 * not ours to replace: the reason is stat()'s. */
		e = errno;
		if (lstat(path, &sb) == 0 || e != ENOENT) {
			errno = e;
			return out_fail(of);
		}
	}
	of->tmp = out_tmp_name(of->real != NULL ? of->real : path, &rand);
	if (of->tmp == NULL)
		goto fail;
	for (attempt = 0; attempt < OUT_TRIES; attempt++) {
		out_random_name(rand, attempt);
		of->fd = open(of->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC,
		              0666);
		if (of->fd >= 0) {
			if (replacing)
				out_keep_attrs(of->fd, &sb);
			return VC_OK;
		}
		if (errno != EEXIST && errno != EINTR)
			break;
	}
fail:
	(void)out_fail(of);
	free(of->tmp);
	of->tmp = NULL;
	free(of->real);
	of->real = NULL;
	errno = of->err;
	return errno == ENOMEM ? VC_ERR_NOMEM : VC_ERR_IO;
}

/* Writes len bytes at the end of the file, or with at >= 0 at offset at;
 * 0 on success.  write() and pwrite() may store fewer bytes than asked (a
 * signal, a nearly full disk); the next call reports the error, if any. */
static int out_put(out_file *of, const char *p, size_t len, int64_t at)
{
	if (of->failed || of->fd < 0)
		return 1;
	while (len > 0) {
		ssize_t w = at < 0 ? write(of->fd, p, len)
		                   : pwrite(of->fd, p, len, (off_t)at);
		if (w < 0) {
			if (errno == EINTR)
				continue;
			(void)out_fail(of);
			of->failed = 1;
			return 1;
		}
		p += w;
		len -= (size_t)w;
		if (at >= 0)
			at += w;
	}
	return 0;
}

int out_write(void *ctx, const void *data, size_t len)
{
	return out_put(ctx, data, len, -1);
}

int out_pwrite(out_file *of, const void *data, size_t len, uint64_t off)
{
	if (of->direct || off > (uint64_t)INT64_MAX - len)
		return 1;
	return out_put(of, data, len, (int64_t)off);
}

vc_status out_finish(out_file *of, vc_status status)
{
	if (of->fd < 0)
		return status != VC_OK ? status : VC_ERR_MISUSE;
	if (status == VC_OK && of->failed)
		status = VC_ERR_IO;
	/* fsync before rename: otherwise a crash soon after can leave the
	 * destination renamed but empty on some file systems.  EINVAL means
	 * the file system cannot sync at all, which is not a write error;
	 * a device written into directly has nothing to commit. */
	if (status == VC_OK && !of->direct && fsync(of->fd) != 0 &&
	    errno != EINVAL)
		status = out_fail(of);
	/* close() can be where a network file system reports a failed write. */
	if (close(of->fd) != 0 && status == VC_OK)
		status = out_fail(of);
	of->fd = -1;
	if (of->tmp != NULL) {
		if (status == VC_OK &&
		    rename(of->tmp, of->real != NULL ? of->real : of->path) != 0)
			status = out_fail(of);
		if (status != VC_OK)
			(void)unlink(of->tmp);
	}
	free(of->tmp);
	of->tmp = NULL;
	free(of->real);
	of->real = NULL;
	of->direct = 0;
	/* the reason, for the caller, past unlink() and free() */
	if (status == VC_ERR_IO)
		errno = of->err;
	return status;
}
