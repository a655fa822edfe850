// pomdp: command-line POMDP/MDP toolkit.
//   pomdp solve MODEL [--algorithm perseus|qmdp] [--selection su|sm|hm] [--beliefs N]
//         [--time-limit S] [--iterations N] [--epsilon E] [--target V] [--seed N]
//         [--trajectory-length L] [--explore EPS] [--improvement strict|perseus]
//         [--out POLICY.alpha] [--history]
//     prints {"value_b0","backups","iterations","alpha_vectors","seconds","beliefs"}
//     (--history: one extra JSON line per Perseus stage first).
//   pomdp evaluate MODEL POLICY.alpha [--runs N] [--horizon H] [--seed N]
//     prints {"mean_discounted_reward","stderr","runs","horizon","value_b0"}
//   pomdp mdp MODEL [--algorithm vi|pi] [--epsilon E]   flat-MDP solve, prints U(b0), iterations
//   pomdp info MODEL                                     prints sizes and reward range
// Defaults: perseus, su, 1000 beliefs, 60 s, 1000 iterations, seed 1, trajectory length 100,
// explore 1 (random actions; < 1 = epsilon-greedy on QMDP), runs 1000, horizon 100.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>

#include "pomdp/mdp_solvers.h"
#include "pomdp/perseus.h"
#include "pomdp/pomdp_reader.h"
#include "pomdp/simulator.h"

using namespace sigma::pomdp;

namespace {

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> flags;
  std::string get(const std::string& k, const std::string& def) const {
    auto it = flags.find(k);
    return it == flags.end() ? def : it->second;
  }
  double num(const std::string& k, double def) const {
    auto it = flags.find(k);
    if (it == flags.end()) return def;
    char* end = nullptr;
    double v = std::strtod(it->second.c_str(), &end);
    if (*end || it->second.empty())
      throw std::invalid_argument("--" + k + ": expected a number, got '" + it->second + "'");
    return v;
  }
};

Args parseArgs(int argc, char** argv, int first) {
  Args a;
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (s.rfind("--", 0) == 0) {
      std::string key = s.substr(2);
      if (key == "history") { a.flags[key] = "1"; continue; }
      if (i + 1 >= argc) throw std::invalid_argument(s + ": missing value");
      a.flags[key] = argv[++i];
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

int usage() {
  std::cerr << "usage: pomdp solve MODEL [--algorithm perseus|qmdp] [--selection su|sm|hm]\n"
               "         [--beliefs N] [--time-limit S] [--iterations N] [--epsilon E]\n"
               "         [--target V] [--seed N] [--trajectory-length L] [--explore EPS]\n"
               "         [--improvement strict|perseus] [--out POLICY.alpha] [--history]\n"
               "       pomdp evaluate MODEL POLICY.alpha [--runs N] [--horizon H] [--seed N]\n"
               "       pomdp mdp MODEL [--algorithm vi|pi] [--epsilon E]\n"
               "       pomdp info MODEL\n";
  return 2;
}

int solve(const Args& args) {
  if (args.positional.size() != 1) return usage();
  Model m = readPomdpFile(args.positional[0]);
  const std::string alg = args.get("algorithm", "perseus");
  const std::string out = args.get("out", "");
  char buf[512];
  if (alg == "qmdp") {
    auto t0 = std::chrono::steady_clock::now();
    MdpSolution sol = valueIteration(m, args.num("epsilon", 1e-6));
    ValueFunction vf = qmdp(m, args.num("epsilon", 1e-6));
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!out.empty()) vf.write(out);
    std::snprintf(buf, sizeof buf,
                  "{\"value_b0\": %.6f, \"backups\": 0, \"iterations\": %d, \"alpha_vectors\": "
                  "%zu, \"seconds\": %.3f, \"bound\": \"upper\"}",
                  vf.value(m.b0), sol.iterations, vf.size(), secs);
    std::cout << buf << std::endl;
    return 0;
  }
  if (alg != "perseus") throw std::invalid_argument("--algorithm: perseus or qmdp, not " + alg);
  PerseusOptions o;
  o.selection = parseSelection(args.get("selection", "su"));
  o.beliefs.num_beliefs = static_cast<int>(args.num("beliefs", 1000));
  o.beliefs.trajectory_length = static_cast<int>(args.num("trajectory-length", 100));
  o.beliefs.epsilon = args.num("explore", 1.0);
  o.seed = static_cast<uint64_t>(args.num("seed", 1));
  o.beliefs.seed = o.seed;
  o.time_limit = args.num("time-limit", 60);
  o.max_iterations = static_cast<int>(args.num("iterations", 1000));
  o.epsilon = args.num("epsilon", 0.0);
  const std::string rule = args.get("improvement", "strict");
  if (rule != "strict" && rule != "perseus")
    throw std::invalid_argument("--improvement: strict or perseus, not " + rule);
  o.strict_improvement = rule == "strict";
  o.target_value = args.num("target", std::numeric_limits<double>::quiet_NaN());
  auto t0 = std::chrono::steady_clock::now();
  ValueFunction guide;
  if (o.beliefs.epsilon < 1.0) guide = qmdp(m);
  auto beliefs = sampleBeliefs(m, o.beliefs, o.beliefs.epsilon < 1.0 ? &guide : nullptr);
  double sampleSecs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.time_limit -= sampleSecs;  // the time limit covers belief sampling too
  PerseusResult r = Perseus(o)(m, beliefs);
  if (!out.empty()) r.value_function.write(out);
  if (args.flags.count("history"))
    for (const auto& h : r.history) {
      std::snprintf(buf, sizeof buf,
                    "{\"iteration\": %d, \"backups\": %lld, \"seconds\": %.3f, \"value_b0\": "
                    "%.6f, \"alpha_vectors\": %d}",
                    h.iteration, h.backups, h.seconds + sampleSecs, h.value_b0, h.alpha_vectors);
      std::cout << buf << "\n";
    }
  std::snprintf(buf, sizeof buf,
                "{\"value_b0\": %.6f, \"backups\": %lld, \"iterations\": %d, \"alpha_vectors\": "
                "%zu, \"seconds\": %.3f, \"beliefs\": %zu, \"selection\": \"%s\"}",
                r.value_b0, r.backups, r.iterations, r.value_function.size(),
                r.seconds + sampleSecs, beliefs.size(), selectionName(o.selection));
  std::cout << buf << std::endl;
  return 0;
}

int evaluate(const Args& args) {
  if (args.positional.size() != 2) return usage();
  Model m = readPomdpFile(args.positional[0]);
  ValueFunction vf = ValueFunction::read(args.positional[1], m.num_states, m.num_actions);
  int runs = static_cast<int>(args.num("runs", 1000));
  int horizon = static_cast<int>(args.num("horizon", 100));
  EvaluationResult r =
      evaluatePolicy(m, vf, runs, horizon, static_cast<uint64_t>(args.num("seed", 1)));
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "{\"mean_discounted_reward\": %.6f, \"stderr\": %.6f, \"runs\": %d, \"horizon\": "
                "%d, \"value_b0\": %.6f}",
                r.mean_discounted_reward, r.stderr_, runs, horizon, vf.value(m.b0));
  std::cout << buf << std::endl;
  return 0;
}

int mdp(const Args& args) {
  if (args.positional.size() != 1) return usage();
  Model m = readPomdpFile(args.positional[0]);
  std::string alg = args.get("algorithm", "vi");
  MdpSolution s = alg == "pi" ? policyIteration(m) : valueIteration(m, args.num("epsilon", 1e-6));
  std::printf("{\"value_b0\": %.6f, \"iterations\": %d, \"converged\": %s}\n", m.b0.dot(s.U),
              s.iterations, s.converged ? "true" : "false");
  return 0;
}

int info(const Args& args) {
  if (args.positional.size() != 1) return usage();
  Model m = readPomdpFile(args.positional[0]);
  std::printf("{\"states\": %d, \"actions\": %d, \"observations\": %d, \"discount\": %g, "
              "\"min_reward\": %g, \"max_reward\": %g}\n",
              m.num_states, m.num_actions, m.num_observations, m.discount, m.minReward(),
              m.maxReward());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  std::string cmd = argv[1];
  try {
    Args args = parseArgs(argc, argv, 2);
    if (cmd == "solve") return solve(args);
    if (cmd == "evaluate") return evaluate(args);
    if (cmd == "mdp") return mdp(args);
    if (cmd == "info") return info(args);
    return usage();
  } catch (const std::exception& e) {
    std::cerr << "pomdp " << cmd << ": " << e.what() << std::endl;
    return 1;
  }
}
