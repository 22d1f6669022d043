// Test helpers for error messages (docs/style.md practice 13: failures show expected and actual).
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace fbmr::testing {

// Expects `message` to contain every one of `parts`.
inline void expectContains(const std::string& message, const std::vector<std::string>& parts) {
  for (const auto& p : parts)
    EXPECT_NE(message.find(p), std::string::npos)
        << "expected the message to contain: " << p << "\n  actual message: " << message;
}

// The what() of the Error that fn throws, or "" if it throws none.
template <class Error, class Fn>
std::string messageOf(Fn&& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace fbmr::testing
