# armhf (ARMv7 hard-float) cross build: unit tests under qemu-arm.
set -euo pipefail
scripts/cross-build.sh cross-armhf
