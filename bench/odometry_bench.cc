// odometry_bench: visual odometry time per frame (the features are extracted beforehand and
// not timed), and the whole front end (SIFT stereo + VO) per frame, on simulator frames of
// the office world along the loop path. One JSON line per case.
//
//   odometry_bench [--frames N] [--resolution WxH]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/pose.h"
#include "features/sift_stereo_matcher.h"
#include "odometry/visual_odometry.h"
#include "sim/stereo_renderer.h"
#include "sim/world.h"

#ifndef SIGMA_SOURCE_DIR
#define SIGMA_SOURCE_DIR "."
#endif

namespace {
double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

int main(int argc, char** argv) {
  int frames = 40;
  std::vector<std::pair<int, int>> sizes{{320, 240}, {640, 480}};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--frames") frames = std::max(2, std::stoi(argv[i + 1]));
    else if (a == "--resolution") {
      int w = 0, h = 0;
      if (std::sscanf(argv[i + 1], "%dx%d", &w, &h) == 2) sizes = {{w, h}};
    }
  }
  try {
    const std::string root = SIGMA_SOURCE_DIR;
    const sigma::sim::World world = sigma::sim::loadWorld(root + "/worlds/office.yaml");
    const auto path = sigma::sim::loadPath(root + "/worlds/paths/office_loop50.csv");
    for (const auto& [w, h] : sizes) {
      const auto cam = sigma::StereoCamera::fromFov(w, h, 66.0 * M_PI / 180.0, 0.12);
      sigma::sim::StereoRenderer renderer(world, cam, {});
      const sigma::SiftStereoMatcher matcher;
      // Drive along the first path segment, 0.1 m and 1 degree per frame.
      const Eigen::Vector2d a = path[0], d = (path[1] - path[0]).normalized();
      const double yaw0 = std::atan2(d.y(), d.x());
      std::vector<sigma::StereoFrame> fr;
      double features_ms = 0;
      for (int k = 0; k < frames; ++k) {
        const Eigen::Vector2d p = a + 0.1 * k * d;
        Eigen::Isometry3d T = sigma::poseFromXYYaw(p.x(), p.y(), yaw0 + 0.0175 * k);
        T.translation().z() = 1.0;
        T.linear() = T.linear() * sigma::baseToOptical();
        cv::Mat l, r;
        renderer.render(T, 0.0, &l, &r);
        const auto t0 = std::chrono::steady_clock::now();
        fr.push_back(matcher.match(l, r, cam));
        features_ms += msSince(t0);
      }
      sigma::VisualOdometry vo(cam);
      double vo_ms = 0;
      int ok = 0, matches = 0, inliers = 0;
      for (int k = 1; k < frames; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        const sigma::MotionEstimate m = vo.estimate(fr[k - 1], fr[k]);
        vo_ms += msSince(t0);
        ok += m.ok();
        matches += m.matches;
        inliers += m.inliers;
      }
      const int n = frames - 1;
      std::printf("{\"bench\":\"odometry_vo\",\"width\":%d,\"height\":%d,\"frames\":%d,"
                  "\"ok\":%d,\"mean_matches\":%.1f,\"mean_inliers\":%.1f,\"vo_ms_per_frame\":%.2f,"
                  "\"features_ms_per_frame\":%.2f,\"front_end_ms_per_frame\":%.2f}\n",
                  w, h, n, ok, double(matches) / n, double(inliers) / n, vo_ms / n,
                  features_ms / frames, features_ms / frames + vo_ms / n);
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "odometry_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
