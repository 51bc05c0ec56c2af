#!/usr/bin/env bash
# The whole test suite: a Release build (unit tests, tool tests, editor
# sessions), the headless editor's tests in a tree without GLFW and Vulkan,
# every test not labelled `slow` again under AddressSanitizer +
# UndefinedBehaviorSanitizer with leak checking, then the
# fuzzers of every file format (but Assimp's, tests/fuzz/targets.sh) for a fixed time each, from the committed corpus
# (tests/fuzz/run_fuzzers.sh, FUZZ_SECONDS). Prints CTest's summary for each
# and exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${JOBS:-$(nproc)}

configure() {  # configure DIR ARGS...
  local dir=$1; shift
  # An existing tree is configured again when one of the -DNAME=VALUE options
  # differs from its cache (e.g. a build/asan made before the editor joined it).
  local stale=0 arg
  [ -f "$dir/build.ninja" ] || stale=1
  for arg in "$@"; do
    [[ $arg == -D*=* ]] || continue
    arg=${arg#-D}
    grep -q "^${arg%%=*}:[A-Z]*=${arg#*=}\$" "$dir/CMakeCache.txt" 2> /dev/null || stale=1
  done
  [ $stale -eq 0 ] || cmake -S . -B "$dir" -G Ninja "$@" > "$dir.configure.log" 2>&1 \
    || { cat "$dir.configure.log"; exit 1; }
}
mkdir -p build

echo "== Release build"
configure build/release -DCMAKE_BUILD_TYPE=Release
cmake --build build/release -j "$jobs"

echo "== ASan + UBSan build"
# The editor is in the sanitizer tree too: its unit tests, the offscreen
# renderer on lavapipe and the Xvfb sessions run under ASan + UBSan.
configure build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKINEVO_SANITIZE=ON -DKINEVO_BUILD_BENCH=OFF \
  -DKINEVO_BUILD_EDITOR=ON
cmake --build build/asan -j "$jobs"

echo "== Headless editor (no window stack)"
# kinevo_editor must build and pass its tests where GLFW and Vulkan are
# missing: a tree that cannot find them builds only the editor's tests.
# -O1: this tree proves the editor builds and passes without the window
# stack; its tests take seconds, so it need not pay -O3's compile time.
configure build/headless -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG" -DKINEVO_BUILD_BENCH=OFF \
  -DCMAKE_DISABLE_FIND_PACKAGE_glfw3=ON -DCMAKE_DISABLE_FIND_PACKAGE_Vulkan=ON
if grep -q "^kinevo:" <(ninja -C build/headless -t targets all 2> /dev/null); then
  echo "test.sh: build/headless has the kinevo editor although GLFW and Vulkan are disabled"
  exit 1
fi
headless_tests=$(ninja -C build/headless -t targets all | sed -n 's/^\(editor_[a-z0-9_]*_test\):.*/\1/p')
cmake --build build/headless -j "$jobs" --target $headless_tests

status=0
echo "== Tests (headless editor)"
ctest --test-dir build/headless --output-on-failure -j "$jobs" -L editor || status=1

echo "== Tests (Release)"
ctest --test-dir build/release --output-on-failure -j "$jobs" || status=1

echo "== Tests (ASan + UBSan)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build/asan --output-on-failure -j "$jobs" -LE slow || status=1

echo "== Fuzzing (libFuzzer + ASan + UBSan, ${FUZZ_SECONDS:-8} s per target, from the committed corpus)"
JOBS=$jobs tests/fuzz/run_fuzzers.sh || status=1

if [ $status -eq 0 ]; then echo "test.sh: all suites passed"; else echo "test.sh: FAILURES above"; fi
exit $status
