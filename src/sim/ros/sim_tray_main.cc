// sim_tray: the simulated tray camera (sim/tray_scene.h) as a node. Publishes tray/image_raw
// (bgr8, frame ~frame_id) at ~rate Hz with scene time = ROS time since start.
// Parameters: ~scene (<sigma_robot>/worlds/tray_thesis.yaml; a name resolves to
// worlds/tray_NAME.yaml) ~rate (10.0) ~seed (0) ~frame_id (tray_camera) ~start_delay (0 s):
// the scene's clock starts this long after the first subscriber connected (t = 0 before).
#include <ros/package.h>
#include <ros/ros.h>

#include "sim/ros/sim_msgs.h"
#include "sim/tray_scene.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_tray");
  ros::NodeHandle nh, pnh("~");
  std::string scene, frame;
  double rate;
  int seed;
  pnh.param<std::string>("scene", scene, "thesis");
  pnh.param("rate", rate, 10.0);
  pnh.param("seed", seed, 0);
  pnh.param<std::string>("frame_id", frame, "tray_camera");
  double start_delay;
  pnh.param("start_delay", start_delay, 0.0);
  if (scene.find('/') == std::string::npos)
    scene = ros::package::getPath("sigma_robot") + "/worlds/tray_" + scene + ".yaml";
  sigma::sim::TrayScene s;
  try {
    s = sigma::sim::loadTrayScene(scene);
  } catch (const std::exception& e) {
    ROS_FATAL("sim_tray: ~scene: %s", e.what());
    return 1;
  }
  if (!(rate > 0)) {
    ROS_FATAL("sim_tray: ~rate must be > 0");
    return 1;
  }
  ros::Publisher pub = nh.advertise<sensor_msgs::Image>("tray/image_raw", 5);
  while (ros::ok() && ros::Time::now().isZero()) ros::WallDuration(0.01).sleep();
  ros::Time t0;
  ROS_INFO("sim_tray: %s, %zu items, %zu takes, %.1f Hz", scene.c_str(), s.items.size(),
           s.takes.size(), rate);
  ros::Rate r(rate);
  while (ros::ok()) {
    const ros::Time now = ros::Time::now();
    if (t0.isZero() && pub.getNumSubscribers() > 0) t0 = now + ros::Duration(start_delay);
    const double t = t0.isZero() ? 0.0 : std::max(0.0, (now - t0).toSec());
    pub.publish(sigma::sim::imageMsg(s.render(t, static_cast<unsigned>(seed)), now, frame));
    ros::spinOnce();
    r.sleep();
  }
  return 0;
}
