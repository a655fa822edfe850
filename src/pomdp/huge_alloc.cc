// Allocation for the ADD manager's big arrays (huge_alloc.h).
#include "pomdp/huge_alloc.h"

#include <sys/mman.h>

#include <cstdlib>
#include <mutex>
#include <new>
#include <utility>
#include <vector>

namespace sigma {
namespace dd {

namespace {
constexpr size_t kHugePage = size_t(2) << 20;
}  // namespace

namespace {
// Freed huge blocks are kept (up to kPoolBlocks) and handed out again for the same rounded
// size: the manager reallocates its tables at every collection, and faulting fresh huge pages
// in (the kernel zeroes each) would cost more than the TLB misses they save.
constexpr size_t kPoolBlocks = 8;
struct Pool {
  std::mutex mu;
  std::vector<std::pair<void*, size_t>> blocks;
};
Pool& pool() {  // never destroyed: managers may outlive static destructors
  static Pool* p = new Pool;
  return *p;
}
size_t roundHuge(size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }
}  // namespace

void* hugeAlloc(size_t bytes) {
  if (bytes < kHugePage) {
    void* p = std::malloc(bytes ? bytes : 1);
    if (!p) throw std::bad_alloc();
    return p;
  }
  const size_t len = roundHuge(bytes);
  {
    Pool& pl = pool();
    std::lock_guard<std::mutex> lock(pl.mu);
    for (size_t i = 0; i < pl.blocks.size(); ++i)
      if (pl.blocks[i].second == len) {
        void* p = pl.blocks[i].first;
        pl.blocks.erase(pl.blocks.begin() + i);
        return p;
      }
  }
  void* p = nullptr;
  if (posix_memalign(&p, kHugePage, len) != 0) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  madvise(p, len, MADV_HUGEPAGE);  // a hint: ignored where THP is off
#endif
  return p;
}

void hugeFree(void* p, size_t bytes) {
  if (bytes >= kHugePage) {
    Pool& pl = pool();
    std::lock_guard<std::mutex> lock(pl.mu);
    pl.blocks.push_back({p, roundHuge(bytes)});
    if (pl.blocks.size() <= kPoolBlocks) return;
    p = pl.blocks.front().first;  // the oldest goes back to the system
    pl.blocks.erase(pl.blocks.begin());
  }
  std::free(p);
}

}  // namespace dd
}  // namespace sigma
