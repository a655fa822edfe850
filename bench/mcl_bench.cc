// sigma-MCL benchmark: ms per filter update (correspondences by kd-tree, dual proposal with
// k = 100 candidates, motion/dual sampling, weighting, resampling, estimate; SIFT extraction
// excluded) on a synthetic room map (15,000 landmarks like the office truth maps, ~280
// features/frame, 20 % wrong correspondences), tracking after a global start, with the time
// per stage. One JSON object per line.
//   rosrun sigma_robot mcl_bench [frames=60] [seed=1] [--particles 100,500,5000]
//                                [--landmarks 15000[,...]] [--threads 0]
// Baselines measured in the same run on the same data:
//  - every case runs once more with threads = 1 (bit-identical particles):
//    "vs_1_thread" = wall time all cores / one thread (< 1: the parallel loops pay);
//  - per map size, OpenCV's cv::FlannBasedMatcher (4 kd-trees, 64 checks, k = 2) over the
//    same map and frames: "correspondences_vs_opencv_flann".
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>

#include "bench_util.h"
#include "common/stage_timer.h"
#include "mcl/sigma_mcl.h"
#include "mcl/synthetic_scene.h"

using namespace sigma;
using namespace sigma::mcl;

using namespace sigma::bench;  // cpuMs, identical, parseList, FilterRun

namespace {

struct RunResult : FilterRun {
  double err = 0;
};

RunResult runFilter(const std::shared_ptr<const LandmarkMap>& map, int n, uint64_t seed,
                    int threads, const std::vector<StereoFrame>& fs,
                    const std::vector<MotionInput>& us, const std::vector<Eigen::Isometry3d>& truth) {
  MclParams p;
  p.particles = n;
  p.seed = seed;
  p.threads = threads;
  p.correspondences.threads = threads;
  p.dual.threads = threads;
  SigmaMcl mcl(map, p);
  RunResult res;
  StageTimes scratch;
  std::vector<double> ms;
  const int frames = static_cast<int>(fs.size());
  for (int k = 0; k < frames; ++k) {
    mcl.setStageTimes(k > 0 ? &res.stages : &scratch);  // the global start is not tracking
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpuMs();
    mcl.update(fs[k], us[k]);
    const auto t1 = std::chrono::steady_clock::now();
    if (k > 0) {
      res.cpu += (cpuMs() - c0) / (frames - 1);
      ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    res.err = (mcl.meanPose().translation() - truth[k].translation()).norm();
  }
  res.setTimes(ms);
  res.particles = mcl.particles();
  return res;
}

// OpenCV FLANN over the map's keys: ms per frame for the k = 2 queries of all features.
double openCvFlannMs(const std::vector<Landmark>& lms, const std::vector<StereoFrame>& fs) {
  cv::Mat train(static_cast<int>(lms.size()), 128, CV_32F);
  for (int i = 0; i < train.rows; ++i)
    for (int k = 0; k < 128; ++k) train.at<float>(i, k) = lms[i].descriptor[k];
  const auto t0 = std::chrono::steady_clock::now();
  cv::FlannBasedMatcher fm(cv::makePtr<cv::flann::KDTreeIndexParams>(4),
                           cv::makePtr<cv::flann::SearchParams>(64));
  fm.add(std::vector<cv::Mat>{train});
  fm.train();
  const double build = std::chrono::duration<double, std::milli>(
                           std::chrono::steady_clock::now() - t0).count();
  (void)build;  // the map's kd-tree is built once at load; only the queries are per frame
  double ms = 0;
  for (size_t k = 1; k < fs.size(); ++k) {
    cv::Mat q(static_cast<int>(fs[k].features.size()), 128, CV_32F);
    for (int i = 0; i < q.rows; ++i)
      for (int j = 0; j < 128; ++j) q.at<float>(i, j) = fs[k].features[i].descriptor[j];
    std::vector<std::vector<cv::DMatch>> knn;
    const auto t1 = std::chrono::steady_clock::now();
    fm.knnMatch(q, knn, 2);
    ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  }
  return ms / (fs.size() - 1);
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 60;
  uint64_t seed = 1;
  std::vector<int> particle_counts{100, 500, 5000}, landmark_counts{15000};
  int threads = 0, positional = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--particles" && i + 1 < argc) particle_counts = parseList(argv[++i]);
    else if (a == "--landmarks" && i + 1 < argc) landmark_counts = parseList(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (positional == 0 && a[0] != '-') frames = std::max(3, std::atoi(argv[i])), ++positional;
    else if (positional == 1 && a[0] != '-') seed = std::strtoull(argv[i], nullptr, 10), ++positional;
    else {
      std::fprintf(stderr, "mcl_bench: unknown argument %s\nusage: mcl_bench [frames] [seed] "
                   "[--particles N,..] [--landmarks N,..] [--threads T]\n", a.c_str());
      return 2;
    }
  }
  for (const int n_lms : landmark_counts) {
    std::mt19937_64 rng(seed);
    SyntheticRoom room;
    room.wall_landmarks = n_lms * 4 / 5;
    room.furniture_landmarks = n_lms - room.wall_landmarks;
    const auto lms = makeRoomLandmarks(room, rng);
    std::shared_ptr<const LandmarkMap> map = LandmarkMap::fromLandmarks(lms, "synthetic room");
    const auto traj = planarLoop(room, frames);
    Matrix6d S = Matrix6d::Zero();
    S.diagonal() << 3e-5, 3e-5, 3e-5, 1e-4, 1e-4, 1e-4;
    std::vector<StereoFrame> fs;
    std::vector<MotionInput> us;
    std::vector<Eigen::Isometry3d> truth;
    for (int k = 0; k < frames; ++k) {
      fs.push_back(renderSyntheticView(lms, traj[k].pose, SyntheticView{}, traj[k].t, rng));
      us.push_back(motionFromVo(noisyVo(traj[k ? k - 1 : 0].pose, traj[k].pose, S, rng)));
      truth.push_back(traj[k].pose);
    }
    const double flann_ms = openCvFlannMs(lms, fs);
    for (int n : particle_counts) {
      const RunResult r = runFilter(map, n, seed, threads, fs, us, truth);
      const RunResult one = runFilter(map, n, seed, 1, fs, us, truth);
      const double div = frames - 1;
      const double corr = r.stages.ms("correspondences") / div;
      const double dual = r.stages.ms("dual_proposal") / div;
      const double filter = (r.stages.ms("proposal") + r.stages.ms("weights") +
                             r.stages.ms("resample") + r.stages.ms("estimate")) / div;
      std::printf("{\"bench\": \"mcl_update\", \"particles\": %d, \"frames\": %d, "
                  "\"features_per_frame\": %zu, \"map_landmarks\": %zu, \"threads\": %d, "
                  "\"ms_per_update_mean\": %.3f, \"ms_per_update_p95\": %.3f, "
                  "\"cpu_ms_per_update_mean\": %.3f, \"ms_correspondences\": %.3f, "
                  "\"ms_dual_proposal\": %.3f, \"ms_filter\": %.3f, \"stages_ms\": {%s}, "
                  "\"ms_per_update_1_thread\": %.3f, \"stages_ms_1_thread\": {%s}, "
                  "\"vs_1_thread\": %.3f, \"same_particles_as_1_thread\": %s, "
                  "\"opencv_flann_ms\": %.3f, \"correspondences_vs_opencv_flann\": %.3f, "
                  "\"final_position_error_m\": %.4f}\n",
                  n, frames - 1, fs[0].features.size(), lms.size(), threads, r.mean, r.p95, r.cpu,
                  corr, dual, filter, r.stages.json("", div).c_str(), one.mean,
                  one.stages.json("", div).c_str(), r.mean / one.mean,
                  identical(r.particles, one.particles) ? "true" : "false", flann_ms,
                  corr / flann_ms, r.err);
      std::fflush(stdout);
    }
  }
  return 0;
}
