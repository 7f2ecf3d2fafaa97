# vecino - build, test, demo.  `make` builds build/vecino and both libraries.
# SANITIZE=1 builds into build/san with ASan + UBSan; WERROR=1 adds -Werror;
# BUILD=dir builds elsewhere.

CC      ?= cc
PREFIX  ?= /usr/local
SOVER   := 0

ifeq ($(SANITIZE),1)
BUILD   ?= build/san
SANFLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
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
CMOCKA_LIBS := $(shell pkg-config --libs cmocka 2>/dev/null || echo -lcmocka)

CPPFLAGS += -D_POSIX_C_SOURCE=200809L -Iinclude -Isrc
CFLAGS  += $(WARN) $(OPT) -fopenmp -fPIC -fvisibility=hidden $(SANFLAGS) \
           $(EXR_CFLAGS) $(PNG_CFLAGS)
LDLIBS  := -fopenmp $(SANFLAGS) -lOpenEXRCore-3_1 $(PNG_LIBS) -lm

LIB_SRC := $(sort $(filter-out src/cli.c,$(wildcard src/*.c)) $(wildcard lang/*.c))
LIB_OBJ := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
CLI_OBJ := $(BUILD)/obj/src/cli.o
TEST_SRC := $(sort $(wildcard tests/test_*.c))
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)

.PHONY: all deps demo test check clean lint-man bench
all: $(BUILD)/vecino $(BUILD)/libvecino.a $(BUILD)/libvecino.so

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

# Unit tests link the static library so they may reach internal functions.
$(BUILD)/tests/%: tests/%.c $(BUILD)/libvecino.a tests/testutil.h
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS) -fvisibility=default -o $@ $< \
	    $(BUILD)/libvecino.a $(CMOCKA_LIBS) $(LDLIBS)

$(BUILD)/bench: tests/bench/bench.c $(BUILD)/libvecino.a
	$(CC) $(CPPFLAGS) $(CFLAGS) -o $@ $< $(BUILD)/libvecino.a $(LDLIBS)

# Speed against error: every schedule on every scene (tests/bench/).
bench: all $(BUILD)/bench
	$(BUILD)/bench -s 321x321,1920x1080 -o tests/bench/results.csv scenes/*.scn

deps:
	@sh .ci/install-deps

# `make test` installs what is missing, builds, and runs every test.
test: deps
	$(MAKE) check

check: all $(TEST_BIN)
	@set -e; for t in $(TEST_BIN); do echo "== $$t"; \
	    VECINO_SRC=$(CURDIR) $$t; done
	VECINO=$(BUILD)/vecino sh tests/test_cli.sh
	@if [ "$(SANITIZE)" != 1 ]; then sh tests/test_symbols.sh $(BUILD)/libvecino.so; fi
	@echo "all tests passed"

demo: deps
	$(MAKE) all
	@mkdir -p out
	$(BUILD)/vecino --stats scenes/bottle.scn -o out/demo.png
	@echo "wrote out/demo.png"

lint-man:
	mandoc -Tlint -Wwarning man/vecino.1 man/vecino.3 man/vecino.5

clean:
	rm -rf build out

-include $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d)
