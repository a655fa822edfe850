// The visual_odometry node's parameter names (cfg/VisualOdometry.cfg) -> VisualOdometryParams,
// for parameter files in the offline tools (common/param_file.h).
#pragma once
#include "common/param_file.h"
#include "odometry/visual_odometry.h"

namespace sigma {
ParamTable visualOdometryParamTable(VisualOdometryParams* p);
}  // namespace sigma
