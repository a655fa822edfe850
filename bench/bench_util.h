// Small helpers shared by the C++ benches (header-only, bench/ only).
#pragma once
#include <cstdlib>
#include <ctime>
#include <vector>

#include <Eigen/Geometry>

namespace sigma {
namespace bench {

// CPU time of this process [ms], summed over threads: the total work (robust to other load on
// a shared machine), next to the wall time a robot waits for.
inline double cpuMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// "100,500,5000" -> {100, 500, 5000}.
inline std::vector<int> parseList(const char* s) {
  std::vector<int> out;
  for (const char* p = s; *p;) {
    out.push_back(std::atoi(p));
    while (*p && *p != ',') ++p;
    if (*p == ',') ++p;
  }
  return out;
}

// Bit-identical particle poses (the 1-thread vs 2-thread checks of the benches).
inline bool identical(const std::vector<Eigen::Isometry3d>& a,
                      const std::vector<Eigen::Isometry3d>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (!(a[i].matrix().array() == b[i].matrix().array()).all()) return false;
  return true;
}

}  // namespace bench
}  // namespace sigma
