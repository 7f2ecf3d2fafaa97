/*
 * report.c - what vecino prints about a scene and a render: the --info
 * counts on standard output, the --stats counters on standard error, as
 * text or as one line of JSON.
 */
#include <stdbool.h>
#include <errno.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

void cli_print_info(const vc_info *in)
{
	printf("primitives %lld\n", (long long)in->primitives);
	printf("surfaces %lld\n", (long long)in->surfaces);
	printf("planes %lld\n", (long long)in->planes);
	printf("spheres %lld\n", (long long)in->spheres);
	printf("cylinders %lld\n", (long long)in->cylinders);
	printf("cones %lld\n", (long long)in->cones);
	printf("distinct_surfaces %lld\n", (long long)in->distinct_surfaces);
	printf("csg_nodes %lld\n", (long long)in->csg_nodes);
	printf("tree_depth %lld\n", (long long)in->depth);
	printf("objects %lld\n", (long long)in->objects);
	printf("lights %lld\n", (long long)in->lights);
	printf("materials %lld\n", (long long)in->materials);
	printf("image %d %d\n", in->width, in->height);
	printf("eye %.9g %.9g %.9g\n", in->eye[0], in->eye[1], in->eye[2]);
	printf("target %.9g %.9g %.9g\n", in->target[0], in->target[1], in->target[2]);
	printf("up %.9g %.9g %.9g\n", in->up[0], in->up[1], in->up[2]);
	printf("fov %.9g\n", in->fov);
	printf("bounds %.9g %.9g %.9g %.9g\n", in->center[0], in->center[1],
	       in->center[2], in->radius);
	printf("tolerance %.3g\n", in->tolerance);
}

static const char *alg_name[VC_ALG_COUNT] = { "exact", "incl", "neigh", "interp", "adapt", "cert" };

static void print_stats(const vc_stats *st, int w, int h, double write_s)
{
	double px = (double)st->pixels;
	fprintf(stderr, "vecino: %dx%d, %d thread%s, tile %d, %d doubling level%s\n",
	        w, h, st->threads, st->threads == 1 ? "" : "s", st->tile,
	        st->levels, st->levels == 1 ? "" : "s");
	fprintf(stderr, "  render seconds    %.4f\n", st->seconds);
	fprintf(stderr, "  write seconds     %.4f\n", write_s);
	fprintf(stderr, "  pixels            %llu\n", (unsigned long long)st->pixels);
	fprintf(stderr, "  primary rays      %llu\n", (unsigned long long)st->rays);
	fprintf(stderr, "  shadow rays       %llu (%llu more proved lit by %llu "
	        "proofs, %llu proved dark by %llu)\n",
	        (unsigned long long)st->shadow_rays,
	        (unsigned long long)st->shadow_certified,
	        (unsigned long long)st->lit_tests,
	        (unsigned long long)st->shadow_dark,
	        (unsigned long long)st->dark_tests);
	fprintf(stderr, "  secondary rays    %llu (%llu reflected, %llu refracted, "
	        "%llu internally reflected)\n",
	        (unsigned long long)st->secondary_rays,
	        (unsigned long long)st->reflection_rays,
	        (unsigned long long)st->refraction_rays,
	        (unsigned long long)st->internal_reflection_rays);
	if (st->aa > 1)
		fprintf(stderr, "  anti-aliasing     %d x %d: %llu pixels subdivided, "
		        "%llu samples with a ray (%llu traced), %llu without, "
		        "%.3f rays a pixel\n", st->aa, st->aa,
		        (unsigned long long)st->aa_subdivided,
		        (unsigned long long)st->aa_samples,
		        (unsigned long long)st->aa_traced,
		        (unsigned long long)st->aa_interpolated,
		        px > 0 ? (double)st->rays / px : 0);
	fprintf(stderr, "  envelope tests    %llu (%.2f per pixel)\n",
	        (unsigned long long)st->envelope_tests, st->envelope_tests / px);
	fprintf(stderr, "  surface tests     %llu (%.2f per pixel)\n",
	        (unsigned long long)st->surface_tests, st->surface_tests / px);
	fprintf(stderr, "  shadow surface    %llu (%.2f per pixel)\n",
	        (unsigned long long)st->shadow_surface_tests, st->shadow_surface_tests / px);
	fprintf(stderr, "  inclusion tests   %llu (%.2f per pixel)\n",
	        (unsigned long long)st->inclusion_tests, st->inclusion_tests / px);
	fprintf(stderr, "  exact re-traces   %llu\n", (unsigned long long)st->retraces);
	const vc_prune_stats *pr[3] = { &st->prune_tile, &st->prune_sub,
	                                &st->prune_block };
	static const char *const pname[3] = { "tiles", "sub-tiles", "blocks" };
	for (int k = 0; k < 3; k++)
		fprintf(stderr, "  pruned %-10s %llu regions, %.2f nodes each (max %llu), "
		        "%llu of one primitive, %llu empty\n", pname[k],
		        (unsigned long long)pr[k]->regions,
		        pr[k]->regions ? (double)pr[k]->nodes / (double)pr[k]->regions : 0.0,
		        (unsigned long long)pr[k]->max_nodes,
		        (unsigned long long)pr[k]->single, (unsigned long long)pr[k]->empty);
	if (st->levels == 0)
		return;
	uint64_t btests = 0, bpoints = 0;
	for (int l = 0; l <= st->levels; l++) {
		btests += st->level[l].block_tests;
		bpoints += st->level[l].block_certified;
	}
	fprintf(stderr, "  block certificates %llu tried, %llu points settled\n",
	        (unsigned long long)btests, (unsigned long long)bpoints);
	fprintf(stderr, "  level stride %8s %8s %8s %8s %8s %8s %8s %10s %10s %8s %8s %7s\n",
	        alg_name[0], alg_name[1], alg_name[2], alg_name[3], alg_name[4],
	        alg_name[5], "certfied", "surface", "inclusion", "retrace", "bgtrace",
	        "surf/pt");
	for (int l = 0; l <= st->levels; l++) {
		const vc_level_stats *ls = &st->level[l];
		uint64_t pts = 0;
		for (int k = 0; k < VC_ALG_COUNT; k++)
			pts += ls->points[k];
		fprintf(stderr, "  %5d %6d %8llu %8llu %8llu %8llu %8llu %8llu %8llu %10llu %10llu %8llu %8llu %7.2f\n",
		        l, 1 << (st->levels - l),
		        (unsigned long long)ls->points[0], (unsigned long long)ls->points[1],
		        (unsigned long long)ls->points[2], (unsigned long long)ls->points[3],
		        (unsigned long long)ls->points[4], (unsigned long long)ls->points[5],
		        (unsigned long long)ls->certified,
		        (unsigned long long)ls->surface_tests,
		        (unsigned long long)ls->inclusion_tests,
		        (unsigned long long)ls->retraces,
		        (unsigned long long)ls->background_traces,
		        pts ? (double)ls->surface_tests / (double)pts : 0.0);
	}
}

/* The uint64_t counters of vc_stats and of vc_level_stats (beside its
 * points[]) by name, for the JSON report: a field added to vecino.h is
 * one line here (tests/test_cli_extra.sh checks that none is missing). */
typedef struct counter {
	const char *name;
	size_t offset;
} counter;
#define COUNTER(type, field) { #field, offsetof(type, field) }

static const counter stats_counter[] = {
	COUNTER(vc_stats, pixels),
	COUNTER(vc_stats, rays),
	COUNTER(vc_stats, shadow_rays),
	COUNTER(vc_stats, shadow_certified),
	COUNTER(vc_stats, lit_tests),
	COUNTER(vc_stats, shadow_dark),
	COUNTER(vc_stats, dark_tests),
	COUNTER(vc_stats, secondary_rays),
	COUNTER(vc_stats, reflection_rays),
	COUNTER(vc_stats, refraction_rays),
	COUNTER(vc_stats, internal_reflection_rays),
	COUNTER(vc_stats, shadow_transmissions),
	COUNTER(vc_stats, envelope_tests),
	COUNTER(vc_stats, surface_tests),
	COUNTER(vc_stats, shadow_surface_tests),
	COUNTER(vc_stats, inclusion_tests),
	COUNTER(vc_stats, retraces),
	COUNTER(vc_stats, secondary_surface_tests),
	COUNTER(vc_stats, optics_traced),
	COUNTER(vc_stats, aov_buffers),
	COUNTER(vc_stats, aa_subdivided),
	COUNTER(vc_stats, aa_samples),
	COUNTER(vc_stats, aa_traced),
	COUNTER(vc_stats, aa_interpolated),
	COUNTER(vc_stats, aa_proofs),
	COUNTER(vc_stats, aa_proved),
	COUNTER(vc_stats, aa_apron),
};

static const counter level_counter[] = {
	COUNTER(vc_level_stats, surface_tests),
	COUNTER(vc_level_stats, inclusion_tests),
	COUNTER(vc_level_stats, envelope_tests),
	COUNTER(vc_level_stats, retraces),
	COUNTER(vc_level_stats, background_traces),
	COUNTER(vc_level_stats, occluded),
	COUNTER(vc_level_stats, adaptive_traced),
	COUNTER(vc_level_stats, empty_tiles),
	COUNTER(vc_level_stats, shadow_rays),
	COUNTER(vc_level_stats, certified),
	COUNTER(vc_level_stats, certify_tests),
	COUNTER(vc_level_stats, pruned_background),
	COUNTER(vc_level_stats, sweep_retraces),
	COUNTER(vc_level_stats, block_tests),
	COUNTER(vc_level_stats, block_certified),
	COUNTER(vc_level_stats, block_background),
};

static const counter prune_counter[] = {
	COUNTER(vc_prune_stats, regions),
	COUNTER(vc_prune_stats, nodes),
	COUNTER(vc_prune_stats, max_nodes),
	COUNTER(vc_prune_stats, single),
	COUNTER(vc_prune_stats, empty),
};

/* The keys of points[]: the VC_ALG_ constants in lower case, one each
 * (the typedef fails to compile when an algorithm is added or removed). */
static const char *const json_alg[] = {
	"exact", "inclusion", "neighbour", "interpolate", "adaptive", "certified"
};
typedef char json_alg_is_complete[
	sizeof json_alg / sizeof json_alg[0] == VC_ALG_COUNT ? 1 : -1];

/* Prints the counters as "name":value pairs, each after a comma but the
 * first when lead is false. */
static void print_counters(const void *base, const counter *c, size_t n,
                           bool lead)
{
	for (size_t i = 0; i < n; i++) {
		uint64_t v;
		memcpy(&v, (const char *)base + c[i].offset, sizeof v);
		fprintf(stderr, "%s\"%s\":%llu", i || lead ? "," : "", c[i].name,
		        (unsigned long long)v);
	}
}

/* One JSON object on one line: every field of vc_stats under its name,
 * the image size and the write time beside them; "level" holds one
 * object per level of vc_stats.level, from the coarse lattice (0) on. */
static void print_stats_json(const vc_stats *st, int w, int h, double write_s)
{
	fprintf(stderr, "{\"width\":%d,\"height\":%d,\"threads\":%d,\"tile\":%d,"
	        "\"levels\":%d,\"seconds\":%.6f,\"write_seconds\":%.6f",
	        w, h, st->threads, st->tile, st->levels, st->seconds, write_s);
	fprintf(stderr, ",\"aa\":%d", st->aa);
	print_counters(st, stats_counter, sizeof stats_counter / sizeof stats_counter[0], true);
	const vc_prune_stats *pr[3] = { &st->prune_tile, &st->prune_sub,
	                                &st->prune_block };
	static const char *const pkey[3] = { "prune_tile", "prune_sub", "prune_block" };
	for (int k = 0; k < 3; k++) {
		fprintf(stderr, ",\"%s\":{", pkey[k]);
		print_counters(pr[k], prune_counter, sizeof prune_counter / sizeof prune_counter[0], false);
		fputc('}', stderr);
	}
	fprintf(stderr, ",\"level\":[");
	for (int l = 0; l <= st->levels && l <= VC_MAX_LEVELS; l++) {
		const vc_level_stats *ls = &st->level[l];
		fprintf(stderr, "%s{\"level\":%d,\"stride\":%d,\"points\":{",
		        l ? "," : "", l, 1 << (st->levels - l));
		for (int k = 0; k < VC_ALG_COUNT; k++)
			fprintf(stderr, "%s\"%s\":%llu", k ? "," : "", json_alg[k],
			        (unsigned long long)ls->points[k]);
		fputc('}', stderr);
		print_counters(ls, level_counter, sizeof level_counter / sizeof level_counter[0], true);
		fputc('}', stderr);
	}
	fprintf(stderr, "]}\n");
}

void cli_print_stats(const options *o, const vc_stats *st, int w, int h,
                     double write_s)
{
	if (o->stats == STATS_TEXT)
		print_stats(st, w, h, write_s);
	else if (o->stats == STATS_JSON)
		print_stats_json(st, w, h, write_s);
}

int cli_flush_stdout(int rc)
{
	if (rc != 0)
		return rc;
	errno = 0;
	if (fflush(stdout) == 0 && !ferror(stdout))
		return 0;
	if (errno)
		fprintf(stderr, "vecino: cannot write to standard output: %s\n",
		        strerror(errno));
	else
		fprintf(stderr, "vecino: cannot write to standard output\n");
	return 1;
}
