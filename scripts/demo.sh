#!/usr/bin/env bash
# The README's main job: installs what is needed, builds, and runs the vision demo on a
# real image (Debian's opencv-doc smarties.png): one click per candy colour teaches the
# colour classes, the segmenter finds the candies and prints their blobs. Extra
# arguments go to the demo (an image path, x,y clicks, --out annotated.png).
# (Until the daemon's `stereotrack demo` replaces it.)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)"
exec build/release/src/vision/stereotrack-vision-demo "$@"
