// Space::check's messages give the bounds as they were sent: std::to_string printed 2e-9 and 1e-9
// both as 0.000000 ("low (0.000000) must be below high (0.000000)", an attack probe).
#include <gtest/gtest.h>

#include <string>

#include "core/types.hpp"

namespace prefpush::engine {
namespace {

std::string message_of(const Space& s) {
  try {
    s.check();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Space, ReversedBoundsAreNamedAsSent) {
  Space s;
  s.params.push_back({"x", 2e-9, 1e-9, ""});
  EXPECT_NE(message_of(s).find("low (2e-09) must be below high (1e-09)"), std::string::npos)
      << message_of(s);
  s.params[0] = {"x", 0.1, 0.1, ""};
  EXPECT_NE(message_of(s).find("low (0.1) must be below high (0.1)"), std::string::npos)
      << message_of(s);
  s.params[0] = {"x", 1.0000000000000002, 1.0, ""};  // differs in the 17th digit
  EXPECT_NE(message_of(s).find("low (1.0000000000000002)"), std::string::npos) << message_of(s);
  s.params[0] = {"x", 0.0, 1.0, ""};
  EXPECT_EQ(message_of(s), "");
}

}  // namespace
}  // namespace prefpush::engine
