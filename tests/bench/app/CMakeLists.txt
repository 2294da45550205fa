if(TARGET st::app AND STEREOTRACK_WITH_OPENCV)
  st_add_benchmark(app_bench SOURCES app_bench.cpp DEPS st::app ${OpenCV_LIBS})
endif()
