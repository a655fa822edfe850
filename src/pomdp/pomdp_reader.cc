#include "pomdp/pomdp_reader.h"

#include "pomdp/pomdp_rows.h"
#include "pomdp/text_tokens.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unordered_map>

namespace sigma {
namespace pomdp {
namespace {

bool parseNumber(const std::string& t, double* v) {
  if (t.empty()) return false;
  for (char c : t)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.' ||
          c == 'e' || c == 'E'))
      return false;
  if (!(std::isdigit(static_cast<unsigned char>(t[0])) || t[0] == '+' || t[0] == '-' ||
        t[0] == '.'))
    return false;
  char* end = nullptr;
  *v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(*v);
}

class Parser {
 public:
  Parser(const std::string& text, const std::string& source, const ReaderOptions& opts)
      : toks_(tokenize(text, ":", "#")), source_(source), opts_(opts), budget_(opts.max_entries) {}

  Model run();

 private:
  [[noreturn]] void fail(const std::string& what, size_t at) const {
    std::string tok = at < toks_.size() ? toks_[at].text : "<end of file>";
    int line = at < toks_.size() ? toks_[at].line : (toks_.empty() ? 1 : toks_.back().line);
    failAt(what, line, tok);
  }
  // The token as it may be printed: non-printable bytes as \xNN, at most 40 characters, and
  // a hint when it is binary data (a file that is not a text .pomdp).
  static std::string printable(const std::string& tok, bool* binary) {
    std::string out;
    int odd = 0;
    for (unsigned char c : tok) {
      if (c >= 0x20 && c < 0x7f) {
        out += static_cast<char>(c);
      } else {
        ++odd;
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\x%02x", c);
        out += buf;
      }
      if (out.size() > 40) {
        out += "...";
        break;
      }
    }
    *binary = odd > 0;
    return out;
  }
  [[noreturn]] void failAt(const std::string& what, int line, const std::string& tok) const {
    std::ostringstream os;
    bool binary = false;
    const std::string shown = printable(tok, &binary);
    os << source_ << ":" << line << ": at token '" << shown << "': " << what;
    if (binary) os << " (binary bytes in the file: is it a text .pomdp file?)";
    throw ParseError(os.str(), line, tok);
  }
  bool atEnd(size_t k = 0) const { return pos_ + k >= toks_.size(); }
  const std::string& peek(size_t k = 0) const {
    static const std::string kEnd;
    return atEnd(k) ? kEnd : toks_[pos_ + k].text;
  }
  void expectColon(const char* after) {
    if (peek() != ":") fail(std::string("expected ':' after '") + after + "'", pos_);
    ++pos_;
  }
  double number(const char* what) {
    double v;
    if (atEnd() || !parseNumber(peek(), &v)) fail(std::string("expected ") + what, pos_);
    ++pos_;
    return v;
  }
  bool isNumberAhead() const {
    double v;
    return !atEnd() && parseNumber(peek(), &v);
  }
  double probability() {
    size_t at = pos_;
    double p = number("a probability");
    if (p < 0 || p > 1 + opts_.sum_tolerance) fail("probability outside [0, 1]", at);
    return p;
  }
  std::vector<double> numbers(size_t count, bool probs, const char* what) {
    std::vector<double> v(count);
    for (size_t i = 0; i < count; ++i) {
      if (!isNumberAhead()) {
        std::ostringstream os;
        os << what << ": expected " << count << " numbers, found " << i;
        fail(os.str(), pos_);
      }
      v[i] = probs ? probability() : number("a number");
    }
    if (isNumberAhead()) {
      std::ostringstream os;
      os << what << ": more than the " << count << " numbers expected";
      fail(os.str(), pos_);
    }
    return v;
  }
  void checkBudget(size_t at) {
    if (budget_ < 0) fail("model too large (more than max_entries matrix entries)", at);
  }

  void preambleCount(std::vector<std::string>* names, int* count, const char* what);
  int entity(const std::vector<std::string>& names, int n, const char* kind);
  std::vector<int> range(int idx, int n) const { return wildcardRange(idx, n); }
  void requireSizes(size_t at) {
    if (nS_ <= 0 || nA_ <= 0 || nO_ <= 0)
      fail("states, actions and observations must be declared before this", at);
    if (!stores_ready_) {
      long long rows = static_cast<long long>(nA_) * nS_;
      // Guards every per-state allocation (rows, dense rows, the |A||Z| (|S|+1) indices of TO).
      if (rows > opts_.max_entries || nS_ > opts_.max_entries || nO_ > opts_.max_entries ||
          rows * nO_ > 4 * opts_.max_entries)
        fail("model too large (see ReaderOptions::max_entries)", at);
      T_.init(static_cast<int>(rows), nS_, &budget_);
      O_.init(static_cast<int>(rows), nO_, &budget_);
      stores_ready_ = true;
    }
  }
  void parseStart();
  void parseTransition();
  void parseObservation();
  void parseReward();
  void checkRows(const RowStore& st, const char* kind) const;

  std::vector<Token> toks_;
  std::string source_;
  ReaderOptions opts_;
  size_t pos_ = 0;
  long long budget_;

  bool have_discount_ = false, cost_ = false, have_start_ = false, stores_ready_ = false;
  double discount_ = 0;
  int nS_ = 0, nA_ = 0, nO_ = 0;
  std::vector<std::string> sNames_, aNames_, oNames_;
  std::vector<double> start_;
  RowStore T_, O_;  // rows indexed a * nS + s
  std::vector<RewardStmt> rewards_;
};

void Parser::preambleCount(std::vector<std::string>* names, int* count, const char* what) {
  size_t at = pos_;
  if (*count > 0) fail(std::string("'") + what + "' declared twice", at - 2);
  double v;
  if (parseNumber(peek(), &v)) {
    if (v != std::floor(v) || v < 1 || v > 1e8) fail(std::string("bad number of ") + what, pos_);
    *count = static_cast<int>(v);
    ++pos_;
    return;
  }
  std::unordered_map<std::string, int> seen;
  while (!atEnd() && peek(1) != ":" &&
         !(peek() == "start" && (peek(1) == "include" || peek(1) == "exclude"))) {
    const std::string& t = peek();
    if (std::isdigit(static_cast<unsigned char>(t[0])) || t == "*")
      fail(std::string("a name in the ") + what + " list must not begin with a digit", pos_);
    if (seen.count(t)) fail(std::string("duplicate name in the ") + what + " list", pos_);
    seen[t] = 1;
    names->push_back(t);
    ++pos_;
  }
  if (names->empty()) fail(std::string("expected a count or names for ") + what, at);
  *count = static_cast<int>(names->size());
}

int Parser::entity(const std::vector<std::string>& names, int n, const char* kind) {
  if (atEnd()) fail(std::string("expected ") + kind, pos_);
  const std::string& t = peek();
  if (t == "*") { ++pos_; return -1; }
  double v;
  if (std::isdigit(static_cast<unsigned char>(t[0]))) {
    if (!parseNumber(t, &v) || v != std::floor(v))
      fail(std::string("expected ") + kind + " (name, number or '*')", pos_);
    if (v < 0 || v >= n) fail(std::string(kind) + " number out of range", pos_);
    ++pos_;
    return static_cast<int>(v);
  }
  int idx = indexOf(names, t);
  if (idx < 0) fail(std::string("unknown ") + kind, pos_);
  ++pos_;
  return idx;
}

void Parser::parseStart() {
  size_t at = pos_ - 1;
  requireSizes(at);
  if (have_start_) fail("'start' given twice", at);
  have_start_ = true;
  if (peek() == "include" || peek() == "exclude") {
    bool include = peek() == "include";
    ++pos_;
    expectColon(include ? "include" : "exclude");
    std::vector<bool> in(nS_, !include);
    int k = 0;
    while (!atEnd() && peek(1) != ":") {
      int s = entity(sNames_, nS_, "state");
      for (int i : range(s, nS_)) in[i] = include;
      ++k;
    }
    if (k == 0) fail("expected a list of states", pos_);
    int cnt = static_cast<int>(std::count(in.begin(), in.end(), true));
    if (cnt == 0) fail("start: no state left", pos_ - 1);
    start_.assign(nS_, 0.0);
    for (int i = 0; i < nS_; ++i) start_[i] = in[i] ? 1.0 / cnt : 0.0;
    return;
  }
  expectColon("start");
  if (peek() == "uniform") {
    ++pos_;
    start_.assign(nS_, 1.0 / nS_);
    return;
  }
  if (!isNumberAhead()) {
    int s = entity(sNames_, nS_, "state");
    if (s < 0) { start_.assign(nS_, 1.0 / nS_); return; }
    start_.assign(nS_, 0.0);
    start_[s] = 1.0;
    return;
  }
  start_ = numbers(nS_, true, "start");
  double sum = 0;
  for (double p : start_) sum += p;
  if (std::fabs(sum - 1.0) > opts_.sum_tolerance)
    failAt("start probabilities sum to " + std::to_string(sum) + ", not 1", toks_[at].line,
           "start");
}

void Parser::parseTransition() {
  size_t at = pos_ - 1;
  requireSizes(at);
  expectColon("T");
  int a = entity(aNames_, nA_, "action");
  int ln = toks_[at].line;
  auto as = range(a, nA_);
  if (peek() == ":") {
    ++pos_;
    int s = entity(sNames_, nS_, "state");
    auto ss = range(s, nS_);
    if (peek() == ":") {
      ++pos_;
      int sp = entity(sNames_, nS_, "state");
      double p = probability();
      for (int ai : as)
        for (int si : ss)
          for (int spi : range(sp, nS_))
            if (!T_.set(ai * nS_ + si, spi, p, ln)) checkBudget(at);
      checkBudget(at);
      return;
    }
    std::vector<double> row;
    if (peek() == "uniform") { ++pos_; row.assign(nS_, 1.0 / nS_); }
    else if (peek() == "reset")  // back to the start distribution
      ++pos_, row = have_start_ ? start_ : std::vector<double>(nS_, 1.0 / nS_);
    else row = numbers(nS_, true, "T row");
    for (int ai : as)
      for (int si : ss)
        if (!T_.setDense(ai * nS_ + si, row, ln)) checkBudget(at);
    checkBudget(at);
    return;
  }
  if (peek() == "uniform" || peek() == "identity") {
    bool id = peek() == "identity";
    ++pos_;
    std::vector<double> row(nS_, id ? 0.0 : 1.0 / nS_);
    for (int ai : as)
      for (int si = 0; si < nS_; ++si) {
        if (id) row.assign(nS_, 0.0), row[si] = 1.0;
        if (!T_.setDense(ai * nS_ + si, row, ln)) checkBudget(at);
      }
    checkBudget(at);
    return;
  }
  if (static_cast<long long>(nS_) * nS_ > opts_.max_entries) fail("model too large", at);
  std::vector<double> all = numbers(static_cast<size_t>(nS_) * nS_, true, "T matrix");
  for (int ai : as)
    for (int si = 0; si < nS_; ++si) {
      std::vector<double> row(all.begin() + si * nS_, all.begin() + (si + 1) * nS_);
      if (!T_.setDense(ai * nS_ + si, row, ln)) checkBudget(at);
    }
  checkBudget(at);
}

void Parser::parseObservation() {
  size_t at = pos_ - 1;
  requireSizes(at);
  expectColon("O");
  int a = entity(aNames_, nA_, "action");
  int ln = toks_[at].line;
  auto as = range(a, nA_);
  if (peek() == ":") {
    ++pos_;
    int sp = entity(sNames_, nS_, "state");
    auto ss = range(sp, nS_);
    if (peek() == ":") {
      ++pos_;
      int o = entity(oNames_, nO_, "observation");
      double p = probability();
      for (int ai : as)
        for (int si : ss)
          for (int oi : range(o, nO_))
            if (!O_.set(ai * nS_ + si, oi, p, ln)) checkBudget(at);
      checkBudget(at);
      return;
    }
    std::vector<double> row;
    if (peek() == "uniform") { ++pos_; row.assign(nO_, 1.0 / nO_); }
    else row = numbers(nO_, true, "O row");
    for (int ai : as)
      for (int si : ss)
        if (!O_.setDense(ai * nS_ + si, row, ln)) checkBudget(at);
    checkBudget(at);
    return;
  }
  if (peek() == "uniform") {
    ++pos_;
    std::vector<double> row(nO_, 1.0 / nO_);
    for (int ai : as)
      for (int si = 0; si < nS_; ++si)
        if (!O_.setDense(ai * nS_ + si, row, ln)) checkBudget(at);
    checkBudget(at);
    return;
  }
  if (static_cast<long long>(nS_) * nO_ > opts_.max_entries) fail("model too large", at);
  std::vector<double> all = numbers(static_cast<size_t>(nS_) * nO_, true, "O matrix");
  for (int ai : as)
    for (int si = 0; si < nS_; ++si) {
      std::vector<double> row(all.begin() + si * nO_, all.begin() + (si + 1) * nO_);
      if (!O_.setDense(ai * nS_ + si, row, ln)) checkBudget(at);
    }
  checkBudget(at);
}

void Parser::parseReward() {
  size_t at = pos_ - 1;
  requireSizes(at);
  expectColon("R");
  int a = entity(aNames_, nA_, "action");
  expectColon("R: <action>");
  int s = entity(sNames_, nS_, "state");
  auto add = [&](int sp, int o, double v) {
    if (--budget_ < 0) fail("model too large (more than max_entries reward entries)", at);
    rewards_.push_back({a, s, sp, o, v});
  };
  if (peek() == ":") {
    ++pos_;
    int sp = entity(sNames_, nS_, "state");
    if (peek() == ":") {
      ++pos_;
      int o = entity(oNames_, nO_, "observation");
      add(sp, o, number("a reward"));
      return;
    }
    std::vector<double> row = numbers(nO_, false, "R row");
    for (int o = 0; o < nO_; ++o) add(sp, o, row[o]);
    return;
  }
  if (static_cast<long long>(nS_) * nO_ > opts_.max_entries) fail("model too large", at);
  std::vector<double> all = numbers(static_cast<size_t>(nS_) * nO_, false, "R matrix");
  for (int sp = 0; sp < nS_; ++sp)
    for (int o = 0; o < nO_; ++o) add(sp, o, all[static_cast<size_t>(sp) * nO_ + o]);
}

void Parser::checkRows(const RowStore& st, const char* kind) const {
  for (size_t r = 0; r < st.rows.size(); ++r) {
    double sum = 0;
    for (auto& e : st.rows[r]) sum += e.second;
    if (std::fabs(sum - 1.0) <= opts_.sum_tolerance) continue;
    int a = static_cast<int>(r) / nS_, s = static_cast<int>(r) % nS_;
    auto nm = [](const std::vector<std::string>& n, int i) {
      return n.empty() ? std::to_string(i) : n[i];
    };
    std::ostringstream tok;
    tok << kind << ": " << nm(aNames_, a) << " : " << nm(sNames_, s);
    int line = st.line[r] ? st.line[r] : (toks_.empty() ? 1 : toks_.back().line);
    failAt(std::string(kind) + " row sums to " + std::to_string(sum) + ", not 1" +
               (st.line[r] ? "" : " (never specified)"),
           line, tok.str());
  }
}

Model Parser::run() {
  while (!atEnd()) {
    size_t at = pos_;
    const std::string kw = peek();
    ++pos_;
    if (kw == "discount") {
      expectColon("discount");
      size_t vat = pos_;
      discount_ = number("the discount factor");
      if (discount_ < 0 || discount_ > 1) fail("discount must be in [0, 1]", vat);
      have_discount_ = true;
    } else if (kw == "values") {
      expectColon("values");
      if (peek() == "reward") cost_ = false;
      else if (peek() == "cost") cost_ = true;
      else fail("expected 'reward' or 'cost'", pos_);
      ++pos_;
    } else if (kw == "states") {
      expectColon("states");
      if (stores_ready_) fail("'states' must precede start/T/O/R", at);
      preambleCount(&sNames_, &nS_, "states");
    } else if (kw == "actions") {
      expectColon("actions");
      if (stores_ready_) fail("'actions' must precede start/T/O/R", at);
      preambleCount(&aNames_, &nA_, "actions");
    } else if (kw == "observations") {
      expectColon("observations");
      if (stores_ready_) fail("'observations' must precede start/T/O/R", at);
      preambleCount(&oNames_, &nO_, "observations");
    } else if (kw == "start") {
      parseStart();
    } else if (kw == "T") {
      parseTransition();
    } else if (kw == "O") {
      parseObservation();
    } else if (kw == "R") {
      parseReward();
    } else {
      fail("unexpected token (expected discount, values, states, actions, observations, "
           "start, T, O or R)", at);
    }
  }
  if (!have_discount_) fail("missing 'discount:'", pos_);
  requireSizes(pos_);
  if (opts_.absorb_unspecified_rows)
    for (size_t r = 0; r < T_.rows.size(); ++r)
      if (T_.line[r] == 0) T_.rows[r] = {{static_cast<int>(r) % nS_, 1.0}};
  checkRows(T_, "T");
  checkRows(O_, "O");

  Model m;
  m.num_states = nS_;
  m.num_actions = nA_;
  m.num_observations = nO_;
  m.discount = discount_;
  m.state_names = sNames_;
  m.action_names = aNames_;
  m.observation_names = oNames_;
  m.T.resize(nA_);
  m.O.resize(nA_);
  for (int a = 0; a < nA_; ++a) {
    std::vector<Eigen::Triplet<double>> tt, ot;
    for (int s = 0; s < nS_; ++s) {
      size_t r = static_cast<size_t>(a) * nS_ + s;
      double ts = 0, os = 0;
      for (auto& e : T_.rows[r]) ts += e.second;
      for (auto& e : O_.rows[r]) os += e.second;
      for (auto& e : T_.rows[r]) if (e.second != 0) tt.emplace_back(s, e.first, e.second / ts);
      for (auto& e : O_.rows[r]) if (e.second != 0) ot.emplace_back(s, e.first, e.second / os);
    }
    m.T[a].resize(nS_, nS_);
    m.T[a].setFromTriplets(tt.begin(), tt.end());
    m.O[a].resize(nS_, nO_);
    m.O[a].setFromTriplets(ot.begin(), ot.end());
  }
  m.R = expectedRewards(T_, O_, rewards_, nA_, nS_, cost_);
  m.b0 = Eigen::VectorXd::Constant(nS_, 1.0 / nS_);
  if (have_start_) {
    double sum = 0;
    for (double p : start_) sum += p;
    for (int s = 0; s < nS_; ++s) m.b0[s] = start_[s] / sum;
  }
  m.finalize();
  return m;
}

}  // namespace

Model parsePomdp(const std::string& text, const std::string& source, const ReaderOptions& opts) {
  Parser p(text, source, opts);
  return p.run();
}

Model readPomdpFile(const std::string& path, const ReaderOptions& opts) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open POMDP file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parsePomdp(ss.str(), path, opts);
}

}  // namespace pomdp
}  // namespace sigma
