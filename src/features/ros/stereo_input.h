// The input of the offline runners (vo_offline, slam_offline, mcl_offline): a bag
// (common/ros/bag_stereo_reader.h) or an image folder (camera/stereo_sequence.h layouts:
// left_right, kitti, euroc) read directly. A folder's calibration is KITTI's calib.txt (rows
// P0 and P1, labelled "P0:" or bare; the rectified projection matrices of the grey left and
// right cameras), turned into the rectified camera_info pair the capture node would publish,
// so the tools build the same geometry as for a bag. Frame times: the folder's times.txt /
// EuRoC stamps, else index / rate. Ground truth: KITTI's poses.txt (left camera in the first
// left camera frame), when present, expressed in the z-up world of the first base_link. A
// folder has no wheel odometry; base_link is the left camera with REP 103 axes (x forward,
// z up).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <sensor_msgs/CameraInfo.h>

#include "common/ros/bag_stereo_reader.h"

namespace sigma {

class StereoInput {
 public:
  // `source` is a .bag file or a folder. `rate` [Hz]: frame rate of a folder without times.
  // Throws std::runtime_error naming the file: unreadable bag (see BagStereoReader), unknown
  // folder layout, missing or malformed calib.txt, poses.txt with another count than pairs.
  StereoInput(const std::string& source, const BagStereoTopics& topics, double rate);
  ~StereoInput();

  bool isFolder() const;
  const std::string& source() const { return source_; }
  // "bag B, topics L and R" or "folder F, calib.txt": the `where` of error messages.
  std::string where() const;
  const sensor_msgs::CameraInfo& leftInfo() const;
  const sensor_msgs::CameraInfo& rightInfo() const;
  const Eigen::Isometry3d& baseToCamera() const;
  size_t size() const;
  size_t unpairedImages() const;
  BagStereoPair pair(size_t i) const;
  std::vector<StampedPose> groundTruthCamera() const;

 private:
  struct Folder;
  std::string source_;
  BagStereoTopics topics_;
  std::unique_ptr<BagStereoReader> bag_;
  std::unique_ptr<Folder> folder_;
};

// KITTI calib.txt -> rectified camera_info pair for width x height images. Throws
// std::runtime_error naming the file and line when P0/P1 are missing or malformed.
void kittiCameraInfo(const std::string& calib_txt, int width, int height,
                     sensor_msgs::CameraInfo* left, sensor_msgs::CameraInfo* right);
// KITTI poses.txt: one row-major 3x4 [R|t] per line. Throws std::runtime_error naming the file
// and line on a malformed line.
std::vector<Eigen::Isometry3d> readKittiPoses(const std::string& poses_txt);

}  // namespace sigma
