// Reader for A. R. Cassandra's `.pomdp` file format (pomdp-solve "Input POMDP File Format").
//
// Supported: the preamble `discount:`, `values: reward|cost`, `states:/actions:/observations:`
// as a count or a list of names; `start:` as |S| probabilities, `uniform`, one state name,
// `start include: ...` or `start exclude: ...` (uniform over the included / non-excluded
// states); `reset` as a T row (= the start distribution); T/O/R entries as single entries, rows, whole matrices, `uniform`, `identity` (T),
// `*` wildcards anywhere an index may appear, names or 0-based numbers; the last definition
// of an entry wins; unspecified entries are 0. `R: a : s : s' : o` is reduced to the expected
// immediate reward R(s,a) = sum_{s',o} T(s,a,s') O(a,s',o) R(a,s,s',o). `values: cost`
// negates every reward so that all solvers maximise. Without `start:` b0 is uniform.
//
// Errors throw ParseError with "<file>:<line>: at token '<tok>': <what>". Every T(a,s,.),
// O(a,s',.) and the start vector must sum to 1 within `sum_tolerance` (then renormalised).
#pragma once
#include <stdexcept>
#include <string>

#include "pomdp/model.h"

namespace sigma {
namespace pomdp {

class ParseError : public std::runtime_error {
 public:
  ParseError(const std::string& msg, int line, const std::string& token)
      : std::runtime_error(msg), line_(line), token_(token) {}
  int line() const { return line_; }
  const std::string& token() const { return token_; }

 private:
  int line_;
  std::string token_;
};

struct ReaderOptions {
  double sum_tolerance = 1e-4;  // |sum of a probability row - 1| allowed
  // Upper bound on stored matrix entries (guards against "states: 1000000" + "T: * uniform").
  long long max_entries = 200000000;
  // A T(a,s,.) row that no statement ever mentions is an error unless this is set; then the
  // state is made absorbing under that action (mini-hall2.pomdp has such a row).
  bool absorb_unspecified_rows = false;
};

// Parses `text`; `source` names the file in error messages.
Model parsePomdp(const std::string& text, const std::string& source = "<string>",
                 const ReaderOptions& opts = ReaderOptions());
// Reads and parses a file; throws ParseError (or std::runtime_error if unreadable).
Model readPomdpFile(const std::string& path, const ReaderOptions& opts = ReaderOptions());

}  // namespace pomdp
}  // namespace sigma
