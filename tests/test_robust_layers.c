/*
 * test_robust_layers.c - the library's files lean on each other in one
 * direction only (issue 10, house-keeping): no file of src/ calls a
 * function defined in a file that calls back into it, directly or through
 * others, so the files can be read bottom up (vec.c, alloc.c, status.c
 * below quadric.c and envelope.c, below merge.c, below compile.c, below
 * scene.c ...).  The sources are read from $VECINO_SRC/src: every extern
 * function definition (a line at column 0 that is not static and opens a
 * body) names its file; every other identifier followed by '(' is a call;
 * a cycle among the files is reported with its path.
 */
#include <dirent.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define MAXF 64
#define MAXDEF 1024

typedef struct def {
	char name[64];
	int file;
} def;

static char *names[MAXF];
static char *texts[MAXF];
static int nfiles;
static def defs[MAXDEF];
static int ndefs;
static unsigned char edge[MAXF][MAXF];

static char *slurp(const char *path)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return NULL;
	size_t cap = 1 << 16, n = 0;
	char *p = malloc(cap);
	for (;;) {
		if (n + 4096 > cap)
			p = realloc(p, cap *= 2);
		size_t k = fread(p + n, 1, cap - n - 1, f);
		if (k == 0)
			break;
		n += k;
	}
	fclose(f);
	p[n] = 0;
	return p;
}

/* Blanks comments, string and character literals (keeping newlines). */
static void strip(char *t)
{
	for (char *p = t; *p; p++) {
		if (p[0] == '/' && p[1] == '*') {
			for (; *p && !(p[0] == '*' && p[1] == '/'); p++)
				if (*p != '\n')
					*p = ' ';
			if (*p) {
				p[0] = p[1] = ' ';
				p++;
			}
		} else if (p[0] == '/' && p[1] == '/') {
			for (; *p && *p != '\n'; p++)
				*p = ' ';
			if (!*p)
				break;
		} else if (*p == '"' || *p == '\'') {
			char q = *p;
			for (p++; *p && *p != q; p++) {
				if (*p == '\\' && p[1])
					*p++ = ' ';
				if (*p != '\n')
					*p = ' ';
			}
			if (!*p)
				break;
		}
	}
}

static bool ident_char(char c)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
	       (c >= '0' && c <= '9') || c == '_';
}

/* The identifier ending just before position e of t (after blanks). */
static bool ident_before(const char *t, const char *e, char out[64])
{
	while (e > t && (e[-1] == ' ' || e[-1] == '\t'))
		e--;
	const char *b = e;
	while (b > t && ident_char(b[-1]))
		b--;
	if (b == e || e - b >= 64 || (*b >= '0' && *b <= '9'))
		return false;
	memcpy(out, b, (size_t)(e - b));
	out[e - b] = 0;
	return true;
}

static void find_defs(int fi)
{
	const char *t = texts[fi];
	for (const char *line = t; *line; ) {
		const char *eol = strchr(line, '\n');
		if (!eol)
			eol = line + strlen(line);
		bool col0 = ident_char(*line) && strncmp(line, "static", 6) != 0 &&
		            strncmp(line, "typedef", 7) != 0;
		const char *par = col0 ? memchr(line, '(', (size_t)(eol - line)) : NULL;
		char nm[64];
		if (par && ident_before(line, par, nm)) {
			/* a body opens before any ';' */
			const char *q = par;
			while (*q && *q != ';' && *q != '{')
				q++;
			if (*q == '{' && ndefs < MAXDEF) {
				strcpy(defs[ndefs].name, nm);
				defs[ndefs].file = fi;
				ndefs++;
			}
		}
		line = *eol ? eol + 1 : eol;
	}
}

static void find_calls(int fi)
{
	const char *t = texts[fi];
	for (const char *p = strchr(t, '('); p; p = strchr(p + 1, '(')) {
		char nm[64];
		if (!ident_before(t, p, nm))
			continue;
		for (int k = 0; k < ndefs; k++)
			if (defs[k].file != fi && !strcmp(defs[k].name, nm))
				edge[fi][defs[k].file] = 1;
	}
}

static int state[MAXF], stack[MAXF], depth;

/* Depth-first search; prints and counts the cycles it closes. */
static int dfs(int f)
{
	int found = 0;
	state[f] = 1;
	stack[depth++] = f;
	for (int g = 0; g < nfiles; g++) {
		if (!edge[f][g])
			continue;
		if (state[g] == 1) {
			printf("cycle:");
			int k = depth - 1;
			while (stack[k] != g)
				k--;
			for (; k < depth; k++)
				printf(" %s ->", names[stack[k]]);
			printf(" %s\n", names[g]);
			found++;
		} else if (state[g] == 0) {
			found += dfs(g);
		}
	}
	depth--;
	state[f] = 2;
	return found;
}

static void test_no_cycles(void **st)
{
	(void)st;
	const char *src = getenv("VECINO_SRC");
	char dir[4096];
	snprintf(dir, sizeof dir, "%s/src", src ? src : ".");
	DIR *d = opendir(dir);
	assert_non_null(d);
	struct dirent *e;
	while ((e = readdir(d)) && nfiles < MAXF) {
		size_t n = strlen(e->d_name);
		if (n < 3 || strcmp(e->d_name + n - 2, ".c"))
			continue;
		char path[8192];
		snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
		char *t = slurp(path);
		assert_non_null(t);
		strip(t);
		names[nfiles] = strdup(e->d_name);
		texts[nfiles++] = t;
	}
	closedir(d);
	assert_true(nfiles > 5);
	for (int i = 0; i < nfiles; i++)
		find_defs(i);
	for (int i = 0; i < nfiles; i++)
		find_calls(i);
	/* the scene's handle is on top: compile.c below it, merge.c below */
	int found = 0;
	for (int i = 0; i < nfiles; i++)
		if (state[i] == 0)
			found += dfs(i);
	printf("%d files, %d extern functions, %d cycles\n", nfiles, ndefs, found);
	assert_int_equal(found, 0);
	for (int i = 0; i < nfiles; i++) {
		free(names[i]);
		free(texts[i]);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_no_cycles),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
