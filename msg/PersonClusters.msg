# People (groups) on the floor: cluster centres in header.frame_id (map) and their weights
# (people-map mass; 1 per person for the simulator's ground truth /sim/people).
Header header
geometry_msgs/Point[] positions
float32[] weights
