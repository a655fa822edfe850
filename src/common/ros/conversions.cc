#include "common/ros/conversions.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sigma {
namespace {

bool near(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(a)); }

std::string describe(const sensor_msgs::CameraInfo& info, const char* side) {
  std::ostringstream s;
  s << side << " camera_info";
  if (!info.header.frame_id.empty()) s << " (frame '" << info.header.frame_id << "')";
  return s.str();
}

// Checks one side on its own: size, projection, rectification.
void checkOne(const sensor_msgs::CameraInfo& info, const char* side, bool zero_d) {
  const std::string who = describe(info, side);
  if (info.width == 0 || info.height == 0) {
    throw std::runtime_error(who + ": image size is " + std::to_string(info.width) + "x" +
                             std::to_string(info.height) + " (uncalibrated camera_info?)");
  }
  if (!(info.P[0] > 0) || !(info.P[5] > 0)) {
    std::ostringstream s;
    s << who << ": projection matrix P has focal lengths fx=" << info.P[0] << " fy=" << info.P[5]
      << " (must be > 0; is the camera calibrated?)";
    throw std::runtime_error(s.str());
  }
  for (size_t i = 0; zero_d && i < info.D.size(); ++i) {
    if (std::abs(info.D[i]) > 1e-9) {
      std::ostringstream s;
      s << who << ": distortion coefficient D[" << i << "] = " << info.D[i]
        << " is not zero; the pipeline needs rectified images (zero distortion)";
      throw std::runtime_error(s.str());
    }
  }
}

}  // namespace

StereoCamera stereoCameraFromInfo(const sensor_msgs::CameraInfo& left,
                                  const sensor_msgs::CameraInfo& right) {
  checkOne(left, "left", true);
  checkOne(right, "right", true);
  return stereoCameraFromProjection(left, right);
}

StereoCamera stereoCameraFromProjection(const sensor_msgs::CameraInfo& left,
                                        const sensor_msgs::CameraInfo& right) {
  checkOne(left, "left", false);
  checkOne(right, "right", false);
  if (left.width != right.width || left.height != right.height) {
    std::ostringstream s;
    s << "left and right camera_info sizes differ: " << left.width << "x" << left.height
      << " vs " << right.width << "x" << right.height;
    throw std::runtime_error(s.str());
  }
  static const char* kNames[] = {"fx", "", "cx", "", "", "fy", "cy"};
  for (int i : {0, 2, 5, 6}) {
    if (!near(left.P[i], right.P[i])) {
      std::ostringstream s;
      s << "left and right rectified intrinsics differ: " << kNames[i] << " = " << left.P[i]
        << " vs " << right.P[i] << " (projection matrices P must share fx, fy, cx, cy)";
      throw std::runtime_error(s.str());
    }
  }
  StereoCamera cam;
  cam.width = static_cast<int>(left.width);
  cam.height = static_cast<int>(left.height);
  cam.fx = left.P[0];
  cam.fy = left.P[5];
  cam.cx = left.P[2];
  cam.cy = left.P[6];
  // P_right[3] = -fx * baseline (the left camera's P[3] is normally 0).
  const double tx = right.P[3] - left.P[3];
  cam.baseline = -tx / cam.fx;
  if (!(cam.baseline > 0)) {
    std::ostringstream s;
    s << "right camera_info projection P[3] = " << right.P[3]
      << " gives no positive baseline (expected P[3] = -fx * baseline < 0; left P[3] = "
      << left.P[3] << ")";
    throw std::runtime_error(s.str());
  }
  return cam;
}

void cameraInfoFromStereo(const StereoCamera& cam, sensor_msgs::CameraInfo* left,
                          sensor_msgs::CameraInfo* right) {
  for (int side = 0; side < 2; ++side) {
    sensor_msgs::CameraInfo& info = side == 0 ? *left : *right;
    info.width = cam.width;
    info.height = cam.height;
    info.distortion_model = "plumb_bob";
    info.D.assign(5, 0.0);
    info.K = {cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1};
    info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double tx = side == 0 ? 0.0 : -cam.fx * cam.baseline;
    info.P = {cam.fx, 0, cam.cx, tx, 0, cam.fy, cam.cy, 0, 0, 0, 1, 0};
    info.binning_x = info.binning_y = 0;
    info.roi = sensor_msgs::RegionOfInterest();
  }
}

StereoFrame fromMsg(const sigma_robot::StereoFeatures& msg) {
  StereoFrame f;
  f.stamp = msg.header.stamp.toSec();
  f.left_keypoints = static_cast<int>(msg.left_keypoints);
  f.right_keypoints = static_cast<int>(msg.right_keypoints);
  f.features.resize(msg.features.size());
  for (size_t i = 0; i < msg.features.size(); ++i) {
    const sigma_robot::StereoFeature& m = msg.features[i];
    StereoFeature& s = f.features[i];
    s.u_left = m.u_left;
    s.v_left = m.v_left;
    s.u_right = m.u_right;
    s.v_right = m.v_right;
    s.P = Eigen::Vector3d(m.point.x, m.point.y, m.point.z);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) s.C(r, c) = m.covariance[3 * r + c];
    s.scale = m.scale;
    s.orientation = m.orientation;
    std::copy(m.descriptor.begin(), m.descriptor.end(), s.descriptor.begin());
  }
  return f;
}

sigma_robot::StereoFeatures toMsg(const StereoFrame& frame, const std::string& frame_id) {
  sigma_robot::StereoFeatures msg;
  msg.header.stamp = ros::Time(frame.stamp);
  msg.header.frame_id = frame_id;
  msg.left_keypoints = static_cast<uint32_t>(std::max(0, frame.left_keypoints));
  msg.right_keypoints = static_cast<uint32_t>(std::max(0, frame.right_keypoints));
  msg.features.resize(frame.features.size());
  for (size_t i = 0; i < frame.features.size(); ++i) {
    const StereoFeature& s = frame.features[i];
    sigma_robot::StereoFeature& m = msg.features[i];
    m.u_left = s.u_left;
    m.v_left = s.v_left;
    m.u_right = s.u_right;
    m.v_right = s.v_right;
    m.point.x = s.P.x();
    m.point.y = s.P.y();
    m.point.z = s.P.z();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m.covariance[3 * r + c] = s.C(r, c);
    m.scale = s.scale;
    m.orientation = s.orientation;
    std::copy(s.descriptor.begin(), s.descriptor.end(), m.descriptor.begin());
  }
  return msg;
}

}  // namespace sigma
