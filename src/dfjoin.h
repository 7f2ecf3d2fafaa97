/* dfjoin.h - raw deflate streams made to join (RFC 1951): one that ends,
 * reopened so that another may follow it (png.c, whose pieces libdeflate
 * compresses, each as a stream that ends). */
#ifndef VC_DFJOIN_H
#define VC_DFJOIN_H

#include <stddef.h>
#include <stdint.h>

/* Bytes dfjoin_reopen() may add to a stream. */
#define DFJOIN_EXTRA 5

/* Takes the raw deflate stream buf[0, len) and makes it one that does
 * not end: its final block's BFINAL bit cleared, and an empty stored
 * block (no BFINAL) appended right after that block, at the byte
 * boundary it ends on, as zlib's sync flush writes it, so that another
 * stream's blocks may follow at once.  buf must have DFJOIN_EXTRA bytes
 * beyond len.  Returns the new length, or 0 when buf is not a complete
 * stream (its blocks are read as an inflater does, without the output). */
size_t dfjoin_reopen(uint8_t *buf, size_t len);

#endif
