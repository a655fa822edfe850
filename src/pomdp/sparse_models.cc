#include "pomdp/sparse_models.h"

#include <algorithm>
#include <array>
#include <iomanip>
#include <queue>
#include <random>
#include <stdexcept>

#include "common/atomic_file.h"

namespace sigma {
namespace pomdp {

namespace {

using Trip = std::vector<Eigen::Triplet<double>>;

SpMat fromTriplets(int rows, int cols, const Trip& t) {
  SpMat m(rows, cols);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

}  // namespace

Model corridorPomdp(int n, double success, double discount) {
  if (n < 3) throw std::invalid_argument("corridorPomdp: need at least 3 cells");
  Model m;
  m.num_states = n + 1;  // + done
  m.num_actions = 2;
  m.num_observations = 3;
  m.discount = discount;
  const int done = n;
  for (int s = 0; s < n; ++s) m.state_names.push_back("c" + std::to_string(s));
  m.state_names.push_back("done");
  m.action_names = {"left", "right"};
  m.observation_names = {"end", "middle", "none"};
  m.R = Eigen::MatrixXd::Zero(m.num_states, 2);
  m.R.row(n - 1).setConstant(1.0);
  for (int a = 0; a < 2; ++a) {
    Trip t, o;
    for (int s = 0; s < n; ++s) {
      if (s == n - 1) { t.emplace_back(s, done, 1.0); continue; }
      const int to = std::clamp(s + (a ? 1 : -1), 0, n - 1);
      t.emplace_back(s, to, success);
      t.emplace_back(s, s, 1 - success);
    }
    t.emplace_back(done, done, 1.0);
    for (int s = 0; s < n; ++s) o.emplace_back(s, (s == 0 || s == n - 1) ? 0 : 1, 1.0);
    o.emplace_back(done, 2, 1.0);
    m.T.push_back(fromTriplets(m.num_states, m.num_states, t));
    m.O.push_back(fromTriplets(m.num_states, 3, o));
  }
  m.b0 = Eigen::VectorXd::Zero(m.num_states);
  m.b0[0] = 1.0;
  m.finalize();
  return m;
}

Model mazePomdp(const MazeOptions& opts) {
  const int W = opts.width, H = opts.height, N = W * H;
  if (W < 2 || H < 2) throw std::invalid_argument("mazePomdp: grid must be at least 2 x 2");
  std::mt19937_64 rng(opts.seed);
  const int dx[4] = {0, 1, 0, -1}, dy[4] = {-1, 0, 1, 0};  // N E S W
  // open[c][d]: passage from cell c in direction d.
  std::vector<std::array<bool, 4>> open(N, {false, false, false, false});
  auto neighbour = [&](int c, int d) {
    int x = c % W + dx[d], y = c / W + dy[d];
    return (x < 0 || y < 0 || x >= W || y >= H) ? -1 : y * W + x;
  };
  std::vector<char> seen(N, 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  while (!stack.empty()) {
    int c = stack.back();
    std::vector<int> dirs;
    for (int d = 0; d < 4; ++d) {
      int n = neighbour(c, d);
      if (n >= 0 && !seen[n]) dirs.push_back(d);
    }
    if (dirs.empty()) { stack.pop_back(); continue; }
    int d = dirs[std::uniform_int_distribution<size_t>(0, dirs.size() - 1)(rng)];
    int n = neighbour(c, d);
    open[c][d] = open[n][(d + 2) % 4] = true;
    seen[n] = 1;
    stack.push_back(n);
  }
  for (int k = 0; k < opts.extra_openings; ++k) {
    int c = std::uniform_int_distribution<int>(0, N - 1)(rng);
    int d = std::uniform_int_distribution<int>(0, 3)(rng);
    int n = neighbour(c, d);
    if (n >= 0) open[c][d] = open[n][(d + 2) % 4] = true;
  }
  // Distances from the start cell 0: the goal is the farthest cell, b0 the nearest cells.
  std::vector<int> dist(N, -1);
  std::queue<int> q;
  q.push(0);
  dist[0] = 0;
  std::vector<int> byDistance;
  while (!q.empty()) {
    int c = q.front();
    q.pop();
    byDistance.push_back(c);
    for (int d = 0; d < 4; ++d)
      if (open[c][d] && dist[neighbour(c, d)] < 0) {
        dist[neighbour(c, d)] = dist[c] + 1;
        q.push(neighbour(c, d));
      }
  }
  const int goal = byDistance.back(), done = N;
  Model m;
  m.num_states = N + 1;
  m.num_actions = 4;
  m.num_observations = 17;  // 16 wall patterns + goal (done also sees "goal")
  m.discount = opts.discount;
  for (int c = 0; c < N; ++c)
    m.state_names.push_back("x" + std::to_string(c % W) + "y" + std::to_string(c / W));
  m.state_names.push_back("done");
  m.action_names = {"north", "east", "south", "west"};
  for (int k = 0; k < 16; ++k) m.observation_names.push_back("walls" + std::to_string(k));
  m.observation_names.push_back("goal");
  m.R = Eigen::MatrixXd::Zero(m.num_states, 4);
  m.R.row(goal).setConstant(1.0);
  Trip o;
  for (int c = 0; c < N; ++c) {
    if (c == goal) { o.emplace_back(c, 16, 1.0); continue; }
    int pattern = 0;
    for (int d = 0; d < 4; ++d) pattern |= (!open[c][d]) << d;
    o.emplace_back(c, pattern, opts.obs_accuracy);
    for (int d = 0; d < 4; ++d) o.emplace_back(c, pattern ^ (1 << d), (1 - opts.obs_accuracy) / 4);
  }
  o.emplace_back(done, 16, 1.0);
  const SpMat O = fromTriplets(m.num_states, m.num_observations, o);
  for (int a = 0; a < 4; ++a) {
    Trip t;
    for (int c = 0; c < N; ++c) {
      if (c == goal) { t.emplace_back(c, done, 1.0); continue; }
      if (open[c][a]) {
        t.emplace_back(c, neighbour(c, a), opts.success);
        t.emplace_back(c, c, 1 - opts.success);
      } else {
        t.emplace_back(c, c, 1.0);
      }
    }
    t.emplace_back(done, done, 1.0);
    m.T.push_back(fromTriplets(m.num_states, m.num_states, t));
    m.O.push_back(O);
  }
  m.b0 = Eigen::VectorXd::Zero(m.num_states);
  const int k = std::clamp(opts.start_cells, 1, static_cast<int>(byDistance.size()) - 1);
  for (int i = 0; i < k; ++i) m.b0[byDistance[i]] = 1.0 / k;
  m.finalize();
  return m;
}

void writePomdp(const Model& m, std::ostream& out) {
  out << std::setprecision(17);
  out << "discount: " << m.discount << "\nvalues: reward\nstates: " << m.num_states
      << "\nactions: " << m.num_actions << "\nobservations: " << m.num_observations
      << "\nstart:";
  for (int s = 0; s < m.num_states; ++s) out << " " << m.b0[s];
  out << "\n";
  for (int a = 0; a < m.num_actions; ++a) {
    for (int s = 0; s < m.num_states; ++s)
      for (SpMat::InnerIterator it(m.T[a], s); it; ++it)
        out << "T: " << a << " : " << s << " : " << it.col() << " " << it.value() << "\n";
    for (int s = 0; s < m.num_states; ++s)
      for (SpMat::InnerIterator it(m.O[a], s); it; ++it)
        out << "O: " << a << " : " << s << " : " << it.col() << " " << it.value() << "\n";
    for (int s = 0; s < m.num_states; ++s)
      if (m.R(s, a) != 0) out << "R: " << a << " : " << s << " : * : * " << m.R(s, a) << "\n";
  }
}

void writePomdpFile(const Model& m, const std::string& path) {
  AtomicFile f(path);
  writePomdp(m, f.stream());
  f.commit();
}

}  // namespace pomdp
}  // namespace sigma
