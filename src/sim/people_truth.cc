#include "sim/people_truth.h"

#include <algorithm>
#include <cmath>

namespace sigma {
namespace sim {

std::vector<PersonTruth> peopleAt(const World& world, double t) {
  std::vector<PersonTruth> out(world.people.size());
  for (size_t i = 0; i < world.people.size(); ++i)
    world.people[i].poseAt(t, &out[i].position, &out[i].yaw);
  return out;
}

std::vector<FaceTruth> facesInView(const World& world, double t,
                                   const Eigen::Isometry3d& T_world_cam, const StereoCamera& cam,
                                   const cv::Mat* depth) {
  std::vector<FaceTruth> out;
  const Eigen::Isometry3d T_cam_world = T_world_cam.inverse();
  const Eigen::Vector3d eye = T_world_cam.translation();
  for (size_t i = 0; i < world.people.size(); ++i) {
    Eigen::Vector3d c, r, u, n;
    world.faceEllipse(i, t, &c, &r, &u, &n);
    FaceTruth f;
    f.person = static_cast<int>(i);
    f.center = T_cam_world * c;
    f.distance = f.center.norm();
    const bool facing = n.dot(eye - c) > 0;
    // Box: 32 rim points projected (points behind the camera are dropped).
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    int rim = 0;
    for (int k = 0; k < 32; ++k) {
      const double a = 2 * M_PI * k / 32;
      double px, py, d;
      if (!cam.project(T_cam_world * (c + std::cos(a) * r + std::sin(a) * u), &px, &py, &d)) continue;
      ++rim;
      x0 = std::min(x0, px);
      x1 = std::max(x1, px);
      y0 = std::min(y0, py);
      y1 = std::max(y1, py);
    }
    if (rim < 32) continue;
    const cv::Rect full(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0)),
                        static_cast<int>(std::ceil(x1) - std::floor(x0)) + 1,
                        static_cast<int>(std::ceil(y1) - std::floor(y0)) + 1);
    f.box = full & cv::Rect(0, 0, cam.width, cam.height);
    if (f.box.area() <= 0) continue;
    // Visibility: 25 points on a 5 x 5 grid inside the ellipse.
    int seen = 0, total = 0;
    for (int a = -2; a <= 2; ++a)
      for (int b = -2; b <= 2; ++b) {
        const double sa = a / 2.5, sb = b / 2.5;
        if (sa * sa + sb * sb > 1.0) continue;
        ++total;
        if (!facing) continue;
        const Eigen::Vector3d p = T_cam_world * (c + sa * r + sb * u);
        double px, py, d;
        if (!cam.project(p, &px, &py, &d)) continue;
        const int ix = static_cast<int>(std::lround(px)), iy = static_cast<int>(std::lround(py));
        if (ix < 0 || iy < 0 || ix >= cam.width || iy >= cam.height) continue;
        if (depth && !depth->empty()) {
          const float z = depth->at<float>(iy, ix);
          if (!(z > 0) || std::abs(z - p.z()) > 0.03) continue;
        }
        ++seen;
      }
    f.visible_fraction = total > 0 ? static_cast<double>(seen) / total : 0.0;
    out.push_back(f);
  }
  return out;
}

}  // namespace sim
}  // namespace sigma
