// The landmark map sigma-MCL localizes against (thesis §5.2): the landmarks of
// `maps/<name>/landmarks.bin` (common/landmark.h, written by sigma-SLAM's save_map or by
// mcl_build_truth_map), a kd-tree over their SIFT keys, and the optional map_server grid
// `map.yaml` beside it (only its presence is recorded; sigma-MCL does not need the grid).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "common/descriptor_index.h"
#include "common/landmark.h"

namespace sigma {
namespace mcl {

// kd-tree settings for maps: 16 leaves per query (a quarter of DescriptorIndexParams' default; the
// same accuracy on the office runs and the synthetic bench as 32/64, 1/2 and 1/4 of the time).
inline DescriptorIndexParams mapIndexParams() {
  DescriptorIndexParams p;
  p.checks = 16;
  return p;
}

class LandmarkMap {
 public:
  // Loads DIR/landmarks.bin. Throws std::runtime_error naming the directory/file and what is
  // wrong: missing directory, missing or corrupt landmarks.bin, empty map, or a map whose
  // landmarks carry no SIFT descriptors (all-zero keys: nothing to match against).
  static std::shared_ptr<const LandmarkMap> load(const std::string& dir,
                                                 const DescriptorIndexParams& index = mapIndexParams());
  // Same checks on landmarks already in memory (`source` names them in errors).
  static std::shared_ptr<const LandmarkMap> fromLandmarks(std::vector<Landmark> landmarks,
                                                          const std::string& source,
                                                          const DescriptorIndexParams& index = mapIndexParams());

  const std::vector<Landmark>& landmarks() const { return landmarks_; }
  const Landmark& operator[](size_t i) const { return landmarks_[i]; }
  size_t size() const { return landmarks_.size(); }
  const DescriptorIndex& index() const { return index_; }
  const std::string& source() const { return source_; }
  // Path of the map_server grid map.yaml next to landmarks.bin ("" if there is none).
  const std::string& gridYaml() const { return grid_yaml_; }

 private:
  LandmarkMap() = default;
  std::vector<Landmark> landmarks_;
  DescriptorIndex index_;
  std::string source_, grid_yaml_;
};

}  // namespace mcl
}  // namespace sigma
