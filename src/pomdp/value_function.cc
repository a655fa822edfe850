#include "pomdp/value_function.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.h"

namespace sigma {
namespace pomdp {

int ValueFunction::bestIndex(const Eigen::VectorXd& b) const {
  if (alphas_.empty()) throw std::logic_error("ValueFunction: no alpha-vectors");
  if (b.size() != alphas_[0].values.size())
    throw std::logic_error("ValueFunction: belief has " + std::to_string(b.size()) +
                           " entries, alpha-vectors " + std::to_string(alphas_[0].values.size()));
  // Sparse beliefs (e.g. Tag's, with the robot's cell known) only touch their support.
  std::vector<int> nz;
  for (int s = 0; s < b.size(); ++s)
    if (b[s] != 0) nz.push_back(s);
  const bool sparse = nz.size() * 4 < static_cast<size_t>(b.size());
  int best = 0;
  double bv = -HUGE_VAL;
  for (size_t i = 0; i < alphas_.size(); ++i) {
    double v = 0;
    if (sparse) {
      const Eigen::VectorXd& a = alphas_[i].values;
      for (int s : nz) v += b[s] * a[s];
    } else {
      v = b.dot(alphas_[i].values);
    }
    if (v > bv) { bv = v; best = static_cast<int>(i); }
  }
  return best;
}

double ValueFunction::value(const Eigen::VectorXd& b) const {
  return b.dot(alphas_[bestIndex(b)].values);
}

void ValueFunction::write(const std::string& path) const {
  AtomicFile f(path);
  auto& os = f.stream();
  os << std::setprecision(17);
  for (const auto& a : alphas_) {
    os << a.action << "\n";
    for (int s = 0; s < a.values.size(); ++s) os << (s ? " " : "") << a.values[s];
    os << "\n\n";
  }
  f.commit();
}

ValueFunction ValueFunction::parse(const std::string& text, const std::string& source,
                                   int num_states, int num_actions) {
  // Vectors are separated by blank lines; within a block the first token is the action and the
  // remaining tokens (on any number of lines) are the values.
  std::vector<AlphaVector> out;
  std::istringstream in(text);
  std::string line;
  int lineno = 0, block_line = 0;
  std::vector<std::string> tokens;
  std::vector<int> token_lines;
  auto fail = [&](int ln, const std::string& tok, const std::string& what) {
    throw std::runtime_error(source + ":" + std::to_string(ln) + ": at token '" + tok + "': " +
                             what);
  };
  auto flush = [&]() {
    if (tokens.empty()) return;
    char* end = nullptr;
    long act = std::strtol(tokens[0].c_str(), &end, 10);
    if (*end || tokens[0].empty() || act < 0 || (num_actions > 0 && act >= num_actions))
      fail(block_line, tokens[0], "expected an action index");
    AlphaVector a;
    a.action = static_cast<int>(act);
    a.values.resize(static_cast<int>(tokens.size()) - 1);
    for (size_t i = 1; i < tokens.size(); ++i) {
      double v = std::strtod(tokens[i].c_str(), &end);
      if (*end || !std::isfinite(v)) fail(token_lines[i], tokens[i], "expected a number");
      a.values[static_cast<int>(i) - 1] = v;
    }
    int n = static_cast<int>(a.values.size());
    if (n == 0) fail(block_line, tokens[0], "alpha-vector without values");
    if ((num_states > 0 && n != num_states) || (!out.empty() && n != out[0].values.size()))
      fail(block_line, tokens[0], "alpha-vector has " + std::to_string(n) + " values, expected " +
                                      std::to_string(num_states > 0 ? num_states
                                                                    : out[0].values.size()));
    out.push_back(std::move(a));
    tokens.clear();
    token_lines.clear();
  };
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream ls(line);
    std::string tok;
    bool any = false;
    while (ls >> tok) {
      if (tokens.empty()) block_line = lineno;
      tokens.push_back(tok);
      token_lines.push_back(lineno);
      any = true;
    }
    if (!any) flush();
  }
  flush();
  if (out.empty()) throw std::runtime_error(source + ": no alpha-vectors in the file");
  return ValueFunction(std::move(out));
}

ValueFunction ValueFunction::read(const std::string& path, int num_states, int num_actions) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open alpha-vector file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path, num_states, num_actions);
}

}  // namespace pomdp
}  // namespace sigma
