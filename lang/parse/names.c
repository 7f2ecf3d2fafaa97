/*
 * names.c - the tables of defined solids and materials of the scene
 * parser: open addressing with linear probing on FNV-1a.  Names point
 * into the scene text, which outlives the tables.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "parser.h"

static size_t hash_name(const char *s, size_t len)
{
	uint64_t h = 1469598103934665603u;       /* FNV-1a */
	for (size_t i = 0; i < len; i++) {
		h ^= (unsigned char)s[i];
		h *= 1099511628211u;
	}
	return (size_t)h;
}

/* The entry of name, or NULL. */
const name_entry *names_find(const name_table *tb, const char *s,
                             size_t len)
{
	if (tb->size == 0)
		return NULL;
	size_t mask = tb->size - 1;
	for (size_t i = hash_name(s, len) & mask;; i = (i + 1) & mask) {
		const name_entry *e = &tb->slot[i];
		if (!e->name)
			return NULL;
		if (e->len == len && memcmp(e->name, s, len) == 0)
			return e;
	}
}

static void names_put(name_table *tb, const name_entry *e)
{
	size_t mask = tb->size - 1;
	size_t i = hash_name(e->name, e->len) & mask;
	while (tb->slot[i].name)
		i = (i + 1) & mask;
	tb->slot[i] = *e;
	tb->n++;
}

/* Adds a name not in the table; false when memory is short. */
int names_add(name_table *tb, const char *s, size_t len, int32_t value,
              int line)
{
	if (2 * (tb->n + 1) > tb->size) {
		size_t nsize = tb->size ? 2 * tb->size : 64;
		name_entry *old = tb->slot;
		size_t osize = tb->size;
		tb->slot = calloc(nsize, sizeof *tb->slot);
		if (!tb->slot) {
			tb->slot = old;
			return 0;
		}
		tb->size = nsize;
		tb->n = 0;
		for (size_t i = 0; i < osize; i++)
			if (old[i].name)
				names_put(tb, &old[i]);
		free(old);
	}
	name_entry e = { s, len, value, line };
	names_put(tb, &e);
	return 1;
}

void names_free(name_table *tb)
{
	free(tb->slot);
	tb->slot = NULL;
	tb->n = tb->size = 0;
}
