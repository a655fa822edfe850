// Reader for SPUDD factored MDP files and Symbolic Perseus' POMDP extension (both dialects).
//
// Binary SPUDD 1.x: `variables (a b c)` (every variable boolean, values true/false), CPT trees
// `(a (then) (else))` whose leaves are P(x' = true), `reward`, `discount`, `tolerance`.
// Multi-valued SPUDD 3.x / Symbolic Perseus: `(variables (x v1 v2 ..) ..)`,
// `(observations (o v1 ..) ..)`, `init DD`, `unnormalised`, `dd NAME DD enddd`,
// `action NAME  x DD ..  [observe o DD .. endobserve]  [cost DD]  endaction`, `reward DD`,
// `discount G`, `tolerance E` | `horizon H`. A DD is `(NUMBER)`, `(NAME)` (a `dd` defined
// earlier, `SAMEx` = [x' = x], or the shorthand `x<value>` = [x' = value], also for an
// observation variable), `(VAR (value DD) ..)` with VAR a state variable `x`, a next-state
// variable `x'` or an observation `o'`, a positional `(VAR DD DD ..)` (one DD per value in
// declaration order, the binary dialect's form), or `[+ DD ..]` / `[* DD ..]`.
// Comments run from `//` to the end of the line.
//
// Checks: every name is declared; a CPT for x depends on current variables, x' and possibly
// other next-state variables (synchronic arcs, coffee.90.SPUDD has one), and sums to 1 over x' (within 1e-4, then renormalised; `unnormalised` files are normalised);
// an observation CPT depends on next-state variables and o' and sums to 1 over o'; cost,
// reward and init depend on current variables only. An action that gives no CPT for a
// variable leaves it unchanged (SAMEx); one with no CPT for an observation makes it uniform.
// Binary-dialect nodes with more than two branches keep the first two (as Sanner's reader
// does) and add a warning. Errors throw pomdp::ParseError "<file>:<line>: <what>".
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "pomdp/add.h"

namespace sigma {
namespace pomdp {

struct FactoredVar {
  std::string name;
  std::vector<std::string> values;
  int cur = -1;   // dd variable of x (state variables only)
  int next = -1;  // dd variable of x' (o' for observation variables)
};

struct FactoredAction {
  std::string name;
  std::vector<dd::NodeId> cpt;  // per state variable: P(x' | x), over current vars and x'
  std::vector<dd::NodeId> obs;  // per observation variable: P(o' | x'), over next vars and o'
  dd::NodeId cost = 0;          // over current variables (a negated reward)
};

struct FactoredModel {
  std::shared_ptr<dd::Manager> mgr;
  std::string source;
  bool binary_dialect = false;
  std::vector<FactoredVar> vars;  // file order; dd order x0 x0' x1 x1' .. (or VarOrder) o0' ..
  std::vector<FactoredVar> obs;
  std::vector<FactoredAction> actions;
  dd::NodeId reward = 0;   // over current variables
  dd::NodeId init = 0;     // normalised distribution over current variables (uniform if none)
  bool has_init = false;
  double discount = 0.9;
  double tolerance = 0.0;  // 0 when absent
  int horizon = 0;         // 0 = infinite horizon
  std::vector<std::string> warnings;  // "<file>:<line>: what" for tolerated oddities
  bool isPomdp() const { return !obs.empty(); }
  double numStates() const;  // product of domain sizes (may exceed 2^53)
  // Every node id the model holds (for dd::Manager::collect).
  std::vector<dd::NodeId*> roots();
  // [cur var of x] -> next var of x and back (for dd::Manager::rename).
  std::vector<int> primeMap() const;
  std::vector<int> unprimeMap() const;
  int actionIndex(const std::string& name) const;
  int varIndex(const std::string& name) const;
};

// The order of the dd variables (x x' pairs, the root side first): the file's (default), or
// controlled first: the variables whose CPT differs between actions and those their CPTs test
// (transitively) on top in file order, then the others by depth-first search over "x's CPT
// tests y" (a chain of variables testing each other stays contiguous). A static ordering
// heuristic: traffic_inst's 8 light signals go on top, then its 24 cells road by road (the
// file interleaves two roads), which keeps the value ADDs far smaller (docs/pomdp_factored.md).
// FactoredModel::vars stays in file order either way; only the dd indices differ.
enum class VarOrder { File, ControlledFirst };
FactoredModel parseSpudd(const std::string& text, const std::string& source = "<string>",
                         VarOrder order = VarOrder::File);
// Reads and parses a file; throws ParseError (or std::runtime_error if unreadable).
FactoredModel readSpuddFile(const std::string& path, VarOrder order = VarOrder::File);

}  // namespace pomdp
}  // namespace sigma
