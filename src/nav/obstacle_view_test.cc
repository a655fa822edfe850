#include "nav/obstacle_view.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace sigma {
namespace nav {
namespace {

// The left optical frame 1 m above the floor looking along map +x, tilted down by `tilt`.
Eigen::Isometry3d camera(double tilt) {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);                              // x right
  R.col(1) = Eigen::Vector3d(-std::sin(tilt), 0, -std::cos(tilt));   // y down
  R.col(2) = Eigen::Vector3d(std::cos(tilt), 0, -std::sin(tilt));    // z forward
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(0, 0, 1.0);
  return T;
}

// One non-floor pixel on the floor's ray, its disparity read `delta` px too large.
size_t obstaclesFor(double delta, const ProjectionParams& p, double* height) {
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  const Eigen::Isometry3d T = camera(0.5);
  const int u = 160, v = 130;
  const double d0 = -(T.linear() * cam.triangulate(u, v, 1.0)).z() / T.translation().z();  // the floor
  cv::Mat disp(240, 320, CV_32F, cv::Scalar(0)), mask(240, 320, CV_8U, cv::Scalar(0));
  disp.at<float>(v, u) = float(d0 + delta);
  *height = (T * cam.triangulate(u, v, d0 + delta)).z();
  std::vector<Eigen::Vector2d> obst, fr;
  projectView(disp, mask, cam, T, p, &obst, &fr);
  return obst.size();
}

// A floor pixel whose disparity is 1 px off stands 6 cm "above" the floor at 1.9 m: it used
// to be marked (min_height 5 cm) and the office corridor filled with phantom cells.
TEST(ProjectView, FloorDisparityErrorsAreNotObstacles) {
  ProjectionParams p;
  p.left_margin = 0;
  double h = 0;
  EXPECT_EQ(obstaclesFor(0.0, p, &h), 0u);
  EXPECT_NEAR(h, 0.0, 1e-9);
  EXPECT_EQ(obstaclesFor(1.0, p, &h), 0u) << "1 px off";
  EXPECT_GT(h, p.min_height);  // the old rule's obstacle
  EXPECT_EQ(obstaclesFor(5.0, p, &h), 1u) << "a real obstacle: 5 px closer than the floor";
  EXPECT_GT(h, 0.2);
  p.floor_disparity_margin = 0;  // the old rule
  EXPECT_EQ(obstaclesFor(1.0, p, &h), 1u);
}

// A wall pixel 1 m up, straight ahead at `depth` (level camera), plus a floor-mask pixel at the
// same depth: how many of each projectView keeps.
void wallAndFloorAt(double depth, const ProjectionParams& p, size_t* obst, size_t* fr) {
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  const Eigen::Isometry3d T = camera(0.0);
  const float d = float(cam.fx * cam.baseline / depth);
  cv::Mat disp(240, 320, CV_32F, cv::Scalar(0)), mask(240, 320, CV_8U, cv::Scalar(0));
  disp.at<float>(120, 160) = d;
  disp.at<float>(120, 200) = d;
  mask.at<unsigned char>(120, 200) = 255;
  std::vector<Eigen::Vector2d> o, f;
  projectView(disp, mask, cam, T, p, &o, &f);
  *obst = o.size();
  *fr = f.size();
  if (!o.empty()) {
    EXPECT_NEAR(o[0].x(), depth, 1e-6);
  }
}

// Obstacles are marked within obstacle_range only (a far wall read a few px too close became a
// phantom band across the corridor at the 4 m max_range); floor pixels clear up to max_range.
// The optional pixel list names each kept obstacle point's pixel, in order; floor pixels and
// dropped ones are not in it.
TEST(ProjectView, ObstaclePixelsNameTheirPoints) {
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  const Eigen::Isometry3d T = camera(0.0);
  cv::Mat disp(240, 320, CV_32F, cv::Scalar(0)), mask(240, 320, CV_8U, cv::Scalar(0));
  const float d = float(cam.fx * cam.baseline / 1.5);  // 1.5 m away
  disp.at<float>(100, 200) = d;                          // above the horizon: an obstacle
  disp.at<float>(110, 240) = d;
  disp.at<float>(104, 220) = d;
  mask.at<unsigned char>(104, 220) = 255;                // a floor pixel
  ProjectionParams p;
  p.left_margin = 0;
  std::vector<Eigen::Vector2d> obst, fr;
  std::vector<Eigen::Vector2i> px = {{1, 1}};            // cleared first
  projectView(disp, mask, cam, T, p, &obst, &fr, &px);
  ASSERT_EQ(obst.size(), 2u);
  ASSERT_EQ(px.size(), 2u);
  EXPECT_EQ(fr.size(), 1u);
  EXPECT_EQ(px[0], Eigen::Vector2i(200, 100));
  EXPECT_EQ(px[1], Eigen::Vector2i(240, 110));
  for (size_t i = 0; i < 2; ++i)
    EXPECT_LT((obst[i] - (T * cam.triangulate(px[i].x(), px[i].y(), d)).head<2>()).norm(), 1e-12);
}

TEST(ProjectView, ObstaclesBeyondObstacleRangeAreNotMarked) {
  ProjectionParams p;
  p.left_margin = 0;
  ASSERT_LT(p.obstacle_range, p.max_range);
  size_t o = 0, f = 0;
  wallAndFloorAt(0.8 * p.obstacle_range, p, &o, &f);
  EXPECT_EQ(o, 1u);
  EXPECT_EQ(f, 1u);
  wallAndFloorAt(0.5 * (p.obstacle_range + p.max_range), p, &o, &f);
  EXPECT_EQ(o, 0u) << "beyond obstacle_range";
  EXPECT_EQ(f, 1u) << "floor still clears";
  wallAndFloorAt(1.1 * p.max_range, p, &o, &f);
  EXPECT_EQ(o + f, 0u);
  p.obstacle_range = p.max_range;  // the old rule marks the far wall pixel
  wallAndFloorAt(0.5 * (2.5 + p.max_range), p, &o, &f);
  EXPECT_EQ(o, 1u);
}

// A localization 3 cm too high and pitched 0.7 deg: the floor 0.9 m ahead triangulates ~4 cm
// above the floor with the 6-DoF pose, on the floor with the planar one; x, y, yaw are kept.
TEST(ProjectView, PlanarCameraPoseDropsTheLocalizationsHeightAndTilt) {
  const Eigen::Isometry3d T_base_cam = camera(0.5);  // 1 m up, tilted 0.5 rad, base at the origin
  Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();
  T_map_base.linear() = (Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(-0.7 * M_PI / 180, Eigen::Vector3d::UnitY())).toRotationMatrix();
  T_map_base.translation() << 2.0, 3.0, 0.03;
  const Eigen::Isometry3d T6 = T_map_base * T_base_cam;
  const Eigen::Isometry3d P = planarCameraPose(T6, T_base_cam);
  EXPECT_NEAR(P.translation().z(), 1.0, 1e-9);
  EXPECT_NEAR(P.translation().x(), T6.translation().x(), 0.02);
  EXPECT_NEAR(P.translation().y(), T6.translation().y(), 0.02);
  const Eigen::Vector3d floor_in_base(0.9, 0.0, 0.0);
  const Eigen::Vector3d in_cam = T_base_cam.inverse() * floor_in_base;
  EXPECT_GT((T6 * in_cam).z(), 0.035);
  EXPECT_NEAR((P * in_cam).z(), 0.0, 1e-9);
  const Eigen::Vector3d xb = (P * T_base_cam.inverse()).linear().col(0);
  EXPECT_NEAR(std::atan2(xb.y(), xb.x()), 0.8, 1e-9);
}

}  // namespace
}  // namespace nav
}  // namespace sigma
