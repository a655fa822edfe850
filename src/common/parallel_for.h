// Minimal deterministic parallel-for for the filters' per-frame loops (sigma-MCL: map search,
// candidate fits, particle weights; sigma-SLAM: particle weights, landmark EKFs): [0, n) is cut into `threads` contiguous chunks, chunk 0 runs on the
// calling thread, the others on short-lived std::threads that are joined before returning.
// Threads that sleep instead of spinning (unlike an OpenMP team with the default active wait
// policy, which on the shared 2-core VM tripled the update time), and the result never depends
// on the thread count as long as `fn` only writes its own indices.
#pragma once
#include <algorithm>
#include <thread>
#include <vector>

namespace sigma {

// threads <= 0: std::thread::hardware_concurrency(). Chunks smaller than `min_chunk` items are
// not worth a thread (creating one costs ~20-50 us).
inline int resolveThreads(int threads, int n, int min_chunk) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, std::min(threads, n / std::max(1, min_chunk)));
}

// fn(begin, end) for consecutive chunks of [0, n).
template <class Fn>
void parallelFor(int n, int threads, int min_chunk, const Fn& fn) {
  const int t = resolveThreads(threads, n, min_chunk);
  if (t <= 1) {
    if (n > 0) fn(0, n);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(t - 1);
  for (int k = 1; k < t; ++k)
    pool.emplace_back([&fn, n, t, k] { fn(static_cast<int>(static_cast<long>(n) * k / t),
                                          static_cast<int>(static_cast<long>(n) * (k + 1) / t)); });
  fn(0, static_cast<int>(n / t));
  for (auto& th : pool) th.join();
}

}  // namespace sigma
