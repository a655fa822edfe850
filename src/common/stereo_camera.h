// Rectified pinhole stereo camera model shared by the simulator, the front end and the filters.
// Frames: the left camera optical frame is the reference (x right, y down, z forward, REP 103).
#pragma once
#include <Eigen/Core>

namespace sigma {

struct StereoCamera {
  int width = 320;
  int height = 240;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // rectified intrinsics (both images share them)
  double baseline = 0.12;                 // right camera is at +baseline along x [m]

  // Intrinsics from a horizontal field of view, principal point at the image centre.
  static StereoCamera fromFov(int width, int height, double hfov_rad, double baseline);

  // Left-image pixel (u, v) and disparity d = u_left - u_right of a point in the left frame.
  // Returns false when the point is behind the camera.
  bool project(const Eigen::Vector3d& p, double* u, double* v, double* d) const;
  // Inverse of project: the 3D point of a left pixel with disparity d > 0.
  Eigen::Vector3d triangulate(double u, double v, double d) const;
  // Jacobian of triangulate() with respect to (u, v, d).
  Eigen::Matrix3d triangulationJacobian(double u, double v, double d) const;
};

}  // namespace sigma
