find_package(hwy REQUIRED)
# Vision tests. The unit test needs no OpenCV (it also runs under qemu-aarch64 in the
# cross builds); the differential and accuracy tests use OpenCV / real images.
st_add_test(vision_unit_test
  SOURCES classifier_test.cpp simd_test.cpp morphology_test.cpp labeler_test.cpp
          segmenter_test.cpp
  DEPS st::vision hwy::hwy LABELS unit)
