if(NOT STEREOTRACK_WITH_OPENCV)
  return()
endif()
st_add_benchmark(vision_bench SOURCES vision_bench.cpp DEPS st::vision ${OpenCV_LIBS})
target_compile_definitions(vision_bench PRIVATE
  STEREOTRACK_OPENCV_SAMPLES="${STEREOTRACK_OPENCV_SAMPLES}")
