// Wall-clock timing of a code section in milliseconds (steady clock).
#pragma once
#include <chrono>

namespace sigma {

inline double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace sigma
