// mdp: factored (SPUDD-format) MDP / POMDP tool.
//   mdp solve FILE [--method spudd|flat] [--horizon H] [--time-limit S] [--epsilon E]
//       [--approx T] [--approx-steps T] [--approx-mode merge|grid]
//       [--approx-relative 1] [--max-nodes N | --max-memory-mb M]
//       [--order top-down|bottom-up|shared-first] [--var-order file|controlled-first]
//       [--gc-nodes N] [--snap S] [--dd add|affine]
//       [--out FILE.policy] [--progress 1|2]
//     Value iteration (SPUDD over ADDs, or flat on the enumerated model); prints one JSON line
//     {"method","value_init","iterations","converged","bellman_error","seconds","cpu_seconds",
//      "peak_rss_mb",
//      "add_nodes","value_nodes","policy_nodes","peak_nodes","cache_hit_rate","states",
//      "horizon", "approx", "approx_steps", "approx_error_bound"}; approx_error_bound bounds
//     max_x |V(x) - V_H(x)| (V_H the exact iterate) when --approx / --approx-steps merge
//     leaves (of V_n / of the regression's partial sums and Q_a), 0 when exact.
//     --max-nodes N / --max-memory-mb M: node budget; when a step needs more even after a
//     garbage collection, exits 1 with "node budget ... exceeded in ..." (no swap storm).
//     A POMDP file is solved as its fully observable MDP. --progress 1: one JSON line per
//     SPUDD backup on stderr (iteration, bellman_error, seconds, cpu_seconds, value_nodes,
//     manager_nodes, approx_error_bound); --progress 2 adds one line per elimination step
//     (action, step, nodes, manager_nodes, cpu_seconds, rss_mb; step -1 = Q_a, -2 = max).
//     --checkpoint FILE [--checkpoint-every N=25]: writes V_n (policy-file format, policy
//     constant) and FILE.json {"iteration","bellman_error","cpu_seconds"} every N backups;
//     --resume FILE continues value iteration from that V_n (the same iterates as one run).
//     --dd affine: the same value iteration over affine ADDs (pomdp/spudd_vi_affine.h);
//     --approx T then rounds V's normalised AADD coefficients to a 2^-k <= T grid;
//     --aadd-tol T: the unique table's coefficient tolerance (2^-36).
//   mdp flatten FILE --out FILE.pomdp [--discount G]
//     Writes the enumerated POMDP in Cassandra's format (for `pomdp solve`); prints sizes.
//   mdp info FILE      prints variables, actions, states, observations, dialect.
// Defaults: spudd, the file's horizon / tolerance, no time limit, exact leaves.
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "pomdp/tools/cli_args.h"
#include "pomdp/factored_flatten.h"
#include "pomdp/factored_policy.h"
#include "pomdp/spudd_reader.h"
#include "pomdp/spudd_vi.h"
#include "pomdp/spudd_vi_affine.h"

using namespace sigma::pomdp;
namespace dd = sigma::dd;

namespace {

using Args = CliArgs;

Args parseArgs(int argc, char** argv, int first) {
  return parseCliArgs(argc, argv, first);
}

int usage() {
  std::cerr << "usage: mdp solve FILE [--method spudd|flat] [--horizon H] [--time-limit S]\n"
               "           [--epsilon E] [--approx T] [--approx-steps T] [--approx-mode merge|grid]\n"
               "           [--approx-relative 1] [--max-nodes N]\n"
               "           [--max-memory-mb M] [--order top-down|bottom-up|shared-first]\n"
               "           [--var-order file|controlled-first] [--gc-nodes N]\n"
               "           [--snap S] [--checkpoint FILE [--checkpoint-every N]] [--resume FILE]\n"
               "           [--out FILE.policy] [--progress 1] [--dd add|affine [--aadd-tol T]]\n"
               "       mdp flatten FILE --out FILE.pomdp [--discount G]\n"
               "       mdp info FILE\n";
  return 2;
}

double cpuSeconds() {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

double peakRssMb() {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;
}

double currentRssMb() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return resident * (sysconf(_SC_PAGESIZE) / 1024.0) / 1024.0;
}

FactoredModel load(const std::string& path, VarOrder order = VarOrder::File) {
  FactoredModel m = readSpuddFile(path, order);
  for (const auto& w : m.warnings) std::cerr << "warning: " << w << "\n";
  return m;
}

VarOrder varOrder(const Args& args) {
  const std::string v = args.get("var-order", "file");
  if (v == "file") return VarOrder::File;
  if (v == "controlled-first") return VarOrder::ControlledFirst;
  throw std::invalid_argument("--var-order: file or controlled-first, not " + v);
}

// The head of `mdp solve`'s JSON line (both diagram kinds; `dd` empty: not printed), without
// the closing brace: the caller adds its approximation keys, then solveJsonTail.
struct SolveJson {
  std::string method, dd;
  double value_init = 0, bellman = 0, seconds = 0, cache_hit_rate = 0, states = 0;
  int iterations = 0, horizon = 0;
  bool converged = false;
  size_t add_nodes = 0, value_nodes = 0, policy_nodes = 0, peak_nodes = 0;
};
void printSolveJsonHead(const SolveJson& j) {
  std::printf("{\"method\": \"%s\", ", j.method.c_str());
  if (!j.dd.empty()) std::printf("\"dd\": \"%s\", ", j.dd.c_str());
  std::printf("\"value_init\": %.12g, \"iterations\": %d, \"converged\": %s, "
              "\"bellman_error\": %.3g, \"seconds\": %.3f, \"cpu_seconds\": %.3f, "
              "\"peak_rss_mb\": %.1f, \"add_nodes\": %zu, \"value_nodes\": %zu, "
              "\"policy_nodes\": %zu, \"peak_nodes\": %zu, \"cache_hit_rate\": %.3f, "
              "\"states\": %.0f, \"horizon\": %d",
              j.value_init, j.iterations, j.converged ? "true" : "false", j.bellman, j.seconds,
              cpuSeconds(), peakRssMb(), j.add_nodes, j.value_nodes, j.policy_nodes, j.peak_nodes,
              j.cache_hit_rate, j.states, j.horizon);
}
// The node budget and, when resumed, where from and the CPU time of the earlier runs; "}".
void printSolveJsonTail(const ValueIterationOptions& o, double cpu_before) {
  if (o.max_nodes) std::printf(", \"max_nodes\": %zu", o.max_nodes);
  if (o.start_iteration > 0)
    std::printf(", \"resumed_from\": %d, \"cpu_seconds_total\": %.3f", o.start_iteration,
                cpu_before + cpuSeconds());
  std::printf("}\n");
}

// `mdp solve --dd affine`: SPUDD value iteration over AADDs; the same JSON keys (the node
// counts are AADD nodes), plus "dd": "affine".
int solveAffine(FactoredModel* m, ValueIterationOptions o, bool progress,
                std::function<void(int, int, size_t, size_t)> trace, const std::string& out,
                double cpu_before, double aadd_tol) {
  sigma::aadd::Manager am(sigma::aadd::Manager::aritiesOf(*m->mgr));
  if (aadd_tol > 0) am.setTolerance(aadd_tol);
  o.trace = trace;
  std::function<void(const AffineSolution&, double)> report;
  if (progress)
    report = [&](const AffineSolution& s, double t) {
      std::fprintf(stderr,
                   "{\"iteration\": %d, \"bellman_error\": %.6g, \"seconds\": %.3f, "
                   "\"cpu_seconds\": %.3f, \"value_nodes\": %zu, \"manager_nodes\": %zu, "
                   "\"peak_rss_mb\": %.1f, \"rss_mb\": %.1f, \"approx_error_bound\": %.6g}\n",
                   s.iterations, s.bellman_error, t, cpu_before + cpuSeconds(), s.value_nodes,
                   am.numNodes(), peakRssMb(), currentRssMb(), s.approx_error_bound);
    };
  const AffineSolution s = affineValueIteration(m, &am, o, report);
  if (!out.empty())
    writeFactoredPolicy(out, *m, am.toAdd(m->mgr.get(), s.value), am.toAdd(m->mgr.get(), s.policy),
                        s.value_init);
  SolveJson j;
  j.method = "spudd";
  j.dd = "affine";
  j.value_init = s.value_init;
  j.iterations = s.iterations;
  j.converged = s.converged;
  j.bellman = s.bellman_error;
  j.seconds = s.seconds;
  j.add_nodes = am.size(std::vector<sigma::aadd::Edge>{s.value, s.policy});
  j.value_nodes = s.value_nodes;
  j.policy_nodes = s.policy_nodes;
  j.peak_nodes = s.peak_nodes;
  j.cache_hit_rate = am.cacheLookups() ? double(am.cacheHits()) / am.cacheLookups() : 0.0;
  j.states = m->numStates();
  j.horizon = effectiveHorizon(*m, o);
  printSolveJsonHead(j);
  std::printf(", \"approx\": %g, \"approx_steps\": 0, \"approx_error_bound\": %.6g",
              o.approx_tolerance, s.approx_error_bound);
  printSolveJsonTail(o, cpu_before);
  return 0;
}

int solve(const Args& args) {
  if (args.positional.size() != 1) return usage();
  FactoredModel m = load(args.positional[0], varOrder(args));
  ValueIterationOptions o;
  o.horizon = static_cast<int>(args.num("horizon", -1));
  o.epsilon = args.num("epsilon", -1);
  o.time_limit = args.num("time-limit", 0);
  o.approx_tolerance = args.num("approx", 0);
  o.approx_step_tolerance = args.num("approx-steps", 0);
  const std::string amode = args.get("approx-mode", "merge");
  if (amode != "merge" && amode != "grid")
    throw std::invalid_argument("--approx-mode: merge or grid, not " + amode);
  o.approx_grid = amode == "grid";
  o.approx_relative = args.get("approx-relative", "0") != "0";
  if (o.approx_tolerance < 0 || o.approx_step_tolerance < 0)
    throw std::invalid_argument("--approx / --approx-steps: a tolerance >= 0");
  // Node budget: --max-nodes N, or --max-memory-mb M at kBytesPerNode (the node array, the
  // unique table at load <= 1/2 and the operation cache: ~95 B a node measured on
  // traffic_inst, plus headroom for the array doublings).
  constexpr double kBytesPerNode = 110;
  if (args.flags.count("max-nodes")) o.max_nodes = static_cast<size_t>(args.num("max-nodes", 0));
  if (args.flags.count("max-memory-mb"))
    o.max_nodes = static_cast<size_t>(args.num("max-memory-mb", 0) * 1048576.0 / kBytesPerNode);
  if ((args.flags.count("max-nodes") || args.flags.count("max-memory-mb")) && o.max_nodes < 1)
    throw std::invalid_argument("--max-nodes / --max-memory-mb: a positive budget");
  const std::string order = args.get("order", "top-down");
  if (order != "top-down" && order != "bottom-up" && order != "shared-first")
    throw std::invalid_argument("--order: top-down, bottom-up or shared-first, not " + order);
  o.bottom_up = order == "bottom-up";
  o.shared_first = order == "shared-first";
  o.leaf_snap = args.num("snap", o.leaf_snap);
  if (args.flags.count("gc-nodes")) o.gc_nodes = static_cast<size_t>(args.num("gc-nodes", 0));
  // Checkpoint / resume (long runs): V_n is written every N backups with its iteration.
  const std::string checkpoint = args.get("checkpoint", "");
  const int every = static_cast<int>(args.num("checkpoint-every", 25));
  const std::string resume = args.get("resume", "");
  double cpu_before = 0;
  if (!resume.empty()) {
    FactoredPolicyFile p = readFactoredPolicy(resume);
    o.start_value = valueFromPolicyFile(&m, p, resume);
    std::ifstream meta(resume + ".json");
    std::string text((std::istreambuf_iterator<char>(meta)), std::istreambuf_iterator<char>());
    const size_t at = text.find("\"iteration\": "), cpu = text.find("\"cpu_seconds\": ");
    if (!meta || at == std::string::npos || cpu == std::string::npos)
      throw std::runtime_error(resume + ".json: no \"iteration\" / \"cpu_seconds\" (written by "
                               "--checkpoint)");
    o.start_iteration = std::atoi(text.c_str() + at + 13);
    cpu_before = std::atof(text.c_str() + cpu + 15);
    if (o.start_iteration < 1) throw std::runtime_error(resume + ".json: bad iteration");
  }
  const bool progress = args.get("progress", "0") != "0";
  if (progress || !checkpoint.empty())
    o.progress = [&, progress](const SpuddSolution& s, double t) {
      if (progress)
        std::fprintf(stderr,
                     "{\"iteration\": %d, \"bellman_error\": %.6g, \"seconds\": %.3f, "
                     "\"cpu_seconds\": %.3f, \"value_nodes\": %zu, \"manager_nodes\": %zu, "
                     "\"peak_rss_mb\": %.1f, \"approx_error_bound\": %.6g}\n",
                     s.iterations, s.bellman_error, t, cpu_before + cpuSeconds(), s.value_nodes,
                     m.mgr->numNodes(), peakRssMb(), s.approx_error_bound);
      if (!checkpoint.empty() && every > 0 && s.iterations % every == 0) {
        writeFactoredPolicy(checkpoint, m, s.value, m.mgr->constant(0.0),
                            expectOverInit(&m, s.value));
        const std::string tmp = checkpoint + ".json.tmp";
        {
          std::ofstream meta(tmp);
          meta.precision(17);
          meta << "{\"iteration\": " << s.iterations << ", \"bellman_error\": "
               << s.bellman_error << ", \"cpu_seconds\": " << cpu_before + cpuSeconds()
               << "}\n";
          if (!meta) throw std::runtime_error(tmp + ": write failed");
        }
        if (std::rename(tmp.c_str(), (checkpoint + ".json").c_str()) != 0)
          throw std::runtime_error(checkpoint + ".json: cannot rename " + tmp);
      }
    };
  if (args.get("progress", "0") == "2")
    o.trace = [](int a, int k, size_t n, size_t mgr) {
      std::fprintf(stderr, "{\"action\": %d, \"step\": %d, \"nodes\": %zu, \"manager_nodes\": %zu, \"cpu_seconds\": %.3f, \"rss_mb\": %.1f}\n",
                   a, k, n, mgr, cpuSeconds(), currentRssMb());
    };
  const std::string method = args.get("method", "spudd");
  const std::string out = args.get("out", "");
  const std::string ddkind = args.get("dd", "add");
  if (ddkind != "add" && ddkind != "affine")
    throw std::invalid_argument("--dd: add or affine, not " + ddkind);
  if (ddkind == "affine") {
    if (method != "spudd") throw std::invalid_argument("--dd affine needs --method spudd");
    if (o.approx_step_tolerance > 0 || !checkpoint.empty())
      throw std::invalid_argument("--dd affine: --approx-steps and --checkpoint are ADD-only");
    return solveAffine(&m, o, progress, args.get("progress", "0") == "2" ? o.trace : nullptr,
                       out, cpu_before, args.num("aadd-tol", 0));
  }
  dd::NodeId value, policy;
  int iterations;
  bool converged;
  double bellman, seconds, value_init;
  size_t peak_nodes = 0;
  double error_bound = 0;
  if (method == "spudd") {
    SpuddSolution s = spuddValueIteration(&m, o);
    value = s.value;
    policy = s.policy;
    iterations = s.iterations;
    converged = s.converged;
    bellman = s.bellman_error;
    seconds = s.seconds;
    value_init = s.value_init;
    peak_nodes = s.peak_nodes;
    error_bound = s.approx_error_bound;
  } else if (method == "flat") {
    Model flat = flatten(m);
    FlatSolution s = flatValueIteration(flat, effectiveHorizon(m, o), effectiveEpsilon(m, o),
                                        100000, o.time_limit);
    std::vector<double> pol(s.policy.begin(), s.policy.end());
    std::vector<double> val(s.U.data(), s.U.data() + s.U.size());
    value = addFromTable(m, val);
    policy = addFromTable(m, pol);
    iterations = s.iterations;
    converged = s.converged;
    bellman = s.bellman_error;
    seconds = s.seconds;
    value_init = flat.b0.dot(s.U);
  } else {
    throw std::invalid_argument("--method: spudd or flat, not " + method);
  }
  if (!out.empty()) writeFactoredPolicy(out, m, value, policy, value_init);
  SolveJson j;
  j.method = method;
  j.value_init = value_init;
  j.iterations = iterations;
  j.converged = converged;
  j.bellman = bellman;
  j.seconds = seconds;
  j.add_nodes = m.mgr->size(std::vector<dd::NodeId>{value, policy});
  j.value_nodes = m.mgr->size(value);
  j.policy_nodes = m.mgr->size(policy);
  j.peak_nodes = peak_nodes;
  j.cache_hit_rate = m.mgr->cacheLookups() ? double(m.mgr->cacheHits()) / m.mgr->cacheLookups() : 0.0;
  j.states = m.numStates();
  j.horizon = effectiveHorizon(m, o);
  printSolveJsonHead(j);
  if (method == "spudd")
    std::printf(", \"approx\": %g, \"approx_steps\": %g, \"approx_mode\": \"%s\", "
                "\"approx_relative\": %s, \"approx_error_bound\": %.6g",
                o.approx_tolerance, o.approx_step_tolerance, amode.c_str(),
                o.approx_relative ? "true" : "false", error_bound);
  printSolveJsonTail(o, cpu_before);
  return 0;
}

// Cassandra .pomdp export of the flattened model (sparse entries only).
int flattenCmd(const Args& args) {
  if (args.positional.size() != 1 || args.get("out", "").empty()) return usage();
  FactoredModel fm = load(args.positional[0]);
  FlattenOptions fo;
  fo.discount_override = args.num("discount", 0);
  Model m = flatten(fm, fo);
  const std::string path = args.get("out", ""), tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(tmp + ": cannot write");
    out.precision(17);
    out << "# flattened from " << fm.source << " by `mdp flatten`\n";
    // Machine-readable header (sigma_robot.factored.FactoredBelief reads it): one line per
    // variable, states and observations are mixed radix, first variable most significant.
    for (const auto& v : fm.vars) {
      out << "# sigma_factored state: " << v.name;
      for (const auto& s : v.values) out << " " << s;
      out << "\n";
    }
    for (const auto& o : fm.obs) {
      out << "# sigma_factored observation: " << o.name;
      for (const auto& s : o.values) out << " " << s;
      out << "\n";
    }
    out << "discount: " << m.discount << "\nvalues: reward\nstates: " << m.num_states
        << "\nactions:";
    for (const auto& a : m.action_names) out << " " << a;
    out << "\nobservations: " << m.num_observations << "\nstart:";
    for (int s = 0; s < m.num_states; ++s) out << " " << m.b0(s);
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
    if (!out) throw std::runtime_error(tmp + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot rename " + tmp);
  std::printf("{\"states\": %d, \"actions\": %d, \"observations\": %d, \"discount\": %g}\n",
              m.num_states, m.num_actions, m.num_observations, m.discount);
  return 0;
}

int info(const Args& args) {
  if (args.positional.size() != 1) return usage();
  FactoredModel m = load(args.positional[0]);
  double nz = 1;
  for (const auto& o : m.obs) nz *= o.values.size();
  std::printf("{\"dialect\": \"%s\", \"variables\": %zu, \"states\": %.0f, \"actions\": %zu, "
              "\"observation_variables\": %zu, \"observations\": %.0f, \"discount\": %g, "
              "\"horizon\": %d, \"tolerance\": %g, \"add_nodes\": %zu}\n",
              m.binary_dialect ? "binary" : "multi-valued", m.vars.size(), m.numStates(),
              m.actions.size(), m.obs.size(), nz, m.discount, m.horizon, m.tolerance,
              m.mgr->numNodes());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  std::string cmd = argv[1];
  try {
    Args args = parseArgs(argc, argv, 2);
    if (cmd == "solve") return solve(args);
    if (cmd == "flatten") return flattenCmd(args);
    if (cmd == "info") return info(args);
    return usage();
  } catch (const std::exception& e) {
    std::cerr << "mdp " << cmd << ": " << e.what() << std::endl;
    return 1;
  }
}
