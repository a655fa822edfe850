// vo/odom (nav_msgs/Odometry of the visual_odometry nodelet) <-> VoSample, the only place a
// vo/odom message is read: the σSLAM and σMCL nodelets convert each message here and give it
// to their FilterFrontEnd, whose motionBetween() is the one vo/odom -> motion conversion.
#pragma once
#include <nav_msgs/Odometry.h>

#include "odometry/vo_front_end.h"

namespace sigma {

VoSample voSampleFromMsg(const nav_msgs::Odometry& msg);
// The vo/odom message of a sample (header.frame_id = odom_frame, child = the camera frame):
// pose + covariance, twist = step / dt with twist_covariance. The visual_odometry nodelet
// publishes it; the offline tools pass their samples through it and voSampleFromMsg(), so
// they see exactly the numbers a subscriber sees.
nav_msgs::Odometry voOdomMsg(const VoSample& v, const std::string& odom_frame,
                             const std::string& child_frame);
// voSampleFromMsg(voOdomMsg(v)) with v's source kept.
VoSample asPublished(const VoSample& v);

}  // namespace sigma
