// The sigma_slam node's parameter names (cfg/SigmaSlam.cfg and the nodelet's start-up
// parameters) -> SlamParams, for parameter files in the offline tools (common/param_file.h).
#pragma once
#include "common/param_file.h"
#include "slam/sigma_slam.h"

namespace sigma {
namespace slam {
ParamTable slamParamTable(SlamParams* p);
}  // namespace slam
}  // namespace sigma
