// Text file for a solved factored MDP: the value and policy ADDs over the state variables.
//
//   sigma_factored_policy 1
//   source <model path>
//   variables <n>            then n lines: <name> <k> <value1> .. <valuek>
//   actions <m> <name1> .. <namem>
//   value_init <v>
//   nodes <count>            then count lines, children before parents:
//     <id> L <leaf value>     or     <id> N <state variable index> <child id> x k
//   value <root id>
//   policy <root id>          (leaves: action index)
// Read by sigma_robot.factored.FactoredPolicy (Python) and readFactoredPolicy (tests).
// Written to a temp file then renamed, so an existing policy is never half-overwritten.
#pragma once
#include <string>
#include <vector>

#include "pomdp/add.h"
#include "pomdp/spudd_reader.h"

namespace sigma {
namespace pomdp {

void writeFactoredPolicy(const std::string& path, const FactoredModel& m, dd::NodeId value,
                         dd::NodeId policy, double value_init);

// A policy read back: evaluates by state values (one per variable, in file order).
struct FactoredPolicyFile {
  std::vector<FactoredVar> vars;
  std::vector<std::string> actions;
  double value_init = 0;
  struct Node {
    int var = -1;  // -1 = leaf
    double value = 0;
    std::vector<int> kids;
  };
  std::vector<Node> nodes;
  int value_root = 0, policy_root = 0;
  double lookup(int root, const std::vector<int>& values) const;
  int action(const std::vector<int>& values) const {
    return static_cast<int>(lookup(policy_root, values));
  }
  double value(const std::vector<int>& values) const { return lookup(value_root, values); }
};
FactoredPolicyFile readFactoredPolicy(const std::string& path);
// The file's value ADD rebuilt in m's manager over m's current-state variables (to resume
// value iteration from a checkpoint); throws if the variables differ from m's.
dd::NodeId valueFromPolicyFile(FactoredModel* m, const FactoredPolicyFile& p,
                               const std::string& path);

}  // namespace pomdp
}  // namespace sigma
