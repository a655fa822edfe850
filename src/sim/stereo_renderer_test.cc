// Renderer geometry and texture mapping against analytic projections.
#include "sim/stereo_renderer.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/pose.h"

namespace sigma {
namespace sim {
namespace {

std::string tmpDir() {
  static std::string dir;
  if (dir.empty()) {
    char tmpl[] = "/tmp/sim_renderer_test_XXXXXX";
    dir = mkdtemp(tmpl);
  }
  return dir;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = tmpDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// Camera optical frame looking along world +x from (0, 0, h), no tilt.
Eigen::Isometry3d lookAlongX(double h) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = baseToOptical();
  T.translation() = Eigen::Vector3d(0, 0, h);
  return T;
}

// Sub-pixel horizontal shift d minimising sum (right(x) - left(x + d))^2 over a window,
// with left linearly interpolated (search 0.005 px steps).
double measureDisparity(const cv::Mat& L, const cv::Mat& R, int row, int x0, int x1, double d0,
                        double d1) {
  double best = d0, best_cost = 1e300;
  for (double d = d0; d <= d1; d += 0.005) {
    double cost = 0;
    for (int y = row - 3; y <= row + 3; ++y)
      for (int x = x0; x < x1; ++x) {
        const double xs = x + d;
        const int xi = static_cast<int>(std::floor(xs));
        const double f = xs - xi;
        const double l = (1 - f) * L.at<float>(y, xi) + f * L.at<float>(y, xi + 1);
        const double e = R.at<float>(y, x) - l;
        cost += e * e;
      }
    if (cost < best_cost) best_cost = cost, best = d;
  }
  return best;
}

TEST(StereoRenderer, FrontoParallelPlaneHasPredictedDisparityAndDepth) {
  // A smooth horizontal sinusoid texture (smooth so that interpolation is exact enough).
  cv::Mat tex(64, 256, CV_8UC1);
  for (int y = 0; y < tex.rows; ++y)
    for (int x = 0; x < tex.cols; ++x)
      tex.at<unsigned char>(y, x) = static_cast<unsigned char>(
          128 + 60 * std::sin(x * 2 * M_PI / 64.0) + 30 * std::sin(x * 2 * M_PI / 23.0));
  cv::imwrite(tmpDir() + "/sine.png", tex);
  const double Z = 2.5;
  const std::string yaml = writeFile("plane.yaml",
      "floor: {min: [-10, -10], max: [10, 10]}\n"
      "posters:\n"
      "  - {center: [2.5, 0, 1.0], yaw: 180, size: [6, 1.5], texture: sine.png}\n");
  const World w = loadWorld(yaml);
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  RenderOptions opt;
  opt.pixel_noise_sigma = 0;
  StereoRenderer r(w, cam, opt);
  const Eigen::Isometry3d T = lookAlongX(1.0);
  cv::Mat L, R, D;
  r.renderView(T, 0, &L, &D);
  r.renderView(T * Eigen::Translation3d(cam.baseline, 0, 0), 0, &R, nullptr);
  // Depth is exactly Z over the poster.
  for (int y = 60; y < 180; y += 13)
    for (int x = 10; x < 310; x += 17) EXPECT_NEAR(D.at<float>(y, x), Z, 1e-4) << x << "," << y;
  const double predicted = cam.fx * cam.baseline / Z;
  for (int row : {90, 120, 150}) {
    const double d = measureDisparity(L, R, row, 60, 260, predicted - 3, predicted + 3);
    std::printf("row %d: measured disparity %.3f px, predicted %.3f px\n", row, d, predicted);
    EXPECT_NEAR(d, predicted, 0.1) << "row " << row;
  }
  // And via the 8-bit render() path (noise off).
  cv::Mat l8, r8, d8;
  r.render(T, 0, &l8, &r8, &d8);
  ASSERT_EQ(l8.type(), CV_8UC1);
  ASSERT_EQ(d8.type(), CV_32FC1);
  cv::Mat lf, rf;
  l8.convertTo(lf, CV_32F);
  r8.convertTo(rf, CV_32F);
  EXPECT_NEAR(measureDisparity(lf, rf, 120, 60, 260, predicted - 3, predicted + 3), predicted,
              0.1);
}

TEST(StereoRenderer, FloorDepthMatchesRayPlaneIntersection) {
  const std::string yaml = writeFile("floor.yaml", "floor: {min: [-50, -50], max: [50, 50]}\n");
  const World w = loadWorld(yaml);
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  StereoRenderer r(w, cam);
  // Tilted 20 degrees down: optical axis rotated about the camera x axis.
  const double tilt = 20 * M_PI / 180;
  Eigen::Isometry3d T = lookAlongX(1.0);
  T.linear() = T.linear() * Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
  cv::Mat I, D;
  r.renderView(T, 0, &I, &D);
  int checked = 0;
  for (int y = 0; y < cam.height; y += 7)
    for (int x = 0; x < cam.width; x += 11) {
      const Eigen::Vector3d ray_c((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy, 1.0);
      const Eigen::Vector3d ray_w = T.linear() * ray_c;
      if (ray_w.z() >= -1e-6) {
        EXPECT_EQ(D.at<float>(y, x), 0.f);
        continue;
      }
      const double s = -1.0 / ray_w.z();  // the floor is 1 m below
      if (s * ray_w.head<2>().lpNorm<Eigen::Infinity>() > 49) continue;  // beyond its edge
      EXPECT_NEAR(D.at<float>(y, x), s, 1e-4 * s) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 300);
}

TEST(StereoRenderer, TextureMapsPerspectiveCorrectly) {
  // 16 x 16 texture of random texel values; the poster is slanted 50 degrees so that affine
  // interpolation would be visibly wrong.
  std::mt19937 rng(7);
  cv::Mat tex(16, 16, CV_8UC1);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) tex.at<unsigned char>(y, x) = 20 + rng() % 216;
  cv::imwrite(tmpDir() + "/rand16.png", tex);
  const double yaw_deg = 180 + 50, width = 1.6, height = 1.6;
  const Eigen::Vector3d c(3.0, 0.0, 1.0);
  const std::string yaml = writeFile("slant.yaml",
      "floor: {min: [-10, -10], max: [10, 10]}\n"
      "posters:\n"
      "  - {center: [3.0, 0, 1.0], yaw: " + std::to_string(yaw_deg) +
      ", size: [1.6, 1.6], texture: rand16.png}\n");
  const World w = loadWorld(yaml);
  const StereoCamera cam = StereoCamera::fromFov(640, 480, 66 * M_PI / 180, 0.12);
  StereoRenderer r(w, cam);
  const Eigen::Isometry3d T = lookAlongX(1.0);
  cv::Mat I, D;
  r.renderView(T, 0, &I, &D);
  // Poster axes as in the world format: right = (-sin yaw, cos yaw, 0), up = z.
  const double yaw = yaw_deg * M_PI / 180;
  const Eigen::Vector3d right(-std::sin(yaw), std::cos(yaw), 0), up(0, 0, 1);
  const Eigen::Isometry3d Tcw = T.inverse();
  int checked = 0, bad = 0;
  for (int ty = 1; ty < 15; ++ty)
    for (int tx = 1; tx < 15; ++tx) {
      // Centre of texel (tx, ty); texture row 0 is the top of the poster.
      const Eigen::Vector3d p = c + ((tx + 0.5) / 16 - 0.5) * width * right +
                                (0.5 - (ty + 0.5) / 16) * height * up;
      double u, v, d;
      ASSERT_TRUE(cam.project(Tcw * p, &u, &v, &d));
      const int x = static_cast<int>(std::lround(u)), y = static_cast<int>(std::lround(v));
      ASSERT_TRUE(x >= 0 && x < cam.width && y >= 0 && y < cam.height);
      // The texel covers several pixels; its centre pixel shows the texel's value.
      const double expected = tex.at<unsigned char>(ty, tx);
      const double got = I.at<float>(y, x);
      ++checked;
      if (std::abs(got - expected) > 12) ++bad;
      EXPECT_NEAR(D.at<float>(y, x), (Tcw * p).z(), 0.01);
    }
  EXPECT_EQ(checked, 196);
  EXPECT_LE(bad, 4) << "texels whose centre pixel does not show the texel value";
}

TEST(StereoRenderer, MipmapsAverageFineTextureAtDistance) {
  // A one-texel checkerboard seen from far away must render as mid grey, not aliased.
  cv::Mat tex(256, 256, CV_8UC1);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) tex.at<unsigned char>(y, x) = ((x + y) & 1) ? 220 : 20;
  cv::imwrite(tmpDir() + "/checker.png", tex);
  const std::string yaml = writeFile("far.yaml",
      "floor: {min: [-30, -30], max: [30, 30]}\n"
      "posters:\n"
      "  - {center: [20, 0, 1.0], yaw: 180, size: [4, 4], texture: checker.png}\n");
  const World w = loadWorld(yaml);
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  StereoRenderer r(w, cam);
  cv::Mat I, D;
  r.renderView(lookAlongX(1.0), 0, &I, &D);
  // The poster spans about fx * 4 / 20 = 49 px around the centre.
  const cv::Mat roi = I(cv::Rect(150, 110, 20, 20));
  cv::Scalar mean, sd;
  cv::meanStdDev(roi, mean, sd);
  EXPECT_NEAR(mean[0], 120, 6);
  EXPECT_LT(sd[0], 8);
}

TEST(StereoRenderer, NoiseIsSeededAndHasTheRequestedSigma) {
  const std::string yaml = writeFile("flat.yaml",
      "floor: {min: [-30, -30], max: [30, 30]}\n"
      "boxes: [{center: [4, 0], size: [1, 20, 3]}]\n");
  const World w = loadWorld(yaml);
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  RenderOptions opt;
  opt.pixel_noise_sigma = 5.0;
  opt.seed = 3;
  StereoRenderer r(w, cam, opt);
  cv::Mat l1, r1, l2, r2, l3;
  r.render(lookAlongX(1.0), 1.0, &l1, &r1);
  r.render(lookAlongX(1.0), 1.0, &l2, &r2);
  EXPECT_EQ(cv::norm(l1, l2, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(r1, r2, cv::NORM_INF), 0);
  r.render(lookAlongX(1.0), 2.0, &l3, nullptr);
  EXPECT_GT(cv::norm(l1, l3, cv::NORM_INF), 0);
  // The box face is flat grey (128 * shade); its pixel std is the noise sigma.
  cv::Scalar mean, sd;
  cv::meanStdDev(l1(cv::Rect(100, 20, 120, 60)), mean, sd);
  EXPECT_NEAR(sd[0], 5.0, 0.3);
  // Gain scales the intensity.
  opt.pixel_noise_sigma = 0;
  opt.gain = 0.5;
  r.setOptions(opt);
  cv::Mat dark;
  r.render(lookAlongX(1.0), 1.0, &dark, nullptr);
  EXPECT_NEAR(cv::mean(dark(cv::Rect(100, 20, 120, 60)))[0], 0.5 * mean[0], 1.0);
}

TEST(StereoRenderer, ColourViewShowsSkinColouredFaces) {
  const std::string yaml = writeFile("person.yaml",
      "floor: {min: [-10, -10], max: [10, 10]}\n"
      "people: [{at: [2.0, 0], yaw: 180, height: 1.1}]\n");  // face at camera height (~1 m)
  const World w = loadWorld(yaml);
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  RenderOptions opt;
  opt.pixel_noise_sigma = 0;
  StereoRenderer r(w, cam, opt);
  cv::Mat mono, color;
  r.render(lookAlongX(1.0), 0, &mono, nullptr, nullptr, &color);
  ASSERT_EQ(color.type(), CV_8UC3);
  cv::Mat hsv;
  cv::cvtColor(color, hsv, cv::COLOR_BGR2HSV_FULL);  // H in [0, 255] for [0, 360)
  // The face (head front at x = 1.9 m, z from 0.84 to 1.1 m) projects around the centre
  // column, rows from fy * (1 - z) / 1.9 + cy.
  int skin = 0;
  for (int y = 100; y < 140; ++y)
    for (int x = 150; x < 170; ++x) {
      const cv::Vec3b p = hsv.at<cv::Vec3b>(y, x);
      if (p[1] > 60) {  // any skin (the ellipse's rim blends with the hair)
        EXPECT_NEAR(p[0] * 360.0 / 256, 11, 3);
        EXPECT_EQ(color.at<cv::Vec3b>(y, x)[2], mono.at<unsigned char>(y, x));  // R = grey
        skin += std::abs(p[1] / 255.0 - 0.5) < 0.03;  // inside the ellipse: saturation 0.5
      }
    }
  EXPECT_GT(skin, 100);
  // The body below and the floor stay grey.
  for (const cv::Point p : {cv::Point(160, 200), cv::Point(20, 230)})
    EXPECT_LT(hsv.at<cv::Vec3b>(p)[1], 10) << p;
}

}  // namespace
}  // namespace sim
}  // namespace sigma
