// gtest helper: expects `f()` to throw std::runtime_error whose message contains `needle`
// (the "clear error naming the file/topic" rule of the project).
#pragma once
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace sigma {

template <typename F>
void expectError(F f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one containing '" << needle << "'";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace sigma
