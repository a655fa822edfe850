// Helpers shared by the offline runners (vo_offline, slam_offline, mcl_offline, ...): timing,
// a progress bar on stderr, ground-truth lookup by stamp.
#pragma once
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/timing.h"
#include "common/tum_io.h"

namespace sigma {

// Redraws "\rTOOL [####....] done/total frames EXTRA" when the percentage changes (and at the
// end), so a log of stderr stays short.
inline void progressBar(const char* tool, size_t done, size_t total, const std::string& extra) {
  static long last_percent = -1;
  const long percent = total ? static_cast<long>(100 * done / total) : 100;
  if (percent == last_percent && done != total) return;
  last_percent = percent;
  const int width = 40;
  const int fill = total ? static_cast<int>(width * done / total) : width;
  std::fprintf(stderr, "\r%s [%s%s] %zu/%zu frames %s", tool, std::string(fill, '#').c_str(),
               std::string(width - fill, '.').c_str(), done, total, extra.c_str());
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

// The ground-truth pose at stamp t (nearest within 1 ms), or null.
inline const StampedPose* poseAt(const std::vector<StampedPose>& gt, double t) {
  const StampedPose* best = nullptr;
  for (const auto& p : gt)
    if (std::abs(p.t - t) <= 1e-3 && (!best || std::abs(p.t - t) < std::abs(best->t - t)))
      best = &p;
  return best;
}

}  // namespace sigma
