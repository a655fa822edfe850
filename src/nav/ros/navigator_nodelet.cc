// Navigator nodelet (sigma_robot/NavigatorNodelet): thin ROS bridge around sigma::nav::Navigator
// with move_base's interface (docs/navigation.md).
//
// Subscribes  map (nav_msgs/OccupancyGrid, latched; the static layer)
//             stereo/{left,right}/image_raw + camera_info (rectified mono8 pair, exact stamps):
//                   SGBM disparity -> floor mask (thesis B.2.1) -> local obstacle layer and the
//                   POMDP windows; the head tilt comes from tf (base_link -> camera frame)
//             move_base_simple/goal (geometry_msgs/PoseStamped, any tf frame)
// Action      move_base (move_base_msgs/MoveBaseAction): feedback = base pose in the map;
//                   aborted with a text: no path, blocked for N s, not localized, goal in an
//                   obstacle, goal off the map, no map
// Publishes   cmd_vel (geometry_msgs/Twist), ~plan (nav_msgs/Path), ~costmap
//             (nav_msgs/OccupancyGrid, ~costmap_rate), ~floor_mask (sensor_msgs/Image mono8),
//             ~obstacles (sensor_msgs/PointCloud2, map frame), head/tilt (std_msgs/Float64:
//             ~head_tilt while a goal is active, if ~command_tilt)
// Services    ~make_plan (nav_msgs/GetPlan; empty start frame = the robot's pose),
//             ~clear_costmaps (std_srvs/Empty: the local obstacle layer)
// Parameters  cfg/Navigator.cfg (all live) plus ~global_frame (map) ~base_frame (base_link)
//             ~control_rate (5 Hz) ~costmap_rate (1 Hz) ~floor_model (models/floor_sim.yaml)
//             ~pomdp_model (models/path_follow.pomdp) ~pomdp_policy (models/path_follow.alpha)
//             ~head_tilt (0.5 rad) ~command_tilt (true) ~idle_view_period (1 s: frames are
//             processed at most this often without a goal) ~seed (1: OMPL)
#include <memory>
#include <mutex>

#include <actionlib/server/simple_action_server.h>
#include <cv_bridge/cv_bridge.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/GetPlan.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <sigma_robot/NavigatorConfig.h>
#include <std_msgs/Float64.h>
#include <std_srvs/Empty.h>
#include <tf2/utils.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "common/ros/conversions.h"
#include "nav/floor_model.h"
#include "nav/navigator.h"
#include "pomdp/pomdp_reader.h"

namespace sigma_robot {

namespace nav = sigma::nav;
using MoveBaseServer = actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>;

class NavigatorNodelet : public nodelet::Nodelet {
 public:
  ~NavigatorNodelet() override {
    if (as_) as_->shutdown();
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const std::string pkg = ros::package::getPath("sigma_robot");
    pnh.param<std::string>("global_frame", global_frame_, "map");
    pnh.param<std::string>("base_frame", base_frame_, "base_link");
    pnh.param("control_rate", control_rate_, 5.0);
    pnh.param("costmap_rate", costmap_rate_, 1.0);
    pnh.param("head_tilt", head_tilt_, 0.5);
    pnh.param("command_tilt", command_tilt_, true);
    pnh.param("idle_view_period", idle_view_period_, 1.0);
    int seed;
    pnh.param("seed", seed, 1);
    std::string floor_path, pomdp_path, policy_path;
    pnh.param<std::string>("floor_model", floor_path, pkg + "/models/floor_sim.yaml");
    pnh.param<std::string>("pomdp_model", pomdp_path, pkg + "/models/path_follow.pomdp");
    pnh.param<std::string>("pomdp_policy", policy_path, pkg + "/models/path_follow.alpha");
    try {
      floor_ = nav::FloorModel::read(floor_path);
      bool solved = false;
      nav::PolicyCacheOptions po;
      po.seed = static_cast<uint64_t>(seed);
      auto policy = nav::loadOrSolvePolicy(pomdp_path, policy_path, po, &solved);
      if (solved) NODELET_INFO("~pomdp_policy %s re-solved (the model changed)", policy_path.c_str());
      pomdp_ = std::make_shared<nav::PathFollowPomdp>(sigma::pomdp::readPomdpFile(pomdp_path), policy);
    } catch (const std::exception& e) {
      NODELET_FATAL("navigator: %s", e.what());
      throw;
    }
    pp_.ompl_seed = static_cast<unsigned long>(seed);
    nav_.reset(new nav::Navigator(np_, pp_, pomdp_));

    tf_.reset(new tf2_ros::TransformListener(tf_buffer_));
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 5);
    tilt_pub_ = nh.advertise<std_msgs::Float64>("head/tilt", 1, true);
    plan_pub_ = pnh.advertise<nav_msgs::Path>("plan", 1, true);
    costmap_pub_ = pnh.advertise<nav_msgs::OccupancyGrid>("costmap", 1, true);
    mask_pub_ = pnh.advertise<sensor_msgs::Image>("floor_mask", 1);
    cloud_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("obstacles", 1);

    reconf_.reset(new dynamic_reconfigure::Server<NavigatorConfig>(reconf_mutex_, pnh));
    reconf_->setCallback([this](NavigatorConfig& c, uint32_t) { onReconfigure(c); });

    map_sub_ = nh.subscribe("map", 1, &NavigatorNodelet::onMap, this);
    simple_sub_ = nh.subscribe("move_base_simple/goal", 1, &NavigatorNodelet::onSimpleGoal, this);
    l_img_.subscribe(nh, "stereo/left/image_raw", 2);
    r_img_.subscribe(nh, "stereo/right/image_raw", 2);
    l_info_.subscribe(nh, "stereo/left/camera_info", 2);
    r_info_.subscribe(nh, "stereo/right/camera_info", 2);
    sync_.reset(new Sync(l_img_, r_img_, l_info_, r_info_, 5));
    sync_->registerCallback(&NavigatorNodelet::onStereo, this);
    make_plan_srv_ = pnh.advertiseService("make_plan", &NavigatorNodelet::onMakePlan, this);
    clear_srv_ = pnh.advertiseService("clear_costmaps", &NavigatorNodelet::onClear, this);

    as_.reset(new MoveBaseServer(nh, "move_base", false));
    as_->registerGoalCallback([this] { onActionGoal(); });
    as_->registerPreemptCallback([this] { onPreempt(); });
    as_->start();
    control_timer_ = nh.createTimer(ros::Duration(1.0 / control_rate_), [this](const ros::TimerEvent&) { onControl(); });
    costmap_timer_ = nh.createTimer(ros::Duration(1.0 / costmap_rate_), [this](const ros::TimerEvent&) { publishCostmap(); });
  }

 private:
  using Sync = message_filters::TimeSynchronizer<sensor_msgs::Image, sensor_msgs::Image,
                                                 sensor_msgs::CameraInfo, sensor_msgs::CameraInfo>;

  void onReconfigure(const NavigatorConfig& c) {
    std::lock_guard<std::mutex> lock(mutex_);
    np_.planner = c.planner;
    np_.follower = c.follower;
    np_.max_vel = c.max_vel;
    np_.max_rot = c.max_rot;
    np_.waypoint_radius = c.waypoint_radius;
    np_.approach_distance = c.approach_distance;
    np_.approach_vel = c.approach_vel;
    np_.xy_goal_tolerance = c.xy_goal_tolerance;
    np_.yaw_goal_tolerance = c.yaw_goal_tolerance;
    np_.replan_period = c.replan_period;
    np_.blocked_time = c.blocked_time;
    np_.view_timeout = c.view_timeout;
    np_.max_recoveries = c.max_recoveries;
    np_.recovery_rotate_time = c.recovery_rotate_time;
    np_.localization_timeout = c.localization_timeout;
    np_.obstacle_stop = c.obstacle_stop;
    np_.blocked_lookahead = c.blocked_lookahead;
    np_.costmap_guard = c.costmap_guard;
    np_.guard_drive_time = c.guard_drive_time;
    np_.footprint_margin = c.footprint_margin;
    np_.behind_turn = c.behind_turn;
    np_.dock_clearance = c.dock_clearance;
    np_.dock_facing = c.dock_facing;
    np_.blocked_goal_tolerance = c.blocked_goal_tolerance;
    np_.blocked_goal_wait = c.blocked_goal_wait;
    np_.predock_distance = c.predock_distance;
    np_.predock_tolerance = c.predock_tolerance;
    np_.dock_xy_goal_tolerance = c.dock_xy_goal_tolerance;
    np_.dock_yaw_goal_tolerance = c.dock_yaw_goal_tolerance;
    pp_.cost_weight = c.cost_weight;
    pp_.ompl_planner = c.ompl_planner;
    pp_.ompl_time = c.ompl_time;
    cp_.robot_radius = c.robot_radius;
    cp_.clearance = c.clearance;
    cp_.inflation_radius = c.inflation_radius;
    cp_.cost_scaling_factor = c.cost_scaling_factor;
    cp_.unknown_is_obstacle = c.unknown_is_obstacle;
    cp_.obstacle_memory = c.obstacle_memory;
    cp_.obstacle_decay = c.obstacle_decay;
    cp_.obstacle_hits = c.obstacle_hits;
    cp_.obstacle_static_margin = c.obstacle_static_margin;
    cp_.obstacle_range_error = c.obstacle_range_error;
    mask_median_ = c.mask_median;
    proj_.max_range = c.max_range;
    proj_.obstacle_range = c.obstacle_range;
    proj_.floor_disparity_margin = c.floor_disparity_margin;
    disp_params_.speckle_window = c.speckle_window;
    disp_params_.speckle_range = c.speckle_range;
    windows_.top = c.window_top;
    try {
      nav_->setParams(np_, pp_);
    } catch (const std::exception& e) {
      NODELET_ERROR("navigator: %s (parameters kept)", e.what());
    }
    if (costmap_) {
      costmap_->setParams(cp_);
      costmap_dirty_ = true;
    }
  }

  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& m) {
    nav::GridMap g(m->info.width, m->info.height, m->info.resolution,
                   Eigen::Vector2d(m->info.origin.position.x, m->info.origin.position.y));
    g.cells.assign(m->data.begin(), m->data.end());
    if (std::abs(tf2::getYaw(m->info.origin.orientation)) > 1e-6)
      NODELET_WARN("map: a rotated origin is not supported; the yaw is ignored");
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      costmap_ = std::make_shared<nav::Costmap>(g, cp_);
    } catch (const std::exception& e) {
      NODELET_ERROR("map topic '%s': %s", map_sub_.getTopic().c_str(), e.what());
      return;
    }
    nav_->setCostmap(costmap_);
    costmap_dirty_ = true;
    NODELET_INFO("navigator: map %dx%d cells of %.3f m", g.width, g.height, g.resolution);
  }

  bool lookupPose(const std::string& frame, const ros::Time& t, Eigen::Isometry3d* T, double timeout = 0) {
    try {
      const auto tr = tf_buffer_.lookupTransform(global_frame_, frame, t, ros::Duration(timeout));
      *T = tf2::transformToEigen(tr);
      return true;
    } catch (const tf2::TransformException&) {
      return false;
    }
  }

  bool robotPose(Eigen::Vector3d* q) {
    Eigen::Isometry3d T;
    if (!lookupPose(base_frame_, ros::Time(0), &T)) return false;
    *q = Eigen::Vector3d(T.translation().x(), T.translation().y(),
                         std::atan2(T.linear()(1, 0), T.linear()(0, 0)));
    return true;
  }

  // A pose in any frame -> (x, y, yaw) in the global frame; false with `why`.
  bool toGlobal(const geometry_msgs::PoseStamped& p, Eigen::Vector3d* g, std::string* why) {
    geometry_msgs::PoseStamped out;
    try {
      geometry_msgs::PoseStamped in = p;
      in.header.stamp = ros::Time(0);
      if (in.header.frame_id.empty()) in.header.frame_id = global_frame_;
      out = tf_buffer_.transform(in, global_frame_, ros::Duration(0.5));
    } catch (const tf2::TransformException& e) {
      *why = "goal frame '" + p.header.frame_id + "' has no transform to '" + global_frame_ + "': " + e.what();
      return false;
    }
    *g = Eigen::Vector3d(out.pose.position.x, out.pose.position.y, tf2::getYaw(out.pose.orientation));
    return std::isfinite(g->sum()) || (*why = "goal is not finite", false);
  }

  void startGoal(const geometry_msgs::PoseStamped& goal) {
    Eigen::Vector3d g, q;
    std::string why;
    nav::NavCommand c;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!toGlobal(goal, &g, &why)) {
      c.status = nav::NavStatus::kAborted;
      c.text = why;
      nav_->cancel();
    } else {
      const bool have = robotPose(&q);
      c = nav_->setGoal(g, ros::Time::now().toSec(), have ? &q : nullptr);
    }
    publishPlan();
    if (c.status == nav::NavStatus::kAborted) finish(c);
    else if (command_tilt_) {
      std_msgs::Float64 t;
      t.data = head_tilt_;
      tilt_pub_.publish(t);
    }
  }

  void onActionGoal() {
    const auto goal = as_->acceptNewGoal();
    simple_goal_ = false;
    if (as_->isPreemptRequested()) {
      onPreempt();
      return;
    }
    startGoal(goal->target_pose);
  }

  void onPreempt() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      nav_->cancel();
    }
    stop();
    if (as_->isActive()) as_->setPreempted(move_base_msgs::MoveBaseResult(), "preempted");
  }

  void onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& g) {
    if (as_->isActive()) as_->setPreempted(move_base_msgs::MoveBaseResult(), "preempted by move_base_simple/goal");
    simple_goal_ = true;
    startGoal(*g);
  }

  // Called with mutex_ held: reports the end of a goal.
  void finish(const nav::NavCommand& c) {
    stop();
    const bool ok = c.status == nav::NavStatus::kSucceeded;
    if (ok) NODELET_INFO("navigator: %s", c.text.c_str());
    else NODELET_WARN("navigator: goal aborted: %s", c.text.c_str());
    if (as_->isActive()) {
      if (ok) as_->setSucceeded(move_base_msgs::MoveBaseResult(), c.text);
      else as_->setAborted(move_base_msgs::MoveBaseResult(), c.text);
    }
    publishPlan();
  }

  void stop() { cmd_pub_.publish(geometry_msgs::Twist()); }

  void onControl() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!nav_->active()) return;
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    const bool have = robotPose(&q);
    const double now = ros::Time::now().toSec();
    const nav::NavCommand c = nav_->update(now, have ? &q : nullptr, have_view_ ? &view_ : nullptr,
                                           have_view_ ? now - view_stamp_ : -1.0);
    if (c.status == nav::NavStatus::kSucceeded || c.status == nav::NavStatus::kAborted) {
      finish(c);
      return;
    }
    geometry_msgs::Twist t;
    t.linear.x = c.v;
    t.angular.z = c.w;
    cmd_pub_.publish(t);
    if (have) {
      int cx = 0, cy = 0;
      nav::Costmap* cm = nav_->costmap();
      const double clear = cm->cellOf(q.head<2>(), &cx, &cy) ? cm->obstacleDistance(cx, cy) : -1.0;
      NODELET_DEBUG_THROTTLE(1.0, "navigator: (%.2f, %.2f, %.0f deg) %s, windows L %.2f C %.2f R %.2f, "
                             "wp (%.2f, %.2f), obstacle dist %.2f m, local cells %d, recoveries %d, view %.2f s old",
                             q.x(), q.y(), q.z() * 180 / M_PI, c.text.c_str(), view_.left, view_.centre,
                             view_.right, nav_->waypoint().x(), nav_->waypoint().y(), clear,
                             cm->obstacleCells(), nav_->recoveries(), now - view_stamp_);
      if (ros::Time::now().toSec() - last_cells_debug_ > 1.0) {  // (a 1 Hz scan of the grid)
        last_cells_debug_ = ros::Time::now().toSec();
        std::string cells;
        for (const Eigen::Vector2d& p : cm->obstacleCellCentres())
          if ((p - q.head<2>()).norm() < 3.0) {
            char b[48];
            std::snprintf(b, sizeof b, " (%.2f, %.2f)", p.x(), p.y());
            cells += b;
          }
        NODELET_DEBUG("navigator: local cells within 3 m:%s", cells.c_str());
      }
    }
    if (nav_->replans() != published_replans_) publishPlan();
    if (have && as_->isActive()) {
      move_base_msgs::MoveBaseFeedback fb;
      fb.base_position.header.frame_id = global_frame_;
      fb.base_position.header.stamp = ros::Time::now();
      fb.base_position.pose.position.x = q.x();
      fb.base_position.pose.position.y = q.y();
      fb.base_position.pose.orientation.z = std::sin(q.z() / 2);
      fb.base_position.pose.orientation.w = std::cos(q.z() / 2);
      as_->publishFeedback(fb);
    }
  }

  void publishPlan() {
    nav_msgs::Path p;
    p.header.frame_id = global_frame_;
    p.header.stamp = ros::Time::now();
    for (const auto& x : nav_->path()) {
      geometry_msgs::PoseStamped ps;
      ps.header = p.header;
      ps.pose.position.x = x.x();
      ps.pose.position.y = x.y();
      ps.pose.orientation.w = 1;
      p.poses.push_back(ps);
    }
    published_replans_ = nav_->replans();
    plan_pub_.publish(p);
    std::string via;
    const auto& path = nav_->path();
    for (size_t i = 0; i < path.size(); i += std::max<size_t>(1, path.size() / 8)) {
      char b[48];
      std::snprintf(b, sizeof b, " (%.2f, %.2f)", path[i].x(), path[i].y());
      via += b;
    }
    NODELET_DEBUG("navigator: plan %d, %zu points:%s", nav_->replans(), path.size(), via.c_str());
  }

  void publishCostmap() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!costmap_ || (!costmap_dirty_ && costmap_pub_.getNumSubscribers() == 0)) return;
    costmap_dirty_ = false;
    nav_msgs::OccupancyGrid g;
    g.header.frame_id = global_frame_;
    g.header.stamp = ros::Time::now();
    const auto& m = costmap_->staticMap();
    g.info.width = m.width;
    g.info.height = m.height;
    g.info.resolution = m.resolution;
    g.info.origin.position.x = m.origin.x();
    g.info.origin.position.y = m.origin.y();
    g.info.origin.orientation.w = 1;
    g.data = costmap_->toOccupancy();
    costmap_pub_.publish(g);
  }

  void onStereo(const sensor_msgs::ImageConstPtr& l, const sensor_msgs::ImageConstPtr& r,
                const sensor_msgs::CameraInfoConstPtr& li, const sensor_msgs::CameraInfoConstPtr& ri) {
    const double now = l->header.stamp.toSec();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!nav_->active() && now - last_view_ < idle_view_period_) return;
    }
    last_view_ = now;
    Eigen::Isometry3d T_map_cam, T_base_cam;
    if (!lookupPose(l->header.frame_id, l->header.stamp, &T_map_cam, 0.1)) return;
    try {
      T_base_cam = tf2::transformToEigen(
          tf_buffer_.lookupTransform(base_frame_, l->header.frame_id, l->header.stamp, ros::Duration(0.1)));
    } catch (const tf2::TransformException&) {
      return;
    }
    // Tilt: the optical axis' angle below the base's horizontal plane (positive = down).
    const Eigen::Vector3d z = T_base_cam.linear().col(2);
    const double tilt = std::asin(std::clamp(-z.z(), -1.0, 1.0));
    cv::Mat disp, mask;
    sigma::StereoCamera cam;
    try {
      cam = sigma::stereoCameraFromProjection(*li, *ri);
      const cv::Mat left = cv_bridge::toCvShare(l, "mono8")->image, right = cv_bridge::toCvShare(r, "mono8")->image;
      nav::floorView(left, right, disp_params_, floor_, tilt, mask_median_, &disp, &mask);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5, "navigator: stereo/%s: %s", l->header.frame_id.c_str(), e.what());
      return;
    }
    std::vector<Eigen::Vector2d> obstacles, free_pts;
    proj_.left_margin = disp_params_.num_disparities;
    T_map_cam = nav::planarCameraPose(T_map_cam, T_base_cam);
    nav::projectView(disp, mask, cam, T_map_cam, proj_, &obstacles, &free_pts);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      windows_.left_margin = disp_params_.num_disparities;
      view_ = nav::windowOccupancy(mask, windows_);
      view_stamp_ = now;
      have_view_ = true;
      if (costmap_) {
        const Eigen::Vector2d eye = T_map_cam.translation().head<2>();
        costmap_->updateObstacles(obstacles, free_pts, now, &eye);
        costmap_dirty_ = true;
      }
    }
    if (mask_pub_.getNumSubscribers()) mask_pub_.publish(cv_bridge::CvImage(l->header, "mono8", mask).toImageMsg());
    if (cloud_pub_.getNumSubscribers()) publishCloud(obstacles, l->header.stamp);
  }

  void publishCloud(const std::vector<Eigen::Vector2d>& pts, const ros::Time& stamp) {
    sensor_msgs::PointCloud2 c;
    c.header.frame_id = global_frame_;
    c.header.stamp = stamp;
    sensor_msgs::PointCloud2Modifier mod(c);
    mod.setPointCloud2FieldsByString(1, "xyz");
    mod.resize(pts.size());
    sensor_msgs::PointCloud2Iterator<float> x(c, "x"), y(c, "y"), zz(c, "z");
    for (const auto& p : pts) {
      *x = static_cast<float>(p.x());
      *y = static_cast<float>(p.y());
      *zz = 0.f;
      ++x;
      ++y;
      ++zz;
    }
    cloud_pub_.publish(c);
  }

  bool onMakePlan(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    Eigen::Vector3d s, g;
    std::string why;
    if (req.start.header.frame_id.empty()) {
      if (!robotPose(&s)) {
        NODELET_WARN("make_plan: no start given and not localized");
        return true;
      }
    } else if (!toGlobal(req.start, &s, &why)) {
      NODELET_WARN("make_plan: start: %s", why.c_str());
      return true;
    }
    if (!toGlobal(req.goal, &g, &why)) {
      NODELET_WARN("make_plan: %s", why.c_str());
      return true;
    }
    const nav::PlanResult r = nav_->makePlan(s.head<2>(), g.head<2>());
    res.plan.header.frame_id = global_frame_;
    res.plan.header.stamp = ros::Time::now();
    if (!r.ok) NODELET_WARN("make_plan: %s", r.error.c_str());
    for (const auto& x : r.path) {
      geometry_msgs::PoseStamped ps;
      ps.header = res.plan.header;
      ps.pose.position.x = x.x();
      ps.pose.position.y = x.y();
      ps.pose.orientation.w = 1;
      res.plan.poses.push_back(ps);
    }
    return true;
  }

  bool onClear(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (costmap_) {
      costmap_->clearObstacles();
      costmap_dirty_ = true;
    }
    return true;
  }

  std::mutex mutex_;
  boost::recursive_mutex reconf_mutex_;
  std::string global_frame_, base_frame_;
  double control_rate_ = 5, costmap_rate_ = 1, head_tilt_ = 0.5, idle_view_period_ = 1, last_view_ = -1e9, view_stamp_ = -1e9,
         last_cells_debug_ = -1e9;
  bool command_tilt_ = true, simple_goal_ = false, costmap_dirty_ = false, have_view_ = false;
  int mask_median_ = 5, published_replans_ = -1;
  nav::NavigatorParams np_;
  nav::PlannerParams pp_;
  nav::CostmapParams cp_;
  nav::DisparityParams disp_params_;
  nav::ProjectionParams proj_;
  nav::WindowParams windows_;
  nav::FloorModel floor_;
  nav::WindowOccupancy view_;
  std::shared_ptr<nav::PathFollowPomdp> pomdp_;
  std::shared_ptr<nav::Costmap> costmap_;
  std::unique_ptr<nav::Navigator> nav_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_;
  std::unique_ptr<dynamic_reconfigure::Server<NavigatorConfig>> reconf_;
  std::unique_ptr<MoveBaseServer> as_;
  ros::Publisher cmd_pub_, tilt_pub_, plan_pub_, costmap_pub_, mask_pub_, cloud_pub_;
  ros::Subscriber map_sub_, simple_sub_;
  message_filters::Subscriber<sensor_msgs::Image> l_img_, r_img_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> l_info_, r_info_;
  std::unique_ptr<Sync> sync_;
  ros::ServiceServer make_plan_srv_, clear_srv_;
  ros::Timer control_timer_, costmap_timer_;
};

}  // namespace sigma_robot

PLUGINLIB_EXPORT_CLASS(sigma_robot::NavigatorNodelet, nodelet::Nodelet)
