find_package(GTest REQUIRED)
find_package(benchmark QUIET)

# Folder of test data produced at build time (rendered sequences etc.).
set(STEREOTRACK_TEST_DATA_DIR ${CMAKE_BINARY_DIR}/test-data)
file(MAKE_DIRECTORY ${STEREOTRACK_TEST_DATA_DIR})
# Debian's opencv-doc sample data (real images), see scripts/deps/base.txt.
set(STEREOTRACK_OPENCV_SAMPLES /usr/share/doc/opencv-doc/examples/data CACHE PATH
    "OpenCV sample data folder")

# One folder per stage or kind of test; each owns its CMakeLists.txt.
set(STEREOTRACK_TEST_DIRS core vision capture gpio track stereo link render app vm bench fuzz
    accuracy)
foreach(dir IN LISTS STEREOTRACK_TEST_DIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
