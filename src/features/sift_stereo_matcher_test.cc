// SIFT stereo matching against exact ground truth: a textured slanted plane rendered into a
// rectified pair with known disparity everywhere (graf1/graf3 two-view matching is in
// view_matcher_test.cc).
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "features/sift_stereo_matcher.h"
#include "features/test_data.h"

namespace sigma {
namespace {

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

// The texture on a plane 2..3.5 m away, slanted 35 degrees about the vertical axis.
TexturedPlane slantedPlane(const cv::Mat& tex) {
  TexturedPlane plane;
  const double a = 35.0 * M_PI / 180.0;
  plane.e1 = Eigen::Vector3d(std::cos(a), 0, std::sin(a));
  plane.e2 = Eigen::Vector3d(0, 1, 0);
  plane.m = 4.0 / tex.cols;
  plane.O = Eigen::Vector3d(0, 0, 2.6) - plane.e1 * (0.5 * tex.cols * plane.m) -
            plane.e2 * (0.5 * tex.rows * plane.m);
  return plane;
}

// graf1 on the slanted plane seen by a w x h stereo camera (66 degrees, 0.12 m baseline).
struct PlaneScene {
  cv::Mat tex, left, right;
  StereoCamera cam;
  TexturedPlane plane;
  PlaneScene(int w, int h) : tex(loadGrey("graf1.png")) {
    cam = StereoCamera::fromFov(w, h, 66.0 * M_PI / 180.0, 0.12);
    if (tex.empty()) return;
    plane = slantedPlane(tex);
    renderPair(plane, tex, cam, 7, &left, &right);
  }
};

TEST(SiftStereoMatcher, SlantedPlaneWithinClaimedCovariance) {
  const PlaneScene sc(320, 240);
  ASSERT_FALSE(sc.tex.empty());
  const StereoCamera& cam = sc.cam;
  const TexturedPlane& plane = sc.plane;
  const cv::Mat &left = sc.left, &right = sc.right;

  SiftStereoMatcher matcher;
  StereoMatchStats stats;
  const StereoFrame frame = matcher.match(left, right, cam, &stats);
  const PlaneErrors e = evaluate(frame, plane, cam);
  std::printf("plane: %d left, %d right keypoints, %d matches, %d refined, %d ambiguous "
              "dropped, %d outliers, %.1f %% inside 3 sigma, median |dz| %.4f m\n",
              frame.left_keypoints, frame.right_keypoints, e.n, stats.subpixel_refined,
              stats.ambiguous, e.outliers,
              100.0 * e.inside3 / std::max(1, e.n), e.median_depth_error);
  ASSERT_GE(e.n, 100);
  EXPECT_LT(stats.ambiguous, 0.05 * e.n);  // non-repeating texture: the check costs little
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

// first_octave 0 (SIFT from the image itself, not cv::SIFT's doubled image): the same plane at
// 640x480 stays within the claimed covariance, and its keypoints sit where the default
// pyramid puts the same features, less the default's own +0.25 px (see extract()).
TEST(SiftStereoMatcher, FirstOctaveZeroKeepsGeometryAndPositions) {
  const PlaneScene sc(640, 480);
  ASSERT_FALSE(sc.tex.empty());
  SiftStereoParams p;
  p.max_disparity = 192;
  const StereoFrame ref = SiftStereoMatcher(p).match(sc.left, sc.right, sc.cam);
  p.first_octave = 0;
  const SiftStereoMatcher fast(p);
  const StereoFrame frame = fast.match(sc.left, sc.right, sc.cam);
  const PlaneErrors e = evaluate(frame, sc.plane, sc.cam);
  ASSERT_GE(e.n, 100);
  EXPECT_LT(frame.left_keypoints, ref.left_keypoints);  // the finest octave is gone
  EXPECT_LT(e.outliers, 0.05 * e.n);
  EXPECT_GE(e.inside3, 0.90 * e.n);
  EXPECT_LT(e.median_depth_error, 0.05);
  // The same features in both runs: nearest default feature within 1 px.
  double du = 0, dv = 0, dd = 0;
  int same = 0;
  for (const StereoFeature& f : frame.features) {
    const StereoFeature* best = nullptr;
    double bd = 1.0;
    for (const StereoFeature& g : ref.features) {
      const double d = std::hypot(f.u_left - g.u_left, f.v_left - g.v_left);
      if (d < bd) bd = d, best = &g;
    }
    if (!best) continue;
    ++same;
    du += f.u_left - best->u_left;
    dv += f.v_left - best->v_left;
    dd += (f.u_left - f.u_right) - (best->u_left - best->u_right);
  }
  ASSERT_GE(same, 50);
  EXPECT_NEAR(du / same, -0.25, 0.1);
  EXPECT_NEAR(dv / same, -0.25, 0.1);
  EXPECT_LT(std::abs(dd / same), 0.1);
  p.first_octave = 1;
  EXPECT_THROW(SiftStereoMatcher(p).match(sc.left, sc.right, sc.cam), std::invalid_argument);
}

// A fronto-parallel plane tiled with one 96x96 crop of graf1 (period 16 px in the image, true
// disparity ~1 period): SIFT descriptors repeat, so ratio + mutual let wrong disparities
// through; the uniqueness check along the row drops them (and the ambiguous right ones).
// (Left points whose true match falls outside the right image cannot be checked: none here.)
TEST(SiftStereoMatcher, UniquenessCheckDropsRepetitiveTextureMismatches) {
  const cv::Mat g = loadGrey("graf1.png");
  ASSERT_FALSE(g.empty());
  cv::Mat tex;
  const int tile = 96;
  const double period = 16;  // [px] in the image
  cv::repeat(g(cv::Rect(300, 200, tile, tile)), 8, 12, tex);
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66.0 * M_PI / 180.0, 0.12);
  TexturedPlane plane;
  plane.e1 = Eigen::Vector3d(1, 0, 0);
  plane.e2 = Eigen::Vector3d(0, 1, 0);
  const double z = 2.0;  // true disparity 14.8 px, about one period
  plane.m = period / tile * z / cam.fx;
  plane.O = Eigen::Vector3d(0, 0, z) - plane.e1 * (0.5 * tex.cols * plane.m) -
            plane.e2 * (0.5 * tex.rows * plane.m);
  cv::Mat left, right;
  renderPair(plane, tex, cam, 11, &left, &right);
  const SiftStereoParams on;
  SiftStereoParams off = on;
  off.uniqueness_ratio = 0;
  StereoMatchStats st_on, st_off;
  const PlaneErrors a = evaluate(SiftStereoMatcher(off).match(left, right, cam, &st_off), plane, cam);
  const PlaneErrors b = evaluate(SiftStereoMatcher(on).match(left, right, cam, &st_on), plane, cam);
  std::printf("tiled plane: without the check %d matches, %d wrong (|d - d_true| > 2 px); with "
              "it %d matches, %d wrong, %d dropped as ambiguous\n", a.n, a.outliers, b.n,
              b.outliers, st_on.ambiguous);
  EXPECT_EQ(st_off.ambiguous, 0);
  ASSERT_GE(a.outliers, 5);  // the scene does fool ratio + mutual
  EXPECT_LE(b.outliers, 0.1 * a.outliers);
  EXPECT_LE(b.outliers, std::max(1, b.n / 20));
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

}  // namespace
}  // namespace sigma
