# GigE Vision (and USB3 Vision) cameras through Aravis 0.8 (st::capture_aravis, capnet).
# Built where libaravis-dev is installed (scripts/deps/gige.txt).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ARAVIS QUIET IMPORTED_TARGET aravis-0.8)
endif()
if(ARAVIS_FOUND)
  st_add_library(capture_aravis SOURCES aravis_source.cpp
    DEPS st::capture PRIVATE_DEPS PkgConfig::ARAVIS)
else()
  message(STATUS "capture: Aravis source not built (needs libaravis-dev)")
endif()
