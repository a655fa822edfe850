#include "sim/sim_robot.h"

#include <algorithm>
#include <cmath>

#include "common/pose.h"

namespace sigma {
namespace sim {

SimRobot::SimRobot(const World& world, const StereoCamera& cam, const Eigen::Vector3d& start,
                   const SimRobotParams& p, const RenderOptions& render)
    : world_(world), cam_(cam), p_(p), base_(start, p.base),
      renderer_(new StereoRenderer(world, cam, render)), render_opt_(render) {}

SimRobot::~SimRobot() = default;

void SimRobot::setTiltCommand(double tilt) {
  tilt_cmd_ = std::max(p_.tilt_min, std::min(p_.tilt_max, tilt));
}

void SimRobot::setTilt(double tilt) {
  setTiltCommand(tilt);
  tilt_ = tilt_cmd_;
}

void SimRobot::step(double dt) {
  if (dt <= 0) return;
  const double dmax = p_.tilt_rate * dt;
  tilt_ += std::max(-dmax, std::min(dmax, tilt_cmd_ - tilt_));
  base_.step(dt);
  bumped_ = false;
  const Eigen::Vector3d q = base_.truePose();
  if (p_.walkers_yield)
    for (const Person& person : world_.people)
      if (walkerYields(person, t_, dt, q.head<2>(), p_.robot_radius, p_.walker_safety))
        person.waited += dt;
  const int person = world_.personTouching(q.x(), q.y(), p_.robot_radius, t_ + dt);
  const bool touch = world_.collides(q.x(), q.y(), p_.robot_radius) || person >= 0;
  if (touch && !touching_) {
    ++contacts_;
    last_contact_ = {t_ + dt, q.head<2>(), person};
  }
  // A contact lasts until the disc is 10 cm clear (a robot pushing against a wall is blocked,
  // steps back by the revert and pushes again: one contact, not one per step).
  const double m = p_.robot_radius + 0.10;
  touching_ = touch || (touching_ && (world_.collides(q.x(), q.y(), m) ||
                                      world_.collidesPerson(q.x(), q.y(), m, t_ + dt)));
  // Blocked when the step runs into something; a robot that was already touching (a person
  // walked into it) may move, so that it can get free.
  if (p_.collisions && touch && !was_touching_) {
    base_.revertLastStep();
    bumped_ = true;
  }
  const Eigen::Vector3d q2 = base_.truePose();
  was_touching_ = world_.collides(q2.x(), q2.y(), p_.robot_radius) ||
                  world_.collidesPerson(q2.x(), q2.y(), p_.robot_radius, t_ + dt);
  t_ += dt;
}

Eigen::Isometry3d SimRobot::worldToBase() const {
  const Eigen::Vector3d& q = base_.truePose();
  return poseFromXYYaw(q.x(), q.y(), q.z());
}

Eigen::Isometry3d SimRobot::odomToBase() const {
  const Eigen::Vector3d& q = base_.odomPose();
  return poseFromXYYaw(q.x(), q.y(), q.z());
}

Eigen::Isometry3d SimRobot::baseToCameraLink() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p_.camera_x, 0, p_.camera_z);
  T.linear() = Eigen::AngleAxisd(tilt_, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return T;
}

Eigen::Isometry3d SimRobot::cameraLinkToLeft() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = baseToOptical();
  T.translation() = Eigen::Vector3d(0, 0.5 * cam_.baseline, 0);
  return T;
}

Eigen::Isometry3d SimRobot::cameraLinkToRight() const {
  Eigen::Isometry3d T = cameraLinkToLeft();
  T.translation() = Eigen::Vector3d(0, -0.5 * cam_.baseline, 0);
  return T;
}

Eigen::Isometry3d SimRobot::worldToLeftOptical() const {
  return worldToBase() * baseToCameraLink() * cameraLinkToLeft();
}

void SimRobot::render(cv::Mat* left, cv::Mat* right, cv::Mat* left_depth, cv::Mat* left_color) {
  RenderOptions o = renderer_->options();
  if (p_.exposure > 0) {
    o.blur_px = render_opt_.blur_px + std::abs(base_.angularVelocity()) * cam_.fx * p_.exposure;
    renderer_->setOptions(o);
  }
  if (p_.illumination_amplitude != 0 && p_.illumination_period > 0) {
    o.gain = render_opt_.gain *
             (1 + p_.illumination_amplitude * std::sin(2 * M_PI * t_ / p_.illumination_period));
    renderer_->setOptions(o);
  }
  renderer_->render(worldToLeftOptical(), t_, left, right, left_depth, left_color);
}

}  // namespace sim
}  // namespace sigma
