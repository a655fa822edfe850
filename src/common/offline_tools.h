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

// Ground-truth path length and the distance between the estimated and the true end pose (the
// last estimate with a ground-truth pose at its stamp) of a trajectory: end drift.
struct EndDrift {
  double distance = 0;   // [m] along the ground truth, first to last matched stamp
  double end_error = 0;  // [m]
  int matched = 0;       // estimates with a ground-truth pose
  double percent() const { return distance > 0 ? 100.0 * end_error / distance : 0; }
};
inline EndDrift endDrift(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt) {
  EndDrift d;
  const StampedPose* first = nullptr;
  const StampedPose* last_est = nullptr;
  const StampedPose* last_gt = nullptr;
  for (const auto& e : est)
    if (const StampedPose* g = poseAt(gt, e.t)) {
      if (!first) first = g;
      last_est = &e;
      last_gt = g;
      ++d.matched;
    }
  if (!first) return d;
  for (size_t i = 1; i < gt.size(); ++i)
    if (gt[i].t > first->t - 1e-9 && gt[i].t <= last_gt->t + 1e-9 && gt[i - 1].t >= first->t - 1e-9)
      d.distance += (gt[i].pose.translation() - gt[i - 1].pose.translation()).norm();
  d.end_error = (last_est->pose.translation() - last_gt->pose.translation()).norm();
  return d;
}

}  // namespace sigma
