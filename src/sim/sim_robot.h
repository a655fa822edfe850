// The simulated robot: a differential-drive base carrying a tilt head with the stereo camera,
// in a world. Owns the time line (people move with it), collisions, and the frame chain
//   world -> base_link (true pose)      odom -> base_link (wheel odometry)
//   base_link -> camera_link            (mount offset, rotation about y by the tilt angle;
//                                        positive tilt looks down, REP 103)
//   camera_link -> camera_{left,right}_optical_frame  (+/- baseline/2 along y, optical axes)
// ROS-free; the ROS nodelet and sim_record are thin shells around it.
#pragma once
#include <memory>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "common/stereo_camera.h"
#include "sim/diff_drive.h"
#include "sim/stereo_renderer.h"
#include "sim/world.h"

namespace sigma {
namespace sim {

struct SimRobotParams {
  DiffDriveParams base;
  double camera_x = 0.1;        // camera_link ahead of base_link [m]
  double camera_z = 1.0;        // camera_link above the floor (base_link is on the floor) [m]
  double tilt_rate = 1.0;       // tilt joint speed [rad/s]
  double tilt_min = -0.6;       // joint limits [rad] (positive = down)
  double tilt_max = 0.8;
  double robot_radius = 0.25;   // collision disc [m]
  bool collisions = true;       // stop at walls/boxes instead of driving through them
  // Scripted walkers stop for the robot (walkerYields): a walker whose next step would bring
  // it closer than walker_safety to the robot's disc waits until it would not.
  bool walkers_yield = true;
  double walker_safety = 0.3;   // [m] between the walker's and the robot's discs
  double exposure = 0.0;        // [s]; > 0 adds motion blur of |yaw rate| * fx * exposure px
  // Illumination changes: gain(t) = gain * (1 + amplitude * sin(2 pi t / period)).
  double illumination_amplitude = 0.0;
  double illumination_period = 20.0;  // [s]
};

class SimRobot {
 public:
  // start = (x, y, yaw) in the world. `world` must outlive the robot.
  SimRobot(const World& world, const StereoCamera& cam, const Eigen::Vector3d& start,
           const SimRobotParams& p = {}, const RenderOptions& render = {});
  ~SimRobot();

  void setCommand(double v, double w) { base_.setCommand(v, w); }
  void setTiltCommand(double tilt);  // clamped to the joint limits
  void setTilt(double tilt);         // moves the joint there at once (initial state)
  // Advances the time by dt: tilt joint, base motion, collision check.
  void step(double dt);

  double time() const { return t_; }
  double tilt() const { return tilt_; }
  bool bumped() const { return bumped_; }  // the last step was blocked by an obstacle
  // Contacts so far: each time the robot's disc starts touching a wall, box, the floor's edge
  // or a person (people block the robot too when collisions are on).
  unsigned contacts() const { return contacts_; }
  // The last contact: sim time, robot position and what was touched (a person's index, or -1
  // for a wall or box).
  struct Contact {
    double t = 0;
    Eigen::Vector2d robot = Eigen::Vector2d::Zero();
    int person = -1;
  };
  const Contact& lastContact() const { return last_contact_; }
  const DiffDriveBase& base() const { return base_; }
  const StereoCamera& camera() const { return cam_; }
  const SimRobotParams& params() const { return p_; }
  StereoRenderer& renderer() { return *renderer_; }

  Eigen::Isometry3d worldToBase() const;
  Eigen::Isometry3d odomToBase() const;
  Eigen::Isometry3d baseToCameraLink() const;  // with the current tilt
  Eigen::Isometry3d cameraLinkToLeft() const;
  Eigen::Isometry3d cameraLinkToRight() const;
  Eigen::Isometry3d worldToLeftOptical() const;

  // Renders the stereo pair (and optionally the true left depth) at the current pose/time.
  // left_color: CV_8UC3 BGR left view (skin in colour), see StereoRenderer::render.
  void render(cv::Mat* left, cv::Mat* right, cv::Mat* left_depth = nullptr,
              cv::Mat* left_color = nullptr);

 private:
  const World& world_;
  StereoCamera cam_;
  SimRobotParams p_;
  DiffDriveBase base_;
  std::unique_ptr<StereoRenderer> renderer_;
  RenderOptions render_opt_;
  double t_ = 0, tilt_ = 0, tilt_cmd_ = 0;
  bool bumped_ = false, touching_ = false, was_touching_ = false;
  unsigned contacts_ = 0;
  Contact last_contact_;
};

}  // namespace sim
}  // namespace sigma
