# libcamera source (st::capture_libcamera): MIPI CSI sensors behind the board's ISP,
# and anything else libcamera drives (vimc in the tests). Built where libcamera-dev is.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LIBCAMERA QUIET IMPORTED_TARGET libcamera)
endif()
if(LIBCAMERA_FOUND)
  st_add_library(capture_libcamera SOURCES libcamera_source.cpp
    DEPS st::core PRIVATE_DEPS PkgConfig::LIBCAMERA)
else()
  message(STATUS "capture: libcamera source not built (needs libcamera-dev)")
endif()
