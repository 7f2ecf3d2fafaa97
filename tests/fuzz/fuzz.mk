# fuzz.mk - the libFuzzer targets, included by the Makefile after it has
# set LIB_SRC, CPPFLAGS, WARN and the library flags.
#
#   make fuzz                    each fuzzer for FUZZ_SECONDS (default 1800)
#   make fuzz FUZZ_SECONDS=60    what CI runs
#   make fuzz-build              only build them
#
# Three fuzzers: fuzz_parse (the scene language), fuzz_openscad (the
# OpenSCAD reader) and fuzz_render (scenes rendered).  They and a clang
# build of the library with ASan + UBSan and libFuzzer's coverage go to
# $(BUILD)/fuzz.  The committed seeds in tests/fuzz/corpus (the OpenSCAD
# ones in its openscad/) stay as they are: what a run finds goes to
# $(BUILD)/fuzz/corpus-*, crashing inputs to $(BUILD)/fuzz/crash-*.
# clang needs libomp (libomp-dev) for -fopenmp.

FUZZ_CC       ?= clang
FUZZ_SECONDS  ?= 1800
FUZZ_RENDER_SECONDS ?= $(FUZZ_SECONDS)
FUZZ_BUILD    := $(BUILD)/fuzz
FUZZ_SAN      := -fsanitize=address,undefined -fno-sanitize-recover=all \
                 -fno-omit-frame-pointer
FUZZ_CFLAGS   := $(WARN) -g -O1 -fopenmp $(FUZZ_SAN) $(EXR_CFLAGS) $(PNG_CFLAGS) \
                 $(FONT_CFLAGS)
FUZZ_LIB_OBJ  := $(LIB_SRC:%.c=$(FUZZ_BUILD)/obj/%.o)
FUZZ_BIN      := $(FUZZ_BUILD)/fuzz_parse $(FUZZ_BUILD)/fuzz_openscad \
                 $(FUZZ_BUILD)/fuzz_render
# A fault, leak or UBSan report is a finding; each input gets 10 s.
FUZZ_RUN      := -timeout=10 -print_final_stats=1

.PHONY: fuzz fuzz-build
fuzz-build: $(FUZZ_BIN)

$(FUZZ_BUILD)/obj/%.o: %.c
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(CPPFLAGS) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link \
	    -MMD -MP -c $< -o $@

$(FUZZ_BIN): $(FUZZ_BUILD)/%: tests/fuzz/%.c tests/fuzz/fuzz_text.h $(FUZZ_LIB_OBJ)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(CPPFLAGS) $(FUZZ_CFLAGS) -fsanitize=fuzzer -o $@ $< \
	    $(FUZZ_LIB_OBJ) -lOpenEXRCore-3_1 $(PNG_LIBS) $(ZLIB_LIBS) $(FONT_LIBS) -lm

fuzz: $(FUZZ_BIN)
	@mkdir -p $(FUZZ_BUILD)/corpus-parse $(FUZZ_BUILD)/corpus-openscad \
	    $(FUZZ_BUILD)/corpus-render
	$(FUZZ_BUILD)/fuzz_parse $(FUZZ_RUN) -max_total_time=$(FUZZ_SECONDS) \
	    -dict=tests/fuzz/scene.dict -artifact_prefix=$(FUZZ_BUILD)/crash-parse- \
	    $(FUZZ_BUILD)/corpus-parse tests/fuzz/corpus
	$(FUZZ_BUILD)/fuzz_openscad $(FUZZ_RUN) -max_total_time=$(FUZZ_SECONDS) \
	    -dict=tests/fuzz/openscad.dict \
	    -artifact_prefix=$(FUZZ_BUILD)/crash-openscad- \
	    $(FUZZ_BUILD)/corpus-openscad tests/fuzz/corpus/openscad
	$(FUZZ_BUILD)/fuzz_render $(FUZZ_RUN) -max_total_time=$(FUZZ_RENDER_SECONDS) \
	    -artifact_prefix=$(FUZZ_BUILD)/crash-render- $(FUZZ_BUILD)/corpus-render

-include $(FUZZ_LIB_OBJ:.o=.d)
