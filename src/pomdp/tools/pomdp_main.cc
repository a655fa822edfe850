// pomdp: command-line POMDP/MDP toolkit.
//   pomdp solve MODEL [--algorithm perseus|hsvi|qmdp] [--time-limit S] [--target-gap G]
//         [--out POLICY.alpha] [--history]
//       perseus: [--collection expand|random|qmdp] [--selection su|sm|hm] [--beliefs N]
//         [--max-beliefs N] [--round-iterations K] [--iterations N] [--epsilon E] [--target V]
//         [--seed N] [--trajectory-length L] [--explore EPS] [--improvement strict|perseus] [--score stage|total]
//       hsvi: [--trials N]
//     prints {"algorithm","value_b0","upper_b0","gap","backups",...,"stalled"}; a warning
//     line on stderr for every stage in which V(b0) stayed flat while the gap was large
//     (--history: one extra JSON line per Perseus stage / HSVI report first).
//   pomdp evaluate MODEL POLICY.alpha [--runs N] [--horizon H] [--seed N] [--action greedy|lookahead]
//     prints {"mean_discounted_reward","stderr","ci95","runs","horizon","value_b0",
//             "positive_reward_share"}
//   pomdp mdp MODEL [--algorithm vi|pi] [--epsilon E]   flat-MDP solve, prints U(b0), iterations
//   pomdp info MODEL                                     prints sizes and reward range
//   pomdp generate corridor|maze --out FILE.pomdp [--cells N] [--seed N] [--width W]
//         [--height H] [--openings K]      sparse-reward test models (pomdp/sparse_models.h)
// Defaults: perseus, expand, su, 1000 beliefs (max 8x), 10 stages per round, 60 s, 1000
// iterations, seed 1, trajectory length 100, explore 0.3 (random: 1), runs 1000, horizon 100.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>

#include "pomdp/tools/cli_args.h"
#include "pomdp/hsvi.h"
#include "pomdp/mdp_solvers.h"
#include "pomdp/perseus_rounds.h"
#include "pomdp/pomdp_reader.h"
#include "pomdp/simulator.h"
#include "pomdp/sparse_models.h"

using namespace sigma::pomdp;

namespace {

using Args = CliArgs;

Args parseArgs(int argc, char** argv, int first) {
  return parseCliArgs(argc, argv, first, {"history", "absorb-unspecified"});
}

// --absorb-unspecified: rows no statement mentions become self-loops (mini-hall2.pomdp).
Model readModel(const Args& args) {
  ReaderOptions ro;
  ro.absorb_unspecified_rows = args.flags.count("absorb-unspecified") > 0;
  return readPomdpFile(args.positional[0], ro);
}

int usage() {
  std::cerr << "usage: pomdp solve MODEL [--algorithm perseus|hsvi|qmdp] [--time-limit S]\n"
               "         [--target-gap G] [--out POLICY.alpha] [--history]\n"
               "         perseus: [--collection expand|random|qmdp] [--selection su|sm|hm]\n"
               "         [--beliefs N] [--max-beliefs N] [--round-iterations K]\n"
               "         [--iterations N] [--epsilon E] [--target V] [--seed N]\n"
               "         [--trajectory-length L] [--explore EPS] [--improvement strict|perseus] [--score stage|total]\n"
               "         hsvi: [--trials N]\n"
               "       pomdp evaluate MODEL POLICY.alpha [--runs N] [--horizon H] [--seed N] [--action greedy|lookahead]\n"
               "       pomdp mdp MODEL [--algorithm vi|pi] [--epsilon E]\n"
               "       pomdp info MODEL\n"
               "       (any MODEL: --absorb-unspecified for files with unspecified T rows)\n"
               "       pomdp generate corridor|maze --out FILE.pomdp [--cells N] [--seed N]\n"
               "             [--width W] [--height H] [--openings K]\n";
  return 2;
}

void printStall(double from_it, double to_it, double v, double u, Collection c) {
  std::fprintf(stderr,
               "pomdp solve: warning: V(b0) = %.6g has not improved for a stage (iterations "
               "%.0f-%.0f) while the upper bound is %.6g (gap %.6g): the belief set may miss the "
               "reward; try %s\n",
               v, from_it, to_it, u, u - v,
               c == Collection::Expand ? "more --time-limit/--iterations or --algorithm hsvi"
                                       : "--collection expand or --algorithm hsvi");
}

int solveHsvi(const Args& args, const Model& m, const std::string& out) {
  HsviOptions o;
  o.time_limit = args.num("time-limit", 60);
  o.target_gap = args.num("target-gap", 0.0);
  o.max_trials = static_cast<long long>(args.num("trials", 1e9));
  HsviResult r = Hsvi(o)(m);
  if (!out.empty()) r.value_function.write(out);
  char buf[512];
  if (args.flags.count("history"))
    for (const auto& h : r.history) {
      std::snprintf(buf, sizeof buf,
                    "{\"trials\": %lld, \"backups\": %lld, \"seconds\": %.3f, \"value_b0\": %.6f, "
                    "\"upper_b0\": %.6f, \"alpha_vectors\": %d, \"upper_points\": %d}",
                    h.trials, h.backups, h.seconds, h.value_b0, h.upper_b0, h.alpha_vectors,
                    h.upper_points);
      std::cout << buf << "\n";
    }
  std::snprintf(buf, sizeof buf,
                "{\"algorithm\": \"hsvi\", \"value_b0\": %.6f, \"upper_b0\": %.6f, \"gap\": %.6f, "
                "\"backups\": %lld, \"trials\": %lld, \"alpha_vectors\": %zu, \"upper_points\": "
                "%d, \"seconds\": %.3f, \"stalled\": false}",
                r.value_b0, r.upper_b0, r.upper_b0 - r.value_b0, r.backups, r.trials,
                r.value_function.size(), r.upper_points, r.seconds);
  std::cout << buf << std::endl;
  return 0;
}

int solve(const Args& args) {
  if (args.positional.size() != 1) return usage();
  Model m = readModel(args);
  const std::string alg = args.get("algorithm", "perseus");
  const std::string out = args.get("out", "");
  char buf[768];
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
  if (alg == "hsvi") return solveHsvi(args, m, out);
  if (alg != "perseus")
    throw std::invalid_argument("--algorithm: perseus, hsvi or qmdp, not " + alg);
  RoundsOptions ro;
  PerseusOptions& o = ro.perseus;
  o.selection = parseSelection(args.get("selection", "su"));
  o.beliefs.num_beliefs = static_cast<int>(args.num("beliefs", 1000));
  o.beliefs.trajectory_length = static_cast<int>(args.num("trajectory-length", 100));
  o.seed = static_cast<uint64_t>(args.num("seed", 1));
  o.beliefs.seed = o.seed;
  o.time_limit = args.num("time-limit", 60);
  o.max_iterations = static_cast<int>(args.num("iterations", 1000));
  o.epsilon = args.num("epsilon", 0.0);
  const std::string rule = args.get("improvement", "strict");
  if (rule != "strict" && rule != "perseus")
    throw std::invalid_argument("--improvement: strict or perseus, not " + rule);
  o.strict_improvement = rule == "strict";
  const std::string score = args.get("score", "stage");
  if (score != "stage" && score != "total")
    throw std::invalid_argument("--score: stage or total, not " + score);
  o.cumulative_score = score == "total";
  o.target_value = args.num("target", std::numeric_limits<double>::quiet_NaN());
  ro.collection = parseCollection(args.get("collection", "expand"));
  // --explore: random-action probability of guided trajectories; with --collection random a
  // value < 1 keeps its old meaning (epsilon-greedy on the bound's policy: the qmdp set).
  ro.explore = args.num("explore", ro.collection == Collection::Random ? 1.0 : 0.3);
  if (ro.collection == Collection::Random && ro.explore < 1.0) ro.collection = Collection::Qmdp;
  ro.max_beliefs = static_cast<int>(args.num("max-beliefs", 0));
  ro.round_iterations = static_cast<int>(args.num("round-iterations", 10));
  ro.target_gap = args.num("target-gap", 0.0);
  RoundsResult rr = solvePerseusRounds(m, ro);
  const PerseusResult& r = rr.perseus;
  if (!out.empty()) r.value_function.write(out);
  if (args.flags.count("history"))
    for (const auto& h : r.history) {
      std::snprintf(buf, sizeof buf,
                    "{\"iteration\": %d, \"backups\": %lld, \"seconds\": %.3f, \"value_b0\": "
                    "%.6f, \"alpha_vectors\": %d}",
                    h.iteration, h.backups, h.seconds, h.value_b0, h.alpha_vectors);
      std::cout << buf << "\n";
    }
  int lastIt = 0, shown = 0;
  for (const auto& st : rr.rounds) {
    if (st.stalled && shown++ < 3)
      printStall(lastIt + 1, st.iterations, st.value_b0, st.upper_b0, ro.collection);
    lastIt = st.iterations;
  }
  if (shown > 3)
    std::fprintf(stderr, "pomdp solve: warning: %d stages without improvement in all\n", shown);
  std::snprintf(buf, sizeof buf,
                "{\"algorithm\": \"perseus\", \"value_b0\": %.6f, \"upper_b0\": %.6f, \"gap\": "
                "%.6f, \"backups\": %lld, \"iterations\": %d, \"alpha_vectors\": %zu, "
                "\"seconds\": %.3f, \"beliefs\": %d, \"selection\": \"%s\", \"collection\": "
                "\"%s\", \"stalled\": %s, \"stalled_stages\": %d}",
                r.value_b0, rr.upper_b0, rr.gap, r.backups, r.iterations,
                r.value_function.size(), rr.seconds, rr.beliefs, selectionName(o.selection),
                collectionName(ro.collection), rr.stalled ? "true" : "false", rr.stalled_stages);
  std::cout << buf << std::endl;
  return 0;
}

int evaluate(const Args& args) {
  if (args.positional.size() != 2) return usage();
  Model m = readModel(args);
  ValueFunction vf = ValueFunction::read(args.positional[1], m.num_states, m.num_actions);
  int runs = static_cast<int>(args.num("runs", 1000));
  int horizon = static_cast<int>(args.num("horizon", 100));
  const std::string rule = args.get("action", "greedy");
  EvaluationResult r = evaluatePolicy(m, vf, runs, horizon,
                                      static_cast<uint64_t>(args.num("seed", 1)), actionRule(rule));
  char buf[384];
  std::snprintf(buf, sizeof buf,
                "{\"mean_discounted_reward\": %.6f, \"stderr\": %.6f, \"ci95\": %.6f, "
                "\"runs\": %d, \"horizon\": %d, \"value_b0\": %.6f, "
                "\"positive_reward_share\": %.4f, \"action\": \"%s\"}",
                r.mean_discounted_reward, r.stderr_, 1.96 * r.stderr_, runs, horizon,
                vf.value(m.b0), r.positiveRewardShare(), rule.c_str());
  std::cout << buf << std::endl;
  return 0;
}

int mdp(const Args& args) {
  if (args.positional.size() != 1) return usage();
  Model m = readModel(args);
  std::string alg = args.get("algorithm", "vi");
  MdpSolution s = alg == "pi" ? policyIteration(m) : valueIteration(m, args.num("epsilon", 1e-6));
  std::printf("{\"value_b0\": %.6f, \"iterations\": %d, \"converged\": %s}\n", m.b0.dot(s.U),
              s.iterations, s.converged ? "true" : "false");
  return 0;
}

int generate(const Args& args) {
  if (args.positional.size() != 1) return usage();
  const std::string kind = args.positional[0], out = args.get("out", "");
  if (out.empty()) throw std::invalid_argument("generate: --out FILE.pomdp is required");
  Model m;
  if (kind == "corridor") {
    m = corridorPomdp(static_cast<int>(args.num("cells", 40)), args.num("success", 0.9));
  } else if (kind == "maze") {
    MazeOptions o;
    o.width = static_cast<int>(args.num("width", 14));
    o.height = static_cast<int>(args.num("height", 14));
    o.extra_openings = static_cast<int>(args.num("openings", 20));
    o.seed = static_cast<uint64_t>(args.num("seed", 1));
    m = mazePomdp(o);
  } else {
    throw std::invalid_argument("generate: corridor or maze, not '" + kind + "'");
  }
  writePomdpFile(m, out);
  std::printf("{\"states\": %d, \"actions\": %d, \"observations\": %d, \"out\": \"%s\"}\n",
              m.num_states, m.num_actions, m.num_observations, out.c_str());
  return 0;
}

int info(const Args& args) {
  if (args.positional.size() != 1) return usage();
  Model m = readModel(args);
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
    if (cmd == "generate") return generate(args);
    return usage();
  } catch (const std::exception& e) {
    std::cerr << "pomdp " << cmd << ": " << e.what() << std::endl;
    return 1;
  }
}
