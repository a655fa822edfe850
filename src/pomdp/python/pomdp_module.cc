// Python binding sigma_robot._pomdp (re-exported as sigma_robot.pomdp): load a model and an
// alpha-vector policy, track a belief, pick an action, evaluate V(b); solve with Perseus/QMDP.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "pomdp/mdp_solvers.h"
#include "pomdp/hsvi.h"
#include "pomdp/perseus_rounds.h"
#include "pomdp/pomdp_reader.h"
#include "pomdp/simulator.h"

namespace py = pybind11;
using namespace sigma::pomdp;

namespace {

int nameOrIndex(const std::vector<std::string>& names, int n, const py::object& x,
                const char* kind) {
  int i;
  if (py::isinstance<py::str>(x)) {
    i = indexOf(names, x.cast<std::string>());
    if (i < 0) throw py::value_error(std::string("unknown ") + kind + " '" +
                                     x.cast<std::string>() + "'");
  } else {
    i = x.cast<int>();
  }
  if (i < 0 || i >= n) throw py::index_error(std::string(kind) + " index out of range");
  return i;
}

void checkBelief(const Model& m, const Eigen::VectorXd& b) {
  if (b.size() != m.num_states)
    throw py::value_error("belief has " + std::to_string(b.size()) + " entries, model " +
                          std::to_string(m.num_states) + " states");
}

}  // namespace

PYBIND11_MODULE(_pomdp, mod) {
  mod.doc() = "POMDP toolkit: Cassandra .pomdp models, beliefs, alpha-vector policies, Perseus";
  py::register_exception<ParseError>(mod, "ParseError", PyExc_ValueError);

  py::class_<Model>(mod, "Model")
      .def_static("load", [](const std::string& p) { return readPomdpFile(p); }, py::arg("path"),
                  "Read a Cassandra .pomdp file (raises ParseError naming line and token)")
      .def_static("parse", [](const std::string& t) { return parsePomdp(t, "<string>"); })
      .def_readonly("num_states", &Model::num_states)
      .def_readonly("num_actions", &Model::num_actions)
      .def_readonly("num_observations", &Model::num_observations)
      .def_readonly("discount", &Model::discount)
      .def_readonly("state_names", &Model::state_names)
      .def_readonly("action_names", &Model::action_names)
      .def_readonly("observation_names", &Model::observation_names)
      .def_readonly("b0", &Model::b0)
      .def_readonly("R", &Model::R)
      .def("action_index", [](const Model& m, const py::object& a) {
        return nameOrIndex(m.action_names, m.num_actions, a, "action"); })
      .def("observation_index", [](const Model& m, const py::object& z) {
        return nameOrIndex(m.observation_names, m.num_observations, z, "observation"); })
      .def("update_belief",
           [](const Model& m, const Eigen::VectorXd& b, const py::object& a, const py::object& z) {
             checkBelief(m, b);
             int ai = nameOrIndex(m.action_names, m.num_actions, a, "action");
             int zi = nameOrIndex(m.observation_names, m.num_observations, z, "observation");
             Eigen::VectorXd out;
             double p = m.updateBelief(b, ai, zi, &out);
             if (p <= 0) throw py::value_error("observation impossible under this belief/action");
             return out;
           },
           py::arg("belief"), py::arg("action"), py::arg("observation"),
           "b^{a,z}: the belief after doing `action` and observing `observation` (names or "
           "indices)")
      .def("observation_likelihood",
           [](const Model& m, const py::object& a, const py::object& z) {
             int ai = nameOrIndex(m.action_names, m.num_actions, a, "action");
             int zi = nameOrIndex(m.observation_names, m.num_observations, z, "observation");
             Eigen::VectorXd o = Eigen::VectorXd::Zero(m.num_states);
             for (Eigen::SparseMatrix<double, Eigen::ColMajor>::InnerIterator it(m.Oc[ai], zi);
                  it; ++it)
               o[it.row()] = it.value();
             return o;
           },
           py::arg("action"), py::arg("observation"),
           "O(a, :, z): p(z | s', a) for every next state s' (for multi-step belief updates)")
      .def("observation_probability",
           [](const Model& m, const Eigen::VectorXd& b, const py::object& a, const py::object& z) {
             checkBelief(m, b);
             Eigen::VectorXd out;
             return m.updateBelief(b, nameOrIndex(m.action_names, m.num_actions, a, "action"),
                                   nameOrIndex(m.observation_names, m.num_observations, z,
                                               "observation"), &out);
           });

  py::class_<ValueFunction>(mod, "Policy")
      .def_static("load",
                  [](const std::string& p, const Model* m) {
                    return ValueFunction::read(p, m ? m->num_states : 0, m ? m->num_actions : 0);
                  },
                  py::arg("path"), py::arg("model") = nullptr,
                  "Read a pomdp-solve .alpha file (checked against `model` if given)")
      .def("save", &ValueFunction::write, py::arg("path"))
      .def("__len__", &ValueFunction::size)
      .def("value", &ValueFunction::value, py::arg("belief"), "V(b) = max_i b.alpha_i")
      .def("action", &ValueFunction::action, py::arg("belief"), "index of the best action at b")
      .def("action_name", [](const ValueFunction& v, const Model& m, const Eigen::VectorXd& b) {
        int a = v.action(b);
        return m.action_names.empty() ? std::to_string(a) : m.action_names[a]; })
      .def_property_readonly("alphas", [](const ValueFunction& v) {
        std::vector<std::pair<int, Eigen::VectorXd>> out;
        for (const auto& a : v.alphas()) out.emplace_back(a.action, a.values);
        return out; });

  mod.def("solve_perseus",
          [](const Model& m, int beliefs, double time_limit, const std::string& selection,
             uint64_t seed, int max_iterations, bool strict, const std::string& collection,
             double target_gap) {
            RoundsOptions ro;
            PerseusOptions& o = ro.perseus;
            o.selection = parseSelection(selection);
            o.beliefs.num_beliefs = beliefs;
            o.beliefs.seed = seed;
            o.seed = seed;
            o.time_limit = time_limit;
            o.max_iterations = max_iterations;
            o.strict_improvement = strict;
            ro.collection = parseCollection(collection);
            ro.target_gap = target_gap;
            RoundsResult r;
            {
              py::gil_scoped_release release;
              r = solvePerseusRounds(m, ro);
            }
            py::dict stats;
            stats["value_b0"] = r.perseus.value_b0;
            stats["upper_b0"] = r.upper_b0;
            stats["gap"] = r.gap;
            stats["stalled"] = r.stalled;
            stats["stalled_stages"] = r.stalled_stages;
            stats["beliefs"] = r.beliefs;
            stats["backups"] = r.perseus.backups;
            stats["iterations"] = r.perseus.iterations;
            stats["seconds"] = r.seconds;
            return py::make_tuple(r.perseus.value_function, stats);
          },
          py::arg("model"), py::arg("beliefs") = 1000, py::arg("time_limit") = 60.0,
          py::arg("selection") = "su", py::arg("seed") = 1, py::arg("max_iterations") = 1000,
          py::arg("strict") = true, py::arg("collection") = "expand", py::arg("target_gap") = 0.0,
          "Perseus (strict=False: the original B~ rule; collection: expand | random | qmdp); "
          "returns (Policy, stats dict with value_b0, upper_b0, gap, stalled, ...)");
  mod.def("solve_hsvi",
          [](const Model& m, double time_limit, double target_gap, long long max_trials) {
            HsviOptions o;
            o.time_limit = time_limit;
            o.target_gap = target_gap;
            o.max_trials = max_trials;
            HsviResult r;
            {
              py::gil_scoped_release release;
              r = Hsvi(o)(m);
            }
            py::dict stats;
            stats["value_b0"] = r.value_b0;
            stats["upper_b0"] = r.upper_b0;
            stats["gap"] = r.upper_b0 - r.value_b0;
            stats["trials"] = r.trials;
            stats["backups"] = r.backups;
            stats["seconds"] = r.seconds;
            return py::make_tuple(r.value_function, stats);
          },
          py::arg("model"), py::arg("time_limit") = 60.0, py::arg("target_gap") = 0.0,
          py::arg("max_trials") = 1000000000LL,
          "HSVI (heuristic search value iteration); returns (Policy, stats dict)");
  mod.def("solve_qmdp", [](const Model& m) { return qmdp(m); }, py::arg("model"));
  mod.def("evaluate",
          [](const Model& m, const ValueFunction& v, int runs, int horizon, uint64_t seed,
             const std::string& action) {
            EvaluationResult r = evaluatePolicy(m, v, runs, horizon, seed, actionRule(action));
            return py::make_tuple(r.mean_discounted_reward, r.stderr_);
          },
          py::arg("model"), py::arg("policy"), py::arg("runs") = 1000, py::arg("horizon") = 100,
          py::arg("seed") = 1, py::arg("action") = "greedy",
          "simulated (mean discounted reward, standard error); action 'greedy' (the best "
          "vector's action) or 'lookahead' (the point backup's action)");
  mod.def("positive_reward_share",
          [](const Model& m, const ValueFunction& v, int runs, int horizon, uint64_t seed,
             const std::string& action) {
            return evaluatePolicy(m, v, runs, horizon, seed, actionRule(action))
                .positiveRewardShare();
          },
          py::arg("model"), py::arg("policy"), py::arg("runs") = 1000, py::arg("horizon") = 100,
          py::arg("seed") = 1, py::arg("action") = "greedy", "share of simulated runs that ever obtained a positive reward");
}
