#include "common/descriptor_index.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>

#include <Eigen/Core>
#include <opencv2/flann.hpp>

namespace sigma {
namespace {

using RowMatrixf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

RowMatrixf toMatrix(const std::vector<Descriptor>& d) {
  RowMatrixf m(d.size(), 128);
  for (size_t i = 0; i < d.size(); ++i)
    for (int j = 0; j < 128; ++j) m(i, j) = d[i][j];
  return m;
}

// cv::flann draws its kd-tree split dimensions from std::rand(); serialise and seed it.
std::mutex g_flann_rand_mutex;

}  // namespace

struct DescriptorIndex::Impl {
  DescriptorIndexParams params;
  RowMatrixf train;            // n x 128
  Eigen::VectorXf train_norm;  // |t|^2
  cv::Mat train_cv;            // view of `train` for FLANN
  std::unique_ptr<cv::flann::Index> flann;
};

DescriptorIndex::DescriptorIndex(const DescriptorIndexParams& params) : impl_(new Impl) {
  impl_->params = params;
}
DescriptorIndex::~DescriptorIndex() = default;
DescriptorIndex::DescriptorIndex(DescriptorIndex&&) noexcept = default;
DescriptorIndex& DescriptorIndex::operator=(DescriptorIndex&&) noexcept = default;

size_t DescriptorIndex::size() const { return static_cast<size_t>(impl_->train.rows()); }

void DescriptorIndex::build(const std::vector<Descriptor>& train) {
  impl_->flann.reset();
  impl_->train = toMatrix(train);
  impl_->train_norm = impl_->train.rowwise().squaredNorm();
  if (static_cast<int>(train.size()) >= impl_->params.brute_force_below && !train.empty()) {
    impl_->train_cv = cv::Mat(impl_->train.rows(), 128, CV_32F, impl_->train.data());
    std::lock_guard<std::mutex> lock(g_flann_rand_mutex);
    std::srand(impl_->params.seed);
    impl_->flann.reset(new cv::flann::Index(
        impl_->train_cv, cv::flann::KDTreeIndexParams(impl_->params.trees),
        cvflann::FLANN_DIST_L2));
  }
}

std::vector<std::vector<DescriptorMatch>> DescriptorIndex::knn(
    const std::vector<Descriptor>& queries, int k) const {
  std::vector<std::vector<DescriptorMatch>> out(queries.size());
  const int n = static_cast<int>(size());
  k = std::min(k, n);
  if (queries.empty() || k <= 0) return out;
  RowMatrixf q = toMatrix(queries);
  if (!impl_->flann) {
    // Exhaustive: |q - t|^2 = |q|^2 + |t|^2 - 2 q.t, one matrix product.
    const Eigen::VectorXf qn = q.rowwise().squaredNorm();
    const RowMatrixf dots = q * impl_->train.transpose();
    // The k smallest (distance, index) pairs of each row by one insertion pass (k is small:
    // 1-3 here), the same order a full sort with index tie-break gives.
    std::vector<int> best(k);
    std::vector<float> best_d2(k);
    Eigen::VectorXf d2(n);
    for (size_t i = 0; i < queries.size(); ++i) {
      d2 = (impl_->train_norm.array() + qn[i]).matrix() - 2.0f * dots.row(i).transpose();
      int filled = 0;
      for (int j = 0; j < n; ++j) {
        const float v = d2[j];
        if (filled == k && !(v < best_d2[k - 1])) continue;  // ties keep the lower index
        int pos = filled < k ? filled++ : k - 1;
        while (pos > 0 && v < best_d2[pos - 1]) {
          best_d2[pos] = best_d2[pos - 1];
          best[pos] = best[pos - 1];
          --pos;
        }
        best_d2[pos] = v;
        best[pos] = j;
      }
      out[i].reserve(k);
      for (int j = 0; j < k; ++j)
        out[i].push_back({static_cast<int>(i), best[j], std::sqrt(std::max(0.0f, best_d2[j])), 0});
    }
  } else {
    cv::Mat qcv(q.rows(), 128, CV_32F, q.data());
    cv::Mat indices(q.rows(), k, CV_32S), dists(q.rows(), k, CV_32F);
    impl_->flann->knnSearch(qcv, indices, dists, k, cv::flann::SearchParams(impl_->params.checks));
    for (int i = 0; i < q.rows(); ++i)
      for (int j = 0; j < k; ++j) {
        const int t = indices.at<int>(i, j);
        if (t < 0 || t >= n) continue;
        out[i].push_back({i, t, std::sqrt(std::max(0.0f, dists.at<float>(i, j))), 0});
      }
  }
  for (auto& v : out)
    for (size_t j = 0; j < v.size(); ++j)
      v[j].second_distance = j + 1 < v.size() ? v[j + 1].distance
                                              : std::numeric_limits<float>::infinity();
  return out;
}

std::vector<DescriptorMatch> DescriptorIndex::match(const std::vector<Descriptor>& queries,
                                                    float ratio, float max_distance) const {
  std::vector<DescriptorMatch> out;
  for (const auto& v : knn(queries, 2)) {
    if (v.empty()) continue;
    const DescriptorMatch& m = v.front();
    if (max_distance > 0 && m.distance > max_distance) continue;
    if (m.distance < ratio * m.second_distance) out.push_back(m);
  }
  return out;
}

std::vector<DescriptorMatch> mutualBest(const std::vector<DescriptorMatch>& forward,
                                        const DescriptorIndex& reverse,
                                        const std::vector<Descriptor>& train) {
  std::vector<Descriptor> back_queries;
  back_queries.reserve(forward.size());
  for (const auto& m : forward) back_queries.push_back(train[m.train]);
  const auto back = reverse.knn(back_queries, 1);
  std::vector<DescriptorMatch> out;
  for (size_t i = 0; i < forward.size(); ++i)
    if (!back[i].empty() && back[i][0].train == forward[i].query) out.push_back(forward[i]);
  return out;
}

}  // namespace sigma
