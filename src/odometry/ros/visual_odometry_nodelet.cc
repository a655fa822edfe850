// visual_odometry nodelet (sigma_robot/VisualOdometryNodelet): thin bridge between
// stereo/features and sigma::VisualOdometry.
//
// Subscribes  stereo/features (sigma_robot/StereoFeatures), stereo/left/camera_info and
//             stereo/right/camera_info (rectified or raw pair, features/ros/stereo_info_geometry.h:
//             the features' pixels are in P's rectified geometry; for a raw pair their points
//             are in the raw left optical frame, VO projects R1 P and publishes the motion
//             conjugated back into the raw frame, T_raw = R1^T T_rect R1)
// Publishes   vo/odom (nav_msgs/Odometry): header.frame_id = ~odom_frame, the left optical
//             frame of the first frame; child_frame_id = ~child_frame (default: the features'
//             frame, i.e. the left camera optical frame now). pose = accumulated camera pose
//             with its first-order covariance (x, y, z, rx, ry, rz, parent axes); twist =
//             frame-to-frame motion / dt in the child frame with its covariance.
//             Nothing is published for a frame whose motion could not be estimated (black,
//             blurred, too few inliers): a throttled warning gives the reason.
//             tf ~odom_frame -> ~child_frame when ~publish_tf.
// Parameters (private, docs/odometry.md):
//   ~odom_frame (vo_odom) ~child_frame ("") ~publish_tf (false)   read once
//   ~rectified ("auto")  as sift_stereo's: "auto" decides from camera_info, "true" = the images
//                        were rectified (P only, R ignored), "false" = raw (K, D, R, P); read once
//   live-tunable (dynamic_reconfigure cfg/VisualOdometry.cfg, defaults of
//   sigma::VisualOdometryParams; applied between two frames, the ~params are the initial values):
//   ~match_ratio (0.8) ~max_descriptor_distance (0 = off) ~mutual (true) ~max_depth (0 = off)
//   ~essential_init (true) ~ransac_threshold_px (1.0) ~ransac_iterations (300)
//   ~ransac_confidence (0.999) ~seed (0) ~pixel_sigma (0.5) ~huber_sigmas (3.0)
//   ~max_iterations (30) ~use_right_image (true) ~symmetric (true) ~scale_covariance (true)
//   ~inlier_px (2.0) ~min_matches (12) ~min_inliers (10) ~frame_rate (15 Hz)
//   ~max_speed (15 m/s) ~max_angular_speed (9 rad/s) ~max_translation (0 = max_speed * dt)
//   ~max_rotation (0 = max_angular_speed * dt): platform values in params/visual_odometry.yaml
#include <memory>
#include <mutex>

#include <geometry_msgs/TransformStamped.h>
#include <dynamic_reconfigure/server.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sigma_robot/StereoFeatures.h>
#include <sigma_robot/VisualOdometryConfig.h>
#include <tf2_ros/transform_broadcaster.h>

#include "common/ros/conversions.h"
#include "common/ros/reconfigure_bounds.h"
#include "features/ros/stereo_info_geometry.h"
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
    std::string mode_error;
    mode_ = sigma::rectifiedModeParam(pnh, &mode_error);
    if (!mode_error.empty()) NODELET_ERROR("visual_odometry: %s", mode_error.c_str());
    vo_ = std::make_unique<sigma::VisualOdometry>(sigma::StereoCamera());
    // VO parameters -> dynamic_reconfigure server (it reads the ~params as initial values and
    // calls configure() once now).
    for (const auto& w : sigma::outOfRangeParams<VisualOdometryConfig>(pnh)) NODELET_WARN("visual_odometry: %s", w.c_str());
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<VisualOdometryConfig>>(
        reconfigure_mutex_, pnh);
    reconfigure_->setCallback([this](VisualOdometryConfig& c, uint32_t) { configure(c); });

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
  // Applied under mutex_, i.e. between two frames (onFeatures holds it for a whole frame).
  void configure(const VisualOdometryConfig& c) {
    sigma::VisualOdometryParams p;
    p.match_ratio = static_cast<float>(c.match_ratio);
    p.max_descriptor_distance = static_cast<float>(c.max_descriptor_distance);
    p.mutual = c.mutual;
    p.max_depth = c.max_depth;
    p.essential_init = c.essential_init;
    p.essential.threshold_px = c.ransac_threshold_px;
    p.essential.max_iterations = c.ransac_iterations;
    p.essential.confidence = c.ransac_confidence;
    p.essential.seed = static_cast<unsigned>(c.seed);
    p.refiner.pixel_sigma = c.pixel_sigma;
    p.refiner.huber_sigmas = c.huber_sigmas;
    p.refiner.max_iterations = c.max_iterations;
    p.refiner.use_right_image = c.use_right_image;
    p.refiner.symmetric = c.symmetric;
    p.refiner.scale_covariance = c.scale_covariance;
    p.inlier_px = c.inlier_px;
    p.min_matches = c.min_matches;
    p.min_inliers = c.min_inliers;
    p.frame_rate = c.frame_rate;
    p.max_speed = c.max_speed;
    p.max_angular_speed = c.max_angular_speed;
    p.max_translation = c.max_translation;
    p.max_rotation = c.max_rotation;
    std::lock_guard<std::mutex> lock(mutex_);
    vo_->setParams(p);
    NODELET_DEBUG("visual_odometry: parameters updated (min_matches %d, min_inliers %d)",
                  p.min_matches, p.min_inliers);
  }

  void onFeatures(const StereoFeaturesConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!left_info_ || !right_info_) {
      NODELET_WARN_THROTTLE(5.0, "visual_odometry: no camera_info yet on %s / %s; skipping "
                            "features", left_info_sub_.getTopic().c_str(),
                            right_info_sub_.getTopic().c_str());
      return;
    }
    if (!info_ok_ || !sigma::sameCalibration(*left_info_, built_left_) ||
        !sigma::sameCalibration(*right_info_, built_right_)) {
      built_left_ = *left_info_;
      built_right_ = *right_info_;
      try {
        const sigma::StereoInfoGeometry g =
            sigma::stereoGeometryFromInfo(*left_info_, *right_info_, mode_);
        vo_->setCamera(g.camera);
        vo_->setRectification(g.R1);
        info_ok_ = true;
        info_error_.clear();
        NODELET_INFO("visual_odometry: %s camera: fx %.2f, baseline %.4f m%s",
                     g.rectified ? "rectified" : "raw", g.camera.fx, g.camera.baseline,
                     g.rectified ? "" : "; motion in the raw left optical frame");
      } catch (const std::exception& e) {
        info_ok_ = false;
        info_error_ = e.what();
      }
    }
    if (!info_ok_) {
      NODELET_WARN_THROTTLE(5.0, "visual_odometry: unusable camera_info on %s / %s: %s",
                            left_info_sub_.getTopic().c_str(), right_info_sub_.getTopic().c_str(),
                            info_error_.c_str());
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

  std::mutex mutex_;  // guards vo_ (frames and parameter updates), the camera_info and stamps
  std::unique_ptr<sigma::VisualOdometry> vo_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<VisualOdometryConfig>> reconfigure_;
  sigma::TrajectoryCovariance trajectory_cov_;
  sensor_msgs::CameraInfoConstPtr left_info_, right_info_;
  sensor_msgs::CameraInfo built_left_, built_right_;  // the camera of vo_ is built from these
  bool info_ok_ = false;
  std::string info_error_;
  sigma::RectifiedMode mode_ = sigma::RectifiedMode::kAuto;
  ros::Subscriber left_info_sub_, right_info_sub_, features_sub_;
  ros::Publisher odom_pub_;
  tf2_ros::TransformBroadcaster tf_;
  std::string odom_frame_, child_frame_;
  bool publish_tf_ = false;
  ros::Time last_stamp_;
};

}  // namespace sigma_robot

PLUGINLIB_EXPORT_CLASS(sigma_robot::VisualOdometryNodelet, nodelet::Nodelet)
