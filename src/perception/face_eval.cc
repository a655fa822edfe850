#include "perception/face_eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/pose.h"
#include "common/timing.h"
#include "sim/people_truth.h"
#include "sim/stereo_renderer.h"
#include "sim/world.h"

namespace sigma {
namespace perception {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Left optical frame at `eye` looking along yaw (world z up), pitch > 0 looks down.
Eigen::Isometry3d cameraPose(const Eigen::Vector3d& eye, double yaw, double pitch) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix() *
               baseToOptical();
  T.translation() = eye;
  return T;
}

}  // namespace

std::string FaceEvalResult::json(const FaceEvalOptions& o) const {
  char buf[1024];
  auto r = [&](int k) { return band_targets[k] ? double(band_detected[k]) / band_targets[k] : 0.0; };
  std::snprintf(buf, sizeof buf,
                "{\"method\": \"%s\", \"world\": \"%s\", \"frames\": %d, \"seed\": %u, "
                "\"depth\": \"%s\", \"height_prior\": %s, \"precision\": %.4f, \"recall\": %.4f, "
                "\"recall_1_3m\": %.4f, "
                "\"recall_1_2m\": %.4f, \"recall_2_3m\": %.4f, \"recall_3_4m\": %.4f, "
                "\"targets\": %d, \"detections\": %d, \"true_detections\": %d, "
                "\"position_error_m\": %.4f, \"position_error_2m\": %.4f, "
                "\"ms_per_frame\": %.3f, \"stereo_ms_per_frame\": %.3f}",
                o.method.c_str(), o.world.c_str(), frames, o.seed, o.stereo ? "sgbm" : "true",
                o.method == "skin" && o.height_prior ? "true" : "false", precision, recall,
                recall_1_3m, r(0), r(1), r(2), targets, detections, true_detections, position_error_m, position_error_2m, ms_per_frame,
                stereo_ms_per_frame);
  return buf;
}

FaceEvalResult evaluateFaces(const FaceEvalOptions& o) {
  if (o.method != "skin" && o.method != "cascade")
    throw std::runtime_error("face_eval: method must be skin or cascade, got '" + o.method + "'");
  const sim::World world = sim::loadWorld(o.world);
  if (world.people.empty()) throw std::runtime_error(o.world + ": the world has no people");
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  sim::RenderOptions ro;
  ro.pixel_noise_sigma = o.pixel_noise;
  ro.seed = o.seed;
  sim::StereoRenderer renderer(world, cam, ro);
  const Intrinsics K{cam.fx, cam.fy, cam.cx, cam.cy};
  FaceDetector skin(o.skin);
  std::unique_ptr<CascadeFaceDetector> cascade;
  if (o.method == "cascade") cascade = std::make_unique<CascadeFaceDetector>(o.cascade);

  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> U(0, 1);
  FaceEvalResult res;
  std::vector<double> errors, errors2;
  double det_ms = 0, stereo_ms = 0;
  for (int f = 0; f < o.frames; ++f) {
    const double t = 60.0 * U(rng);
    int target = -1;
    Eigen::Isometry3d T;
    double target_dist = 0;
    if (U(rng) >= o.distractor_share) {
      for (int attempt = 0; attempt < 100 && target < 0; ++attempt) {
        const int i = static_cast<int>(U(rng) * world.people.size()) % world.people.size();
        Eigen::Vector3d c, r, u, n;
        world.faceEllipse(i, t, &c, &r, &u, &n);
        const double d = o.min_distance + (o.max_distance - o.min_distance) * U(rng);
        const double bearing = std::atan2(n.y(), n.x()) + (U(rng) - 0.5) * M_PI / 2;
        const double h = 1.0 + 0.3 * U(rng);
        const Eigen::Vector3d eye(c.x() + d * std::cos(bearing), c.y() + d * std::sin(bearing), h);
        if (world.collides(eye.x(), eye.y(), 0.25, 2.0)) continue;
        const Eigen::Vector3d to = c - eye;
        const double yaw = std::atan2(to.y(), to.x()) + (U(rng) - 0.5) * 16 * M_PI / 180;
        const double pitch = -std::atan2(to.z(), to.head<2>().norm()) + (U(rng) - 0.5) * 8 * M_PI / 180;
        T = cameraPose(eye, yaw, pitch);
        target = i;
        target_dist = to.norm();
      }
    }
    if (target < 0) {  // a random view (distractor frame, or no valid target pose)
      for (int attempt = 0; attempt < 1000; ++attempt) {
        const double x = world.min_x + (world.max_x - world.min_x) * U(rng);
        const double y = world.min_y + (world.max_y - world.min_y) * U(rng);
        if (world.collides(x, y, 0.25, 2.0)) continue;
        T = cameraPose({x, y, 1.0 + 0.3 * U(rng)}, 2 * M_PI * U(rng), (U(rng) - 0.5) * 0.3);
        break;
      }
    }
    cv::Mat left, right, depth_true, color;
    renderer.render(T, t, &left, &right, &depth_true, &color);
    cv::Mat depth = depth_true;
    if (o.stereo) {
      const auto t0 = std::chrono::steady_clock::now();
      depth = stereoDepth(left, right, cam.fx, cam.baseline, o.stereo_params);
      stereo_ms += msSince(t0);
    }
    const auto t0 = std::chrono::steady_clock::now();
    FaceDetectorDebug dbg;
    const std::vector<FaceCandidate> dets =
        cascade ? cascade->detect(color, depth, K)
                : skin.detect(color, depth, K, &dbg, o.height_prior ? &T : nullptr);
    det_ms += msSince(t0);
    const std::vector<sim::FaceTruth> truth = sim::facesInView(world, t, T, cam, &depth_true);
    ++res.frames;
    bool target_visible = false, target_found = false;
    Eigen::Vector3d target_center = Eigen::Vector3d::Zero();
    for (const sim::FaceTruth& ft : truth)
      if (ft.person == target && ft.visible()) {
        target_visible = true;
        target_center = ft.center;
      }
    for (const FaceCandidate& d : dets) {
      ++res.detections;
      const cv::Point pc(static_cast<int>(std::lround(d.u)), static_cast<int>(std::lround(d.v)));
      const sim::FaceTruth* match = nullptr;
      for (const sim::FaceTruth& ft : truth)
        if (ft.visible_fraction >= 0.25 && ft.box.contains(pc)) match = &ft;
      if (!match) {
        if (std::getenv("FACE_EVAL_DEBUG")) {  // a false positive and the true boxes
          std::fprintf(stderr, "fp frame %d box %d %d %d %d area %d model %.0f depth %.2f score %.2f height %.2f\n",
                       f, d.box.x, d.box.y, d.box.width, d.box.height, d.area, d.model_area,
                       d.depth, d.score, d.height);
          for (const sim::FaceTruth& ft : truth)
            std::fprintf(stderr, "fp truth %d %d %d %d visible %.2f\n", ft.box.x, ft.box.y,
                         ft.box.width, ft.box.height, ft.visible_fraction);
        }
        continue;
      }
      ++res.true_detections;
      if (match->person == target && target_visible && !target_found) {
        target_found = true;
        if (d.depth > 0) {
          const double e = (d.position - match->center).norm();
          errors.push_back(e);
          if (target_dist >= 1.75 && target_dist <= 2.25) errors2.push_back(e);
        }
      }
    }
    if (std::getenv("FACE_EVAL_DEBUG")) {  // candidate dump for tuning (docs/perception.md)
      std::fprintf(stderr, "frame %d %d %.3f\n", f, target_visible ? 1 : 0, target_center.norm());
      for (const FaceCandidate& c : dbg.candidates) {
        const cv::Point pc(static_cast<int>(std::lround(c.u)), static_cast<int>(std::lround(c.v)));
        int kind = 0;  // 2 target, 1 another visible face, 0 none
        for (const sim::FaceTruth& ft : truth) {
          if (ft.person == target && target_visible && ft.box.contains(pc)) kind = 2;
          else if (kind == 0 && ft.visible_fraction >= 0.25 && ft.box.contains(pc)) kind = 1;
        }
        const double zw = c.depth > 0 ? (T * c.position).z() : -1;
        std::fprintf(stderr, "cand %d %d %.1f %.3f %.3f\n", kind, c.area, c.model_area, c.depth, zw);
      }
    }
    if (target_visible) {
      ++res.targets;
      res.detected_targets += target_found;
      const int band = std::min(2, std::max(0, static_cast<int>(std::floor(target_center.norm() - 1.0))));
      if (target_center.norm() >= 1.0) {
        ++res.band_targets[band];
        res.band_detected[band] += target_found;
      }
    }
    if (!o.dump_dir.empty() && (f < 40 || (target_visible && !target_found))) {
      char name[64];
      std::snprintf(name, sizeof name, "/face_%03d%s.png", f,
                    target_visible && !target_found ? "_miss" : "");
      if (cascade) dbg.candidates = dets;
      cv::Mat img = drawFaces(color, dbg, dets);
      for (const sim::FaceTruth& ft : truth)
        if (ft.visible()) cv::rectangle(img, ft.box, cv::Scalar(255, 255, 0), 1);
      cv::imwrite(o.dump_dir + name, img);
    }
  }
  res.precision = res.detections ? double(res.true_detections) / res.detections : 1.0;
  res.recall = res.targets ? double(res.detected_targets) / res.targets : 0.0;
  const int t13 = res.band_targets[0] + res.band_targets[1];
  res.recall_1_3m = t13 ? double(res.band_detected[0] + res.band_detected[1]) / t13 : 0.0;
  res.position_error_m = median(errors);
  res.position_error_2m = median(errors2);
  res.ms_per_frame = res.frames ? det_ms / res.frames : 0;
  res.stereo_ms_per_frame = res.frames ? stereo_ms / res.frames : 0;
  return res;
}

}  // namespace perception
}  // namespace sigma
