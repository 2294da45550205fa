find_package(hwy REQUIRED)

st_add_library(vision
  SOURCES colour_model.cpp pixel_colour.cpp class_mask.cpp classifier.cpp
          classify_scalar.cpp classify_simd.cpp morphology.cpp labeler.cpp segmenter.cpp
          teach.cpp
  DEPS st::core
  PRIVATE_DEPS hwy::hwy)
