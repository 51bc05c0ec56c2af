# Kinevo — the two commands of the README's Quick start, and a few more.
#   make run    installs what is missing, builds, opens the demo project
#   make test   installs what is missing, builds, runs the whole test suite
# Everything goes through CMake with Ninja into build/<config>.

JOBS ?= $(shell nproc)
DEMO ?= assets/demo/demo.kinevo
CMAKE_FLAGS ?=

.PHONY: run test deps build build-asan bench demo variants format clean monkey

deps:
	@bash scripts/install-deps.sh

build/release/build.ninja:
	cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: deps build/release/build.ninja
	cmake --build build/release -j $(JOBS)

build/asan/build.ninja:
	cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKINEVO_SANITIZE=ON \
	  -DKINEVO_BUILD_BENCH=OFF $(CMAKE_FLAGS)

build-asan: deps build/asan/build.ninja
	cmake --build build/asan -j $(JOBS)

# Builds only the executables, so the first `make run` does not wait for the
# test suite and benchmarks to compile.
run: deps build/release/build.ninja
	cmake --build build/release -j $(JOBS) --target kinevo-cli $$(cmake --build build/release --target help | grep -q '^kinevo:' && echo kinevo)
	@bash scripts/run.sh $(DEMO)

test: deps
	@bash scripts/test.sh

bench: build
	@bash scripts/bench.sh

# The editor monkey for as long as asked (tests/ui/monkey_test.cmake):
#   make monkey STEPS=10000 SEED=3
STEPS ?= 10000
SEED ?= 1
monkey: build
	cmake -DKINEVO=$(CURDIR)/build/release/app/kinevo -DPROJECT=$(abspath $(DEMO)) -DSCRIPT=$(CURDIR)/tests/ui/monkey.script \
	  -DOUT_DIR=$(CURDIR)/build/monkey -DSEED=$(SEED) -DSTEPS=$(STEPS) -DSESSION_TIMEOUT=86400 \
	  -P tests/ui/monkey_test.cmake

demo: build
	build/release/assets/kinevo-make-demo $(DEMO)

variants: build
	build/release/assets/kinevo-make-demo --variants tests/data/learn/humanoid_variants.kinevo

format:
	@git ls-files '*.h' '*.cpp' | xargs clang-format -i

clean:
	rm -rf build
