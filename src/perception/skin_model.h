// HSV skin colour model of the face detector (thesis Appendix A, DIGEST §8):
//   p(skin | H, S, V) = N_H(H) * N_S(S) * N_V(V)
// with un-normalised (peak 1) Gaussians, H in degrees [0, 360) (circular), S and V in [0, 1].
// Defaults N_H(11 deg, 3 deg), N_S(0.5, 0.1), N_V(0.5, 0.2). OpenCV-free header.
#pragma once
#include <string>
#include <vector>

namespace sigma {
namespace perception {

struct Hsv {
  double h = 0;  // degrees [0, 360)
  double s = 0;  // [0, 1]
  double v = 0;  // [0, 1]
};

// HSV of an 8-bit RGB colour (V = max / 255, S = (max - min) / max, H from the hexcone).
Hsv rgbToHsv(int r, int g, int b);

// exp(-0.5 ((x - mean) / sigma)^2): the peak-1 Gaussian of the thesis' "> 0.5" tests.
inline double peakGaussian(double x, double mean, double sigma);

struct SkinModel {
  double h_mean = 11, h_sigma = 3;      // degrees
  double s_mean = 0.5, s_sigma = 0.1;
  double v_mean = 0.5, v_sigma = 0.2;

  double probability(const Hsv& c) const;
  // Throws std::runtime_error("<what>: ...") when a sigma is <= 0 or a mean out of range.
  void validate(const std::string& what) const;
};

// Fits the model to labelled skin pixels (thesis: mean and std of 40-50 clicked pixels):
// circular mean/std for H, plain mean/std for S and V; every sigma is floored at `min_sigma`
// (degrees for H, fraction of that / 360 * 10 for S and V: 0.5 deg -> 0.014). Throws
// std::runtime_error when fewer than 2 samples are given.
SkinModel fitSkinModel(const std::vector<Hsv>& samples, double min_sigma_deg = 0.5);

// YAML file with h_mean, h_sigma, s_mean, s_sigma, v_mean, v_sigma (and a comment). Loading
// throws std::runtime_error("<path>: ...") on a missing file, key or invalid value; saving
// writes to a temp file and renames it.
SkinModel loadSkinModel(const std::string& path);
void saveSkinModel(const SkinModel& m, const std::string& path, const std::string& comment = "");

inline double peakGaussian(double x, double mean, double sigma) {
  const double z = (x - mean) / sigma;
  return __builtin_exp(-0.5 * z * z);
}

}  // namespace perception
}  // namespace sigma
