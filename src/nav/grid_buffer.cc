#include "nav/grid_buffer.h"

#include <new>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace sigma {
namespace nav {

void* allocGridMemory(size_t bytes) {
  constexpr size_t kHuge = size_t(2) << 20;
  const size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
  void* p = std::aligned_alloc(kHuge, rounded);
  if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without THP the memory still works
#endif
  return p;
}

}  // namespace nav
}  // namespace sigma
