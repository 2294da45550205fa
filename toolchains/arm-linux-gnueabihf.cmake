# Cross toolchain for 32-bit ARM Linux with hardware float (armhf: ARMv7-A + VFPv3-D16,
# NEON optional at run time) using Debian's g++-arm-linux-gnueabihf and multiarch
# libraries (pkg:armhf in /usr/lib/arm-linux-gnueabihf). Tests run under qemu-arm.
set(ST_CROSS_TRIPLE arm-linux-gnueabihf)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(ST_QEMU qemu-arm)
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch.cmake)
