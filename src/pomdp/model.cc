#include "pomdp/model.h"

#include <stdexcept>

namespace sigma {
namespace pomdp {

void Model::finalize() {
  if (num_states <= 0 || num_actions <= 0 || num_observations <= 0)
    throw std::invalid_argument("pomdp model: states/actions/observations must be > 0");
  if (static_cast<int>(T.size()) != num_actions || static_cast<int>(O.size()) != num_actions)
    throw std::invalid_argument("pomdp model: need one T and one O matrix per action");
  if (R.rows() != num_states || R.cols() != num_actions || b0.size() != num_states)
    throw std::invalid_argument("pomdp model: R must be |S|x|A| and b0 of size |S|");
  Tt.assign(num_actions, SpMat());
  Oc.assign(num_actions, Eigen::SparseMatrix<double, Eigen::ColMajor>());
  for (int a = 0; a < num_actions; ++a) {
    if (T[a].rows() != num_states || T[a].cols() != num_states || O[a].rows() != num_states ||
        O[a].cols() != num_observations)
      throw std::invalid_argument("pomdp model: T/O matrix of action " + std::to_string(a) +
                                  " has the wrong size");
    Tt[a] = SpMat(T[a].transpose());
    Oc[a] = O[a];
    Oc[a].makeCompressed();
  }
}

double Model::updateBelief(const Belief& b, int a, int z, Belief* out) const {
  const Eigen::VectorXd y = Tt[a] * b;  // predicted p(s' | b, a)
  out->setZero(num_states);
  for (Eigen::SparseMatrix<double, Eigen::ColMajor>::InnerIterator it(Oc[a], z); it; ++it)
    (*out)[it.row()] = y[it.row()] * it.value();
  const double p = out->sum();
  if (p > 0) *out /= p;
  return p;
}

static int sampleRow(const SpMat& m, int row, std::mt19937_64& rng, const char* what) {
  double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng), acc = 0;
  int last = -1;
  for (SpMat::InnerIterator it(m, row); it; ++it) {
    acc += it.value();
    last = it.col();
    if (u < acc) return last;
  }
  if (last < 0) throw std::logic_error(std::string("pomdp: empty ") + what + " row");
  return last;  // rounding: the sum was slightly below 1
}

int Model::sampleState(const Belief& b, std::mt19937_64& rng) const {
  double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng) * b.sum(), acc = 0;
  int last = 0;
  for (int s = 0; s < b.size(); ++s) {
    if (b[s] <= 0) continue;
    acc += b[s];
    last = s;
    if (u < acc) return s;
  }
  return last;
}

int Model::sampleNext(int s, int a, std::mt19937_64& rng) const {
  return sampleRow(T[a], s, rng, "transition");
}

int Model::sampleObservation(int a, int s_next, std::mt19937_64& rng) const {
  return sampleRow(O[a], s_next, rng, "observation");
}

int indexOf(const std::vector<std::string>& names, const std::string& name) {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace pomdp
}  // namespace sigma
