// Ceres pose refinement: accuracy on noisy synthetic stereo observations and consistency of
// the claimed 6x6 covariance (normalised estimation error squared over many seeds).
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <random>

#include "odometry/pose_refiner.h"

namespace sigma {
namespace {

std::vector<StereoCorrespondence> makeScene(const StereoCamera& cam, const Eigen::Isometry3d& T,
                                            double sigma_px, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-3, 3), uz(1.5, 9);
  std::normal_distribution<double> noise(0, sigma_px);
  std::vector<StereoCorrespondence> out;
  while (static_cast<int>(out.size()) < n) {
    const Eigen::Vector3d Pp(ux(rng), ux(rng) * 0.5, uz(rng));
    const Eigen::Vector3d Pc = T.inverse() * Pp;
    double u, v, d, u2, v2, d2;
    if (!cam.project(Pp, &u, &v, &d) || !cam.project(Pc, &u2, &v2, &d2)) continue;
    if (u < 0 || u >= cam.width || v < 0 || v >= cam.height) continue;
    if (u2 < 0 || u2 >= cam.width || v2 < 0 || v2 >= cam.height) continue;
    StereoCorrespondence c;
    // Observations: left (u, v) and right column, each with independent pixel noise.
    const double ulp = u + noise(rng), vlp = v + noise(rng), urp = u - d + noise(rng);
    const double ulc = u2 + noise(rng), vlc = v2 + noise(rng), urc = u2 - d2 + noise(rng);
    c.uvd_prev = Eigen::Vector3d(ulp, vlp, ulp - urp);
    c.uvd_cur = Eigen::Vector3d(ulc, vlc, ulc - urc);
    c.P_prev = cam.triangulate(ulp, vlp, ulp - urp);
    c.P_cur = cam.triangulate(ulc, vlc, ulc - urc);
    out.push_back(c);
  }
  return out;
}

TEST(PoseRefiner, RecoversMotionFromNoisyStereo) {
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66.0 * M_PI / 180, 0.12);
  const Eigen::Isometry3d T = poseFromRpyXyz((Vector6d() << 0.01, -0.06, 0.02, 0.03, 0.0, 0.15)
                                                 .finished());
  const auto corr = makeScene(cam, T, 0.3, 120, 5);
  PoseRefinerParams p;
  const PoseRefinement r = refinePose(cam, corr, Eigen::Isometry3d::Identity(), p);
  ASSERT_TRUE(r.converged);
  EXPECT_LT((r.delta.translation() - T.translation()).norm(), 0.01);
  EXPECT_LT(rotationAngle(r.delta, T) * 180 / M_PI, 0.1);
  EXPECT_TRUE(r.covariance_ok);
  EXPECT_LT(r.rms_px, 1.0);
}

TEST(PoseRefiner, CovarianceMatchesActualErrors) {
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66.0 * M_PI / 180, 0.12);
  const Eigen::Isometry3d T = poseFromRpyXyz((Vector6d() << 0.0, 0.04, 0.0, 0.02, 0.0, 0.1)
                                                 .finished());
  PoseRefinerParams p;
  p.pixel_sigma = 0.5;
  p.scale_covariance = false;
  double nees = 0;
  const int runs = 40;
  for (int s = 0; s < runs; ++s) {
    const auto corr = makeScene(cam, T, 0.5, 80, 100 + s);
    const PoseRefinement r = refinePose(cam, corr, Eigen::Isometry3d::Identity(), p);
    ASSERT_TRUE(r.covariance_ok);
    const Vector6d e = rpyXyzFromPose(r.delta) - rpyXyzFromPose(T);
    nees += e.dot(r.covariance.inverse() * e);
  }
  nees /= runs;
  std::printf("mean NEES %.2f (6 for a consistent covariance)\n", nees);
  // The 3D points of both frames carry the same pixel noise as the observations, which the
  // model does not propagate: a consistent-or-slightly-optimistic covariance is expected.
  EXPECT_GT(nees, 3.0);
  EXPECT_LT(nees, 20.0);
}

}  // namespace
}  // namespace sigma
