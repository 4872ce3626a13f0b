#!/usr/bin/env bash
# Rewrites tests/render/golden/*.png from the current build. Look at each one before committing.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
cmake --build "$build" --target render_tests -j"$(nproc)"
HYBRID_UPDATE_GOLDENS=1 "$build/tests/render_tests" --gtest_filter='*Golden*'
