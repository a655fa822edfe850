# One detected face (sigma_robot face_detector, docs/perception.md).
sensor_msgs/RegionOfInterest box   # bounding box in the image
geometry_msgs/Point position       # face centre in the camera optical frame [m] (header.frame_id)
float32 score                      # p(face|A,D) for the skin method (0..1), 1 for the cascade
