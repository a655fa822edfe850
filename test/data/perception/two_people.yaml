# Face detector rostest world: a bare room, two people facing the robot (start at the origin
# looking along +x) at 2.1 m and 2.7 m, and one in a skin-hued (coral) shirt with its back
# turned (no face to see; the shirt is far too big for a face).
name: two_people
floor: {min: [-2, -4], max: [8, 4]}
walls:
  - {from: [7, -4], to: [7, 4]}
start: [0, 0, 0]
people:
  - {at: [2.2, 0.3], yaw: 180, height: 1.75, clothing: [225, 0.6], skin: [11, 0.5]}
  - {at: [2.8, -0.9], yaw: 170, height: 1.65, clothing: [35, 0.3], skin: [13, 0.55]}
  - {at: [4.0, 1.5], yaw: 0, height: 1.8, clothing: [8, 0.45]}
