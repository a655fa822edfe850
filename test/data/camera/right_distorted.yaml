image_width: 64
image_height: 48
camera_name: right
camera_matrix:
  rows: 3
  cols: 3
  data: [41.0, 0.0, 31.0, 0.0, 41.5, 23.0, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.28, 0.09, 0.0, 0.001, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [40.0, 0.0, 31.5, -4.8, 0.0, 40.0, 23.5, 0.0, 0.0, 0.0, 1.0, 0.0]
