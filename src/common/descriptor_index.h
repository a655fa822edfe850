// Nearest-neighbour search over 128-byte SIFT descriptors (L2 distance), used for
// frame-to-frame (visual odometry) and frame-to-map (sigma-SLAM, sigma-MCL) correspondences.
// Small sets are searched exhaustively; large ones with randomized kd-trees (OpenCV FLANN,
// seeded, so results are repeatable). OpenCV stays out of this header.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace sigma {

using Descriptor = std::array<uint8_t, 128>;

struct DescriptorMatch {
  int query = -1;               // index into the query list
  int train = -1;               // index into the indexed (train) list
  float distance = 0;           // L2 distance to the best train descriptor
  float second_distance = 0;    // L2 distance to the second best (inf if none)
};

struct DescriptorIndexParams {
  int brute_force_below = 2000;  // exhaustive search when fewer train descriptors than this
  int trees = 4;                 // randomized kd-trees (FLANN)
  int checks = 64;               // leaves visited per query (FLANN); more = exact-er, slower
  unsigned seed = 0;             // kd-tree construction seed
};

class DescriptorIndex {
 public:
  explicit DescriptorIndex(const DescriptorIndexParams& params = {});
  ~DescriptorIndex();
  DescriptorIndex(DescriptorIndex&&) noexcept;
  DescriptorIndex& operator=(DescriptorIndex&&) noexcept;

  void build(const std::vector<Descriptor>& train);
  size_t size() const;

  // For each query, its k nearest train descriptors (ascending distance; fewer if the index
  // is smaller). result[q][j] has query = q.
  std::vector<std::vector<DescriptorMatch>> knn(const std::vector<Descriptor>& queries,
                                                int k) const;
  // Best match per query that passes Lowe's ratio test distance < ratio * second_distance
  // (and distance <= max_distance when > 0). Queries without such a match are omitted.
  std::vector<DescriptorMatch> match(const std::vector<Descriptor>& queries, float ratio,
                                     float max_distance = 0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Keeps only matches whose train descriptor's best match back in `queries` is the query
// (mutual best). `reverse` = index built over the queries.
std::vector<DescriptorMatch> mutualBest(const std::vector<DescriptorMatch>& forward,
                                        const DescriptorIndex& reverse,
                                        const std::vector<Descriptor>& train);

}  // namespace sigma
