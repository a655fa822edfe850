image_width: 64
image_height: 48
camera_name: left
camera_matrix:
  rows: 3
  cols: 3
  data: [42.0, 0.0, 32.0, 0.0, 42.5, 24.0, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.3, 0.1, 0.001, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [0.9998000066665778, 0.0, 0.01999866669333308, 0.0, 1.0, 0.0, -0.01999866669333308, 0.0, 0.9998000066665778]
projection_matrix:
  rows: 3
  cols: 4
  data: [40.0, 0.0, 31.5, 0.0, 0.0, 40.0, 23.5, 0.0, 0.0, 0.0, 1.0, 0.0]
