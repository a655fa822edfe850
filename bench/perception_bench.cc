// perception_bench: face detection per 320x240 frame (skin model of Appendix A, and the Haar
// cascade), the steps of the skin detector, SGBM stereo depth, and one people-map update, on
// seeded reception frames looking at people (rendered beforehand, not timed). One JSON line
// per case; medians and means over the frames and repeats.
//   perception_bench [--frames N] [--repeats R]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "common/pose.h"
#include "common/timing.h"
#include "perception/cascade_face_detector.h"
#include "perception/face_detector.h"
#include "perception/people_map.h"
#include "perception/stereo_depth.h"
#include "sim/stereo_renderer.h"
#include "sim/true_grid.h"
#include "sim/world.h"

#ifndef SIGMA_SOURCE_DIR
#define SIGMA_SOURCE_DIR "."
#endif

namespace sp = sigma::perception;

namespace {
void report(const char* name, std::vector<double> ms, int frames) {
  std::sort(ms.begin(), ms.end());
  double mean = 0;
  for (double v : ms) mean += v;
  mean /= ms.size();
  std::printf("{\"bench\": \"perception\", \"case\": \"%s\", \"resolution\": \"320x240\", "
              "\"frames\": %d, \"ms_median\": %.3f, \"ms_mean\": %.3f, \"ms_max\": %.3f}\n",
              name, frames, ms[ms.size() / 2], mean, ms.back());
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
  int frames = 40, repeats = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--frames") frames = std::max(1, std::stoi(argv[i + 1]));
    else if (a == "--repeats") repeats = std::max(1, std::stoi(argv[i + 1]));
  }
  try {
    const sigma::sim::World world =
        sigma::sim::loadWorld(std::string(SIGMA_SOURCE_DIR) + "/worlds/reception.yaml");
    const sigma::StereoCamera cam = sigma::StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
    sigma::sim::StereoRenderer r(world, cam);
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> U(0, 1);
    std::vector<cv::Mat> L, R, D, C;
    std::vector<Eigen::Isometry3d> poses;
    while (static_cast<int>(C.size()) < frames) {  // 2 m in front of a random person
      const size_t i = static_cast<size_t>(U(rng) * world.people.size()) % world.people.size();
      Eigen::Vector3d c, rr, u, n;
      world.faceEllipse(i, 0, &c, &rr, &u, &n);
      const Eigen::Vector3d eye(c.x() + 2 * n.x(), c.y() + 2 * n.y(), 1.2);
      if (world.collides(eye.x(), eye.y(), 0.25, 2.0)) continue;
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = Eigen::AngleAxisd(std::atan2(-n.y(), -n.x()), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(-0.15, Eigen::Vector3d::UnitY()) * sigma::baseToOptical();
      T.translation() = eye;
      cv::Mat l, rt, d, col;
      r.render(T, 0, &l, &rt, &d, &col);
      L.push_back(l);
      R.push_back(rt);
      D.push_back(d);
      C.push_back(col);
      poses.push_back(T);
    }
    const sp::Intrinsics K{cam.fx, cam.fy, cam.cx, cam.cy};
    sp::FaceDetector det;
    sp::FaceDetectorParams params;
    std::vector<double> t_skin, t_prob, t_filter, t_comp, t_casc, t_sgbm, t_map;
    for (int rep = 0; rep < repeats; ++rep)
      for (int f = 0; f < frames; ++f) {
        auto t0 = std::chrono::steady_clock::now();
        det.detect(C[f], D[f], K, nullptr, &poses[f]);
        t_skin.push_back(sigma::msSince(t0));
        t0 = std::chrono::steady_clock::now();
        const cv::Mat prob = sp::skinProbability(C[f], params.skin);
        t_prob.push_back(sigma::msSince(t0));
        t0 = std::chrono::steady_clock::now();
        const cv::Mat filt = sp::majorityFilter(prob > params.skin_threshold, 7);
        t_filter.push_back(sigma::msSince(t0));
        t0 = std::chrono::steady_clock::now();
        sp::components(filt, D[f], 49);
        t_comp.push_back(sigma::msSince(t0));
      }
    report("skin_detect", t_skin, frames);
    report("skin_probability", t_prob, frames);
    report("majority_filter_7x7", t_filter, frames);
    report("components_depth", t_comp, frames);
    sp::CascadeFaceDetector cascade;
    for (int f = 0; f < frames; ++f) {
      const auto t0 = std::chrono::steady_clock::now();
      cascade.detect(C[f], D[f], K);
      t_casc.push_back(sigma::msSince(t0));
    }
    report("cascade_detect_haar_default", t_casc, frames);
    for (int f = 0; f < frames; ++f) {
      const auto t0 = std::chrono::steady_clock::now();
      sp::stereoDepth(L[f], R[f], cam.fx, cam.baseline);
      t_sgbm.push_back(sigma::msSince(t0));
    }
    report("sgbm_depth", t_sgbm, frames);
    const sigma::sim::TrueGrid tg = sigma::sim::trueGrid(world);
    sp::Grid g;
    g.width = tg.width;
    g.height = tg.height;
    g.resolution = tg.resolution;
    g.origin_x = tg.origin_x;
    g.origin_y = tg.origin_y;
    g.cells = tg.cells;
    sp::PeopleMap map(g);
    for (int rep = 0; rep < repeats; ++rep)
      for (int f = 0; f < frames; ++f) {
        const auto t0 = std::chrono::steady_clock::now();
        map.update(0.1 * (rep * frames + f), C[f], D[f], K, poses[f]);
        t_map.push_back(sigma::msSince(t0));
      }
    report("people_map_update", t_map, frames);
    std::vector<double> t_cl;
    for (int k = 0; k < 10; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      map.clusters();
      t_cl.push_back(sigma::msSince(t0));
    }
    report("people_map_clusters", t_cl, 10);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "perception_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
