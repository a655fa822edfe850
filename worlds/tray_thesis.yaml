# Tray camera scene of the thesis' example (§2.6): 34 % of the black tray covered with food,
# a hand passes over it (level stays 34 %), one item is taken (26 %), then the rest (no_food).
# Format: src/sim/tray_scene.h. Pixel counts (LINE_8 filled ellipses, 160 x 120 = 19200 px):
# item 0 1549 px (8.07 %), items 1-3 1663 + 1663 + 1657 px: 34.02 % in all, 25.95 % without 0.
size: [160, 120]
tray_grey: 15
noise: 2.0
hand_duration: 2.0
items:
  - {center: [40, 30], axes: [26, 18], color: [30, 0.7, 0.85]}   # orange pastry
  - {center: [115, 30], axes: [22, 23], color: [100, 0.6, 0.6]}  # green salad
  - {center: [40, 88], axes: [23, 22], color: [0, 0.7, 0.7]}     # tomato bites
  - {center: [115, 90], axes: [28, 18], color: [45, 0.3, 0.9]}   # bread
hands: [4.0]          # a hand passes at 3-5 s without taking anything
takes:
  - {time: 8.0, item: 0}    # 34 % -> 26 %
  - {time: 11.0, item: 1}
  - {time: 12.5, item: 2}
  - {time: 14.0, item: 3}   # empty: no_food
