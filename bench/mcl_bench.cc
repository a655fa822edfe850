// sigma-MCL benchmark: ms per filter update (correspondences by kd-tree, dual proposal with
// k = 100 candidates, motion/dual sampling, weighting, resampling, estimate; SIFT extraction
// excluded) on a synthetic room map (15,000 landmarks like the office truth maps, ~280
// features/frame, 20 % wrong correspondences), tracking after a global start, for 100 / 500 /
// 5,000 particles, with the time per stage. One JSON object per line.
//   rosrun sigma_robot mcl_bench [frames=60] [seed=1]
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "mcl/sigma_mcl.h"
#include "mcl/synthetic_scene.h"

using namespace sigma;
using namespace sigma::mcl;

// CPU time of this process [ms], summed over threads: the total work per update (robust to
// other load on a shared machine); ms_per_update_* is wall time (what a robot waits for).
static double cpuMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 60;
  const uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  std::mt19937_64 rng(seed);
  SyntheticRoom room;
  room.wall_landmarks = 12000;
  room.furniture_landmarks = 3000;
  const auto lms = makeRoomLandmarks(room, rng);
  auto map = LandmarkMap::fromLandmarks(lms, "synthetic room");
  const auto traj = planarLoop(room, frames);
  Matrix6d S = Matrix6d::Zero();
  S.diagonal() << 3e-5, 3e-5, 3e-5, 1e-4, 1e-4, 1e-4;
  std::vector<StereoFrame> fs;
  std::vector<MotionInput> us;
  for (int k = 0; k < frames; ++k) {
    fs.push_back(renderSyntheticView(lms, traj[k].pose, SyntheticView{}, traj[k].t, rng));
    us.push_back(motionFromVo(noisyVo(traj[k ? k - 1 : 0].pose, traj[k].pose, S, rng)));
  }
  for (int n : {100, 500, 5000}) {
    MclParams p;
    p.particles = n;
    p.seed = seed;
    SigmaMcl mcl(map, p);
    std::vector<double> ms;
    double err = 0, ms_corr = 0, ms_dual = 0, ms_filter = 0, cpu = 0;
    for (int k = 0; k < frames; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpuMs();
      const auto rep = mcl.update(fs[k], us[k]);
      const auto t1 = std::chrono::steady_clock::now();
      if (k > 0) {
        cpu += (cpuMs() - c0) / (frames - 1);
        ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        ms_corr += rep.ms_correspondences / (frames - 1);
        ms_dual += rep.ms_dual / (frames - 1);
        ms_filter += rep.ms_filter / (frames - 1);
      }
      err = (mcl.meanPose().translation() - traj[k].pose.translation()).norm();
    }
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    double mean = 0;
    for (double v : ms) mean += v / ms.size();
    std::printf("{\"bench\": \"mcl_update\", \"particles\": %d, \"frames\": %zu, "
                "\"features_per_frame\": %zu, \"map_landmarks\": %zu, \"ms_per_update_mean\": %.3f, "
                "\"ms_per_update_p95\": %.3f, \"cpu_ms_per_update_mean\": %.3f, \"ms_correspondences\": %.3f, \"ms_dual_proposal\": %.3f, "
                "\"ms_filter\": %.3f, \"final_position_error_m\": %.4f}\n",
                n, ms.size(), fs[0].features.size(), lms.size(), mean,
                sorted[std::min(sorted.size() - 1, size_t(0.95 * sorted.size()))], cpu, ms_corr,
                ms_dual, ms_filter, err);
    std::fflush(stdout);
  }
  return 0;
}
