find_package(hwy REQUIRED)

st_add_library(vision
  SOURCES colour_model.cpp class_mask.cpp classifier.cpp
          classify_scalar.cpp classify_hwy.cpp morphology.cpp labeler.cpp segmenter.cpp subpixel.cpp
          blob.cpp
          teach.cpp
  DEPS st::core
  PRIVATE_DEPS hwy::hwy)
# SSE4 / AVX2 / AVX-512 on x86 and NEON on ARM (the boards are Cortex-A72); SSSE3 and the
# SVE family are left out: the former is superseded, the latter untested on our targets.
set_source_files_properties(classify_hwy.cpp PROPERTIES COMPILE_DEFINITIONS
  "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128)")

if(STEREOTRACK_WITH_OPENCV)
  add_executable(stereotrack-vision-demo vision_demo.cpp)
  target_link_libraries(stereotrack-vision-demo PRIVATE st::vision ${OpenCV_LIBS}
                        stereotrack_build_flags)
endif()
