// vo/odom (nav_msgs/Odometry of the visual_odometry nodelet) <-> VoSample, the only place a
// vo/odom message is read: the σSLAM and σMCL nodelets convert each message here and give it
// to their FilterFrontEnd, whose motionBetween() is the one vo/odom -> motion conversion.
#pragma once
#include <nav_msgs/Odometry.h>

#include "odometry/vo_front_end.h"

namespace sigma {

VoSample voSampleFromMsg(const nav_msgs::Odometry& msg);

}  // namespace sigma
