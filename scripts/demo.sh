#!/usr/bin/env bash
# The README's main job: installs what is needed, builds the stereotrack tool and runs
# the full pipeline (capture -> pairing -> colour segmentation -> stereo triangulation)
# on the built-in default sequence: five coloured targets circling 1-1.5 m in front of
# a generated stereo rig. Prints one JSON object per frame pair with each target's 3-D
# position in metres (left camera frame), its centroids in both images, state and
# confidence. Extra arguments go to `stereotrack demo` (e.g. --frames 300 --format csv).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)" --target stereotrack
exec build/release/src/app/stereotrack demo "$@"
