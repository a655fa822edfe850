#include "common/landmark.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "common/atomic_file.h"

namespace sigma {
namespace {

template <typename T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
bool get(std::istream& i, T* v) {
  return static_cast<bool>(i.read(reinterpret_cast<char*>(v), sizeof(T)));
}

}  // namespace

void writeLandmarks(const std::string& path, const std::vector<Landmark>& lms) {
  AtomicFile f(path);
  auto& o = f.stream();
  o.write("SGLM", 4);
  put(o, kLandmarkFileVersion);
  put(o, static_cast<uint64_t>(lms.size()));
  for (const auto& l : lms) {
    for (int k = 0; k < 3; ++k) put(o, l.P[k]);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) put(o, l.C(r, c));
    put(o, l.scale);
    put(o, l.orientation);
    o.write(reinterpret_cast<const char*>(l.descriptor.data()), 128);
    put(o, l.observations);
    put(o, l.last_seen);
  }
  f.commit();
}

std::vector<Landmark> readLandmarks(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("landmark map '" + path + "' does not exist or is unreadable");
  char magic[4];
  uint32_t version = 0;
  uint64_t count = 0;
  if (!in.read(magic, 4) || std::memcmp(magic, "SGLM", 4) != 0)
    throw std::runtime_error("landmark map '" + path + "' is not a sigma_robot landmark file "
                             "(bad magic, expected 'SGLM')");
  if (!get(in, &version) || version != kLandmarkFileVersion)
    throw std::runtime_error("landmark map '" + path + "' has version " + std::to_string(version) +
                             ", this build reads version " + std::to_string(kLandmarkFileVersion));
  if (!get(in, &count)) throw std::runtime_error("landmark map '" + path + "' is truncated (no count)");
  constexpr uint64_t kRecord = 12 * 8 + 4 + 4 + 128 + 4 + 8;
  in.seekg(0, std::ios::end);
  const uint64_t size = static_cast<uint64_t>(in.tellg());
  if (size != 16 + count * kRecord)
    throw std::runtime_error("landmark map '" + path + "' is truncated or corrupt: " +
                             std::to_string(count) + " landmarks need " +
                             std::to_string(16 + count * kRecord) + " bytes, file has " +
                             std::to_string(size));
  in.seekg(16);
  std::vector<Landmark> lms(count);
  for (uint64_t i = 0; i < count; ++i) {
    Landmark& l = lms[i];
    for (int k = 0; k < 3; ++k) get(in, &l.P[k]);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) get(in, &l.C(r, c));
    get(in, &l.scale);
    get(in, &l.orientation);
    in.read(reinterpret_cast<char*>(l.descriptor.data()), 128);
    get(in, &l.observations);
    get(in, &l.last_seen);
    if (!l.P.allFinite() || !l.C.allFinite() || l.C.llt().info() != Eigen::Success)
      throw std::runtime_error("landmark map '" + path + "': landmark " + std::to_string(i) +
                               " has a non-finite position or a covariance that is not "
                               "positive definite");
  }
  if (!in) throw std::runtime_error("landmark map '" + path + "': read error");
  return lms;
}

}  // namespace sigma
