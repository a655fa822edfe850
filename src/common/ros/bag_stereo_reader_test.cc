// Writes small bags with rosbag's C++ API (synthetic images, camera_info, odom, tf, ground
// truth) and reads them back with BagStereoReader.
#include "common/ros/bag_stereo_reader.h"
#include "common/expect_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include <cv_bridge/cv_bridge.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>

#include "common/pose.h"
#include "common/ros/conversions.h"

namespace sigma {
namespace {

const double kT0 = 100.0;   // first image stamp [s]
const double kDt = 0.1;     // image period [s]
const int kFrames = 8;

struct BagOptions {
  bool camera_info = true;
  double right_offset = 0;     // stamp offset of the right images [s]
  bool extra_left = false;     // one left image without a right partner
  double right_fx_delta = 0;   // mismatched calibration
};

std::string tempBag(const std::string& name) {
  const char* tmp = std::getenv("TEST_TMPDIR");
  return std::string(tmp ? tmp : "/tmp") + "/sigma_bag_reader_" + name + "_" +
         std::to_string(::getpid()) + ".bag";
}

StereoCamera testCamera() { return StereoCamera::fromFov(64, 48, M_PI / 2, 0.12); }

// odom -> base_link and world -> base_link as functions of time (linear in t, so that
// interpolation is exact).
Eigen::Isometry3d odomAt(double t) { return poseFromXYYaw(0.5 * (t - kT0), 0.1, 0.2 * (t - kT0)); }
Eigen::Isometry3d worldAt(double t) {
  return poseFromXYYaw(2.0 + 0.5 * (t - kT0), -1.0, 1.0 + 0.2 * (t - kT0));
}
// base_link -> camera_link -> camera_left_optical_frame.
Eigen::Isometry3d baseToCameraLink() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.1, 0.06, 1.2);
  T.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();  // tilt
  return T;
}
Eigen::Isometry3d cameraLinkToOptical() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = baseToOptical();
  return T;
}

geometry_msgs::Transform toTransform(const Eigen::Isometry3d& T) {
  geometry_msgs::Transform t;
  t.translation.x = T.translation().x();
  t.translation.y = T.translation().y();
  t.translation.z = T.translation().z();
  const Eigen::Quaterniond q(T.linear());
  t.rotation.x = q.x();
  t.rotation.y = q.y();
  t.rotation.z = q.z();
  t.rotation.w = q.w();
  return t;
}

nav_msgs::Odometry odomMsg(double t, const Eigen::Isometry3d& T, const std::string& frame) {
  nav_msgs::Odometry o;
  o.header.stamp = ros::Time(t);
  o.header.frame_id = frame;
  o.child_frame_id = "base_link";
  const geometry_msgs::Transform tr = toTransform(T);
  o.pose.pose.position.x = tr.translation.x;
  o.pose.pose.position.y = tr.translation.y;
  o.pose.pose.position.z = tr.translation.z;
  o.pose.pose.orientation = tr.rotation;
  return o;
}

// Pixel value of image k, side s at (x, y).
uint8_t pixel(int k, int side, int x, int y) { return static_cast<uint8_t>(k * 20 + side * 7 + x + 2 * y); }

sensor_msgs::Image imageMsg(int k, int side, double t, bool colour) {
  const StereoCamera cam = testCamera();
  cv::Mat grey(cam.height, cam.width, CV_8UC1);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) grey.at<uint8_t>(y, x) = pixel(k, side, x, y);
  std_msgs::Header h;
  h.stamp = ros::Time(t);
  h.frame_id = "camera_left_optical_frame";
  if (!colour) return *cv_bridge::CvImage(h, "mono8", grey).toImageMsg();
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  return *cv_bridge::CvImage(h, "bgr8", bgr).toImageMsg();
}

void writeBag(const std::string& path, const BagOptions& opt) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  tf2_msgs::TFMessage stat;
  geometry_msgs::TransformStamped ts;
  ts.header.stamp = ros::Time(kT0 - 0.5);
  ts.header.frame_id = "base_link";
  ts.child_frame_id = "camera_link";
  ts.transform = toTransform(baseToCameraLink());
  stat.transforms.push_back(ts);
  ts.header.frame_id = "camera_link";
  ts.child_frame_id = "camera_left_optical_frame";
  ts.transform = toTransform(cameraLinkToOptical());
  stat.transforms.push_back(ts);
  bag.write("/tf_static", ros::Time(kT0 - 0.5), stat);

  // odom and ground truth at 50 Hz (not aligned with the images), odom also on /tf.
  for (double t = kT0 - 0.2; t < kT0 + kFrames * kDt + 0.2; t += 0.02) {
    bag.write("/odom", ros::Time(t), odomMsg(t, odomAt(t), "odom"));
    bag.write("/ground_truth/odom", ros::Time(t), odomMsg(t, worldAt(t), "world"));
    tf2_msgs::TFMessage dyn;
    ts.header.stamp = ros::Time(t);
    ts.header.frame_id = "odom";
    ts.child_frame_id = "base_link";
    ts.transform = toTransform(odomAt(t));
    dyn.transforms.push_back(ts);
    bag.write("/tf", ros::Time(t), dyn);
  }

  StereoCamera cam = testCamera();
  sensor_msgs::CameraInfo li, ri;
  cameraInfoFromStereo(cam, &li, &ri);
  ri.P[0] += opt.right_fx_delta;
  li.header.frame_id = ri.header.frame_id = "camera_left_optical_frame";
  for (int k = 0; k < kFrames; ++k) {
    const double t = kT0 + k * kDt;
    li.header.stamp = ros::Time(t);
    ri.header.stamp = ros::Time(t + opt.right_offset);
    bag.write("/stereo/left/image_raw", ros::Time(t), imageMsg(k, 0, t, false));
    bag.write("/stereo/right/image_raw", ros::Time(t + opt.right_offset),
              imageMsg(k, 1, t + opt.right_offset, true));
    if (opt.camera_info) {
      bag.write("/stereo/left/camera_info", ros::Time(t), li);
      bag.write("/stereo/right/camera_info", ros::Time(t), ri);
    }
  }
  if (opt.extra_left) {
    const double t = kT0 + kFrames * kDt + 0.05;
    bag.write("/stereo/left/image_raw", ros::Time(t), imageMsg(99, 0, t, false));
  }
  bag.close();
}

void expectPose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tol) {
  EXPECT_LT((a.translation() - b.translation()).norm(), tol)
      << a.translation().transpose() << " vs " << b.translation().transpose();
  EXPECT_LT(rotationAngle(a, b), tol);
}

TEST(BagStereoReader, ReadsPairsCalibrationOdomTfAndGroundTruth) {
  const std::string path = tempBag("good");
  BagOptions opt;
  opt.extra_left = true;
  writeBag(path, opt);
  BagStereoReader reader(path);

  EXPECT_EQ(reader.size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(reader.unpairedImages(), 1u);
  const StereoCamera& cam = reader.camera();
  EXPECT_EQ(cam.width, 64);
  EXPECT_EQ(cam.height, 48);
  EXPECT_NEAR(cam.fx, 32.0, 1e-9);
  EXPECT_NEAR(cam.baseline, 0.12, 1e-12);

  const Eigen::Isometry3d base_cam = baseToCameraLink() * cameraLinkToOptical();
  expectPose(reader.baseToCamera(), base_cam, 1e-6);

  for (int k = 0; k < kFrames; ++k) {
    const BagStereoPair p = reader.pair(k);
    EXPECT_NEAR(p.stamp, kT0 + k * kDt, 1e-9);
    ASSERT_EQ(p.left.type(), CV_8UC1);
    ASSERT_EQ(p.right.type(), CV_8UC1);  // bgr8 in the bag, grey out
    EXPECT_EQ(p.left.at<uint8_t>(5, 7), pixel(k, 0, 7, 5));
    EXPECT_EQ(p.right.at<uint8_t>(40, 60), pixel(k, 1, 60, 40));
    ASSERT_TRUE(p.has_odom);
    expectPose(p.odom_base, odomAt(p.stamp), 1e-6);  // interpolated between 50 Hz samples
  }
  EXPECT_THROW(reader.pair(kFrames), std::out_of_range);

  const std::vector<StampedPose> gt = reader.groundTruthCamera();
  ASSERT_EQ(gt.size(), static_cast<size_t>(kFrames));
  for (int k = 0; k < kFrames; ++k) {
    EXPECT_NEAR(gt[k].t, kT0 + k * kDt, 1e-9);
    expectPose(gt[k].pose, worldAt(gt[k].t) * base_cam, 1e-6);
  }
  // The optical z axis looks along the robot's heading (tilted down by 0.2 rad).
  const Eigen::Vector3d z = gt[0].pose.linear().col(2);
  EXPECT_NEAR(std::atan2(z.y(), z.x()), 1.0, 1e-6);
  EXPECT_NEAR(z.z(), -std::sin(0.2), 1e-6);
  std::remove(path.c_str());
}

TEST(BagStereoReader, BagWithoutCameraInfoIsRejected) {
  const std::string path = tempBag("noinfo");
  BagOptions opt;
  opt.camera_info = false;
  writeBag(path, opt);
  expectError([&] { BagStereoReader r(path); },
              "bag " + path + ", topic /stereo/left/camera_info: no sensor_msgs/CameraInfo");
  std::remove(path.c_str());
}

TEST(BagStereoReader, UnsynchronizedPairsAreRejected) {
  const std::string path = tempBag("unsync");
  BagOptions opt;
  opt.right_offset = 0.003;
  writeBag(path, opt);
  expectError([&] { BagStereoReader r(path); }, "not synchronized");
  expectError([&] { BagStereoReader r(path); }, "/stereo/left/image_raw (8 images)");
  std::remove(path.c_str());
}

TEST(BagStereoReader, MismatchedCalibrationsAreRejected) {
  const std::string path = tempBag("calib");
  BagOptions opt;
  opt.right_fx_delta = 2.0;
  writeBag(path, opt);
  expectError([&] { BagStereoReader r(path); }, "intrinsics differ: fx = 32 vs 34");
  std::remove(path.c_str());
}

TEST(BagStereoReader, MissingBagAndTopicsAreNamed) {
  expectError([&] { BagStereoReader r("/nonexistent/x.bag"); }, "cannot open bag /nonexistent/x.bag");
  const std::string path = tempBag("topics");
  writeBag(path, BagOptions());
  BagStereoTopics topics;
  topics.left_image = "/cam/left";
  expectError([&] { BagStereoReader r(path, topics); }, "topic /cam/left: no images");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace sigma
