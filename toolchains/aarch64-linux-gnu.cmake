# Cross toolchain for 64-bit ARM Linux (Raspberry Pi 4/5, generic Cortex-A boards) using
# Debian's cross compiler (g++-aarch64-linux-gnu) and multiarch libraries (pkg:arm64 in
# /usr/lib/aarch64-linux-gnu). No absolute paths outside the Debian layout, so the same
# file works on any Debian/Ubuntu host with the packages in scripts/deps/cross.txt.
# Tests run on the host under qemu-user through CMAKE_CROSSCOMPILING_EMULATOR.
set(ST_CROSS_TRIPLE aarch64-linux-gnu)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(ST_QEMU qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch.cmake)
