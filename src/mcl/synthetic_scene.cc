#include "mcl/synthetic_scene.h"

#include <algorithm>
#include <cmath>

namespace sigma {
namespace mcl {

namespace {
std::array<uint8_t, 128> randomKey(std::mt19937_64& rng) {
  std::array<uint8_t, 128> d;
  std::uniform_int_distribution<int> U(0, 255);
  for (auto& b : d) b = static_cast<uint8_t>(U(rng));
  return d;
}
}  // namespace

std::vector<Landmark> makeRoomLandmarks(const SyntheticRoom& r, std::mt19937_64& rng) {
  std::vector<Landmark> out;
  std::uniform_real_distribution<double> U(0, 1);
  std::normal_distribution<double> N01;
  const double perim = 2 * (r.size_x + r.size_y);
  for (int i = 0; i < r.wall_landmarks + r.furniture_landmarks; ++i) {
    Landmark l;
    if (i < r.wall_landmarks) {
      double s = U(rng) * perim;
      const double z = U(rng) * r.height;
      if (s < r.size_x) l.P << s, 0, z;
      else if ((s -= r.size_x) < r.size_y) l.P << r.size_x, s, z;
      else if ((s -= r.size_y) < r.size_x) l.P << r.size_x - s, r.size_y, z;
      else l.P << 0, r.size_y - (s - r.size_x), z;
    } else {  // furniture: boxes scattered inside, 0..1.2 m high
      l.P << 1 + U(rng) * (r.size_x - 2), 1 + U(rng) * (r.size_y - 2), U(rng) * 1.2;
    }
    l.C = Eigen::Matrix3d::Identity() * r.map_sigma * r.map_sigma;
    l.descriptor = randomKey(rng);
    l.scale = 2 + 6 * U(rng);
    l.orientation = 2 * M_PI * U(rng);
    l.observations = 5;
    out.push_back(l);
  }
  return out;
}

StereoFrame renderSyntheticView(const std::vector<Landmark>& world, const Eigen::Isometry3d& T,
                                const SyntheticView& v, double stamp, std::mt19937_64& rng) {
  StereoFrame f;
  f.stamp = stamp;
  std::normal_distribution<double> N01;
  std::uniform_real_distribution<double> U(0, 1);
  const Eigen::Isometry3d Tinv = T.inverse();
  std::vector<int> visible;
  for (size_t i = 0; i < world.size(); ++i) {
    const Eigen::Vector3d p = Tinv * world[i].P;
    if (p.z() < v.min_depth || p.z() > v.max_depth) continue;
    const double u = v.fx * p.x() / p.z() + v.cx, w = v.fx * p.y() / p.z() + v.cy;
    if (u < 0 || u >= v.width || w < 0 || w >= v.height) continue;
    visible.push_back(static_cast<int>(i));
  }
  std::shuffle(visible.begin(), visible.end(), rng);
  if (static_cast<int>(visible.size()) > v.max_features) visible.resize(v.max_features);
  auto makeFeature = [&](const Eigen::Vector3d& p_true) {
    StereoFeature sf;
    // Pixel noise through the triangulation: z = f b / d, x = (u - cx) z / f, y = (v - cy) z / f.
    const double z = p_true.z();
    Eigen::Matrix3d J;  // d(x,y,z) / d(u,v,d)
    const double dz_dd = -z * z / (v.fx * v.baseline);
    J << z / v.fx, 0, p_true.x() / z * dz_dd, 0, z / v.fx, p_true.y() / z * dz_dd, 0, 0, dz_dd;
    sf.C = J * J.transpose() * v.pixel_sigma * v.pixel_sigma;
    const Eigen::Vector3d n(N01(rng), N01(rng), N01(rng));
    sf.P = p_true + J * n * v.pixel_sigma;
    sf.u_left = static_cast<float>(v.fx * sf.P.x() / sf.P.z() + v.cx);
    sf.v_left = static_cast<float>(v.fx * sf.P.y() / sf.P.z() + v.cy);
    sf.u_right = static_cast<float>(sf.u_left - v.fx * v.baseline / sf.P.z());
    sf.v_right = sf.v_left;
    return sf;
  };
  for (int i : visible) {
    StereoFeature sf = makeFeature(Tinv * world[i].P);
    int key = i;
    if (U(rng) < v.wrong_fraction)
      key = std::uniform_int_distribution<int>(0, static_cast<int>(world.size()) - 1)(rng);
    for (int k = 0; k < 128; ++k) {
      const double b = world[key].descriptor[k] + v.descriptor_sigma * N01(rng);
      sf.descriptor[k] = static_cast<uint8_t>(std::min(255.0, std::max(0.0, std::round(b))));
    }
    sf.scale = world[key].scale;
    sf.orientation = world[key].orientation;
    f.features.push_back(sf);
  }
  for (int c = 0; c < v.clutter; ++c) {
    const double z = v.min_depth + U(rng) * (v.max_depth - v.min_depth);
    const Eigen::Vector3d p((U(rng) * v.width - v.cx) * z / v.fx,
                            (U(rng) * v.height - v.cy) * z / v.fx, z);
    StereoFeature sf = makeFeature(p);
    std::uniform_int_distribution<int> B(0, 255);
    for (auto& b : sf.descriptor) b = static_cast<uint8_t>(B(rng));
    f.features.push_back(sf);
  }
  f.left_keypoints = f.right_keypoints = static_cast<int>(f.features.size());
  return f;
}

MotionEstimate noisyVo(const Eigen::Isometry3d& T_prev, const Eigen::Isometry3d& T_cur,
                       const Matrix6d& cov, std::mt19937_64& rng) {
  MotionEstimate m;
  m.status = MotionEstimate::Status::kOk;
  const Eigen::LLT<Matrix6d> llt(cov);
  std::normal_distribution<double> N01;
  Vector6d z;
  for (int k = 0; k < 6; ++k) z[k] = N01(rng);
  m.delta = poseFromRpyXyz(rpyXyzFromPose(T_prev.inverse() * T_cur) + llt.matrixL() * z);
  m.covariance = cov;
  m.matches = m.inliers = 100;
  return m;
}

namespace {
std::vector<StampedPose> loop(const SyntheticRoom& r, int frames, bool three_d) {
  std::vector<StampedPose> out;
  const double ax = r.size_x / 2 - 1.8, ay = r.size_y / 2 - 1.6;
  const double cxr = r.size_x / 2, cyr = r.size_y / 2;
  const double circumference = 2 * M_PI * std::sqrt((ax * ax + ay * ay) / 2);
  const double dphi = 0.05 / circumference * 2 * M_PI;
  for (int k = 0; k < frames; ++k) {
    const double phi = k * dphi;
    const double x = cxr + ax * std::cos(phi), y = cyr + ay * std::sin(phi);
    const double yaw = std::atan2(ay * std::cos(phi), -ax * std::sin(phi));
    double z = 1.1, pitch = 0, roll = 0;
    if (three_d) {
      z = 1.1 + 0.5 * std::sin(3 * phi);
      pitch = 0.35 * std::sin(5 * phi);
      roll = 0.17 * std::sin(7 * phi + 1);
    }
    // Base (x forward, y left, z up) with roll/pitch/yaw, then the optical axes.
    Eigen::Isometry3d Tb = poseFromRpyXyz((Vector6d() << roll, pitch, yaw, x, y, z).finished());
    Eigen::Isometry3d Tc = Tb;
    Tc.linear() = Tb.linear() * baseToOptical();
    out.push_back({0.1 * k, Tc});
  }
  return out;
}
}  // namespace

std::vector<StampedPose> planarLoop(const SyntheticRoom& r, int frames) { return loop(r, frames, false); }
std::vector<StampedPose> handHeld3d(const SyntheticRoom& r, int frames) { return loop(r, frames, true); }

}  // namespace mcl
}  // namespace sigma
