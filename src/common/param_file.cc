#include "common/param_file.h"

#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace sigma {
namespace {

template <typename T, typename F>
std::function<void(const std::string&)> parser(T* v, F parse, const char* type) {
  return [v, parse, type](const std::string& s) {
    size_t used = 0;
    T x{};
    try {
      x = static_cast<T>(parse(s, &used));
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != s.size())
      throw std::invalid_argument("'" + s + "' is not " + type);
    *v = x;
  };
}

}  // namespace

ParamTable& ParamTable::add(const std::string& name, double* v) {
  return add(name, parser(v, [](const std::string& s, size_t* n) { return std::stod(s, n); }, "a number"));
}
ParamTable& ParamTable::add(const std::string& name, float* v) {
  return add(name, parser(v, [](const std::string& s, size_t* n) { return std::stod(s, n); }, "a number"));
}
ParamTable& ParamTable::add(const std::string& name, int* v) {
  return add(name, parser(v, [](const std::string& s, size_t* n) { return std::stoi(s, n); }, "an integer"));
}
ParamTable& ParamTable::add(const std::string& name, unsigned* v) {
  return add(name, parser(v, [](const std::string& s, size_t* n) { return std::stoul(s, n); }, "a non-negative integer"));
}
ParamTable& ParamTable::add(const std::string& name, unsigned long* v) {
  return add(name, parser(v, [](const std::string& s, size_t* n) { return std::stoul(s, n); }, "a non-negative integer"));
}
ParamTable& ParamTable::add(const std::string& name, bool* v) {
  return add(name, [v](const std::string& s) {
    if (s == "true" || s == "True" || s == "1") *v = true;
    else if (s == "false" || s == "False" || s == "0") *v = false;
    else throw std::invalid_argument("'" + s + "' is not true or false");
  });
}
ParamTable& ParamTable::add(const std::string& name,
                            std::function<void(const std::string&)> setter) {
  setters_[name] = std::move(setter);
  return *this;
}

std::vector<std::string> ParamTable::names() const {
  std::vector<std::string> n;
  for (const auto& kv : setters_) n.push_back(kv.first);
  return n;
}

void ParamTable::set(const std::string& name, const std::string& value,
                     const std::string& where) const {
  const auto it = setters_.find(name);
  if (it == setters_.end()) {
    std::string known;
    for (const auto& kv : setters_) known += (known.empty() ? "" : ", ") + kv.first;
    throw std::invalid_argument(where + ": " + section_ + "/" + name +
                                ": unknown parameter (known: " + known + ")");
  }
  try {
    it->second(value);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + section_ + "/" + name + ": " + e.what());
  }
}

int applyParamFile(const std::string& path, const std::vector<const ParamTable*>& tables) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const std::exception& e) {
    throw std::runtime_error("parameter file " + path + ": " + e.what());
  }
  if (!root.IsMap())
    throw std::runtime_error("parameter file " + path +
                             ": expected a map of node sections (e.g. 'visual_odometry:')");
  int n = 0;
  for (const auto& section : root) {
    const std::string name = section.first.as<std::string>();
    for (const ParamTable* t : tables) {
      if (t->section() != name) continue;
      if (!section.second.IsMap())
        throw std::runtime_error("parameter file " + path + ": section " + name +
                                 " is not a map of parameters");
      for (const auto& kv : section.second) {
        if (!kv.second.IsScalar())
          throw std::runtime_error("parameter file " + path + ": " + name + "/" +
                                   kv.first.as<std::string>() + " is not a scalar");
        try {
          t->set(kv.first.as<std::string>(), kv.second.as<std::string>(), "parameter file " + path);
        } catch (const std::invalid_argument& e) {
          throw std::runtime_error(e.what());
        }
        ++n;
      }
    }
  }
  return n;
}

}  // namespace sigma
