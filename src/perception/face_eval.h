// Face detector evaluation on seeded simulator frames with true face boxes (face_eval tool,
// the perception_sim_test CI case, docs/perception.md).
//
// Each frame: with probability 1 - distractor_share a target person is picked and the camera
// (height 1.0-1.3 m, like the robot's) is put at a horizontal distance uniform in
// [min_distance, max_distance] from its face, within +-45 deg of the face's direction, aimed
// at the face with +-8 deg yaw and +-4 deg pitch errors; otherwise a random pose anywhere
// (false positives). The colour view and the stereo pair are rendered (noise on), depth comes
// from SGBM stereo (or the true depth), and the detector runs on (colour, depth).
//   recall    = detected targets / visible targets (target face >= 50 % visible)
//   precision = detections whose centre lies in the box of a visible (>= 25 %) true face /
//               all detections
//   position_error_m = median 3-D error of the true positives (face centre, camera frame)
#pragma once
#include <string>
#include <vector>

#include "perception/cascade_face_detector.h"
#include "perception/face_detector.h"
#include "perception/stereo_depth.h"

namespace sigma {
namespace perception {

struct FaceEvalOptions {
  std::string world;          // path to the world YAML
  int frames = 500;
  unsigned seed = 0;
  std::string method = "skin";  // skin | cascade
  double min_distance = 1.0, max_distance = 4.0;  // target face distance range [m]
  double distractor_share = 0.2;
  bool stereo = true;         // SGBM depth (false: the renderer's true depth)
  bool height_prior = true;   // skin: give the detector the camera's pose above the floor
  double pixel_noise = 2.0;
  FaceDetectorParams skin;
  CascadeParams cascade;
  StereoDepthParams stereo_params;
  std::string dump_dir;       // if set: debug images of the first 40 frames and of every miss
};

struct FaceEvalResult {
  int frames = 0, targets = 0, detected_targets = 0, detections = 0, true_detections = 0;
  int band_targets[3] = {0, 0, 0}, band_detected[3] = {0, 0, 0};  // [1,2) [2,3) [3,4] m
  double precision = 0, recall = 0, recall_1_3m = 0;
  double position_error_m = 0;     // median over true positives
  double position_error_2m = 0;    // median over true positives with the target at 1.75-2.25 m
  double ms_per_frame = 0;         // detector only (not rendering, not stereo)
  double stereo_ms_per_frame = 0;
  std::string json(const FaceEvalOptions& o) const;
};

// Throws std::runtime_error on a bad world file or method.
FaceEvalResult evaluateFaces(const FaceEvalOptions& o);

}  // namespace perception
}  // namespace sigma
