// sigma_slam nodelet (sigma_robot/SigmaSlamNodelet): the ROS bridge of slam::SigmaSlam,
// with gmapping's interface.
//
// Subscribes  stereo/features (sigma_robot/StereoFeatures), vo/odom (nav_msgs/Odometry from the
//             visual_odometry nodelet: already bridged/fused with the wheels), tf odom ->
//             base_link (wheel odometry, the fallback when no vo/odom arrives for a frame);
//             pairing, motion and fallback live in sigma::FilterFrontEnd (odometry/
//             filter_front_end.h), which slam_offline drives the same way; and for the grid the stereo pair
//             stereo/left/image_raw + stereo/right/image_raw (exact stamps) + both camera_infos
//             (rectified or raw: raw images are rectified with the camera_info's K, D, R, P and
//             the grid points rotated into the raw left optical frame of tf; ~rectified as
//             sift_stereo's, features/ros/stereo_info_geometry.h).
// Publishes   tf map -> odom (post-dated by ~transform_tolerance, so that map -> odom ->
//             base_link gives the most likely particle's pose), map + map_metadata (latched),
//             ~landmarks (PointCloud2, most likely particle's map), ~particles (PoseArray of
//             base_link), ~trajectory (nav_msgs/Path, base_link), ~entropy (std_msgs/Float64),
//             ~dropped_frames (std_msgs/UInt32, latched: frames missing from stereo/features by
//             the frame period, cumulative; each loss is also a warning: never silent).
// Services    dynamic_map (nav_msgs/GetMap), ~save_map (sigma_robot/SaveMap) -> <~maps_root>/<name>/.
// Parameters  (defaults)  ~particles (500) ~proposal ("mixture"|"standard") ~seed (0)
//   ~map_frame (map) ~odom_frame (odom) ~base_frame (base_link) ~transform_tolerance (0.1 s)
//   ~maps_root ($ROS_HOME/maps, ~/.ros/maps without ROS_HOME; never the source tree)
//   ~map_name ("map") ~map_dir ("": if set, ~save_map without a name
//   writes exactly there, as launch/pipeline.launch sets it) ~vo_wait (0.5 s: a frame without vo/odom after this
//   uses wheel odometry) ~map_update_interval (5 s: grid/landmark publishing) ~dense_grid (true)
//   ~match_ratio (0.8) ~match_max_distance (300) ~global_subset (4) ~max_new_sigma (0.8 m)
//   ~min_observations_to_save (2) ~rectified ("auto"), ~delta (0.15 m: grid cell, gmapping's
//   name), ~linearUpdate (0 m) ~angularUpdate (0 rad) ~temporalUpdate (-1 s: off) (gmapping's
//   update gates, in FilterFrontEnd; 0 / 0 = every frame, the thesis), and every
//   cfg/SigmaSlam.cfg parameter (dynamic_reconfigure; planar on by default).
//   ~particles is fixed for a run (the filter is built with the first frame).
#include <algorithm>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include <cv_bridge/cv_bridge.h>
#include <dynamic_reconfigure/server.h>
#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <nav_msgs/GetMap.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Float64.h>
#include <std_msgs/UInt32.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <sigma_robot/SaveMap.h>
#include <sigma_robot/SigmaSlamConfig.h>
#include <sigma_robot/StereoFeatures.h>

#include "common/ros/conversions.h"
#include "common/ros/reconfigure_bounds.h"
#include "features/ros/stereo_info_geometry.h"
#include "odometry/filter_front_end.h"
#include "odometry/ros/vo_odom_msgs.h"
#include "slam/dense_mapper.h"
#include "slam/map_io.h"
#include "slam/ros/slam_messages.h"
#include "slam/sigma_slam.h"

namespace sigma_robot {

using sigma::slam::SigmaSlam;
using sigma::slam::SlamParams;

class SigmaSlamNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param("particles", params_.particles, 500);
    std::string proposal;
    pnh.param<std::string>("proposal", proposal, "mixture");
    if (proposal != "mixture" && proposal != "standard") {
      NODELET_ERROR("~proposal must be 'mixture' or 'standard', not '%s'; using mixture",
                    proposal.c_str());
      proposal = "mixture";
    }
    params_.mixture = proposal == "mixture";
    int seed;
    pnh.param("seed", seed, 0);
    params_.seed = static_cast<uint64_t>(seed);
    pnh.param<std::string>("map_frame", map_frame_, "map");
    pnh.param<std::string>("odom_frame", odom_frame_, "odom");
    pnh.param<std::string>("base_frame", base_frame_, "base_link");
    pnh.param("transform_tolerance", transform_tolerance_, 0.1);
    const char* ros_home = std::getenv("ROS_HOME");
    const char* home = std::getenv("HOME");
    const std::string default_root = ros_home && *ros_home ? std::string(ros_home) + "/maps"
                                     : std::string(home ? home : ".") + "/.ros/maps";
    pnh.param<std::string>("maps_root", maps_root_, default_root);
    pnh.param("delta", grid_delta_, 0.15);
    pnh.param<std::string>("map_name", map_name_, "map");
    pnh.param<std::string>("map_dir", map_dir_, "");  // set: ~save_map with no name writes here
    sigma::FilterFrontEndParams fp;
    pnh.param("vo_wait", fp.vo_wait, 0.5);
    // gmapping's update gates: the filter updates once the camera moved linearUpdate [m] or
    // turned angularUpdate [rad] since the last update, or temporalUpdate [s] passed (< 0 off);
    // 0 / 0: every frame (the thesis; the default). Gated frames re-publish map -> odom.
    double temporal = -1.0;
    pnh.param("linearUpdate", fp.update_min_d, 0.0);
    pnh.param("angularUpdate", fp.update_min_a, 0.0);
    pnh.param("temporalUpdate", temporal, -1.0);
    fp.update_period = std::max(0.0, temporal);
    front_.setParams(fp);
    pnh.param("map_update_interval", map_update_interval_, 5.0);
    pnh.param("dense_grid", dense_grid_, true);
    std::string mode_error;
    mode_ = sigma::rectifiedModeParam(pnh, &mode_error);
    if (!mode_error.empty()) NODELET_ERROR("sigma_slam: %s", mode_error.c_str());
    // Core parameters that are not live-tunable (defaults: SlamParams in slam/sigma_slam.h).
    double ratio = params_.association.ratio, max_dist = params_.association.max_distance;
    pnh.param("match_ratio", ratio, ratio);
    pnh.param("match_max_distance", max_dist, max_dist);
    params_.association.ratio = static_cast<float>(ratio);
    params_.association.max_distance = static_cast<float>(max_dist);
    pnh.param("global_subset", params_.global.subset, params_.global.subset);
    pnh.param("max_new_sigma", params_.max_new_sigma, params_.max_new_sigma);
    pnh.param("min_observations_to_save", params_.min_observations_to_save,
              params_.min_observations_to_save);

    tf_listener_.reset(new tf2_ros::TransformListener(tf_buffer_));
    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    meta_pub_ = nh.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
    landmarks_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("landmarks", 1, true);
    particles_pub_ = pnh.advertise<geometry_msgs::PoseArray>("particles", 1);
    traj_pub_ = pnh.advertise<nav_msgs::Path>("trajectory", 1, true);
    entropy_pub_ = pnh.advertise<std_msgs::Float64>("entropy", 10);
    dropped_pub_ = pnh.advertise<std_msgs::UInt32>("dropped_frames", 1, true);
    publishDropped();  // 0 until a frame goes missing
    features_sub_ = nh.subscribe("stereo/features", 50, &SigmaSlamNodelet::onFeatures, this);
    vo_sub_ = nh.subscribe("vo/odom", 50, &SigmaSlamNodelet::onVo, this);
    map_srv_ = nh.advertiseService("dynamic_map", &SigmaSlamNodelet::onGetMap, this);
    save_srv_ = pnh.advertiseService("save_map", &SigmaSlamNodelet::onSaveMap, this);
    if (dense_grid_) {
      left_sub_.subscribe(nh, "stereo/left/image_raw", 5);
      right_sub_.subscribe(nh, "stereo/right/image_raw", 5);
      sync_.reset(new message_filters::TimeSynchronizer<sensor_msgs::Image, sensor_msgs::Image>(
          left_sub_, right_sub_, 10));
      sync_->registerCallback(boost::bind(&SigmaSlamNodelet::onPair, this,
                                          boost::placeholders::_1, boost::placeholders::_2));
      info_sub_ = nh.subscribe("stereo/left/camera_info", 2, &SigmaSlamNodelet::onInfo, this);
      right_info_sub_ = nh.subscribe("stereo/right/camera_info", 2, &SigmaSlamNodelet::onRightInfo, this);
    }
    for (const auto& w : sigma::outOfRangeParams<SigmaSlamConfig>(pnh)) NODELET_WARN("sigma_slam: %s", w.c_str());
    reconf_.reset(new dynamic_reconfigure::Server<SigmaSlamConfig>(reconf_mutex_, pnh));
    reconf_->setCallback([this](SigmaSlamConfig& c, uint32_t) { onReconfigure(c); });
    timer_ = nh.createTimer(ros::Duration(0.05), [this](const ros::TimerEvent&) { drain(false); });
    map_timer_ = nh.createTimer(ros::Duration(std::max(0.1, map_update_interval_)),
                                [this](const ros::TimerEvent&) { publishMap(); });
    NODELET_INFO("sigma_slam: %d particles, %s proposal, seed %d", params_.particles,
                 proposal.c_str(), seed);
  }

 private:
  void onReconfigure(const SigmaSlamConfig& c) {
    std::lock_guard<std::mutex> lock(mutex_);
    params_.mixture = c.mixture;
    params_.old_age = c.old_age;
    params_.old_share_threshold = c.old_share_threshold;
    params_.max_mixing_ratio = c.max_mixing_ratio;
    params_.lost_inlier_share = c.lost_inlier_share;
    params_.max_innovation = c.max_innovation;
    params_.global.max_innovation = c.max_innovation;
    params_.motion_cov_scale = c.motion_cov_scale;
    params_.observation_cov_scale = c.observation_cov_scale;
    params_.resample_threshold = c.resample_threshold;
    params_.ekf_gate = c.ekf_gate;
    params_.global.candidates = c.global_candidates;
    params_.max_new_depth = c.max_new_depth;
    params_.prune_window = c.prune_window;
    params_.planar = c.planar;
    if (slam_) slam_->setParams(params_);
  }

  void onInfo(const sensor_msgs::CameraInfoConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    left_info_ = m;
  }
  void onRightInfo(const sensor_msgs::CameraInfoConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    right_info_ = m;
  }

  void onPair(const sensor_msgs::ImageConstPtr& l, const sensor_msgs::ImageConstPtr& r) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!left_info_ || !right_info_) {
      NODELET_WARN_THROTTLE(5, "sigma_slam: no camera_info on stereo/left|right/camera_info yet; "
                               "the grid waits for it");
      return;
    }
    try {
      pairs_[l->header.stamp] = {cv_bridge::toCvShare(l, "mono8")->image.clone(),
                                 cv_bridge::toCvShare(r, "mono8")->image.clone()};
    } catch (const std::exception& e) {
      NODELET_WARN_THROTTLE(5, "sigma_slam: stereo pair not usable for the grid: %s", e.what());
    }
    while (pairs_.size() > 10) pairs_.erase(pairs_.begin());
  }

  void onVo(const nav_msgs::OdometryConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    front_.addVo(sigma::voSampleFromMsg(*m));
    drainLocked();
  }

  void onFeatures(const StereoFeaturesConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time t = m->header.stamp;
    sigma::StereoFrame frame = sigma::fromMsg(*m);
    frame.stamp = t.toSec();
    Eigen::Isometry3d odom_base, base_cam = Eigen::Isometry3d::Identity();
    const bool has_odom = lookup(odom_frame_, base_frame_, t, &odom_base);
    if (has_odom && !lookup(base_frame_, m->header.frame_id, t, &base_cam)) base_cam = params_.base_to_cam;
    if (!front_.addFrame(frame, has_odom ? &odom_base : nullptr, base_cam)) {
      NODELET_WARN("sigma_slam: stereo/features stamp %.3f not after the previous one; dropped",
                   t.toSec());
      publishDropped();
      return;
    }
    frame_ids_[frame.stamp] = {t, m->header.frame_id};
    drainLocked();
  }

  void drain(bool) {
    std::lock_guard<std::mutex> lock(mutex_);
    drainLocked();
  }

  // Frames in order, each once its vo/odom arrived, or after ~vo_wait (FilterFrontEnd).
  void drainLocked() {
    for (sigma::FilterStep& s : front_.poll(ros::Time::now().toSec())) {
      if (s.dropped_before > 0) {
        NODELET_WARN("sigma_slam: %d stereo/features frames missing before t=%.3f (%d of %d so "
                     "far): the pipeline cannot keep up at this rate (replay slower, e.g. "
                     "rosbag play -r 0.5, or use slam_offline)", s.dropped_before,
                     s.frame.stamp, front_.droppedFrames(),
                     front_.droppedFrames() + front_.framesIn());
        publishDropped();
      }
      processFrame(s);
    }
  }

  void publishDropped() {
    std_msgs::UInt32 d;
    d.data = static_cast<uint32_t>(front_.droppedFrames());
    dropped_pub_.publish(d);
  }

  bool lookup(const std::string& target, const std::string& source, const ros::Time& t,
              Eigen::Isometry3d* T) {
    try {
      *T = tf2::transformToEigen(tf_buffer_.lookupTransform(target, source, t, ros::Duration(0.05)));
      return true;
    } catch (const tf2::TransformException& e) {
      NODELET_WARN_THROTTLE(5, "sigma_slam: no tf %s -> %s at %.3f: %s", target.c_str(),
                            source.c_str(), t.toSec(), e.what());
      return false;
    }
  }

  void processFrame(sigma::FilterStep& s) {
    const auto id = frame_ids_.find(s.frame.stamp);  // keyed by toSec(): exact
    if (id == frame_ids_.end()) return;
    const ros::Time t = id->second.first;
    const std::string frame_id = id->second.second;
    frame_ids_.erase(frame_ids_.begin(), std::next(id));
    const bool has_odom = s.has_odom;
    const Eigen::Isometry3d& odom_base = s.odom_base;
    Eigen::Isometry3d base_cam;
    if (!slam_) {
      if (!has_odom || !lookup(base_frame_, frame_id, t, &base_cam)) return;
      params_.base_to_cam = base_cam;
      cam_frame_ = frame_id;
      slam_.reset(new SigmaSlam(params_, odom_base * base_cam));  // map = odom at the start
    }
    if (!s.update) {  // gated: no filter update; the motion accumulates in the front end
      if (have_map_odom_) sendMapOdom(t);
      return;
    }
    const sigma::StereoFrame& frame = s.frame;
    // The motion comes ready from the front end (vo/odom, else wheels, else none).
    const sigma::slam::StepReport r = slam_->process(frame, s.motion, false, odom_base);
    if (r.features == 0) NODELET_WARN_THROTTLE(5, "sigma_slam: frames without features (t=%.3f)", t.toSec());
    const Eigen::Isometry3d best = slam_->bestPose();
    const Eigen::Isometry3d cam_to_base = params_.base_to_cam.inverse();
    if (dense_grid_) {
      auto p = pairs_.find(t);
      if (p != pairs_.end()) {
        if (!dense_) {
          try {
            geometry_ = sigma::stereoGeometryFromInfo(*left_info_, *right_info_, mode_);
            sigma::slam::DenseMapperParams dp;
            dp.grid.resolution = grid_delta_;
            dense_.reset(new sigma::slam::DenseMapper(geometry_.camera, params_.base_to_cam, dp));
            dense_->setRectification(geometry_.R1);
          } catch (const std::exception& e) {
            NODELET_ERROR_THROTTLE(10, "sigma_slam: unusable stereo camera_info on %s / %s: %s",
                                   info_sub_.getTopic().c_str(), right_info_sub_.getTopic().c_str(),
                                   e.what());
          }
        }
        if (dense_) {
          cv::Mat left_rect, right_rect;
          sigma::rectifiedImages(geometry_, p->second.first, p->second.second, &left_rect,
                                 &right_rect);
          dense_->addFrame(t.toSec(), left_rect, right_rect, best);
        }
      }
    }
    if (has_odom) {  // map -> odom such that map -> odom -> base_link = best * cam_to_base
      map_odom_ = best * cam_to_base * odom_base.inverse();
      have_map_odom_ = true;
      sendMapOdom(t);
    }
    particles_pub_.publish(sigma::slam::poseArray(slam_->particlePoses(), cam_to_base, map_frame_, t));
    std_msgs::Float64 e;
    e.data = slam_->poseEntropy();
    entropy_pub_.publish(e);
  }

  void sendMapOdom(const ros::Time& t) {
    geometry_msgs::TransformStamped ts = tf2::eigenToTransform(map_odom_);
    ts.header.stamp = t + ros::Duration(transform_tolerance_);
    ts.header.frame_id = map_frame_;
    ts.child_frame_id = odom_frame_;
    tf_broadcaster_.sendTransform(ts);
  }

  bool currentGrid(sigma::slam::OccupancyGrid* g) {
    if (!slam_) return false;
    if (dense_) *g = dense_->buildGrid(slam_->bestTrajectory());
    else *g = sigma::slam::OccupancyGrid(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1), {});
    return true;
  }

  void publishMap() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!slam_) return;
    const ros::Time now = ros::Time::now();
    sigma::slam::OccupancyGrid g;
    currentGrid(&g);
    const nav_msgs::OccupancyGrid msg = sigma::slam::gridMsg(g, map_frame_, now);
    map_pub_.publish(msg);
    meta_pub_.publish(msg.info);
    landmarks_pub_.publish(sigma::slam::landmarkCloud(slam_->bestMap(), map_frame_, now));
    traj_pub_.publish(sigma::slam::pathMsg(slam_->bestTrajectory(), params_.base_to_cam.inverse(),
                                           map_frame_));
  }

  bool onGetMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    sigma::slam::OccupancyGrid g;
    if (!currentGrid(&g)) return false;
    res.map = sigma::slam::gridMsg(g, map_frame_, ros::Time::now());
    return true;
  }

  bool onSaveMap(SaveMap::Request& req, SaveMap::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string name = req.name.empty() ? map_name_ : req.name;
    res.path = maps_root_ + "/" + name;
    if (req.name.empty() && !map_dir_.empty()) res.path = map_dir_;
    res.path = std::filesystem::absolute(res.path).lexically_normal().string();
    if (name.find('/') != std::string::npos || name == "." || name == "..") {
      res.success = false;
      res.message = "map name '" + name + "' must be a plain directory name";
      return true;
    }
    if (!slam_) {
      res.success = false;
      res.message = "nothing to save yet: no stereo/features processed";
      return true;
    }
    try {
      const auto traj = slam_->bestTrajectory();
      const auto lms = slam_->bestMap();
      sigma::slam::OccupancyGrid g;
      currentGrid(&g);
      sigma::slam::saveMapDirectory(res.path, lms, g, traj, [&](const std::string& p) {
        if (dense_) dense_->writeOctomap(traj, p);
      });
      res.success = true;
      res.message = "wrote " + std::to_string(lms.size()) + " landmarks, a " +
                    std::to_string(g.width()) + "x" + std::to_string(g.height()) + " grid" +
                    (dense_ ? " and an OctoMap" : "") + " to " + res.path;
      NODELET_INFO("sigma_slam: %s", res.message.c_str());
    } catch (const std::exception& e) {
      res.success = false;
      res.message = std::string("map not saved (the previous one is intact): ") + e.what();
      NODELET_ERROR("sigma_slam: %s", res.message.c_str());
    }
    return true;
  }

  std::mutex mutex_;
  boost::recursive_mutex reconf_mutex_;
  SlamParams params_;
  std::unique_ptr<SigmaSlam> slam_;
  std::unique_ptr<sigma::slam::DenseMapper> dense_;
  sigma::StereoInfoGeometry geometry_;  // of the grid's images (built with dense_)
  sigma::RectifiedMode mode_ = sigma::RectifiedMode::kAuto;
  std::string map_frame_, odom_frame_, base_frame_, cam_frame_, maps_root_, map_name_, map_dir_;
  double transform_tolerance_ = 0.1, map_update_interval_ = 5.0, grid_delta_ = 0.15;
  bool dense_grid_ = true;
  sigma::FilterFrontEnd front_;
  Eigen::Isometry3d map_odom_ = Eigen::Isometry3d::Identity();  // the last one sent
  bool have_map_odom_ = false;
  std::map<double, std::pair<ros::Time, std::string>> frame_ids_;  // frames queued in front_
  std::map<ros::Time, std::pair<cv::Mat, cv::Mat>> pairs_;
  sensor_msgs::CameraInfoConstPtr left_info_, right_info_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ros::Publisher map_pub_, meta_pub_, landmarks_pub_, particles_pub_, traj_pub_, entropy_pub_,
      dropped_pub_;
  ros::Subscriber features_sub_, vo_sub_, info_sub_, right_info_sub_;
  message_filters::Subscriber<sensor_msgs::Image> left_sub_, right_sub_;
  std::unique_ptr<message_filters::TimeSynchronizer<sensor_msgs::Image, sensor_msgs::Image>> sync_;
  ros::ServiceServer map_srv_, save_srv_;
  std::unique_ptr<dynamic_reconfigure::Server<SigmaSlamConfig>> reconf_;
  ros::Timer timer_, map_timer_;
};

}  // namespace sigma_robot

PLUGINLIB_EXPORT_CLASS(sigma_robot::SigmaSlamNodelet, nodelet::Nodelet)
