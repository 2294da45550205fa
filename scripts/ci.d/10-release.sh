# Host release build; every test label (unit, differential, vm, gige, accuracy, ...).
set -euo pipefail
# CI builds without debug info (-g costs a third of the compile time here; CI needs only
# the verdict). Developer builds keep the preset's RelWithDebInfo -O2 -g.
cmake --preset release -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG"
cmake --build --preset release -j"$(nproc)"
ctest --preset release
