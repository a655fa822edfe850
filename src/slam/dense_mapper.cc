#include "slam/dense_mapper.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <octomap/OcTree.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace sigma {
namespace slam {

struct DenseMapper::Keyframe {
  double stamp = 0;
  std::vector<Eigen::Vector3f> ray_end;  // camera frame
  std::vector<char> hit;
  std::vector<Eigen::Vector3f> points;   // camera frame, for the OctoMap
};

DenseMapper::DenseMapper(const StereoCamera& cam, const Eigen::Isometry3d& base_to_cam,
                         const DenseMapperParams& params)
    : cam_(cam), base_to_cam_(base_to_cam), p_(params) {}
DenseMapper::~DenseMapper() = default;

size_t DenseMapper::keyframes() const { return keyframes_.size(); }

bool DenseMapper::addFrame(double stamp, const cv::Mat& left, const cv::Mat& right,
                           const Eigen::Isometry3d& T_map_cam) {
  if (left.empty() || right.empty() || left.size() != right.size() || left.type() != CV_8UC1 ||
      right.type() != CV_8UC1)
    throw std::invalid_argument("DenseMapper: need two rectified 8-bit grey images of one size");
  if (have_last_) {
    const Eigen::Isometry3d d = last_pose_.inverse() * T_map_cam;
    if (d.translation().norm() < p_.keyframe_distance &&
        Eigen::AngleAxisd(d.linear()).angle() < p_.keyframe_angle)
      return false;
  }
  have_last_ = true;
  last_pose_ = T_map_cam;

  const int nd = std::max(16, (p_.num_disparities + 15) / 16 * 16);
  cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(0, nd, p_.block_size);
  const int b = p_.block_size;
  sgbm->setP1(8 * b * b);
  sgbm->setP2(32 * b * b);
  sgbm->setUniquenessRatio(10);
  sgbm->setSpeckleWindowSize(50);
  sgbm->setSpeckleRange(2);
  cv::Mat disp16;
  sgbm->compute(left, right, disp16);

  Keyframe kf;
  kf.stamp = stamp;
  const int step = std::max(1, p_.pixel_step);
  int used = 0;
  for (int u = nd; u < disp16.cols; u += step) {  // left border has no full disparity range
    double best_obst = 1e9, far_floor = -1;
    Eigen::Vector3d obst_pt, floor_pt;
    for (int v = 0; v < disp16.rows; v += step) {
      const double d = disp16.at<int16_t>(v, u) / 16.0;
      if (d <= 0.5) continue;
      const Eigen::Vector3d P = R1t_ * cam_.triangulate(u, v, d);  // raw left frame
      const Eigen::Vector3d Pb = base_to_cam_ * P;
      const double range = Pb.head<2>().norm();
      if (range < p_.min_range || range > p_.max_range) continue;
      const double h = Pb.z();
      const bool floor = std::fabs(h) < p_.floor_tolerance;
      const bool obstacle = h > p_.obstacle_min_height && h < p_.obstacle_max_height;
      if (floor && range > far_floor) { far_floor = range; floor_pt = P; }
      if (obstacle && range < best_obst) { best_obst = range; obst_pt = P; }
      if ((floor || obstacle) && (used++ % std::max(1, p_.octomap_point_step)) == 0)
        kf.points.push_back(P.cast<float>());
    }
    if (best_obst < 1e9) {
      kf.ray_end.push_back(obst_pt.cast<float>());
      kf.hit.push_back(1);
    } else if (far_floor > 0) {
      kf.ray_end.push_back(floor_pt.cast<float>());
      kf.hit.push_back(0);
    }
  }
  keyframes_.push_back(std::move(kf));
  return true;
}

namespace {

const Eigen::Isometry3d* poseAt(const std::vector<StampedPose>& traj, double t) {
  if (traj.empty()) return nullptr;
  auto it = std::upper_bound(traj.begin(), traj.end(), t,
                             [](double v, const StampedPose& p) { return v < p.t; });
  if (it == traj.begin()) return &traj.front().pose;
  --it;
  return &it->pose;
}

}  // namespace

OccupancyGrid DenseMapper::buildGrid(const std::vector<StampedPose>& traj) const {
  Eigen::Vector2d lo(1e18, 1e18), hi(-1e18, -1e18);
  for (const auto& kf : keyframes_) {
    const Eigen::Isometry3d* T = poseAt(traj, kf.stamp);
    if (!T) continue;
    lo = lo.cwiseMin(T->translation().head<2>());
    hi = hi.cwiseMax(T->translation().head<2>());
    for (const auto& e : kf.ray_end) {
      const Eigen::Vector2d q = (*T * e.cast<double>()).head<2>();
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  }
  if (lo.x() > hi.x()) return OccupancyGrid(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1), p_.grid);
  const double r = p_.grid.resolution;
  lo = ((lo.array() / r).floor() * r - 2 * r).matrix();
  hi = ((hi.array() / r).ceil() * r + 2 * r).matrix();
  OccupancyGrid g(lo, hi, p_.grid);
  for (const auto& kf : keyframes_) {
    const Eigen::Isometry3d* T = poseAt(traj, kf.stamp);
    if (!T) continue;
    const Eigen::Vector2d o = T->translation().head<2>();
    for (size_t i = 0; i < kf.ray_end.size(); ++i)
      g.addRay(o, (*T * kf.ray_end[i].cast<double>()).head<2>(), kf.hit[i]);
  }
  return g;
}

void DenseMapper::writeOctomap(const std::vector<StampedPose>& traj, const std::string& path) const {
  octomap::OcTree tree(p_.octomap_resolution);
  for (const auto& kf : keyframes_) {
    const Eigen::Isometry3d* T = poseAt(traj, kf.stamp);
    if (!T) continue;
    octomap::Pointcloud pc;
    for (const auto& p : kf.points) {
      const Eigen::Vector3d q = *T * p.cast<double>();
      pc.push_back(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
    }
    const Eigen::Vector3d o = T->translation();
    tree.insertPointCloud(pc, octomap::point3d(o.x(), o.y(), o.z()), p_.max_range * 1.5);
  }
  tree.updateInnerOccupancy();
  if (!tree.writeBinary(path)) throw std::runtime_error("cannot write OctoMap '" + path + "'");
}

}  // namespace slam
}  // namespace sigma
