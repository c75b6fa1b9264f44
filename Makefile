# dustgas: `make` builds bin/dustgas; `make test` installs what is missing, builds and runs the
# tests (also under AddressSanitizer/UBSan); `make sweep` runs every manifest in sweeps/;
# `make bench` writes bench/*.tsv. BUILD selects the build folder (default build/).
BUILD    ?= build
CC       ?= gcc
SAN      ?=
# The version names the code, never generated outputs: the commit, "-dirty" only when the
# sources differ from it (tables and plots rewritten by make sweep do not count), and a
# checksum of the sources themselves, which the sweep uses to tell whether the engine changed.
SOURCES  := Makefile $(sort $(wildcard src/*.c src/*.h))
VERSION  := $(shell git describe --always 2>/dev/null || echo unknown)$(shell \
              git status --porcelain -- $(SOURCES) 2>/dev/null | grep -q . && echo -dirty) \
              sources $(shell cat $(SOURCES) | cksum | cut -d' ' -f1)
PKGS     := gsl hdf5
PKGCFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
# GSL calls its CBLAS through cblas_*: OpenBLAS instead of the reference gslcblas makes the
# dense LU of the Newton solve (steady.c) about 10x faster. The serial build: the threaded
# one keeps worker threads spinning, which costs the DSMC threads their cores.
BLASDIR  := /usr/lib/$(shell $(CC) -print-multiarch)/openblas-serial
PKGLIBS   = $(patsubst -lgslcblas,-L$(BLASDIR) -Wl$(comma)-rpath$(comma)$(BLASDIR) -lopenblas,$(shell pkg-config --libs $(PKGS) 2>/dev/null))
comma    := ,
CFLAGS   ?= -O2 -march=x86-64-v2 -g
CFLAGS   += -std=c11 -fno-math-errno -D_DEFAULT_SOURCE -Wall -Wextra -Wpedantic -fopenmp $(SAN) $(PKGCFLAGS)
# No fused multiply-adds made from a * b + c: the AVX-512 and portable forms of the DSMC's
# vectorised loops give the same run bit for bit only without them (src/simd.h).
CFLAGS   += -ffp-contract=off
# GCC's generic tuning turns hardware gathers off; the stage pass of dsmc_stage.c is made of them
# (its AVX-512 form runs 10-15 % faster with them on Zen 5: bench/README.md). Only where the
# compiler knows the option.
GATHER   := $(shell $(CC) -mtune-ctrl=use_gather -E -x c /dev/null >/dev/null 2>&1 && \
              echo -mtune-ctrl=use_gather_2parts,use_gather_4parts,use_gather)
CFLAGS   += $(GATHER)
# -lhdf5_hl: the HDF5 high-level library's dimension scales (H5DS), in libhdf5-dev
LDLIBS   += $(PKGLIBS) -lhdf5_hl -lz -lm
LDFLAGS  += -fopenmp $(SAN)

SRC      := $(filter-out src/main.c,$(wildcard src/*.c))
OBJ      := $(SRC:src/%.c=$(BUILD)/obj/%.o)
TESTSRC  := $(wildcard tests/test_*.c)
TESTBIN  := $(TESTSRC:tests/%.c=$(BUILD)/tests/%)
BENCHSRC := $(wildcard bench/bench_*.c)
BENCHBIN := $(BENCHSRC:bench/%.c=$(BUILD)/bench/%)

.PHONY: all deps version test test-build check-long bench sweep fuzz fuzz-build clean
all: bin/dustgas

$(BUILD)/obj/%.o: src/%.c src/*.h | $(BUILD)/obj
	$(CC) $(CFLAGS) -c $< -o $@
# version.txt changes only when the version does, so version.o is rebuilt (and the program
# relinked) only then
$(BUILD)/version.txt: .FORCE | $(BUILD)/obj
	@echo '$(VERSION)' | cmp -s - $@ || echo '$(VERSION)' > $@
$(BUILD)/obj/version.o: src/version.c $(BUILD)/version.txt | $(BUILD)/obj
	$(CC) $(CFLAGS) -DDG_VERSION='"$(VERSION)"' -c $< -o $@
.FORCE:
$(BUILD)/libdustgas.a: $(OBJ)
	rm -f $@ && ar rcs $@ $^
$(BUILD)/dustgas: src/main.c $(BUILD)/libdustgas.a
	$(CC) $(CFLAGS) $< $(BUILD)/libdustgas.a $(LDFLAGS) $(LDLIBS) -o $@
# installed by rename: a running bin/dustgas keeps its file, the next run gets the new one
bin/dustgas: $(BUILD)/dustgas
	@mkdir -p bin && cp $< $@.tmp.$$$$ && mv -f $@.tmp.$$$$ $@
$(BUILD)/tests/%: tests/%.c tests/*.h $(BUILD)/libdustgas.a | $(BUILD)/tests
	$(CC) $(CFLAGS) -Isrc $< $(BUILD)/libdustgas.a $(LDFLAGS) $(LDLIBS) -o $@
$(BUILD)/bench/%: bench/%.c $(BUILD)/libdustgas.a | $(BUILD)/bench
	$(CC) $(CFLAGS) -Isrc $< $(BUILD)/libdustgas.a $(LDFLAGS) $(LDLIBS) -o $@
$(BUILD)/obj $(BUILD)/tests $(BUILD)/bench $(BUILD)/fuzz:
	mkdir -p $@

deps:
	@scripts/deps.sh

version:
	@echo '$(VERSION)'

test-build: $(BUILD)/dustgas $(TESTBIN)

# The default suite: every test program and CLI script on the optimised build, then the
# parser and solver tests again under AddressSanitizer + UBSan with float-cast-overflow
# (build/asan).
SANITIZE := -fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
test: deps
	@$(MAKE) -s -j2 bin/dustgas test-build
	@$(MAKE) -s -j2 BUILD=build/asan SAN='$(SANITIZE)' test-build
	@tests/run.sh build build/asan

check-long: deps fuzz-build
	@$(MAKE) -s bin/dustgas test-build
	@DG_LONG=1 tests/run.sh build
	@DG_FUZZ_SECONDS=$${DG_FUZZ_SECONDS:-120} tests/fuzz/run.sh build/fuzz

# libFuzzer harnesses (tests/fuzz/) built with clang, AddressSanitizer and UBSan with
# float-cast-overflow, over a library built the same way (build/fuzz). `make fuzz` runs each
# for DG_FUZZ_SECONDS (default 60) from the seed corpus of scenes/ and sweeps/.
FUZZSRC  := $(wildcard tests/fuzz/fuzz_*.c)
FUZZSAN  := -fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
fuzz-build:
	@scripts/deps.sh fuzz
	@$(MAKE) -s BUILD=build/fuzz CC=clang SAN='$(FUZZSAN) -fsanitize=fuzzer-no-link -Wno-pass-failed' \
	  $(FUZZSRC:tests/fuzz/%.c=build/fuzz/fuzz/%)
fuzz: fuzz-build
	@tests/fuzz/run.sh build/fuzz
$(BUILD)/fuzz/%: tests/fuzz/%.c $(BUILD)/libdustgas.a | $(BUILD)/fuzz
	$(CC) $(CFLAGS) -fsanitize=fuzzer -Isrc $< $(BUILD)/libdustgas.a $(LDFLAGS) $(LDLIBS) -o $@

bench: deps
	@$(MAKE) -s bin/dustgas $(BENCHBIN)
	@bench/run.sh build

sweep: deps
	@$(MAKE) -s bin/dustgas
	@sweeps/run.sh

# The paper's figures (figures/figures.sh; SCALE=paper for N1 = 3e8; each run first names the
# committed outputs that are stale, SCALE=check only that, exit 1 when a default-scale one is)
# and the error/stability report (report/report.sh; QUICK=1 for the reduced form):
# docs/figures.md, report/REPORT.md.
SCALE ?= default
.PHONY: figures report
figures: deps
	@$(MAKE) -s bin/dustgas
	@figures/figures.sh $(SCALE)
report: deps
	@$(MAKE) -s bin/dustgas
	@QUICK=$(QUICK) report/report.sh

clean:
	rm -rf build bin
