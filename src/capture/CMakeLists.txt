# Capture: camera sources behind FrameSource (frame_source.h) and the stereo pairing
# stage. st::capture is hardware-free and builds everywhere (also in cross builds
# without OpenCV); each camera backend is its own library, built where its package is.

# Pairing and its statistics (capnet).
st_add_library(capture SOURCES skew_stats.cpp stereo_pairer.cpp DEPS st::core)
