// Small helpers shared by the C++ benches (header-only, bench/ only).
#pragma once
#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <vector>

#include <Eigen/Geometry>

#include "common/stage_timer.h"

namespace sigma {
namespace bench {

// CPU time of this process [ms], summed over threads: the total work (robust to other load on
// a shared machine), next to the wall time a robot waits for.
inline double cpuMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// "100,500,5000" -> {100, 500, 5000}.
inline std::vector<int> parseList(const char* s) {
  std::vector<int> out;
  for (const char* p = s; *p;) {
    out.push_back(std::atoi(p));
    while (*p && *p != ',') ++p;
    if (*p == ',') ++p;
  }
  return out;
}

// Bit-identical particle poses (the 1-thread vs 2-thread checks of the benches).
inline bool identical(const std::vector<Eigen::Isometry3d>& a,
                      const std::vector<Eigen::Isometry3d>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (!(a[i].matrix().array() == b[i].matrix().array()).all()) return false;
  return true;
}

// One filter run of the σSLAM / σMCL benches: wall ms per step (mean, 95th percentile),
// CPU ms per step, the stage times and the final particles (for the 1-thread identity check).
struct FilterRun {
  double mean = 0, p95 = 0, cpu = 0;
  StageTimes stages;
  std::vector<Eigen::Isometry3d> particles;
  // mean and p95 from the per-step wall times.
  void setTimes(const std::vector<double>& ms) {
    if (ms.empty()) return;
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    mean = 0;
    for (double v : ms) mean += v / ms.size();
    p95 = sorted[std::min(sorted.size() - 1, size_t(0.95 * sorted.size()))];
  }
};

}  // namespace bench
}  // namespace sigma
