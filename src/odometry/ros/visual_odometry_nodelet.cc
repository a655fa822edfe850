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
//             When VO fails or is weak the wheel odometry (tf ~wheel_odom_frame ->
//             ~base_frame at the frame's stamp) bridges the gap, and the two are fused when
//             both exist (odometry/motion_source.h); a short gap is then closed by matching
//             the last good keyframe. Nothing is published for a frame with no motion at all
//             (VO failed and no wheel odometry: the behaviour of a robot without wheels).
//             tf ~odom_frame -> ~child_frame when ~publish_tf.
//             vo/status (diagnostic_msgs/DiagnosticArray, one per frame, header = the frame's):
//             status[0].message = the source of the motion ("visual", "fused", "wheel",
//             "none", "first"); values: source, vo_status, matches, inliers, note, and the
//             frame counts per source so far.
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
//   ~max_gap_frames (30)
//   wheel odometry (read once): ~use_wheel_odometry (true) ~wheel_odom_frame (odom)
//   ~base_frame (base_link) ~fuse_wheel_odometry (true) ~wheel_gate_chi2 (35: VO disagreeing
//   more is rejected, 0 = off) ~vo_covariance_scale (1) ~odom_alpha1 (0.2) ~odom_alpha2 (0.05)
//   ~odom_alpha3 (0.2) ~odom_alpha4 (0.01) ~odom_min_rot_sigma (0.002 rad)
//   ~odom_min_trans_sigma (0.002 m) ~wheel_wait (0.05 s: tf wait per frame)
#include <memory>
#include <mutex>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <dynamic_reconfigure/server.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sigma_robot/StereoFeatures.h>
#include <sigma_robot/VisualOdometryConfig.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include "common/ros/conversions.h"
#include "common/ros/reconfigure_bounds.h"
#include "features/ros/stereo_info_geometry.h"
#include "odometry/ros/vo_odom_msgs.h"
#include "odometry/vo_front_end.h"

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
    sigma::MotionSourceParams sp;
    pnh.param("use_wheel_odometry", sp.use_wheel, true);
    pnh.param("fuse_wheel_odometry", sp.fuse, true);
    pnh.param("wheel_gate_chi2", sp.gate_chi2, sp.gate_chi2);
    pnh.param("vo_covariance_scale", sp.vo_covariance_scale, sp.vo_covariance_scale);
    pnh.param("odom_alpha1", sp.wheel.alpha1, sp.wheel.alpha1);
    pnh.param("odom_alpha2", sp.wheel.alpha2, sp.wheel.alpha2);
    pnh.param("odom_alpha3", sp.wheel.alpha3, sp.wheel.alpha3);
    pnh.param("odom_alpha4", sp.wheel.alpha4, sp.wheel.alpha4);
    pnh.param("odom_min_rot_sigma", sp.wheel.min_rot_sigma, sp.wheel.min_rot_sigma);
    pnh.param("odom_min_trans_sigma", sp.wheel.min_trans_sigma, sp.wheel.min_trans_sigma);
    pnh.param<std::string>("wheel_odom_frame", wheel_odom_frame_, "odom");
    pnh.param<std::string>("base_frame", base_frame_, "base_link");
    pnh.param("wheel_wait", wheel_wait_, 0.05);
    if (sp.use_wheel) tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_);
    vo_ = std::make_unique<sigma::VoFrontEnd>(sigma::StereoCamera(), sigma::VisualOdometryParams(), sp);
    // VO parameters -> dynamic_reconfigure server (it reads the ~params as initial values and
    // calls configure() once now).
    for (const auto& w : sigma::outOfRangeParams<VisualOdometryConfig>(pnh)) NODELET_WARN("visual_odometry: %s", w.c_str());
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<VisualOdometryConfig>>(
        reconfigure_mutex_, pnh);
    reconfigure_->setCallback([this](VisualOdometryConfig& c, uint32_t) { configure(c); });

    odom_pub_ = nh.advertise<nav_msgs::Odometry>("vo/odom", 20);
    status_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("vo/status", 20);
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
    p.max_gap_frames = c.max_gap_frames;
    std::lock_guard<std::mutex> lock(mutex_);
    vo_->visualOdometry().setParams(p);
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
        vo_->visualOdometry().setCamera(g.camera);
        vo_->visualOdometry().setRectification(g.R1);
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
    }
    sigma::StereoFrame frame = sigma::fromMsg(*msg);
    Eigen::Isometry3d odom_base, base_cam;
    const bool wheel = vo_->motionSource().params().use_wheel &&
                       lookup(wheel_odom_frame_, base_frame_, msg->header.stamp, &odom_base) &&
                       lookup(base_frame_, msg->header.frame_id, msg->header.stamp, &base_cam);
    const sigma::VoFrameResult r = vo_->process(frame, wheel ? &odom_base : nullptr,
                                                wheel ? base_cam : Eigen::Isometry3d::Identity());
    last_stamp_ = msg->header.stamp;
    if (!r.vo.ok() && r.vo.status != sigma::MotionEstimate::Status::kNoPrevious)
      NODELET_WARN_THROTTLE(2.0, "visual_odometry: no VO motion at %.3f (%s): %s; %s",
                            msg->header.stamp.toSec(), sigma::statusName(r.vo.status),
                            r.vo.message.c_str(),
                            r.motion.ok() ? ("bridged by " + r.motion.motion.source).c_str()
                                          : "motion lost (no wheel odometry)");
    no_wheel_frames_ = wheel ? 0 : no_wheel_frames_ + 1;
    if (no_wheel_frames_ == 15 && vo_->motionSource().params().use_wheel)
      NODELET_WARN("visual_odometry: no wheel odometry (tf %s -> %s at the frames' stamps) for "
                   "15 frames: VO alone, VO failures leave gaps in vo/odom (vo/status: none)",
                   wheel_odom_frame_.c_str(), base_frame_.c_str());
    publishStatus(msg->header.stamp, r);
    if (r.sample.published) publish(msg, r.sample);
  }

  bool lookup(const std::string& target, const std::string& source, const ros::Time& t,
              Eigen::Isometry3d* T) {
    try {
      *T = tf2::transformToEigen(tf_buffer_.lookupTransform(target, source, t, ros::Duration(wheel_wait_)));
      return true;
    } catch (const tf2::TransformException& e) {
      NODELET_DEBUG_THROTTLE(5.0, "visual_odometry: no tf %s -> %s at %.3f: %s", target.c_str(),
                             source.c_str(), t.toSec(), e.what());
      return false;
    }
  }

  void publishStatus(const ros::Time& stamp, const sigma::VoFrameResult& r) {
    diagnostic_msgs::DiagnosticArray a;
    a.header.stamp = stamp;
    diagnostic_msgs::DiagnosticStatus st;
    st.name = "visual_odometry";
    st.hardware_id = "vo";
    st.level = r.motion.source == sigma::MotionSourceKind::kNone ? diagnostic_msgs::DiagnosticStatus::ERROR
               : r.motion.source == sigma::MotionSourceKind::kWheel ? diagnostic_msgs::DiagnosticStatus::WARN
                                                                   : diagnostic_msgs::DiagnosticStatus::OK;
    st.message = r.motion.motion.source;
    auto kv = [&](const std::string& k, const std::string& v) {
      diagnostic_msgs::KeyValue x;
      x.key = k;
      x.value = v;
      st.values.push_back(x);
    };
    kv("source", r.motion.motion.source);
    kv("vo_status", sigma::statusName(r.vo.status));
    kv("matches", std::to_string(r.vo.matches));
    kv("inliers", std::to_string(r.vo.inliers));
    kv("note", r.motion.note);
    for (const auto& [k, v] : vo_->motionSource().counts()) kv("frames_" + k, std::to_string(v));
    a.status.push_back(st);
    status_pub_.publish(a);
  }

  void publish(const StereoFeaturesConstPtr& msg, const sigma::VoSample& v) {
    const Eigen::Isometry3d& T = v.pose;
    nav_msgs::Odometry odom = sigma::voOdomMsg(
        v, odom_frame_, child_frame_.empty() ? msg->header.frame_id : child_frame_);
    odom.header.stamp = msg->header.stamp;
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
  std::unique_ptr<sigma::VoFrontEnd> vo_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<VisualOdometryConfig>> reconfigure_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::string wheel_odom_frame_, base_frame_;
  double wheel_wait_ = 0.05;
  int no_wheel_frames_ = 0;
  ros::Publisher status_pub_;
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
