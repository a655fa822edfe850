// A 3D SIFT landmark (thesis §5.2/§6.2.1): l = {P, C, orientation, scale, descriptor}.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace sigma {

struct Landmark {
  Eigen::Vector3d P = Eigen::Vector3d::Zero();      // position in the map frame [m]
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();  // covariance of P [m^2]
  float scale = 0;                                  // SIFT keypoint size [px]
  float orientation = 0;                            // SIFT orientation [rad]
  std::array<uint8_t, 128> descriptor{};            // SIFT descriptor, bins 0..255
  uint32_t observations = 1;                        // times matched and updated
  double last_seen = 0;                             // stamp of the last match [s]
};

// Landmark map file `landmarks.bin` (little endian), documented in docs/map_format.md:
//   char[4] "SGLM"; uint32 version (= kLandmarkFileVersion); uint64 count; then per landmark
//   double P[3], double C[9] (row-major), float scale, float orientation, uint8 descriptor[128],
//   uint32 observations, double last_seen.
constexpr uint32_t kLandmarkFileVersion = 1;

// Writes atomically; throws std::runtime_error naming the file.
void writeLandmarks(const std::string& path, const std::vector<Landmark>& landmarks);
// Throws std::runtime_error naming the file and what is wrong (missing, bad magic, wrong
// version, truncated, non-finite or non-positive-definite covariance).
std::vector<Landmark> readLandmarks(const std::string& path);

}  // namespace sigma
