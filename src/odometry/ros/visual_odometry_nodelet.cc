// visual_odometry nodelet (sigma_robot/VisualOdometryNodelet): thin bridge between
// stereo/features and sigma::VisualOdometry.
//
// Subscribes  stereo/features (sigma_robot/StereoFeatures), stereo/left/camera_info and
//             stereo/right/camera_info (rectified intrinsics and baseline)
// Publishes   vo/odom (nav_msgs/Odometry): header.frame_id = ~odom_frame, the left optical
//             frame of the first frame; child_frame_id = ~child_frame (default: the features'
//             frame, i.e. the left camera optical frame now). pose = accumulated camera pose
//             with its first-order covariance (x, y, z, rx, ry, rz, parent axes); twist =
//             frame-to-frame motion / dt in the child frame with its covariance.
//             Nothing is published for a frame whose motion could not be estimated (black,
//             blurred, too few inliers): a throttled warning gives the reason.
//             tf ~odom_frame -> ~child_frame when ~publish_tf.
// Parameters (private, defaults of sigma::VisualOdometryParams, docs/odometry.md):
//   ~odom_frame (vo_odom) ~child_frame ("") ~publish_tf (false)
//   ~match_ratio (0.8) ~mutual (true) ~max_depth (0 = off) ~essential_init (true)
//   ~ransac_threshold_px (1.0) ~ransac_iterations (300) ~seed (0)
//   ~pixel_sigma (0.5) ~huber_sigmas (3.0) ~max_iterations (30) ~use_right_image (true)
//   ~symmetric (true) ~inlier_px (2.0) ~min_matches (12) ~min_inliers (10)
//   ~max_translation (1.0) ~max_rotation (0.6)
#include <memory>
#include <mutex>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sigma_robot/StereoFeatures.h>
#include <tf2_ros/transform_broadcaster.h>

#include "common/ros/conversions.h"
#include "odometry/trajectory_covariance.h"
#include "odometry/visual_odometry.h"

namespace sigma_robot {

class VisualOdometryNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("odom_frame", odom_frame_, "vo_odom");
    pnh.param<std::string>("child_frame", child_frame_, "");
    pnh.param("publish_tf", publish_tf_, false);
    sigma::VisualOdometryParams p;
    double d;
    int i;
    bool b;
    pnh.param("match_ratio", d, static_cast<double>(p.match_ratio));
    p.match_ratio = static_cast<float>(d);
    pnh.param("mutual", p.mutual, p.mutual);
    pnh.param("max_depth", p.max_depth, p.max_depth);
    pnh.param("essential_init", p.essential_init, p.essential_init);
    pnh.param("ransac_threshold_px", p.essential.threshold_px, p.essential.threshold_px);
    pnh.param("ransac_iterations", p.essential.max_iterations, p.essential.max_iterations);
    pnh.param("seed", i, 0);
    p.essential.seed = static_cast<unsigned>(i);
    pnh.param("pixel_sigma", p.refiner.pixel_sigma, p.refiner.pixel_sigma);
    pnh.param("huber_sigmas", p.refiner.huber_sigmas, p.refiner.huber_sigmas);
    pnh.param("max_iterations", p.refiner.max_iterations, p.refiner.max_iterations);
    pnh.param("use_right_image", b, p.refiner.use_right_image);
    p.refiner.use_right_image = b;
    pnh.param("symmetric", b, p.refiner.symmetric);
    p.refiner.symmetric = b;
    pnh.param("inlier_px", p.inlier_px, p.inlier_px);
    pnh.param("min_matches", p.min_matches, p.min_matches);
    pnh.param("min_inliers", p.min_inliers, p.min_inliers);
    pnh.param("max_translation", p.max_translation, p.max_translation);
    pnh.param("max_rotation", p.max_rotation, p.max_rotation);
    vo_ = std::make_unique<sigma::VisualOdometry>(sigma::StereoCamera(), p);

    odom_pub_ = nh.advertise<nav_msgs::Odometry>("vo/odom", 20);
    left_info_sub_ = nh.subscribe<sensor_msgs::CameraInfo>(
        "stereo/left/camera_info", 2, [this](const sensor_msgs::CameraInfoConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          left_info_ = m;
        });
    right_info_sub_ = nh.subscribe<sensor_msgs::CameraInfo>(
        "stereo/right/camera_info", 2, [this](const sensor_msgs::CameraInfoConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          right_info_ = m;
        });
    features_sub_ = nh.subscribe<StereoFeatures>(
        "stereo/features", 10, [this](const StereoFeaturesConstPtr& m) { onFeatures(m); });
  }

 private:
  void onFeatures(const StereoFeaturesConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!left_info_ || !right_info_) {
      NODELET_WARN_THROTTLE(5.0, "visual_odometry: no camera_info yet on %s / %s; skipping "
                            "features", left_info_sub_.getTopic().c_str(),
                            right_info_sub_.getTopic().c_str());
      return;
    }
    try {
      vo_->setCamera(sigma::stereoCameraFromInfo(*left_info_, *right_info_));
    } catch (const std::exception& e) {
      NODELET_WARN_THROTTLE(5.0, "visual_odometry: bad camera_info: %s", e.what());
      return;
    }
    if (!last_stamp_.isZero() && msg->header.stamp < last_stamp_) {
      NODELET_WARN("visual_odometry: time went backwards (bag loop?); resetting");
      vo_->reset();
      trajectory_cov_.reset();
    }
    const sigma::StereoFrame frame = sigma::fromMsg(*msg);
    const sigma::MotionEstimate m = vo_->process(frame);
    const ros::Time prev_stamp = last_stamp_;
    if (m.status == sigma::MotionEstimate::Status::kNoPrevious) {
      last_stamp_ = msg->header.stamp;
      publish(msg, nullptr, 0);
      return;
    }
    if (!m.ok()) {
      NODELET_WARN_THROTTLE(2.0, "visual_odometry: no motion estimate at %.3f (%s): %s",
                            msg->header.stamp.toSec(), sigma::statusName(m.status),
                            m.message.c_str());
      if (static_cast<int>(frame.features.size()) >= vo_->params().min_matches)
        last_stamp_ = msg->header.stamp;
      return;
    }
    trajectory_cov_.add(m.delta, m.covariance);
    last_stamp_ = msg->header.stamp;
    publish(msg, &m, (msg->header.stamp - prev_stamp).toSec());
  }

  void publish(const StereoFeaturesConstPtr& msg, const sigma::MotionEstimate* m, double dt) {
    const Eigen::Isometry3d& T = vo_->pose();
    nav_msgs::Odometry odom;
    odom.header.stamp = msg->header.stamp;
    odom.header.frame_id = odom_frame_;
    odom.child_frame_id = child_frame_.empty() ? msg->header.frame_id : child_frame_;
    const Eigen::Quaterniond q(T.linear());
    odom.pose.pose.position.x = T.translation().x();
    odom.pose.pose.position.y = T.translation().y();
    odom.pose.pose.position.z = T.translation().z();
    odom.pose.pose.orientation.x = q.x();
    odom.pose.pose.orientation.y = q.y();
    odom.pose.pose.orientation.z = q.z();
    odom.pose.pose.orientation.w = q.w();
    const sigma::Matrix6d pc = trajectory_cov_.inParent(T);
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) odom.pose.covariance[6 * r + c] = pc(r, c);
    if (m && dt > 0) {
      const Eigen::AngleAxisd aa(m->delta.linear());
      const Eigen::Vector3d w = aa.axis() * aa.angle() / dt, v = m->delta.translation() / dt;
      odom.twist.twist.linear.x = v.x();
      odom.twist.twist.linear.y = v.y();
      odom.twist.twist.linear.z = v.z();
      odom.twist.twist.angular.x = w.x();
      odom.twist.twist.angular.y = w.y();
      odom.twist.twist.angular.z = w.z();
      const sigma::Matrix6d tc = sigma::xyzFirst(m->covariance) / (dt * dt);
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) odom.twist.covariance[6 * r + c] = tc(r, c);
    }
    odom_pub_.publish(odom);
    if (publish_tf_) {
      geometry_msgs::TransformStamped t;
      t.header = odom.header;
      t.child_frame_id = odom.child_frame_id;
      t.transform.translation.x = T.translation().x();
      t.transform.translation.y = T.translation().y();
      t.transform.translation.z = T.translation().z();
      t.transform.rotation = odom.pose.pose.orientation;
      tf_.sendTransform(t);
    }
  }

  std::mutex mutex_;
  std::unique_ptr<sigma::VisualOdometry> vo_;
  sigma::TrajectoryCovariance trajectory_cov_;
  sensor_msgs::CameraInfoConstPtr left_info_, right_info_;
  ros::Subscriber left_info_sub_, right_info_sub_, features_sub_;
  ros::Publisher odom_pub_;
  tf2_ros::TransformBroadcaster tf_;
  std::string odom_frame_, child_frame_;
  bool publish_tf_ = false;
  ros::Time last_stamp_;
};

}  // namespace sigma_robot

PLUGINLIB_EXPORT_CLASS(sigma_robot::VisualOdometryNodelet, nodelet::Nodelet)
