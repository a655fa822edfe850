// People in the colour view: clothing colours, skin-coloured faces and hands, and the ground
// truth face boxes / positions / visibility against the rendered images.
#include "sim/people_truth.h"

#include <cmath>
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "common/pose.h"
#include "sim/stereo_renderer.h"

namespace sigma {
namespace sim {
namespace {

std::string writeWorld(const std::string& name, const std::string& people) {
  char tmpl[] = "/tmp/sim_people_truth_XXXXXX";
  const std::string path = std::string(mkdtemp(tmpl)) + "/" + name;
  std::ofstream(path) << "floor: {min: [-10, -10], max: [10, 10]}\npeople: " << people << "\n";
  return path;
}

// Left optical frame at (0, 0, h) looking along world +x.
Eigen::Isometry3d lookAlongX(double h) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0, 0, h);
  return T;
}

double hueDeg(const cv::Vec3b& bgr) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2])), hsv;
  cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV_FULL);
  return hsv.at<cv::Vec3b>(0, 0)[0] * 360.0 / 256;
}

TEST(PeopleTruth, FaceBoxCentreAndSkinPixelsAgree) {
  // Face centre at 1.7 - 0.26 + 0.4375 * 0.26 = 1.554 m; the camera at that height, 2.1 m away.
  const World w = loadWorld(writeWorld("one.yaml",
      "[{at: [2.0, 0], yaw: 180, height: 1.7, clothing: [225, 0.6], skin: [11, 0.5]}]"));
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  RenderOptions opt;
  opt.pixel_noise_sigma = 0;
  StereoRenderer r(w, cam, opt);
  const Eigen::Isometry3d T = lookAlongX(1.554);
  cv::Mat mono, depth, color;
  r.render(T, 0, &mono, nullptr, &depth, &color);
  const auto faces = facesInView(w, 0, T, cam, &depth);
  ASSERT_EQ(faces.size(), 1u);
  const FaceTruth& f = faces[0];
  EXPECT_TRUE(f.visible());
  EXPECT_DOUBLE_EQ(f.visible_fraction, 1.0);
  EXPECT_NEAR(f.center.z(), 1.9, 1e-9);  // head front at x = 2 - 0.1
  EXPECT_NEAR(f.center.x(), 0, 1e-9);
  EXPECT_NEAR(f.center.y(), 0, 1e-3);
  // 13 x 17 cm at 1.9 m: fx * 0.13 / 1.9 = 16.9 px wide, 22.1 px tall (+1 for the rounding).
  EXPECT_NEAR(f.box.width, cam.fx * 0.1294 / 1.9, 2.0);
  EXPECT_NEAR(f.box.height, cam.fy * 0.1706 / 1.9, 2.0);
  // Every saturated pixel near the head lies in the box; the box is mostly skin.
  cv::Mat hsv;
  cv::cvtColor(color, hsv, cv::COLOR_BGR2HSV_FULL);
  int inside = 0, outside = 0;
  for (int y = 0; y < f.box.y + f.box.height + 20; ++y)  // the hands are lower (rows > 190)
    for (int x = 0; x < 320; ++x) {
      const cv::Vec3b p = hsv.at<cv::Vec3b>(y, x);
      const double h = p[0] * 360.0 / 256;
      if (p[1] < 100 || std::abs(h - 11) > 4) continue;  // skin: S ~ 0.5, H ~ 11 deg
      (f.box.contains({x, y}) ? inside : outside)++;
    }
  EXPECT_GT(inside, 0.7 * M_PI / 4 * f.box.area());
  EXPECT_EQ(outside, 0);
  // Clothing: the torso below the face in the navy (225 deg, 0.6) colour.
  const cv::Vec3b shirt = color.at<cv::Vec3b>(230, 160);
  EXPECT_NEAR(hueDeg(shirt), 225, 3);
  // Seen from behind: not visible.
  Eigen::Isometry3d back = T;
  back.translation().x() = 4.0;
  back.linear() = T.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  r.render(back, 0, nullptr, nullptr, &depth, nullptr);
  const auto behind = facesInView(w, 0, back, cam, &depth);
  ASSERT_EQ(behind.size(), 1u);
  EXPECT_EQ(behind[0].visible_fraction, 0.0);
}

TEST(PeopleTruth, OcclusionHandsAndPositions) {
  // Person 1 stands between the camera and person 0's face.
  const World w = loadWorld(writeWorld("two.yaml",
      "[{at: [3.0, 0], yaw: 180, height: 1.7}, {at: [1.5, 0], yaw: 0, height: 1.9}]"));
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  StereoRenderer r(w, cam);
  const Eigen::Isometry3d T = lookAlongX(1.55);
  cv::Mat depth, color;
  r.render(T, 0, nullptr, nullptr, &depth, &color);
  const auto faces = facesInView(w, 0, T, cam, &depth);
  ASSERT_EQ(faces.size(), 2u);
  EXPECT_LT(faces[0].visible_fraction, 0.2);  // hidden behind person 1's head
  EXPECT_EQ(faces[1].visible_fraction, 0.0);  // person 1 faces away
  const auto people = peopleAt(w, 0);
  ASSERT_EQ(people.size(), 2u);
  EXPECT_NEAR(people[0].position.x(), 3.0, 1e-12);
  EXPECT_NEAR(people[1].yaw, 0, 1e-12);
  // Hands: a person 1.2 m away seen from 0.8 m high shows two skin-coloured hands at its sides.
  const World h = loadWorld(writeWorld("hands.yaml", "[{at: [1.2, 0], yaw: 180, height: 1.7}]"));
  StereoRenderer rh(h, cam);
  rh.render(lookAlongX(0.8), 0, nullptr, nullptr, nullptr, &color);
  cv::Mat hsv;
  cv::cvtColor(color, hsv, cv::COLOR_BGR2HSV_FULL);
  int left = 0, right = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const cv::Vec3b p = hsv.at<cv::Vec3b>(y, x);
      if (p[1] > 90 && std::abs(p[0] * 360.0 / 256 - 11) < 4) (x < 160 ? left : right)++;
    }
  EXPECT_GT(left, 50);
  EXPECT_GT(right, 50);
}

}  // namespace
}  // namespace sim
}  // namespace sigma
