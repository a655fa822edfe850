// TUM trajectory files: one line per pose, "t x y z qx qy qz qw" (evo's `tum` format).
#pragma once
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace sigma {

struct StampedPose {
  double t = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

std::string tumLine(const StampedPose& p);
// Writes atomically (temp file + rename). Throws std::runtime_error naming the file.
void writeTum(const std::string& path, const std::vector<StampedPose>& poses);
// Throws std::runtime_error naming the file and line on malformed input.
std::vector<StampedPose> readTum(const std::string& path);

}  // namespace sigma
