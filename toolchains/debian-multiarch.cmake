# Shared part of the Debian multiarch cross toolchains; included by
# aarch64-linux-gnu.cmake and arm-linux-gnueabihf.cmake after they set ST_CROSS_TRIPLE,
# CMAKE_SYSTEM_PROCESSOR and ST_QEMU.
set(CMAKE_SYSTEM_NAME Linux)

find_program(CMAKE_C_COMPILER NAMES ${ST_CROSS_TRIPLE}-gcc-12 ${ST_CROSS_TRIPLE}-gcc REQUIRED)
find_program(CMAKE_CXX_COMPILER NAMES ${ST_CROSS_TRIPLE}-g++-12 ${ST_CROSS_TRIPLE}-g++ REQUIRED)

# Debian puts foreign-architecture libraries and headers under the ordinary prefix
# (/usr/lib/<triple>, /usr/include/<triple>) and the cross libc under /usr/<triple>.
# The sysroot stays "/" so those multiarch paths are searched, but only for libraries,
# headers and packages; programs are the host's.
set(CMAKE_LIBRARY_ARCHITECTURE ${ST_CROSS_TRIPLE})
set(CMAKE_FIND_ROOT_PATH /usr/${ST_CROSS_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

# pkg-config must see only the target architecture's .pc files, never the host's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/${ST_CROSS_TRIPLE}/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")

# Cross-built test programs run on the host under qemu-user; -L is where the emulated
# program's absolute paths (its dynamic loader /lib/ld-linux-*.so) are looked up first.
# When the multiarch libc6:<arch> is installed (the -dev:<arch> packages pull it in),
# its loader and libc are used as on the board ("-L /"). The cross toolchain's own copy
# under /usr/<triple> is a different Debian build (2.36-8cross1 vs 2.36-9+deb12uN):
# pairing that loader with the multiarch libc.so crashed every armhf program that
# started a thread, so /usr/<triple> is used only when no multiarch libc is there.
find_program(ST_QEMU_PROGRAM ${ST_QEMU})
if(ST_QEMU_PROGRAM)
  if(EXISTS /lib/${ST_CROSS_TRIPLE}/libc.so.6)
    set(CMAKE_CROSSCOMPILING_EMULATOR ${ST_QEMU_PROGRAM} -L /)
  else()
    set(CMAKE_CROSSCOMPILING_EMULATOR ${ST_QEMU_PROGRAM} -L /usr/${ST_CROSS_TRIPLE})
  endif()
endif()
