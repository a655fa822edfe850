// Reader tests: every benchmark file (sizes from shared/data/pomdp/SOURCES.md), every syntax
// form against hand-computed values, and broken files whose errors must name line and token.
#include "pomdp/pomdp_reader.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <tuple>

using namespace sigma::pomdp;

namespace {

// Benchmarks: $SIGMA_POMDP_DATA if set, else the copies in models/benchmarks/.
std::string dataDir() {
  const char* env = std::getenv("SIGMA_POMDP_DATA");
  return env ? env : std::string(SIGMA_SOURCE_DIR) + "/models/benchmarks";
}

const char* kHeader =
    "discount: 0.9\nvalues: reward\nstates: a b c\nactions: go stay\nobservations: x y\n";

Model parse(const std::string& body, const std::string& header = kHeader) {
  return parsePomdp(header + body, "test.pomdp");
}

// Minimal complete body: T and O fully specified.
const char* kTO = "T: * identity\nO: * uniform\n";

}  // namespace

TEST(PomdpReader, EveryBenchmarkFileWithItsSizes) {
  struct F { const char* file; int s, a, o; double discount; };
  const F files[] = {
      {"tiger.95.POMDP", 2, 3, 2, 0.95},      {"tiger-grid.POMDP", 36, 5, 17, 0.95},
      {"hallway.POMDP", 60, 5, 21, 0.95},     {"hallway2.POMDP", 92, 5, 17, 0.95},
      {"4x3.95.POMDP", 11, 4, 6, 0.95},       {"4x4.95.POMDP", 16, 4, 2, 0.95},
      {"cheese.95.POMDP", 11, 4, 7, 0.95},    {"shuttle.95.POMDP", 8, 3, 5, 0.95},
      {"network.POMDP", 7, 4, 2, 0.95},       {"paint.95.POMDP", 4, 4, 2, 0.95},
      {"mini-hall2.pomdp", 13, 3, 9, 0.95},   {"milos-aaai97.POMDP", 20, 6, 8, 0.9}};
  for (const F& f : files) {
    SCOPED_TRACE(f.file);
    ReaderOptions opts;
    // mini-hall2 leaves T(*, 12, .) unspecified (its "T: * : 12" line is commented out).
    opts.absorb_unspecified_rows = std::string(f.file) == "mini-hall2.pomdp";
    Model m = readPomdpFile(dataDir() + "/" + f.file, opts);
    EXPECT_EQ(m.num_states, f.s);
    EXPECT_EQ(m.num_actions, f.a);
    EXPECT_EQ(m.num_observations, f.o);
    EXPECT_DOUBLE_EQ(m.discount, f.discount);
    EXPECT_NEAR(m.b0.sum(), 1.0, 1e-9);
    for (int a = 0; a < m.num_actions; ++a)
      for (int s = 0; s < m.num_states; ++s) {
        EXPECT_NEAR(m.T[a].row(s).sum(), 1.0, 1e-9);
        EXPECT_NEAR(m.O[a].row(s).sum(), 1.0, 1e-9);
      }
  }
}

TEST(PomdpReader, MiniHall2UnspecifiedRowIsAnErrorByDefault) {
  try {
    readPomdpFile(dataDir() + "/mini-hall2.pomdp");
    FAIL() << "expected ParseError";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.token(), "T: 0 : 12");
    EXPECT_NE(std::string(e.what()).find("never specified"), std::string::npos) << e.what();
  }
}

TEST(PomdpReader, TigerValuesAndNames) {
  Model m = readPomdpFile(dataDir() + "/tiger.95.POMDP");
  EXPECT_EQ(m.action_names[1], "open-left");
  EXPECT_EQ(m.state_names[1], "tiger-right");
  EXPECT_DOUBLE_EQ(m.R(0, 0), -1);    // listen
  EXPECT_DOUBLE_EQ(m.R(0, 1), -100);  // open-left with the tiger left
  EXPECT_DOUBLE_EQ(m.R(1, 1), 10);
  EXPECT_DOUBLE_EQ(m.T[0].coeff(0, 0), 1.0);  // identity
  EXPECT_DOUBLE_EQ(m.T[1].coeff(0, 1), 0.5);  // uniform
  EXPECT_DOUBLE_EQ(m.O[0].coeff(0, 0), 0.85);
  EXPECT_DOUBLE_EQ(m.O[0].coeff(1, 0), 0.15);
}

TEST(PomdpReader, CountsInsteadOfNamesAndNumericReferences) {
  Model m = parsePomdp("discount: 0.5 values: cost states: 2 actions: 1 observations: 1\n"
                       "T: 0 : 0 : 1 1.0\nT: 0 : 1 : 1 1.0\nO: * : * : 0 1.0\n"
                       "R: 0 : 0 : * : * 3\n", "t");
  EXPECT_EQ(m.num_states, 2);
  EXPECT_TRUE(m.state_names.empty());
  EXPECT_DOUBLE_EQ(m.R(0, 0), -3);  // cost -> negated reward
  EXPECT_DOUBLE_EQ(m.T[0].coeff(0, 1), 1.0);
}

TEST(PomdpReader, StartForms) {
  EXPECT_NEAR(parse(std::string("start: 0.2 0.3 0.5\n") + kTO).b0[2], 0.5, 1e-12);
  EXPECT_NEAR(parse(std::string("start: uniform\n") + kTO).b0[1], 1.0 / 3, 1e-12);
  EXPECT_NEAR(parse(std::string("start: b\n") + kTO).b0[1], 1.0, 1e-12);
  Model inc = parse(std::string("start include: a c\n") + kTO);
  EXPECT_NEAR(inc.b0[0], 0.5, 1e-12);
  EXPECT_NEAR(inc.b0[1], 0.0, 1e-12);
  Model exc = parse(std::string("start exclude: 0\n") + kTO);
  EXPECT_NEAR(exc.b0[0], 0.0, 1e-12);
  EXPECT_NEAR(exc.b0[2], 0.5, 1e-12);
  EXPECT_NEAR(parse(kTO).b0[0], 1.0 / 3, 1e-12);  // no start: uniform
}

TEST(PomdpReader, TransitionForms) {
  Model m = parse(
      "T: go\n0 1 0\n0 0 1\n1 0 0\n"
      "T: stay uniform\n"
      "T: stay : c\n0.0 0.0 1.0\n"
      "T: * : a : b 0.25\nT: * : a : a 0.75\nT: * : a : c 0.0\n"
      "O: * uniform\n");
  EXPECT_DOUBLE_EQ(m.T[0].coeff(1, 2), 1.0);
  EXPECT_DOUBLE_EQ(m.T[0].coeff(0, 1), 0.25);  // the later entries overrode row a
  EXPECT_DOUBLE_EQ(m.T[0].coeff(0, 0), 0.75);
  EXPECT_DOUBLE_EQ(m.T[1].coeff(1, 0), 1.0 / 3);
  EXPECT_DOUBLE_EQ(m.T[1].coeff(2, 2), 1.0);
  EXPECT_DOUBLE_EQ(m.T[1].coeff(0, 2), 0.0);
  EXPECT_EQ(m.T[1].row(0).nonZeros(), 2);  // the explicit 0.0 removed c
}

TEST(PomdpReader, ObservationForms) {
  Model m = parse("T: * identity\nO: go\n1 0\n0 1\n0.5 0.5\nO: stay : * : y 1.0\n"
                  "O: stay : * : x 0.0\nO: stay : b\n0.3 0.7\n");
  EXPECT_DOUBLE_EQ(m.O[0].coeff(2, 0), 0.5);
  EXPECT_DOUBLE_EQ(m.O[1].coeff(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(m.O[1].coeff(1, 0), 0.3);
}

TEST(PomdpReader, RewardIsTheExpectationOverNextStateAndObservation) {
  // From a under go: s' = b w.p. 0.4 (O: x 0.5 / y 0.5), s' = c w.p. 0.6 (O: x 1).
  Model m = parse(
      "T: go : a\n0 0.4 0.6\nT: go : b : b 1.0\nT: go : c : c 1.0\nT: stay identity\n"
      "O: * : a uniform\nO: * : b\n0.5 0.5\nO: * : c : x 1.0\n"
      "R: * : * : * : * 1\n"          // default 1 everywhere
      "R: go : a : b : y 10\n"        // single entry
      "R: go : a : c\n4 100\n"        // row over observations (y impossible at c)
      "R: stay : b\n1 2\n3 4\n5 6\n"  // matrix |S'| x |O|
      "R: stay : b : b : * 7\n");     // overrides that matrix's row b
  EXPECT_NEAR(m.R(0, 0), 0.4 * (0.5 * 1 + 0.5 * 10) + 0.6 * 4, 1e-12);
  EXPECT_NEAR(m.R(1, 1), 7.0, 1e-12);  // stay keeps b: 0.5*7 + 0.5*7
  EXPECT_NEAR(m.R(2, 1), 1.0, 1e-12);
}

TEST(PomdpReader, BrokenFilesNameLineAndToken) {
  const std::string H = kHeader;  // 5 lines
  const std::tuple<std::string, int, std::string> cases[] = {
      {H + "T: * identity\nO: * uniform\nT: go : a : b 1.5\n", 8, "1.5"},
      {H + "T: * identity\nO: * uniform\nT: jump : a : b 0.5\n", 8, "jump"},
      {H + "T: * identity\nO: * uniform\nT: go : d : b 0.5\n", 8, "d"},
      {H + "T: * identity\nO: * uniform\nT: go : 7 : b 0.5\n", 8, "7"},
      {H + "T: * identity\nO: * uniform\nT go : a : b 0.5\n", 8, "go"},
      {H + "T: * identity\nO: * uniform\nT: go : a\n0.5 0.5\nR: * : * : * : * 1\n", 10, "R"},
      {H + "T: * identity\nO: * uniform\nO: go : a\n0.5 0.5 0.5\n", 9, "0.5"},
      {H + "T: * identity\nO: * uniform\nR: go : a : b : x abc\n", 8, "abc"},
      {H + "T: * identity\nO: * uniform\nfoo\n", 8, "foo"},
      {H + "T: * identity\nO: * uniform\nT: go : a : a 0.5\n", 8, "T: go : a"},
      {H + "T: * identity\nO: * uniform\nO: stay : b : x 0.2\n", 8, "O: stay : b"},
      {H + "start: 0.5 0.6 0.1\nT: * identity\nO: * uniform\n", 6, "start"},
      {H + "start: z\nT: * identity\nO: * uniform\n", 6, "z"},
      {"discount: 1.5\n", 1, "1.5"},
      {"discount: 0.9\nvalues: money\n", 2, "money"},
      {"discount: 0.9\nstates: 3\nT: * identity\n", 3, "T"},
      {"discount: 0.9\nstates: a a\n", 2, "a"},
      {"states: 1 actions: 1 observations: 1\nT: * identity\nO: * uniform\n", 3, "<end of file>"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(std::get<0>(c));
    try {
      parsePomdp(std::get<0>(c), "broken.pomdp");
      ADD_FAILURE() << "expected a ParseError";
    } catch (const ParseError& e) {
      EXPECT_EQ(e.line(), std::get<1>(c)) << e.what();
      EXPECT_EQ(e.token(), std::get<2>(c)) << e.what();
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind("broken.pomdp:" + std::to_string(std::get<1>(c)) + ": at token '" +
                              std::get<2>(c) + "'", 0), 0u) << msg;
    }
  }
}

TEST(PomdpReader, RefusesHugeModels) {
  ReaderOptions o;
  o.max_entries = 100000;
  EXPECT_THROW(parsePomdp("discount: 0.9 states: 100000 actions: 1 observations: 1\n"
                          "T: * uniform\n", "big", o), ParseError);
}

TEST(PomdpReader, MissingFileIsAClearError) {
  try {
    readPomdpFile("/nonexistent/x.pomdp");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.pomdp"), std::string::npos);
  }
}

// Binary garbage (e.g. a gzip or a policy file given as a .pomdp) is not echoed raw: the
// message shows printable characters and \xNN escapes, at most ~40, and says why.
TEST(PomdpReader, BinaryGarbageIsEscapedInTheMessage) {
  std::string junk = "discount: 0.9\n";
  junk += std::string("\x1f\x8b\x08\x00\xff\x01\x02", 7) + std::string(200, '\x9c') + "\n";
  try {
    parsePomdp(junk, "model.pomdp");
    FAIL() << "expected a ParseError";
  } catch (const ParseError& e) {
    const std::string msg = e.what();
    for (unsigned char c : msg) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "raw byte " << int(c) << " in: " << msg;
    EXPECT_NE(msg.find("model.pomdp:2: at token '\\x1f\\x8b"), std::string::npos) << msg;
    EXPECT_NE(msg.find("binary bytes in the file"), std::string::npos) << msg;
    EXPECT_LT(msg.size(), 300u) << msg;
  }
}
