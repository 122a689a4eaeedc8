# niw — top-level build. `make demo` and `make test` are the whole set-up on a fresh
# Debian 12 machine: both first install any missing Debian packages (mk/deps.sh).
VERSION := 0.1.0
BUILD   := build
PREFIX  ?= /usr/local
# Where Pd looks for externals; pd-lib-builder's default on Linux.
PDLIBDIR ?= $(PREFIX)/lib/pd-externals

CXX      ?= g++
CLANGXX  ?= clang++
# The same architecture flags pd-lib-builder uses on amd64, for every translation unit
# (mixing SIMD flags across units that share types breaks alignment). No -ffast-math:
# bad input is caught with isnan/isinf.
ARCH     := -march=core2 -mfpmath=sse -msse -msse2 -msse3
WARN     := -Wall -Wextra -Wshadow
OPT      ?= -O2 -g
CXXSTD   := -std=c++20
INCLUDES := -Idsp/include -Itests/support -I/usr/include/eigen3
CXXFLAGS_ALL = $(CXXSTD) $(OPT) $(ARCH) $(WARN) -fPIC -fno-fast-math $(INCLUDES) -MMD -MP
SAN      := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined

CORE_SRC  := $(shell find dsp/src -name '*.cpp' | sort)
CLI_SRC   := $(shell find cli -name '*.cpp' | sort)
UNIT_SRC  := $(shell find tests/unit tests/support -name '*.cpp' | sort)
BENCH_SRC := $(wildcard bench/*.cpp)
FUZZ_SRC  := $(wildcard tests/fuzz/*.cpp)

CORE_OBJ  := $(CORE_SRC:%.cpp=$(BUILD)/obj/%.o)
CLI_OBJ   := $(CLI_SRC:%.cpp=$(BUILD)/obj/%.o)
UNIT_OBJ  := $(UNIT_SRC:%.cpp=$(BUILD)/obj/%.o)
ASAN_OBJ  := $(CORE_SRC:%.cpp=$(BUILD)/asan/%.o) $(UNIT_SRC:%.cpp=$(BUILD)/asan/%.o)
CORE_LIB  := $(BUILD)/lib/libniwdsp.a
NIW       := $(BUILD)/bin/niw
BENCHES   := $(BENCH_SRC:bench/%.cpp=$(BUILD)/bench/%)
FUZZERS   := $(FUZZ_SRC:tests/fuzz/%.cpp=$(BUILD)/fuzz/%)

CORE_LIBS := $(shell pkg-config --libs sndfile fftw3 2>/dev/null) -lpthread
CLI_LIBS  := $(shell pkg-config --libs simavr 2>/dev/null) -lelf $(CORE_LIBS)
CLI_CFLAGS := $(shell pkg-config --cflags simavr 2>/dev/null)

.PHONY: all core cli externals firmware test check demo bench install deken clean deps \
        unit-tests unit-fast fuzzers
.DEFAULT_GOAL := all

all: core cli externals firmware unit-tests

deps:
	@mk/deps.sh

core: $(CORE_LIB)
cli: $(NIW)

$(BUILD)/obj/%.o: %.cpp
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_ALL) $(if $(filter cli/%,$<),$(CLI_CFLAGS)) -c $< -o $@

# The tests themselves (not the core they test) at -O1 -g1: they compile much faster.
$(BUILD)/obj/tests/%.o: tests/%.cpp
	@mkdir -p $(@D)
	$(CXX) $(CXXSTD) -O1 -g1 $(ARCH) $(WARN) -fPIC -fno-fast-math $(INCLUDES) -MMD -MP -c $< -o $@

# The sanitizer build at -O1 -g1 (what sanitizers want, and it compiles much faster).
$(BUILD)/asan/%.o: %.cpp
	@mkdir -p $(@D)
	$(CXX) $(CXXSTD) -O1 -g1 $(ARCH) $(WARN) -fPIC -fno-fast-math $(INCLUDES) -MMD -MP $(SAN) -DNIW_SANITIZED=1 -c $< -o $@

# ... and the tests themselves at -O0 there: they take most of the sanitizer build's time
# and little of its run's (the instrumented core at -O1 does the work).
$(BUILD)/asan/tests/%.o: tests/%.cpp
	@mkdir -p $(@D)
	$(CXX) $(CXXSTD) -O0 -g1 $(ARCH) $(WARN) -fPIC -fno-fast-math $(INCLUDES) -MMD -MP $(SAN) -DNIW_SANITIZED=1 -c $< -o $@

$(CORE_LIB): $(CORE_OBJ)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

$(NIW): $(CLI_OBJ) $(CORE_LIB)
	@mkdir -p $(@D)
	$(CXX) $(ARCH) -o $@ $(CLI_OBJ) $(CORE_LIB) $(CLI_LIBS)

# The externals: pd-lib-builder builds them and "installs" them into build/pd/niw,
# the same layout a user gets, so tests run Pd with -path build/pd.
externals: $(CORE_LIB)
	$(MAKE) -C externals --no-print-directory NIW_CORE_LIB=$(CURDIR)/$(CORE_LIB) \
	  CXX="$(CXX)" CFLAGS="$(WARN) $(OPT) $(ARCH) -fno-fast-math" \
	  install objectsdir=$(CURDIR)/$(BUILD)/pd
	@# Only the installed copy may remain: Pd must find [niw/NAME] in build/pd, never a
	@# stray binary in the source tree (its object files stay, so relinking is cheap).
	rm -f externals/*.pd_linux

firmware:
	$(MAKE) -C firmware --no-print-directory OUT=$(CURDIR)/$(BUILD)/firmware

# Pd-level allocation counting (tests/pd/alloc-*.pd): the unit tests' malloc hook as a
# library tests/run preloads into the real pd, and the test-only [alloccount] that reads
# it. Neither is installed.
ALLOC_SO := $(BUILD)/tests/libniw_alloccount.so
# .so rather than .pd_linux: Pd loads both, and only the library's own objects end in
# .pd_linux (checks look for a help patch beside every one).
ALLOC_PD := $(BUILD)/tests/pd/alloccount.so

# The unit tests run once, under ASan + UBSan (the core at -O1; the -O2 core that users get
# is what every Pd and end-to-end test runs). `make unit-fast` builds them against the -O2
# core as well (build/tests/unit_tests), for a quicker run while working.
# (defined before the rule that lists it: make expands a rule's prerequisites as it reads it)
TRLOC_SAN := $(BUILD)/tests/pd-tsan/niw/trloc~.pd_linux $(BUILD)/tests/pd-asan/niw/trloc~.pd_linux
unit-tests: $(BUILD)/tests/unit_tests_asan $(BUILD)/tests/rt_tsan $(ALLOC_SO) $(ALLOC_PD) $(TRLOC_SAN)
unit-fast: $(BUILD)/tests/unit_tests

$(ALLOC_SO): tests/support/alloc_count.cpp tests/support/alloc_count.hpp
	@mkdir -p $(@D)
	$(CXX) $(CXXSTD) $(OPT) $(ARCH) $(WARN) -fPIC -shared $(INCLUDES) -o $@ $<

$(ALLOC_PD): tests/pd/support/alloccount.c
	@mkdir -p $(@D)
	$(CC) -std=c99 $(OPT) $(ARCH) $(WARN) -fPIC -shared -I/usr/include/pd -o $@ $< -ldl

$(BUILD)/tests/unit_tests: $(UNIT_OBJ) $(CORE_LIB)
	@mkdir -p $(@D)
	$(CXX) $(ARCH) -o $@ $(UNIT_OBJ) $(CORE_LIB) -lgtest -lgtest_main $(CORE_LIBS) -ldl

$(BUILD)/tests/unit_tests_asan: $(ASAN_OBJ)
	@mkdir -p $(@D)
	$(CXX) $(ARCH) $(SAN) -o $@ $(ASAN_OBJ) -lgtest -lgtest_main $(CORE_LIBS) -ldl

# The real-time hand-over's tests (header-only code, two threads) once more under
# ThreadSanitizer: a data race there would not show under ASan.
$(BUILD)/tests/rt_tsan: tests/unit/test_rt_handover.cpp tests/support/alloc_count.cpp dsp/include/niw/util/rt/spsc.hpp dsp/include/niw/util/rt/handover.hpp
	@mkdir -p $(@D)
	$(CXX) $(CXXSTD) -O1 -g1 $(ARCH) $(WARN) $(INCLUDES) -DNIW_SANITIZED=1 -fsanitize=thread -o $@ \
	  tests/unit/test_rt_handover.cpp tests/support/alloc_count.cpp -lgtest -lgtest_main -lpthread -ldl

# [niw/trloc~] once more under ThreadSanitizer and once under AddressSanitizer (its leak
# checker), for tests/e2e/trloc_sanitizers.sh: the library hand-over between its worker,
# perform and the scheduler, in the real pd (the runtime preloaded). The core stays the
# -O2 one: what is checked is the object's own threads and hand-over.
TRLOC_SAN_DEPS := externals/trloc~.cpp externals/niw_pd.hpp $(CORE_LIB) $(wildcard dsp/include/niw/util/rt/*.hpp)
$(BUILD)/tests/pd-tsan/niw/trloc~.pd_linux: $(TRLOC_SAN_DEPS)
	@mkdir -p $(@D)
	$(CXX) $(CXXSTD) -O1 -g1 $(ARCH) $(WARN) -fPIC -shared -fsanitize=thread -Idsp/include -I/usr/include/pd -o '$@' \
	  'externals/trloc~.cpp' $(CORE_LIB) $(CORE_LIBS)
$(BUILD)/tests/pd-asan/niw/trloc~.pd_linux: $(TRLOC_SAN_DEPS)
	@mkdir -p $(@D)
	$(CXX) $(CXXSTD) -O1 -g1 $(ARCH) $(WARN) -fPIC -shared -fsanitize=address -fno-omit-frame-pointer -Idsp/include \
	  -I/usr/include/pd -o '$@' 'externals/trloc~.cpp' $(CORE_LIB) $(CORE_LIBS)

$(BUILD)/bench/%: bench/%.cpp $(CORE_LIB)
	@mkdir -p $(@D)
	$(CXX) $(CXXSTD) -O3 $(ARCH) $(INCLUDES) -o $@ $< $(CORE_LIB) -lbenchmark -lbenchmark_main $(CORE_LIBS)

# bench/eq.cpp also runs zita-convolver (benchmark only: nothing else links it).
$(BUILD)/bench/eq: bench/eq.cpp $(CORE_LIB)
	@mkdir -p $(@D)
	$(CXX) $(CXXSTD) -O3 $(ARCH) $(INCLUDES) -o $@ $< $(CORE_LIB) -lzita-convolver -lfftw3f -lbenchmark -lbenchmark_main $(CORE_LIBS)

# libFuzzer targets, built with Debian's clang: the parts of the core they parse with
# (the shoe decoder, OSC, DTW templates) compiled once with the fuzzer's instrumentation
# (build/fuzzobj), each target linked against them.
FUZZ_FLAGS := $(CXXSTD) -O1 -g $(ARCH) $(INCLUDES) -MMD -MP
FUZZ_CORE := $(filter dsp/src/fsr/% dsp/src/io/% dsp/src/dtw/%,$(CORE_SRC))
FUZZ_OBJ  := $(FUZZ_CORE:%.cpp=$(BUILD)/fuzzobj/%.o)

$(BUILD)/fuzzobj/%.o: %.cpp
	@mkdir -p $(@D)
	$(CLANGXX) $(FUZZ_FLAGS) -fsanitize=fuzzer-no-link,address,undefined -c $< -o $@

.SECONDARY: $(FUZZ_OBJ)  # kept between runs (make would delete them as intermediates)

$(BUILD)/fuzz/%: tests/fuzz/%.cpp $(FUZZ_OBJ)
	@mkdir -p $(@D)
	$(CLANGXX) $(FUZZ_FLAGS) -fsanitize=fuzzer,address,undefined -o $@ $< $(FUZZ_OBJ) $(CORE_LIBS)

fuzzers: $(FUZZERS)

# `make test`: install what is missing, build, run every test, end with "N passed, N failed".
JOBS := -j$(shell nproc 2>/dev/null || echo 2)

test: deps
	@$(MAKE) --no-print-directory $(JOBS) all fuzzers
	@tests/run

# `make demo`: the shoes end to end, headless, on simulated walking.
demo: deps
	@$(MAKE) --no-print-directory $(JOBS) all
	@tests/demo/run

bench: deps
	@$(MAKE) --no-print-directory $(BENCHES)
	@for b in $(BENCHES); do $$b --benchmark_min_time=0.5 || exit 1; done

install: all
	$(MAKE) -C externals --no-print-directory NIW_CORE_LIB=$(CURDIR)/$(CORE_LIB) \
	  CXX="$(CXX)" CFLAGS="$(WARN) $(OPT) $(ARCH) -fno-fast-math" \
	  install DESTDIR=$(DESTDIR) objectsdir=$(PDLIBDIR)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/niw/firmware
	install -m 755 $(NIW) $(DESTDIR)$(PREFIX)/bin/niw
	install -m 644 $(BUILD)/firmware/*.elf $(BUILD)/firmware/*.hex $(DESTDIR)$(PREFIX)/share/niw/firmware/

# A deken package (mk/deken.sh): the niw/ folder with stripped objects, help, the
# application patches and their data, and the libraries they need beyond the base system.
DEK := $(BUILD)/niw[v$(VERSION)](Linux-amd64-32).dek
deken: externals
	@mk/deken.sh $(BUILD) $(VERSION)

clean:
	rm -rf $(BUILD)
	$(MAKE) -C externals --no-print-directory clean >/dev/null 2>&1 || true
	$(MAKE) -C firmware --no-print-directory clean OUT=$(CURDIR)/$(BUILD)/firmware >/dev/null 2>&1 || true

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
