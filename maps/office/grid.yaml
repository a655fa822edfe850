image: grid.pgm
resolution: 0.15
origin: [-0.6, -0.45, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
