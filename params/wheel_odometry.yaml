# The wheel-odometry model of the simulated differential-drive base (and a well-calibrated
# indoor base like the thesis' one): how much the visual_odometry node trusts odom -> base_link
# when it bridges a VO gap or fuses the two (odometry/motion_source.h; amcl's odom_alpha1..4,
# variance per squared rotation / translation of one frame step). Loaded by
# launch/pipeline.launch after visual_odometry.yaml, and by the offline tools with
# --params (vo_offline, slam_offline; bench/eval_robustness.py passes it).
#
# Why not amcl's defaults (0.2 / 0.05 / 0.2 / 0.01, the code's defaults for an unknown robot):
# they say a 6-degree step is good to +-2.7 degrees (1 sigma). The simulator's base
# (src/sim/diff_drive.h) drifts as random walks of 0.02 rad/sqrt(rad), 0.02 m/sqrt(m) and
# 0.01 rad/sqrt(m) plus the evaluation's 1 % / 2 % scale errors: +-0.4 degrees on that step.
# With amcl's alphas σSLAM's proposal spread each particle by that much on every bridged frame;
# with no landmark in view (a turn in place before a blank wall) resampling kept a random one
# and the map turned with it: office_sparse seed 1, ATE 0.96 m against VO's 0.13 m. With the
# values below (about twice the base's true spread): 0.091 m (docs/robustness.md).
# Calibrate your own robot's (e.g. drive a square, compare with VO or a tracker) before
# copying these.
visual_odometry:
  odom_alpha1: 0.01    # rotation variance per rotation^2
  odom_alpha2: 0.005   # rotation variance per translation^2 [rad^2/m^2]
  odom_alpha3: 0.01    # translation variance per translation^2
  odom_alpha4: 0.001   # translation variance per rotation^2 [m^2/rad^2]
