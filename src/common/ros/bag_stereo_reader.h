// Reads a simulator or robot bag as a sequence of synchronized stereo frames for the offline
// runners (vo_offline, slam_offline, mcl_offline). Left/right images are paired by equal
// stamps; camera_info gives the rectified StereoCamera (of P); odom is interpolated to each
// frame. Raw (distorted, unrectified) cameras: the runners build the geometry from leftInfo()
// / rightInfo() with features/ros/stereo_info_geometry.h (stereoGeometryFromInfo).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <sensor_msgs/CameraInfo.h>

#include "common/stereo_camera.h"
#include "common/tum_io.h"

namespace sigma {

struct BagStereoTopics {
  std::string left_image = "/stereo/left/image_raw";
  std::string right_image = "/stereo/right/image_raw";
  std::string left_info = "/stereo/left/camera_info";
  std::string right_info = "/stereo/right/camera_info";
  std::string odom = "/odom";                       // wheel odometry (odom -> base_link)
  std::string ground_truth = "/ground_truth/odom";  // optional (simulator)
};

struct BagStereoPair {
  double stamp = 0;
  cv::Mat left, right;  // 8-bit grey, as recorded (rectified or raw: see leftInfo())
  bool has_odom = false;
  Eigen::Isometry3d odom_base = Eigen::Isometry3d::Identity();  // odom -> base_link at stamp
};

class BagStereoReader {
 public:
  // Opens the bag and indexes it. Throws std::runtime_error naming the bag and topic when the
  // bag is unreadable, has no camera_info, or inconsistent left/right calibrations.
  BagStereoReader(const std::string& bag_path, const BagStereoTopics& topics = {});
  ~BagStereoReader();

  // The rectified camera of the camera_info's P (stereoCameraFromProjection): the camera of
  // the images only when they are rectified (D zero, R identity).
  const StereoCamera& camera() const;
  // The first camera_info of each side.
  const sensor_msgs::CameraInfo& leftInfo() const;
  const sensor_msgs::CameraInfo& rightInfo() const;
  // base_link -> left optical frame at the first frame (from /tf_static or /tf); identity
  // with a warning on stderr if the bag has no such transform.
  const Eigen::Isometry3d& baseToCamera() const;
  size_t size() const;  // number of synchronized pairs
  // Images (left or right) that had no partner with the same stamp (reported, skipped).
  size_t unpairedImages() const;
  // The i-th synchronized pair (0 <= i < size()).
  BagStereoPair pair(size_t i) const;
  // Ground-truth camera (left optical) poses in the world frame, if the bag has them: one per
  // pair whose stamp the ground truth covers (interpolated), composed with base -> camera.
  std::vector<StampedPose> groundTruthCamera() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sigma
