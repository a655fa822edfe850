// Face detector steps (Appendix A) on hand-made pixels and masks with hand-computed values.
#include "perception/face_detector.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "common/expect_error.h"

namespace sigma {
namespace perception {
namespace {

TEST(SkinModel, HsvOfKnownColours) {
  const Hsv red = rgbToHsv(255, 0, 0);
  EXPECT_DOUBLE_EQ(red.h, 0);
  EXPECT_DOUBLE_EQ(red.s, 1);
  EXPECT_DOUBLE_EQ(red.v, 1);
  const Hsv c = rgbToHsv(128, 76, 64);  // H = 60 * 12 / 64 = 11.25, S = 0.5, V = 128/255
  EXPECT_NEAR(c.h, 11.25, 1e-9);
  EXPECT_NEAR(c.s, 0.5, 1e-9);
  EXPECT_NEAR(c.v, 128 / 255.0, 1e-9);
  EXPECT_NEAR(rgbToHsv(0, 0, 255).h, 240, 1e-9);
  EXPECT_NEAR(rgbToHsv(255, 0, 128).h, 360 - 30.117647, 1e-5);
}

TEST(SkinModel, PeakOneGaussiansWithThesisDefaults) {
  const SkinModel m;
  EXPECT_DOUBLE_EQ(m.probability({11, 0.5, 0.5}), 1.0);
  EXPECT_NEAR(m.probability({14, 0.5, 0.5}), std::exp(-0.5), 1e-12);        // 1 sigma in H
  EXPECT_NEAR(m.probability({11, 0.7, 0.5}), std::exp(-2.0), 1e-12);        // 2 sigma in S
  EXPECT_NEAR(m.probability({11, 0.5, 0.9}), std::exp(-2.0), 1e-12);        // too bright
  EXPECT_NEAR(m.probability({5, 0.4, 0.3}), std::exp(-0.5 * (4 + 1 + 1)), 1e-12);
  SkinModel wrap;
  wrap.h_mean = 355;  // hue is circular: 2 deg is 7 deg away
  EXPECT_NEAR(wrap.probability({2, 0.5, 0.5}), std::exp(-0.5 * 49 / 9.0), 1e-12);
}

TEST(SkinModel, ImageProbabilityMatchesThePixelModel) {
  const SkinModel m;
  cv::Mat img(1, 5, CV_8UC3);
  const int rgb[5][3] = {{128, 76, 64}, {200, 120, 100}, {90, 90, 90}, {40, 80, 200}, {0, 0, 0}};
  for (int i = 0; i < 5; ++i) img.at<cv::Vec3b>(0, i) = cv::Vec3b(rgb[i][2], rgb[i][1], rgb[i][0]);
  const cv::Mat p = skinProbability(img, m);
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(p.at<float>(0, i), m.probability(rgbToHsv(rgb[i][0], rgb[i][1], rgb[i][2])), 1e-5)
        << i;
  EXPECT_GT(p.at<float>(0, 0), 0.9);   // (11.25 deg, 0.5, 0.502)
  EXPECT_EQ(p.at<float>(0, 2), 0.f);   // grey
  EXPECT_LT(p.at<float>(0, 3), 1e-6);  // blue
  expectError([&] { skinProbability(cv::Mat(2, 2, CV_8UC1), m); }, "BGR");
}

TEST(SkinModel, FitFromSamplesAndYamlRoundTrip) {
  std::vector<Hsv> s = {{358, 0.4, 0.4}, {2, 0.6, 0.6}, {0, 0.5, 0.5}};
  SkinModel m = fitSkinModel(s);
  EXPECT_NEAR(m.h_mean, 0, 1e-9);
  EXPECT_NEAR(m.h_sigma, 2, 1e-9);  // sqrt((4 + 4 + 0) / 2)
  EXPECT_NEAR(m.s_mean, 0.5, 1e-12);
  EXPECT_NEAR(m.s_sigma, 0.1, 1e-12);
  EXPECT_NEAR(m.v_sigma, 0.1, 1e-12);
  expectError([] { fitSkinModel({{1, 1, 1}}); }, "at least 2");
  const std::string path = ::testing::TempDir() + "/skin_model_test.yaml";
  saveSkinModel(m, path, "test");
  const SkinModel r = loadSkinModel(path);
  EXPECT_NEAR(r.s_sigma, 0.1, 1e-6);
  EXPECT_NEAR(r.h_sigma, 2, 1e-6);
  std::ofstream(path) << "h_mean: 11\nh_sigma: 3\n";
  expectError([&] { loadSkinModel(path); }, "missing key 's_mean'");
  std::ofstream(path) << "h_mean: 11\nh_sigma: -3\ns_mean: 0.5\ns_sigma: 0.1\nv_mean: 0.5\nv_sigma: 0.2\n";
  expectError([&] { loadSkinModel(path); }, "sigma must be > 0");
  expectError([] { loadSkinModel("/nonexistent/skin.yaml"); }, "/nonexistent/skin.yaml");
}

TEST(MajorityFilter, SquareCornersAndSpecks) {
  cv::Mat m(40, 40, CV_8UC1, cv::Scalar(0));
  m(cv::Rect(10, 10, 7, 7)).setTo(255);
  m.at<uchar>(30, 30) = 255;  // lone speck: removed
  const cv::Mat f = majorityFilter(m, 7);
  // Per axis the 7-window overlaps the square by 4,5,6,7,6,5,4 pixels; a pixel stays set when
  // the product is > 24: 2 * 1 (4 x 7) + 2 * 5 (5 x >= 5) + 2 * 5 (6 x >= 5) + 7 (7 x >= 4).
  EXPECT_EQ(cv::countNonZero(f), 29);
  EXPECT_EQ(f.at<uchar>(13, 13), 255);
  EXPECT_EQ(f.at<uchar>(10, 10), 0);   // corner: 4 x 4 = 16 of 49
  EXPECT_EQ(f.at<uchar>(13, 10), 255);  // edge middle: 4 x 7 = 28
  EXPECT_EQ(f.at<uchar>(30, 30), 0);
  // A one-pixel hole in a big blob is filled.
  cv::Mat h(30, 30, CV_8UC1, cv::Scalar(255));
  h.at<uchar>(15, 15) = 0;
  EXPECT_EQ(majorityFilter(h, 7).at<uchar>(15, 15), 255);
  EXPECT_EQ(cv::countNonZero(majorityFilter(m, 1)), 50);  // window 1 = identity
}

TEST(Components, FourConnectivityAreaAndMeanDepth) {
  cv::Mat m(50, 50, CV_8UC1, cv::Scalar(0));
  m(cv::Rect(0, 0, 7, 7)).setTo(255);    // 49 px: kept
  m(cv::Rect(7, 7, 7, 7)).setTo(255);    // touches the first only diagonally: separate, kept
  m(cv::Rect(30, 30, 6, 8)).setTo(255);  // 48 px: removed
  cv::Mat d(50, 50, CV_32FC1, cv::Scalar(2.0f));
  d(cv::Rect(7, 7, 7, 3)).setTo(3.0f);                                   // 21 px at 3 m
  d(cv::Rect(7, 10, 7, 1)).setTo(std::numeric_limits<float>::quiet_NaN());  // 7 px invalid
  d(cv::Rect(7, 11, 7, 1)).setTo(0.0f);                                  // 7 px no depth
  const auto c = components(m, d, 49);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].area, 49);
  EXPECT_EQ(c[0].box, cv::Rect(0, 0, 7, 7));
  EXPECT_NEAR(c[0].u, 3, 1e-9);
  EXPECT_NEAR(c[0].depth, 2.0, 1e-6);
  EXPECT_EQ(c[1].area, 49);
  EXPECT_EQ(c[1].depth_pixels, 35);
  EXPECT_NEAR(c[1].depth, (21 * 3.0 + 14 * 2.0) / 35, 1e-6);
  // Interquartile mean of 14 x 2 m and 21 x 3 m: dropping 8 at each end of the sorted 35
  // leaves 6 x 2 m and 13 x 3 m.
  EXPECT_NEAR(components(m, d, 49, 0.2, 10, 0.25)[1].depth, (6 * 2.0 + 13 * 3.0) / 19, 1e-6);
  EXPECT_EQ(components(m, d, 48).size(), 3u);
  EXPECT_EQ(components(m, cv::Mat(), 49)[0].depth, 0.0);  // no depth at all
}

TEST(Score, PriorsAgainstHandValues) {
  FaceDetectorParams p;  // the thesis' literal priors: N(A_m, 0.35 A_m), N(2 m, 0.5 m)
  p.area_ratio = 1.0;
  p.area_sigma = 0.35;
  p.depth_sigma = 0.5;
  const Intrinsics K{250, 250, 160, 120};
  FaceCandidate c;
  c.area = 300;
  c.depth = 2.0;
  c.u = 185;
  c.v = 95;
  scoreCandidate(p, K, &c);
  EXPECT_NEAR(c.model_area, 257.8125, 1e-9);  // 250^2 * 0.11 * 0.15 / 2^2
  EXPECT_NEAR(c.p_area, 0.8964674413594095, 1e-12);  // z = 42.1875 / (0.35 * 257.8125)
  EXPECT_NEAR(c.p_depth, 1.0, 1e-12);
  EXPECT_NEAR(c.position.x(), 0.2, 1e-12);  // (185 - 160) * 2 / 250
  EXPECT_NEAR(c.position.y(), -0.2, 1e-12);
  c.depth = 2.5;
  c.area = 165;  // = A_m(2.5 m) exactly
  scoreCandidate(p, K, &c);
  EXPECT_NEAR(c.p_area, 1.0, 1e-12);
  EXPECT_NEAR(c.score, 0.6065306597126334, 1e-12);  // N(2.5; 2, 0.5), one sigma
  c.depth = 1.0;
  c.area = 1031;
  scoreCandidate(p, K, &c);
  EXPECT_NEAR(c.score, 0.1353352832366127, 1e-3);  // two sigma in depth: below 0.5
  c.depth = 0;
  scoreCandidate(p, K, &c);
  EXPECT_EQ(c.score, 0.0);
}

TEST(Score, DefaultPriorsAndTheHeightPrior) {
  const FaceDetectorParams p;  // area N(0.8 A_m, 0.5 A_m), depth N(2, 1), height N(1.55, 0.3)
  const Intrinsics K{250, 250, 160, 120};
  FaceCandidate c;
  c.depth = 3.0;
  c.area = 92;  // A_m(3 m) = 114.583; 0.8 A_m = 91.667
  c.u = 160;
  c.v = 120 - 250 * 0.3 / 3.0;  // 0.3 m above the optical axis
  scoreCandidate(p, K, &c);
  EXPECT_NEAR(c.p_area, std::exp(-0.5 * std::pow((92 - 91.6666667) / 57.2916667, 2)), 1e-6);
  EXPECT_NEAR(c.p_depth, std::exp(-0.5), 1e-12);  // one sigma: 1-3 m pass at 0.607
  EXPECT_DOUBLE_EQ(c.p_height, 1.0);             // no pose
  // Camera 1.2 m above the floor looking horizontally: the face is at 1.5 m.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0, 0, 1.2);
  scoreCandidate(p, K, &c, &T);
  EXPECT_NEAR(c.height, 1.5, 1e-9);
  EXPECT_NEAR(c.p_height, std::exp(-0.5 * std::pow(0.05 / 0.3, 2)), 1e-9);
  EXPECT_NEAR(c.score, c.p_area * c.p_depth * c.p_height, 1e-12);
}

// A skin-coloured ellipse of the face model's area at 2 m, a skin-hued shirt far too big, a
// small hand and grey noise: the face is the only detection, at the right place.
TEST(FaceDetector, FindsTheFaceNotTheShirtOrTheHand) {
  const Intrinsics K{250, 250, 160, 120};
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(4.0f));
  const cv::Vec3b skin(64, 76, 128);  // BGR of (11.25 deg, 0.5, 0.5)
  // Face: ellipse with semi-axes 8 x 10 px (area ~251 ~ A_m(2 m) = 258) at (100, 120).
  cv::Mat fm(240, 320, CV_8UC1, cv::Scalar(0));
  cv::ellipse(fm, {100, 120}, {8, 10}, 0, 0, 360, cv::Scalar(255), cv::FILLED);
  img.setTo(skin, fm);
  depth.setTo(2.0f, fm);
  // Shirt: 60 x 80 px at 2 m (19 x A_m).
  img(cv::Rect(200, 100, 60, 80)).setTo(skin);
  depth(cv::Rect(200, 100, 60, 80)).setTo(2.0f);
  // Hand: 12 x 15 px at 2 m (180 px, 0.7 A_m), 0.66 m below the optical axis.
  img(cv::Rect(40, 196, 12, 15)).setTo(skin);
  depth(cv::Rect(40, 196, 12, 15)).setTo(2.0f);
  cv::Mat noise(img.size(), CV_8UC3);
  cv::randu(noise, 0, 3);
  img += noise;
  FaceDetector det;
  FaceDetectorDebug dbg;
  // Without a camera pose the hand has a face's area and depth: both are reported.
  EXPECT_EQ(det.detect(img, depth, K).size(), 2u);
  // Camera 1.55 m above the floor, horizontal: the face at 1.55 m, the hand at 0.9 m.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0, 0, 1.55);
  const auto faces = det.detect(img, depth, K, &dbg, &T);
  EXPECT_EQ(dbg.candidates.size(), 3u);  // face, shirt, hand (the shirt is wider than two faces: no head split)
  ASSERT_EQ(faces.size(), 1u);
  EXPECT_NEAR(faces[0].u, 100, 1.0);
  EXPECT_NEAR(faces[0].v, 120, 1.0);
  EXPECT_NEAR(faces[0].height, 1.55, 0.01);
  EXPECT_NEAR(faces[0].depth, 2.0, 1e-5);
  EXPECT_GT(faces[0].score, 0.9);
  EXPECT_NEAR(faces[0].position.x(), (100 - 160) * 2.0 / 250, 0.01);
  const cv::Mat dbgimg = drawFaces(img, dbg, faces);
  EXPECT_EQ(dbgimg.size(), img.size());
  // The same face at 4.5 m would be rejected by the depth prior.
  depth.setTo(4.5f, fm);
  EXPECT_TRUE(det.detect(img, depth, K, nullptr, &T).empty());
}

// A face merged with a skin-hued shirt just below it (one component of ~7 A_m): the thesis'
// method (split_area_ratio 0) sees no face; the head split finds it at the face's place.
TEST(FaceDetector, HeadOfAFaceMergedWithItsShirt) {
  const Intrinsics K{250, 250, 160, 120};
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(4.0f));
  const cv::Vec3b skin(64, 76, 128);
  cv::Mat body(240, 320, CV_8UC1, cv::Scalar(0));
  cv::ellipse(body, {160, 80}, {8, 10}, 0, 0, 360, cv::Scalar(255), cv::FILLED);  // face
  body(cv::Rect(150, 88, 20, 8)).setTo(255);    // neck
  body(cv::Rect(140, 96, 40, 40)).setTo(255);   // shirt
  img.setTo(skin, body);
  depth.setTo(2.0f, body);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // camera 1.55 m high, horizontal,
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;             // the face 0.32 m above the axis
  T.translation() = Eigen::Vector3d(0, 0, 1.23);
  FaceDetectorParams p;
  p.split_area_ratio = 0;
  FaceDetectorDebug dbg;
  EXPECT_TRUE(FaceDetector(p).detect(img, depth, K, &dbg, &T).empty());
  ASSERT_EQ(dbg.candidates.size(), 1u);
  EXPECT_GT(dbg.candidates[0].area, 6 * dbg.candidates[0].model_area);
  const auto faces = FaceDetector().detect(img, depth, K, &dbg, &T);
  ASSERT_EQ(faces.size(), 1u);
  EXPECT_EQ(dbg.candidates.size(), 2u);
  // Within the top 1.1 x 18.75 = 21 rows of the blob: the ellipse (rows 70-90) and the
  // neck's top rows (the majority filter rounds the corners).
  EXPECT_NEAR(faces[0].box.y, 70, 1);
  EXPECT_LE(faces[0].box.height, 21);
  EXPECT_GE(faces[0].box.height, 19);
  EXPECT_NEAR(faces[0].u, 160, 0.5);
  EXPECT_NEAR(faces[0].v, 80, 1.5);
  EXPECT_NEAR(faces[0].height, 1.55, 0.02);
  EXPECT_GT(faces[0].score, 0.5);
  // Off again by the parameter's validation: negative ratios are refused.
  p.split_area_ratio = -1;
  EXPECT_THROW(FaceDetector{p}, std::runtime_error);
}

TEST(FaceDetector, BadInputIsNamed) {
  FaceDetector det;
  const Intrinsics K{250, 250, 160, 120};
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(2.0f));
  expectError([&] { det.detect(cv::Mat(240, 320, CV_8UC1), depth, K); }, "8-bit BGR");
  expectError([&] { det.detect(cv::Mat(240, 320, CV_8UC3), cv::Mat(), K); }, "depth");
  expectError([&] { det.detect(cv::Mat(240, 320, CV_8UC3), depth, Intrinsics{}); }, "focal");
  FaceDetectorParams p;
  p.majority_window = 6;
  EXPECT_THROW(FaceDetector{p}, std::runtime_error);
}

}  // namespace
}  // namespace perception
}  // namespace sigma
