#!/usr/bin/env bash
# Builds the libFuzzer targets with clang and runs each for a bounded time, seeded from the
# project's scenes and the glTF files in ../shared/assets. A crash leaves its input in
# BUILD/crashes/ and fails; commit such inputs to tests/fuzz/regressions/<target>/ (the unit tests
# replay them). Usage: tools/fuzz.sh [SECONDS_EACH=60] [BUILD_DIR=build-fuzz]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-60}"
build="${2:-$here/build-fuzz}"
CC=clang CXX=clang++ cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHYBRID_FUZZ=ON >/dev/null
cmake --build "$build" --target fuzz_scene fuzz_gltf fuzz_vdb -j"$(nproc)" >/dev/null
mkdir -p "$build/corpus/scene" "$build/corpus/gltf" "$build/corpus/vdb" "$build/crashes"
cp "$here"/content/scenes/*.json "$here"/tests/data/bad_scenes/*.json "$build/corpus/scene/"
find "$here/../shared/assets" \( -name '*.gltf' -o -name '*.glb' \) -size -64k -exec cp {} "$build/corpus/gltf/" \; 2>/dev/null || true
cp "$here"/tests/data/gltf/*.gltf "$build/corpus/gltf/"
find "$here/../shared/assets" -name '*.vdb' -size -128k -exec cp {} "$build/corpus/vdb/" \; 2>/dev/null || true
for target in scene gltf vdb; do
  regressions="$here/tests/fuzz/regressions/$target"
  log="$build/fuzz_$target.log"
  # The VDB reader's child may ask for any size (a corrupt length): its allocations are its own.
  limits=(-rss_limit_mb=4096)
  [ "$target" = vdb ] && limits+=(-malloc_limit_mb=100000000)
  if ! "$build/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 "${limits[@]}" \
       -artifact_prefix="$build/crashes/$target-" -print_final_stats=1 \
       "$build/corpus/$target" "$regressions" >"$log" 2>&1; then
    tail -40 "$log"
    echo "fuzz: fuzz_$target found a crash: $(ls "$build/crashes" | head -3)"
    exit 1
  fi
  echo "fuzz: fuzz_$target: $(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$') inputs in ${seconds} s, no crash"
done
