// slam_filter_bench: sigma-SLAM's filter per frame by stage (associate, proposal, weights,
// resample, map update) on the synthetic room scenario (slam/synthetic_scenario.h: no images,
// so the front end is not in these numbers; slam_bench.py / kitti_bench.sh time the whole
// loop on real images), for each particle count and map size. One JSON line per case.
//
//   slam_filter_bench [--frames 100] [--particles 100,500,5000] [--landmarks 3000,...]
//                     [--threads 0] [--seed 1]
//
// Baseline measured in the same run: every case once more with threads = 1 ("vs_1_thread" =
// wall time on all cores / one thread; "same_particles_as_1_thread": the particle poses are
// bit-identical). landmarks = the room's points (the map grows to the ones seen).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "bench_util.h"
#include "common/stage_timer.h"
#include "slam/sigma_slam.h"
#include "slam/synthetic_scenario.h"

using namespace sigma;
using namespace sigma::slam;

using namespace sigma::bench;  // cpuMs, identical, parseList, FilterRun

namespace {

struct RunResult : FilterRun {
  double ate = 0;
  size_t landmarks = 0;
};

RunResult runFilter(const SyntheticScenario& sc, int n, int threads, uint64_t seed) {
  SlamParams p;
  p.particles = n;
  p.seed = seed;
  p.threads = threads;
  SigmaSlam slam(p, sc.frames.front().T_world_cam);
  RunResult res;
  slam.setStageTimes(&res.stages);
  std::vector<double> ms;
  const double c0 = cpuMs();
  for (const SyntheticFrame& f : sc.frames) {
    const auto t0 = std::chrono::steady_clock::now();
    slam.process(f.frame, f.vo);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                     .count());
  }
  res.cpu = (cpuMs() - c0) / ms.size();
  res.setTimes(ms);
  res.ate = ateRmse(sc.groundTruth(), slam.bestTrajectory());
  res.landmarks = slam.liveLandmarks();
  res.particles = slam.particlePoses();
  return res;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 100, threads = 0;
  uint64_t seed = 1;
  std::vector<int> particle_counts{100, 500, 5000}, landmark_counts{3000};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--frames") frames = std::max(5, std::atoi(argv[i + 1]));
    else if (a == "--particles") particle_counts = parseList(argv[i + 1]);
    else if (a == "--landmarks") landmark_counts = parseList(argv[i + 1]);
    else if (a == "--threads") threads = std::atoi(argv[i + 1]);
    else if (a == "--seed") seed = std::strtoull(argv[i + 1], nullptr, 10);
    else {
      std::fprintf(stderr, "slam_filter_bench: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  for (const int lms : landmark_counts) {
    SyntheticParams sp;
    sp.landmarks = lms;
    sp.frames_per_loop = 200;
    sp.loops = 1;
    sp.seed = seed;
    SyntheticScenario sc = makeSyntheticScenario(sp);
    if (static_cast<int>(sc.frames.size()) > frames) sc.frames.resize(frames);
    size_t features = 0;
    for (const auto& f : sc.frames) features += f.frame.features.size();
    for (const int n : particle_counts) {
      const RunResult r = runFilter(sc, n, threads, seed);
      const RunResult one = runFilter(sc, n, 1, seed);
      const double div = static_cast<double>(sc.frames.size());
      std::printf("{\"bench\":\"slam_filter\",\"particles\":%d,\"frames\":%zu,"
                  "\"room_landmarks\":%d,\"features_per_frame\":%.1f,\"map_landmarks\":%zu,"
                  "\"threads\":%d,\"ms_per_frame_mean\":%.3f,\"ms_per_frame_p95\":%.3f,"
                  "\"cpu_ms_per_frame\":%.3f,\"stages_ms\":{%s},\"ms_per_frame_1_thread\":%.3f,"
                  "\"stages_ms_1_thread\":{%s},\"vs_1_thread\":%.3f,"
                  "\"same_particles_as_1_thread\":%s,\"ate_rmse_m\":%.4f}\n",
                  n, sc.frames.size(), lms, features / div, r.landmarks, threads, r.mean, r.p95,
                  r.cpu, r.stages.json("", div).c_str(), one.mean,
                  one.stages.json("", div).c_str(), r.mean / one.mean,
                  identical(r.particles, one.particles) ? "true" : "false", r.ate);
      std::fflush(stdout);
    }
  }
  return 0;
}
