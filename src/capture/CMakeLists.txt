# Capture: camera sources behind FrameSource (frame_source.h) and the stereo pairing
# stage. st::capture is hardware-free and builds everywhere (also in cross builds
# without OpenCV); each camera backend is its own library, built where its package is.
find_package(Threads REQUIRED)

# Pairing, its statistics, and the stereo sources built on it (capnet).
st_add_library(capture
  SOURCES skew_stats.cpp stereo_pairer.cpp paired_stereo_source.cpp side_by_side_source.cpp
  DEPS st::core Threads::Threads)

# Replay of recordings as FrameSources / StereoSources (capnet). PGM/PPM folders work
# in every build; other image formats and video files need OpenCV (imgcodecs, videoio),
# which cross builds may leave out.
st_add_library(replay
  SOURCES netpbm.cpp image_file_decoder.cpp replay_source.cpp image_folder_source.cpp
          stereo_replay.cpp
  DEPS st::capture)
if(STEREOTRACK_WITH_OPENCV)
  target_sources(stereotrack_replay PRIVATE video_file_source.cpp)
  target_compile_definitions(stereotrack_replay PRIVATE STEREOTRACK_REPLAY_OPENCV=1)
  target_link_libraries(stereotrack_replay PRIVATE opencv_core opencv_imgcodecs opencv_videoio)
endif()
