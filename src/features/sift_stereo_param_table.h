// The sift_stereo node's parameter names (cfg/SiftStereo.cfg) -> SiftStereoParams, for
// parameter files in the offline tools (common/param_file.h).
#pragma once
#include "common/param_file.h"
#include "features/sift_stereo_matcher.h"

namespace sigma {
ParamTable siftStereoParamTable(SiftStereoParams* p);
}  // namespace sigma
