// The visual_odometry node's parameter names (cfg/VisualOdometry.cfg) -> VisualOdometryParams,
// for parameter files in the offline tools (common/param_file.h).
#pragma once
#include "common/param_file.h"
#include "odometry/motion_source.h"
#include "odometry/visual_odometry.h"

namespace sigma {
// With `source` also the node's wheel-odometry parameters (use_wheel_odometry,
// fuse_wheel_odometry, wheel_gate_chi2, vo_covariance_scale, odom_alpha1..4,
// odom_min_rot_sigma, odom_min_trans_sigma): the platform's odometry model.
ParamTable visualOdometryParamTable(VisualOdometryParams* p, MotionSourceParams* source = nullptr);
}  // namespace sigma
