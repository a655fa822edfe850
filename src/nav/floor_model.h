// Floor / obstacle detection from dense disparity (thesis §B.2.1). The stereo baseline stays
// parallel to a planar floor, so the floor's disparity depends only on the image row and the
// head tilt. Training: at each of (about 10) tilts, the mean m and std s of the valid floor
// disparities of every row; then per row a least-squares line of m versus tilt (and of s, our
// choice for the sigma at intermediate tilts, DIGEST §11). `basis`: "line" is the thesis' line
// in the tilt t, m = slope t + intercept; "sincos" fits m = slope sin t + intercept cos t, which
// is exact for a pinhole camera over a plane (d = B fx / h * sin(t + phi_row) / cos(phi_row)),
// for wide tilt ranges where the line bends. Run time: at the current tilt a
// pixel of row i with disparity x scores the peak-1 Gaussian exp(-(x - m_i)^2 / (2 s_i^2))
// (the normalisation DIGEST §11 recommends); score > threshold (0.7) = floor, everything else
// (other disparities, no disparity, rows without a model) is not floor.
// ROS-free; OpenCV types appear only as forward declarations.
#pragma once
#include <string>
#include <vector>

namespace cv {
class Mat;
}

namespace sigma {
namespace nav {

struct FloorRow {
  bool valid = false;
  double slope = 0, intercept = 0;              // mean disparity = slope * f1(t) + intercept * f2(t)
  double sigma_slope = 0, sigma_intercept = 0;  // std = sigma_slope * t + sigma_intercept (line)
  int tilts = 0;                                // tilts with enough samples in this row
};

class FloorModel {
 public:
  FloorModel() = default;
  FloorModel(int rows, int cols) : rows_(rows), cols_(cols), row_(rows) {}

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  const FloorRow& row(int i) const { return row_[i]; }
  FloorRow& row(int i) { return row_[i]; }
  double threshold = 0.7;
  std::string basis = "line";  // line: (f1, f2) = (t, 1); sincos: (sin t, cos t)
  double min_sigma = 0.25;  // [px] floor on the per-row std (sub-pixel disparity noise)
  double tilt_min = 0, tilt_max = 0;  // trained range [rad] (extrapolation is allowed)
  std::string camera;                 // free text: the camera it was trained for

  double expected(int row, double tilt) const;
  double sigma(int row, double tilt) const;
  // Peak-1 Gaussian score in [0, 1]; 0 for rows without a model or disparity <= 0.
  double score(int row, double tilt, double disparity) const;

  // Floor mask (CV_8UC1, 255 = floor) of a disparity image (CV_32F in pixels, <= 0 invalid,
  // or CV_16S fixed point x16 as StereoSGBM writes it). Throws std::invalid_argument if the
  // image size differs from the model's.
  void floorMask(const cv::Mat& disparity, double tilt, cv::Mat* mask) const;

  // YAML (written atomically); read() throws std::runtime_error naming the file and problem.
  void write(const std::string& path) const;
  static FloorModel read(const std::string& path);

 private:
  int rows_ = 0, cols_ = 0;
  std::vector<FloorRow> row_;
};

// Accumulates training samples and fits the model.
class FloorModelTrainer {
 public:
  FloorModelTrainer(int rows, int cols) : rows_(rows), cols_(cols) {}
  // One training view: `disparity` (as for floorMask) and `floor` (CV_8UC1, non-zero = this
  // pixel is floor, e.g. from the simulator's true depth), at head tilt `tilt` [rad]. Views at
  // the same tilt (within 1e-3 rad) are pooled.
  void addView(const cv::Mat& disparity, const cv::Mat& floor, double tilt);
  // Direct sample (for tests): one floor disparity of a row at a tilt.
  void addSample(int row, double tilt, double disparity);
  // Fits every row with >= min_tilts tilts of >= min_samples samples each.
  FloorModel fit(int min_tilts = 3, int min_samples = 20, const std::string& basis = "line") const;
  int tiltCount() const { return static_cast<int>(tilts_.size()); }

 private:
  struct Stats {
    double n = 0, sum = 0, sum2 = 0;
  };
  int tiltIndex(double tilt);
  int rows_, cols_;
  std::vector<double> tilts_;
  std::vector<std::vector<Stats>> stats_;  // [tilt][row]
};

}  // namespace nav
}  // namespace sigma
