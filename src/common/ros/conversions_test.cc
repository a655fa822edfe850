#include "common/ros/conversions.h"
#include "common/expect_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace sigma {
namespace {

StereoCamera bumblebee() {
  StereoCamera c = StereoCamera::fromFov(320, 240, 66.0 * M_PI / 180.0, 0.12);
  c.cx = 161.25;
  c.cy = 118.5;
  return c;
}

TEST(Conversions, CameraInfoRoundTrip) {
  const StereoCamera cam = bumblebee();
  sensor_msgs::CameraInfo l, r;
  cameraInfoFromStereo(cam, &l, &r);
  EXPECT_EQ(l.width, 320u);
  EXPECT_EQ(r.height, 240u);
  EXPECT_DOUBLE_EQ(l.P[3], 0.0);
  EXPECT_NEAR(r.P[3], -cam.fx * 0.12, 1e-12);
  const StereoCamera back = stereoCameraFromInfo(l, r);
  EXPECT_EQ(back.width, cam.width);
  EXPECT_EQ(back.height, cam.height);
  EXPECT_DOUBLE_EQ(back.fx, cam.fx);
  EXPECT_DOUBLE_EQ(back.fy, cam.fy);
  EXPECT_DOUBLE_EQ(back.cx, 161.25);
  EXPECT_DOUBLE_EQ(back.cy, 118.5);
  EXPECT_NEAR(back.baseline, 0.12, 1e-12);
}

TEST(Conversions, BadCalibrationsAreRejected) {
  const StereoCamera cam = bumblebee();
  sensor_msgs::CameraInfo l0, r0;
  cameraInfoFromStereo(cam, &l0, &r0);

  sensor_msgs::CameraInfo l = l0, r = r0;
  l.P[0] = 0;
  expectError([&] { stereoCameraFromInfo(l, r); }, "fx=0");

  l = l0;
  r = r0;
  r.header.frame_id = "cam_r";
  r.D[0] = -0.3;
  expectError([&] { stereoCameraFromInfo(l, r); }, "right camera_info (frame 'cam_r'): distortion");

  r = r0;
  r.width = 640;
  expectError([&] { stereoCameraFromInfo(l, r); }, "sizes differ: 320x240 vs 640x240");

  r = r0;
  r.P[0] += 3;
  expectError([&] { stereoCameraFromInfo(l, r); }, "fx");

  r = r0;
  r.P[6] += 1;
  expectError([&] { stereoCameraFromInfo(l, r); }, "cy");

  r = r0;
  r.P[3] = 0;
  expectError([&] { stereoCameraFromInfo(l, r); }, "baseline");

  l = sensor_msgs::CameraInfo();  // all zero: what an uncalibrated driver publishes
  expectError([&] { stereoCameraFromInfo(l, r0); }, "image size is 0x0");
}

TEST(Conversions, StereoFeaturesRoundTrip) {
  StereoFrame f;
  f.stamp = 12.25;
  f.left_keypoints = 310;
  f.right_keypoints = 290;
  for (int i = 0; i < 3; ++i) {
    StereoFeature s;
    s.u_left = 10.5f + i;
    s.v_left = 20.25f;
    s.u_right = 4.5f + i;
    s.v_right = 20.25f;
    s.P = Eigen::Vector3d(0.1 * i, -0.2, 3.0 + i);
    s.C << 1, 2, 3, 2, 5, 6, 3, 6, 9 + i;
    s.scale = 2.5f;
    s.orientation = 1.25f;
    for (int k = 0; k < 128; ++k) s.descriptor[k] = static_cast<uint8_t>((k * 7 + i) % 256);
    f.features.push_back(s);
  }
  const sigma_robot::StereoFeatures msg = toMsg(f, "camera_left_optical_frame");
  EXPECT_EQ(msg.header.frame_id, "camera_left_optical_frame");
  EXPECT_EQ(msg.header.stamp, ros::Time(12, 250000000));
  ASSERT_EQ(msg.features.size(), 3u);
  EXPECT_DOUBLE_EQ(msg.features[1].covariance[5], 6.0);  // row-major (1,2)
  EXPECT_EQ(msg.features[2].descriptor[127], static_cast<uint8_t>((127 * 7 + 2) % 256));

  const StereoFrame g = fromMsg(msg);
  EXPECT_DOUBLE_EQ(g.stamp, 12.25);
  EXPECT_EQ(g.left_keypoints, 310);
  EXPECT_EQ(g.right_keypoints, 290);
  ASSERT_EQ(g.features.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(g.features[i].u_left, f.features[i].u_left);
    EXPECT_EQ(g.features[i].u_right, f.features[i].u_right);
    EXPECT_EQ(g.features[i].v_right, f.features[i].v_right);
    EXPECT_TRUE(g.features[i].P.isApprox(f.features[i].P));
    EXPECT_TRUE(g.features[i].C.isApprox(f.features[i].C));
    EXPECT_EQ(g.features[i].scale, 2.5f);
    EXPECT_EQ(g.features[i].orientation, 1.25f);
    EXPECT_EQ(g.features[i].descriptor, f.features[i].descriptor);
  }
}

}  // namespace
}  // namespace sigma
