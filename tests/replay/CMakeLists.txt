st_add_test(replay_unit_test SOURCES netpbm_test.cpp image_folder_source_test.cpp
            stereo_replay_test.cpp DEPS st::replay LABELS unit)
if(STEREOTRACK_WITH_OPENCV)
  st_add_test(replay_differential_test SOURCES replay_differential_test.cpp
              DEPS st::replay ${OpenCV_LIBS} LABELS differential)
  target_compile_definitions(replay_differential_test PRIVATE
    STEREOTRACK_OPENCV_SAMPLES="${STEREOTRACK_OPENCV_SAMPLES}")
endif()
