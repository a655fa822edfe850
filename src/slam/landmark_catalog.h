// What all particles agree on about each landmark, and data association by descriptor.
//
// Choice (DIGEST §7.3 leaves it open): a landmark's identity — its SIFT descriptor, scale,
// orientation, and when it was seen — does not depend on the pose, so it is kept once, here,
// indexed by the landmark id that every particle's SharedLandmarkMap uses for its own EKF
// estimate of the position. Correspondences are found once per frame by descriptor (kd-tree,
// Lowe ratio test, one feature per landmark) and are the same for every particle; each
// particle then gates them by its own Mahalanobis distance (outliers are capped by T_l in the
// likelihood and skipped in its EKF update). This equals the thesis' "correspondences against
// the map" because all particles' maps hold the same descriptors.
//
// The index is two-tier so that adding landmarks does not rebuild a kd-tree over 80,000
// descriptors every frame: a FLANN kd-tree over the landmarks known at the last rebuild, and an
// exhaustive index over the ones added since; it is rebuilt when the second tier exceeds
// max(rebuild_min, rebuild_fraction * first tier) (amortised O(n log n)).
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "common/descriptor_index.h"
#include "common/stereo_frame.h"

namespace sigma {
namespace slam {

struct LandmarkInfo {
  Descriptor descriptor{};
  float scale = 0, orientation = 0;
  uint32_t observations = 1;  // frames in which it was matched (1 = only when created)
  double first_seen = 0, last_seen = 0;  // stamps [s]
  int first_frame = 0, last_frame = 0;
  bool alive = true;  // false once pruned
};

struct AssociationParams {
  float ratio = 0.8f;         // Lowe ratio: best < ratio * second best
  // Reject matches with an L2 descriptor distance above this (0 = off). Descriptors within it
  // of two landmarks that fail the ratio test are "ambiguous" (not matched, not added).
  // 300 suits OpenCV SIFT bytes (unit descriptor x 512, true matches mostly below 250).
  float max_distance = 300.f;
  int rebuild_min = 1500;     // second-tier size that always triggers a kd-tree rebuild
  double rebuild_fraction = 0.25;
};

struct Association {
  std::vector<int> landmark;    // per frame feature: landmark id, or -1 (null correspondence)
  std::vector<char> ambiguous;  // per feature: near two landmarks (ratio test failed), or a
                                // landmark another feature matched better
  int matches = 0;
};

class LandmarkCatalog {
 public:
  explicit LandmarkCatalog(const AssociationParams& params = {});
  ~LandmarkCatalog();

  size_t size() const { return info_.size(); }  // ids ever created
  size_t aliveCount() const { return alive_; }
  const LandmarkInfo& info(uint32_t id) const { return info_[id]; }

  // New landmark from a frame feature; returns its id (= size() before the call).
  uint32_t add(const StereoFeature& f, double stamp, int frame);
  void markSeen(uint32_t id, double stamp, int frame);
  // Marks dead the landmarks seen in only one frame whose creation is more than `window`
  // frames before `frame` ("seen once and never again"). Returns how many.
  int prune(int frame, int window);

  // Correspondences of the frame's features with the live landmarks.
  // Brings the descriptor index up to date with add()/prune() first.
  Association associate(const std::vector<StereoFeature>& features);

 private:
  void rebuildIfNeeded();
  AssociationParams params_;
  std::vector<LandmarkInfo> info_;
  size_t alive_ = 0;
  std::vector<uint32_t> main_ids_, recent_ids_;
  DescriptorIndex main_index_, recent_index_;
  bool recent_dirty_ = false;
};

}  // namespace slam
}  // namespace sigma
