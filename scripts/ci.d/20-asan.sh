# ASan + UBSan debug build; the unit and differential tests must stay clean under it.
set -euo pipefail
cmake --preset asan -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
cmake --build --preset asan -j"$(nproc)"
ctest --preset asan
