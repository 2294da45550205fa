#!/usr/bin/env bash
# The README's main job: installs what is needed, builds, and runs the pipeline on the
# bundled default input.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)"
echo "(the demo program arrives with the vision core)"
