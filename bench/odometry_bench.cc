// odometry_bench: the front end (SIFT stereo + visual odometry) per frame by stage, on
// simulator frames of the office world along the loop path, one JSON line per image size,
// with OpenCV baselines measured in the same run on the same data:
//   extract       the matcher's left + right SIFT   vs cv::SIFT::detectAndCompute (left only)
//   frame_match   VO's descriptor index + mutual    vs cv::BFMatcher(L2).knnMatch(k = 2)
//   vo_solve      essential RANSAC + LM + checks    vs cv::solvePnPRansac (iterative, 100 it.)
// (the baselines do less than the stages they are set against: they are floors, the ratios
// *_vs_opencv say how far above the floor a stage is).
//
//   odometry_bench [--frames N] [--resolution WxH[,WxH...]]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/pose.h"
#include "common/stage_timer.h"
#include "common/timing.h"
#include "features/sift_stereo_matcher.h"
#include "odometry/visual_odometry.h"
#include "sim/stereo_renderer.h"
#include "sim/world.h"

#ifndef SIGMA_SOURCE_DIR
#define SIGMA_SOURCE_DIR "."
#endif

namespace {

using Clock = std::chrono::steady_clock;

cv::Mat descriptorsOf(const sigma::StereoFrame& f) {
  cv::Mat d(static_cast<int>(f.features.size()), 128, CV_32F);
  for (int i = 0; i < d.rows; ++i)
    for (int k = 0; k < 128; ++k) d.at<float>(i, k) = f.features[i].descriptor[k];
  return d;
}

// OpenCV's floor for frame matching and for the motion solve on the same pair of frames.
void openCvBaselines(const sigma::StereoFrame& prev, const sigma::StereoFrame& cur,
                     const sigma::StereoCamera& cam, double* match_ms, double* pnp_ms) {
  const cv::Mat dp = descriptorsOf(prev), dc = descriptorsOf(cur);
  auto t0 = Clock::now();
  cv::BFMatcher bf(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  if (!dp.empty() && !dc.empty()) bf.knnMatch(dc, dp, knn, 2);
  *match_ms += sigma::msSince(t0);
  std::vector<cv::Point3f> obj;
  std::vector<cv::Point2f> img;
  for (const auto& m : knn)
    if (m.size() == 2 && m[0].distance < 0.8f * m[1].distance) {
      const auto& a = prev.features[m[0].trainIdx];
      const auto& b = cur.features[m[0].queryIdx];
      obj.emplace_back(a.P.x(), a.P.y(), a.P.z());
      img.emplace_back(b.u_left, b.v_left);
    }
  if (obj.size() < 6) return;
  const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  t0 = Clock::now();
  cv::solvePnPRansac(obj, img, K, cv::noArray(), rvec, tvec, false, 100, 2.0f, 0.99);
  *pnp_ms += sigma::msSince(t0);
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 40;
  std::vector<std::pair<int, int>> sizes{{320, 240}, {640, 480}, {1241, 376}};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--frames") frames = std::max(2, std::stoi(argv[i + 1]));
    else if (a == "--resolution") {
      sizes.clear();
      const std::string s = argv[i + 1];
      for (size_t pos = 0; pos < s.size();) {
        size_t e = s.find(',', pos);
        if (e == std::string::npos) e = s.size();
        int w = 0, h = 0;
        if (std::sscanf(s.substr(pos, e - pos).c_str(), "%dx%d", &w, &h) == 2) sizes.push_back({w, h});
        pos = e + 1;
      }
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
      const sigma::SiftStereoParams& fp = matcher.params();
      cv::Ptr<cv::SIFT> sift = cv::SIFT::create(matcher.keypointBudget(w, h), fp.octave_layers,
                                                fp.contrast_threshold, fp.edge_threshold,
                                                fp.sift_sigma);
      // Drive along the first path segment, 0.1 m and 1 degree per frame.
      const Eigen::Vector2d a = path[0], d = (path[1] - path[0]).normalized();
      const double yaw0 = std::atan2(d.y(), d.x());
      std::vector<sigma::StereoFrame> fr;
      sigma::StageTimes stages;
      double features_ms = 0, cv_sift_ms = 0;
      for (int k = 0; k < frames; ++k) {
        const Eigen::Vector2d p = a + 0.1 * k * d;
        Eigen::Isometry3d T = sigma::poseFromXYYaw(p.x(), p.y(), yaw0 + 0.0175 * k);
        T.translation().z() = 1.0;
        T.linear() = T.linear() * sigma::baseToOptical();
        cv::Mat l, r;
        renderer.render(T, 0.0, &l, &r);
        sigma::StereoMatchStats st;
        auto t0 = Clock::now();
        fr.push_back(matcher.match(l, r, cam, &st));
        features_ms += sigma::msSince(t0);
        stages.add("extract", st.extract_ms);
        stages.add("stereo_match", st.match_ms);
        std::vector<cv::KeyPoint> kp;
        cv::Mat desc;
        cv::Mat grey;
        if (l.channels() == 3) cv::cvtColor(l, grey, cv::COLOR_BGR2GRAY);
        else grey = l;
        t0 = Clock::now();
        sift->detectAndCompute(grey, cv::noArray(), kp, desc);
        cv_sift_ms += sigma::msSince(t0);
      }
      sigma::VisualOdometry vo(cam);
      vo.setStageTimes(&stages);
      double vo_ms = 0, cv_match_ms = 0, cv_pnp_ms = 0;
      int ok = 0, matches = 0, inliers = 0;
      for (int k = 1; k < frames; ++k) {
        const auto t0 = Clock::now();
        const sigma::MotionEstimate m = vo.estimate(fr[k - 1], fr[k]);
        vo_ms += sigma::msSince(t0);
        ok += m.ok();
        matches += m.matches;
        inliers += m.inliers;
        openCvBaselines(fr[k - 1], fr[k], cam, &cv_match_ms, &cv_pnp_ms);
      }
      const int n = frames - 1;
      const double ex = stages.ms("extract") / frames, sm = stages.ms("stereo_match") / frames;
      const double fm = stages.ms("frame_match") / n, vs = stages.ms("vo_solve") / n;
      std::printf("{\"bench\":\"odometry_vo\",\"width\":%d,\"height\":%d,\"frames\":%d,"
                  "\"ok\":%d,\"mean_matches\":%.1f,\"mean_inliers\":%.1f,\"vo_ms_per_frame\":%.2f,"
                  "\"features_ms_per_frame\":%.2f,\"front_end_ms_per_frame\":%.2f,"
                  "\"extract_ms\":%.2f,\"stereo_match_ms\":%.2f,\"frame_match_ms\":%.2f,"
                  "\"vo_solve_ms\":%.2f,\"opencv_sift_ms\":%.2f,\"opencv_bf_knn_ms\":%.2f,"
                  "\"opencv_pnp_ransac_ms\":%.2f,\"extract_vs_opencv\":%.3f,"
                  "\"frame_match_vs_opencv\":%.3f,\"vo_solve_vs_opencv\":%.3f}\n",
                  w, h, n, ok, double(matches) / n, double(inliers) / n, vo_ms / n,
                  features_ms / frames, features_ms / frames + vo_ms / n, ex, sm, fm, vs,
                  cv_sift_ms / frames, cv_match_ms / n, cv_pnp_ms / n,
                  ex / (cv_sift_ms / frames), fm / (cv_match_ms / n), vs / (cv_pnp_ms / n));
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "odometry_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
