# aarch64 cross build (Debian multiarch): unit tests, SIMD (NEON/SVE) paths included,
# under qemu-aarch64; then the board in the loop (label vm): the aarch64 stereotrackd
# on the emulated Cortex-A72 board with two vivid cameras and vcan0 (tests/app,
# board_loop_test.cpp).
set -euo pipefail
scripts/cross-build.sh cross-aarch64
build=build/cross-aarch64
mapfile -t targets < <(scripts/test-targets.sh "$build" vm)
if [ ${#targets[@]} -eq 0 ]; then
  echo "no vm tests configured in $build" >&2
  exit 1
fi
ninja -C "$build" -j"$(nproc)" "${targets[@]}"
ctest --test-dir "$build" -L vm --output-on-failure --no-tests=error
