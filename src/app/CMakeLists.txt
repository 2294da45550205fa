# The appliance: the stereotrackd service and the stereotrack command-line tool, wiring
# every stage together. The library part (st::app) holds what both programs share and
# what the tests in tests/app exercise.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
find_package(Threads REQUIRED)

configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/app/version.h @ONLY)

st_add_library(app
  SOURCES config.cpp log.cpp notify.cpp pipeline.cpp stages.cpp test_pattern_source.cpp
          text_sinks.cpp
  DEPS st::core Threads::Threads
  PRIVATE_DEPS PkgConfig::TOMLPLUSPLUS PkgConfig::LIBSYSTEMD)
target_include_directories(stereotrack_app PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Stages are wired in as they exist in the tree.
if(TARGET st::vision)
  target_sources(stereotrack_app PRIVATE vision_processor.cpp)
  target_link_libraries(stereotrack_app PRIVATE st::vision)
  target_compile_definitions(stereotrack_app PRIVATE STEREOTRACK_HAVE_VISION)
  if(TARGET st::stereo)
    target_link_libraries(stereotrack_app PRIVATE st::stereo)
    target_compile_definitions(stereotrack_app PRIVATE STEREOTRACK_HAVE_STEREO)
  endif()
endif()

add_executable(stereotrackd stereotrackd.cpp)
target_link_libraries(stereotrackd PRIVATE st::app stereotrack_build_flags)
install(TARGETS stereotrackd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR} COMPONENT runtime)

add_executable(stereotrack stereotrack.cpp)
target_link_libraries(stereotrack PRIVATE st::app stereotrack_build_flags)
install(TARGETS stereotrack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
