// tray_monitor nodelet (sigma_robot/TrayMonitorNodelet): the food-tray monitor (thesis §2.6)
// on any image topic.
//
// Subscribes  tray/image_raw   sensor_msgs/Image mono8, bgr8 or rgb8 (a camera looking down on
//                              the black tray; remap for yours)
// Publishes   tray/level       std_msgs/Float32 food level 0-1: the minimum of the non-black
//                              share over the last ~window seconds (image stamps), every image
//             tray/event       std_msgs/String "has_food" | "no_food" on each change (latched)
//             ~share           std_msgs/Float32 the raw non-black share of each image
// Parameters (private, docs/perception.md):
//   ~roi ([] = whole image)  tray region [x, y, width, height] in pixels          read once
//   live-tunable (cfg/TrayMonitor.cfg): ~black_threshold 60 ~window 10.0 ~empty_level 0.03
//   ~hysteresis 0.02
// Bad input (wrong encoding, empty image) -> a throttled error naming the topic.
#include <memory>
#include <mutex>

#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sigma_robot/TrayMonitorConfig.h>
#include <std_msgs/Float32.h>
#include <std_msgs/String.h>

#include "perception/ros/image_inputs.h"
#include "perception/tray_monitor.h"

namespace sigma_robot {

namespace sp = sigma::perception;

class TrayMonitorNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::vector<int> roi;
    if (pnh.getParam("roi", roi) && !roi.empty()) {
      if (roi.size() != 4 || roi[2] <= 0 || roi[3] <= 0)
        throw std::runtime_error("tray_monitor: ~roi must be [x, y, width, height] with width, height > 0");
      params_.roi = cv::Rect(roi[0], roi[1], roi[2], roi[3]);
    }
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<TrayMonitorConfig>>(
        reconfigure_mutex_, pnh);
    reconfigure_->setCallback([this](TrayMonitorConfig& c, uint32_t) { configure(c); });
    level_pub_ = nh.advertise<std_msgs::Float32>("tray/level", 10);
    event_pub_ = nh.advertise<std_msgs::String>("tray/event", 10, true);
    share_pub_ = pnh.advertise<std_msgs::Float32>("share", 10);
    image_sub_ = nh.subscribe<sensor_msgs::Image>(
        "tray/image_raw", 5, [this](const sensor_msgs::ImageConstPtr& m) { onImage(*m); });
    NODELET_INFO("tray_monitor: %s -> %s, %s", image_sub_.getTopic().c_str(),
                 level_pub_.getTopic().c_str(), event_pub_.getTopic().c_str());
  }

 private:
  void configure(const TrayMonitorConfig& c) {
    sp::TrayMonitorParams p = params_;
    p.black_threshold = c.black_threshold;
    p.window = c.window;
    p.empty_level = c.empty_level;
    p.hysteresis = c.hysteresis;
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      monitor_.setParams(p);
      params_ = p;
    } catch (const std::exception& e) {
      NODELET_ERROR("tray_monitor: parameters not applied: %s", e.what());
    }
  }

  void onImage(const sensor_msgs::Image& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string event;
    double level = 0;
    try {
      const cv::Mat img = sp::monoOrColorImage(msg, image_sub_.getTopic());
      level = monitor_.update(msg.header.stamp.toSec(), img, &event);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "tray_monitor: %s", e.what());
      return;
    }
    std_msgs::Float32 l, s;
    l.data = static_cast<float>(level);
    s.data = static_cast<float>(monitor_.lastShare());
    level_pub_.publish(l);
    share_pub_.publish(s);
    if (!event.empty()) {
      std_msgs::String e;
      e.data = event;
      event_pub_.publish(e);
      NODELET_INFO("tray_monitor: %s (level %.3f)", event.c_str(), level);
    }
  }

  sp::TrayMonitorParams params_;
  sp::TrayMonitor monitor_;
  std::mutex mutex_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<TrayMonitorConfig>> reconfigure_;
  ros::Publisher level_pub_, event_pub_, share_pub_;
  ros::Subscriber image_sub_;
};

}  // namespace sigma_robot

PLUGINLIB_EXPORT_CLASS(sigma_robot::TrayMonitorNodelet, nodelet::Nodelet)
