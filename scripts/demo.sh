#!/usr/bin/env bash
# The README's main job: installs what is needed, builds the stereotrack tool and runs
# the full pipeline (replay -> stereo pairing -> colour segmentation in search windows
# -> stereo undistortion/triangulation -> outputs) on the default sequence: src/render's
# "depth_sweep" scenario (red, green and blue balls moving from 0.5 m to 4 m in front
# of a distorted 12 cm stereo rig), rendered once into ~/.cache/stereotrack and replayed
# with its calibration. Prints one JSON object per frame pair with each target's 3-D
# position in metres (left camera frame), its centroids in both images, state and
# confidence, then (on stderr) the error against the renderer's ground truth. Extra
# arguments go to `stereotrack demo` (e.g. --frames 120 --format csv, --scenario NAME,
# --sequence test-pattern).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)" --target stereotrack
exec build/release/src/app/stereotrack demo "$@"
