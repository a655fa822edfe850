#include "slam/landmark_catalog.h"

#include <algorithm>
#include <limits>

namespace sigma {
namespace slam {

LandmarkCatalog::LandmarkCatalog(const AssociationParams& params) : params_(params) {}
LandmarkCatalog::~LandmarkCatalog() = default;

uint32_t LandmarkCatalog::add(const StereoFeature& f, double stamp, int frame) {
  LandmarkInfo li;
  li.descriptor = f.descriptor;
  li.scale = f.scale;
  li.orientation = f.orientation;
  li.first_seen = li.last_seen = stamp;
  li.first_frame = li.last_frame = frame;
  const uint32_t id = static_cast<uint32_t>(info_.size());
  info_.push_back(li);
  ++alive_;
  recent_ids_.push_back(id);
  recent_dirty_ = true;
  return id;
}

void LandmarkCatalog::markSeen(uint32_t id, double stamp, int frame) {
  LandmarkInfo& li = info_[id];
  if (li.last_frame != frame || li.observations == 0) ++li.observations;
  li.last_seen = stamp;
  li.last_frame = frame;
}

int LandmarkCatalog::prune(int frame, int window) {
  // Ids are in creation order in both tiers, so only their tails (landmarks created in the
  // last window + 1 frames) can be tentative and expiring.
  int pruned = 0;
  auto visit = [&](const std::vector<uint32_t>& ids) {
    for (auto it = ids.rbegin(); it != ids.rend(); ++it) {
      LandmarkInfo& li = info_[*it];
      if (frame - li.first_frame > window + 1) break;  // ids are in creation order
      if (li.alive && li.observations <= 1 && frame - li.first_frame > window) {
        li.alive = false;
        --alive_;
        ++pruned;
      }
    }
  };
  visit(recent_ids_);
  visit(main_ids_);
  if (pruned) recent_dirty_ = true;
  return pruned;
}

void LandmarkCatalog::rebuildIfNeeded() {
  const size_t threshold = std::max<size_t>(
      params_.rebuild_min, static_cast<size_t>(params_.rebuild_fraction * main_ids_.size()));
  if (recent_ids_.size() > threshold) {
    std::vector<uint32_t> ids;
    ids.reserve(main_ids_.size() + recent_ids_.size());
    for (uint32_t id : main_ids_)
      if (info_[id].alive) ids.push_back(id);
    for (uint32_t id : recent_ids_)
      if (info_[id].alive) ids.push_back(id);
    main_ids_.swap(ids);
    recent_ids_.clear();
    std::vector<Descriptor> d;
    d.reserve(main_ids_.size());
    for (uint32_t id : main_ids_) d.push_back(info_[id].descriptor);
    main_index_.build(d);
    recent_dirty_ = true;
  }
  if (recent_dirty_) {
    std::vector<uint32_t> ids;
    for (uint32_t id : recent_ids_)
      if (info_[id].alive) ids.push_back(id);
    recent_ids_.swap(ids);
    std::vector<Descriptor> d;
    d.reserve(recent_ids_.size());
    for (uint32_t id : recent_ids_) d.push_back(info_[id].descriptor);
    recent_index_.build(d);
    recent_dirty_ = false;
  }
}

Association LandmarkCatalog::associate(const std::vector<StereoFeature>& features) {
  rebuildIfNeeded();
  Association a;
  a.landmark.assign(features.size(), -1);
  a.ambiguous.assign(features.size(), 0);
  if (features.empty() || alive_ == 0) return a;
  std::vector<Descriptor> q;
  q.reserve(features.size());
  for (const auto& f : features) q.push_back(f.descriptor);
  // Up to 3 neighbours per tier: dead landmarks still in the main kd-tree are skipped.
  const auto from_main = main_index_.size() ? main_index_.knn(q, 3)
                                            : std::vector<std::vector<DescriptorMatch>>();
  const auto from_recent = recent_index_.size() ? recent_index_.knn(q, 2)
                                                : std::vector<std::vector<DescriptorMatch>>();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::vector<float> best_dist(features.size(), kInf);
  for (size_t i = 0; i < q.size(); ++i) {
    float d1 = kInf, d2 = kInf;
    int id1 = -1;
    auto consider = [&](float d, uint32_t id) {
      if (!info_[id].alive) return;
      if (d < d1) {
        d2 = d1;
        d1 = d;
        id1 = static_cast<int>(id);
      } else if (d < d2) {
        d2 = d;
      }
    };
    if (!from_main.empty())
      for (const auto& m : from_main[i]) consider(m.distance, main_ids_[m.train]);
    if (!from_recent.empty())
      for (const auto& m : from_recent[i]) consider(m.distance, recent_ids_[m.train]);
    if (id1 < 0) continue;
    if (params_.max_distance > 0 && d1 > params_.max_distance) continue;
    if (d1 < params_.ratio * d2) {
      a.landmark[i] = id1;
      best_dist[i] = d1;
    } else if (params_.max_distance > 0) {
      a.ambiguous[i] = 1;  // close to two or more landmarks: neither matched nor added
    }
  }
  // One feature per landmark: keep the closest descriptor.
  std::vector<int> owner;
  std::vector<std::pair<int, int>> by_id;  // (landmark, feature)
  for (size_t i = 0; i < q.size(); ++i)
    if (a.landmark[i] >= 0) by_id.push_back({a.landmark[i], static_cast<int>(i)});
  std::sort(by_id.begin(), by_id.end());
  for (size_t k = 0; k < by_id.size();) {
    size_t e = k;
    int keep = by_id[k].second;
    while (e < by_id.size() && by_id[e].first == by_id[k].first) {
      if (best_dist[by_id[e].second] < best_dist[keep]) keep = by_id[e].second;
      ++e;
    }
    for (size_t j = k; j < e; ++j)
      if (by_id[j].second != keep) {
        a.landmark[by_id[j].second] = -1;
        a.ambiguous[by_id[j].second] = 1;
      }
    k = e;
  }
  for (int l : a.landmark) a.matches += l >= 0;
  return a;
}

}  // namespace slam
}  // namespace sigma
