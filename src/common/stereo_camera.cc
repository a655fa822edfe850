#include "common/stereo_camera.h"

#include <cmath>

namespace sigma {

StereoCamera StereoCamera::fromFov(int width, int height, double hfov_rad, double baseline) {
  StereoCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 0.5 * width / std::tan(0.5 * hfov_rad);
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  c.baseline = baseline;
  return c;
}

bool StereoCamera::project(const Eigen::Vector3d& p, double* u, double* v, double* d) const {
  if (p.z() <= 1e-9) return false;
  *u = fx * p.x() / p.z() + cx;
  *v = fy * p.y() / p.z() + cy;
  *d = fx * baseline / p.z();
  return true;
}

Eigen::Vector3d StereoCamera::triangulate(double u, double v, double d) const {
  const double z = fx * baseline / d;
  return {(u - cx) * z / fx, (v - cy) * z / fy, z};
}

Eigen::Matrix3d StereoCamera::triangulationJacobian(double u, double v, double d) const {
  const double z = fx * baseline / d;
  const double dz_dd = -z / d;
  Eigen::Matrix3d J;
  J << z / fx, 0, (u - cx) / fx * dz_dd,
       0, z / fy, (v - cy) / fy * dz_dd,
       0, 0, dz_dd;
  return J;
}

}  // namespace sigma
