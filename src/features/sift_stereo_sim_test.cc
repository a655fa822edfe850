// SIFT stereo matching on simulator frames with known depth (worlds/office.yaml, software
// renderer with pixel noise): matched points must lie within the covariance they claim, and
// gross mismatches must be rare.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/LU>
#include <opencv2/core.hpp>

#include "common/pose.h"
#include "features/sift_stereo_matcher.h"
#include "sim/stereo_renderer.h"
#include "sim/world.h"

namespace sigma {
namespace {

struct SimErrors {
  int n = 0, outliers = 0, inside3 = 0, at_edges = 0;
  double median_disparity_error = 0;
};

// Camera (left optical frame) at 1 m height at waypoint `from`, looking toward `to`.
Eigen::Isometry3d cameraPose(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                             double extra_yaw) {
  const Eigen::Vector2d d = to - from;
  const double yaw = std::atan2(d.y(), d.x()) + extra_yaw;
  Eigen::Isometry3d T = poseFromXYYaw(from.x(), from.y(), yaw);
  T.translation().z() = 1.0;
  T.linear() = T.linear() * baseToOptical();
  return T;
}

TEST(SiftStereoSim, OfficeFramesWithinClaimedCovariance) {
  const std::string root = SIGMA_SOURCE_DIR;
  const sim::World world = sim::loadWorld(root + "/worlds/office.yaml");
  const auto path = sim::loadPath(root + "/worlds/paths/office_loop50.csv");
  ASSERT_GE(path.size(), 4u);
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66.0 * M_PI / 180.0, 0.12);
  sim::RenderOptions opt;
  opt.pixel_noise_sigma = 2.0;
  opt.seed = 3;
  sim::StereoRenderer renderer(world, cam, opt);
  const SiftStereoMatcher matcher;  // default parameters

  SimErrors e;
  std::vector<double> rel;
  int frames = 0;
  for (size_t w = 0; w + 1 < path.size(); ++w) {
    for (const double yaw : {0.0, 0.6}) {
      cv::Mat left, right, depth;
      renderer.render(cameraPose(path[w], path[w + 1], yaw), 0.0, &left, &right, &depth);
      const StereoFrame f = matcher.match(left, right, cam);
      ++frames;
      for (const StereoFeature& s : f.features) {
        const int u = static_cast<int>(std::lround(s.u_left));
        const int v = static_cast<int>(std::lround(s.v_left));
        if (u < 1 || v < 1 || u >= depth.cols - 1 || v >= depth.rows - 1) continue;
        // Ground truth is ambiguous on depth edges (a keypoint straddles two surfaces).
        float lo = 1e9f, hi = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const float z = depth.at<float>(v + dy, u + dx);
            lo = std::min(lo, z);
            hi = std::max(hi, z);
          }
        if (lo <= 0 || hi > 1.05f * lo) {
          ++e.at_edges;
          continue;
        }
        // Depth at the subpixel location (bilinear).
        const double fu = s.u_left - std::floor(s.u_left), fv = s.v_left - std::floor(s.v_left);
        const int u0 = static_cast<int>(std::floor(s.u_left)), v0 = static_cast<int>(std::floor(s.v_left));
        const double z = (1 - fv) * ((1 - fu) * depth.at<float>(v0, u0) + fu * depth.at<float>(v0, u0 + 1)) +
                         fv * ((1 - fu) * depth.at<float>(v0 + 1, u0) + fu * depth.at<float>(v0 + 1, u0 + 1));
        const Eigen::Vector3d truth((s.u_left - cam.cx) / cam.fx * z, (s.v_left - cam.cy) / cam.fy * z, z);
        const double d_true = cam.fx * cam.baseline / z;
        ++e.n;
        if (std::abs((s.u_left - s.u_right) - d_true) > 2.0) ++e.outliers;
        const Eigen::Vector3d err = s.P - truth;
        if (err.dot(s.C.inverse() * err) <= 9.0) ++e.inside3;
        rel.push_back(std::abs((s.u_left - s.u_right) - d_true));
      }
    }
  }
  ASSERT_FALSE(rel.empty());
  std::nth_element(rel.begin(), rel.begin() + rel.size() / 2, rel.end());
  e.median_disparity_error = rel[rel.size() / 2];
  std::printf("office: %d frames, %d matches with ground truth (%d on depth edges skipped), "
              "%.2f %% outliers (|disparity error| > 2 px), %.1f %% inside 3 sigma, median "
              "|disparity error| %.3f px\n", frames, e.n, e.at_edges, 100.0 * e.outliers / e.n,
              100.0 * e.inside3 / e.n, e.median_disparity_error);
  ASSERT_GE(e.n, 20 * frames);
  EXPECT_LT(e.outliers, 0.05 * e.n);
  EXPECT_GE(e.inside3, 0.90 * e.n);
  EXPECT_LT(e.median_disparity_error, 0.25);
}

}  // namespace
}  // namespace sigma
