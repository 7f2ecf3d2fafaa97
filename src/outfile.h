/*
 * outfile.h - safe replacement of an output file: the image writers write
 * into a new temporary file beside the destination and rename it over the
 * destination only when every byte has reached the file, so a failed or
 * interrupted write never leaves the destination truncated.  A symbolic
 * link is followed: the file it names is replaced, the link stays.  A
 * destination that is not a regular file (a device such as /dev/null, a
 * FIFO) is written straight into: renaming over it would replace it.
 *
 * Replacing an existing file keeps what cp(1) keeps when it writes over
 * one: its permission bits, and its owner and group where the process may
 * set them; a file the process may not write (read-only, say) is refused
 * with EACCES, as cp and the shell's '>' refuse it.  The picture is a new
 * file all the same: another hard link to the old one keeps the old
 * picture, as with mv(1) and install(1).
 *
 * Every failure with VC_ERR_IO leaves errno at the reason of the system
 * call that failed (EACCES, ENOENT, ENOSPC, ENAMETOOLONG...).
 */
#ifndef VC_OUTFILE_H
#define VC_OUTFILE_H

#include <stddef.h>
#include <stdint.h>

#include "vecino.h"

typedef struct out_file {
	const char *path;  /* the destination, borrowed from the caller */
	char *real;        /* path with its links resolved, owned; NULL when
	                      path does not exist yet */
	char *tmp;         /* the temporary file's name, owned; NULL when
	                      writing straight into the destination */
	int fd;            /* -1 once closed */
	int direct;        /* writing straight into a non-regular file */
	int failed;        /* a write failed: the file must not be committed */
	int err;           /* errno of the first failure, 0 before one */
} out_file;

/* Creates a new, empty temporary file in path's directory, or opens a
 * destination that is no regular file.  On VC_OK the caller must end with
 * out_finish(); on failure nothing is left behind. */
vc_status out_open(out_file *of, const char *path);

/* A vc_write_fn sink appending to the temporary file; ctx is an out_file. */
int out_write(void *ctx, const void *data, size_t len);

/* Writes len bytes at offset off of the file, which must be a regular
 * one (not of->direct); 0 on success, as out_write(). */
int out_pwrite(out_file *of, const void *data, size_t len, uint64_t off);

/* Ends the write begun by out_open().  When status is VC_OK and every write
 * succeeded, flushes the file to disk and renames it over the destination;
 * otherwise (or if that fails) removes the temporary file and leaves the
 * destination untouched.  Returns the status of the whole write. */
vc_status out_finish(out_file *of, vc_status status);

#endif
