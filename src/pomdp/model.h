// A discrete POMDP (and, ignoring O, a flat MDP): {S, A, Z, T, O, R, discount, b0}.
// ROS-free; sparse transition and observation matrices per action.
#pragma once
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <random>
#include <string>
#include <vector>

namespace sigma {
namespace pomdp {

using SpMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;
using Belief = Eigen::VectorXd;

struct Model {
  int num_states = 0, num_actions = 0, num_observations = 0;
  double discount = 0.95;
  std::vector<std::string> state_names, action_names, observation_names;
  std::vector<SpMat> T;  // T[a](s, s') = p(s' | s, a)
  std::vector<SpMat> O;  // O[a](s', z) = p(z | s', a)  (one column per observation)
  Eigen::MatrixXd R;     // R(s, a): expected immediate reward, E over s' and z
  Belief b0;             // initial belief

  // Derived by finalize(): Tt[a] = T[a]^T, Oc[a] = O[a] stored by column (observation), so a
  // belief update costs nnz(T_a) + nnz(O(:,z)) and memory stays O(nnz) for large |Z|.
  std::vector<SpMat> Tt;
  std::vector<Eigen::SparseMatrix<double, Eigen::ColMajor>> Oc;
  // Builds Tt/Oc; throws std::invalid_argument if the sizes are inconsistent.
  void finalize();

  double minReward() const { return R.minCoeff(); }
  double maxReward() const { return R.maxCoeff(); }

  // Belief update b^{a,z}(s') = O(a,s',z) sum_s T(s,a,s') b(s) / p(z|a,b).
  // Returns p(z|a,b); `out` is left unnormalised (all zero) if p(z|a,b) == 0.
  double updateBelief(const Belief& b, int a, int z, Belief* out) const;

  // Sampling helpers for simulation (all take the caller's seeded generator).
  int sampleState(const Belief& b, std::mt19937_64& rng) const;
  int sampleNext(int s, int a, std::mt19937_64& rng) const;
  int sampleObservation(int a, int s_next, std::mt19937_64& rng) const;
};

// Index of a name in a list, or -1.
int indexOf(const std::vector<std::string>& names, const std::string& name);

}  // namespace pomdp
}  // namespace sigma
