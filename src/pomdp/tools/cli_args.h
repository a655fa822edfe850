// Command-line arguments of the `pomdp` and `mdp` tools: positional words and `--key value`
// flags; the keys in `switches` take no value ("1" when given).
#pragma once
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace sigma {
namespace pomdp {

struct CliArgs {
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

inline CliArgs parseCliArgs(int argc, char** argv, int first,
                            const std::set<std::string>& switches = {}) {
  CliArgs a;
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (s.rfind("--", 0) == 0) {
      std::string key = s.substr(2);
      if (switches.count(key)) { a.flags[key] = "1"; continue; }
      if (i + 1 >= argc) throw std::invalid_argument(s + ": missing value");
      a.flags[key] = argv[++i];
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

}  // namespace pomdp
}  // namespace sigma
