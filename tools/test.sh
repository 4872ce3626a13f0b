#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (unit, render and CLI tests, with
# the Khronos validation layer on); then builds again with AddressSanitizer and
# UndefinedBehaviorSanitizer in a separate folder and runs the suite there too; then runs the
# libFuzzer targets for a minute each (tools/fuzz.sh). Any report fails.
# Usage: tools/test.sh [BUILD_DIR]   (the sanitizer build goes to BUILD_DIR-asan)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
"$here/tools/setup.sh" "$build"
(cd "$build" && ctest --output-on-failure -j"$(nproc)")

echo "test: sanitizer build in $build-asan"
cmake -S "$here" -B "$build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHYBRID_SANITIZE=ON >/dev/null
start=$(date +%s)
cmake --build "$build-asan" -j"$(nproc)" >/dev/null
(cd "$build-asan" &&
  LSAN_OPTIONS="suppressions=$here/tools/lsan.supp:print_suppressions=0" \
  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
  ctest --output-on-failure -j"$(nproc)")
echo "test: sanitizer build and run took $(( $(date +%s) - start )) s"

echo "test: fuzzers, 60 s each"
"$here/tools/fuzz.sh" 60 "$build-fuzz"
