#include "nav/obstacle_view.h"

#include "nav/floor_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace sigma {
namespace nav {

void computeDisparity(const cv::Mat& left, const cv::Mat& right, const DisparityParams& p,
                      cv::Mat* disparity) {
  if (left.empty() || left.size() != right.size() || left.type() != CV_8UC1 ||
      right.type() != CV_8UC1)
    throw std::invalid_argument("computeDisparity: need two rectified 8-bit grey images of one size");
  const int nd = std::max(16, (p.num_disparities + 15) / 16 * 16);
  const int b = p.block_size;
  cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(0, nd, b);
  sgbm->setP1(8 * b * b);
  sgbm->setP2(32 * b * b);
  sgbm->setUniquenessRatio(10);
  sgbm->setSpeckleWindowSize(p.speckle_window);
  sgbm->setSpeckleRange(p.speckle_range);
  sgbm->setDisp12MaxDiff(p.lr_max_diff);
  cv::Mat d16;
  sgbm->compute(left, right, d16);
  d16.convertTo(*disparity, CV_32F, 1.0 / 16);
}

void floorView(const cv::Mat& left, const cv::Mat& right, const DisparityParams& dp, const FloorModel& floor,
               double tilt, int mask_median, cv::Mat* disparity, cv::Mat* floor_mask) {
  computeDisparity(left, right, dp, disparity);
  floor.floorMask(*disparity, tilt, floor_mask);
  cleanMask(floor_mask, mask_median);
}

void cleanMask(cv::Mat* mask, int ksize) {
  if (ksize <= 1) return;
  cv::Mat out;
  cv::medianBlur(*mask, out, ksize | 1);
  *mask = out;
}

void projectView(const cv::Mat& disparity, const cv::Mat& floor_mask, const StereoCamera& cam,
                 const Eigen::Isometry3d& T_map_cam, const ProjectionParams& p,
                 std::vector<Eigen::Vector2d>* obstacles, std::vector<Eigen::Vector2d>* free_points,
                 std::vector<Eigen::Vector2i>* obstacle_pixels) {
  obstacles->clear();
  free_points->clear();
  if (obstacle_pixels) obstacle_pixels->clear();
  if (disparity.type() != CV_32F || floor_mask.type() != CV_8U || disparity.size() != floor_mask.size())
    throw std::invalid_argument("projectView: need a CV_32F disparity and a CV_8U mask of one size");
  const int step = std::max(1, p.pixel_step);
  const Eigen::Vector2d cam_xy = T_map_cam.translation().head<2>();
  const double cam_h = std::max(0.0, T_map_cam.translation().z());
  for (int v = 0; v < disparity.rows; v += step) {
    const float* d = disparity.ptr<float>(v);
    const unsigned char* m = floor_mask.ptr<unsigned char>(v);
    for (int u = p.left_margin; u < disparity.cols; u += step) {
      if (!(d[u] > 0)) continue;
      const Eigen::Vector3d P = T_map_cam * cam.triangulate(u, v, d[u]);
      const double range = (P.head<2>() - cam_xy).norm();
      if (range > p.max_range) continue;
      if (m[u]) free_points->push_back(P.head<2>());
      else if (range <= p.obstacle_range && P.z() >= std::max(p.min_height, cam_h * p.floor_disparity_margin / d[u]) &&
               P.z() <= p.max_height) {
        obstacles->push_back(P.head<2>());
        if (obstacle_pixels) obstacle_pixels->emplace_back(u, v);
      }
    }
  }
}

Eigen::Isometry3d planarCameraPose(const Eigen::Isometry3d& T_map_cam, const Eigen::Isometry3d& T_base_cam) {
  const Eigen::Isometry3d T_map_base = T_map_cam * T_base_cam.inverse();
  const Eigen::Vector3d x = T_map_base.linear().col(0);
  Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
  P.linear() = Eigen::AngleAxisd(std::atan2(x.y(), x.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  P.translation() << T_map_base.translation().x(), T_map_base.translation().y(), 0.0;
  return P * T_base_cam;
}

WindowOccupancy windowOccupancy(const cv::Mat& mask, const WindowParams& p) {
  if (mask.empty() || mask.type() != CV_8U) throw std::invalid_argument("windowOccupancy: need a CV_8U mask");
  const int r0 = std::clamp(int(std::lround(p.top * mask.rows)), 0, mask.rows - 1);
  const int r1 = std::clamp(int(std::lround(p.bottom * mask.rows)), r0 + 1, mask.rows);
  const int c0 = std::clamp(p.left_margin, 0, mask.cols - 1);
  const int span = mask.cols - c0;
  const int cl = c0 + int(std::lround(p.side * span)), cr = mask.cols - int(std::lround(p.side * span));
  auto occ = [&](int a, int b) {
    if (b <= a) return 0.0;
    const cv::Mat roi = mask(cv::Range(r0, r1), cv::Range(a, b));
    return 1.0 - double(cv::countNonZero(roi)) / roi.total();
  };
  return {occ(c0, cl), occ(cl, cr), occ(cr, mask.cols)};
}

}  // namespace nav
}  // namespace sigma
