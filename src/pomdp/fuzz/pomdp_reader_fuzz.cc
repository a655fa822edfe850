// libFuzzer target: any input must either parse into a consistent model or throw ParseError /
// std::runtime_error; crashes, sanitizer reports and other exceptions are failures.
#include <cstddef>
#include <cstdint>
#include <string>

#include "pomdp/pomdp_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sigma::pomdp::ReaderOptions opts;
  opts.max_entries = 200000;  // bounded memory per input
  try {
    sigma::pomdp::Model m =
        sigma::pomdp::parsePomdp(std::string(reinterpret_cast<const char*>(data), size), "fuzz",
                                 opts);
    // Touch the derived model so inconsistencies surface under ASan.
    if (m.b0.size() != m.num_states || m.R.rows() != m.num_states) __builtin_trap();
    Eigen::VectorXd b;
    m.updateBelief(m.b0, 0, 0, &b);
  } catch (const sigma::pomdp::ParseError&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
