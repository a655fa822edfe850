// Two-view matching (view_matcher.h) against ground truth: the OpenCV graf1 -> graf3 pair with
// its homography H1to3p (Debian's opencv-doc), with and without the homography check, and
// synthetic point sets with a known homography, a second plane and outliers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>

#include "features/sift_stereo_matcher.h"
#include "features/test_data.h"
#include "features/view_matcher.h"

namespace sigma {
namespace {

cv::Point2f apply(const cv::Matx33d& H, const cv::Point2f& p) {
  const cv::Vec3d t = H * cv::Vec3d(p.x, p.y, 1.0);
  return {static_cast<float>(t[0] / t[2]), static_cast<float>(t[1] / t[2])};
}

// graf1/graf3, their SIFT features (extracted once for all tests) and H1to3p.
class Graf : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    g1_ = cv::imread(kOpenCvData + "graf1.png", cv::IMREAD_GRAYSCALE);
    g3_ = cv::imread(kOpenCvData + "graf3.png", cv::IMREAD_GRAYSCALE);
    cv::FileStorage fs(kOpenCvData + "H1to3p.xml", cv::FileStorage::READ);
    if (g1_.empty() || g3_.empty() || !fs.isOpened()) return;
    cv::Mat H;
    fs.getFirstTopLevelNode() >> H;
    H.convertTo(H, CV_64F);
    truth_ = cv::Matx33d(H.ptr<double>());
    SiftStereoParams p;
    p.max_keypoints = 2000;
    p.keypoint_reference_area = 0;
    const SiftStereoMatcher sift(p);
    sift.extract(g1_, &k1_, &d1_);
    sift.extract(g3_, &k3_, &d3_);
  }
  void SetUp() override {
    ASSERT_FALSE(g1_.empty()) << kOpenCvData << "graf1.png/graf3.png missing (opencv-doc)";
    ASSERT_GT(k1_.size(), 500u);
  }
  // Share of (p1, p2) within 3 px of H1to3p: over all, and over graf1 y < 500 px (the main
  // wall: below the ledge at y ~ 520 px the wall base stands off the plane of H1to3p).
  struct Rate {
    int n = 0, good = 0, n_wall = 0, good_wall = 0;
    double all() const { return n ? 1.0 * good / n : 0; }
    double wall() const { return n_wall ? 1.0 * good_wall / n_wall : 0; }
  };
  static void count(const cv::Point2f& p1, const cv::Point2f& p2, Rate* r) {
    const bool good = transferError(truth_, p1, p2) <= 3.0;
    ++r->n;
    r->good += good;
    if (p1.y < 500) {
      ++r->n_wall;
      r->good_wall += good;
    }
  }
  static Rate rate(const ViewMatchResult& res) {
    Rate r;
    for (const ViewMatch& m : res.matches) count(m.p1, m.p2, &r);
    return r;
  }

  static cv::Mat g1_, g3_, d1_, d3_;
  static std::vector<cv::KeyPoint> k1_, k3_;
  static cv::Matx33d truth_;
};
cv::Mat Graf::g1_, Graf::g3_, Graf::d1_, Graf::d3_;
std::vector<cv::KeyPoint> Graf::k1_, Graf::k3_;
cv::Matx33d Graf::truth_;

TEST_F(Graf, RefinementWithoutAnyModelAgreesWithH1to3pOnTheWall) {
  ViewMatchParams plain;
  plain.refine = false;
  const ViewMatchResult raw = matchViews(g1_, g3_, k1_, d1_, k3_, d3_, plain);
  const ViewMatchResult ref = matchViews(g1_, g3_, k1_, d1_, k3_, d3_);  // ratio+mutual+ECC
  const Rate a = rate(raw), b = rate(ref);
  const RefineStats& st = ref.refine_stats;
  std::printf("graf1->graf3 ratio+mutual: %d matches, %.1f %% within 3 px of H1to3p "
              "(main wall: %d, %.1f %%)\n", a.n, 100 * a.all(), a.n_wall, 100 * a.wall());
  std::printf("after refineMatchesAffine: %d matches, %.1f %% within 3 px (main wall: %d, "
              "%.1f %%); dropped: border %d, ecc fail %d, low zncc %d, too far %d\n", b.n,
              100 * b.all(), b.n_wall, 100 * b.wall(), st.border, st.not_converged,
              st.low_zncc, st.too_far);
  ASSERT_GE(a.n, 300);
  EXPECT_EQ(raw.ratio_mutual, ref.ratio_mutual);
  ASSERT_GE(b.n_wall, 200);
  EXPECT_GE(b.wall(), 0.90);
  EXPECT_GT(b.all(), a.all() + 0.05);
  EXPECT_GT(b.wall(), a.wall() + 0.05);
}

TEST_F(Graf, HomographyCheckKeepsMatchesWithinThreePixelsOfH1to3p) {
  ViewMatchParams p;
  p.homography = true;
  const ViewMatchResult res = matchViews(g1_, g3_, k1_, d1_, k3_, d3_, p);
  // Wall grid points of graf1 for comparing the fitted homography with H1to3p.
  std::vector<cv::Point2f> grid;
  for (float y = 40; y < 500; y += 40)
    for (float x = 40; x < 780; x += 40) grid.emplace_back(x, y);
  auto check = [&](const char* what, const cv::Matx33d& H, int ransac, const Rate& r) {
    std::vector<double> d;
    for (const auto& g : grid) d.push_back(cv::norm(apply(H, g) - apply(truth_, g)));
    std::sort(d.begin(), d.end());
    std::printf("%s: RANSAC %d, kept %d: %.1f %% within 3 px of H1to3p; fitted H vs H1to3p on "
                "the wall grid: median %.2f px, max %.2f px\n", what, ransac, r.n,
                100 * r.all(), d[d.size() / 2], d.back());
    EXPECT_GE(r.n, 250) << what;
    EXPECT_GE(r.all(), 0.90) << what;
    EXPECT_LT(d[d.size() / 2], 1.0) << what;
    EXPECT_LT(d.back(), 3.0) << what;
  };
  std::printf("graf1->graf3: %d ratio+mutual, %d refined\n", res.ratio_mutual, res.refined);
  ASSERT_TRUE(res.homography_found);
  check("matchViews seed 1", res.homography, res.ransac_inliers, rate(res));

  // Other RANSAC seeds on the same refined matches.
  p.homography = false;
  const ViewMatchResult refined = matchViews(g1_, g3_, k1_, d1_, k3_, d3_, p);
  std::vector<cv::Point2f> p1, p2;
  for (const ViewMatch& m : refined.matches) {
    p1.push_back(m.p1);
    p2.push_back(m.p2);
  }
  for (uint64_t seed = 2; seed <= 6; ++seed) {
    p.seed = seed;
    cv::Matx33d H;
    std::vector<uint8_t> in;
    int consensus = 0;
    ASSERT_TRUE(fitHomography(p1, p2, p, &H, &in, &consensus));
    Rate r;
    for (size_t i = 0; i < p1.size(); ++i)
      if (in[i]) count(p1[i], p2[i], &r);
    check(("seed " + std::to_string(seed)).c_str(), H, consensus, r);
  }
  // Same seed, same answer.
  p.homography = true;
  p.seed = 1;
  const ViewMatchResult again = matchViews(g1_, g3_, k1_, d1_, k3_, d3_, p);
  ASSERT_EQ(again.matches.size(), res.matches.size());
  for (size_t i = 0; i < res.matches.size(); ++i) {
    EXPECT_EQ(again.matches[i].index1, res.matches[i].index1);
    EXPECT_EQ(again.matches[i].p2, res.matches[i].p2);
  }
}

// 150 points on plane A (known H), 90 on a second plane B (another homography), 60 random
// outliers, 0.2 px noise: the fit finds A, keeps its points and nothing else.
TEST(FitHomography, FindsTheDominantPlaneAmongASecondPlaneAndOutliers) {
  const cv::Matx33d HA(0.9, -0.2, 40, 0.15, 1.05, -20, 2e-4, -1e-4, 1);
  const cv::Matx33d HB(0.9, -0.2, 52, 0.15, 1.05, -20, 2e-4, -1e-4, 1);  // 12 px parallax
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> ux(0, 640), uy(0, 480);
  std::normal_distribution<float> noise(0, 0.2f);
  std::vector<cv::Point2f> p1, p2;
  std::vector<int> label;
  for (int i = 0; i < 300; ++i) {
    const cv::Point2f a(ux(rng), uy(rng));
    const int l = i < 150 ? 0 : i < 240 ? 1 : 2;
    const cv::Point2f b = l == 2 ? cv::Point2f(ux(rng), uy(rng)) : apply(l ? HB : HA, a);
    p1.push_back(a);
    p2.push_back(b + cv::Point2f(noise(rng), noise(rng)));
    label.push_back(l);
  }
  ViewMatchParams params;
  params.seed = 3;
  cv::Matx33d H;
  std::vector<uint8_t> in;
  int consensus = 0;
  ASSERT_TRUE(fitHomography(p1, p2, params, &H, &in, &consensus));
  int a_kept = 0, others_kept = 0;
  for (size_t i = 0; i < p1.size(); ++i) (label[i] == 0 ? a_kept : others_kept) += in[i];
  double worst = 0;
  for (float y = 0; y <= 480; y += 60)
    for (float x = 0; x <= 640; x += 80)
      worst = std::max(worst, cv::norm(apply(H, {x, y}) - apply(HA, {x, y})));
  EXPECT_GE(a_kept, 148);
  EXPECT_EQ(others_kept, 0);
  EXPECT_GE(consensus, 140);
  EXPECT_LT(worst, 0.2);
}

TEST(FitHomography, TooFewPointsAndBadInput) {
  cv::Matx33d H;
  std::vector<uint8_t> in;
  const std::vector<cv::Point2f> three = {{0, 0}, {1, 0}, {0, 1}};
  EXPECT_FALSE(fitHomography(three, three, {}, &H, &in));
  EXPECT_EQ(in, std::vector<uint8_t>(3, 0));
  EXPECT_THROW(fitHomography(three, {{0, 0}}, {}, &H, &in), std::invalid_argument);
}

TEST(MatchDescriptors, RatioAndMutualTests) {
  // d1 rows: 0 -> clearly d2 row 0; 1 -> ambiguous between d2 rows 1 and 2; 2 -> d2 row 0 too,
  // but row 0's best back is d1 row 0 (not mutual).
  cv::Mat d1 = (cv::Mat_<float>(3, 2) << 0, 0, 10, 10, 0.5, 0);
  cv::Mat d2 = (cv::Mat_<float>(3, 2) << 0.1, 0, 10, 10.5, 10.5, 10);
  const auto m = matchDescriptors(d1, d2, 0.8, true);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].queryIdx, 0);
  EXPECT_EQ(m[0].trainIdx, 0);
  EXPECT_EQ(matchDescriptors(d1, d2, 0.8, false).size(), 2u);  // row 2 kept without mutual
  EXPECT_THROW(matchDescriptors(d1, cv::Mat::zeros(3, 4, CV_32F), 0.8, true),
               std::invalid_argument);
  const std::vector<cv::KeyPoint> one(1);
  EXPECT_THROW(matchViews(cv::Mat(), cv::Mat(), one, d1, one, d2), std::invalid_argument);
}

}  // namespace
}  // namespace sigma
