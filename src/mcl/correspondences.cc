#include "mcl/correspondences.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/parallel_for.h"

namespace sigma {
namespace mcl {

std::vector<Correspondence> findCorrespondences(const LandmarkMap& map, const StereoFrame& frame,
                                                const CorrespondenceParams& params) {
  std::vector<Descriptor> queries;
  std::vector<int> feature_of;
  size_t bad = 0;
  for (size_t j = 0; j < frame.features.size(); ++j) {
    const auto& f = frame.features[j];
    if (!f.P.allFinite() || f.P.z() <= 0) {
      ++bad;
      continue;
    }
    if (f.P.z() > params.max_depth || !f.C.allFinite()) continue;
    queries.push_back(f.descriptor);
    feature_of.push_back(static_cast<int>(j));
  }
  if (!frame.features.empty() && 2 * bad > frame.features.size())
    throw std::runtime_error(
        "sigma_mcl: " + std::to_string(bad) + " of " + std::to_string(frame.features.size()) +
        " stereo features (stamp " + std::to_string(frame.stamp) + ") are behind the camera or "
        "non-finite: the features are not in the left camera optical frame (z forward)");
  std::vector<Correspondence> out;
  if (queries.empty()) return out;
  // The kd-tree search is read-only: split the queries into one chunk per thread (results are
  // concatenated in chunk order, so the outcome does not depend on the thread count).
  const int chunks = resolveThreads(params.threads, static_cast<int>(queries.size()), 32);
  std::vector<std::vector<DescriptorMatch>> part(chunks);
  parallelFor(chunks, chunks, 1, [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k) {
      const size_t b = queries.size() * k / chunks, e = queries.size() * (k + 1) / chunks;
      const std::vector<Descriptor> q(queries.begin() + b, queries.begin() + e);
      part[k] = map.index().match(q, params.ratio, params.max_distance);
      for (auto& m : part[k]) m.query += static_cast<int>(b);
    }
  });
  std::vector<DescriptorMatch> matches;
  for (const auto& v : part) matches.insert(matches.end(), v.begin(), v.end());
  std::stable_sort(matches.begin(), matches.end(),
            [](const DescriptorMatch& a, const DescriptorMatch& b) { return a.distance < b.distance; });
  // One view feature per landmark (the closest key wins).
  std::vector<char> used(map.size(), 0);
  for (const auto& m : matches) {
    if (static_cast<int>(out.size()) >= params.max_correspondences) break;
    if (used[m.train]) continue;
    used[m.train] = 1;
    Correspondence c;
    c.feature = feature_of[m.query];
    c.landmark = m.train;
    const auto& f = frame.features[c.feature];
    c.P_obs = f.P;
    c.C_obs = f.C;
    c.P_map = map[m.train].P;
    c.C_map = map[m.train].C;
    c.distance = m.distance;
    out.push_back(c);
  }
  return out;
}

}  // namespace mcl
}  // namespace sigma
