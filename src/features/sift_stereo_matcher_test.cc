// SIFT stereo matching against exact ground truth: a textured slanted plane rendered into a
// rectified pair with known disparity everywhere, and the OpenCV graf1/graf3 pair with its
// homography H1to3p (from Debian's opencv-doc).
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "features/match_refinement.h"
#include "features/sift_stereo_matcher.h"

namespace sigma {
namespace {

const std::string kOpenCvData = "/usr/share/doc/opencv-doc/examples/data/";

// A plane through O spanned by e1, e2 (left optical frame), textured with `tex`: texture
// pixel (a, b) sits at O + a*m*e1 + b*m*e2.
struct TexturedPlane {
  Eigen::Vector3d O, e1, e2;
  double m;  // metres per texture pixel

  Eigen::Vector3d normal() const { return e1.cross(e2).normalized(); }
  // Homography texture pixel -> image pixel of a camera at +x offset `bx` from the left one.
  cv::Mat homography(const StereoCamera& cam, double bx) const {
    Eigen::Matrix3d K;
    K << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1;
    Eigen::Matrix3d A;
    A.col(0) = e1 * m;
    A.col(1) = e2 * m;
    A.col(2) = O - Eigen::Vector3d(bx, 0, 0);
    const Eigen::Matrix3d H = K * A;
    cv::Mat h(3, 3, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) h.at<double>(r, c) = H(r, c);
    return h;
  }
  // True 3D point seen at left pixel (u, v).
  Eigen::Vector3d pointAt(const StereoCamera& cam, double u, double v) const {
    const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
    const Eigen::Vector3d n = normal();
    return ray * (n.dot(O) / n.dot(ray));
  }
};

cv::Mat loadGrey(const std::string& name) {
  cv::Mat m = cv::imread(kOpenCvData + name, cv::IMREAD_GRAYSCALE);
  if (m.empty()) ADD_FAILURE() << "cannot read " << kOpenCvData << name << " (opencv-doc)";
  return m;
}

// Renders the plane into a rectified pair with seeded Gaussian pixel noise and a small gain
// difference between the cameras.
void renderPair(const TexturedPlane& plane, const cv::Mat& tex, const StereoCamera& cam,
                unsigned seed, cv::Mat* left, cv::Mat* right) {
  const cv::Size size(cam.width, cam.height);
  cv::Mat l, r;
  cv::warpPerspective(tex, l, plane.homography(cam, 0), size, cv::INTER_CUBIC,
                      cv::BORDER_CONSTANT, 30);
  cv::warpPerspective(tex, r, plane.homography(cam, cam.baseline), size, cv::INTER_CUBIC,
                      cv::BORDER_CONSTANT, 30);
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.f, 2.f);
  l.convertTo(l, CV_32F);
  r.convertTo(r, CV_32F, 0.95, 4.0);
  for (cv::Mat* m : {&l, &r})
    for (int y = 0; y < m->rows; ++y)
      for (int x = 0; x < m->cols; ++x) m->at<float>(y, x) += noise(rng);
  l.convertTo(*left, CV_8U);
  r.convertTo(*right, CV_8U);
}

struct PlaneErrors {
  int n = 0, outliers = 0, inside3 = 0;
  double median_depth_error = 0;
};

PlaneErrors evaluate(const StereoFrame& frame, const TexturedPlane& plane,
                     const StereoCamera& cam) {
  PlaneErrors e;
  std::vector<double> dz;
  for (const StereoFeature& f : frame.features) {
    const Eigen::Vector3d truth = plane.pointAt(cam, f.u_left, f.v_left);
    const double d_true = cam.fx * cam.baseline / truth.z();
    const double d = f.u_left - f.u_right;
    ++e.n;
    if (std::abs(d - d_true) > 2.0) ++e.outliers;  // gross mismatch
    const Eigen::Vector3d err = f.P - truth;
    if (err.dot(f.C.inverse() * err) <= 9.0) ++e.inside3;  // Mahalanobis distance <= 3
    dz.push_back(std::abs(err.z()));
  }
  if (!dz.empty()) {
    std::nth_element(dz.begin(), dz.begin() + dz.size() / 2, dz.end());
    e.median_depth_error = dz[dz.size() / 2];
  }
  return e;
}

TEST(SiftStereoMatcher, SlantedPlaneWithinClaimedCovariance) {
  const cv::Mat tex = loadGrey("graf1.png");
  ASSERT_FALSE(tex.empty());
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66.0 * M_PI / 180.0, 0.12);
  // Plane 2..3.5 m away, slanted 35 degrees about the vertical axis.
  TexturedPlane plane;
  const double a = 35.0 * M_PI / 180.0;
  plane.e1 = Eigen::Vector3d(std::cos(a), 0, std::sin(a));
  plane.e2 = Eigen::Vector3d(0, 1, 0);
  plane.m = 4.0 / tex.cols;
  plane.O = Eigen::Vector3d(0, 0, 2.6) - plane.e1 * (0.5 * tex.cols * plane.m) -
            plane.e2 * (0.5 * tex.rows * plane.m);
  cv::Mat left, right;
  renderPair(plane, tex, cam, 7, &left, &right);

  SiftStereoMatcher matcher;
  StereoMatchStats stats;
  const StereoFrame frame = matcher.match(left, right, cam, &stats);
  const PlaneErrors e = evaluate(frame, plane, cam);
  std::printf("plane: %d left, %d right keypoints, %d matches, %d refined, %d outliers, "
              "%.1f %% inside 3 sigma, median |dz| %.4f m\n", frame.left_keypoints,
              frame.right_keypoints, e.n, stats.subpixel_refined, e.outliers,
              100.0 * e.inside3 / std::max(1, e.n), e.median_depth_error);
  ASSERT_GE(e.n, 100);
  EXPECT_LT(e.outliers, 0.05 * e.n);
  EXPECT_GE(e.inside3, 0.90 * e.n);
  EXPECT_LT(e.median_depth_error, 0.05);
  for (size_t i = 0; i < frame.features.size(); ++i) {
    const StereoFeature& f = frame.features[i];
    EXPECT_LE(std::abs(f.v_left - f.v_right), matcher.params().row_tolerance);
    EXPECT_GT(f.P.z(), 0);
    if (i > 0) {  // one feature per left image location (sorted by v, u)
      const StereoFeature& g = frame.features[i - 1];
      EXPECT_FALSE(f.u_left == g.u_left && f.v_left == g.v_left) << "duplicate at " << f.u_left;
    }
  }
}

TEST(SiftStereoMatcher, SubpixelDisparityKeepsDepthAccurate) {
  const cv::Mat tex = loadGrey("graf1.png");
  ASSERT_FALSE(tex.empty());
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66.0 * M_PI / 180.0, 0.12);
  for (const double slant_deg : {0.0, 40.0}) {
    TexturedPlane plane;  // 3 m away, fronto-parallel or slanted about the vertical axis
    const double a = slant_deg * M_PI / 180.0;
    plane.e1 = Eigen::Vector3d(std::cos(a), 0, std::sin(a));
    plane.e2 = Eigen::Vector3d::UnitY();
    plane.m = 4.0 / tex.cols;
    plane.O = Eigen::Vector3d(0, 0, 3.0) - plane.e1 * 2.0 - plane.e2 * (0.5 * tex.rows * plane.m);
    cv::Mat left, right;
    renderPair(plane, tex, cam, 11, &left, &right);
    SiftStereoParams p;
    p.subpixel = false;
    const PlaneErrors raw = evaluate(SiftStereoMatcher(p).match(left, right, cam), plane, cam);
    p.subpixel = true;
    const PlaneErrors sub = evaluate(SiftStereoMatcher(p).match(left, right, cam), plane, cam);
    std::printf("slant %.0f deg: median |dz| %.4f m (keypoint disparity) vs %.4f m (ZNCC "
                "subpixel), n=%d, outliers %d/%d\n", slant_deg, raw.median_depth_error,
                sub.median_depth_error, sub.n, raw.outliers, sub.outliers);
    ASSERT_GE(sub.n, 100);
    // sigma_z at 3 m for 0.1 px of disparity error: 9 * 0.1 / (fx b) = 0.03 m
    EXPECT_LT(raw.median_depth_error, 0.03);
    EXPECT_LT(sub.median_depth_error, 0.03);
    EXPECT_LT(sub.outliers, 0.05 * sub.n);
  }
}

TEST(SiftStereoMatcher, DeterministicForSameImages) {
  const cv::Mat tex = loadGrey("graf3.png");
  ASSERT_FALSE(tex.empty());
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 60.0 * M_PI / 180.0, 0.12);
  TexturedPlane plane;
  plane.e1 = Eigen::Vector3d::UnitX();
  plane.e2 = Eigen::Vector3d(0, std::cos(0.4), std::sin(0.4));
  plane.m = 3.5 / tex.cols;
  plane.O = Eigen::Vector3d(-1.75, -1.2, 2.0);
  cv::Mat left, right;
  renderPair(plane, tex, cam, 3, &left, &right);
  SiftStereoMatcher matcher;
  const StereoFrame a = matcher.match(left, right, cam);
  const StereoFrame b = matcher.match(left.clone(), right.clone(), cam);
  ASSERT_GT(a.features.size(), 50u);
  ASSERT_EQ(a.features.size(), b.features.size());
  for (size_t i = 0; i < a.features.size(); ++i) {
    EXPECT_EQ(a.features[i].u_left, b.features[i].u_left);
    EXPECT_EQ(a.features[i].u_right, b.features[i].u_right);
    EXPECT_EQ(a.features[i].descriptor, b.features[i].descriptor);
  }
}

TEST(SiftStereoMatcher, DepthSigmaGrowsWithSquaredDepth) {
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66.0 * M_PI / 180.0, 0.12);
  SiftStereoMatcher matcher;
  const double d1 = cam.fx * cam.baseline / 2.0, d2 = cam.fx * cam.baseline / 4.0;
  const double s1 = std::sqrt(matcher.pointCovariance(cam, cam.cx, cam.cy, d1)(2, 2));
  const double s2 = std::sqrt(matcher.pointCovariance(cam, cam.cx, cam.cy, d2)(2, 2));
  EXPECT_NEAR(s2 / s1, 4.0, 1e-9);  // twice as far -> four times the depth sigma
  // sigma_z = z^2 sigma_d / (f b)
  EXPECT_NEAR(s1, 4.0 * matcher.params().disparity_sigma / (cam.fx * cam.baseline), 1e-12);
}

TEST(SiftStereoMatcher, BlackImagesGiveNoFeaturesAndBadInputThrows) {
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 1.0, 0.12);
  SiftStereoMatcher matcher;
  const cv::Mat black = cv::Mat::zeros(240, 320, CV_8U);
  const StereoFrame f = matcher.match(black, black, cam);
  EXPECT_EQ(f.left_keypoints, 0);
  EXPECT_TRUE(f.features.empty());
  EXPECT_THROW(matcher.match(black, cv::Mat::zeros(120, 160, CV_8U), cam), std::invalid_argument);
  EXPECT_THROW(matcher.match(cv::Mat(), black, cam), std::invalid_argument);
}

TEST(SiftExtraction, Graf1ToGraf3RefinedMatchesAgreeWithHomography) {
  const cv::Mat g1 = loadGrey("graf1.png"), g3 = loadGrey("graf3.png");
  ASSERT_FALSE(g1.empty());
  ASSERT_FALSE(g3.empty());
  cv::Mat H;
  cv::FileStorage fs(kOpenCvData + "H1to3p.xml", cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  fs.getFirstTopLevelNode() >> H;
  ASSERT_EQ(H.rows, 3);
  H.convertTo(H, CV_64F);

  // The plain matcher: SIFT, Lowe ratio 0.8, mutual best (the SiftStereoParams defaults,
  // without the epipolar gate, which does not apply to this non-stereo pair).
  SiftStereoParams p;
  p.max_keypoints = 2000;
  SiftStereoMatcher matcher(p);
  std::vector<cv::KeyPoint> k1, k3;
  cv::Mat d1, d3;
  matcher.extract(g1, &k1, &d1);
  matcher.extract(g3, &k3, &d3);
  ASSERT_GT(k1.size(), 500u);
  cv::BFMatcher bf(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  std::vector<cv::DMatch> back;
  bf.knnMatch(d1, d3, knn, 2);
  bf.match(d3, d1, back);
  std::vector<cv::DMatch> matches;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance >= p.ratio * m[1].distance) continue;
    if (back[m[0].trainIdx].trainIdx != m[0].queryIdx) continue;
    matches.push_back(m[0]);
  }
  ASSERT_GE(matches.size(), 300u);
  // Per-match affine ECC refinement + ZNCC gate; no model is fitted to the set of matches.
  RefineStats st;
  const auto refined = refineMatchesAffine(g1, g3, k1, k3, matches, {}, &st);

  // H1to3p holds for the main wall only: below the ledge that crosses graf1 at y ~ 520 px
  // (x < 450) the wall base stands off the plane, and correct matches there show a coherent
  // 4-7 px horizontal parallax (measured: residual median dx jumps from -0.6..0.4 px for
  // y in [380, 520) to 3.7..7.1 px for y >= 520). The acceptance rate is therefore evaluated
  // on graf1 points above y = 500; the whole-image rate is printed and must improve.
  const float kPlaneMaxY = 500;
  struct Rate { int n = 0, good = 0, n_wall = 0, good_wall = 0; };
  auto rate = [&](const cv::Point2f& x1, const cv::Point2f& x3, Rate* r) {
    std::vector<cv::Point2f> in{x1}, t;
    cv::perspectiveTransform(in, t, H);
    const bool good = cv::norm(t[0] - x3) <= 3.0;
    ++r->n;
    r->good += good;
    if (x1.y < kPlaneMaxY) {
      ++r->n_wall;
      r->good_wall += good;
    }
  };
  Rate raw, ref;
  for (const auto& m : matches) rate(k1[m.queryIdx].pt, k3[m.trainIdx].pt, &raw);
  for (const auto& r : refined) rate(r.p1, r.p2, &ref);
  std::printf("graf1->graf3 ratio+mutual: %d matches, %.1f %% within 3 px of H1to3p "
              "(main wall: %d, %.1f %%)\n", raw.n, 100.0 * raw.good / raw.n, raw.n_wall,
              100.0 * raw.good_wall / raw.n_wall);
  std::printf("after refineMatchesAffine: %d matches, %.1f %% within 3 px (main wall: %d, "
              "%.1f %%); dropped: border %d, ecc fail %d, low zncc %d, too far %d\n", ref.n,
              100.0 * ref.good / ref.n, ref.n_wall, 100.0 * ref.good_wall / ref.n_wall,
              st.border, st.not_converged, st.low_zncc, st.too_far);
  ASSERT_GE(ref.n_wall, 200);
  EXPECT_GE(ref.good_wall, 0.90 * ref.n_wall);
  EXPECT_GT(1.0 * ref.good / ref.n, 1.0 * raw.good / raw.n + 0.05);
  EXPECT_GT(1.0 * ref.good_wall / ref.n_wall, 1.0 * raw.good_wall / raw.n_wall + 0.05);
}

}  // namespace
}  // namespace sigma
