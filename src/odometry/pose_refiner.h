// Nonlinear step of the visual odometry (thesis §5.4.2): 6-DoF Levenberg-Marquardt (Ceres)
// on the reprojection error of the previous frame's 3D points in the current stereo pair, and
// the 6x6 covariance (J^T J)^-1 of the estimate (ceres::Covariance). Ceres stays in the .cc.
#pragma once
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/pose.h"
#include "common/stereo_camera.h"

namespace sigma {

struct PoseRefinerParams {
  double pixel_sigma = 0.5;     // std of a reprojected pixel coordinate [px]
  double huber_sigmas = 3.0;    // Huber loss threshold in units of pixel_sigma (0 = L2)
  int max_iterations = 30;      // LM iterations
  bool use_right_image = true;  // also the right-image column (u - disparity) residual
  bool symmetric = true;        // also current 3D points reprojected into the previous pair
  bool scale_covariance = true; // multiply by the reduced chi-square when it exceeds 1
};

// One correspondence between the previous and the current stereo frame.
struct StereoCorrespondence {
  Eigen::Vector3d P_prev;       // 3D point in the previous left optical frame
  Eigen::Vector3d uvd_cur;      // (u_left, v_left, disparity) observed in the current pair
  Eigen::Vector3d P_cur;        // 3D point in the current left optical frame (symmetric)
  Eigen::Vector3d uvd_prev;     // (u_left, v_left, disparity) in the previous pair (symmetric)
};

struct PoseRefinement {
  bool converged = false;
  // Pose of the current camera in the previous camera frame (T_prev_cur).
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Identity();  // of delta's [roll, pitch, yaw, x, y, z]
  bool covariance_ok = false;
  double rms_px = 0;                 // RMS reprojection error (unweighted) [px]
  double cost = 0;                   // final robust cost
  int iterations = 0;
  std::vector<double> errors_px;     // per correspondence: largest |reprojection error| [px]
};

// Refines T_prev_cur from `initial`. Residuals of points that project behind a camera are
// dropped for that evaluation.
PoseRefinement refinePose(const StereoCamera& cam,
                          const std::vector<StereoCorrespondence>& corr,
                          const Eigen::Isometry3d& initial, const PoseRefinerParams& params);

// Per-correspondence largest |reprojection error| [px] under T_prev_cur (same residuals as
// refinePose; a point behind a camera gets infinity).
std::vector<double> reprojectionErrors(const StereoCamera& cam,
                                       const std::vector<StereoCorrespondence>& corr,
                                       const Eigen::Isometry3d& T_prev_cur,
                                       const PoseRefinerParams& params);

}  // namespace sigma
