/*
 * schedule.c - schedule codes: parsing, level counts, the default, and the
 * per-tile policy behind `--schedule adaptive`.
 */
#include <limits.h>
#include <string.h>

#include "internal.h"

VC_API vc_schedule vc_schedule_default(void)
{
	vc_schedule sc = { 0, 0, 0, 0, VC_EXACT_LEVELS };
	return sc;
}

VC_API vc_status vc_schedule_parse(const char *code, vc_schedule *out)
{
	if (!code || !out)
		return VC_ERR_MISUSE;
	if (!strcmp(code, "auto")) {
		*out = vc_schedule_default();
		return VC_OK;
	}
	size_t n = strlen(code);
	if (n != 3 && n != 4)
		return VC_ERR_RANGE;
	int v[4] = { 0, 0, 0, 0 };
	for (size_t i = 0; i < n; i++) {
		if (code[i] < '0' || code[i] > '9')
			return VC_ERR_RANGE;
		v[i] = code[i] - '0';
	}
	if (v[0] + v[1] + v[2] + v[3] > VC_MAX_LEVELS)
		return VC_ERR_RANGE;
	out->inclusion = v[0];
	out->neighbour = v[1];
	out->interpolate = v[2];
	out->adaptive = v[3];
	out->certified = 0;
	return VC_OK;
}

VC_API int vc_schedule_levels(const vc_schedule *sc)
{
	if (!sc)
		return 0;
	/* Summed wide and clamped: a caller's or a policy's huge counts must
	 * read as too many levels, not overflow. */
	long long n = (long long)sc->inclusion + sc->neighbour + sc->interpolate
	            + sc->adaptive + sc->certified;
	return n > INT_MAX ? INT_MAX : n < INT_MIN ? INT_MIN : (int)n;
}

VC_API vc_schedule vc_policy_auto(void *ctx, const vc_tile_view *t)
{
	(void)ctx;
	int k = t->levels;
	vc_schedule sc = { 0, 0, 0, 0, 0 };
	/* edges in view: keep the inclusion check one level longer */
	bool edges = t->surfaces > 1 || (t->surfaces == 1 && t->background > 0);
	sc.adaptive = k < 2 ? k : edges ? 1 : 2;
	sc.inclusion = k - sc.adaptive;
	return sc;
}
