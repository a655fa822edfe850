// Ground truth about the simulator's people for tests and evaluations: each person's floor
// position, and each face's image box, 3-D centre in the camera frame and visibility in a
// rendered view (the /sim/people and /sim/faces topics, face_eval).
#pragma once
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "common/stereo_camera.h"
#include "sim/world.h"


namespace sigma {
namespace sim {

struct PersonTruth {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // world floor position [m]
  double yaw = 0;                                      // facing direction [rad]
};
std::vector<PersonTruth> peopleAt(const World& world, double t);

struct FaceTruth {
  int person = -1;
  cv::Rect box;                  // bounding box of the skin ellipse, clipped to the image
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // ellipse centre, camera optical frame
  double distance = 0;           // |center| [m]
  double visible_fraction = 0;   // of 25 points inside the ellipse: in the image, in front,
                                 // facing the camera and not hidden (rendered depth agrees)
  bool visible() const { return visible_fraction >= 0.5; }
};

// Faces of every person seen from the left optical frame T_world_cam at time t. `depth` is the
// rendered true left depth (CV_32FC1) of the same view for the occlusion test (nullptr: no
// occlusion test). Faces entirely outside the image are omitted.
std::vector<FaceTruth> facesInView(const World& world, double t,
                                   const Eigen::Isometry3d& T_world_cam, const StereoCamera& cam,
                                   const cv::Mat* depth);

}  // namespace sim
}  // namespace sigma
