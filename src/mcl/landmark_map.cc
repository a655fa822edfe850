#include "mcl/landmark_map.h"

#include <stdexcept>

#include <filesystem>

namespace sigma {
namespace mcl {

std::shared_ptr<const LandmarkMap> LandmarkMap::load(const std::string& dir,
                                                     const DescriptorIndexParams& index) {
  namespace fs = std::filesystem;
  if (dir.empty()) throw std::runtime_error("sigma_mcl: no map directory given (~map_dir / --map)");
  if (!fs::is_directory(dir))
    throw std::runtime_error("sigma_mcl: map directory '" + dir + "' does not exist or is not a "
                             "directory (expected maps/<name>/ with landmarks.bin)");
  const std::string file = (fs::path(dir) / "landmarks.bin").string();
  if (!fs::exists(file))
    throw std::runtime_error("sigma_mcl: map directory '" + dir + "' has no landmarks.bin "
                             "(save one with sigma_slam's ~save_map or mcl_build_truth_map)");
  auto lms = readLandmarks(file);  // throws naming the file (magic, version, truncation, C)
  auto map = fromLandmarks(std::move(lms), file, index);
  const std::string yaml = (fs::path(dir) / "map.yaml").string();
  if (fs::exists(yaml)) const_cast<LandmarkMap&>(*map).grid_yaml_ = yaml;
  return map;
}

std::shared_ptr<const LandmarkMap> LandmarkMap::fromLandmarks(std::vector<Landmark> landmarks,
                                                              const std::string& source,
                                                              const DescriptorIndexParams& index) {
  if (landmarks.empty())
    throw std::runtime_error("sigma_mcl: landmark map '" + source + "' holds no landmarks");
  size_t without = 0;
  for (const auto& l : landmarks) {
    bool any = false;
    for (uint8_t b : l.descriptor) any = any || b != 0;
    if (!any) ++without;
  }
  if (without == landmarks.size())
    throw std::runtime_error("sigma_mcl: landmark map '" + source + "' has no SIFT descriptors "
                             "(all " + std::to_string(without) + " keys are zero): it cannot be "
                             "matched against observations");
  std::shared_ptr<LandmarkMap> map(new LandmarkMap());
  map->landmarks_ = std::move(landmarks);
  map->source_ = source;
  map->index_ = DescriptorIndex(index);
  std::vector<Descriptor> descs;
  descs.reserve(map->landmarks_.size());
  for (const auto& l : map->landmarks_) descs.push_back(l.descriptor);
  map->index_.build(descs);
  return map;
}

}  // namespace mcl
}  // namespace sigma
