#include "slam/shared_landmark_map.h"

#include <stdexcept>
#include <string>
#include <unordered_set>

namespace sigma {
namespace slam {

struct SharedLandmarkMap::Leaf {
  LandmarkEstimate items[kFan];
};
struct SharedLandmarkMap::Inner {
  std::shared_ptr<void> child[kFan];
};

namespace {

template <typename Node>
Node* as(const std::shared_ptr<void>& p) {
  return static_cast<Node*>(p.get());
}

}  // namespace

const LandmarkEstimate& SharedLandmarkMap::get(uint32_t id) const {
  if (id >= size_)
    throw std::out_of_range("SharedLandmarkMap::get: id " + std::to_string(id) + " >= size " +
                            std::to_string(size_));
  const std::shared_ptr<void>* p = &root_;
  for (int level = depth_; level > 0; --level)
    p = &as<Inner>(*p)->child[(id >> (level * kBits)) & (kFan - 1)];
  return as<Leaf>(*p)->items[id & (kFan - 1)];
}

LandmarkEstimate& SharedLandmarkMap::mutate(uint32_t id) {
  if (id >= size_)
    throw std::out_of_range("SharedLandmarkMap::mutate: id " + std::to_string(id) +
                            " >= size " + std::to_string(size_));
  std::shared_ptr<void>* p = &root_;
  for (int level = depth_; level >= 0; --level) {
    // *p is owned by a node that is already private to this map (or is our root), so its
    // reference count tells whether any other map shares the node it points to.
    if (level > 0) {
      if (!*p) *p = std::make_shared<Inner>();
      else if (p->use_count() > 1) *p = std::make_shared<Inner>(*as<Inner>(*p));
      p = &as<Inner>(*p)->child[(id >> (level * kBits)) & (kFan - 1)];
    } else {
      if (!*p) *p = std::make_shared<Leaf>();
      else if (p->use_count() > 1) *p = std::make_shared<Leaf>(*as<Leaf>(*p));
    }
  }
  return as<Leaf>(*p)->items[id & (kFan - 1)];
}

void SharedLandmarkMap::push_back(const LandmarkEstimate& e) {
  if (size_ >= (1ull << 31)) throw std::length_error("SharedLandmarkMap: too many landmarks");
  const size_t capacity = size_t(1) << (kBits * (depth_ + 1));
  if (!root_) {
    root_ = std::make_shared<Leaf>();
  } else if (size_ == capacity) {
    auto inner = std::make_shared<Inner>();
    inner->child[0] = root_;
    root_ = inner;
    ++depth_;
  }
  ++size_;
  mutate(static_cast<uint32_t>(size_ - 1)) = e;
}

size_t SharedLandmarkMap::uniqueBytes(const std::vector<const SharedLandmarkMap*>& maps) {
  std::unordered_set<const void*> seen;
  size_t bytes = 0;
  struct Item {
    const std::shared_ptr<void>* p;
    int level;
  };
  std::vector<Item> stack;
  for (const SharedLandmarkMap* m : maps) {
    if (m->root_) stack.push_back({&m->root_, m->depth_});
    while (!stack.empty()) {
      Item it = stack.back();
      stack.pop_back();
      if (!seen.insert(it.p->get()).second) continue;
      if (it.level == 0) {
        bytes += sizeof(Leaf);
      } else {
        bytes += sizeof(Inner);
        for (const auto& c : as<Inner>(*it.p)->child)
          if (c) stack.push_back({&c, it.level - 1});
      }
    }
  }
  return bytes;
}

}  // namespace slam
}  // namespace sigma
