// nav_path_follow: writes the path-following POMDP (thesis B.2.2, src/nav/path_follow_pomdp.h)
// in Cassandra format and solves it with Perseus into the cached policy the navigator loads.
//   nav_path_follow --model models/path_follow.pomdp [--policy models/path_follow.alpha]
//                   [--beliefs 1000] [--time-limit 30] [--seed 1] [--p_turn 0.7 ...]
// Every PathFollowNoise field is a flag (--p_turn, --p_overshoot, --p_away, --p_drift,
// --p_shift, --p_persist, --p_appear, --p_op_correct, --discount). The model file is only
// rewritten when its text changes; the policy is re-solved when the model's hash changes.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "common/atomic_file.h"
#include "common/cli_args.h"
#include "nav/path_follow_pomdp.h"

using namespace sigma;

int main(int argc, char** argv) {
  std::string model_path, policy_path;
  nav::PathFollowNoise n;
  nav::PolicyCacheOptions o;
  try {
    for (ArgCursor a(argc, argv); a.next();) {
      const std::string f = a.flag();
      if (f == "--model") model_path = a.value();
      else if (f == "--policy") policy_path = a.value();
      else if (f == "--beliefs") o.beliefs = std::stoi(a.value());
      else if (f == "--time-limit") o.time_limit = std::stod(a.value());
      else if (f == "--seed") o.seed = std::stoull(a.value());
      else if (f == "--p_turn") n.p_turn = std::stod(a.value());
      else if (f == "--p_overshoot") n.p_overshoot = std::stod(a.value());
      else if (f == "--p_away") n.p_away = std::stod(a.value());
      else if (f == "--p_drift") n.p_drift = std::stod(a.value());
      else if (f == "--p_shift") n.p_shift = std::stod(a.value());
      else if (f == "--p_persist") n.p_persist = std::stod(a.value());
      else if (f == "--p_appear") n.p_appear = std::stod(a.value());
      else if (f == "--p_op_correct") n.p_op_correct = std::stod(a.value());
      else if (f == "--discount") n.discount = std::stod(a.value());
      else a.positional({});
    }
    if (model_path.empty()) throw std::invalid_argument("need --model FILE.pomdp");
    const std::string text = nav::pathFollowPomdp(n);
    std::string old;
    {
      std::ifstream f(model_path);
      std::ostringstream ss;
      ss << f.rdbuf();
      old = ss.str();
    }
    if (old != text) {
      AtomicFile f(model_path);
      f.stream() << text;
      f.commit();
    }
    if (!policy_path.empty()) {
      bool solved = false;
      const auto v = nav::loadOrSolvePolicy(model_path, policy_path, o, &solved);
      std::printf("{\"tool\": \"nav_path_follow\", \"model\": \"%s\", \"model_changed\": %s, "
                  "\"policy\": \"%s\", \"solved\": %s, \"alpha_vectors\": %zu}\n",
                  model_path.c_str(), old != text ? "true" : "false", policy_path.c_str(),
                  solved ? "true" : "false", v.size());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nav_path_follow: %s\n", e.what());
    return 1;
  }
  return 0;
}
