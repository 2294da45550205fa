find_package(hwy REQUIRED)
# Vision tests. The unit test needs no OpenCV (it also runs under qemu-aarch64 in the
# cross builds); the differential and accuracy tests use OpenCV / real images.
st_add_test(vision_unit_test
  SOURCES classifier_test.cpp simd_test.cpp morphology_test.cpp labeler_test.cpp
          segmenter_test.cpp
  DEPS st::vision hwy::hwy LABELS unit)
# Its own binary: it replaces the global operator new to count allocations.
st_add_test(vision_no_alloc_test SOURCES no_alloc_test.cpp DEPS st::vision LABELS unit)

if(STEREOTRACK_WITH_OPENCV)
  st_add_test(vision_differential_test SOURCES differential_test.cpp
              DEPS st::vision ${OpenCV_LIBS} LABELS differential TIMEOUT 300)
  target_compile_definitions(vision_differential_test PRIVATE
    STEREOTRACK_OPENCV_SAMPLES="${STEREOTRACK_OPENCV_SAMPLES}")
endif()

if(STEREOTRACK_WITH_OPENCV)
  st_add_test(vision_accuracy_test SOURCES accuracy_test.cpp
              DEPS st::vision ${OpenCV_LIBS} LABELS accuracy)
  target_compile_definitions(vision_accuracy_test PRIVATE
    STEREOTRACK_OPENCV_SAMPLES="${STEREOTRACK_OPENCV_SAMPLES}")
endif()
