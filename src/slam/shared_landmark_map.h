// Per-particle landmark maps that share unchanged landmarks (thesis §6.2.1 / [TMK+04]).
//
// A SharedLandmarkMap is a persistent 16-ary tree indexed by landmark id: copying a map copies
// one root pointer (O(1)), and changing one landmark copies only the path from the root to its
// leaf (O(log16 N) nodes of 16 entries), leaving every other map that shares the old nodes
// untouched. Nodes are reference counted (std::shared_ptr), so memory grows with the number of
// landmarks that particles changed, not with the number of particles. This is the FastSLAM
// balanced-tree idea with fixed fan-out instead of a binary tree.
//
// Only the per-particle part of a landmark (its EKF mean and covariance in the map frame) lives
// here; what all particles agree on (descriptor, scale, orientation, when it was seen) lives in
// LandmarkCatalog, indexed by the same id.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace sigma {
namespace slam {

// One particle's estimate of one landmark: the EKF state in the map frame.
struct LandmarkEstimate {
  Eigen::Vector3d P = Eigen::Vector3d::Zero();      // position [m]
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();  // covariance [m^2]
};

class SharedLandmarkMap {
 public:
  static constexpr int kBits = 4;
  static constexpr int kFan = 1 << kBits;  // entries per node

  SharedLandmarkMap() = default;
  // Copies share every node (O(1)); later writes to either copy never affect the other.
  SharedLandmarkMap(const SharedLandmarkMap&) = default;
  SharedLandmarkMap& operator=(const SharedLandmarkMap&) = default;
  SharedLandmarkMap(SharedLandmarkMap&&) noexcept = default;
  SharedLandmarkMap& operator=(SharedLandmarkMap&&) noexcept = default;

  size_t size() const { return size_; }  // ids 0..size()-1 are valid
  // The estimate of landmark `id` (id < size()).
  const LandmarkEstimate& get(uint32_t id) const;
  // Writable estimate of landmark `id`: copies the shared nodes on its path first
  // (copy-on-write), so no other map sees the change.
  LandmarkEstimate& mutate(uint32_t id);
  void set(uint32_t id, const LandmarkEstimate& e) { mutate(id) = e; }
  // Appends a landmark with id size().
  void push_back(const LandmarkEstimate& e);

  // Bytes held by the distinct nodes reachable from `maps` (shared nodes counted once).
  static size_t uniqueBytes(const std::vector<const SharedLandmarkMap*>& maps);

 private:
  struct Leaf;
  struct Inner;
  std::shared_ptr<void> root_;
  int depth_ = 0;  // 0: the root is a leaf
  size_t size_ = 0;
};

}  // namespace slam
}  // namespace sigma
