# Google Benchmark programs, one sub-folder per stage (vision, capture, track, app).
# They are built with the tests but never run as tests: numbers come from running them
# by hand on a quiet machine (docs/PERFORMANCE.md gives each command). A smoke run
# with a tiny --benchmark_min_time keeps them from rotting (label "bench").
option(STEREOTRACK_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
if(NOT STEREOTRACK_BUILD_BENCHMARKS)
  return()  # e.g. sanitizer builds, whose timings mean nothing
endif()
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: benchmarks are not built")
  return()
endif()

function(st_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark stereotrack_build_flags)
  add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.001)
  set_tests_properties(${name}_smoke PROPERTIES LABELS "bench" TIMEOUT 300)
endfunction()

file(GLOB bench_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT bench_dirs)
foreach(dir IN LISTS bench_dirs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
