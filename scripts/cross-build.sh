#!/usr/bin/env bash
# Cross-builds one ARM preset (cross-aarch64 or cross-armhf) and runs its unit tests
# under qemu-user (the toolchain file sets CMAKE_CROSSCOMPILING_EMULATOR).
# To keep CI short it builds only what the unit tests need plus the programs
# (stereotrackd, stereotrack) rather than everything (benchmarks are skipped: timings
# under emulation mean nothing). Usage: scripts/cross-build.sh PRESET [EXTRA TARGETS...]
set -euo pipefail
preset=$1
shift
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build=build/$preset
# Without debug info: a third of the compile time, and nothing here reads it.
cmake --preset "$preset" -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG" >/dev/null

# The executables of the unit-labelled tests, as build-tree paths ninja can build.
mapfile -t targets < <(scripts/test-targets.sh "$build" unit)
for program in stereotrackd stereotrack "$@"; do
  # programs that do not exist yet (stages still landing) are skipped
  if ninja -C "$build" -t query "$program" >/dev/null 2>&1; then
    targets+=("$program")
  fi
done
if [ ${#targets[@]} -eq 0 ]; then
  echo "no unit tests configured in $build" >&2
  exit 1
fi
echo "building ${#targets[@]} targets for $preset"
ninja -C "$build" -j"$(nproc)" "${targets[@]}"
ctest --preset "$preset"
