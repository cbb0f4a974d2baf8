# patchlight's entry point. The two commands of the README's Quick start:
#   make demo   install what is missing, build Release, render the built-in teapot to teapot.png
#   make test   install what is missing, build Release, run the whole test suite through ctest
# Both are idempotent: a second run installs nothing and rebuilds only what changed.

BUILD_DIR ?= build/release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=

.PHONY: all deps configure build demo test bench clean

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: deps $(BUILD_DIR)/CMakeCache.txt

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	$(BUILD_DIR)/patchlight render -o teapot.png

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

bench: build
	$(BUILD_DIR)/patchlight_bench

clean:
	rm -rf $(BUILD_DIR)
