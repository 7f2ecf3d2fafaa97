/*
 * material.c - --material: the optics of vecino(5)'s material keywords,
 * written as in a material block ("specular 1 1 1 shininess 80
 * reflection 0.2 0.2 0.2 fresnel ior 1.5"), for the materials of an
 * OpenSCAD model.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* The keywords, each with how many numbers follow it. */
static const struct {
	const char *word;
	int n;
} keys[] = {
	{ "specular", 3 }, { "shininess", 1 }, { "reflection", 3 },
	{ "transmission", 3 }, { "ior", 1 }, { "absorption", 3 },
	{ "fresnel", 0 },
};

/* The numbers of keyword k in o. */
static double *slot(vc_optics *o, int k)
{
	switch (k) {
	case 0: return o->specular;
	case 1: return &o->shininess;
	case 2: return o->reflection;
	case 3: return o->transmission;
	case 4: return &o->ior;
	default: return o->absorption;
	}
}

/* The next word of *p (blanks or commas between words), or NULL. */
static const char *next_word(const char **p, size_t *len)
{
	const char *s = *p;
	while (*s == ' ' || *s == '\t' || *s == ',')
		s++;
	if (!*s)
		return NULL;
	const char *e = s;
	while (*e && *e != ' ' && *e != '\t' && *e != ',')
		e++;
	*len = (size_t)(e - s);
	*p = e;
	return s;
}

int cli_parse_material(const char *spec, vc_optics *o)
{
	vc_optics_default(o);
	unsigned seen = 0;
	const char *p = spec, *w;
	size_t len;
	while ((w = next_word(&p, &len))) {
		int k = 0, nk = (int)(sizeof keys / sizeof keys[0]);
		while (k < nk && !(strlen(keys[k].word) == len &&
		                   memcmp(keys[k].word, w, len) == 0))
			k++;
		if (k == nk || (seen & (1u << k)))
			return 0;
		seen |= 1u << k;
		if (keys[k].n == 0) {
			o->fresnel = 1;
			continue;
		}
		double *v = slot(o, k);
		for (int i = 0; i < keys[k].n; i++) {
			const char *x = next_word(&p, &len);
			char buf[64], *end;
			if (!x || len >= sizeof buf)
				return 0;
			memcpy(buf, x, len);
			buf[len] = 0;
			v[i] = strtod(buf, &end);
			if (*end || !isfinite(v[i]))
				return 0;
		}
	}
	return seen != 0;
}
