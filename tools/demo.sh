#!/usr/bin/env bash
# Installs what is missing, builds, and runs the demo: the marble course (content/game/course.json).
# With no display it renders the course headless to a PNG and says where.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
"$here/tools/setup.sh" "$here/build"
exec "$here/build/hybrid" demo "$here/content/game/course.json" "$@"
