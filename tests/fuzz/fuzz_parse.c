/*
 * fuzz_parse.c - libFuzzer target for the scene language: the fuzz bytes
 * are a scene text, read by vc_scene_parse() and checked as
 * tests/fuzz/fuzz_text.h says.  Seeds: the .scn files of tests/fuzz/corpus,
 * words: tests/fuzz/scene.dict.  Build and run with `make fuzz`
 * (tests/fuzz/fuzz.mk).
 */
#include "fuzz_text.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	return fuzz_text(data, size, vc_scene_parse, "fuzz.scn");
}
