// A piecewise-linear convex value function / policy: a set of alpha-vectors, each tagged with
// the action that starts its conditional plan. V(b) = max_i b.alpha_i, pi(b) = action of the
// maximising vector. Read/written in pomdp-solve's `.alpha` format: for every vector an action
// line (0-based index), a line of |S| values, then a blank line.
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace sigma {
namespace pomdp {

struct AlphaVector {
  int action = 0;
  Eigen::VectorXd values;
};

class ValueFunction {
 public:
  ValueFunction() = default;
  explicit ValueFunction(std::vector<AlphaVector> v) : alphas_(std::move(v)) {}

  const std::vector<AlphaVector>& alphas() const { return alphas_; }
  std::vector<AlphaVector>& alphas() { return alphas_; }
  size_t size() const { return alphas_.size(); }
  bool empty() const { return alphas_.empty(); }
  int numStates() const { return alphas_.empty() ? 0 : static_cast<int>(alphas_[0].values.size()); }

  // Index of the maximising vector at b (throws std::logic_error if empty or b has wrong size).
  int bestIndex(const Eigen::VectorXd& b) const;
  double value(const Eigen::VectorXd& b) const;
  int action(const Eigen::VectorXd& b) const { return alphas_[bestIndex(b)].action; }

  // Writes the .alpha file atomically (temp file + rename); full double precision.
  void write(const std::string& path) const;
  // Reads a .alpha file; errors name the file, line and token. If num_states > 0 every vector
  // must have that length; num_actions > 0 bounds the action indices.
  static ValueFunction read(const std::string& path, int num_states = 0, int num_actions = 0);
  static ValueFunction parse(const std::string& text, const std::string& source,
                             int num_states = 0, int num_actions = 0);

 private:
  std::vector<AlphaVector> alphas_;
};

}  // namespace pomdp
}  // namespace sigma
