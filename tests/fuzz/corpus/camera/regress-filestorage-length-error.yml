%YAML:1.0
---
nr_of_frames: 2
image_width: 640
image_height: 480
flags: 0
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 0
   cols: 1
   : tdd
   data: [ -0.1, 0.01, 0., 0., 0. ]
avg_reprojection_error: 0.2
