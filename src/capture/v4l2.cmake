# V4L2 source (st::capture_v4l2): USB/UVC and any V4L2 capture driver, mmap streaming,
# MJPEG decoded with libjpeg-turbo. Linux only; needs linux-libc-dev and libturbojpeg.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(TURBOJPEG QUIET IMPORTED_TARGET libturbojpeg)
endif()
if(TURBOJPEG_FOUND AND EXISTS ${CMAKE_SYSROOT}/usr/include/linux/videodev2.h)
  st_add_library(capture_v4l2
    SOURCES v4l2_device.cpp v4l2_controls.cpp v4l2_source.cpp jpeg_decoder.cpp
    DEPS st::core PRIVATE_DEPS PkgConfig::TURBOJPEG)
else()
  message(STATUS "capture: V4L2 source not built (needs libturbojpeg0-dev, linux-libc-dev)")
endif()
