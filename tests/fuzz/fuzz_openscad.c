/*
 * fuzz_openscad.c - libFuzzer target for the OpenSCAD reader: the fuzz
 * bytes are the text of a CSG export, read by vc_scene_parse_openscad()
 * and checked as tests/fuzz/fuzz_text.h says.  Seeds:
 * tests/fuzz/corpus/openscad/ (the models of tests/openscad/ and a few
 * more), words: tests/fuzz/openscad.dict.  Build and run with
 * `make fuzz` (tests/fuzz/fuzz.mk).
 */
#include "fuzz_text.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	return fuzz_text(data, size, vc_scene_parse_openscad, "fuzz.csg");
}
