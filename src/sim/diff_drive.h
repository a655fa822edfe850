// Differential-drive base: integrates velocity commands exactly (circular arcs) into the true
// planar pose and accumulates noisy wheel odometry (seeded), ROS-free.
//
// Odometry noise model, per integration step with true travel d [m] and rotation dth [rad]:
//   d_odom   = d   + N(0, lin^2 * |d|)
//   dth_odom = dth + N(0, ang^2 * |dth| + drift^2 * |d|)
// so that the errors grow as random walks: after driving D metres straight the distance
// error has std lin * sqrt(D) and the heading error drift * sqrt(D); after turning A rad in
// place the heading error has std ang * sqrt(A). Systematic errors on top (a real base's wheel
// radius and wheelbase calibration): d_odom *= 1 + scale_error, dth_odom *= 1 + turn_error.
#pragma once
#include <random>

#include <Eigen/Core>

namespace sigma {
namespace sim {

struct DiffDriveParams {
  double odom_noise_lin = 0.02;    // [m / sqrt(m)]
  double odom_noise_ang = 0.02;    // [rad / sqrt(rad)]
  double odom_noise_drift = 0.01;  // [rad / sqrt(m)]
  double odom_scale_error = 0.0;   // systematic distance error (0.01 = odometry reads 1 % long)
  double odom_turn_error = 0.0;    // systematic rotation error (0.02 = turns read 2 % large)
  double max_lin_vel = 1.0;        // command limits [m/s], [rad/s]
  double max_ang_vel = 1.5;
  double max_lin_acc = 0.8;        // acceleration limits [m/s^2], [rad/s^2]; 0 = none
  double max_ang_acc = 3.0;
  unsigned seed = 0;
};

class DiffDriveBase {
 public:
  // start = true pose (x, y, yaw) in the world; odometry starts at (0, 0, 0) in `odom`.
  explicit DiffDriveBase(const Eigen::Vector3d& start, const DiffDriveParams& p = {});

  void setCommand(double v, double w);  // clamped to the limits
  // Advances by dt seconds (accelerating toward the command, then integrating).
  void step(double dt);
  // Undo the last step's motion of the true pose and odometry (e.g. after a collision) and
  // stop the base.
  void revertLastStep();

  const Eigen::Vector3d& truePose() const { return true_; }  // world frame
  const Eigen::Vector3d& odomPose() const { return odom_; }  // odom frame
  double linearVelocity() const { return v_; }               // actual, after limits
  double angularVelocity() const { return w_; }
  const DiffDriveParams& params() const { return p_; }

  // One exact arc: pose advanced by linear velocity v and angular velocity w for dt.
  static Eigen::Vector3d integrate(const Eigen::Vector3d& pose, double v, double w, double dt);

 private:
  DiffDriveParams p_;
  Eigen::Vector3d true_, odom_, prev_true_, prev_odom_;
  double cmd_v_ = 0, cmd_w_ = 0, v_ = 0, w_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

double wrapAngle(double a);

}  // namespace sim
}  // namespace sigma
