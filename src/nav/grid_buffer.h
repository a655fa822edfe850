// A heap array of a trivially copyable type for the grid planners' per-cell state, aligned to
// 2 MB and advised to transparent huge pages (Linux, THP in `madvise` mode): a search on a
// 2000 x 2000 grid reads three rows 16-32 kB apart per expansion, and with 4 kB pages nearly
// every row is a TLB miss. Contents are uninitialised after resize().
#pragma once
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <type_traits>

namespace sigma {
namespace nav {

// `bytes` of memory on a 2 MB boundary (rounded up to 2 MB), huge pages advised; throws
// std::bad_alloc if none.
void* allocGridMemory(size_t bytes);

template <class T>
class GridBuffer {
  static_assert(std::is_trivially_copyable<T>::value, "GridBuffer holds plain data");

 public:
  size_t size() const { return n_; }
  T* data() { return p_.get(); }
  const T* data() const { return p_.get(); }
  T& operator[](size_t i) { return p_.get()[i]; }
  // Reallocates if the size changes (then returns true; the contents are uninitialised).
  bool resize(size_t n) {
    if (n == n_) return false;
    p_.reset(n ? static_cast<T*>(allocGridMemory(n * sizeof(T))) : nullptr);
    n_ = n;
    return true;
  }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T, Free> p_;
  size_t n_ = 0;
};

}  // namespace nav
}  // namespace sigma
