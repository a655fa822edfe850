#include "sim/diff_drive.h"

#include <algorithm>
#include <cmath>

namespace sigma {
namespace sim {

double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}

DiffDriveBase::DiffDriveBase(const Eigen::Vector3d& start, const DiffDriveParams& p)
    : p_(p), true_(start), odom_(Eigen::Vector3d::Zero()), prev_true_(start),
      prev_odom_(odom_), rng_(p.seed * 0x9E3779B97F4A7C15ull + 12345) {}

void DiffDriveBase::setCommand(double v, double w) {
  cmd_v_ = std::max(-p_.max_lin_vel, std::min(p_.max_lin_vel, v));
  cmd_w_ = std::max(-p_.max_ang_vel, std::min(p_.max_ang_vel, w));
}

Eigen::Vector3d DiffDriveBase::integrate(const Eigen::Vector3d& pose, double v, double w,
                                         double dt) {
  const double th = pose.z(), dth = w * dt;
  Eigen::Vector3d out = pose;
  if (std::abs(dth) < 1e-9) {
    out.x() += v * dt * std::cos(th + 0.5 * dth);
    out.y() += v * dt * std::sin(th + 0.5 * dth);
  } else {
    const double r = v / w;
    out.x() += r * (std::sin(th + dth) - std::sin(th));
    out.y() -= r * (std::cos(th + dth) - std::cos(th));
  }
  out.z() = wrapAngle(th + dth);
  return out;
}

void DiffDriveBase::step(double dt) {
  if (dt <= 0) return;
  auto approach = [dt](double cur, double target, double acc) {
    if (acc <= 0) return target;
    const double dv = acc * dt;
    return cur + std::max(-dv, std::min(dv, target - cur));
  };
  v_ = approach(v_, cmd_v_, p_.max_lin_acc);
  w_ = approach(w_, cmd_w_, p_.max_ang_acc);
  prev_true_ = true_;
  prev_odom_ = odom_;
  true_ = integrate(true_, v_, w_, dt);
  // Noisy wheel odometry from the true increments.
  const double d = v_ * dt, dth = w_ * dt;
  const double sd = p_.odom_noise_lin * std::sqrt(std::abs(d));
  const double sth = std::sqrt(p_.odom_noise_ang * p_.odom_noise_ang * std::abs(dth) +
                               p_.odom_noise_drift * p_.odom_noise_drift * std::abs(d));
  const double d_o = d * (1 + p_.odom_scale_error) + sd * normal_(rng_);
  const double dth_o = dth * (1 + p_.odom_turn_error) + sth * normal_(rng_);
  odom_.x() += d_o * std::cos(odom_.z() + 0.5 * dth_o);
  odom_.y() += d_o * std::sin(odom_.z() + 0.5 * dth_o);
  odom_.z() = wrapAngle(odom_.z() + dth_o);
}

void DiffDriveBase::revertLastStep() {
  true_ = prev_true_;
  odom_ = prev_odom_;
  v_ = w_ = 0;
}

}  // namespace sim
}  // namespace sigma
