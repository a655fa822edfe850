// Conversions between ROS messages and the ROS-free core types.
#pragma once
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/CameraInfo.h>
#include <sigma_robot/StereoFeatures.h>

#include "common/stereo_camera.h"
#include "common/stereo_frame.h"

namespace sigma {

// The StereoCamera of an already rectified pair (strict: non-zero D is an error; raw pairs go
// through features/ros/stereo_info_geometry.h). Throws std::runtime_error saying what is wrong
// (zero focal length, different intrinsics or sizes, right projection without a baseline term,
// non-rectified distortion...).
StereoCamera stereoCameraFromInfo(const sensor_msgs::CameraInfo& left,
                                  const sensor_msgs::CameraInfo& right);
// The rectified camera of the projection matrices P alone (fx, fy, cx, cy of P, baseline from
// the right P[3] = -fx * B), whatever K, D and R say; the same checks on sizes and P.
StereoCamera stereoCameraFromProjection(const sensor_msgs::CameraInfo& left,
                                        const sensor_msgs::CameraInfo& right);
// camera_info pair for a StereoCamera (plumb_bob, zero distortion, rectified).
void cameraInfoFromStereo(const StereoCamera& cam, sensor_msgs::CameraInfo* left,
                          sensor_msgs::CameraInfo* right);

StereoFrame fromMsg(const sigma_robot::StereoFeatures& msg);
sigma_robot::StereoFeatures toMsg(const StereoFrame& frame, const std::string& frame_id);

}  // namespace sigma
