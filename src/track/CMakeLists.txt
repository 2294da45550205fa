# Multi-target tracking through crossings and overlaps (paper 1 §4), per camera, on the
# vision stage's segmenter. No OpenCV: it runs on the board and under qemu-user.
st_add_library(track
  SOURCES tracker.cpp tracker_merge.cpp motion_model.cpp overlap.cpp association.cpp metrics.cpp naive_tracker.cpp
  DEPS st::vision st::core)
