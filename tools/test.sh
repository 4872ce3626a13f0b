#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (unit and render tests, with the
# Khronos validation layer on). Usage: tools/test.sh [BUILD_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
"$here/tools/setup.sh" "$build"
cd "$build"
ctest --output-on-failure -j"$(nproc)"
