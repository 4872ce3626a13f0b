#!/usr/bin/env bash
# Rewrites tests/data/gltf_outcomes.tsv: for every glTF file under ../shared/assets, what the
# importer must do with it ("ok", or the exact error after the file name). Review the diff: each
# changed line is a changed behaviour.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
assets="$here/../shared/assets"
out="$here/tests/data/gltf_outcomes.tsv"
hybrid="${1:-$here/build/hybrid}"
tmp=$(mktemp)
(cd "$assets" && find gltf gltf-invalid \( -name '*.gltf' -o -name '*.glb' \) | LC_ALL=C sort) | while read -r f; do
  if msg=$("$hybrid" inspect "$assets/$f" 2>&1 >/dev/null); then
    printf '%s\tok\n' "$f"
  else
    printf '%s\t%s\n' "$f" "${msg#error: $assets/$f: }"
  fi
done > "$tmp"
mv "$tmp" "$out"
echo "wrote $out: $(grep -c $'\tok$' "$out") ok, $(grep -vc $'\tok$' "$out") refused"
