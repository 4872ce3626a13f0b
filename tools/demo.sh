#!/usr/bin/env bash
# Installs what is missing, builds, and runs the demo on the default scene. With no display it
# renders the default scene headless to a PNG and says where.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
"$here/tools/setup.sh" "$here/build"
exec "$here/build/hybrid" demo "$here/content/scenes/default.json" "$@"
