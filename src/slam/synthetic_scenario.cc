#include "slam/synthetic_scenario.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "common/pose.h"

namespace sigma {
namespace slam {

std::vector<StampedPose> SyntheticScenario::groundTruth() const {
  std::vector<StampedPose> out;
  for (const auto& f : frames) out.push_back({f.frame.stamp, f.T_world_cam});
  return out;
}

std::vector<StampedPose> SyntheticScenario::deadReckoning() const {
  std::vector<StampedPose> out;
  if (frames.empty()) return out;
  Eigen::Isometry3d T = frames[0].T_world_cam;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (i > 0) T = T * frames[i].vo.delta;
    out.push_back({frames[i].frame.stamp, T});
  }
  return out;
}

namespace {

// Camera pose on a rectangle, looking along the direction of travel (base_link x forward).
Eigen::Isometry3d rectanglePose(const SyntheticParams& p, double s) {
  const double x0 = p.margin, y0 = p.margin, x1 = p.room_x - p.margin, y1 = p.room_y - p.margin;
  const double w = x1 - x0, h = y1 - y0, per = 2 * (w + h);
  double d = std::fmod(s, 1.0) * per;
  double x, y, yaw;
  if (d < w) { x = x0 + d; y = y0; yaw = 0; }
  else if ((d -= w) < h) { x = x1; y = y0 + d; yaw = M_PI / 2; }
  else if ((d -= h) < w) { x = x1 - d; y = y1; yaw = M_PI; }
  else { d -= w; x = x0; y = y1 - d; yaw = -M_PI / 2; }
  Eigen::Isometry3d base = poseFromXYYaw(x, y, yaw);
  base.translation().z() = p.cam_height;
  Eigen::Isometry3d base_cam = Eigen::Isometry3d::Identity();
  base_cam.linear() = baseToOptical();
  return base * base_cam;
}

}  // namespace

SyntheticScenario makeSyntheticScenario(const SyntheticParams& p) {
  SyntheticScenario sc;
  sc.camera = StereoCamera::fromFov(320, 240, 66.0 * M_PI / 180.0, 0.12);
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> n01;
  std::uniform_int_distribution<int> byte(0, 255), dnoise(-p.descriptor_noise, p.descriptor_noise);

  std::vector<std::array<uint8_t, 128>> desc(p.landmarks);
  for (int i = 0; i < p.landmarks; ++i) {
    const double per = 2 * (p.room_x + p.room_y);
    double d = u01(rng) * per;
    Eigen::Vector3d P;
    if (d < p.room_x) P << d, 0, 0;
    else if ((d -= p.room_x) < p.room_y) P << p.room_x, d, 0;
    else if ((d -= p.room_y) < p.room_x) P << p.room_x - d, p.room_y, 0;
    else P << 0, p.room_y - (d - p.room_x), 0;
    P.z() = u01(rng) * p.room_z;
    sc.landmarks.push_back(P);
    for (auto& b : desc[i]) b = static_cast<uint8_t>(byte(rng));
  }

  const int n = p.frames_per_loop * p.loops + 1;
  Eigen::Isometry3d prev;
  for (int k = 0; k < n; ++k) {
    SyntheticFrame sf;
    sf.T_world_cam = rectanglePose(p, double(k) / p.frames_per_loop);
    sf.frame.stamp = k * p.dt;
    const Eigen::Isometry3d inv = sf.T_world_cam.inverse();
    std::vector<int> visible;
    for (int i = 0; i < p.landmarks; ++i) {
      const Eigen::Vector3d q = inv * sc.landmarks[i];
      double u, v, disp;
      if (q.z() < 0.3 || q.z() > p.max_range || !sc.camera.project(q, &u, &v, &disp)) continue;
      if (u < 0 || v < 0 || u >= sc.camera.width || v >= sc.camera.height || disp < 1) continue;
      visible.push_back(i);
    }
    std::shuffle(visible.begin(), visible.end(), rng);
    if (static_cast<int>(visible.size()) > p.max_features) visible.resize(p.max_features);
    for (int i : visible) {
      const Eigen::Vector3d q = inv * sc.landmarks[i];
      double u, v, disp;
      sc.camera.project(q, &u, &v, &disp);
      const double un = u + p.pixel_sigma * n01(rng), vn = v + p.pixel_sigma * n01(rng);
      const double dn = disp + std::sqrt(2.0) * p.pixel_sigma * n01(rng);
      if (dn < 0.5) continue;
      StereoFeature f;
      f.u_left = un;
      f.v_left = vn;
      f.u_right = un - dn;
      f.v_right = vn;
      f.P = sc.camera.triangulate(un, vn, dn);
      const Eigen::Matrix3d J = sc.camera.triangulationJacobian(un, vn, dn);
      Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
      N.diagonal() << p.pixel_sigma * p.pixel_sigma, p.pixel_sigma * p.pixel_sigma,
          2 * p.pixel_sigma * p.pixel_sigma;
      f.C = J * N * J.transpose();
      int owner = i;
      if (u01(rng) < p.wrong_share) owner = std::uniform_int_distribution<int>(0, p.landmarks - 1)(rng);
      for (int b = 0; b < 128; ++b)
        f.descriptor[b] = static_cast<uint8_t>(std::clamp(desc[owner][b] + dnoise(rng), 0, 255));
      f.scale = 2.0f;
      sf.frame.features.push_back(f);
      sf.true_landmark.push_back(owner);
    }
    sf.frame.left_keypoints = sf.frame.right_keypoints = static_cast<int>(sf.frame.features.size());
    if (k > 0) {
      const Eigen::Isometry3d true_delta = prev.inverse() * sf.T_world_cam;
      Vector6d e;
      for (int j = 0; j < 3; ++j) e[j] = p.vo_sigma_rot * n01(rng);
      for (int j = 3; j < 6; ++j) e[j] = p.vo_sigma_trans * n01(rng);
      e[1] += p.vo_bias_yaw;  // optical y is the vertical axis: yaw of the base
      sf.vo.delta = poseFromRpyXyz(rpyXyzFromPose(true_delta) + e);
      sf.vo.covariance.setZero();
      sf.vo.covariance.diagonal() << Eigen::Vector3d::Constant(p.vo_sigma_rot * p.vo_sigma_rot),
          Eigen::Vector3d::Constant(p.vo_sigma_trans * p.vo_sigma_trans);
      sf.vo.status = MotionEstimate::Status::kOk;
    }
    prev = sf.T_world_cam;
    sc.frames.push_back(std::move(sf));
  }
  return sc;
}

double ateRmse(const std::vector<StampedPose>& gt, const std::vector<StampedPose>& est) {
  const size_t n = std::min(gt.size(), est.size());
  if (n == 0) return 0;
  double s = 0;
  for (size_t i = 0; i < n; ++i)
    s += (gt[i].pose.translation() - est[i].pose.translation()).squaredNorm();
  return std::sqrt(s / n);
}

}  // namespace slam
}  // namespace sigma
