# ASan + UBSan debug build; the unit and differential tests must stay clean under it.
set -euo pipefail
# Line tables only (-g1): sanitizer reports keep file:line, the build is a fifth faster.
cmake --preset asan -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_FLAGS_DEBUG="-g1" -DCMAKE_C_FLAGS_DEBUG="-g1"
cmake --build --preset asan -j"$(nproc)"
ctest --preset asan
