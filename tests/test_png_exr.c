/*
 * test_png_exr.c - the PNG and EXR writers: written files are read back
 * with libpng and the OpenEXR core and compared pixel by pixel with values
 * worked out here (the sRGB and half conversions are checked against hand
 * computed codes), the sink and path forms agree, failing sinks and paths
 * fail cleanly, and the path form never leaves a truncated or temporary
 * file behind.  Then the writers at their edges (issue 10): what the size
 * checks accept and refuse, EXR scratch memory sized by the real chunk,
 * errno after a failed write, long output names, and what replacing an
 * existing file keeps.
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* openexr.h declares anonymous unions, which -Wpedantic rejects in C99;
 * the library's ABI is C11-compatible, so only the warning is silenced. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#include <openexr.h>
#pragma GCC diagnostic pop
#include <png.h>

#include "testutil.h"
#include "vecino.h"

/* Odd, non-square, and tall enough for three 16-line EXR ZIP chunks. */
#define W 7
#define H 37

static char tmpdir[64];

/* ---- fixtures ------------------------------------------------------------ */

typedef struct image {
	vc_framebuffer fb;
	float rgba[W * H * 4];
	float depth[W * H];
	float normal[W * H * 3];
	int32_t id[W * H];
} image;

/* A gradient with distinct values everywhere, some alpha below 1, and in
 * row 0 the hand-checked and out-of-range samples; pixel (6, 0) is a miss
 * (depth +inf, normal 0, id -1). */
static void make_image(image *im, int aovs)
{
	static const float special[6][4] = {
		{0.5f, 0.18f, 0.001f, 1.0f},
		{2.0f, -1.0f, 0.0f, 1.0f},  /* NaN goes into blue below */
		{0.0f, 1.0f, 0.0031308f, 1.0f},
		{0.2f, 0.4f, 0.6f, 0.5f},
		{0.9f, 0.1f, 0.3f, 0.0f},
		{0.75f, 0.05f, 1e-5f, 0.25f},
	};
	int x, y, c;

	memset(im, 0, sizeof *im);
	for (y = 0; y < H; y++) {
		for (x = 0; x < W; x++) {
			int i = y * W + x;
			float *p = im->rgba + 4 * i;
			double nx = x - 3.0, ny = y - 18.0, nz = 5.0;
			double len = sqrt(nx * nx + ny * ny + nz * nz);

			p[0] = (x + 0.5f) / W;
			p[1] = (y + 0.5f) / H;
			p[2] = (float)(i * i) / (W * H * W * H);
			p[3] = i % 9 == 4 ? 0.6f : 1.0f;
			im->depth[i] = 1.0f + 0.37f * (float)x + 0.011f * (float)y;
			im->normal[3 * i + 0] = (float)(nx / len);
			im->normal[3 * i + 1] = (float)(ny / len);
			im->normal[3 * i + 2] = (float)(nz / len);
			im->id[i] = i * 1013;
		}
	}
	for (x = 0; x < 6; x++)
		for (c = 0; c < 4; c++)
			im->rgba[4 * x + c] = special[x][c];
	im->rgba[4 * 1 + 2] = NAN;
	im->depth[6] = INFINITY;
	im->normal[18] = im->normal[19] = im->normal[20] = 0.0f;
	im->id[6] = -1;
	im->id[W * H - 1] = (1 << 24) - 1;  /* the largest exact id */

	im->fb.width = W;
	im->fb.height = H;
	im->fb.rgba = im->rgba;
	if (aovs) {
		im->fb.depth = im->depth;
		im->fb.normal = im->normal;
		im->fb.id = im->id;
	}
}

static char *path_in_tmp(const char *name)
{
	static char buf[4][512];
	static int next;
	char *p = buf[next++ % 4];
	snprintf(p, sizeof buf[0], "%s/%s", tmpdir, name);
	return p;
}

static int remove_tmpdir_files(void)
{
	DIR *d = opendir(tmpdir);
	struct dirent *e;

	if (d == NULL)
		return -1;
	while ((e = readdir(d)) != NULL) {
		if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
			continue;
		(void)unlink(path_in_tmp(e->d_name));
	}
	closedir(d);
	return 0;
}

static int group_setup(void **state)
{
	(void)state;
	strcpy(tmpdir, "/tmp/vecino-png-exr-XXXXXX");
	if (mkdtemp(tmpdir) == NULL)
		return -1;
	/* The mode test below expects 0666 & ~022. */
	umask(022);
	return 0;
}

static int group_teardown(void **state)
{
	(void)state;
	remove_tmpdir_files();
	return rmdir(tmpdir);
}

/* Number of files in tmpdir whose name contains ".tmp". */
static int count_temp_files(void)
{
	DIR *d = opendir(tmpdir);
	struct dirent *e;
	int n = 0;

	assert_non_null(d);
	while ((e = readdir(d)) != NULL)
		if (strstr(e->d_name, ".tmp") != NULL)
			n++;
	closedir(d);
	return n;
}

/* The whole file, or NULL; *len receives its size. */
static unsigned char *slurp(const char *path, size_t *len)
{
	FILE *f = fopen(path, "rb");
	unsigned char *buf = NULL;
	long n;

	if (f == NULL)
		return NULL;
	if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 &&
	    fseek(f, 0, SEEK_SET) == 0) {
		buf = malloc((size_t)n + 1);
		if (buf != NULL && fread(buf, 1, (size_t)n, f) != (size_t)n) {
			free(buf);
			buf = NULL;
		}
		*len = (size_t)n;
	}
	fclose(f);
	return buf;
}

static void put_file(const char *path, const char *text)
{
	FILE *f = fopen(path, "wb");
	assert_non_null(f);
	assert_int_equal(fputs(text, f) >= 0, 1);
	assert_int_equal(fclose(f), 0);
}

/* ---- sinks --------------------------------------------------------------- */

typedef struct membuf {
	unsigned char *data;
	size_t len;
	size_t limit;  /* fail a write that would pass this many bytes */
	int calls;
} membuf;

static int mem_sink(void *ctx, const void *data, size_t len)
{
	membuf *m = ctx;
	unsigned char *grown;

	m->calls++;
	if (len > m->limit - m->len)
		return 1;
	grown = realloc(m->data, m->len + len + 1);
	if (grown == NULL)
		return 1;
	m->data = grown;
	memcpy(m->data + m->len, data, len);
	m->len += len;
	return 0;
}

/* ---- PNG ----------------------------------------------------------------- */

static double clamp01(double v)
{
	return !(v > 0.0) ? 0.0 : v > 1.0 ? 1.0 : v;
}

static int expect8(float v)
{
	double l = clamp01(v), s;
	s = l <= 0.0031308 ? 12.92 * l : 1.055 * pow(l, 1 / 2.4) - 0.055;
	return (int)floor(s * 255.0 + 0.5);
}

/* Channel c of pixel px as PNG stores it: the framebuffer's colour is
 * premultiplied by alpha, PNG's straight. */
static float straight(const float *px, int c)
{
	float a = px[3];
	if (c == 3 || !(a < 1))
		return px[c];
	return a > 0 ? px[c] / a : 0;
}

static int expect16(float v, float a)
{
	return (int)floor(clamp01(v) * clamp01(a) * 65535.0 + 0.5);
}

/* Reads path with libpng's simplified API in the given format; *fmt gets
 * the format libpng found in the file.  Caller frees the pixels. */
static void *read_png(const char *path, png_uint_32 format, png_uint_32 *fmt)
{
	png_image img;
	void *buf;

	memset(&img, 0, sizeof img);
	img.version = PNG_IMAGE_VERSION;
	if (!png_image_begin_read_from_file(&img, path))
		fail_msg("libpng: %s", img.message);
	assert_int_equal(img.width, W);
	assert_int_equal(img.height, H);
	*fmt = img.format;
	img.format = format;
	buf = malloc(PNG_IMAGE_SIZE(img));
	assert_non_null(buf);
	if (!png_image_finish_read(&img, NULL, buf, 0, NULL))
		fail_msg("libpng: %s", img.message);
	return buf;
}

/* 8-bit sRGB: every code within 1 of the exact transfer function, and the
 * hand-worked codes exactly (gamma 2.2 would give 186 and 117). */
static void test_png8_roundtrip(void **state)
{
	image im;
	const char *path = path_in_tmp("g8.png");
	png_uint_32 fmt;
	uint8_t *px;
	int i, c;

	(void)state;
	make_image(&im, 0);
	assert_int_equal(vc_write_png(path, &im.fb, 0), VC_OK);
	px = read_png(path, PNG_FORMAT_RGBA, &fmt);
	assert_int_equal(fmt & PNG_FORMAT_FLAG_LINEAR, 0);
	assert_int_equal(fmt & PNG_FORMAT_FLAG_ALPHA, PNG_FORMAT_FLAG_ALPHA);
	for (i = 0; i < W * H; i++) {
		for (c = 0; c < 3; c++) {
			int want = expect8(straight(&im.rgba[4 * i], c));
			if (abs(px[4 * i + c] - want) > 1)
				fail_msg("pixel %d chan %d: %d, want %d", i, c,
				         px[4 * i + c], want);
		}
		/* Alpha is straight and linear. */
		assert_int_equal(px[4 * i + 3],
		                 (int)floor(clamp01(im.rgba[4 * i + 3]) * 255 + .5));
	}
	assert_int_equal(px[0], 188);  /* 0.5 */
	assert_int_equal(px[1], 118);  /* 0.18 */
	assert_int_equal(px[2], 3);    /* 0.001, on the linear segment */
	assert_int_equal(px[4], 255);  /* 2.0 clamps */
	assert_int_equal(px[5], 0);    /* -1 clamps */
	assert_int_equal(px[6], 0);    /* NaN */
	assert_int_equal(px[8], 0);
	assert_int_equal(px[9], 255);
	assert_int_equal(px[10], 10);  /* 0.0031308, the segment's end */
	assert_int_equal(px[15], 128); /* alpha 0.5 */
	assert_int_equal(px[16 + 3], 0);
	free(px);
}

/* 16-bit linear: premultiplied codes (libpng's linear reading) of the
 * straight colour read back within 1; the file itself
 * is 16-bit. */
static void test_png16_roundtrip(void **state)
{
	image im;
	const char *path = path_in_tmp("g16.png");
	png_uint_32 fmt;
	uint16_t *px;
	int i, c;

	(void)state;
	make_image(&im, 0);
	assert_int_equal(vc_write_png(path, &im.fb, VC_PNG_16BIT), VC_OK);
	px = read_png(path, PNG_FORMAT_LINEAR_RGB_ALPHA, &fmt);
	assert_int_equal(fmt & PNG_FORMAT_FLAG_LINEAR, PNG_FORMAT_FLAG_LINEAR);
	for (i = 0; i < W * H; i++) {
		float a = im.rgba[4 * i + 3];
		for (c = 0; c < 3; c++) {
			int want = expect16(straight(&im.rgba[4 * i], c), a);
			if (abs(px[4 * i + c] - want) > 1)
				fail_msg("pixel %d chan %d: %d, want %d", i, c,
				         px[4 * i + c], want);
		}
		assert_int_equal(px[4 * i + 3], expect16(1.0f, a));
	}
	assert_int_equal(px[0], 32768);  /* 0.5 linear, not encoded */
	assert_int_equal(px[4], 65535);
	assert_int_equal(px[5], 0);
	assert_int_equal(px[6], 0);
	free(px);
}

/* The sink form gives the bytes of the path form, in 8 and 16 bits. */
static void test_png_sink_matches_file(void **state)
{
	image im;
	unsigned flags[2] = {0, VC_PNG_16BIT};
	int k;

	(void)state;
	make_image(&im, 1);
	for (k = 0; k < 2; k++) {
		const char *path = path_in_tmp("same.png");
		membuf m = {NULL, 0, SIZE_MAX, 0};
		unsigned char *file;
		size_t len = 0;

		assert_int_equal(vc_write_png(path, &im.fb, flags[k]), VC_OK);
		assert_int_equal(vc_write_png_to(mem_sink, &m, &im.fb, flags[k]),
		                 VC_OK);
		file = slurp(path, &len);
		assert_non_null(file);
		assert_true(len > 8);
		assert_int_equal(m.len, len);
		assert_memory_equal(m.data, file, len);
		assert_memory_equal(file, "\x89PNG\r\n\x1a\n", 8);
		free(file);
		free(m.data);
	}
}

/* A sink failing after n bytes, for several n, makes the writer return
 * VC_ERR_IO (and ASan sees no leak). */
static void test_failing_sink(void **state)
{
	image im;
	membuf full = {NULL, 0, SIZE_MAX, 0};
	size_t limits[6], n;
	int k, form;

	(void)state;
	make_image(&im, 1);
	for (form = 0; form < 3; form++) {
		vc_status st;
		full.len = 0;
		st = form == 2 ? vc_write_exr_to(mem_sink, &full, &im.fb, 0)
		               : vc_write_png_to(mem_sink, &full, &im.fb,
		                                 form ? VC_PNG_16BIT : 0);
		assert_int_equal(st, VC_OK);
		n = full.len;
		limits[0] = 0;
		limits[1] = 1;
		limits[2] = 8;
		limits[3] = n / 2;
		limits[4] = n - 1;
		limits[5] = n;  /* exactly enough: succeeds */
		for (k = 0; k < 6; k++) {
			membuf m = {NULL, 0, limits[k], 0};
			st = form == 2 ? vc_write_exr_to(mem_sink, &m, &im.fb, 0)
			               : vc_write_png_to(mem_sink, &m, &im.fb,
			                                 form ? VC_PNG_16BIT : 0);
			assert_int_equal(st, k == 5 ? VC_OK : VC_ERR_IO);
			assert_true(m.calls >= 1);
			free(m.data);
		}
	}
	free(full.data);
}

/* ---- EXR ----------------------------------------------------------------- */

static float half_to_float(uint16_t h)
{
	int e = (h >> 10) & 31, m = h & 1023;
	float v;

	if (e == 0)
		v = ldexpf((float)m, -24);
	else if (e == 31)
		v = m ? NAN : INFINITY;
	else
		v = ldexpf((float)(m + 1024), e - 25);
	return (h & 0x8000) ? -v : v;
}

/* Whether h is a correct rounding of v to half: off by at most half a
 * half-ulp (2^-11 relative; 2^-25 absolute for subnormals). */
static int half_close(uint16_t h, float v)
{
	double d = fabs((double)half_to_float(h) - (double)v);
	return d <= fabs((double)v) * 0x1p-11 + 0x1p-25;
}

static void quiet(exr_const_context_t c, exr_result_t code, const char *msg)
{
	(void)c;
	(void)code;
	(void)msg;
}

/* A decoded EXR: each channel's samples, planar, in its file type. */
typedef struct exr_image {
	int nch;
	char name[12][8];
	int type[12];
	void *data[12];
	int width, height;
	int compression;
} exr_image;

static void read_exr(const char *path, exr_image *out)
{
	exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
	exr_context_t ctx = NULL;
	const exr_attr_chlist_t *chl = NULL;
	exr_attr_box2i_t dw;
	exr_compression_t comp;
	exr_decode_pipeline_t dec = EXR_DECODE_PIPELINE_INITIALIZER;
	int32_t lpc = 0;
	int i, y, w, h, started = 0;

	memset(out, 0, sizeof *out);
	init.error_handler_fn = quiet;
	assert_int_equal(exr_start_read(&ctx, path, &init), EXR_ERR_SUCCESS);
	assert_int_equal(exr_get_data_window(ctx, 0, &dw), EXR_ERR_SUCCESS);
	assert_int_equal(exr_get_compression(ctx, 0, &comp), EXR_ERR_SUCCESS);
	out->compression = (int)comp;
	w = out->width = dw.max.x - dw.min.x + 1;
	h = out->height = dw.max.y - dw.min.y + 1;
	assert_int_equal(dw.min.x, 0);
	assert_int_equal(dw.min.y, 0);
	assert_int_equal(exr_get_channels(ctx, 0, &chl), EXR_ERR_SUCCESS);
	assert_true(chl->num_channels <= 12);
	out->nch = chl->num_channels;
	for (i = 0; i < out->nch; i++) {
		assert_true(strlen(chl->entries[i].name.str) < 8);
		strcpy(out->name[i], chl->entries[i].name.str);
		out->type[i] = chl->entries[i].pixel_type;
		out->data[i] = calloc((size_t)w * h, 4);
		assert_non_null(out->data[i]);
	}
	assert_int_equal(exr_get_scanlines_per_chunk(ctx, 0, &lpc),
	                 EXR_ERR_SUCCESS);
	for (y = 0; y < h; y += lpc) {
		exr_chunk_info_t ci;
		assert_int_equal(exr_read_scanline_chunk_info(ctx, 0, y, &ci),
		                 EXR_ERR_SUCCESS);
		if (started)
			assert_int_equal(exr_decoding_update(ctx, 0, &ci, &dec),
			                 EXR_ERR_SUCCESS);
		else
			assert_int_equal(exr_decoding_initialize(ctx, 0, &ci, &dec),
			                 EXR_ERR_SUCCESS);
		started = 1;
		for (i = 0; i < dec.channel_count; i++) {
			exr_coding_channel_info_t *c = &dec.channels[i];
			int k, bytes = c->bytes_per_element;
			for (k = 0; k < out->nch; k++)
				if (strcmp(out->name[k], c->channel_name) == 0)
					break;
			assert_true(k < out->nch);
			c->user_data_type = c->data_type;
			c->user_bytes_per_element = (int16_t)bytes;
			c->user_pixel_stride = bytes;
			c->user_line_stride = bytes * w;
			c->decode_to_ptr = (uint8_t *)out->data[k] +
			                   (size_t)(ci.start_y - dw.min.y) * w * bytes;
		}
		assert_int_equal(exr_decoding_choose_default_routines(ctx, 0, &dec),
		                 EXR_ERR_SUCCESS);
		assert_int_equal(exr_decoding_run(ctx, 0, &dec), EXR_ERR_SUCCESS);
	}
	if (started)
		assert_int_equal(exr_decoding_destroy(ctx, &dec), EXR_ERR_SUCCESS);
	assert_int_equal(exr_finish(&ctx), EXR_ERR_SUCCESS);
}

static void free_exr(exr_image *e)
{
	int i;
	for (i = 0; i < e->nch; i++)
		free(e->data[i]);
}

static int find_channel(const exr_image *e, const char *name)
{
	int i;
	for (i = 0; i < e->nch; i++)
		if (strcmp(e->name[i], name) == 0)
			return i;
	fail_msg("no channel %s", name);
	return -1;
}

/* Every AOV: channel names and types, RGBA and N.* within half precision,
 * Z and id exact, the miss pixel's +inf and -1, three chunks. */
static void test_exr_roundtrip_aovs(void **state)
{
	static const char *names[9] = {
		"A", "B", "G", "N.X", "N.Y", "N.Z", "R", "Z", "id"
	};
	static const int types[9] = {
		EXR_PIXEL_HALF, EXR_PIXEL_HALF, EXR_PIXEL_HALF, EXR_PIXEL_HALF,
		EXR_PIXEL_HALF, EXR_PIXEL_HALF, EXR_PIXEL_HALF, EXR_PIXEL_FLOAT,
		EXR_PIXEL_FLOAT
	};
	static const char *rgba[4] = {"R", "G", "B", "A"};
	static const char *nrm[3] = {"N.X", "N.Y", "N.Z"};
	image im;
	exr_image e;
	const char *path = path_in_tmp("aov.exr");
	const float *z, *id;
	int i, c;

	(void)state;
	make_image(&im, 1);
	assert_int_equal(vc_write_exr(path, &im.fb, 0), VC_OK);
	read_exr(path, &e);
	assert_int_equal(e.width, W);
	assert_int_equal(e.height, H);
	assert_int_equal(e.compression, EXR_COMPRESSION_ZIP);
	assert_int_equal(e.nch, 9);
	for (i = 0; i < 9; i++) {
		assert_string_equal(e.name[i], names[i]);
		assert_int_equal(e.type[i], types[i]);
	}
	for (c = 0; c < 4; c++) {
		const uint16_t *h = e.data[find_channel(&e, rgba[c])];
		for (i = 0; i < W * H; i++) {
			float v = im.rgba[4 * i + c];
			if (isnan(v)) {
				assert_true(isnan(half_to_float(h[i])));
				continue;
			}
			if (!half_close(h[i], v))
				fail_msg("%s[%d] = %.9g, want %.9g", rgba[c], i,
				         half_to_float(h[i]), v);
		}
	}
	for (c = 0; c < 3; c++) {
		const uint16_t *h = e.data[find_channel(&e, nrm[c])];
		for (i = 0; i < W * H; i++)
			if (!half_close(h[i], im.normal[3 * i + c]))
				fail_msg("%s[%d] = %.9g, want %.9g", nrm[c], i,
				         half_to_float(h[i]), im.normal[3 * i + c]);
	}
	z = e.data[find_channel(&e, "Z")];
	id = e.data[find_channel(&e, "id")];
	for (i = 0; i < W * H; i++) {
		assert_memory_equal(&z[i], &im.depth[i], sizeof(float));
		assert_true(id[i] == (float)im.id[i]);
	}
	assert_true(isinf(z[6]) && z[6] > 0);
	assert_true(id[6] == -1.0f);
	assert_true(id[W * H - 1] == 16777215.0f);
	free_exr(&e);
}

/* A render's alpha with a transparent background (`background none`,
 * 4 x 4 anti-aliasing: coverage): straight in an 8-bit PNG, the
 * framebuffer's premultiplied values in a float EXR, both read back. */
static void test_alpha_coverage_roundtrip(void **state)
{
	static const char *text =
	        "image 7 37\n"
	        "camera { eye 0 -10 0  target 0 0 0  up 0 0 1  fov 40 }\n"
	        "background none\n"
	        "object sphere { radius 1.2 } { color 0.8 0.3 0.1 }\n";
	image im;
	vc_scene *s = vc_scene_new();
	vc_render_options o;
	const char *png = path_in_tmp("alpha.png"), *exr = path_in_tmp("alpha.exr");
	png_uint_32 fmt;
	exr_image e;
	int i, c, part = 0;

	(void)state;
	assert_non_null(s);
	assert_int_equal(vc_scene_parse(s, text, strlen(text), "<alpha>"), VC_OK);
	make_image(&im, 0);
	vc_render_options_default(&o);
	o.aa = 4;
	assert_int_equal(vc_render(s, &o, &im.fb, NULL), VC_OK);
	for (i = 0; i < W * H; i++) {
		float a = im.rgba[4 * i + 3];
		part += a > 0 && a < 1;
		if (a == 0)
			for (c = 0; c < 3; c++)
				assert_true(im.rgba[4 * i + c] == 0);
	}
	assert_true(part >= 4);  /* the sphere's outline, top and bottom */

	assert_int_equal(vc_write_png(png, &im.fb, 0), VC_OK);
	uint8_t *px = read_png(png, PNG_FORMAT_RGBA, &fmt);
	for (i = 0; i < W * H; i++) {
		float a = im.rgba[4 * i + 3];
		assert_int_equal(px[4 * i + 3], (int)floor(clamp01(a) * 255 + .5));
		for (c = 0; c < 3; c++) {
			int want = expect8(straight(&im.rgba[4 * i], c));
			if (abs(px[4 * i + c] - want) > 1)
				fail_msg("pixel %d chan %d: %d, want %d", i, c,
				         px[4 * i + c], want);
		}
	}
	free(px);

	assert_int_equal(vc_write_exr(exr, &im.fb, VC_EXR_FLOAT), VC_OK);
	read_exr(exr, &e);
	static const char *rgba[4] = {"R", "G", "B", "A"};
	for (c = 0; c < 4; c++) {
		const float *v = e.data[find_channel(&e, rgba[c])];
		for (i = 0; i < W * H; i++)
			assert_memory_equal(&v[i], &im.rgba[4 * i + c], sizeof(float));
	}
	free_exr(&e);
	vc_scene_destroy(s);
}

/* Without AOV buffers: exactly A B G R. */
static void test_exr_rgba_only(void **state)
{
	static const char *names[4] = {"A", "B", "G", "R"};
	image im;
	exr_image e;
	const char *path = path_in_tmp("rgba.exr");
	int i;

	(void)state;
	make_image(&im, 0);
	assert_int_equal(vc_write_exr(path, &im.fb, 0), VC_OK);
	read_exr(path, &e);
	assert_int_equal(e.nch, 4);
	for (i = 0; i < 4; i++) {
		assert_string_equal(e.name[i], names[i]);
		assert_int_equal(e.type[i], EXR_PIXEL_HALF);
	}
	free_exr(&e);
}

/* The float -> half conversion bit for bit: rounding to nearest even at
 * both ends of the normal range and among the subnormals, overflow to
 * infinity, signed zero, NaN. */
static void test_exr_half_rounding(void **state)
{
	static const struct { float v; uint16_t h; } cases[] = {
		{1.0f, 0x3c00}, {-2.0f, 0xc000}, {0.0f, 0x0000},
		{65504.0f, 0x7bff}, {65519.0f, 0x7bff}, {65520.0f, 0x7c00},
		{1e9f, 0x7c00}, {-INFINITY, 0xfc00}, {INFINITY, 0x7c00},
		{1.0f + 0x1p-11f, 0x3c00},               /* tie, even down */
		{1.0f + 3 * 0x1p-11f, 0x3c02},           /* tie, even up */
		{1.0f + 0x1p-11f + 0x1p-20f, 0x3c01},    /* just above the tie */
		{0x1p-14f, 0x0400}, {0x1p-24f, 0x0001},
		{0x1p-25f, 0x0000},                      /* tie to even 0 */
		{3 * 0x1p-25f, 0x0002},                  /* 1.5 -> 2 */
		{0x1p-25f + 0x1p-35f, 0x0001},
		{0x1p-14f - 0x1p-25f, 0x0400},           /* 1023.5 -> 1024 */
		{0x1p-14f - 0x1p-24f, 0x03ff},
		{1e-10f, 0x0000}, {-1e-10f, 0x8000},
		{0.1f, 0x2e66}, {1.0f / 3, 0x3555},
	};
	enum { N = sizeof cases / sizeof cases[0] };
	float rgba[(N + 1) * 4];
	vc_framebuffer fb = {N + 1, 1, rgba, NULL, NULL, NULL};
	const char *path = path_in_tmp("half.exr");
	exr_image e;
	const uint16_t *r;
	int i;

	(void)state;
	assert_true(N + 1 <= W * H);
	for (i = 0; i < (N + 1) * 4; i++)
		rgba[i] = 1.0f;
	for (i = 0; i < (int)N; i++)
		rgba[4 * i] = cases[i].v;
	rgba[4 * N] = -0.0f;
	rgba[4 * N + 1] = NAN;
	assert_int_equal(vc_write_exr(path, &fb, 0), VC_OK);
	read_exr(path, &e);
	r = e.data[find_channel(&e, "R")];
	for (i = 0; i < (int)N; i++)
		if (r[i] != cases[i].h)
			fail_msg("half(%a) = 0x%04x, want 0x%04x", cases[i].v,
			         r[i], cases[i].h);
	assert_int_equal(r[N], 0x8000);
	r = e.data[find_channel(&e, "G")];
	assert_int_equal(r[N] & 0x7c00, 0x7c00);
	assert_int_not_equal(r[N] & 0x03ff, 0);
	free_exr(&e);
}

/* The sink form gives the bytes of the path form. */
static void test_exr_sink_matches_file(void **state)
{
	image im;
	const char *path = path_in_tmp("same.exr");
	membuf m = {NULL, 0, SIZE_MAX, 0};
	unsigned char *file;
	size_t len = 0;

	(void)state;
	make_image(&im, 1);
	assert_int_equal(vc_write_exr(path, &im.fb, 0), VC_OK);
	assert_int_equal(vc_write_exr_to(mem_sink, &m, &im.fb, 0), VC_OK);
	file = slurp(path, &len);
	assert_non_null(file);
	assert_int_equal(m.len, len);
	assert_memory_equal(m.data, file, len);
	assert_memory_equal(file, "\x76\x2f\x31\x01", 4);  /* EXR magic */
	free(file);
	free(m.data);
}

/* A 1x1 image, the smallest there is, in every form. */
static void test_one_pixel(void **state)
{
	float rgba[4] = {0.5f, 0.25f, 0.125f, 1.0f};
	float depth = 2.5f, normal[3] = {0.0f, 0.0f, 1.0f};
	int32_t id = 42;
	vc_framebuffer fb = {1, 1, rgba, &depth, normal, &id};
	exr_image e;
	const char *path = path_in_tmp("one.exr");

	(void)state;
	assert_int_equal(vc_write_png(path_in_tmp("one.png"), &fb, 0), VC_OK);
	assert_int_equal(vc_write_png(path_in_tmp("one16.png"), &fb,
	                              VC_PNG_16BIT), VC_OK);
	assert_int_equal(vc_write_exr(path, &fb, 0), VC_OK);
	read_exr(path, &e);
	assert_int_equal(e.width, 1);
	assert_int_equal(e.height, 1);
	assert_int_equal(((uint16_t *)e.data[find_channel(&e, "R")])[0], 0x3800);
	assert_true(((float *)e.data[find_channel(&e, "id")])[0] == 42.0f);
	free_exr(&e);
}

/* ---- files --------------------------------------------------------------- */

static void test_missing_directory(void **state)
{
	image im;
	const char *path = path_in_tmp("no/such/dir/x.png");

	(void)state;
	make_image(&im, 1);
	assert_int_equal(vc_write_png(path, &im.fb, 0), VC_ERR_IO);
	assert_int_equal(vc_write_png(path, &im.fb, VC_PNG_16BIT), VC_ERR_IO);
	assert_int_equal(vc_write_exr(path, &im.fb, 0), VC_ERR_IO);
	assert_int_equal(count_temp_files(), 0);
}

/* Success replaces an existing file (with a normal mode, not mkstemp's
 * 0600); failure leaves it as it was and leaves no temporary file. */
static void test_replace_existing(void **state)
{
	image im;
	const char *png = path_in_tmp("old.png");
	const char *exr = path_in_tmp("old.exr");
	vc_framebuffer bad;
	unsigned char *file;
	size_t len = 0;
	struct stat st;

	(void)state;
	make_image(&im, 1);
	bad = im.fb;
	bad.rgba = NULL;

	put_file(png, "old contents");
	assert_int_equal(vc_write_png(png, &bad, 0), VC_ERR_MISUSE);
	file = slurp(png, &len);
	assert_int_equal(len, 12);
	assert_memory_equal(file, "old contents", 12);
	free(file);
	assert_int_equal(vc_write_png(png, &im.fb, 0), VC_OK);
	file = slurp(png, &len);
	assert_true(len > 12);
	assert_memory_equal(file, "\x89PNG", 4);
	free(file);
	assert_int_equal(stat(png, &st), 0);
	assert_int_equal(st.st_mode & 0777, 0644);

	put_file(exr, "old contents");
	assert_int_equal(vc_write_exr(exr, &bad, 0), VC_ERR_MISUSE);
	bad = im.fb;
	bad.width = 0;
	assert_int_equal(vc_write_exr(exr, &bad, 0), VC_ERR_MISUSE);
	file = slurp(exr, &len);
	assert_int_equal(len, 12);
	assert_memory_equal(file, "old contents", 12);
	free(file);
	assert_int_equal(vc_write_exr(exr, &im.fb, 0), VC_OK);
	file = slurp(exr, &len);
	assert_true(len > 12);
	assert_memory_equal(file, "\x76\x2f\x31\x01", 4);
	free(file);
	assert_int_equal(count_temp_files(), 0);
}

/* A failure after the temporary file was written (renaming over a
 * non-empty directory) removes the temporary file and keeps the
 * directory. */
static void test_rename_failure_cleans_up(void **state)
{
	image im;
	const char *dir = path_in_tmp("adir");
	char inner[300];
	struct stat st;

	(void)state;
	make_image(&im, 1);
	assert_int_equal(mkdir(dir, 0755), 0);
	snprintf(inner, sizeof inner, "%s/keep", dir);
	put_file(inner, "x");
	assert_int_equal(vc_write_png(dir, &im.fb, 0), VC_ERR_IO);
	assert_int_equal(vc_write_exr(dir, &im.fb, 0), VC_ERR_IO);
	assert_int_equal(count_temp_files(), 0);
	assert_int_equal(stat(dir, &st), 0);
	assert_true(S_ISDIR(st.st_mode));
	assert_int_equal(unlink(inner), 0);
	assert_int_equal(rmdir(dir), 0);
}

/* ---- arguments ----------------------------------------------------------- */

static void test_bad_arguments(void **state)
{
	image im;
	vc_framebuffer fb;
	membuf m = {NULL, 0, SIZE_MAX, 0};
	const char *path = path_in_tmp("bad.png");
	int k;

	(void)state;
	make_image(&im, 1);
	for (k = 0; k < 5; k++) {
		fb = im.fb;
		switch (k) {
		case 0: fb.rgba = NULL; break;
		case 1: fb.width = 0; break;
		case 2: fb.height = 0; break;
		case 3: fb.width = -3; break;
		case 4: fb.height = -1; break;
		}
		assert_int_equal(vc_write_png(path, &fb, 0), VC_ERR_MISUSE);
		assert_int_equal(vc_write_png_to(mem_sink, &m, &fb, 0),
		                 VC_ERR_MISUSE);
		assert_int_equal(vc_write_exr(path, &fb, 0), VC_ERR_MISUSE);
		assert_int_equal(vc_write_exr_to(mem_sink, &m, &fb, 0),
		                 VC_ERR_MISUSE);
	}
	assert_int_equal(vc_write_png(path, NULL, 0), VC_ERR_MISUSE);
	assert_int_equal(vc_write_png_to(mem_sink, &m, NULL, 0), VC_ERR_MISUSE);
	assert_int_equal(vc_write_exr(path, NULL, 0), VC_ERR_MISUSE);
	assert_int_equal(vc_write_exr_to(mem_sink, &m, NULL, 0), VC_ERR_MISUSE);
	assert_int_equal(vc_write_png(NULL, &im.fb, 0), VC_ERR_MISUSE);
	assert_int_equal(vc_write_png("", &im.fb, 0), VC_ERR_MISUSE);
	assert_int_equal(vc_write_exr(NULL, &im.fb, 0), VC_ERR_MISUSE);
	assert_int_equal(vc_write_exr("", &im.fb, 0), VC_ERR_MISUSE);
	assert_int_equal(vc_write_png_to(NULL, &m, &im.fb, 0), VC_ERR_MISUSE);
	assert_int_equal(vc_write_exr_to(NULL, &m, &im.fb, 0), VC_ERR_MISUSE);
	/* Flags the writer does not know. */
	assert_int_equal(vc_write_png(path, &im.fb, 2u), VC_ERR_MISUSE);
	assert_int_equal(vc_write_png_to(mem_sink, &m, &im.fb, 2u),
	                 VC_ERR_MISUSE);
	assert_int_equal(vc_write_exr(path, &im.fb, 2u), VC_ERR_MISUSE);
	assert_int_equal(vc_write_exr_to(mem_sink, &m, &im.fb,
	                                 VC_EXR_COMPRESSION(VC_EXR_DWAA + 1)),
	                 VC_ERR_MISUSE);
	/* Nothing reached the sink or the disk. */
	assert_int_equal(m.calls, 0);
	assert_int_equal(access(path, F_OK), -1);
	assert_int_equal(count_temp_files(), 0);
}

/* Wider than libpng's limit: refused before any pixel is touched (rgba
 * points at a single pixel). */
static void test_png_size_limit(void **state)
{
	float px[4] = {0, 0, 0, 1};
	vc_framebuffer fb = {1000001, 1, px, NULL, NULL, NULL};
	membuf m = {NULL, 0, SIZE_MAX, 0};

	(void)state;
	assert_int_equal(vc_write_png_to(mem_sink, &m, &fb, 0), VC_ERR_LIMIT);
	fb.width = 1;
	fb.height = 1000001;
	assert_int_equal(vc_write_png_to(mem_sink, &m, &fb, 0), VC_ERR_LIMIT);
	assert_int_equal(m.calls, 0);
}

/* The 8-bit encoder's sRGB table gives exactly the code of the formula:
 * a million floats spread over every bit pattern of [0, 1], read back. */
static void test_png8_table_exact(void **state)
{
	(void)state;
	const int w = 1024, h = 1024;
	float *rgba = malloc(sizeof(float) * 4 * (size_t)w * h);
	assert_non_null(rgba);
	for (uint32_t i = 0; i < (uint32_t)(w * h); i++) {
		for (int c = 0; c < 3; c++) {
			uint32_t bits = (uint32_t)(((uint64_t)(3 * i + (uint32_t)c) * 0x3f800000u) /
			                           (3ull * (uint64_t)w * h));
			memcpy(&rgba[4 * i + c], &bits, sizeof(float));
		}
		rgba[4 * i + 3] = 1;
	}
	vc_framebuffer fb = { w, h, rgba, NULL, NULL, NULL };
	membuf m = { NULL, 0, SIZE_MAX, 0 };
	assert_int_equal(vc_write_png_to(mem_sink, &m, &fb, 0), VC_OK);
	png_image img;
	memset(&img, 0, sizeof img);
	img.version = PNG_IMAGE_VERSION;
	assert_true(png_image_begin_read_from_memory(&img, m.data, m.len));
	img.format = PNG_FORMAT_RGBA;
	unsigned char *px = malloc(PNG_IMAGE_SIZE(img));
	assert_non_null(px);
	assert_true(png_image_finish_read(&img, NULL, px, 0, NULL));
	for (size_t i = 0; i < (size_t)w * h; i++)
		for (int c = 0; c < 3; c++)
			if (px[4 * i + c] != expect8(rgba[4 * i + c]))
				fail_msg("%.9g: code %d, formula %d", rgba[4 * i + c],
				         px[4 * i + c], expect8(rgba[4 * i + c]));
	free(px);
	free(m.data);
	free(rgba);
}

/* tmpdir/NAME where NAME is n bytes: zeros then ".png". */
static void long_name(char *path, size_t size, size_t n)
{
	size_t k = strlen(tmpdir) + 1;
	assert_true(k + n < size && n > 4);
	memcpy(path, tmpdir, k - 1);
	path[k - 1] = '/';
	memset(path + k, '0', n - 4);
	memcpy(path + k + n - 4, ".png", 5);
}

static float one_px[4] = {0.5f, 0.25f, 0.125f, 1};

/* ---- the size checks (issue 10, item 5) ----------------------------------- */

/* PNG: libpng's 1000000 pixels a side; no pixel is read, so a framebuffer
 * of one pixel stands for any size. */
static void test_png_check(void **state)
{
	vc_framebuffer fb = {VC_PNG_MAX_SIDE, 1, one_px, NULL, NULL, NULL};

	(void)state;
	assert_int_equal(vc_write_png_check(&fb, 0), VC_OK);
	assert_int_equal(vc_write_png_check(&fb, VC_PNG_16BIT), VC_OK);
	fb.width = VC_PNG_MAX_SIDE + 1;
	assert_int_equal(vc_write_png_check(&fb, 0), VC_ERR_LIMIT);
	fb.width = 1;
	fb.height = VC_PNG_MAX_SIDE + 1;
	assert_int_equal(vc_write_png_check(&fb, VC_PNG_16BIT), VC_ERR_LIMIT);
	/* 268435456 x 1, the largest picture a scene may ask for */
	fb.width = 268435456;
	fb.height = 1;
	assert_int_equal(vc_write_png_check(&fb, 0), VC_ERR_LIMIT);
	fb.width = 0;
	assert_int_equal(vc_write_png_check(&fb, 0), VC_ERR_MISUSE);
	fb.width = 1;
	assert_int_equal(vc_write_png_check(&fb, 2u), VC_ERR_MISUSE);
	assert_int_equal(vc_write_png_check(NULL, 0), VC_ERR_MISUSE);
}

/* OpenEXR: a chunk (16 lines, or the picture's height when lower) of all
 * channels under 2^31 bytes: 8 bytes a pixel for RGBA, 22 with Z, N and
 * id. */
static void test_exr_check(void **state)
{
	float depth, normal[3];
	int32_t id;
	vc_framebuffer fb = {268435455, 1, one_px, NULL, NULL, NULL};

	(void)state;
	assert_int_equal(vc_write_exr_check(&fb, 0), VC_OK);
	fb.width = 268435456;   /* 2^31 bytes in its one line */
	assert_int_equal(vc_write_exr_check(&fb, 0), VC_ERR_LIMIT);
	fb.width = 16777215;    /* 16 lines of 134217720 bytes */
	fb.height = 1000;
	assert_int_equal(vc_write_exr_check(&fb, 0), VC_OK);
	fb.width = 16777216;
	assert_int_equal(vc_write_exr_check(&fb, 0), VC_ERR_LIMIT);
	fb.height = 8;          /* the one chunk is 8 lines */
	assert_int_equal(vc_write_exr_check(&fb, 0), VC_OK);

	fb.depth = &depth;
	fb.normal = normal;
	fb.id = &id;
	fb.width = 97612893;    /* 2147483646 bytes in one line */
	fb.height = 1;
	assert_int_equal(vc_write_exr_check(&fb, 0), VC_OK);
	fb.width = 97612894;
	assert_int_equal(vc_write_exr_check(&fb, 0), VC_ERR_LIMIT);
	fb.width = 6100805;     /* 16 lines of 134217710 bytes */
	fb.height = 17;
	assert_int_equal(vc_write_exr_check(&fb, 0), VC_OK);
	fb.width = 6100806;
	assert_int_equal(vc_write_exr_check(&fb, 0), VC_ERR_LIMIT);
	assert_int_equal(vc_write_exr_check(&fb, 2u), VC_ERR_MISUSE);
	/* float colour: 16 bytes a pixel for RGBA */
	assert_int_equal(vc_write_exr_check(&fb, VC_EXR_FLOAT), VC_ERR_LIMIT);
	assert_int_equal(vc_write_exr_check(NULL, 0), VC_ERR_MISUSE);
}

/* The writers refuse what the checks refuse, before touching a pixel or
 * the disk. */
static void test_writers_follow_checks(void **state)
{
	vc_framebuffer fb = {268435456, 1, one_px, NULL, NULL, NULL};
	membuf m = {NULL, 0, SIZE_MAX, 0};
	char path[128];

	(void)state;
	snprintf(path, sizeof path, "%s/big.exr", tmpdir);
	assert_int_equal(vc_write_exr_to(mem_sink, &m, &fb, 0), VC_ERR_LIMIT);
	assert_int_equal(vc_write_png_to(mem_sink, &m, &fb, 0), VC_ERR_LIMIT);
	assert_int_equal(vc_write_exr(path, &fb, 0), VC_ERR_LIMIT);
	assert_int_equal(vc_write_png(path, &fb, 0), VC_ERR_LIMIT);
	assert_int_equal(m.calls, 0);
	assert_int_equal(access(path, F_OK), -1);
	assert_int_equal(count_temp_files(), 0);
}

/* ---- EXR scratch by the real chunk (issue 10, item 6) --------------------- */

/* 16777216 x 1 is written within an address space of 1.5 GiB beside its
 * own 256 MiB of pixels, as 4096 x 4096 is: the scratch holds one line of
 * each channel, not 16.  Address-space limits and sanitizers do not mix:
 * skipped under AddressSanitizer. */
#if !defined(__SANITIZE_ADDRESS__)
static int write_within(int w, int h, rlim_t extra)
{
	vc_framebuffer fb = {w, h, NULL, NULL, NULL, NULL};
	struct rlimit rl;
	pid_t pid;
	int status;

	pid = fork();
	if (pid < 0)
		return -1;
	if (pid == 0) {
		size_t n = (size_t)w * (size_t)h;
		fb.rgba = calloc(n * 4, sizeof(float));
		if (fb.rgba == NULL)
			_exit(3);
		for (size_t i = 0; i < n; i++)
			fb.rgba[4 * i + 3] = 1;
		getrlimit(RLIMIT_AS, &rl);
		rl.rlim_cur = (rlim_t)n * 16 + extra;
		if (setrlimit(RLIMIT_AS, &rl) != 0)
			_exit(4);
		membuf m = {NULL, 0, SIZE_MAX, 0};
		_exit(vc_write_exr_to(mem_sink, &m, &fb, 0) == VC_OK ? 0 : 1);
	}
	if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status))
		return -1;
	return WEXITSTATUS(status);
}
#endif

static void test_exr_scratch_by_chunk(void **state)
{
	(void)state;
#if defined(__SANITIZE_ADDRESS__)
	skip();
#else
	const rlim_t extra = (rlim_t)3 << 29;  /* 1.5 GiB */
	assert_int_equal(write_within(4096, 4096, extra), 0);
	assert_int_equal(write_within(16777216, 1, extra), 0);
#endif
}

/* ---- the reason of a failed write (issue 10, items 8 and 9) --------------- */

static void test_errno_reasons(void **state)
{
	vc_framebuffer fb = {1, 1, one_px, NULL, NULL, NULL};
	char path[600];

	(void)state;
	snprintf(path, sizeof path, "%s/missing/x.png", tmpdir);
	errno = 0;
	assert_int_equal(vc_write_png(path, &fb, 0), VC_ERR_IO);
	assert_int_equal(errno, ENOENT);
	errno = 0;
	assert_int_equal(vc_write_exr(path, &fb, 0), VC_ERR_IO);
	assert_int_equal(errno, ENOENT);

	snprintf(path, sizeof path, "%s/sub.png", tmpdir);
	assert_int_equal(mkdir(path, 0777), 0);
	errno = 0;
	assert_int_equal(vc_write_png(path, &fb, 0), VC_ERR_IO);
	assert_int_equal(errno, EISDIR);
	assert_int_equal(rmdir(path), 0);

	snprintf(path, sizeof path, "%s/dangling.png", tmpdir);
	assert_int_equal(symlink("no-such-dir/x.png", path), 0);
	errno = 0;
	assert_int_equal(vc_write_png(path, &fb, 0), VC_ERR_IO);
	assert_int_equal(errno, ENOENT);
	assert_int_equal(unlink(path), 0);

	long_name(path, sizeof path, 256);
	errno = 0;
	assert_int_equal(vc_write_png(path, &fb, 0), VC_ERR_IO);
	assert_int_equal(errno, ENAMETOOLONG);
	assert_int_equal(count_temp_files(), 0);

	if (access("/dev/full", W_OK) == 0) {
		errno = 0;
		assert_int_equal(vc_write_exr("/dev/full", &fb, 0), VC_ERR_IO);
		assert_int_equal(errno, ENOSPC);
	}
}

/* Names of 246 to 255 bytes: the temporary name is cut to fit. */
static void test_long_names(void **state)
{
	vc_framebuffer fb = {1, 1, one_px, NULL, NULL, NULL};
	char path[600];

	(void)state;
	for (size_t n = 246; n <= 255; n++) {
		long_name(path, sizeof path, n);
		assert_int_equal(vc_write_png(path, &fb, 0), VC_OK);
		assert_int_equal(vc_write_png(path, &fb, 0), VC_OK);  /* over it */
		assert_int_equal(access(path, F_OK), 0);
		assert_int_equal(count_temp_files(), 0);
		assert_int_equal(unlink(path), 0);
	}
}

/* ---- replacing an existing file (issue 10, item 15) ----------------------- */

static void test_replace_keeps_mode(void **state)
{
	vc_framebuffer fb = {1, 1, one_px, NULL, NULL, NULL};
	char path[128], other[128];
	struct stat st, so;
	FILE *f;

	(void)state;
	snprintf(path, sizeof path, "%s/mode.exr", tmpdir);
	f = fopen(path, "w");
	assert_non_null(f);
	fputs("old", f);
	fclose(f);
	assert_int_equal(chmod(path, 0640), 0);
	assert_int_equal(vc_write_exr(path, &fb, 0), VC_OK);
	assert_int_equal(stat(path, &st), 0);
	assert_int_equal(st.st_mode & 07777, 0640);
	assert_true(st.st_size > 3);

	/* another hard link keeps the old picture */
	snprintf(other, sizeof other, "%s/mode2.exr", tmpdir);
	assert_int_equal(link(path, other), 0);
	assert_int_equal(stat(other, &so), 0);
	assert_int_equal(vc_write_png(path, &fb, 0), VC_OK);
	assert_int_equal(stat(other, &st), 0);
	assert_int_equal(st.st_ino, so.st_ino);
	assert_int_equal(st.st_size, so.st_size);
	assert_int_equal(stat(path, &st), 0);
	assert_true(st.st_ino != so.st_ino);
	assert_int_equal(st.st_mode & 07777, 0640);
	assert_int_equal(count_temp_files(), 0);
}

/* ---- compressions, float colour, bands (issue 11, items 1 and 3) ---------- */

/* Every lossless compression decodes to the very samples of the default
 * ZIP file (checked above against the input); float colour keeps RGBA
 * bit for bit. */
static void test_exr_compressions(void **state)
{
	static const int codes[] = {VC_EXR_NONE, VC_EXR_RLE, VC_EXR_ZIPS,
	                            VC_EXR_PIZ};
	static const int core[] = {EXR_COMPRESSION_NONE, EXR_COMPRESSION_RLE,
	                           EXR_COMPRESSION_ZIPS, EXR_COMPRESSION_PIZ};
	static const char *rgba[4] = {"R", "G", "B", "A"};
	image im;
	exr_image ref, e;
	const char *path = path_in_tmp("comp.exr");

	(void)state;
	make_image(&im, 1);
	assert_int_equal(vc_write_exr(path, &im.fb, 0), VC_OK);
	read_exr(path, &ref);
	for (size_t k = 0; k < sizeof codes / sizeof codes[0]; k++) {
		assert_int_equal(vc_write_exr(path, &im.fb,
		                              VC_EXR_COMPRESSION(codes[k])), VC_OK);
		read_exr(path, &e);
		assert_int_equal(e.compression, core[k]);
		assert_int_equal(e.nch, ref.nch);
		for (int c = 0; c < e.nch; c++) {
			size_t bytes = e.type[c] == EXR_PIXEL_HALF ? 2 : 4;
			assert_string_equal(e.name[c], ref.name[c]);
			assert_memory_equal(e.data[c], ref.data[c], bytes * W * H);
		}
		free_exr(&e);
	}
	free_exr(&ref);

	assert_int_equal(vc_write_exr(path, &im.fb, VC_EXR_FLOAT), VC_OK);
	read_exr(path, &e);
	for (int c = 0; c < 4; c++) {
		int k = find_channel(&e, rgba[c]);
		const float *f = e.data[k];
		assert_int_equal(e.type[k], EXR_PIXEL_FLOAT);
		for (int i = 0; i < W * H; i++)
			if (!isnan(im.rgba[4 * i + c]))
				assert_memory_equal(&f[i], &im.rgba[4 * i + c],
				                    sizeof(float));
	}
	free_exr(&e);
}

/* A w x h picture of the background's one colour (caller frees). */
static float *flat_picture(int w, int h)
{
	float *px = malloc(sizeof(float) * 4 * (size_t)w * (size_t)h);
	assert_non_null(px);
	for (int i = 0; i < w * h; i++) {
		px[4 * i] = 0.1f;
		px[4 * i + 1] = 0.1f;
		px[4 * i + 2] = 0.12f;
		px[4 * i + 3] = 1;
	}
	return px;
}

/* A picture of runs, as a render's background is: its ZIP chunks take
 * the run-length path, and read back to the very halves (the chunk with
 * the gradient row takes the other path). */
static void test_exr_runs(void **state)
{
	enum { RW = 300, RH = 40 };
	float *px = flat_picture(RW, RH);
	const char *path = path_in_tmp("runs.exr");
	exr_image e;
	static const char *names[4] = {"R", "G", "B", "A"};

	(void)state;
	for (int x = 0; x < RW; x++)  /* row 37, in the third chunk */
		px[4 * (37 * RW + x)] = (float)x / RW;
	vc_framebuffer fb = {RW, RH, px, NULL, NULL, NULL};
	assert_int_equal(vc_write_exr(path, &fb, 0), VC_OK);
	read_exr(path, &e);
	for (int c = 0; c < 4; c++) {
		const uint16_t *h = e.data[find_channel(&e, names[c])];
		for (int i = 0; i < RW * RH; i++)
			if (!half_close(h[i], px[4 * i + c]))
				fail_msg("%s[%d] = %.9g, want %.9g", names[c], i,
				         half_to_float(h[i]), px[4 * i + c]);
	}
	free_exr(&e);
	free(px);
}

/* ZIP's and ZIPS' prediction (bytes split into even and odd, each less
 * the one before) at every width from 1 to 40 and a few wider, so that
 * the halves of a chunk end at every place in exr.c's sixteen-at-a-time
 * loop and its tail: a smooth picture, which deflate shrinks (so the
 * predicted bytes are what is stored), and a flat one, whose chunks of a
 * few bytes shrink too, read back to their very halves. */
static void test_exr_zip_widths(void **state)
{
	enum { RH = 19 };
	static const int codes[] = {VC_EXR_ZIP, VC_EXR_ZIPS};
	static const char *names[4] = {"R", "G", "B", "A"};
	const char *path = path_in_tmp("widths.exr");

	(void)state;
	for (int run = 0; run < 2 * 48; run++) {
		int w = run % 48 < 40 ? run % 48 + 1 : 40 + 9 * (run % 48 - 39);
		float *px = flat_picture(w, RH);
		for (int i = 0; run < 48 && i < w * RH; i++)
			for (int c = 0; c < 4; c++)
				px[4 * i + c] = 0.25f * (float)c + 0.001f * (float)(i % w) +
				                0.0003f * (float)(i / w);
		vc_framebuffer fb = {w, RH, px, NULL, NULL, NULL};
		for (int k = 0; k < 2; k++) {
			struct stat st;
			exr_image e;
			assert_int_equal(vc_write_exr(path, &fb,
			                 VC_EXR_COMPRESSION(codes[k])), VC_OK);
			read_exr(path, &e);
			assert_int_equal(e.compression, codes[k] == VC_EXR_ZIP
			                 ? EXR_COMPRESSION_ZIP : EXR_COMPRESSION_ZIPS);
			for (int c = 0; c < 4; c++) {
				const uint16_t *h = e.data[find_channel(&e, names[c])];
				for (int i = 0; i < w * RH; i++)
					if (!half_close(h[i], px[4 * i + c]))
						fail_msg("width %d, %s[%d] = %.9g, want %.9g", w,
						         names[c], i, half_to_float(h[i]),
						         px[4 * i + c]);
			}
			free_exr(&e);
			/* compressed, not stored: under the halves' bytes */
			assert_int_equal(stat(path, &st), 0);
			if (w >= 24 && codes[k] == VC_EXR_ZIP && run < 48)
				assert_true(st.st_size < 8 * w * RH);
		}
		free(px);
	}
}

/* Chunks like the one before them, as a render's background rows are,
 * and chunks that differ from the one before by one sample at either end
 * or by their length alone (the last, shorter chunk): ZIP and ZIPS, which
 * copy a repeated chunk's compressed bytes, read back to the very halves
 * of NONE. */
static void test_exr_repeated_chunks(void **state)
{
	enum { RW = 200, RH = 16 * 7 + 5 };
	float *px = flat_picture(RW, RH);
	const char *path = path_in_tmp("repeat.exr");
	static const int codes[] = {VC_EXR_ZIP, VC_EXR_ZIPS};
	exr_image ref, e;

	(void)state;
	/* chunk 2: one sample off in its last line's last pixel; chunk 3 is
	 * then chunk 1 again, chunk 4 chunk 3; chunk 5: its first pixel off;
	 * lines 100 and 101 (ZIPS: two different lines after repeats) */
	px[4 * (47 * RW + RW - 1) + 2] = 0.125f;
	px[4 * (80 * RW) + 3] = 0.5f;
	px[4 * (100 * RW + 7)] = 2.0f;
	px[4 * (101 * RW + 7) + 1] = 2.0f;
	vc_framebuffer fb = {RW, RH, px, NULL, NULL, NULL};
	assert_int_equal(vc_write_exr(path, &fb, VC_EXR_COMPRESSION(VC_EXR_NONE)),
	                 VC_OK);
	read_exr(path, &ref);
	for (size_t k = 0; k < sizeof codes / sizeof codes[0]; k++) {
		assert_int_equal(vc_write_exr(path, &fb,
		                              VC_EXR_COMPRESSION(codes[k])), VC_OK);
		read_exr(path, &e);
		assert_int_equal(e.nch, ref.nch);
		for (int c = 0; c < e.nch; c++) {
			assert_string_equal(e.name[c], ref.name[c]);
			assert_memory_equal(e.data[c], ref.data[c],
			                    sizeof(uint16_t) * RW * RH);
		}
		free_exr(&e);
	}
	free_exr(&ref);
	free(px);
}

/* DWAA: written where the installed core can, else refused as a limit
 * before anything reaches the sink or the disk. */
static void test_exr_dwaa(void **state)
{
	image im;
	membuf m = {NULL, 0, SIZE_MAX, 0};
	const char *path = path_in_tmp("dwaa.exr");
	unsigned flags = VC_EXR_COMPRESSION(VC_EXR_DWAA);

	(void)state;
	make_image(&im, 0);
	vc_status st = vc_write_exr_check(&im.fb, flags);
	if (st == VC_ERR_LIMIT) {
		assert_int_equal(vc_write_exr_to(mem_sink, &m, &im.fb, flags),
		                 VC_ERR_LIMIT);
		assert_int_equal(m.calls, 0);
		assert_int_equal(vc_write_exr(path, &im.fb, flags), VC_ERR_LIMIT);
		assert_int_equal(access(path, F_OK), -1);
	} else {
		exr_image e;
		assert_int_equal(st, VC_OK);
		assert_int_equal(vc_write_exr(path, &im.fb, flags), VC_OK);
		read_exr(path, &e);
		assert_int_equal(e.compression, EXR_COMPRESSION_DWAA);
		free_exr(&e);
	}
	assert_int_equal(count_temp_files(), 0);
}

/* A picture of renders' kind, wide enough for several PNG pieces: flat
 * runs and a gradient. */
static float *make_wide(int w, int h)
{
	float *px = malloc(sizeof(float) * 4 * (size_t)w * (size_t)h);
	assert_non_null(px);
	for (int y = 0; y < h; y++)
		for (int x = 0; x < w; x++) {
			float *p = &px[4 * ((size_t)y * (size_t)w + (size_t)x)];
			int flat = (x / 37 + y / 23) % 3 == 0;
			p[0] = flat ? 0.1f : (float)x / (float)w;
			p[1] = flat ? 0.1f : (float)y / (float)h;
			p[2] = flat ? 0.12f : (float)((x * 7 + y * 3) % 101) / 100.0f;
			p[3] = 1;
		}
	return px;
}

/* Writes fb through a vc_writer into m in bands of the heights in band
 * (cycled). */
static void *band_copy(const void *src, size_t bytes)
{
	void *p = malloc(bytes);
	assert_non_null(p);
	memcpy(p, src, bytes);
	return p;
}

static vc_status write_bands(membuf *m, int format, const vc_framebuffer *fb,
                             unsigned flags, const int *band, int nband)
{
	vc_writer *w;
	vc_status st = vc_writer_open_to(&w, mem_sink, m, format, fb, flags);
	if (st != VC_OK)
		return st;
	for (int y = 0, k = 0; y < fb->height && st == VC_OK; k++) {
		int n = band[k % nband];
		if (n > fb->height - y)
			n = fb->height - y;
		/* each band a copy of its own, freed after the call, so that
		 * a writer reading beyond the rows it was given is caught
		 * (by a sanitizer) rather than served the picture's rows */
		vc_framebuffer rows = *fb;
		size_t at = (size_t)y * (size_t)fb->width;
		size_t px = (size_t)n * (size_t)fb->width;
		rows.height = n;
		rows.rgba = band_copy(fb->rgba + 4 * at, 4 * px * sizeof(float));
		rows.depth = fb->depth ? band_copy(fb->depth + at,
		                                   px * sizeof(float)) : NULL;
		rows.normal = fb->normal ? band_copy(fb->normal + 3 * at,
		                                     3 * px * sizeof(float)) : NULL;
		rows.id = fb->id ? band_copy(fb->id + at, px * sizeof(int32_t))
		                 : NULL;
		st = vc_writer_rows(w, &rows);
		free(rows.rgba);
		free(rows.depth);
		free(rows.normal);
		free(rows.id);
		y += n;
	}
	if (st != VC_OK) {
		vc_writer_abort(w);
		return st;
	}
	return vc_writer_close(w);
}

static unsigned char *decode_png(const membuf *m, png_uint_32 format)
{
	png_image img;
	memset(&img, 0, sizeof img);
	img.version = PNG_IMAGE_VERSION;
	assert_true(png_image_begin_read_from_memory(&img, m->data, m->len));
	img.format = format;
	unsigned char *px = malloc(PNG_IMAGE_SIZE(img));
	assert_non_null(px);
	assert_true(png_image_finish_read(&img, NULL, px, 0, NULL));
	return px;
}

/* Band by band, in heights that cut EXR chunks and PNG pieces anywhere
 * (bands within a piece, across a joint, several pieces and a part of
 * one), the same file as whole, byte for byte: EXR chunks and PNG pieces
 * do not depend on how the rows came; PNG 8 and 16 bits. */
static void test_writer_bands(void **state)
{
	static const int bands[][4] = {{1, 1, 1, 1}, {5, 16, 3, 40},
	                               {64, 64, 64, 64}, {300, 1, 7, 2}};
	const int w = 517, h = 301;
	float *px = make_wide(w, h);
	vc_framebuffer fb = {w, h, px, NULL, NULL, NULL};
	static const unsigned exrf[] = {0, VC_EXR_COMPRESSION(VC_EXR_PIZ),
	                                VC_EXR_COMPRESSION(VC_EXR_RLE) |
	                                VC_EXR_FLOAT};

	(void)state;
	for (int bits = 0; bits < 2; bits++) {
		unsigned flags = bits ? VC_PNG_16BIT : 0;
		png_uint_32 fmt = bits ? PNG_FORMAT_LINEAR_RGB_ALPHA
		                       : PNG_FORMAT_RGBA;
		membuf whole = {NULL, 0, SIZE_MAX, 0};
		assert_int_equal(vc_write_png_to(mem_sink, &whole, &fb, flags),
		                 VC_OK);
		unsigned char *want = decode_png(&whole, fmt);
		size_t size = (size_t)w * h * (bits ? 8 : 4);
		for (size_t b = 0; b < sizeof bands / sizeof bands[0]; b++) {
			membuf m = {NULL, 0, SIZE_MAX, 0};
			assert_int_equal(write_bands(&m, VC_FORMAT_PNG, &fb, flags,
			                             bands[b], 4), VC_OK);
			assert_int_equal(m.len, whole.len);
			assert_memory_equal(m.data, whole.data, m.len);
			unsigned char *got = decode_png(&m, fmt);
			assert_memory_equal(got, want, size);
			free(got);
			free(m.data);
		}
		free(want);
		free(whole.data);
	}
	for (size_t k = 0; k < sizeof exrf / sizeof exrf[0]; k++) {
		membuf whole = {NULL, 0, SIZE_MAX, 0};
		assert_int_equal(vc_write_exr_to(mem_sink, &whole, &fb, exrf[k]),
		                 VC_OK);
		for (size_t b = 0; b < sizeof bands / sizeof bands[0]; b++) {
			membuf m = {NULL, 0, SIZE_MAX, 0};
			assert_int_equal(write_bands(&m, VC_FORMAT_EXR, &fb, exrf[k],
			                             bands[b], 4), VC_OK);
			assert_int_equal(m.len, whole.len);
			assert_memory_equal(m.data, whole.data, m.len);
			free(m.data);
		}
		free(whole.data);
	}
	free(px);
}

/* The 8-bit PNG of a picture several pieces long decodes to the codes of
 * the formula (the pieces' joints and the row above each). */
static void test_png_pieces(void **state)
{
	const int w = 517, h = 301;
	float *px = make_wide(w, h);
	vc_framebuffer fb = {w, h, px, NULL, NULL, NULL};
	membuf m = {NULL, 0, SIZE_MAX, 0};

	(void)state;
	assert_int_equal(vc_write_png_to(mem_sink, &m, &fb, 0), VC_OK);
	unsigned char *got = decode_png(&m, PNG_FORMAT_RGBA);
	for (size_t i = 0; i < (size_t)w * h; i++)
		for (int c = 0; c < 3; c++)
			if (got[4 * i + c] != expect8(px[4 * i + c]))
				fail_msg("pixel %zu channel %d: %d, want %d", i, c,
				         got[4 * i + c], expect8(px[4 * i + c]));
	free(got);
	free(m.data);
	free(px);
}

/* Misuse of a vc_writer: rows past the end, of another width, missing
 * AOVs; a close with rows missing fails and leaves no file; abort and
 * close take NULL. */
static void test_writer_misuse(void **state)
{
	image im;
	vc_writer *w;
	const char *path = path_in_tmp("part.exr");

	(void)state;
	make_image(&im, 1);
	for (int format = VC_FORMAT_PNG; format <= VC_FORMAT_EXR; format++) {
		assert_int_equal(vc_writer_open(&w, path, format, &im.fb, 0),
		                 VC_OK);
		vc_framebuffer rows = im.fb;
		rows.height = H + 1;
		assert_int_equal(vc_writer_rows(w, &rows), VC_ERR_MISUSE);
		rows.height = 3;
		rows.width = W - 1;
		assert_int_equal(vc_writer_rows(w, &rows), VC_ERR_MISUSE);
		rows.width = W;
		if (format == VC_FORMAT_EXR) {
			rows.depth = NULL;
			assert_int_equal(vc_writer_rows(w, &rows), VC_ERR_MISUSE);
			rows.depth = im.depth;
		}
		assert_int_equal(vc_writer_rows(w, &rows), VC_OK);
		assert_int_equal(vc_writer_close(w), VC_ERR_MISUSE);
		assert_int_equal(access(path, F_OK), -1);
		assert_int_equal(vc_writer_open(&w, path, format, &im.fb, 0),
		                 VC_OK);
		vc_writer_abort(w);
		assert_int_equal(access(path, F_OK), -1);
	}
	assert_int_equal(vc_writer_open(&w, path, 7, &im.fb, 0), VC_ERR_MISUSE);
	assert_null(w);
	assert_int_equal(vc_writer_open_to(&w, NULL, NULL, VC_FORMAT_PNG,
	                                   &im.fb, 0), VC_ERR_MISUSE);
	assert_int_equal(vc_writer_rows(NULL, &im.fb), VC_ERR_MISUSE);
	assert_int_equal(vc_writer_close(NULL), VC_OK);
	vc_writer_abort(NULL);
	assert_int_equal(count_temp_files(), 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_png8_roundtrip),
		cmocka_unit_test(test_png8_table_exact),
		cmocka_unit_test(test_png16_roundtrip),
		cmocka_unit_test(test_alpha_coverage_roundtrip),
		cmocka_unit_test(test_png_sink_matches_file),
		cmocka_unit_test(test_failing_sink),
		cmocka_unit_test(test_exr_roundtrip_aovs),
		cmocka_unit_test(test_exr_rgba_only),
		cmocka_unit_test(test_exr_half_rounding),
		cmocka_unit_test(test_exr_sink_matches_file),
		cmocka_unit_test(test_one_pixel),
		cmocka_unit_test(test_missing_directory),
		cmocka_unit_test(test_replace_existing),
		cmocka_unit_test(test_rename_failure_cleans_up),
		cmocka_unit_test(test_bad_arguments),
		cmocka_unit_test(test_png_size_limit),
		cmocka_unit_test(test_png_check),
		cmocka_unit_test(test_exr_check),
		cmocka_unit_test(test_writers_follow_checks),
		cmocka_unit_test(test_exr_scratch_by_chunk),
		cmocka_unit_test(test_errno_reasons),
		cmocka_unit_test(test_long_names),
		cmocka_unit_test(test_replace_keeps_mode),
		cmocka_unit_test(test_exr_compressions),
		cmocka_unit_test(test_exr_dwaa),
		cmocka_unit_test(test_exr_runs),
		cmocka_unit_test(test_exr_zip_widths),
		cmocka_unit_test(test_exr_repeated_chunks),
		cmocka_unit_test(test_writer_bands),
		cmocka_unit_test(test_png_pieces),
		cmocka_unit_test(test_writer_misuse),
	};
	return cmocka_run_group_tests_name("png_exr", tests, group_setup,
	                                   group_teardown);
}
