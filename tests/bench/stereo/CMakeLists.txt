if(STEREOTRACK_WITH_OPENCV)
  st_add_benchmark(stereo_bench SOURCES stereo_bench.cpp DEPS st::stereo ${OpenCV_LIBS})
endif()
