// SimNodelet (sigma_robot/SimNodelet, libsigma_sim_ros): the simulated robot as ROS sees it.
// A thin shell around sim::SimRobot; runs its own thread that steps the physics at
// ~physics_rate and renders stereo frames at ~rate, paced by the wall clock times
// ~realtime_factor.
//
// Publishes (relative to the node's namespace):
//   stereo/left/image_raw, stereo/right/image_raw  sensor_msgs/Image mono8, equal stamps
//   stereo/left/camera_info, stereo/right/camera_info  (image_transport camera publishers)
//   stereo/left/depth       sensor_msgs/Image 32FC1 true depth [m] (only if ~publish_depth)
//   stereo/left/image_color sensor_msgs/Image bgr8 left view, skin-coloured faces (only if
//                           ~publish_color)
//   odom                    nav_msgs/Odometry, odom -> base_link (noisy wheel odometry)
//   ground_truth/odom       nav_msgs/Odometry, world -> base_link (true pose)
//   head/tilt_state         std_msgs/Float64, current tilt [rad]
//   ~contacts (/sim/contacts) std_msgs/UInt32 latched, cumulative contacts with walls, boxes
//                           or people (published when it changes)
//   /tf                     odom -> base_link, base_link -> camera_link (tilt)
//   /tf_static              camera_link -> camera_{left,right}_optical_frame
//   /clock                  rosgraph_msgs/Clock (only if ~publish_clock)
//   /sim/people             sigma_robot/PersonClusters, world frame: every person's true floor
//                           position (weight 1), each stereo frame
//   /sim/faces              sigma_robot/FaceDetections, left optical frame: the true boxes and
//                           centres of the faces >= 50 % visible in the left view (score =
//                           visible fraction), each stereo frame while subscribed
// Services: /sim/walk_person (sigma_robot/WalkPerson): sends a standing person on a walk (out
//   along a path, waits, back home; it yields to the robot like the walkers); refuses scripted
//   walkers, an index out of range, an empty path, speed <= 0, wait < 0 and points inside a wall
//   or box or off the floor. Applied at the next physics step.
// Subscribes: cmd_vel (geometry_msgs/Twist), head/tilt (std_msgs/Float64, commanded [rad]).
//
// Parameters (private, defaults):
//   ~world "office"        world name (<pkg>/worlds/NAME.yaml) or a path to a .yaml file
//   ~rate 15.0             stereo frame rate [Hz]
//   ~resolution "320x240"  image size WxH
//   ~hfov_deg 66.0         horizontal field of view [deg]
//   ~baseline 0.12         stereo baseline [m]
//   ~seed 0                seed of pixel and odometry noise
//   ~pixel_noise 2.0       pixel noise std [grey levels]
//   ~exposure 0.0          motion blur exposure [s] (blur = |yaw rate| * fx * exposure px)
//   ~gain 1.0              illumination gain
//   ~illumination_amplitude 0.0 ~illumination_period 20.0  gain * (1 + A sin(2 pi t / P))
//   ~odom_noise_lin 0.02   [m/sqrt(m)]    ~odom_noise_ang 0.02 [rad/sqrt(rad)]
//   ~odom_noise_drift 0.01 [rad/sqrt(m)]
//   ~odom_scale_error 0.0  systematic distance error (0.01: odometry reads 1 % long)
//   ~odom_turn_error 0.0   systematic rotation error (0.02: turns read 2 % large)
//   ~physics_rate 100.0    minimum integration rate [Hz] (rounded up to a multiple of ~rate)
//   ~odom_rate 50.0        odom/tf publishing rate [Hz]
//   ~cmd_timeout 0.5       stop when no cmd_vel for this long [s] (0 = never)
//   ~max_lin_vel 1.0 ~max_ang_vel 1.5  command limits [m/s], [rad/s]
//   ~start [x, y, yaw_deg] start pose (default: the world's `start`)
//   ~tilt 0.0              initial tilt [rad] (positive looks down)
//   ~camera_x 0.1 ~camera_z 1.0  camera_link position on the base [m]
//   ~robot_radius 0.25     collision disc [m]    ~collisions true
//   ~walkers_yield true    scripted walkers stop for the robot: a walker whose next step would
//                          come closer than ~walker_safety 0.3 [m] to the robot's disc waits
//   ~publish_depth false   ~publish_color false  ~publish_clock false  ~realtime_factor 1.0
//   ~world_tf ""          odom | map_start | map: static tf parent of the ground truth's world frame
#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>

#include <geometry_msgs/Twist.h>
#include <image_transport/image_transport.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/package.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Float64.h>
#include <std_msgs/UInt32.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <sigma_robot/FaceDetections.h>
#include <sigma_robot/PersonClusters.h>
#include <sigma_robot/WalkPerson.h>

#include "sim/people_truth.h"
#include "sim/ros/sim_msgs.h"
#include "sim/sim_robot.h"

namespace sigma_robot {

class SimNodelet : public nodelet::Nodelet {
 public:
  ~SimNodelet() override {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

 private:
  void onInit() override;
  void loop();
  void publishOdom(const ros::Time& stamp);
  void publishFrame(const ros::Time& stamp);
  bool walkPerson(sigma_robot::WalkPerson::Request& req, sigma_robot::WalkPerson::Response& res);

  std::unique_ptr<sigma::sim::World> world_;
  std::unique_ptr<sigma::sim::SimRobot> robot_;
  sigma::sim::SimFrames frames_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::CameraPublisher left_pub_, right_pub_;
  image_transport::Publisher color_pub_;
  ros::Publisher depth_pub_, odom_pub_, gt_pub_, tilt_pub_, clock_pub_, people_pub_, faces_pub_,
      contacts_pub_;
  long published_contacts_ = -1;
  ros::Subscriber cmd_sub_, tilt_sub_;
  ros::ServiceServer walk_srv_;
  struct PendingWalk {
    size_t index;
    std::vector<Eigen::Vector2d> points;
    double speed, wait;
  };
  std::vector<PendingWalk> pending_walks_;  // guarded by mutex_, applied by loop()
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> tf_static_;

  std::mutex mutex_;
  double cmd_v_ = 0, cmd_w_ = 0, tilt_cmd_ = 0;
  ros::WallTime last_cmd_;
  bool have_tilt_cmd_ = false;

  double rate_ = 15, odom_rate_ = 50, physics_rate_ = 100, cmd_timeout_ = 0.5, rtf_ = 1.0;
  bool publish_depth_ = false, publish_color_ = false, publish_clock_ = false;
  ros::Time stamp0_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

void SimNodelet::onInit() {
  using namespace sigma::sim;
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  std::string world_name, resolution;
  pnh.param<std::string>("world", world_name, "office");
  pnh.param<std::string>("resolution", resolution, "320x240");
  pnh.param("rate", rate_, 15.0);
  pnh.param("odom_rate", odom_rate_, 50.0);
  pnh.param("physics_rate", physics_rate_, 100.0);
  pnh.param("cmd_timeout", cmd_timeout_, 0.5);
  pnh.param("realtime_factor", rtf_, 1.0);
  pnh.param("publish_depth", publish_depth_, false);
  pnh.param("publish_color", publish_color_, false);
  pnh.param("publish_clock", publish_clock_, false);
  double hfov_deg, baseline;
  pnh.param("hfov_deg", hfov_deg, 66.0);
  pnh.param("baseline", baseline, 0.12);
  int seed;
  pnh.param("seed", seed, 0);
  SimRobotParams rp;
  RenderOptions ro;
  pnh.param("pixel_noise", ro.pixel_noise_sigma, 2.0);
  pnh.param("gain", ro.gain, 1.0);
  pnh.param("exposure", rp.exposure, 0.0);
  pnh.param("illumination_amplitude", rp.illumination_amplitude, 0.0);
  pnh.param("illumination_period", rp.illumination_period, 20.0);
  pnh.param("odom_noise_lin", rp.base.odom_noise_lin, 0.02);
  pnh.param("odom_noise_ang", rp.base.odom_noise_ang, 0.02);
  pnh.param("odom_noise_drift", rp.base.odom_noise_drift, 0.01);
  pnh.param("odom_scale_error", rp.base.odom_scale_error, 0.0);
  pnh.param("odom_turn_error", rp.base.odom_turn_error, 0.0);
  pnh.param("max_lin_vel", rp.base.max_lin_vel, 1.0);
  pnh.param("max_ang_vel", rp.base.max_ang_vel, 1.5);
  pnh.param("camera_x", rp.camera_x, 0.1);
  pnh.param("camera_z", rp.camera_z, 1.0);
  pnh.param("robot_radius", rp.robot_radius, 0.25);
  pnh.param("collisions", rp.collisions, true);
  pnh.param("walkers_yield", rp.walkers_yield, true);
  pnh.param("walker_safety", rp.walker_safety, 0.3);
  double tilt;
  pnh.param("tilt", tilt, 0.0);
  rp.base.seed = static_cast<unsigned>(seed);
  ro.seed = static_cast<unsigned>(seed);

  int w = 0, h = 0;
  if (std::sscanf(resolution.c_str(), "%dx%d", &w, &h) != 2 || w < 16 || h < 16) {
    NODELET_FATAL("~resolution must be WxH (e.g. 320x240), got '%s'", resolution.c_str());
    throw std::runtime_error("SimNodelet: bad ~resolution '" + resolution + "'");
  }
  if (rate_ <= 0 || physics_rate_ <= 0 || odom_rate_ <= 0 || rtf_ <= 0)
    throw std::runtime_error("SimNodelet: ~rate, ~physics_rate, ~odom_rate and "
                             "~realtime_factor must be > 0");
  std::string path = world_name;
  const std::string worlds_dir = ros::package::getPath("sigma_robot") + "/worlds";
  const bool by_name = path.find('/') == std::string::npos &&
                       !(path.size() > 5 && path.substr(path.size() - 5) == ".yaml");
  if (by_name) path = worlds_dir + "/" + world_name + ".yaml";
  if (by_name && !std::ifstream(path)) {
    // A world name that does not exist: say which ones do.
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(worlds_dir)) {
      const std::string f = e.path().filename().string();
      if (e.path().extension() == ".yaml" && f.find("_grid.yaml") == std::string::npos)
        names.push_back(e.path().stem().string());
    }
    std::sort(names.begin(), names.end());
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    NODELET_FATAL("~world: no world '%s' (%s does not exist); available worlds: %s (or a path "
                  "to a world .yaml)", world_name.c_str(), path.c_str(), list.c_str());
    throw std::runtime_error("SimNodelet: unknown world '" + world_name + "'");
  }
  try {
    world_.reset(new World(loadWorld(path)));
  } catch (const std::exception& e) {
    NODELET_FATAL("~world: %s", e.what());
    throw;
  }
  Eigen::Vector3d start = world_->start;
  std::vector<double> sp;
  if (pnh.getParam("start", sp)) {
    if (sp.size() != 3) throw std::runtime_error("SimNodelet: ~start must be [x, y, yaw_deg]");
    start = Eigen::Vector3d(sp[0], sp[1], sp[2] * M_PI / 180);
  }
  const sigma::StereoCamera cam =
      sigma::StereoCamera::fromFov(w, h, hfov_deg * M_PI / 180, baseline);
  robot_.reset(new SimRobot(*world_, cam, start, rp, ro));
  robot_->setTilt(tilt);
  tilt_cmd_ = robot_->tilt();

  it_.reset(new image_transport::ImageTransport(nh));
  left_pub_ = it_->advertiseCamera("stereo/left/image_raw", 2);
  right_pub_ = it_->advertiseCamera("stereo/right/image_raw", 2);
  if (publish_color_) color_pub_ = it_->advertise("stereo/left/image_color", 2);
  if (publish_depth_) depth_pub_ = nh.advertise<sensor_msgs::Image>("stereo/left/depth", 2);
  odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 20);
  gt_pub_ = nh.advertise<nav_msgs::Odometry>("ground_truth/odom", 20);
  tilt_pub_ = nh.advertise<std_msgs::Float64>("head/tilt_state", 5);
  people_pub_ = nh.advertise<sigma_robot::PersonClusters>("/sim/people", 5);
  faces_pub_ = nh.advertise<sigma_robot::FaceDetections>("/sim/faces", 5);
  contacts_pub_ = getPrivateNodeHandle().advertise<std_msgs::UInt32>("contacts", 1, true);
  if (publish_clock_) clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  tf_.reset(new tf2_ros::TransformBroadcaster());
  tf_static_.reset(new tf2_ros::StaticTransformBroadcaster());
  cmd_sub_ = nh.subscribe<geometry_msgs::Twist>(
      "cmd_vel", 10, [this](const geometry_msgs::Twist::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        cmd_v_ = m->linear.x;
        cmd_w_ = m->angular.z;
        last_cmd_ = ros::WallTime::now();
      });
  tilt_sub_ = nh.subscribe<std_msgs::Float64>(
      "head/tilt", 5, [this](const std_msgs::Float64::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        tilt_cmd_ = m->data;
        have_tilt_cmd_ = true;
      });

  walk_srv_ = nh.advertiseService("/sim/walk_person", &SimNodelet::walkPerson, this);

  stamp0_ = publish_clock_ ? ros::Time(1.0) : ros::Time::now();
  if (stamp0_.isZero()) stamp0_ = ros::Time(1.0);  // use_sim_time without a clock yet
  {
    std::vector<geometry_msgs::TransformStamped> st = {
        transformMsg(robot_->cameraLinkToLeft(), stamp0_, frames_.camera, frames_.left),
        transformMsg(robot_->cameraLinkToRight(), stamp0_, frames_.camera, frames_.right)};
    // ~world_tf: where the ground truth's `world` frame hangs in the tf tree (a leaf, so it
    // never becomes a second parent of odom): "odom" (odom -> world; odom starts at the start
    // pose), "map_start" (map -> world, a map whose origin is the start pose: the sigma_slam
    // nodelet's), "map" (map -> world = identity: a map anchored to the world, e.g.
    // slam_offline's on a simulator bag), "" none.
    std::string world_tf;
    pnh.param<std::string>("world_tf", world_tf, "");
    Eigen::Isometry3d T_start = Eigen::Isometry3d::Identity();
    T_start.translation() << start.x(), start.y(), 0;
    T_start.linear() = Eigen::AngleAxisd(start.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    if (world_tf == "odom")
      st.push_back(transformMsg(T_start.inverse(), stamp0_, frames_.odom, frames_.world));
    else if (world_tf == "map_start")
      st.push_back(transformMsg(T_start.inverse(), stamp0_, "map", frames_.world));
    else if (world_tf == "map")
      st.push_back(transformMsg(Eigen::Isometry3d::Identity(), stamp0_, "map", frames_.world));
    else if (!world_tf.empty())
      NODELET_ERROR("~world_tf must be odom, map_start, map or empty, not '%s'; no world tf",
                    world_tf.c_str());
    tf_static_->sendTransform(st);
  }
  NODELET_INFO("sim: world '%s' (%zu quads, %zu people), %dx%d at %.1f Hz, seed %d",
               world_->name.c_str(), world_->quads.size(), world_->people.size(), w, h, rate_,
               seed);
  running_ = true;
  thread_ = std::thread([this] { loop(); });
}

void SimNodelet::publishOdom(const ros::Time& stamp) {
  using namespace sigma::sim;
  const DiffDriveBase& b = robot_->base();
  odom_pub_.publish(odometryMsg(b.odomPose(), b.linearVelocity(), b.angularVelocity(), stamp,
                                frames_.odom, frames_.base, Eigen::Vector3d(1e-4, 1e-4, 1e-4)));
  gt_pub_.publish(odometryMsg(b.truePose(), b.linearVelocity(), b.angularVelocity(), stamp,
                              frames_.world, frames_.base, Eigen::Vector3d::Zero()));
  std::vector<geometry_msgs::TransformStamped> tf = {
      transformMsg(robot_->odomToBase(), stamp, frames_.odom, frames_.base),
      transformMsg(robot_->baseToCameraLink(), stamp, frames_.base, frames_.camera)};
  tf_->sendTransform(tf);
  std_msgs::Float64 t;
  t.data = robot_->tilt();
  tilt_pub_.publish(t);
  if (static_cast<long>(robot_->contacts()) != published_contacts_) {
    std_msgs::UInt32 c;
    c.data = robot_->contacts();
    if (c.data > 0 && published_contacts_ >= 0) {
      const auto& k = robot_->lastContact();
      NODELET_WARN("sim: contact %u at t %.2f s, robot (%.2f, %.2f), with %s", c.data, k.t,
                   k.robot.x(), k.robot.y(),
                   k.person >= 0 ? ("person " + std::to_string(k.person)).c_str() : "a wall or box");
    }
    published_contacts_ = c.data;
    contacts_pub_.publish(c);
  }
}

void SimNodelet::publishFrame(const ros::Time& stamp) {
  using namespace sigma::sim;
  const bool want_depth = publish_depth_ && depth_pub_.getNumSubscribers() > 0;
  const bool want_color = publish_color_ && color_pub_.getNumSubscribers() > 0;
  const bool want_faces = faces_pub_.getNumSubscribers() > 0;
  cv::Mat l, r, d, c;
  robot_->render(&l, &r, want_depth || want_faces ? &d : nullptr, want_color ? &c : nullptr);
  sigma_robot::PersonClusters people;
  people.header.stamp = stamp;
  people.header.frame_id = frames_.world;
  for (const PersonTruth& p : peopleAt(*world_, robot_->time())) {
    geometry_msgs::Point pt;
    pt.x = p.position.x();
    pt.y = p.position.y();
    people.positions.push_back(pt);
    people.weights.push_back(1.f);
  }
  people_pub_.publish(people);
  if (want_faces) {
    sigma_robot::FaceDetections faces;
    faces.header.stamp = stamp;
    faces.header.frame_id = frames_.left;
    for (const FaceTruth& f : facesInView(*world_, robot_->time(), robot_->worldToLeftOptical(),
                                          robot_->camera(), &d)) {
      if (!f.visible()) continue;
      sigma_robot::FaceDetection m;
      m.box.x_offset = f.box.x;
      m.box.y_offset = f.box.y;
      m.box.width = f.box.width;
      m.box.height = f.box.height;
      m.position.x = f.center.x();
      m.position.y = f.center.y();
      m.position.z = f.center.z();
      m.score = static_cast<float>(f.visible_fraction);
      faces.faces.push_back(m);
    }
    faces_pub_.publish(faces);
  }
  const sigma::StereoCamera& cam = robot_->camera();
  left_pub_.publish(imageMsg(l, stamp, frames_.left),
                    cameraInfoMsg(cam, false, stamp, frames_.left));
  right_pub_.publish(imageMsg(r, stamp, frames_.right),
                     cameraInfoMsg(cam, true, stamp, frames_.right));
  if (want_depth) depth_pub_.publish(imageMsg(d, stamp, frames_.left));
  if (want_color) color_pub_.publish(imageMsg(c, stamp, frames_.left));
}

// Checks the request against the world's static data (people's kind, walls, boxes) and queues
// it for the step loop, which alone moves the people (see loop()).
bool SimNodelet::walkPerson(sigma_robot::WalkPerson::Request& req,
                            sigma_robot::WalkPerson::Response& res) {
  res.ok = false;
  const size_t n = world_->people.size();
  char buf[256];
  if (req.index >= n) {
    std::snprintf(buf, sizeof buf, "person index %u out of range: world '%s' has %zu people",
                  req.index, world_->name.c_str(), n);
    res.message = buf;
  } else if (!(req.wait >= 0) || !std::isfinite(req.wait)) {
    std::snprintf(buf, sizeof buf, "wait must be >= 0 s (0 = stay at the end), got %g", req.wait);
    res.message = buf;
  } else {
    PendingWalk pw{req.index, {}, req.speed, req.wait};
    for (const geometry_msgs::Point& p : req.path) pw.points.emplace_back(p.x, p.y);
    const std::string why = world_->people[req.index].walkRefusal(pw.points, req.speed);
    if (!why.empty()) {
      std::snprintf(buf, sizeof buf, "person %u: %s (world '%s')", req.index, why.c_str(), world_->name.c_str());
      res.message = buf;
      pw.points.clear();
    }
    for (size_t k = 0; k < req.path.size() && why.empty(); ++k) {
      const geometry_msgs::Point& p = req.path[k];
      // The point itself (a small disc) inside any wall or box, or off the floor.
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || world_->collides(p.x, p.y, 0.05, 1e9)) {
        std::snprintf(buf, sizeof buf, "path point %zu (%.2f, %.2f) is inside a wall or box or "
                      "off the floor of world '%s'", k, p.x, p.y, world_->name.c_str());
        res.message = buf;
        pw.points.clear();
        break;
      }
    }
    if (!pw.points.empty()) {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_walks_.push_back(pw);
      res.ok = true;
      std::snprintf(buf, sizeof buf, "person %u walks %zu points at %.2f m/s, waits %.1f s",
                    req.index, req.path.size(), req.speed, req.wait);
      res.message = buf;
    }
  }
  if (res.ok)
    NODELET_INFO("/sim/walk_person: %s", res.message.c_str());
  else
    NODELET_WARN("/sim/walk_person refused: %s", res.message.c_str());
  return true;
}

void SimNodelet::loop() {
  const int substeps = std::max(1, static_cast<int>(std::ceil(physics_rate_ / rate_)));
  const double dt = 1.0 / (rate_ * substeps);
  const int odom_every = std::max(1, static_cast<int>(std::floor(substeps * rate_ / odom_rate_)));
  ros::WallTime wall0 = ros::WallTime::now();
  const double t0 = robot_->time();
  long step = 0;
  while (running_ && ros::ok()) {
    const double target = t0 + (ros::WallTime::now() - wall0).toSec() * rtf_;
    if (target - robot_->time() > 0.5) {  // too slow to keep up: drop the backlog
      wall0 += ros::WallDuration((target - robot_->time() - dt) / rtf_);
      continue;
    }
    while (running_ && robot_->time() + dt <= target + 1e-9) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        const bool stale = cmd_timeout_ > 0 && !last_cmd_.isZero() &&
                           (ros::WallTime::now() - last_cmd_).toSec() > cmd_timeout_;
        if (stale) cmd_v_ = cmd_w_ = 0;
        robot_->setCommand(cmd_v_, cmd_w_);
        if (have_tilt_cmd_) robot_->setTiltCommand(tilt_cmd_);
        for (const PendingWalk& pw : pending_walks_)
          world_->people[pw.index].startWalk(robot_->time(), pw.points, pw.speed, pw.wait);
        pending_walks_.clear();
      }
      robot_->step(dt);
      ++step;
      const ros::Time stamp = stamp0_ + ros::Duration(robot_->time() - t0);
      if (publish_clock_) {
        rosgraph_msgs::Clock c;
        c.clock = stamp;
        clock_pub_.publish(c);
      }
      if (step % odom_every == 0 || step % substeps == 0) publishOdom(stamp);  // + frame stamps
      if (step % substeps == 0) publishFrame(stamp);
    }
    const double ahead = (robot_->time() + dt - t0) / rtf_ - (ros::WallTime::now() - wall0).toSec();
    if (ahead > 0) ros::WallDuration(ahead).sleep();
  }
}

}  // namespace sigma_robot

PLUGINLIB_EXPORT_CLASS(sigma_robot::SimNodelet, nodelet::Nodelet)
