find_package(GTest REQUIRED)
find_package(benchmark QUIET)

# Folder of test data produced at build time (rendered sequences etc.).
set(STEREOTRACK_TEST_DATA_DIR ${CMAKE_BINARY_DIR}/test-data)
file(MAKE_DIRECTORY ${STEREOTRACK_TEST_DATA_DIR})
# Debian's opencv-doc sample data (real images), see scripts/deps/base.txt.
set(STEREOTRACK_OPENCV_SAMPLES /usr/share/doc/opencv-doc/examples/data CACHE PATH
    "OpenCV sample data folder")

# Every sub-folder with a CMakeLists.txt is a group of tests (one per stage or kind:
# core, vision, capture, vm, gige, track, stereo, link, app, bench, fuzz, ...).
file(GLOB test_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT test_dirs)
foreach(dir IN LISTS test_dirs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
