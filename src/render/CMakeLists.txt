# Synthetic stereo renderer: ray-cast scenes with exact ground truth (see docs/TRACKING.md).
# The library needs no OpenCV so that the daemon's demo and the cross builds can render
# in-process; only the command-line tool (PNG output) uses OpenCV.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
st_add_library(render
  SOURCES ray_table.cpp scene.cpp motion.cpp stereo_renderer.cpp scenarios_body.cpp
          scenarios_objects.cpp scenario.cpp truth_io.cpp
  DEPS st::core Eigen3::Eigen)

if(STEREOTRACK_WITH_OPENCV)
  add_executable(stereotrack-render tools/render_main.cpp)
  target_link_libraries(stereotrack-render PRIVATE st::render ${OpenCV_LIBS}
    stereotrack_build_flags)
  install(TARGETS stereotrack-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Test infrastructure that must stay quick in the Debug/ASan build too: Eigen at -O0 is
# some 30x slower, which turned seconds of rendering into minutes. Sanitizers still apply.
target_compile_options(stereotrack_render PRIVATE $<$<CONFIG:Debug>:-O2>)
