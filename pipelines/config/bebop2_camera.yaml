# Parrot Bebop2 front camera, 856x480, from the YoloTag prototype's calibration
# (ROS camera_info / camera_calibration format; plumb_bob = k1 k2 p1 p2 k3).
image_width: 856
image_height: 480
camera_name: bebop2_front
camera_matrix:
  rows: 3
  cols: 3
  data: [537.292878, 0.0, 427.331854,
         0.0, 527.000348, 240.226888,
         0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.004974, -0.000130, -0.001212, 0.002192, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [537.292878, 0.0, 427.331854, 0.0,
         0.0, 527.000348, 240.226888, 0.0,
         0.0, 0.0, 1.0, 0.0]
