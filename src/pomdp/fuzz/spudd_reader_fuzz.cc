// libFuzzer target for the SPUDD reader: any input must parse into a consistent model or throw
// ParseError / std::runtime_error (or std::length_error / std::invalid_argument from the dd
// package); crashes and sanitizer reports are failures.
#include <cstddef>
#include <cstdint>
#include <string>

#include "pomdp/pomdp_reader.h"
#include "pomdp/spudd_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 8192) return 0;
  try {
    sigma::pomdp::FactoredModel m = sigma::pomdp::parseSpudd(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz");
    // Touch the model: every CPT is a distribution over its variable.
    for (const auto& a : m.actions)
      for (size_t i = 0; i < a.cpt.size(); ++i) {
        sigma::dd::NodeId s = m.mgr->sumOut(a.cpt[i], m.vars[i].next);
        if (m.mgr->maxLeaf(s) > 1 + 1e-6 || m.mgr->minLeaf(s) < 1 - 1e-6) __builtin_trap();
      }
  } catch (const std::logic_error&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
