/* test_parse.c - the scene language: the lexer on its own, every accepted
 * construct (checked through the compiled scene's counts), and the exact
 * message and place of each error. */
#include <locale.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vecino.h"
#include "../lang/lex.h"

/* ---- helpers ------------------------------------------------------------- */

/* Parses text (of length len) and fails the test unless it succeeds;
 * fills *info. */
static void parse_ok_len(const char *text, size_t len, vc_info *info)
{
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	vc_status st = vc_scene_parse(s, text, len, "t.scn");
	if (st != VC_OK) {
		const vc_error *e = vc_scene_error(s);
		fail_msg("parse failed: %s:%d:%d: %s (status %d)\n  text: %.200s",
		         e->file, e->line, e->col, e->message, (int)st, text);
	}
	assert_int_equal(vc_scene_error(s)->status, VC_OK);
	assert_int_equal(vc_scene_info(s, info), VC_OK);
	vc_scene_destroy(s);
}

static void parse_ok(const char *text, vc_info *info)
{
	parse_ok_len(text, strlen(text), info);
}

/* Parses text expecting exactly this error. */
static void parse_err_len(const char *text, size_t len, vc_status status,
                          int line, int col, const char *message)
{
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	vc_status st = vc_scene_parse(s, text, len, "t.scn");
	const vc_error *e = vc_scene_error(s);
	if (st != status || e->status != status || e->line != line
	    || e->col != col || strcmp(e->message, message) != 0
	    || strcmp(e->file, "t.scn") != 0)
		fail_msg("text: %.200s\n  got      %d %s:%d:%d: %s\n"
		         "  expected %d t.scn:%d:%d: %s",
		         text, (int)st, e->file, e->line, e->col, e->message,
		         (int)status, line, col, message);
	vc_scene_destroy(s);
}

static void parse_err(const char *text, vc_status status, int line, int col,
                      const char *message)
{
	parse_err_len(text, strlen(text), status, line, col, message);
}

/* A malloc'ed string of n copies of piece followed by tail. */
static char *repeat(const char *head, const char *piece, size_t n,
                    const char *tail)
{
	size_t lh = strlen(head), lp = strlen(piece), lt = strlen(tail);
	char *s = malloc(lh + lp * n + lt + 1);
	assert_non_null(s);
	memcpy(s, head, lh);
	for (size_t i = 0; i < n; i++)
		memcpy(s + lh + i * lp, piece, lp);
	memcpy(s + lh + n * lp, tail, lt + 1);
	return s;
}

static const char bottle[] =
	"# a bottle\n"
	"image 640 480\n"
	"camera { eye 6 -9 5  target 0 0 2  up 0 0 1  fov 35 }\n"
	"light  { position 10 -10 12 }\n"
	"solid body = difference {\n"
	"  union {\n"
	"    cylinder { from 0 0 0  to 0 0 3  radius 1 }\n"
	"    cone     { from 0 0 3  to 0 0 4  radius 1 0.4 }\n"
	"  }\n"
	"  sphere { center 0 0 4  radius 0.3 }\n"
	"}\n"
	"object body { color 0.8 0.1 0.1  rotate 0 0 30 }\n";

/* ---- the lexer ------------------------------------------------------------ */

/* The byte classes (lex.c's table) against their definitions over ASCII,
 * for every byte and for values beyond one. */
static void test_lex_classes(void **state)
{
	(void)state;
	for (int c = -300; c < 600; c++) {
		int digit = c >= '0' && c <= '9';
		int alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
		            c == '_';
		int space = c == ' ' || c == '\t' || c == '\n' || c == '\r' ||
		            c == '\v' || c == '\f';
		if (!lex_is_digit(c) != !digit || !lex_is_alpha(c) != !alpha ||
		    !lex_is_alnum(c) != !(alpha || digit) ||
		    !lex_is_space(c) != !space)
			fail_msg("byte %d classed %d%d%d%d", c, lex_is_digit(c),
			         lex_is_alpha(c), lex_is_alnum(c), lex_is_space(c));
	}
}

static void test_lex_tokens(void **state)
{
	(void)state;
	static const char text[] =
		"image 640 480 # comment { }\n"
		"\tsphere{radius .5}=x_1 Sphere2\n"
		"#\n"
		"  -2.5e+7";
	static const struct { int kind; int line, col; const char *text; } want[] = {
		{ TK_IMAGE, 1, 1, "image" }, { TK_NUMBER, 1, 7, "640" },
		{ TK_NUMBER, 1, 11, "480" }, { TK_SPHERE, 2, 2, "sphere" },
		{ TK_LBRACE, 2, 8, "{" }, { TK_RADIUS, 2, 9, "radius" },
		{ TK_NUMBER, 2, 16, ".5" }, { TK_RBRACE, 2, 18, "}" },
		{ TK_EQUALS, 2, 19, "=" }, { TK_NAME, 2, 20, "x_1" },
		{ TK_NAME, 2, 24, "Sphere2" }, { TK_NUMBER, 4, 3, "-2.5e+7" },
		{ TK_EOF, 4, 10, "" },
	};
	lex_state ls;
	assert_int_equal(lex_init(&ls, text, strlen(text)), VC_OK);
	for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
		const lex_token *t = &ls.t;
		if (t->kind != want[i].kind || t->line != want[i].line
		    || t->col != want[i].col || t->len != strlen(want[i].text)
		    || memcmp(t->text, want[i].text, t->len) != 0)
			fail_msg("token %zu: kind %d at %d:%d '%.*s', expected "
			         "kind %d at %d:%d '%s'", i, t->kind, t->line, t->col,
			         (int)t->len, t->text, want[i].kind, want[i].line,
			         want[i].col, want[i].text);
		if (i < sizeof want / sizeof want[0] - 1)
			assert_int_equal(lex_next(&ls), VC_OK);
	}
	/* the end repeats */
	assert_int_equal(lex_next(&ls), VC_OK);
	assert_int_equal(ls.t.kind, TK_EOF);
	lex_free(&ls);
}

/* Numbers read as strtod reads them, bit for bit, across the shapes the
 * lexer's fast path takes (up to 16 digits, exponents near 22) and those
 * it leaves to strtod. */
static void test_lex_numbers_as_strtod(void **state)
{
	(void)state;
	uint64_t seed = 0xfeed5;
	for (int i = 0; i < 20000; i++) {
		char text[64];
		int n = 0, digits = 1 + (int)(18 * tu_rand(&seed));
		int point = (int)((digits + 2) * tu_rand(&seed)) - 1;
		if (tu_rand(&seed) < 0.3)
			text[n++] = tu_rand(&seed) < 0.5 ? '-' : '+';
		for (int d = 0; d < digits; d++) {
			if (d == point)
				text[n++] = '.';
			text[n++] = (char)('0' + (int)(10 * tu_rand(&seed)));
		}
		if (point == digits)
			text[n++] = '.';
		if (tu_rand(&seed) < 0.4)
			n += snprintf(text + n, sizeof text - (size_t)n, "e%d",
			              (int)(60 * tu_rand(&seed)) - 30);
		text[n] = '\0';
		lex_state ls;
		assert_int_equal(lex_init(&ls, text, (size_t)n), VC_OK);
		assert_int_equal(ls.t.kind, TK_NUMBER);
		double want = strtod(text, NULL);
		if (memcmp(&ls.t.num, &want, sizeof want) != 0)
			fail_msg("'%s' read as %.17g, strtod %.17g", text, ls.t.num,
			         want);
		lex_free(&ls);
	}
}

static void test_lex_numbers(void **state)
{
	(void)state;
	static const struct { const char *text; double value; } num[] = {
		{ "1", 1 }, { "-2", -2 }, { "+3", 3 }, { "1.5", 1.5 },
		{ ".5", 0.5 }, { "5.", 5 }, { "1e3", 1000 }, { "1E-3", 0.001 },
		{ "-2.5e+7", -2.5e7 }, { "-.25", -0.25 }, { "+5.E2", 500 },
		{ "007", 7 }, { "1e-400", 0 }, { "0.1", 0.1 },
		{ "1.7976931348623157e308", 1.7976931348623157e308 },
	};
	for (size_t i = 0; i < sizeof num / sizeof num[0]; i++) {
		lex_state ls;
		assert_int_equal(lex_init(&ls, num[i].text, strlen(num[i].text)),
		                 VC_OK);
		assert_int_equal(ls.t.kind, TK_NUMBER);
		assert_int_equal(ls.t.len, strlen(num[i].text));
		if (ls.t.num != num[i].value)
			fail_msg("'%s' read as %.17g", num[i].text, ls.t.num);
		assert_int_equal(lex_next(&ls), VC_OK);
		assert_int_equal(ls.t.kind, TK_EOF);
		lex_free(&ls);
	}
	/* Not numbers: the shape is checked before strtod sees the text. */
	static const struct { const char *text; vc_status st; const char *msg; } bad[] = {
		{ "1.2.3", VC_ERR_SYNTAX, "malformed number near '1.2.3'" },
		{ "3x", VC_ERR_SYNTAX, "malformed number near '3x'" },
		{ "1e", VC_ERR_SYNTAX, "malformed number near '1e'" },
		{ "1e+", VC_ERR_SYNTAX, "malformed number near '1e+'" },
		{ "0x10", VC_ERR_SYNTAX, "malformed number near '0x10'" },
		{ "1e999", VC_ERR_RANGE, "number out of range near '1e999'" },
		{ "-1e309", VC_ERR_RANGE, "number out of range near '-1e309'" },
		{ "-", VC_ERR_SYNTAX, "unexpected character '-'" },
		{ ".", VC_ERR_SYNTAX, "unexpected character '.'" },
		{ "+.e1", VC_ERR_SYNTAX, "unexpected character '+'" },
	};
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		lex_state ls;
		vc_status st = lex_init(&ls, bad[i].text, strlen(bad[i].text));
		if (st != bad[i].st || strcmp(ls.err_msg, bad[i].msg) != 0
		    || ls.err_line != 1 || ls.err_col != 1)
			fail_msg("'%s': status %d, %d:%d '%s'", bad[i].text, (int)st,
			         ls.err_line, ls.err_col, ls.err_msg);
		assert_int_equal(ls.t.kind, TK_EOF);
		/* the error sticks */
		assert_int_equal(lex_next(&ls), bad[i].st);
		lex_free(&ls);
	}
	/* nan and inf are names */
	lex_state ls;
	assert_int_equal(lex_init(&ls, "nan inf", 7), VC_OK);
	assert_int_equal(ls.t.kind, TK_NAME);
	assert_int_equal(lex_next(&ls), VC_OK);
	assert_int_equal(ls.t.kind, TK_NAME);
	lex_free(&ls);
	/* "1-2" is two numbers */
	assert_int_equal(lex_init(&ls, "1-2", 3), VC_OK);
	assert_true(ls.t.num == 1 && ls.t.len == 1);
	assert_int_equal(lex_next(&ls), VC_OK);
	assert_true(ls.t.num == -2 && ls.t.col == 2);
	lex_free(&ls);
	/* a number longer than the scratch buffer's first size */
	char *big = repeat("0.", "0", 300, "1");
	assert_int_equal(lex_init(&ls, big, strlen(big)), VC_OK);
	assert_near(ls.t.num, 1e-301, 1e-315);
	lex_free(&ls);
	free(big);
}

/* A host program may set a locale whose decimal point is ','; the
 * language keeps '.'.  Skipped where no such locale is installed. */
static void test_lex_locale(void **state)
{
	(void)state;
	static const char *const names[] = {
		"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8", "de_DE",
		"nl_NL.UTF-8",
	};
	const char *found = NULL;
	for (size_t i = 0; i < sizeof names / sizeof names[0] && !found; i++)
		if (setlocale(LC_NUMERIC, names[i]))
			found = names[i];
	if (!found || localeconv()->decimal_point[0] != ',') {
		setlocale(LC_NUMERIC, "C");
		skip();
	}
	lex_state ls;
	vc_status st = lex_init(&ls, "-2.5e+1 0.125", 13);
	double a = ls.t.num;
	if (st == VC_OK)
		st = lex_next(&ls);
	double b = ls.t.num;
	lex_free(&ls);
	setlocale(LC_NUMERIC, "C");
	assert_int_equal(st, VC_OK);
	assert_true(a == -25 && b == 0.125);
}

static void test_lex_lookahead(void **state)
{
	(void)state;
	lex_state ls;
	assert_int_equal(lex_init(&ls, "scale 2 }", 9), VC_OK);
	assert_int_equal(ls.t.kind, TK_SCALE);
	assert_int_equal(lex_lookahead(&ls), VC_OK);
	assert_int_equal(ls.ahead.kind, TK_NUMBER);
	assert_int_equal(ls.ahead.col, 7);
	assert_int_equal(lex_lookahead(&ls), VC_OK);   /* read once */
	assert_int_equal(ls.t.kind, TK_SCALE);
	assert_int_equal(lex_next(&ls), VC_OK);
	assert_int_equal(ls.t.kind, TK_NUMBER);
	assert_int_equal(lex_next(&ls), VC_OK);
	assert_int_equal(ls.t.kind, TK_RBRACE);
	assert_int_equal(ls.t.col, 9);
	assert_int_equal(lex_next(&ls), VC_OK);
	assert_int_equal(ls.t.kind, TK_EOF);
	lex_free(&ls);
}

static void test_lex_bytes_and_show(void **state)
{
	(void)state;
	lex_state ls;
	/* NUL inside a comment, control byte, non-ASCII byte */
	static const char nul[] = "x # a\0b";
	assert_int_equal(lex_init(&ls, nul, sizeof nul - 1), VC_OK);
	assert_int_equal(lex_next(&ls), VC_ERR_SYNTAX);
	assert_string_equal(ls.err_msg, "unexpected character '\\x00'");
	assert_int_equal(ls.err_col, 6);
	lex_free(&ls);
	assert_int_equal(lex_init(&ls, "\n \x7f", 3), VC_ERR_SYNTAX);
	assert_string_equal(ls.err_msg, "unexpected character '\\x7f'");
	assert_int_equal(ls.err_line, 2);
	assert_int_equal(ls.err_col, 2);
	lex_free(&ls);
	assert_int_equal(lex_init(&ls, "\xff", 1), VC_ERR_SYNTAX);
	assert_string_equal(ls.err_msg, "unexpected character '\\xff'");
	lex_free(&ls);
	/* UTF-8 in a comment is fine; CR is blank */
	static const char crlf[] = "# caf\xc3\xa9\r\n\r\nbox\r\n";
	assert_int_equal(lex_init(&ls, crlf, sizeof crlf - 1), VC_OK);
	assert_int_equal(ls.t.kind, TK_BOX);
	assert_int_equal(ls.t.line, 3);
	assert_int_equal(ls.t.col, 1);
	lex_free(&ls);
	/* the length is the end, not a NUL */
	assert_int_equal(lex_init(&ls, "box sphere", 3), VC_OK);
	assert_int_equal(lex_next(&ls), VC_OK);
	assert_int_equal(ls.t.kind, TK_EOF);
	lex_free(&ls);

	char buf[LEX_SHOW_MAX + 3];
	lex_token t = { TK_EOF, "", 0, 1, 1, 0 };
	assert_string_equal(lex_show(&t, buf, sizeof buf), "<eof>");
	t.kind = TK_NAME;
	t.text = "abcdefghijklmnopqrstuvwxyz0123456789";
	t.len = 32;
	assert_string_equal(lex_show(&t, buf, sizeof buf),
	                    "'abcdefghijklmnopqrstuvwxyz012345'");
	t.len = 33;
	assert_string_equal(lex_show(&t, buf, sizeof buf),
	                    "'abcdefghijklmnopqrstuvwxyz012...'");
	assert_string_equal(lex_reserved_word(TK_AMBIENT), "ambient");
	assert_string_equal(lex_reserved_word(TK_UP), "up");
	assert_null(lex_reserved_word(TK_NAME));
	/* every reserved word lexes as itself */
	for (int k = LEX_FIRST_RESERVED; k <= LEX_LAST_RESERVED; k++) {
		const char *w = lex_reserved_word(k);
		assert_int_equal(lex_init(&ls, w, strlen(w)), VC_OK);
		assert_int_equal(ls.t.kind, k);
		lex_free(&ls);
	}
	/* and their prefixes, extensions and neighbours are names */
	static const char *const names[] = {
		"a", "ab", "absorptio", "absorptions", "boxes", "c", "cam",
		"cylinders", "maxdepth", "max_", "mi", "o", "of", "offsets",
		"s", "sphere_", "spheres", "t", "tt", "u", "upx", "v", "zeta",
		"Sphere", "_sphere", "g", "h", "j", "k", "q", "w", "x", "y",
	};
	for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
		assert_int_equal(lex_init(&ls, names[i], strlen(names[i])), VC_OK);
		assert_int_equal(ls.t.kind, TK_NAME);
		lex_free(&ls);
	}
}

/* ---- accepted scenes -------------------------------------------------- */

static void test_bottle(void **state)
{
	(void)state;
	vc_info in;
	parse_ok(bottle, &in);
	assert_int_equal(in.primitives, 3);
	assert_int_equal(in.spheres, 1);
	assert_int_equal(in.cylinders, 1);
	assert_int_equal(in.cones, 1);
	assert_int_equal(in.planes, 4);
	assert_int_equal(in.surfaces, 7);
	assert_int_equal(in.csg_nodes, 2);
	assert_int_equal(in.objects, 1);
	assert_int_equal(in.lights, 1);
	assert_int_equal(in.materials, 1);
	assert_int_equal(in.width, 640);
	assert_int_equal(in.height, 480);
	assert_near(in.eye[0], 6, 0);
	assert_near(in.eye[1], -9, 0);
	assert_near(in.eye[2], 5, 0);
	assert_near(in.target[2], 2, 0);
	assert_near(in.up[2], 1, 0);
	assert_near(in.fov, 35, 0);
}

static void test_primitive_counts(void **state)
{
	(void)state;
	vc_info in;
	parse_ok("object sphere {}", &in);
	assert_int_equal(in.primitives, 1);
	assert_int_equal(in.spheres, 1);
	assert_int_equal(in.surfaces, 1);
	assert_int_equal(in.csg_nodes, 0);
	parse_ok("object cylinder {}", &in);
	assert_int_equal(in.cylinders, 1);
	assert_int_equal(in.planes, 2);
	assert_int_equal(in.surfaces, 3);
	parse_ok("object cone {}", &in);      /* radius 1 0: an apex */
	assert_int_equal(in.cones, 1);
	assert_int_equal(in.planes, 2);
	assert_int_equal(in.surfaces, 3);
	parse_ok("object cone { radius 0 2 }", &in);
	assert_int_equal(in.cones, 1);
	assert_int_equal(in.planes, 2);
	parse_ok("object box {}", &in);
	assert_int_equal(in.planes, 6);
	assert_int_equal(in.surfaces, 6);
	parse_ok("object plane {}", &in);
	assert_int_equal(in.planes, 1);
	assert_int_equal(in.surfaces, 1);
	parse_ok("object union { sphere {} cylinder {} cone {} box {} plane {} }",
	         &in);
	assert_int_equal(in.primitives, 5);
	assert_int_equal(in.spheres, 1);
	assert_int_equal(in.cylinders, 1);
	assert_int_equal(in.cones, 1);
	assert_int_equal(in.planes, 2 + 2 + 6 + 1);
	assert_int_equal(in.csg_nodes, 4);
	assert_int_equal(in.objects, 1);
	parse_ok("object intersection { sphere {} box {} }\n"
	         "object difference { box {} sphere {} sphere { radius .5 } }",
	         &in);
	assert_int_equal(in.primitives, 5);
	assert_int_equal(in.objects, 2);
	assert_int_equal(in.csg_nodes, 3);
	/* one child is allowed */
	parse_ok("object union { sphere {} }", &in);
	assert_int_equal(in.primitives, 1);
}

static void test_defaults(void **state)
{
	(void)state;
	vc_info in;
	parse_ok("object sphere {}", &in);
	assert_int_equal(in.width, 640);
	assert_int_equal(in.height, 480);
	assert_int_equal(in.lights, 0);     /* the renderer lights from the eye */
	assert_int_equal(in.materials, 0);
	assert_near(in.fov, 40, 0);
	assert_near(in.up[2], 1, 0);
	assert_near(in.center[0], 0, 1e-12);
	assert_near(in.radius, 1, 1e-9);
	/* the default framing looks along (-1, 1.5, -1) at the bounds */
	double d[3] = { in.eye[0] - in.target[0], in.eye[1] - in.target[1],
	                in.eye[2] - in.target[2] };
	assert_near(d[1] / d[0], -1.5, 1e-9);
	assert_near(d[2] / d[0], 1, 1e-9);
	/* the camera block's defaults: up 0 0 1, fov 40 */
	parse_ok("camera { target 0 0 0 eye 0 -5 0 }\nobject sphere {}", &in);
	assert_near(in.eye[1], -5, 0);
	assert_near(in.up[0], 0, 0);
	assert_near(in.up[2], 1, 0);
	assert_near(in.fov, 40, 0);
	/* primitive defaults, seen through the envelope */
	parse_ok("object box {}", &in);
	assert_near(in.center[0], 0.5, 1e-12);
	assert_near(in.center[1], 0.5, 1e-12);
	assert_near(in.center[2], 0.5, 1e-12);
	assert_near(in.radius, sqrt(0.75), 1e-9);
	parse_ok("object sphere { center 1 2 3 }", &in);
	assert_near(in.radius, 1, 1e-9);
	parse_ok("object sphere { radius 2.5 }", &in);
	assert_near(in.center[2], 0, 1e-12);
	assert_near(in.radius, 2.5, 1e-9);
	/* a light's colour is optional, lights repeat */
	parse_ok("light { position 1 2 3 }\nlight { color .5 .5 .5 position 0 0 9 }\n"
	         "object sphere {}", &in);
	assert_int_equal(in.lights, 2);
}

static void test_number_forms(void **state)
{
	(void)state;
	vc_info in;
	parse_ok("camera { eye 1 -2 +3  target .5 5. 1e3  up 1E-3 -2.5e+7 0"
	         "  fov 1.5 }\nobject sphere {}", &in);
	assert_true(in.eye[0] == 1 && in.eye[1] == -2 && in.eye[2] == 3);
	assert_true(in.target[0] == 0.5 && in.target[1] == 5
	            && in.target[2] == 1000);
	assert_true(in.up[0] == 0.001 && in.up[1] == -2.5e7 && in.up[2] == 0);
	assert_true(in.fov == 1.5);
	parse_ok("image 1e3 25.0\nobject sphere {}", &in);
	assert_int_equal(in.width, 1000);
	assert_int_equal(in.height, 25);
	parse_ok("image 32768 32768\nobject sphere {}", &in);  /* 2^30 exactly */
	assert_int_equal(in.width, 32768);
}

static void test_comments_and_layout(void **state)
{
	(void)state;
	vc_info in;
	parse_ok("# leading comment\n"
	         "object#no space needed\n"
	         "sphere{radius 2}#trailing\n"
	         "\t\t\r\n"
	         "object\tbox\n{\n}\n"
	         "# last line without a newline", &in);
	assert_int_equal(in.objects, 2);
	assert_int_equal(in.primitives, 2);
	/* a scene may end at a closing brace with no newline */
	parse_ok("solid a=sphere{}object a", &in);
	assert_int_equal(in.objects, 1);
}

static void test_settings(void **state)
{
	(void)state;
	vc_info in;
	parse_ok("object sphere {}\n"          /* any order */
	         "background 0 0 0\n"
	         "ambient 0.25\n"
	         "shadows\n"
	         "image 320 200\n", &in);
	assert_int_equal(in.width, 320);
	assert_int_equal(in.height, 200);
	parse_ok("shadows on object sphere {}", &in);
	parse_ok("shadows off object sphere {}", &in);
	parse_ok("material glass { color 0.9 1 0.9  ambient 0.5 diffuse 0.2 }\n"
	         "material plain {}\n"
	         "object sphere { material glass }\n"
	         "object box { material plain }\n"
	         "object box { min 2 2 2 max 3 3 3 } { material glass }", &in);
	assert_int_equal(in.materials, 2);
	assert_int_equal(in.objects, 3);
}

static void test_transforms(void **state)
{
	(void)state;
	vc_info in;
	/* in the order written, after the geometry */
	parse_ok("object sphere { radius 1 translate 5 0 0 scale 2 }", &in);
	assert_near(in.center[0], 10, 1e-12);
	assert_near(in.radius, 2, 1e-9);
	parse_ok("object sphere { scale 2 translate 5 0 0 radius 1 }", &in);
	assert_near(in.center[0], 5, 1e-12);
	assert_near(in.radius, 2, 1e-9);
	parse_ok("object sphere { center 1 0 0 rotate 0 0 90 }", &in);
	assert_near(in.center[0], 0, 1e-12);
	assert_near(in.center[1], 1, 1e-12);
	/* x first, then z: (0,1,0) -> (0,0,1) -> (0,0,1) */
	parse_ok("object sphere { center 0 1 0 rotate 90 0 90 }", &in);
	assert_near(in.center[0], 0, 1e-12);
	assert_near(in.center[1], 0, 1e-12);
	assert_near(in.center[2], 1, 1e-12);
	/* z first would be (0,1,0) -> (-1,0,0) -> (-1,0,0) with x after */
	parse_ok("object sphere { center 0 1 0 rotate 0 0 90 rotate 90 0 0 }", &in);
	assert_near(in.center[0], -1, 1e-12);
	/* scale x y z */
	parse_ok("object sphere { center 1 1 1 scale 1 2 3 }", &in);
	assert_near(in.center[1], 2, 1e-12);
	assert_near(in.center[2], 3, 1e-12);
	/* items of a CSG block apply to the whole, wherever they stand */
	parse_ok("object union { translate 1 0 0 sphere {} "
	         "sphere { center 2 0 0 } scale 2 }", &in);
	assert_near(in.center[0], 4, 1e-9);
	assert_near(in.radius, 4, 1e-9);
	/* object items move the solid too */
	parse_ok("solid s = sphere { center 1 0 0 }\n"
	         "object s { translate 0 3 0 color 1 1 1 }", &in);
	assert_near(in.center[0], 1, 1e-12);
	assert_near(in.center[1], 3, 1e-12);
	assert_int_equal(in.materials, 1);
}

static void test_solids_by_name(void **state)
{
	(void)state;
	vc_info in;
	parse_ok("solid a = sphere {}\n"
	         "solid b = union { a a { translate 3 0 0 } }\n"
	         "solid c = b { color 1 0 0 }\n"
	         "object c\n"
	         "object b { translate 0 10 0 }\n"
	         "object a", &in);
	/* a solid is expanded at each use */
	assert_int_equal(in.objects, 3);
	assert_int_equal(in.primitives, 5);
	assert_int_equal(in.spheres, 5);
	assert_int_equal(in.csg_nodes, 2);
	assert_int_equal(in.materials, 1);
	/* names are case-sensitive and may contain digits and '_' */
	parse_ok("solid A = box {} solid a_2 = box {} object A object a_2", &in);
	assert_int_equal(in.objects, 2);
}

static void test_paint_and_materials(void **state)
{
	(void)state;
	vc_info in;
	parse_ok("material red { color 1 0 0 }\n"
	         "object union {\n"
	         "  sphere { color 0 1 0 }\n"
	         "  box { material red }\n"
	         "  color 0 0 1\n"
	         "}", &in);
	assert_int_equal(in.materials, 3);  /* red + two bare colours */
	assert_int_equal(in.primitives, 2);
}

static void test_deep_chain(void **state)
{
	(void)state;
	/* 10,000 nested differences parse and compile */
	char *text = repeat("object ", "difference { ", 10000, "");
	char *full = repeat(text, "", 0, "sphere {}");
	free(text);
	text = repeat(full, " sphere {} }", 10000, "");
	free(full);
	vc_info in;
	parse_ok(text, &in);
	assert_int_equal(in.primitives, 10001);
	assert_int_equal(in.csg_nodes, 10000);
	free(text);
}

static void test_depth_limit(void **state)
{
	(void)state;
	/* 100,000 unions: rejected at the 20,001st, with no stack overflow */
	char *text = repeat("object ", "union { ", 100000, "sphere {}");
	parse_err(text, VC_ERR_LIMIT, 1, 7 + 8 * 20000 + 1,
	          "nesting too deep (limit 20000)");
	free(text);
	/* 20,000 levels are allowed (the sphere is the 20,000th) */
	char *head = repeat("object ", "union { ", 19999, "sphere {}");
	text = repeat(head, " }", 19999, "");
	vc_info in;
	parse_ok(text, &in);
	assert_int_equal(in.primitives, 1);
	free(text);
	text = repeat(head, " }", 19998, "");
	parse_err(text, VC_ERR_SYNTAX, 1, (int)strlen(text) + 1,
	          "'}' expected near <eof>");
	free(text);
	free(head);
	head = repeat("object ", "union { ", 20000, "sphere {}");
	parse_err(head, VC_ERR_LIMIT, 1, 7 + 8 * 20000 + 1,
	          "nesting too deep (limit 20000)");
	free(head);
}

/* Solids made of shared solids count once per use: n doublings stand for
 * 2^n primitives, refused before compiling beyond VC_MAX_PRIMITIVES (the
 * count saturates, so 2^62 is no overflow). */
static void test_expansion_limit(void **state)
{
	(void)state;
	static const char msg[] = "scene too large: more than 1048576 primitives "
	                          "once shared solids are expanded";
	static const int doublings[] = { 21, 40, 62 };
	for (size_t k = 0; k < sizeof doublings / sizeof doublings[0]; k++) {
		char *text = malloc(64 * 70);
		assert_non_null(text);
		size_t n = (size_t)sprintf(text, "solid a0 = sphere {}\n");
		for (int i = 1; i <= doublings[k]; i++)
			n += (size_t)sprintf(text + n, "solid a%d = union { a%d a%d "
			                     "{ translate 1 0 0 } }\n", i, i - 1, i - 1);
		sprintf(text + n, "object a%d\n", doublings[k]);
		parse_err(text, VC_ERR_LIMIT, 0, 0, msg);
		free(text);
	}
	/* objects of 2^19, 2^19 and 1 primitives: one more than the limit,
	 * counted over the objects */
	vc_scene *s = vc_scene_new();
	assert_non_null(s);
	double c[3] = { 0, 0, 0 };
	vc_solid a;
	assert_int_equal(vc_sphere(s, c, 1, &a), VC_OK);
	for (int i = 0; i < 19; i++)
		assert_int_equal(vc_csg(s, VC_UNION, a, a, &a), VC_OK);
	assert_int_equal(vc_object(s, a, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_object(s, a, VC_NO_MATERIAL), VC_OK);
	vc_solid one;
	assert_int_equal(vc_sphere(s, c, 2, &one), VC_OK);
	assert_int_equal(vc_object(s, one, VC_NO_MATERIAL), VC_OK);
	assert_int_equal(vc_scene_compile(s), VC_ERR_LIMIT);
	assert_string_equal(vc_scene_error(s)->message, msg);
	vc_scene_destroy(s);
}

/* ---- errors -------------------------------------------------------------- */

typedef struct err_case {
	const char *text;
	vc_status status;
	int line, col;
	const char *message;
} err_case;

static const err_case err_cases[] = {
	/* statements */
	{ "foo", VC_ERR_SYNTAX, 1, 1, "unexpected 'foo'" },
	{ "object sphere {}\n42", VC_ERR_SYNTAX, 2, 1, "unexpected '42'" },
	{ "object sphere { } }", VC_ERR_SYNTAX, 1, 19, "unexpected '}'" },
	{ "sphere {}", VC_ERR_SYNTAX, 1, 1, "unexpected 'sphere'" },
	{ "", VC_ERR_SYNTAX, 1, 1, "scene has no objects" },
	{ "image 10 10\n", VC_ERR_SYNTAX, 2, 1, "scene has no objects" },
	{ "# nothing", VC_ERR_SYNTAX, 1, 10, "scene has no objects" },
	{ "object", VC_ERR_SYNTAX, 1, 7, "solid expected near <eof>" },
	{ "object radius", VC_ERR_SYNTAX, 1, 8, "solid expected near 'radius'" },
	{ "object sphere radius 1", VC_ERR_SYNTAX, 1, 15,
	  "'{' expected near 'radius'" },
	{ "camera eye", VC_ERR_SYNTAX, 1, 8, "'{' expected near 'eye'" },
	{ "solid sphere = sphere {}", VC_ERR_SYNTAX, 1, 7,
	  "name expected near 'sphere'" },
	{ "solid a sphere {}", VC_ERR_SYNTAX, 1, 9, "'=' expected near 'sphere'" },
	{ "solid a = 5", VC_ERR_SYNTAX, 1, 11, "solid expected near '5'" },
	{ "image 640 480\nimage 640 480", VC_ERR_SYNTAX, 2, 1,
	  "duplicate 'image' (first given at line 1)" },
	{ "shadows on\n\nshadows off", VC_ERR_SYNTAX, 3, 1,
	  "duplicate 'shadows' (first given at line 1)" },
	{ "camera { eye 0 0 0 target 1 0 0 }\ncamera {}", VC_ERR_SYNTAX, 2, 1,
	  "duplicate 'camera' (first given at line 1)" },
	{ "image 640\nobject sphere {}", VC_ERR_SYNTAX, 2, 1,
	  "number expected near 'object'" },
	/* names */
	{ "object foo", VC_ERR_SYNTAX, 1, 8, "undefined solid 'foo'" },
	{ "solid a = sphere {}\nsolid a = box {}\nobject a", VC_ERR_SYNTAX, 2, 7,
	  "duplicate solid 'a' (first defined at line 1)" },
	{ "solid a = union { a }\nobject a", VC_ERR_SYNTAX, 1, 19,
	  "undefined solid 'a'" },
	{ "object union { sphere {} b }", VC_ERR_SYNTAX, 1, 26,
	  "undefined solid 'b'" },
	{ "object aaaaaaaaaabbbbbbbbbbccccccccccdddddddddd", VC_ERR_SYNTAX, 1, 8,
	  "undefined solid 'aaaaaaaaaabbbbbbbbbbccccccccc...'" },
	{ "object sphere { material m }", VC_ERR_SYNTAX, 1, 26,
	  "undefined material 'm'" },
	{ "object sphere { material 1 }", VC_ERR_SYNTAX, 1, 26,
	  "name expected near '1'" },
	{ "material m {}\nmaterial m {}", VC_ERR_SYNTAX, 2, 10,
	  "duplicate material 'm' (first defined at line 1)" },
	{ "material {}", VC_ERR_SYNTAX, 1, 10, "name expected near '{'" },
	/* blocks */
	{ "object sphere { radius 1 radius 2 }", VC_ERR_SYNTAX, 1, 26,
	  "duplicate 'radius'" },
	{ "object sphere { foo 1 }", VC_ERR_SYNTAX, 1, 17,
	  "unexpected 'foo' in sphere" },
	{ "object cylinder { center 0 0 0 }", VC_ERR_SYNTAX, 1, 19,
	  "unexpected 'center' in cylinder" },
	{ "object union { radius 1 }", VC_ERR_SYNTAX, 1, 16,
	  "unexpected 'radius' in union" },
	{ "camera { eye 1 0 0 target 0 0 0 zoom 2 }", VC_ERR_SYNTAX, 1, 33,
	  "unexpected 'zoom' in camera" },
	{ "light { position 1 1 1 translate 1 1 1 }", VC_ERR_SYNTAX, 1, 24,
	  "unexpected 'translate' in light" },
	{ "material m { radius 1 }", VC_ERR_SYNTAX, 1, 14,
	  "unexpected 'radius' in material" },
	{ "object sphere {} { radius 1 }", VC_ERR_SYNTAX, 1, 20,
	  "unexpected 'radius' in object" },
	{ "solid a = sphere {}\nobject union { a { radius 1 } }", VC_ERR_SYNTAX,
	  2, 20, "unexpected 'radius' in 'a'" },
	{ "object sphere { radius 1 2 }", VC_ERR_SYNTAX, 1, 26,
	  "'}' expected near '2'" },
	{ "object sphere { = }", VC_ERR_SYNTAX, 1, 17, "'}' expected near '='" },
	{ "object sphere {", VC_ERR_SYNTAX, 1, 16, "'}' expected near <eof>" },
	{ "object union {\n  sphere {}\n", VC_ERR_SYNTAX, 3, 1,
	  "'}' expected (to close '{' at line 1 col 14) near <eof>" },
	{ "solid a =\n\n    union {\n  sphere {}\nobject a", VC_ERR_SYNTAX, 5, 1,
	  "'}' expected (to close '{' at line 3 col 11) near 'object'" },
	{ "object sphere { translate 1 2 }", VC_ERR_SYNTAX, 1, 31,
	  "number expected near '}'" },
	{ "object cone { radius 1 }", VC_ERR_SYNTAX, 1, 24,
	  "number expected near '}'" },
	{ "object sphere { scale 1 2 }", VC_ERR_SYNTAX, 1, 27,
	  "number expected near '}'" },
	{ "object sphere { radius nan }", VC_ERR_SYNTAX, 1, 24,
	  "number expected near 'nan'" },
	{ "object sphere { radius inf }", VC_ERR_SYNTAX, 1, 24,
	  "number expected near 'inf'" },
	{ "object sphere { color 1 0 0 color 0 1 0 }", VC_ERR_SYNTAX, 1, 29,
	  "duplicate 'color'" },
	{ "material m {}\nobject sphere { color 1 0 0 material m }",
	  VC_ERR_SYNTAX, 2, 29, "'material' conflicts with 'color'" },
	{ "object sphere {} { color 1 0 0 color 1 0 0 }", VC_ERR_SYNTAX, 1, 32,
	  "duplicate 'color'" },
	{ "object union {}", VC_ERR_SYNTAX, 1, 8,
	  "'union' needs at least one solid" },
	{ "object difference { translate 1 0 0 }", VC_ERR_SYNTAX, 1, 8,
	  "'difference' needs at least one solid" },
	{ "camera { target 0 0 0 }\nobject sphere {}", VC_ERR_SYNTAX, 1, 8,
	  "camera needs 'eye'" },
	{ "camera\n{ eye 0 0 0 }", VC_ERR_SYNTAX, 2, 1, "camera needs 'target'" },
	{ "light { color 1 1 1 }", VC_ERR_SYNTAX, 1, 7, "light needs 'position'" },
	/* lexical */
	{ "object sphere { radius @ }", VC_ERR_SYNTAX, 1, 24,
	  "unexpected character '@'" },
	{ "object sphere { radius - 1 }", VC_ERR_SYNTAX, 1, 24,
	  "unexpected character '-'" },
	{ "object sphere {}\n\x01", VC_ERR_SYNTAX, 2, 1,
	  "unexpected character '\\x01'" },
	{ "object sphere { radius \xc3\xa9 }", VC_ERR_SYNTAX, 1, 24,
	  "unexpected character '\\xc3'" },
	{ "object sphere { radius 1.2.3 }", VC_ERR_SYNTAX, 1, 24,
	  "malformed number near '1.2.3'" },
	{ "object sphere { radius 3x }", VC_ERR_SYNTAX, 1, 24,
	  "malformed number near '3x'" },
	{ "object sphere { radius 1e999 }", VC_ERR_RANGE, 1, 24,
	  "number out of range near '1e999'" },
	{ "object sphere { radius 1 }\nobject sphere { radius \t1e }",
	  VC_ERR_SYNTAX, 2, 25, "malformed number near '1e'" },
	/* values, at the keyword of their construct */
	{ "object sphere { radius 0 }", VC_ERR_RANGE, 1, 8,
	  "sphere: radius must be > 0" },
	{ "object\tsphere {\tradius\t-1 }", VC_ERR_RANGE, 1, 8,
	  "sphere: radius must be > 0" },
	{ "object cylinder { radius 0 }", VC_ERR_RANGE, 1, 8,
	  "cylinder: radius must be > 0" },
	{ "object cylinder { from 1 1 1 to 1 1 1 }", VC_ERR_RANGE, 1, 8,
	  "cylinder: 'from' and 'to' are the same point" },
	{ "object cone { radius 0 0 }", VC_ERR_RANGE, 1, 8,
	  "cone: radii must be >= 0 and not both 0" },
	{ "object union {\n  cone { radius -1 1 } }", VC_ERR_RANGE, 2, 3,
	  "cone: radii must be >= 0 and not both 0" },
	{ "object cone { to 0 0 0 }", VC_ERR_RANGE, 1, 8,
	  "cone: 'from' and 'to' are the same point" },
	{ "object box { min 0 0 0 max 1 0 1 }", VC_ERR_RANGE, 1, 8,
	  "box: 'min' must be below 'max' on every axis" },
	{ "object plane { normal 0 0 0 }", VC_ERR_RANGE, 1, 8,
	  "plane: normal must be non-zero" },
	{ "object sphere { scale 0 }", VC_ERR_RANGE, 1, 17,
	  "scale: factors must be non-zero" },
	{ "object sphere {} { translate 1 1 1 scale 1 0 1 }", VC_ERR_RANGE, 1, 36,
	  "scale: factors must be non-zero" },
	{ "object sphere { color -1 0 0 }", VC_ERR_RANGE, 1, 17,
	  "color: components must be >= 0" },
	{ "image 0 10\nobject sphere {}", VC_ERR_RANGE, 1, 1,
	  "image: width and height must be positive integers" },
	{ "image 640 1.5\nobject sphere {}", VC_ERR_RANGE, 1, 1,
	  "image: width and height must be positive integers" },
	{ "object sphere {}\nimage 65536 65536", VC_ERR_LIMIT, 2, 1,
	  "image too large" },
	{ "image 32768 32769", VC_ERR_LIMIT, 1, 1, "image too large" },
	{ "image 1e300 1", VC_ERR_LIMIT, 1, 1, "image too large" },
	{ "camera { eye 1 0 0 target 0 0 0 fov 180 }", VC_ERR_RANGE, 1, 1,
	  "camera: fov must be between 0 and 180 degrees" },
	{ "  camera { eye 1 0 0 target 0 0 0 fov 0 }", VC_ERR_RANGE, 1, 3,
	  "camera: fov must be between 0 and 180 degrees" },
	{ "camera { eye 1 0 0 target 1 0 0 }", VC_ERR_RANGE, 1, 1,
	  "camera: eye and target are the same point" },
	{ "camera { eye 1 0 0 target 0 0 0 up 0 0 0 }", VC_ERR_RANGE, 1, 1,
	  "camera: up must be non-zero" },
	/* checked by the builder, placed by the parser */
	{ "camera { eye 1 0 0 target 0 0 0 up 2 0 0 }", VC_ERR_RANGE, 1, 1,
	  "camera: up is parallel to the view direction" },
	{ "\nambient -1\nobject sphere {}", VC_ERR_RANGE, 2, 1,
	  "ambient must be finite and >= 0" },
	{ "background 1 -1 1", VC_ERR_RANGE, 1, 1,
	  "background: color must be finite and >= 0" },
	{ "light { position 0 0 0 color 0 0 -1 }", VC_ERR_RANGE, 1, 1,
	  "light: color must be >= 0" },
	{ "material m { diffuse -1 }", VC_ERR_RANGE, 1, 1,
	  "material: values must be >= 0" },
};

static void test_errors(void **state)
{
	(void)state;
	for (size_t i = 0; i < sizeof err_cases / sizeof err_cases[0]; i++) {
		const err_case *c = &err_cases[i];
		parse_err(c->text, c->status, c->line, c->col, c->message);
	}
}

static void test_error_bytes(void **state)
{
	(void)state;
	/* a NUL byte is an error, not the end of the text */
	static const char nul[] = "object sphere {}\0object box {}";
	parse_err_len(nul, sizeof nul - 1, VC_ERR_SYNTAX, 1, 17,
	              "unexpected character '\\x00'");
	static const char nulc[] = "object sphere {} # \0";
	parse_err_len(nulc, sizeof nulc - 1, VC_ERR_SYNTAX, 1, 20,
	              "unexpected character '\\x00'");
	/* the length bounds the text */
	vc_info in;
	parse_ok_len("object sphere {} garbage", 16, &in);
	assert_int_equal(in.objects, 1);
}

static void test_names_and_files(void **state)
{
	(void)state;
	vc_scene *s = vc_scene_new();
	assert_int_equal(vc_scene_parse(s, "oops", 4, NULL), VC_ERR_SYNTAX);
	assert_string_equal(vc_scene_error(s)->file, "<string>");
	vc_scene_destroy(s);

	s = vc_scene_new();
	assert_int_equal(vc_scene_parse(s, "oops", 4, "<stdin>"), VC_ERR_SYNTAX);
	assert_string_equal(vc_scene_error(s)->file, "<stdin>");
	assert_string_equal(vc_scene_error(s)->message, "unexpected 'oops'");
	vc_scene_destroy(s);

	/* vc_scene_parse_file reads the whole stream */
	FILE *f = tmpfile();
	assert_non_null(f);
	fputs(bottle, f);
	for (int i = 0; i < 5000; i++)       /* beyond the first buffer */
		fputs("# padding padding padding padding padding\n", f);
	fputs("object box { material nope }\n", f);
	rewind(f);
	s = vc_scene_new();
	assert_int_equal(vc_scene_parse_file(s, f, "bottle.scn"), VC_ERR_SYNTAX);
	const vc_error *e = vc_scene_error(s);
	assert_string_equal(e->file, "bottle.scn");
	assert_int_equal(e->line, 12 + 5000 + 1);
	assert_int_equal(e->col, 23);
	assert_string_equal(e->message, "undefined material 'nope'");
	vc_scene_destroy(s);
	fclose(f);

	f = tmpfile();
	assert_non_null(f);
	fputs(bottle, f);
	rewind(f);
	s = vc_scene_new();
	assert_int_equal(vc_scene_parse_file(s, f, "bottle.scn"), VC_OK);
	assert_string_equal(vc_scene_error(s)->message, "");
	vc_info in;
	assert_int_equal(vc_scene_info(s, &in), VC_OK);
	assert_int_equal(in.primitives, 3);
	vc_scene_destroy(s);
	fclose(f);

	/* an empty stream is a scene without objects */
	f = tmpfile();
	s = vc_scene_new();
	assert_int_equal(vc_scene_parse_file(s, f, NULL), VC_ERR_SYNTAX);
	e = vc_scene_error(s);
	assert_string_equal(e->message, "scene has no objects");
	assert_string_equal(e->file, "<string>");
	vc_scene_destroy(s);
	fclose(f);

	/* a stream that is not readable */
	FILE *w = fopen("/dev/null", "w");
	assert_non_null(w);
	s = vc_scene_new();
	assert_int_equal(vc_scene_parse_file(s, w, "w"), VC_ERR_IO);
	assert_int_equal(vc_scene_error(s)->line, 0);
	vc_scene_destroy(s);
	fclose(w);

	/* misuse */
	s = vc_scene_new();
	assert_int_equal(vc_scene_parse(NULL, "x", 1, NULL), VC_ERR_MISUSE);
	assert_int_equal(vc_scene_parse(s, NULL, 3, NULL), VC_ERR_MISUSE);
	assert_int_equal(vc_scene_parse_file(s, NULL, NULL), VC_ERR_MISUSE);
	vc_scene_destroy(s);
}

static void test_input_limit(void **state)
{
	(void)state;
	const size_t limit = (size_t)256 << 20;
	/* the text is not read when it is too long */
	char *big = calloc(limit + 1, 1);
	assert_non_null(big);
	vc_scene *s = vc_scene_new();
	assert_int_equal(vc_scene_parse(s, big, limit + 1, "big"), VC_ERR_LIMIT);
	assert_string_equal(vc_scene_error(s)->message, "input too large");
	vc_scene_destroy(s);
	free(big);
	/* an endless stream stops one byte after the limit */
	FILE *f = fopen("/dev/zero", "rb");
	if (!f)
		skip();
	s = vc_scene_new();
	assert_int_equal(vc_scene_parse_file(s, f, "zero"), VC_ERR_LIMIT);
	assert_string_equal(vc_scene_error(s)->message, "input too large");
	assert_string_equal(vc_scene_error(s)->file, "zero");
	vc_scene_destroy(s);
	fclose(f);
}

/* An allocator that fails from the n-th call on (counting from 0). */
typedef struct failing {
	long calls, fail_at;
} failing;

static void *failing_alloc(void *ud, void *ptr, size_t osize, size_t nsize)
{
	failing *f = ud;
	(void)osize;
	if (nsize == 0) {
		free(ptr);
		return NULL;
	}
	if (f->calls++ >= f->fail_at)
		return NULL;
	return realloc(ptr, nsize);
}

static void test_out_of_memory(void **state)
{
	(void)state;
	for (long n = 1;; n++) {
		failing f = { 0, n };
		vc_scene *s = vc_scene_new_with_allocator(failing_alloc, &f);
		if (!s)
			continue;
		vc_status st = vc_scene_parse(s, bottle, strlen(bottle), "b");
		if (st == VC_OK) {
			assert_true(n > 5);
			vc_scene_destroy(s);
			break;
		}
		assert_int_equal(st, VC_ERR_NOMEM);
		assert_int_equal(vc_scene_error(s)->status, VC_ERR_NOMEM);
		assert_true(vc_scene_error(s)->message[0] != '\0');
		vc_scene_destroy(s);
		assert_true(n < 100000);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_lex_classes),
		cmocka_unit_test(test_lex_tokens),
		cmocka_unit_test(test_lex_numbers),
		cmocka_unit_test(test_lex_numbers_as_strtod),
		cmocka_unit_test(test_lex_locale),
		cmocka_unit_test(test_lex_lookahead),
		cmocka_unit_test(test_lex_bytes_and_show),
		cmocka_unit_test(test_bottle),
		cmocka_unit_test(test_primitive_counts),
		cmocka_unit_test(test_defaults),
		cmocka_unit_test(test_number_forms),
		cmocka_unit_test(test_comments_and_layout),
		cmocka_unit_test(test_settings),
		cmocka_unit_test(test_transforms),
		cmocka_unit_test(test_solids_by_name),
		cmocka_unit_test(test_paint_and_materials),
		cmocka_unit_test(test_deep_chain),
		cmocka_unit_test(test_depth_limit),
		cmocka_unit_test(test_expansion_limit),
		cmocka_unit_test(test_errors),
		cmocka_unit_test(test_error_bytes),
		cmocka_unit_test(test_names_and_files),
		cmocka_unit_test(test_input_limit),
		cmocka_unit_test(test_out_of_memory),
	};
	return cmocka_run_group_tests(tests, 0, 0);
}
