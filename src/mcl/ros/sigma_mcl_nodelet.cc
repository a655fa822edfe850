// sigma_mcl nodelet (sigma_robot/SigmaMclNodelet): thin bridge between ROS and sigma::mcl::SigmaMcl
// with amcl's interface (docs/mcl.md).
//
// Subscribes  stereo/features (sigma_robot/StereoFeatures, left camera optical frame)
//             vo/odom (nav_msgs/Odometry from visual_odometry: pose = accumulated camera pose,
//                      twist covariance = the frame-to-frame covariance / dt^2)
//             initialpose (geometry_msgs/PoseWithCovarianceStamped, base_frame pose; another
//                      frame is transformed into ~global_frame_id through tf, or rejected)
//             tf odom_frame -> base_frame (wheel odometry: fallback motion when VO fails, and
//                      the map -> odom correction) and base_frame -> the features' frame.
// Publishes   tf ~global_frame_id -> ~odom_frame_id, post-dated by ~transform_tolerance
//                   (unless ~tf_broadcast is false)
//             amcl_pose and ~pose (geometry_msgs/PoseWithCovarianceStamped, base_frame in the
//                   map; covariance of the particle cluster; amcl_pose is remappable)
//             map, map_metadata (nav_msgs/OccupancyGrid, MapMetaData, latched: the map
//                   directory's grid.yaml, as map_server would; mcl/ros/map_publisher.h)
//             particlecloud (geometry_msgs/PoseArray, base_frame poses)
//             ~landmarks (sensor_msgs/PointCloud2, latched: the map's landmark positions)
// Services    global_localization (std_srvs/Empty): the next frame re-seeds all particles from
//                   the dual proposal
//             request_nomotion_update (std_srvs/Empty): the next frame updates the filter
//                   even if the robot did not move ~update_min_d / ~update_min_a
//             ~localize_once (sigma_robot/LocalizeOnce): adaptive-RANSAC pose of the camera
//                   from the last frame alone, with its support
// Parameters  ~map_dir (required) ~particles (500) ~mixing_ratio (0.8) ~seed (0)
//             ~update_min_d (0.0 m) ~update_min_a (0.0 rad): filter updates wait until the
//                   camera moved this far (0 = every frame)
//             Pairing, motion (vo/odom, else wheels, else none), accumulation and gating live
//             in sigma::FilterFrontEnd (odometry/filter_front_end.h), driven the same way by
//             mcl_offline. ~dropped_frames (std_msgs/UInt32, latched): frames missing from
//             stereo/features by the frame period (each loss also a warning).
//             ~global_frame_id (map) ~odom_frame_id (odom) ~base_frame_id (base_link)
//             ~transform_tolerance (0.1 s) ~vo_timeout (0.5 s: features without a vo/odom of
//                   the same stamp by then use wheel odometry) ~dual_candidates (100)
//             ~ratio (0.8) ~outlier_d2 (12) ~min_trans_sigma (0.004) ~min_rot_sigma (0.004)
//             ~lost_inlier_ratio (0.5) ~lost_frames (10) ~lost_track_max_inliers (1)
//             ~lost_min_offfloor_inliers (6) ~floor_band (0.15 m)
//             ~init_min_inliers (10) ~weight_min_inliers (2)
//             ~weight_support_radius (0.5 m)
//             ~weight_support_floor (0.01) ~odom_alpha1..4 (0.2)
//             ~kd_checks (16: leaves visited per query in the map's kd-trees)
//             ~threads (0 = all cores: map search, candidate fits, particle weights)
//             ~min_particles ~max_particles (0 = ~particles: KLD-sampling bounds, as amcl)
//             ~initial_pose_x ~initial_pose_y ~initial_pose_a (NaN: global localization)
//             ~initial_cov_xx (0.25) ~initial_cov_yy (0.25) ~initial_cov_aa (0.07), as amcl
//             ~initial_pose_grace (10 updates without lost-track re-seeding after an initial
//                   pose) ~tf_broadcast (true); live: cfg/SigmaMcl.cfg (dynamic_reconfigure)
#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <memory>
#include <mutex>

#include <dynamic_reconfigure/server.h>
#include <nav_msgs/MapMetaData.h>
#include <sigma_robot/SigmaMclConfig.h>

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <sigma_robot/LocalizeOnce.h>
#include <sigma_robot/StereoFeatures.h>
#include <std_msgs/UInt32.h>
#include <std_srvs/Empty.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include "common/ros/conversions.h"
#include "common/ros/reconfigure_bounds.h"
#include "mcl/ros/map_publisher.h"
#include "mcl/ros/mcl_ros_params.h"
#include "mcl/sigma_mcl.h"
#include "odometry/filter_front_end.h"
#include "odometry/ros/vo_odom_msgs.h"

namespace sigma_robot {

namespace mcl = sigma::mcl;

namespace {
geometry_msgs::Pose toPose(const Eigen::Isometry3d& T) { return tf2::toMsg(T); }
}  // namespace

class SigmaMclNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string map_dir;
    pnh.param<std::string>("map_dir", map_dir, "");
    pnh.param<std::string>("global_frame_id", global_frame_, "map");
    pnh.param<std::string>("odom_frame_id", odom_frame_, "odom");
    pnh.param<std::string>("base_frame_id", base_frame_, "base_link");
    pnh.param("transform_tolerance", transform_tolerance_, 0.1);
    pnh.param("update_min_d", update_min_d_, 0.0);
    pnh.param("update_min_a", update_min_a_, 0.0);
    pnh.param("vo_timeout", vo_timeout_, 0.5);
    mcl::MclParams params = sigma::mclParamsFromRos(pnh);
    // Start-up values outside cfg/SigmaMcl.cfg's ranges: warned about and clamped, as the
    // dynamic_reconfigure server does with them.
    for (const auto& w : sigma::outOfRangeParams<SigmaMclConfig>(pnh)) NODELET_WARN("sigma_mcl: %s", w.c_str());
    params.mixing_ratio = std::min(1.0, std::max(0.0, params.mixing_ratio));
    params.min_particles = std::max(0, params.min_particles);
    params.max_particles = std::max(0, params.max_particles);
    sigma::FilterFrontEndParams fp;
    fp.vo_wait = vo_timeout_;
    fp.update_min_d = update_min_d_;
    fp.update_min_a = update_min_a_;
    fp.source.wheel.alpha1 = params.motion.alpha1;  // amcl's odom_alpha1..4 for the fallback
    fp.source.wheel.alpha2 = params.motion.alpha2;
    fp.source.wheel.alpha3 = params.motion.alpha3;
    fp.source.wheel.alpha4 = params.motion.alpha4;
    front_.setParams(fp);
    sigma::DescriptorIndexParams index;
    pnh.param("kd_checks", index.checks, 16);
    try {
      map_ = mcl::LandmarkMap::load(map_dir, index);
    } catch (const std::exception& e) {
      NODELET_FATAL("sigma_mcl: %s", e.what());
      throw;
    }
    try {
      mcl_ = std::make_unique<mcl::SigmaMcl>(map_, params);
    } catch (const std::exception& e) {
      NODELET_FATAL("sigma_mcl: %s", e.what());
      throw;
    }
    NODELET_INFO("sigma_mcl: %zu landmarks from %s, %d particles, mixing ratio %.2f",
                 map_->size(), map_->source().c_str(), params.particles, params.mixing_ratio);
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
    pnh.param("tf_broadcast", tf_broadcast_, true);
    pose_pub_ = pnh.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", 5, true);
    amcl_pose_pub_ = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("amcl_pose", 5, true);
    publishGrid(map_dir, nh);
    initialPoseFromParams(pnh);
    nomotion_srv_ = nh.advertiseService("request_nomotion_update",
                                        &SigmaMclNodelet::onNoMotionUpdate, this);
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<SigmaMclConfig>>(reconfigure_mutex_, pnh);
    reconfigure_->setCallback([this](SigmaMclConfig& c, uint32_t) { onReconfigure(c); });
    cloud_pub_ = nh.advertise<geometry_msgs::PoseArray>("particlecloud", 2, true);
    landmarks_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("landmarks", 1, true);
    dropped_pub_ = pnh.advertise<std_msgs::UInt32>("dropped_frames", 1, true);
    publishDropped();  // 0 until a frame goes missing
    publishLandmarks();
    features_sub_ = nh.subscribe("stereo/features", 50, &SigmaMclNodelet::onFeatures, this);
    vo_sub_ = nh.subscribe("vo/odom", 20, &SigmaMclNodelet::onVo, this);
    init_sub_ = nh.subscribe("initialpose", 2, &SigmaMclNodelet::onInitialPose, this);
    global_srv_ = nh.advertiseService("global_localization", &SigmaMclNodelet::onGlobal, this);
    once_srv_ = pnh.advertiseService("localize_once", &SigmaMclNodelet::onLocalizeOnce, this);
    // Frames whose vo/odom never comes are processed with wheel odometry after vo_timeout.
    drain_timer_ = nh.createTimer(ros::Duration(0.1), [this](const ros::TimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex_);
      drain(ros::Time::now().toSec());
    });
  }

 private:
  void onFeatures(const StereoFeaturesConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time stamp = msg->header.stamp;
    const std::string& cam_frame = msg->header.frame_id;
    std::string err;
    Eigen::Isometry3d T_base_cam;
    if (!lookup(base_frame_, cam_frame, stamp, &T_base_cam, &err)) {
      NODELET_ERROR_THROTTLE(5.0, "sigma_mcl: stereo/features are in frame '%s' but there is no "
                             "tf %s -> %s (%s); expected the left camera optical frame",
                             cam_frame.c_str(), base_frame_.c_str(), cam_frame.c_str(), err.c_str());
      return;
    }
    Eigen::Isometry3d T_odom_base;
    const bool have_odom = lookup(odom_frame_, base_frame_, stamp, &T_odom_base, nullptr);
    sigma::StereoFrame frame = sigma::fromMsg(*msg);
    frame.stamp = stamp.toSec();
    if (!front_.addFrame(frame, have_odom ? &T_odom_base : nullptr, T_base_cam)) {
      NODELET_WARN("sigma_mcl: stereo/features stamp %.3f not after the previous one; dropped",
                   stamp.toSec());
      publishDropped();
      return;
    }
    base_cams_[frame.stamp] = {stamp, {cam_frame, T_base_cam}};
    drain(stamp.toSec());
  }

  void onVo(const nav_msgs::OdometryConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    front_.addVo(sigma::voSampleFromMsg(*msg));
    drain(msg->header.stamp.toSec());
  }

  // Processes the frames FilterFrontEnd releases: with their vo/odom, or older than vo_timeout.
  void drain(double now) {
    front_.setAlwaysUpdate(!mcl_->initialized());
    for (sigma::FilterStep& s : front_.poll(now)) {
      if (s.dropped_before > 0) {
        NODELET_WARN("sigma_mcl: %d stereo/features frames missing before t=%.3f (%d of %d so "
                     "far): the pipeline cannot keep up at this rate", s.dropped_before,
                     s.frame.stamp, front_.droppedFrames(),
                     front_.droppedFrames() + front_.framesIn());
        publishDropped();
      }
      process(s);
      front_.setAlwaysUpdate(!mcl_->initialized());
    }
  }

  void publishDropped() {
    std_msgs::UInt32 d;
    d.data = static_cast<uint32_t>(front_.droppedFrames());
    dropped_pub_.publish(d);
  }

  bool lookup(const std::string& target, const std::string& source, const ros::Time& t,
              Eigen::Isometry3d* T, std::string* err) {
    try {
      *T = tf2::transformToEigen(tf_buffer_->lookupTransform(target, source, t, ros::Duration(0.05)));
      return true;
    } catch (const tf2::TransformException& e) {
      if (err) *err = e.what();
      return false;
    }
  }

  void process(sigma::FilterStep& s) {
    const auto bc = base_cams_.find(s.frame.stamp);  // keyed by toSec(): exact
    if (bc == base_cams_.end()) return;
    const ros::Time stamp = bc->second.first;
    const std::string cam_frame = bc->second.second.first;
    T_base_cam_ = bc->second.second.second;
    have_base_cam_ = true;
    base_cams_.erase(base_cams_.begin(), std::next(bc));
    // Motion since the last update (FilterFrontEnd: vo/odom, else wheels, else unknown).
    mcl::MotionInput u = mcl::unknownMotion(mcl_->params().motion);
    if (s.motion.ok()) {
      u.source = s.motion.source == "wheel" ? mcl::MotionInput::Source::kWheel
                                            : mcl::MotionInput::Source::kVisual;
      u.delta = s.motion.delta;
      u.covariance = s.motion.covariance;
    }
    last_frame_ = s.frame;
    last_cam_frame_ = cam_frame;
    // amcl's rule (FilterFrontEnd: update_min_d / update_min_a), or a requested update.
    const bool force = force_update_;
    force_update_ = false;
    if (have_pending_initial_) applyInitialPose(stamp);
    if (mcl_->initialized() && !s.update && !force) {
      republishTf(stamp);
      return;
    }
    try {
      const auto rep = mcl_->update(last_frame_, u);
      if (rep.reseeded) NODELET_WARN("sigma_mcl: lost track (weight collapse), re-seeded from the dual proposal");
      if (rep.reseed_suppressed)
        NODELET_WARN_THROTTLE(2.0, "sigma_mcl: the observations disagree with the initial pose; "
                              "keeping it for %d more updates (~initial_pose_grace)",
                              mcl_->initialPoseGraceLeft());
      if (rep.initialized_now) NODELET_INFO("sigma_mcl: global localization from %d correspondences", rep.correspondences);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "sigma_mcl: stereo/features (frame '%s'): %s", cam_frame.c_str(), e.what());
      return;
    }
    if (!mcl_->initialized()) return;
    publishEstimate(stamp);
    publishTf(stamp, s.has_odom, s.odom_base);
  }

  void publishLandmarks() {
    sensor_msgs::PointCloud2 cloud;
    cloud.header.stamp = ros::Time::now();
    cloud.header.frame_id = global_frame_;
    sensor_msgs::PointCloud2Modifier mod(cloud);
    mod.setPointCloud2FieldsByString(1, "xyz");
    mod.resize(map_->size());
    sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
    for (const auto& l : map_->landmarks()) {
      *x = static_cast<float>(l.P.x());
      *y = static_cast<float>(l.P.y());
      *z = static_cast<float>(l.P.z());
      ++x, ++y, ++z;
    }
    landmarks_pub_.publish(cloud);
  }

  void publishEstimate(const ros::Time& stamp) {
    const Eigen::Isometry3d T_map_base = mcl_->meanPose() * T_base_cam_.inverse();
    geometry_msgs::PoseWithCovarianceStamped pose;
    pose.header.stamp = stamp;
    pose.header.frame_id = global_frame_;
    pose.pose.pose = toPose(T_map_base);
    const auto& C = mcl_->covariance();
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) pose.pose.covariance[6 * r + c] = C(r, c);
    pose_pub_.publish(pose);
    amcl_pose_pub_.publish(pose);
    geometry_msgs::PoseArray cloud;
    cloud.header = pose.header;
    for (const auto& p : mcl_->particles()) cloud.poses.push_back(toPose(p * T_base_cam_.inverse()));
    cloud_pub_.publish(cloud);
  }

  void publishTf(const ros::Time& stamp, bool have_odom, const Eigen::Isometry3d& T_odom_base) {
    if (!mcl_->initialized()) return;
    if (!have_odom) {
      NODELET_WARN_THROTTLE(10.0, "sigma_mcl: no tf %s -> %s; not publishing %s -> %s",
                            odom_frame_.c_str(), base_frame_.c_str(), global_frame_.c_str(),
                            odom_frame_.c_str());
      return;
    }
    T_map_odom_ = mcl_->meanPose() * T_base_cam_.inverse() * T_odom_base.inverse();
    have_map_odom_ = true;
    republishTf(stamp);
  }

  // The latest map -> odom (from the last filter update), stamped stamp + transform_tolerance.
  void republishTf(const ros::Time& stamp) {
    if (!have_map_odom_ || !tf_broadcast_) return;
    geometry_msgs::TransformStamped t = tf2::eigenToTransform(T_map_odom_);
    t.header.stamp = stamp + ros::Duration(transform_tolerance_);
    t.header.frame_id = global_frame_;
    t.child_frame_id = odom_frame_;
    tf_pub_.sendTransform(t);
  }

  void onInitialPose(const geometry_msgs::PoseWithCovarianceStampedConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    Eigen::Isometry3d T;
    tf2::fromMsg(msg->pose.pose, T);
    const std::string frame = msg->header.frame_id.empty() ? global_frame_ : msg->header.frame_id;
    if (frame != global_frame_) {
      Eigen::Isometry3d T_g_f;
      std::string err;
      if (!lookup(global_frame_, frame, msg->header.stamp, &T_g_f, &err) &&
          !lookup(global_frame_, frame, ros::Time(0), &T_g_f, &err)) {
        NODELET_ERROR("sigma_mcl: rejected initialpose in frame '%s': no tf %s -> %s (%s)",
                      frame.c_str(), global_frame_.c_str(), frame.c_str(), err.c_str());
        return;
      }
      T = T_g_f * T;
    }
    sigma::Matrix6d C;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) C(r, c) = msg->pose.covariance[6 * r + c];
    setInitialPose(T, C, "initialpose");
    if (have_base_cam_) applyInitialPose(msg->header.stamp);
  }

  // An initial base pose in the map: applied now if base_frame -> camera is known, else with
  // the first stereo/features (the filter works on the camera pose).
  void setInitialPose(const Eigen::Isometry3d& T_map_base, sigma::Matrix6d C, const char* from) {
    // amcl-style poses leave z, roll, pitch at 0 variance: give them 2 cm / 1 deg.
    const double floor[6] = {1e-4, 1e-4, 4e-4, 3e-4, 3e-4, 1e-4};
    for (int k = 0; k < 6; ++k) C(k, k) = std::max(C(k, k), floor[k]);
    pending_initial_ = T_map_base;
    pending_initial_cov_ = C;
    have_pending_initial_ = true;
    const Eigen::Vector3d x = T_map_base.linear().col(0);
    NODELET_INFO("sigma_mcl: initial pose from %s: x %.3f y %.3f yaw %.1f deg in %s (std %.2f m, "
                 "%.1f deg)%s; honoured for %d updates before lost-track re-seeding may override it",
                 from, T_map_base.translation().x(), T_map_base.translation().y(),
                 std::atan2(x.y(), x.x()) * 180 / M_PI, global_frame_.c_str(),
                 std::sqrt(std::max(C(0, 0), C(1, 1))), std::sqrt(C(5, 5)) * 180 / M_PI,
                 have_base_cam_ ? "" : ", applied with the first stereo/features",
                 mcl_->params().initial_pose_grace);
  }

  void applyInitialPose(const ros::Time& stamp) {
    have_pending_initial_ = false;
    mcl_->initializeAround(pending_initial_ * T_base_cam_, pending_initial_cov_);
    publishEstimate(stamp);
  }

  void initialPoseFromParams(ros::NodeHandle& pnh) {
    double x = NAN, y = NAN, a = 0, cxx = 0.25, cyy = 0.25, caa = 0.068;
    pnh.param("initial_pose_x", x, x);
    pnh.param("initial_pose_y", y, y);
    pnh.param("initial_pose_a", a, a);
    pnh.param("initial_cov_xx", cxx, cxx);
    pnh.param("initial_cov_yy", cyy, cyy);
    pnh.param("initial_cov_aa", caa, caa);
    if (!std::isfinite(x) || !std::isfinite(y)) return;  // global localization
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() << x, y, 0;
    T.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    sigma::Matrix6d C = sigma::Matrix6d::Zero();
    C(0, 0) = cxx;
    C(1, 1) = cyy;
    C(5, 5) = caa;
    setInitialPose(T, C, "~initial_pose_x/y/a");
  }

  void publishGrid(const std::string& map_dir, ros::NodeHandle& nh) {
    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    meta_pub_ = nh.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
    const std::string yaml = map_dir + "/grid.yaml";
    try {
      nav_msgs::OccupancyGrid g = sigma::loadOccupancyGridYaml(yaml, global_frame_);
      g.header.stamp = ros::Time::now();
      g.info.map_load_time = g.header.stamp;
      map_pub_.publish(g);
      meta_pub_.publish(g.info);
      NODELET_INFO("sigma_mcl: /map from %s: %ux%u cells of %.2f m", yaml.c_str(), g.info.width,
                   g.info.height, g.info.resolution);
    } catch (const std::exception& e) {
      NODELET_WARN("sigma_mcl: no occupancy grid on map (%s); localization uses landmarks.bin only",
                   e.what());
    }
  }

  bool onNoMotionUpdate(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    std::lock_guard<std::mutex> lock(mutex_);
    force_update_ = true;
    NODELET_INFO("sigma_mcl: no-motion update requested: the next frame updates the filter");
    return true;
  }

  void onReconfigure(const SigmaMclConfig& c) {
    std::lock_guard<std::mutex> lock(mutex_);
    mcl::MclParams p = mcl_->params();
    p.mixing_ratio = c.mixing_ratio;
    p.min_particles = c.min_particles;
    p.max_particles = c.max_particles;
    p.kld_err = c.kld_err;
    p.kld_z = c.kld_z;
    p.lost_inlier_ratio = c.lost_inlier_ratio;
    p.lost_frames = c.lost_frames;
    p.lost_track_max_inliers = c.lost_track_max_inliers;
    p.lost_min_offfloor_inliers = c.lost_min_offfloor_inliers;
    p.floor_band = c.floor_band;
    p.init_min_inliers = c.init_min_inliers;
    p.weight_min_inliers = c.weight_min_inliers;
    p.weight_support_radius = c.weight_support_radius;
    p.weight_support_floor = c.weight_support_floor;
    p.initial_pose_grace = c.initial_pose_grace;
    p.correspondences.ratio = static_cast<float>(c.ratio);
    p.observation.outlier_d2 = c.outlier_d2;
    p.motion.alpha1 = c.odom_alpha1;
    p.motion.alpha2 = c.odom_alpha2;
    p.motion.alpha3 = c.odom_alpha3;
    p.motion.alpha4 = c.odom_alpha4;
    try {
      mcl_->setParams(p);
    } catch (const std::exception& e) {
      NODELET_WARN("sigma_mcl: reconfigure rejected, keeping the old filter parameters: %s (min_particles "
                   "%d, max_particles %d, particles %d)", e.what(), p.min_particles, p.max_particles,
                   p.particles);
    }
    update_min_d_ = c.update_min_d;
    update_min_a_ = c.update_min_a;
    sigma::FilterFrontEndParams fp = front_.params();  // the gating lives in the front end
    fp.update_min_d = update_min_d_;
    fp.update_min_a = update_min_a_;
    front_.setParams(fp);
    NODELET_INFO("sigma_mcl: reconfigure: update gating %.3f m / %.3f rad, mixing ratio %.2f",
                 update_min_d_, update_min_a_, c.mixing_ratio);
    transform_tolerance_ = c.transform_tolerance;
    tf_broadcast_ = c.tf_broadcast;
  }

  bool onGlobal(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    std::lock_guard<std::mutex> lock(mutex_);
    mcl_->requestGlobalLocalization();
    NODELET_INFO("sigma_mcl: global localization requested: the next frame re-seeds the particles");
    return true;
  }

  bool onLocalizeOnce(LocalizeOnce::Request&, LocalizeOnce::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (last_cam_frame_.empty()) {
      res.success = false;
      res.message = "no stereo/features received yet";
      return true;
    }
    const auto r = mcl_->localizeOnce(last_frame_);
    res.success = r.success;
    res.message = r.message;
    res.support = r.support;
    res.pose.header.stamp = ros::Time(last_frame_.stamp);
    res.pose.header.frame_id = global_frame_;
    res.pose.pose.pose = toPose(r.pose);
    for (int i = 0; i < 36; ++i) res.pose.pose.covariance[i] = r.covariance(i / 6, i % 6);
    return true;
  }

  std::mutex mutex_;
  std::shared_ptr<const mcl::LandmarkMap> map_;
  std::unique_ptr<mcl::SigmaMcl> mcl_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  tf2_ros::TransformBroadcaster tf_pub_;
  ros::Publisher pose_pub_, amcl_pose_pub_, cloud_pub_, landmarks_pub_, map_pub_, meta_pub_,
      dropped_pub_;
  ros::Subscriber features_sub_, vo_sub_, init_sub_;
  ros::ServiceServer global_srv_, once_srv_, nomotion_srv_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<SigmaMclConfig>> reconfigure_;
  bool tf_broadcast_ = true, force_update_ = false, have_pending_initial_ = false;
  Eigen::Isometry3d pending_initial_ = Eigen::Isometry3d::Identity();
  sigma::Matrix6d pending_initial_cov_ = sigma::Matrix6d::Identity();
  ros::Timer drain_timer_;
  std::string global_frame_, odom_frame_, base_frame_, last_cam_frame_;
  double transform_tolerance_ = 0.1, update_min_d_ = 0, update_min_a_ = 0, vo_timeout_ = 0.5;
  sigma::FilterFrontEnd front_;
  std::map<double, std::pair<ros::Time, std::pair<std::string, Eigen::Isometry3d>>> base_cams_;
  bool have_base_cam_ = false;
  Eigen::Isometry3d T_base_cam_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_map_odom_ = Eigen::Isometry3d::Identity();
  bool have_map_odom_ = false;
  sigma::StereoFrame last_frame_;
};

}  // namespace sigma_robot

PLUGINLIB_EXPORT_CLASS(sigma_robot::SigmaMclNodelet, nodelet::Nodelet)
