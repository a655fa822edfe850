// Normalised 8-point essential matrix in RANSAC on synthetic correspondences with outliers.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <random>

#include <Eigen/Geometry>

#include "odometry/essential_ransac.h"

namespace sigma {
namespace {

TEST(EssentialRansac, RecoversRotationAndRejectsOutliers) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> ux(-2, 2), uz(1.5, 8);
  std::normal_distribution<double> noise(0, 0.5 / 300.0);  // 0.5 px at f = 300
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.08, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.05, -0.01, -0.15);  // x_cur = R x_prev + t
  std::vector<Eigen::Vector2d> prev, cur;
  std::vector<bool> truth;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d P(ux(rng), ux(rng) * 0.6, uz(rng));
    const Eigen::Vector3d Q = R * P + t;
    prev.push_back(P.hnormalized() + Eigen::Vector2d(noise(rng), noise(rng)));
    if (i % 5 == 0) {  // 20 % gross outliers
      cur.push_back(Eigen::Vector2d(ux(rng) * 0.4, ux(rng) * 0.3));
      truth.push_back(false);
    } else {
      cur.push_back(Q.hnormalized() + Eigen::Vector2d(noise(rng), noise(rng)));
      truth.push_back(true);
    }
  }
  EssentialRansacParams p;
  p.focal_px = 300;
  p.threshold_px = 1.5;
  p.seed = 1;
  const EssentialResult e = estimateEssentialRansac(prev, cur, p);
  ASSERT_TRUE(e.ok);
  int tp = 0, fp = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    if (e.inliers[i] && truth[i]) ++tp;
    if (e.inliers[i] && !truth[i]) ++fp;
  }
  EXPECT_GE(tp, 150);  // of 160 true inliers
  EXPECT_LE(fp, 4);  // outliers that happen to lie on their epipolar line cannot be told apart
  const double angle_err = Eigen::AngleAxisd(e.R.transpose() * R).angle();
  EXPECT_LT(angle_err * 180 / M_PI, 0.5);
  EXPECT_GT(e.t.normalized().dot(t.normalized()), 0.98);
  // Same seed, same answer.
  const EssentialResult again = estimateEssentialRansac(prev, cur, p);
  EXPECT_EQ(again.inliers, e.inliers);
}

TEST(EssentialRansac, TooFewPointsFails) {
  std::vector<Eigen::Vector2d> a(7, Eigen::Vector2d::Zero()), b = a;
  EXPECT_FALSE(estimateEssentialRansac(a, b, {}).ok);
}

}  // namespace
}  // namespace sigma
