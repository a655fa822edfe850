// std::vector storage for the ADD manager's big arrays (unique table, operation cache, nodes).
#pragma once
#include <cstddef>
#include <vector>

namespace sigma {
namespace dd {

// std::vector allocator for the manager's big arrays (unique table, operation cache, nodes):
// blocks of >= 2 MB are 2 MB aligned and marked for transparent huge pages (madvise), so the
// random probes of the hash tables miss the TLB far less often; smaller blocks use malloc.
void* hugeAlloc(std::size_t bytes);
void hugeFree(void* p, std::size_t bytes);
template <class T>
struct HugeAllocator {
  using value_type = T;
  HugeAllocator() = default;
  template <class U>
  HugeAllocator(const HugeAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(hugeAlloc(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) { hugeFree(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const HugeAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const HugeAllocator<U>&) const { return false; }
};
template <class T>
using HugeVector = std::vector<T, HugeAllocator<T>>;

}  // namespace dd
}  // namespace sigma
