# ASan + UBSan debug build; the unit and differential tests must stay clean under it.
set -euo pipefail
# Line tables only (-g1): sanitizer reports keep file:line, the build is a fifth faster.
cmake --preset asan -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_FLAGS_DEBUG="-g1" -DCMAKE_C_FLAGS_DEBUG="-g1"
# Only what the asan test preset runs (unit|differential), named from the release build
# of stage 10 (the same CMake tree; ctest only knows a host test's executable once it is
# built): the VM, accuracy and integration tests are not built a second time.
targets=()
if [ -f build/release/CTestTestfile.cmake ]; then
  mapfile -t targets < <(scripts/test-targets.sh build/release "unit|differential")
fi
if [ ${#targets[@]} -gt 0 ]; then
  ninja -C build/asan -j"$(nproc)" "${targets[@]}"
else
  cmake --build --preset asan -j"$(nproc)"
fi
ctest --preset asan
