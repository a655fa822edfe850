#include "nav/floor_model.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace sigma {
namespace nav {
namespace {

// Synthetic rows: floor disparity of row i at tilt t is a_i t + b_i with noise s_i; the ten
// thesis tilts 0..0.54 rad.
struct Synthetic {
  int rows = 40, cols = 64;
  double a(int i) const { return 20.0 + 0.5 * i; }
  double b(int i) const { return 1.0 + 0.6 * (i - 10); }  // rows < 10: sky (no floor)
  double s(int i) const { return 0.3 + 0.01 * i; }
};

FloorModel trainSynthetic(const Synthetic& syn, std::mt19937& rng) {
  FloorModelTrainer tr(syn.rows, syn.cols);
  std::normal_distribution<double> n01;
  for (int k = 0; k < 10; ++k) {
    const double tilt = 0.06 * k;
    for (int i = 10; i < syn.rows; ++i)
      for (int j = 0; j < 200; ++j) {
        const double d = syn.a(i) * tilt + syn.b(i) + syn.s(i) * n01(rng);
        if (d > 0) tr.addSample(i, tilt, d);
      }
  }
  EXPECT_EQ(tr.tiltCount(), 10);
  return tr.fit();
}

TEST(FloorModel, TrainingOnSyntheticRowsRecoversTheLines) {
  Synthetic syn;
  std::mt19937 rng(3);
  const FloorModel m = trainSynthetic(syn, rng);
  int valid = 0;
  for (int i = 10; i < syn.rows; ++i) {
    const FloorRow& r = m.row(i);
    if (!r.valid) continue;
    ++valid;
    // 10 tilts x 200 samples with s ~ 0.4: slope to ~0.3 px/rad, intercept to ~0.1 px.
    EXPECT_NEAR(r.slope, syn.a(i), 0.6) << "row " << i;
    EXPECT_NEAR(r.intercept, syn.b(i), 0.15) << "row " << i;
    EXPECT_NEAR(m.sigma(i, 0.3), syn.s(i), 0.05) << "row " << i;
    EXPECT_NEAR(m.expected(i, 0.27), syn.a(i) * 0.27 + syn.b(i), 0.15) << "row " << i;
  }
  EXPECT_EQ(valid, 30);
  EXPECT_FALSE(m.row(5).valid);
  EXPECT_DOUBLE_EQ(m.tilt_min, 0.0);
  EXPECT_NEAR(m.tilt_max, 0.54, 1e-12);
}

TEST(FloorModel, PeakOneScoreAndThreshold) {
  Synthetic syn;
  std::mt19937 rng(4);
  const FloorModel m = trainSynthetic(syn, rng);
  const int i = 30;
  const double tilt = 0.33, mu = m.expected(i, tilt), s = m.sigma(i, tilt);
  EXPECT_NEAR(m.score(i, tilt, mu), 1.0, 1e-12);
  EXPECT_NEAR(m.score(i, tilt, mu + s), std::exp(-0.5), 1e-12);
  EXPECT_GT(m.score(i, tilt, mu + 0.8 * s), 0.7);   // exp(-0.32) = 0.73
  EXPECT_LT(m.score(i, tilt, mu + 0.9 * s), 0.7);   // exp(-0.405) = 0.67
  EXPECT_EQ(m.score(i, tilt, 0.0), 0.0);
  EXPECT_EQ(m.score(2, tilt, mu), 0.0) << "untrained row";
}

TEST(FloorModel, MaskMarksFloorAndObstacles) {
  Synthetic syn;
  std::mt19937 rng(5);
  const FloorModel m = trainSynthetic(syn, rng);
  const double tilt = 0.2;
  cv::Mat disp(syn.rows, syn.cols, CV_32F);
  for (int i = 0; i < syn.rows; ++i)
    for (int j = 0; j < syn.cols; ++j) disp.at<float>(i, j) = float(m.expected(i, tilt));
  // A box: constant disparity (a fronto-parallel face) in columns 20..29, rows 15..39.
  for (int i = 15; i < syn.rows; ++i)
    for (int j = 20; j < 30; ++j) disp.at<float>(i, j) = 14.0f;
  disp.at<float>(35, 5) = -1;  // no disparity
  cv::Mat mask;
  m.floorMask(disp, tilt, &mask);
  ASSERT_EQ(mask.type(), CV_8U);
  int floor_ok = 0, obst_ok = 0;
  for (int i = 15; i < syn.rows; ++i) {
    if (std::abs(m.expected(i, tilt) - 14.0) < 2.0) continue;  // where the box touches the floor
    for (int j = 0; j < syn.cols; ++j) {
      const bool box = j >= 20 && j < 30;
      if (box) obst_ok += mask.at<uint8_t>(i, j) == 0;
      else if (!(i == 35 && j == 5)) floor_ok += mask.at<uint8_t>(i, j) == 255;
    }
  }
  EXPECT_GT(floor_ok, 0);
  EXPECT_EQ(mask.at<uint8_t>(35, 5), 0);
  EXPECT_EQ(mask.at<uint8_t>(3, 3), 0) << "sky row has no model";
  int rows_checked = 0;
  for (int i = 15; i < syn.rows; ++i) rows_checked += std::abs(m.expected(i, tilt) - 14.0) >= 2.0;
  EXPECT_EQ(obst_ok, rows_checked * 10);
  EXPECT_EQ(floor_ok, rows_checked * 54 - 1);
  // SGBM's fixed point input gives the same mask.
  cv::Mat d16, mask16;
  disp.convertTo(d16, CV_16S, 16);
  m.floorMask(d16, tilt, &mask16);
  EXPECT_LT(cv::norm(mask16, mask, cv::NORM_L1) / 255, 0.02 * syn.rows * syn.cols);
  EXPECT_THROW(m.floorMask(cv::Mat(10, 10, CV_32F), tilt, &mask), std::invalid_argument);
}

TEST(FloorModel, YamlRoundTripAndBadFiles) {
  Synthetic syn;
  std::mt19937 rng(6);
  FloorModel m = trainSynthetic(syn, rng);
  m.camera = "synthetic";
  const std::string path = testing::TempDir() + "floor_model_test.yaml";
  m.write(path);
  const FloorModel r = FloorModel::read(path);
  EXPECT_EQ(r.rows(), syn.rows);
  EXPECT_EQ(r.camera, "synthetic");
  for (int i = 0; i < syn.rows; ++i) {
    ASSERT_EQ(r.row(i).valid, m.row(i).valid);
    if (m.row(i).valid) {
      EXPECT_NEAR(r.expected(i, 0.3), m.expected(i, 0.3), 1e-6);
    }
  }
  {
    std::ofstream f(path);
    f << "floor_model: 1\nrows: 4\ncols: 4\nthreshold: 0.7\nmin_sigma: 0.2\nrows_model:\n"
         "  - [9, 3, 1, 2, 0, 1]\n";
  }
  try {
    FloorModel::read(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("row 9 out of range"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_THROW(FloorModel::read(path + ".missing"), std::runtime_error);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace nav
}  // namespace sigma

namespace sigma {
namespace nav {
namespace {

// Pinhole floor: d = K sin(t + phi) / cos(phi) is exactly sincos-linear; the thesis' line
// bends away from it over a 0.7 rad sweep.
TEST(FloorModel, SinCosBasisIsExactForAPinholeFloor) {
  FloorModelTrainer tr(1, 8);
  const double K = 12.0, phi = 0.2;
  for (int k = 0; k < 10; ++k) {
    const double t = 0.7 * k / 9;
    for (int j = 0; j < 30; ++j) tr.addSample(0, t, K * std::sin(t + phi) / std::cos(phi));
  }
  const FloorModel sc = tr.fit(3, 20, "sincos"), line = tr.fit(3, 20, "line");
  double worst_sc = 0, worst_line = 0;
  for (double t = 0; t <= 0.7; t += 0.05) {
    const double truth = K * std::sin(t + phi) / std::cos(phi);
    worst_sc = std::max(worst_sc, std::abs(sc.expected(0, t) - truth));
    worst_line = std::max(worst_line, std::abs(line.expected(0, t) - truth));
  }
  EXPECT_LT(worst_sc, 1e-9);
  EXPECT_GT(worst_line, 0.1);
  EXPECT_THROW(tr.fit(3, 20, "cubic"), std::invalid_argument);
}

}  // namespace
}  // namespace nav
}  // namespace sigma
