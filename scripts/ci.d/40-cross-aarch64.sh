# aarch64 cross build (Debian multiarch): unit tests, SIMD (NEON/SVE) paths included,
# under qemu-aarch64.
set -euo pipefail
scripts/cross-build.sh cross-aarch64
