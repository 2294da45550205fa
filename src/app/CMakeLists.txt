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
  DEPS st::core st::capture Threads::Threads
  PRIVATE_DEPS PkgConfig::TOMLPLUSPLUS PkgConfig::LIBSYSTEMD)
target_include_directories(stereotrack_app PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Stages are wired in as they exist in the tree.
if(TARGET st::vision)
  target_sources(stereotrack_app PRIVATE vision_processor.cpp taught_colour.cpp teach_command.cpp)
  target_link_libraries(stereotrack_app PRIVATE st::vision)
  target_compile_definitions(stereotrack_app PRIVATE STEREOTRACK_HAVE_VISION)
  if(TARGET st::track)
    target_link_libraries(stereotrack_app PRIVATE st::track)
    target_compile_definitions(stereotrack_app PRIVATE STEREOTRACK_HAVE_TRACK)
  endif()
  if(TARGET st::stereo)
    target_link_libraries(stereotrack_app PRIVATE st::stereo)
    target_compile_definitions(stereotrack_app PRIVATE STEREOTRACK_HAVE_STEREO)
  endif()
endif()

if(TARGET st::link)
  target_sources(stereotrack_app PRIVATE link_sinks.cpp)
  target_link_libraries(stereotrack_app PRIVATE st::link)
  target_compile_definitions(stereotrack_app PRIVATE STEREOTRACK_HAVE_LINK)
endif()
foreach(backend capture_v4l2:V4L2 capture_libcamera:LIBCAMERA capture_aravis:ARAVIS)
  string(REPLACE ":" ";" parts ${backend})
  list(GET parts 0 lib)
  list(GET parts 1 flag)
  if(TARGET st::${lib})
    target_link_libraries(stereotrack_app PRIVATE st::${lib})
    target_compile_definitions(stereotrack_app PRIVATE STEREOTRACK_HAVE_${flag})
  endif()
endforeach()

# Replay: the CLI (and the tests) link capnet's st::replay, which reads any image format
# and video through OpenCV. The daemon links the same replay sources built without
# OpenCV (PGM/PPM folders only): OpenCV's videoio/imgcodecs pull ~240 shared libraries
# into the process, 0.5 s of start-up and ~50 MiB of resident set, which would take the
# service past its memory budget for a feature a board never uses. A program picks the
# lean one with the target property STEREOTRACK_LEAN_REPLAY.
if(TARGET st::replay)
  target_compile_definitions(stereotrack_app PRIVATE STEREOTRACK_HAVE_REPLAY)
  get_target_property(replay_sources stereotrack_replay SOURCES)
  list(FILTER replay_sources EXCLUDE REGEX "video_file_source")
  list(TRANSFORM replay_sources PREPEND ${PROJECT_SOURCE_DIR}/src/capture/)
  add_library(stereotrack_replay_netpbm STATIC ${replay_sources})
  target_link_libraries(stereotrack_replay_netpbm PUBLIC st::capture PRIVATE stereotrack_build_flags)
  target_link_libraries(stereotrack_app PUBLIC
    $<IF:$<BOOL:$<TARGET_PROPERTY:STEREOTRACK_LEAN_REPLAY>>,stereotrack_replay_netpbm,st::replay>)
endif()

# The demo's default sequence is rendered in-process (src/render needs no OpenCV).
if(TARGET st::render AND TARGET st::replay)
  target_sources(stereotrack_app PRIVATE rendered_sequence.cpp)
  target_link_libraries(stereotrack_app PRIVATE st::render)
  target_compile_definitions(stereotrack_app PUBLIC STEREOTRACK_HAVE_RENDER)
endif()

add_executable(stereotrackd stereotrackd.cpp)
target_link_libraries(stereotrackd PRIVATE st::app stereotrack_build_flags)
set_target_properties(stereotrackd PROPERTIES STEREOTRACK_LEAN_REPLAY ON)
install(TARGETS stereotrackd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR} COMPONENT runtime)

add_executable(stereotrack stereotrack.cpp)
target_link_libraries(stereotrack PRIVATE st::app stereotrack_build_flags)
if(TARGET st::vision AND TARGET st::replay)
  target_link_libraries(stereotrack PRIVATE st::vision st::replay)
  target_compile_definitions(stereotrack PRIVATE STEREOTRACK_HAVE_TEACH)
endif()
if(TARGET st::calib)
  # calibration runs where OpenCV is (the host); the board only loads the files
  target_link_libraries(stereotrack PRIVATE st::calib)
  target_compile_definitions(stereotrack PRIVATE STEREOTRACK_HAVE_CALIB)
endif()
install(TARGETS stereotrack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
