%YAML:1.0
---
# The ideal rectified rig the test-pattern cameras render (src/app/test_pattern_source.h):
# 160x120, fx = fy = 128 px, principal point at the centre, no distortion, the right
# camera 0.1 m along the left camera's +x axis (X_right = X_left + T).
image_width: 160
image_height: 120
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 128., 0., 80., 0., 128., 60., 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 128., 0., 80., 0., 128., 60., 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -0.1, 0., 0. ]
