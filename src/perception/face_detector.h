// Skin-colour face detector (thesis Appendix A, DIGEST §8), ROS-free:
//   1. p(skin | H,S,V) per pixel (SkinModel), thresholded into a binary mask;
//   2. 7x7 majority filter (a pixel is set when more of its window is set than unset);
//   3. 4-connected components, those with area < 49 px removed;
//   4. each component's mean stereo depth D_i and score
//        p(face | A_i, D_i) = N(A_i; area_ratio A_m, area_sigma A_m) * N(D_i; 2 m, depth_sigma)
//      (peak-1 Gaussians) with A_m = fx fy W H / D_i^2 the pixel area of a W x H = 11 x 15 cm
//      face model at D_i; faces are the components scoring above min_score (0.5), best first.
//   5. (extension, when the camera's pose above the floor is known) times N(h_i; 1.55 m, 0.3 m)
//      of the face's height above the floor: rejects hands, which have a face's area.
// Choices the thesis leaves open (§11, docs/perception.md): the units of N(A_m, 4) -> the area
// sigma is a fraction of A_m (0.5) around 0.8 A_m (faces seen up to 45 deg off-axis and the
// majority filter's erosion make components smaller than the frontal model); the depth sigma
// is 1.0 m, not the printed 0.5 m: with peak-1 Gaussians and "> 0.5", N(2, 0.5) only passes
// faces at 1.41-2.59 m, while the thesis expects people at 1-3 m (depth_sigma 0.5,
// area_ratio 1 restore the literal model).
#pragma once
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "perception/skin_model.h"

namespace sigma {
namespace perception {

struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

struct FaceDetectorParams {
  SkinModel skin;
  double skin_threshold = 0.1;  // p(skin|H,S,V) above this -> skin pixel (thesis: not given)
  int majority_window = 7;      // odd; 1 = off
  int min_area = 49;            // [px] smaller components are removed
  double face_width = 0.11, face_height = 0.15;  // face model [m]
  double area_ratio = 0.8;      // mean of A_i as a fraction of A_m
  double area_sigma = 0.5;      // std of A_i, as a fraction of A_m
  double depth_mean = 2.0, depth_sigma = 1.0;    // p(face|D) [m]
  double height_mean = 1.55, height_sigma = 0.3; // p(face|h) above the floor [m] (with a pose)
  double min_score = 0.5;       // report components scoring above this
  double min_depth = 0.2, max_depth = 10.0;      // valid stereo depth range [m]
  double depth_trim = 0.0;      // D_i = mean of the depths between the trim and 1 - trim
                                // quantiles (0 = the thesis' plain mean; 0.25 = interquartile)
  // Extension: a component larger than split_area_ratio A_m and taller than a face (a face
  // merged with a skin-hued shirt or neck below it) also yields its top head_rows_ratio x the
  // face's pixel height as a candidate of its own, unless wider than two face widths
  // (0 = off, the thesis' method).
  double split_area_ratio = 1.6;
  double head_rows_ratio = 1.1;
  // Throws std::runtime_error naming the bad parameter.
  void validate() const;
};

// One skin component (a face candidate).
struct FaceCandidate {
  cv::Rect box;                 // bounding box in the image
  double u = 0, v = 0;          // centroid [px]
  int area = 0;                 // pixels (after the majority filter)
  int depth_pixels = 0;         // pixels with valid depth
  double depth = 0;             // mean depth D_i [m] (0 when no pixel had depth)
  double model_area = 0;        // A_m at D_i [px]
  double p_area = 0, p_depth = 0, p_height = 1, score = 0;
  double height = 0;            // above the floor [m] (0 without a camera pose)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centroid at D_i, camera optical frame
};

struct FaceDetectorDebug {
  cv::Mat probability;  // CV_32FC1 p(skin)
  cv::Mat mask;         // CV_8UC1 0/255 thresholded
  cv::Mat filtered;     // CV_8UC1 0/255 after the majority filter
  std::vector<FaceCandidate> candidates;  // every component >= min_area, any score
};

// p(skin|H,S,V) of every pixel of an 8-bit BGR image (CV_32FC1).
cv::Mat skinProbability(const cv::Mat& bgr, const SkinModel& model);

// Majority filter of a 0/non-0 CV_8UC1 mask with a k x k window (k odd), outside = unset:
// output 255 where more than k*k/2 window pixels are set.
cv::Mat majorityFilter(const cv::Mat& mask, int k);

// 4-connected components of a 0/non-0 mask with at least min_area pixels: box, centroid,
// area, and the mean of the valid (finite, in [min_depth, max_depth]) pixels of `depth`
// (CV_32FC1 metres, may be empty) between the trim and 1 - trim quantiles. Scores are left at 0.
std::vector<FaceCandidate> components(const cv::Mat& mask, const cv::Mat& depth, int min_area,
                                      double min_depth = 0.2, double max_depth = 10.0,
                                      double trim = 0.0);

// Fills model_area, p_area, p_depth, p_height, score and position of a candidate (score 0
// without depth). T_floor_cam: camera optical frame in a z-up frame whose z = 0 is the floor
// (nullptr: no height prior, p_height = 1).
void scoreCandidate(const FaceDetectorParams& p, const Intrinsics& K, FaceCandidate* c,
                    const Eigen::Isometry3d* T_floor_cam = nullptr);

// The head of a scored candidate too large and too tall for one face (see split_area_ratio):
// the largest component of `mask` inside the top head_rows_ratio * fy * face_height / D rows
// of its box, as an unscored candidate. False when the candidate is not such a blob, or when
// that part is wider than two faces (two heads side by side).
bool headOfBlob(const FaceDetectorParams& p, const Intrinsics& K, const cv::Mat& mask,
                const cv::Mat& depth, const FaceCandidate& blob, FaceCandidate* head);

class FaceDetector {
 public:
  explicit FaceDetector(const FaceDetectorParams& p = {});
  void setParams(const FaceDetectorParams& p);
  const FaceDetectorParams& params() const { return p_; }

  // bgr: CV_8UC3; depth: CV_32FC1 metres registered to bgr (0 / NaN = no depth) of the same
  // size. Returns the candidates scoring above min_score, best first. Throws
  // std::runtime_error on a wrong image type or size mismatch.
  std::vector<FaceCandidate> detect(const cv::Mat& bgr, const cv::Mat& depth,
                                    const Intrinsics& K, FaceDetectorDebug* debug = nullptr,
                                    const Eigen::Isometry3d* T_floor_cam = nullptr) const;

 private:
  FaceDetectorParams p_;
};

// Debug picture: the image with the skin mask tinted, candidate boxes (grey) and faces
// (green) with their scores.
cv::Mat drawFaces(const cv::Mat& bgr, const FaceDetectorDebug& debug,
                  const std::vector<FaceCandidate>& faces);

}  // namespace perception
}  // namespace sigma
