# libcamera source (st::capture_libcamera): MIPI CSI sensors behind the board's ISP,
# and anything else libcamera drives (vimc in the tests). Built where libcamera-dev is.
# libcamera itself runs in st-libcamera-helper, a child of the stereotrack process
# (libcamera_protocol.h says why); the library only talks to it, so it does not link
# libcamera.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LIBCAMERA QUIET IMPORTED_TARGET libcamera)
endif()
if(LIBCAMERA_FOUND)
  add_executable(st_libcamera_helper libcamera_helper.cpp)
  set_target_properties(st_libcamera_helper PROPERTIES OUTPUT_NAME st-libcamera-helper)
  target_link_libraries(st_libcamera_helper PRIVATE st::core PkgConfig::LIBCAMERA
    stereotrack_build_flags)
  install(TARGETS st_libcamera_helper
    RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/stereotrack COMPONENT runtime)

  st_add_library(capture_libcamera SOURCES libcamera_source.cpp DEPS st::core)
  target_compile_definitions(stereotrack_capture_libcamera PRIVATE
    ST_LIBCAMERA_HELPER_BUILT="$<TARGET_FILE:st_libcamera_helper>"
    ST_LIBCAMERA_HELPER_INSTALLED="${CMAKE_INSTALL_FULL_LIBEXECDIR}/stereotrack/st-libcamera-helper")
  add_dependencies(stereotrack_capture_libcamera st_libcamera_helper)
else()
  message(STATUS "capture: libcamera source not built (needs libcamera-dev)")
endif()
