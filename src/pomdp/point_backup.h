// The point-based Bellman backup of one belief against an alpha-vector set (shared by Perseus
// and HSVI): backup(b, V) = argmax over the vectors g_a = R(:,a) + g sum_z T_a diag(O_a(:,z))
// alpha_{i*(a,z)}, with i*(a,z) the vector of V best at the projected belief.
#pragma once
#include <vector>

#include "pomdp/belief_set.h"
#include "pomdp/model.h"
#include "pomdp/value_function.h"

namespace sigma {
namespace pomdp {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The point-based backup of one belief against the alpha-set stored row-wise in At (S x |V|):
// b.g^i_{a,z} = (b^T T_a diag(O_a(:,z))) alpha_i is evaluated for all i at once from the
// sparse projected belief, so the cost follows the belief's support, not |S|. At may have
// spare columns beyond V.size() (only the first V.size() are read).
class PointBackup {
 public:
  explicit PointBackup(const Model& m)
      : m_(m), y_(Eigen::VectorXd::Zero(m.num_states)), mark_(m.num_states, 0) {}

  // The backed-up vector at b (its action: the best one-step lookahead action at b).
  AlphaVector operator()(const SparseBelief& b, const RowMat& At,
                         const std::vector<AlphaVector>& V);
  // The alpha-set V stored column-wise (S x |V|), what operator() takes.
  static RowMat columns(const std::vector<AlphaVector>& V);

 private:
  const Model& m_;
  Eigen::VectorXd y_;
  std::vector<char> mark_;
  std::vector<int> touched_, choice_;
  RowMat scores_;
  Eigen::VectorXd pz_;
};

}  // namespace pomdp
}  // namespace sigma
