# patchlight's entry point. The two commands of the README's Quick start:
#   make demo   install what is missing, build Release (only the program and the OpenImageIO
#               module, not the tests, benchmarks and examples), render the built-in teapot to teapot.png
#   make test   install what is missing, build Release, run the whole test suite through ctest,
#               then the unit tests and the bad-input corpus under ASan + UBSan, and a 30-second
#               smoke run of each fuzzer (clang is installed by scripts/install-deps.sh)
# Both are idempotent: a second run installs nothing and rebuilds only what changed.

BUILD_DIR ?= build/release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=

.PHONY: all deps configure build demo test unit-test samples bench clean sanitize fuzz fuzz-smoke

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: deps $(BUILD_DIR)/CMakeCache.txt

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The demo builds only what it runs: the program with its libraries, and the OpenImageIO and
# OpenEXR modules (a PNG needs none, but the EXR or TIFF a newcomer tries next does). make test
# builds everything.
demo: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target patchlight patchlight_oiio patchlight_exr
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

# Sanitizers: the unit tests and the bad-input corpus under ASan + UBSan
# (CMakePresets.json "sanitize", build/sanitize). SANITIZE_FILTER narrows the gtest run.
SANITIZE_FILTER ?= *
# OpenCASCADE's own process-lifetime allocations are suppressed (tests/lsan.supp says why).
SANITIZER_ENV := ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
sanitize: deps
	cmake --preset sanitize
	cmake --build --preset sanitize -j $(JOBS)
	$(SANITIZER_ENV) \
	  build/sanitize/tests/unit_tests --gtest_filter='$(SANITIZE_FILTER)' --gtest_brief=1
	$(SANITIZER_ENV) \
	  python3 tests/bad_inputs/run_bad_inputs.py build/sanitize/patchlight

# Fuzzing: each libFuzzer target for FUZZ_SECONDS, seeded from fuzz/corpus/<reader>
# (copied to build/fuzz/corpus so the repository's seeds stay small). Findings land in
# build/fuzz/findings. Needs clang (scripts/install-deps.sh installs it).
FUZZ_SECONDS ?= 300
FUZZERS := bpt_reader:bpt obj_cage_reader:obj obj_freeform_reader:freeform scene_file:scene
fuzz: deps
	cmake --preset fuzz
	cmake --build --preset fuzz -j $(JOBS)
	@mkdir -p build/fuzz/findings
	@set -e; for pair in $(FUZZERS); do \
	  name=$${pair%%:*}; seeds=$${pair##*:}; \
	  mkdir -p build/fuzz/corpus/$$seeds; cp -n fuzz/corpus/$$seeds/* build/fuzz/corpus/$$seeds/; \
	  echo "fuzz_$$name: $(FUZZ_SECONDS) s"; \
	  build/fuzz/fuzz/fuzz_$$name build/fuzz/corpus/$$seeds -max_total_time=$(FUZZ_SECONDS) \
	    -max_len=65536 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
	    -artifact_prefix=build/fuzz/findings/$$name- >build/fuzz/findings/$$name.log 2>&1 \
	    || { tail -n 40 build/fuzz/findings/$$name.log; exit 1; }; \
	  grep -E '^(Done|stat::number_of_executed_units)' build/fuzz/findings/$$name.log || true; \
	done

# The 30-second smoke run of each fuzzer that `make test` includes when clang is available.
fuzz-smoke:
	$(MAKE) fuzz FUZZ_SECONDS=30
