# HOMER's people database for the `office` world (issue 15 item 1; thesis §4.2: every person
# has two searchable locations, the hand-entered table). Poses in `map` [x, y, yaw_deg], where
# the robot stops to face the person (free space, ≥ 0.8 m from walls and boxes of office.yaml).
# home: where the messenger waits for senders. appearance: what the simulator draws
# (body texture, height) and the face detector's colour cue (shirt).
world: office
home: [8.0, 5.0, 180]
people:
  - name: alice
    appearance: {body: textures/cloth_1.png, shirt: red, height: 1.65}
    locations: [[3.5, 7.5, 180], [12.0, 15.0, 0]]
  - name: bob
    appearance: {body: textures/cloth_2.png, shirt: blue, height: 1.80}
    locations: [[12.0, 3.0, 0], [4.0, 17.0, 90]]
  - name: carol
    appearance: {body: textures/cloth_3.png, shirt: green, height: 1.70}
    locations: [[14.0, 7.5, 90], [17.2, 12.0, 90]]
  - name: dave
    appearance: {body: textures/cloth_4.png, shirt: yellow, height: 1.75}
    locations: [[5.0, 2.5, 270], [10.0, 18.0, 90]]
