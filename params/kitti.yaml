# A car with KITTI's stereo rig (1226 x 370 grey, 10 Hz, baseline 0.54 m, 1.0-1.4 m per
# frame): one platform file with a section per node (launch: <rosparam file=... />; tools:
# --params params/kitti.yaml). Measured in docs/robustness.md (KITTI).
sift_stereo:
  max_disparity: 200        # nearest point fx * b / 200 = 1.9 m (default 96: 4 m)
  first_octave: 0           # SIFT from the 1226 x 370 image itself, not cv::SIFT's doubled
                            # 2452 x 740: front end 4.6x faster, end drift 0.63 % -> 0.51 %
visual_odometry:
  frame_rate: 10.0
  max_speed: 30.0           # [m/s] 108 km/h
  max_angular_speed: 1.5    # [rad/s] a car turns slowly
  max_depth: 25.0           # [m] ~47 baselines: farther, the depth std (> 0.5 m at 0.35 px
                            # disparity noise) biases the scale (end drift 0.91 % -> 0.63 %)
sigma_slam:
  max_new_depth: 25.0       # [m] as VO's max_depth (the 0.54 m baseline reaches far)
  planar: false             # the road climbs 1.2 m over the 60 m: not a plane
