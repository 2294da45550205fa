# Host release build; every test label (unit, differential, vm, gige, accuracy, ...).
set -euo pipefail
cmake --preset release -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
cmake --build --preset release -j"$(nproc)"
ctest --preset release
