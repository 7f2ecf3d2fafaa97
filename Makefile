# vecino - build, test, demo.  `make` builds build/vecino and both libraries.
# SANITIZE=1 builds into build/san with ASan + UBSan, SANITIZE=thread into
# build/tsan with TSan (CC=clang, libomp: see `make race`); WERROR=1 adds
# -Werror; BUILD=dir builds elsewhere.

CC      ?= cc
PREFIX  ?= /usr/local
SOVER   := 0
# `make install` puts files under $(DESTDIR) + these; each may be set.
VERSION := $(shell sed -n 's/^.define VC_VERSION "\(.*\)"/\1/p' include/vecino.h)
BINDIR  = $(PREFIX)/bin
LIBDIR  = $(PREFIX)/lib
INCLUDEDIR = $(PREFIX)/include
MANDIR  = $(PREFIX)/share/man
PKGCONFIGDIR = $(LIBDIR)/pkgconfig

ifeq ($(SANITIZE),1)
BUILD   ?= build/san
SANFLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
OPT     := -O1 -g
else ifeq ($(SANITIZE),thread)
BUILD   ?= build/tsan
SANFLAGS := -fsanitize=thread -fno-omit-frame-pointer
OPT     := -O1 -g
else
BUILD   ?= build
SANFLAGS :=
OPT     := -O2 -g
endif

WARN    := -std=c99 -Wall -Wextra -Wpedantic
ifeq ($(WERROR),1)
WARN    += -Werror
endif

EXR_CFLAGS := $(shell pkg-config --cflags OpenEXR 2>/dev/null)
PNG_CFLAGS := $(shell pkg-config --cflags libpng 2>/dev/null)
PNG_LIBS   := $(shell pkg-config --libs libpng 2>/dev/null || echo -lpng16)
ZLIB_LIBS  := $(shell pkg-config --libs zlib libdeflate 2>/dev/null || echo -lz -ldeflate)
CMOCKA_LIBS := $(shell pkg-config --libs cmocka 2>/dev/null || echo -lcmocka)
# text() of OpenSCAD models: glyph outlines and shaping (lang/openscad/text.c)
FONT_CFLAGS := $(shell pkg-config --cflags freetype2 fontconfig harfbuzz 2>/dev/null || echo -I/usr/include/freetype2 -I/usr/include/harfbuzz)
FONT_LIBS   := $(shell pkg-config --libs freetype2 fontconfig harfbuzz 2>/dev/null || echo -lfreetype -lfontconfig -lharfbuzz)

CPPFLAGS += -D_POSIX_C_SOURCE=200809L -Iinclude -Isrc
CFLAGS  += $(WARN) $(OPT) -fopenmp -fPIC -fvisibility=hidden $(SANFLAGS) \
           $(EXR_CFLAGS) $(PNG_CFLAGS) $(FONT_CFLAGS)
LDLIBS  := -fopenmp $(SANFLAGS) -lOpenEXRCore-3_1 $(PNG_LIBS) $(ZLIB_LIBS) \
           $(FONT_LIBS) -lm

LIB_SRC := $(sort $(wildcard src/*.c) $(wildcard lang/*.c lang/*/*.c))
LIB_OBJ := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
# The command, apart from the library (src/cli/cli.h lists its files).
CLI_SRC := $(sort $(wildcard src/cli/*.c))
CLI_OBJ := $(CLI_SRC:%.c=$(BUILD)/obj/%.o)
# MPI=1: vecino-mpi, the command across MPI ranks (src/mpi/dist.h), with
# Open MPI's compiler flags; its own main instead of src/cli/main.c.
ifeq ($(MPI),1)
MPI_PKGS   := libopenmpi-dev openmpi-bin
MPI_CFLAGS := $(shell mpicc --showme:compile 2>/dev/null)
MPI_LIBS   := $(shell mpicc --showme:link 2>/dev/null || echo -lmpi)
MPI_SRC    := $(sort $(wildcard src/mpi/*.c))
MPI_OBJ    := $(MPI_SRC:%.c=$(BUILD)/obj/%.o)
MPI_BIN    := $(BUILD)/vecino-mpi
endif
TEST_SRC := $(sort $(wildcard tests/test_*.c))
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)

.PHONY: all deps demo test check clean lint-man bench bench-peer hard-report
all: $(BUILD)/vecino $(BUILD)/libvecino.a $(BUILD)/libvecino.so $(MPI_BIN)

$(BUILD)/obj/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS) -MMD -MP -c $< -o $@

$(BUILD)/libvecino.a: $(LIB_OBJ)
	rm -f $@
	ar rcs $@ $^

$(BUILD)/libvecino.so: $(LIB_OBJ)
	$(CC) -shared -Wl,-soname,libvecino.so.$(SOVER) -o $@ $^ $(LDLIBS)

$(BUILD)/vecino: $(CLI_OBJ) $(BUILD)/libvecino.a
	$(CC) -o $@ $^ $(LDLIBS)

ifeq ($(MPI),1)
$(MPI_OBJ): CFLAGS += $(MPI_CFLAGS)
$(BUILD)/vecino-mpi: $(MPI_OBJ) $(filter-out %/main.o,$(CLI_OBJ)) \
                     $(BUILD)/libvecino.a
	$(CC) -o $@ $^ $(LDLIBS) $(MPI_LIBS) -pthread
endif

# Unit tests link the static library so they may reach internal functions.
$(BUILD)/tests/%: tests/%.c $(BUILD)/libvecino.a tests/testutil.h
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS) -fvisibility=default -o $@ $< \
	    $(BUILD)/libvecino.a $(CMOCKA_LIBS) $(LDLIBS)

# test_robust_far includes the hard cases.
$(BUILD)/tests/test_robust_far: tests/hard/hard.c

# test_alloc fails the N-th allocation, the library's own malloc calls too.
$(BUILD)/tests/test_alloc: LDLIBS += -Wl,--wrap=malloc,--wrap=realloc,--wrap=calloc

$(BUILD)/hard: tests/hard/hard.c $(BUILD)/libvecino.a
	$(CC) $(CPPFLAGS) $(CFLAGS) -o $@ $< $(BUILD)/libvecino.a $(LDLIBS)

# The hard cases' wrong pixels per case and schedule (tests/hard/).
hard-report: $(BUILD)/hard
	$(BUILD)/hard --report

$(BUILD)/bench: tests/bench/bench.c $(BUILD)/libvecino.a
	$(CC) $(CPPFLAGS) $(CFLAGS) -o $@ $< $(BUILD)/libvecino.a $(LDLIBS)

# Speed against error (tests/bench/): the paper's five objects with every
# schedule code of Table 2, vecino's 2002 and 3001, and auto, at 321x321 and
# 1920x1080, at 1 and 2
# threads, and the growth families; writes results.md, results.csv and
# speed_error.png there.  BENCH_RUNS renders per median.
BENCH_RUNS ?= 3
BENCH_SCENES ?= $(sort $(wildcard scenes/paper/*.scn))
bench: all $(BUILD)/bench
	@sh .ci/install-deps gnuplot-nox
	$(BUILD)/bench -r $(BENCH_RUNS) -t 1,2 -s 321x321,1920x1080 -n 10000 \
	    -d tests/bench $(BENCH_SCENES)
	gnuplot tests/bench/speed_error.gp
	@echo "wrote tests/bench/results.md, results.csv, speed_error.png"
	$(MAKE) --no-print-directory bench-compile
	$(MAKE) --no-print-directory bench-write
	$(MAKE) --no-print-directory bench-turntable
	$(MAKE) --no-print-directory bench-memory

# The writers and the whole run, old and new in one process
# (tests/bench/write.c): the old writers are those of WRITE_OLD, taken
# from git and compiled under other names.  Prints and writes
# tests/bench/write.md.
WRITE_OLD := 361ec01
OLD_NAMES := $(foreach f,png_to png png_check exr_to exr exr_check,\
               -Dvc_write_$(f)=old_write_$(f))
$(BUILD)/old/%.c:
	@mkdir -p $(dir $@)
	git show $(WRITE_OLD):src/$*.c >$@
$(BUILD)/old/%.o: $(BUILD)/old/%.c
	$(CC) $(CPPFLAGS) $(CFLAGS) $(OLD_NAMES) -c $< -o $@
$(BUILD)/bench-write: tests/bench/write.c $(BUILD)/old/png.o $(BUILD)/old/exr.o \
                      $(BUILD)/libvecino.a
	$(CC) $(CPPFLAGS) $(CFLAGS) -o $@ $^ $(LDLIBS)
.PHONY: bench-write
bench-write: all $(BUILD)/bench-write
	$(BUILD)/bench-write -r $(BENCH_RUNS) -v $(BUILD)/vecino -o $(BUILD) \
	    $(BENCH_SCENES) | tee tests/bench/write.md

# A 36-frame turntable of 10,000 cylinders: one process against one
# compile + 36 renders, and against 36 processes (tests/bench/turntable.sh).
.PHONY: bench-turntable
bench-turntable: all
	@sh .ci/install-deps bc
	VECINO=$(BUILD)/vecino sh tests/bench/turntable.sh tests/bench

# vecino-mpi on 1, 2 and 4 ranks, its scaling model validated and its
# predictions for 16 to 256 ranks (tests/bench/mpi.sh; MPI=1).
.PHONY: bench-mpi
bench-mpi: $(BUILD)/vecino $(MPI_BIN)
	@sh .ci/install-deps bc $(MPI_PKGS)
	MPI_LOGS=$(BUILD)/mpi-logs VECINO_MPI=$(MPI_BIN) sh tests/bench/mpi.sh \
	    tests/bench

# Peak RSS of streamed 32768x32768 renders to PNG and EXR
# (tests/bench/memory.sh; minutes on 2 cores).
.PHONY: bench-memory
bench-memory: all
	@sh .ci/install-deps time bc
	VECINO=$(BUILD)/vecino sh tests/bench/memory.sh tests/bench

# vecino against POV-Ray on the paper's objects (tests/bench/peer.sh).
bench-peer: all
	@sh .ci/install-deps povray imagemagick bc
	VECINO=$(BUILD)/vecino sh tests/bench/peer.sh tests/bench

# Anti-aliasing (issue 12): a 16 x 16 reference, vecino --aa 1/2/4/8 and
# POV-Ray's +AM1 / +AM2, on the paper objects and tests/bench/aa/thin.scn
# at 1920x1080; writes tests/bench/aa.md, aa.csv and aa_error.png.
.PHONY: bench-aa
bench-aa: all
	@sh .ci/install-deps povray imagemagick bc gnuplot-nox
	VECINO=$(BUILD)/vecino sh tests/bench/aa.sh tests/bench

# The optical model against POV-Ray: the paper's objects in glass and as
# mirrors, PSNR and pixels that differ (tests/bench/optics_peer.sh; no
# times); prints the table of tests/bench/optics_peer.md.
.PHONY: bench-optics
bench-optics: all
	@sh .ci/install-deps povray imagemagick
	VECINO=$(BUILD)/vecino sh tests/bench/optics_peer.sh tests/bench

# Compile growth (tests/bench/compile.sh): parse + compile time of 10^3 to
# 10^6 primitives per family, COMPILE_OLD (built in a git worktree) and
# this tree in one run; writes tests/bench/compile.md and compile.csv.
COMPILE_OLD ?= 361ec01
.PHONY: bench-compile
bench-compile: all
	sh tests/bench/compile.sh -r $(COMPILE_OLD) -t $(BUILD)/compile-old \
	    $(BUILD)/vecino tests/bench

deps:
	@sh .ci/install-deps $(MPI_PKGS)

# `make test` installs what is missing, builds, and runs every test.
test: deps
	$(MAKE) check

check: all $(TEST_BIN) $(BUILD)/hard
	@set -e; for t in $(TEST_BIN); do echo "== $$t"; \
	    VECINO_SRC=$(CURDIR) $$t; done
	$(BUILD)/hard
	VECINO=$(BUILD)/vecino sh tests/test_cli.sh
	VECINO=$(BUILD)/vecino sh tests/test_badinput.sh
	VECINO=$(BUILD)/vecino sh tests/test_lang_stack.sh
	VECINO=$(BUILD)/vecino sh tests/test_paper.sh
	VECINO=$(BUILD)/vecino sh tests/test_exact_scenes.sh
	@if [ "$(SANITIZE)" != 1 ]; then sh tests/test_symbols.sh $(BUILD)/libvecino.so; fi
	VECINO=$(BUILD)/vecino sh tests/test_cli_extra.sh
	VECINO=$(BUILD)/vecino sh tests/test_aa_cli.sh
	VECINO=$(BUILD)/vecino sh tests/test_io_files.sh
	VECINO=$(BUILD)/vecino sh tests/test_io_sizes.sh
	VECINO=$(BUILD)/vecino sh tests/test_writers.sh
	VECINO=$(BUILD)/vecino sh tests/test_frames.sh
	$(MAKE) --no-print-directory embed-test
	@if [ "$(MPI)" = 1 ]; then $(MAKE) --no-print-directory mpi-check; fi
	@echo "all tests passed"

# MPI=1: vecino-mpi against vecino on 1, 2 and 4 ranks (tests/test_mpi.sh);
# mpi-test installs Open MPI first, as test does.
.PHONY: mpi-test mpi-check
mpi-test: deps
	$(MAKE) --no-print-directory mpi-check
mpi-check: $(BUILD)/vecino $(MPI_BIN)
	@if [ "$(MPI)" != 1 ]; then echo "mpi-check: build with MPI=1"; exit 1; fi
	VECINO=$(BUILD)/vecino VECINO_MPI=$(MPI_BIN) sh tests/test_mpi.sh

demo: deps
	$(MAKE) all
	@mkdir -p out
	$(BUILD)/vecino --stats scenes/bottle.scn -o out/demo.png
	@echo "wrote out/demo.png"

lint-man:
	mandoc -Tlint -Wwarning man/vecino.1 man/vecino.3 man/vecino.5

# ---- install: PREFIX, DESTDIR and the *DIR variables above ----------------
.PHONY: install uninstall embed-test
install: all
	sed -e 's|@prefix@|$(PREFIX)|' \
	    -e 's|@libdir@|$(patsubst $(PREFIX)/%,$${prefix}/%,$(LIBDIR))|' \
	    -e 's|@includedir@|$(patsubst $(PREFIX)/%,$${prefix}/%,$(INCLUDEDIR))|' \
	    -e 's|@version@|$(VERSION)|' vecino.pc.in >$(BUILD)/vecino.pc
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(LIBDIR) \
	    $(DESTDIR)$(PKGCONFIGDIR) $(DESTDIR)$(INCLUDEDIR) \
	    $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man3 $(DESTDIR)$(MANDIR)/man5
	install -m 755 $(BUILD)/vecino $(DESTDIR)$(BINDIR)/vecino
	install -m 644 $(BUILD)/libvecino.a $(DESTDIR)$(LIBDIR)/libvecino.a
	install -m 755 $(BUILD)/libvecino.so $(DESTDIR)$(LIBDIR)/libvecino.so.$(VERSION)
	ln -sf libvecino.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libvecino.so.$(SOVER)
	ln -sf libvecino.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libvecino.so
	install -m 644 $(BUILD)/vecino.pc $(DESTDIR)$(PKGCONFIGDIR)/vecino.pc
	install -m 644 include/vecino.h $(DESTDIR)$(INCLUDEDIR)/vecino.h
	install -m 644 man/vecino.1 $(DESTDIR)$(MANDIR)/man1/vecino.1
	install -m 644 man/vecino.3 $(DESTDIR)$(MANDIR)/man3/vecino.3
	install -m 644 man/vecino.5 $(DESTDIR)$(MANDIR)/man5/vecino.5

uninstall:
	rm -f $(DESTDIR)$(BINDIR)/vecino $(DESTDIR)$(LIBDIR)/libvecino.a \
	    $(DESTDIR)$(LIBDIR)/libvecino.so.$(VERSION) \
	    $(DESTDIR)$(LIBDIR)/libvecino.so.$(SOVER) \
	    $(DESTDIR)$(LIBDIR)/libvecino.so $(DESTDIR)$(PKGCONFIGDIR)/vecino.pc \
	    $(DESTDIR)$(INCLUDEDIR)/vecino.h $(DESTDIR)$(MANDIR)/man1/vecino.1 \
	    $(DESTDIR)$(MANDIR)/man3/vecino.3 $(DESTDIR)$(MANDIR)/man5/vecino.5

# The C API as a program outside the tree sees it: a DESTDIR install into
# $(STAGE), tests/embed/embed.c compiled with the flags of the staged
# vecino.pc and run against the staged shared library; then uninstall.
STAGE = $(abspath $(BUILD))/stage
embed-test: all
	rm -rf $(STAGE)
	$(MAKE) --no-print-directory install DESTDIR=$(STAGE)
	@set -e; flags=$$(PKG_CONFIG_PATH=$(STAGE)$(PKGCONFIGDIR) \
	    PKG_CONFIG_SYSROOT_DIR=$(STAGE) pkg-config --cflags --libs vecino); \
	echo "$(CC) $(WARN) $(OPT) $(SANFLAGS) -o $(BUILD)/embed tests/embed/embed.c $$flags"; \
	$(CC) $(WARN) $(OPT) $(SANFLAGS) -o $(BUILD)/embed tests/embed/embed.c $$flags
	STAGE=$(STAGE) BINDIR=$(BINDIR) LIBDIR=$(LIBDIR) INCLUDEDIR=$(INCLUDEDIR) \
	    MANDIR=$(MANDIR) PKGCONFIGDIR=$(PKGCONFIGDIR) VERSION=$(VERSION) \
	    SOVER=$(SOVER) EMBED=$(BUILD)/embed sh tests/test_embed.sh
	$(MAKE) --no-print-directory uninstall DESTDIR=$(STAGE)
	@left=$$(find $(STAGE) ! -type d); if [ -n "$$left" ]; then \
	    echo "FAIL - make uninstall left:" $$left; exit 1; fi; \
	echo "ok   - make uninstall removes every installed file"

# `make fuzz`: the libFuzzer targets of tests/fuzz (clang, ASan + UBSan).
include tests/fuzz/fuzz.mk

# ---- race: the OpenMP driver under ThreadSanitizer ---------------------------
# TSan cannot see GCC's libgomp synchronise, so this builds with clang and
# LLVM's libomp (libomp-dev) into $(BUILD)/tsan.  LLVM's Archer tool
# (libarcher.so, loaded by libomp) tells TSan what the OpenMP constructs
# order, and TSan ignores the accesses of the libraries it did not
# instrument (libomp's own bookkeeping among them), as Archer asks.  The
# tests that render at several thread counts run, and the CLI with 3
# threads; a deliberate race in a parallel loop is reported by this setup.
.PHONY: race memcheck
ARCHER ?= $(firstword $(wildcard /usr/lib/llvm-*/lib/libarcher.so))
TSAN_ENV = TSAN_OPTIONS="halt_on_error=1 ignore_noninstrumented_modules=1" \
           $(if $(ARCHER),OMP_TOOL_LIBRARIES=$(ARCHER))
ifeq ($(SANITIZE),thread)
race: $(BUILD)/vecino $(BUILD)/tests/test_render $(BUILD)/tests/test_doubling
	@set -e; for t in test_render test_doubling; do \
	    echo "== $(BUILD)/tests/$$t (TSan)"; \
	    $(TSAN_ENV) VECINO_SRC=$(CURDIR) $(BUILD)/tests/$$t; done
	$(TSAN_ENV) $(BUILD)/vecino -q --threads 3 --tile 40 --schedule 222 \
	    -W 200 -H 150 scenes/holes.scn -o $(BUILD)/race.png
	@echo "race: no data race reported"
else
race:
	$(MAKE) --no-print-directory race SANITIZE=thread CC=clang BUILD=$(BUILD)/tsan
endif

# ---- memcheck: valgrind over a subset of the plain build -------------------
VALGRIND = valgrind -q --error-exitcode=1 --leak-check=full \
           --show-leak-kinds=definite,indirect \
           --errors-for-leak-kinds=definite,indirect
memcheck: $(BUILD)/vecino $(BUILD)/tests/test_parse $(BUILD)/tests/test_png_exr \
          $(BUILD)/tests/test_doubling
	@set -e; for t in test_parse test_png_exr test_doubling; do \
	    echo "== valgrind $(BUILD)/tests/$$t"; \
	    VECINO_SRC=$(CURDIR) $(VALGRIND) $(BUILD)/tests/$$t >/dev/null; done
	$(VALGRIND) $(BUILD)/vecino -q --threads 2 --schedule 222 --shadows \
	    -W 96 -H 72 scenes/bottle.scn -o $(BUILD)/memcheck.png
	$(VALGRIND) $(BUILD)/vecino -q --threads 1 --aov z,normal,id \
	    -W 64 -H 48 scenes/holes.scn -o $(BUILD)/memcheck.exr
	@echo "memcheck: valgrind found no error"

clean:
	rm -rf build out

-include $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(MPI_OBJ:.o=.d)
