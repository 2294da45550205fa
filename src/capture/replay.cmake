# Replay of recordings as FrameSources / StereoSources (st::replay, capnet). PGM/PPM
# folders work in every build; other image formats and video files need OpenCV
# (imgcodecs, videoio), which cross builds may leave out.
st_add_library(replay
  SOURCES netpbm.cpp image_file_decoder.cpp replay_source.cpp image_folder_source.cpp
          stereo_replay.cpp
  DEPS st::capture)
if(STEREOTRACK_WITH_OPENCV)
  target_sources(stereotrack_replay PRIVATE video_file_source.cpp)
  target_compile_definitions(stereotrack_replay PRIVATE STEREOTRACK_REPLAY_OPENCV=1)
  target_link_libraries(stereotrack_replay PRIVATE opencv_core opencv_imgcodecs opencv_videoio)
endif()
