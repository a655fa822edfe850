# visual_odometry parameters of the wheeled robot (simulator and the thesis' platform):
# loaded by launch/pipeline.launch into the node's private namespace, and by the offline
# tools with --params (vo_offline, slam_offline, mcl_offline). Names: cfg/VisualOdometry.cfg.
# A motion faster than max_speed / max_angular_speed over the frame interval is rejected as
# implausible (diverged); the defaults below keep 1 m / 0.6 rad per frame at 15 Hz.
visual_odometry:
  frame_rate: 15.0         # [Hz] camera rate (frame interval when stamps do not increase)
  max_speed: 15.0          # [m/s]
  max_angular_speed: 9.0   # [rad/s]
