# patchlight's entry point. The two commands of the README's Quick start:
#   make demo   install what is missing, build Release (only the program and the OpenImageIO
#               module, not the tests, benchmarks and examples), render the built-in teapot to teapot.png
#   make test   install what is missing, build Release, run the whole test suite through ctest,
#               then, in one clang build instrumented for ASan + UBSan and libFuzzer, the unit
#               tests and the bad-input corpus, and a 30-second smoke run of each fuzzer
#               (clang is installed by scripts/install-deps.sh)
# Both are idempotent: a second run installs nothing and rebuilds only what changed.

BUILD_DIR ?= build/release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=

.PHONY: all deps configure build demo test unit-test samples bench clean sanitize-build sanitize fuzz fuzz-smoke

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: deps $(BUILD_DIR)/CMakeCache.txt

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The demo builds only what it runs: the program with its libraries, and the OpenImageIO module
# (a PNG needs none, but the EXR or TIFF a newcomer tries next does). make test builds everything.
demo: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target patchlight patchlight_oiio
	$(BUILD_DIR)/patchlight render -o teapot.png

test: unit-test sanitize fuzz-smoke

unit-test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

# The lecture notes retold on the teapot: every scene of samples/scenes and a contact sheet.
samples: build
	samples/render_samples.sh $(BUILD_DIR)/samples $(BUILD_DIR)/patchlight

bench: build
	$(BUILD_DIR)/bench/patchlight_bench

clean:
	rm -rf $(BUILD_DIR)

# Sanitizers: the unit tests and the bad-input corpus under ASan + UBSan, in the one instrumented
# clang build that also holds the fuzzers (CMakePresets.json "sanitize", build/sanitize).
# SANITIZE_FILTER narrows the gtest run; the unit tests run as $(JOBS) gtest shards at once
# (GTEST_TOTAL_SHARDS), each shard's failures printed, the run failing if any shard fails.
SANITIZE_FILTER ?= *
# OpenCASCADE's own process-lifetime allocations are suppressed (tests/lsan.supp says why).
SANITIZER_ENV := ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
sanitize-build: deps
	cmake --preset sanitize
	cmake --build --preset sanitize -j $(JOBS)

sanitize: sanitize-build
	@set -e; pids=""; \
	for shard in $$(seq 0 $$(($(JOBS) - 1))); do \
	  $(SANITIZER_ENV) GTEST_TOTAL_SHARDS=$(JOBS) GTEST_SHARD_INDEX=$$shard \
	    build/sanitize/tests/unit_tests --gtest_filter='$(SANITIZE_FILTER)' --gtest_brief=1 \
	    >build/sanitize/unit_tests.shard$$shard.log 2>&1 & pids="$$pids $$!"; \
	done; \
	failed=0; shard=0; for pid in $$pids; do \
	  if ! wait $$pid; then failed=1; echo "unit_tests shard $$shard of $(JOBS) failed:"; \
	    tail -n 60 build/sanitize/unit_tests.shard$$shard.log; fi; shard=$$((shard + 1)); \
	done; \
	grep -h -E '^\[  (PASSED|FAILED)  \]' build/sanitize/unit_tests.shard*.log || true; \
	exit $$failed
	$(SANITIZER_ENV) \
	  python3 tests/bad_inputs/run_bad_inputs.py build/sanitize/patchlight

# Fuzzing: each libFuzzer target for FUZZ_SECONDS, $(JOBS) at a time, seeded from
# fuzz/corpus/<reader> (fuzz/run_fuzzers.sh). Findings land in build/sanitize/fuzz/findings.
# The targets are built in the sanitizer build (clang, which scripts/install-deps.sh installs).
FUZZ_SECONDS ?= 300
FUZZ_DIR := build/sanitize/fuzz
FUZZERS := bpt_reader:bpt obj_cage_reader:obj obj_freeform_reader:freeform scene_file:scene
fuzz: sanitize-build
	fuzz/run_fuzzers.sh $(FUZZ_DIR) $(FUZZ_SECONDS) $(JOBS) $(FUZZERS)

# The 30-second smoke run of each fuzzer that `make test` includes.
fuzz-smoke:
	$(MAKE) fuzz FUZZ_SECONDS=30
