// refineMatchesAffine against exact ground truth: graf1 warped by a known affine map (so every
// correct correspondence is known to machine precision), plus bad input. The graf1 -> graf3
// real-viewpoint test is in view_matcher_test.cc.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "features/match_refinement.h"
#include "features/sift_stereo_matcher.h"
#include "features/test_data.h"

namespace sigma {
namespace {

TEST(RefineMatchesAffine, RecoversKnownAffineWarpToSubpixel) {
  const cv::Mat g1 = cv::imread(kOpenCvData + "graf1.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(g1.empty());
  // Anisotropic affine (shear + 0.8/0.95 scaling + 20 deg rotation): not a similarity, so the
  // SIFT scale/orientation prediction alone is off and ECC has to recover the shear.
  const double th = 20 * CV_PI / 180;
  const cv::Matx22d R(std::cos(th), -std::sin(th), std::sin(th), std::cos(th));
  const cv::Matx22d S(0.8, 0.15, 0.0, 0.95);
  const cv::Matx22d A = R * S;
  const cv::Matx23d M(A(0, 0), A(0, 1), 120.3, A(1, 0), A(1, 1), -40.7);
  cv::Mat g2;
  cv::warpAffine(g1, g2, cv::Mat(M), g1.size(), cv::INTER_CUBIC);

  SiftStereoParams p;
  p.max_keypoints = 1500;
  p.keypoint_reference_area = 0;
  SiftStereoMatcher matcher(p);
  std::vector<cv::KeyPoint> k1, k2;
  cv::Mat d1, d2;
  matcher.extract(g1, &k1, &d1);
  matcher.extract(g2, &k2, &d2);
  cv::BFMatcher bf(cv::NORM_L2, true);  // mutual best
  std::vector<cv::DMatch> matches;
  bf.match(d1, d2, matches);
  ASSERT_GT(matches.size(), 300u);
  auto truth = [&](cv::Point2f x) {
    return cv::Point2f(M(0, 0) * x.x + M(0, 1) * x.y + M(0, 2),
                       M(1, 0) * x.x + M(1, 1) * x.y + M(1, 2));
  };
  std::vector<double> raw_err;
  for (const auto& m : matches) {
    const double e = cv::norm(truth(k1[m.queryIdx].pt) - k2[m.trainIdx].pt);
    if (e < 3) raw_err.push_back(e);  // correct matches only, for the before/after median
  }
  RefineStats st;
  const auto ref = refineMatchesAffine(g1, g2, k1, k2, matches, {}, &st);
  std::vector<double> err;
  int within1 = 0;
  for (const auto& r : ref) {
    const double e = cv::norm(truth(r.p1) - r.p2);
    err.push_back(e);
    within1 += e <= 1.0;
  }
  ASSERT_GT(ref.size(), 200u);
  std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
  std::nth_element(raw_err.begin(), raw_err.begin() + raw_err.size() / 2, raw_err.end());
  const double med = err[err.size() / 2], raw_med = raw_err[raw_err.size() / 2];
  std::printf("affine warp: %zu matches -> %zu refined (border %d, ecc fail %d, low zncc %d, "
              "too far %d); %.1f %% within 1 px, median error %.3f px (raw correct: %.3f)\n",
              matches.size(), ref.size(), st.border, st.not_converged, st.low_zncc, st.too_far,
              100.0 * within1 / ref.size(), med, raw_med);
  EXPECT_GE(within1, 0.97 * ref.size());
  EXPECT_LT(med, 0.1);
  EXPECT_LT(med, 0.5 * raw_med);
  // The refined local affine is the true one.
  int affine_ok = 0;
  for (const auto& r : ref) {
    double d = 0;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) d = std::max(d, std::abs(r.affine(i, j) - A(i, j)));
    affine_ok += d < 0.05;
  }
  EXPECT_GE(affine_ok, 0.9 * ref.size());
}

TEST(RefineMatchesAffine, BadInputThrowsAndFlatImageKeepsNothing) {
  const cv::Mat flat(200, 200, CV_8U, cv::Scalar(128));
  std::vector<cv::KeyPoint> k = {cv::KeyPoint(100, 100, 8, 0)};
  std::vector<cv::DMatch> m = {cv::DMatch(0, 0, 0)};
  EXPECT_THROW(refineMatchesAffine(cv::Mat(), flat, k, k, m), std::invalid_argument);
  std::vector<cv::DMatch> bad = {cv::DMatch(0, 3, 0)};
  EXPECT_THROW(refineMatchesAffine(flat, flat, k, k, bad), std::invalid_argument);
  RefineStats st;
  EXPECT_TRUE(refineMatchesAffine(flat, flat, k, k, m, {}, &st).empty());
  EXPECT_EQ(st.input, 1);
  EXPECT_EQ(st.not_converged + st.low_zncc, 1);
}

}  // namespace
}  // namespace sigma
