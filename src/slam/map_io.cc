#include "slam/map_io.h"

#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include "common/atomic_file.h"

namespace fs = std::filesystem;

namespace sigma {
namespace slam {

void saveMapDirectory(const std::string& dir, const std::vector<Landmark>& landmarks,
                      const OccupancyGrid& grid, const std::vector<StampedPose>& trajectory,
                      const std::function<void(const std::string&)>& write_octomap) {
  if (dir.empty()) throw std::runtime_error("saveMapDirectory: empty map directory name");
  const fs::path target = fs::absolute(fs::path(dir)).lexically_normal();
  const fs::path parent = target.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create map parent directory '" + parent.string() + "': " + ec.message());
  const fs::path staged = parent / ("." + target.filename().string() + ".staging." + std::to_string(::getpid()));
  fs::remove_all(staged, ec);
  fs::create_directory(staged, ec);
  if (ec) throw std::runtime_error("cannot create staging directory '" + staged.string() + "': " + ec.message());
  try {
    writeLandmarks((staged / "landmarks.bin").string(), landmarks);
    grid.writeMapServer(staged.string(), "grid");
    writeTum((staged / "trajectory.tum").string(), trajectory);
    if (write_octomap) write_octomap((staged / "octomap.bt").string());
    // Read it back before it replaces anything.
    loadMapDirectory(staged.string());
    replaceDirectory(staged.string(), target.string());
  } catch (...) {
    fs::remove_all(staged, ec);
    throw;
  }
}

SavedMap loadMapDirectory(const std::string& dir) {
  if (!fs::is_directory(dir)) throw std::runtime_error("map directory '" + dir + "' does not exist");
  SavedMap m;
  m.landmarks = readLandmarks(dir + "/landmarks.bin");
  m.grid = OccupancyGrid::readMapServer(dir + "/grid.yaml");
  if (fs::exists(dir + "/trajectory.tum")) m.trajectory = readTum(dir + "/trajectory.tum");
  m.has_octomap = fs::exists(dir + "/octomap.bt") && fs::file_size(dir + "/octomap.bt") > 0;
  return m;
}

}  // namespace slam
}  // namespace sigma
