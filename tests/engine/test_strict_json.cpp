// parse_json_refusing_duplicate_keys: the same document as nlohmann's parse wherever no object
// repeats a key, and a named refusal wherever one does, at any depth; nesting is limited.
#include <gtest/gtest.h>

#include <string>

#include "strict_json.hpp"

namespace prefpush {
namespace {

std::string refusal(const std::string& text) {
  try {
    parse_json_refusing_duplicate_keys(text);
  } catch (const RefusedJson& e) {
    return e.what();
  }
  return "";
}

TEST(StrictJson, ParsesWhatNlohmannParsesWhenNoKeyRepeats) {
  for (const char* text :
       {R"({})", R"([])", R"(3.5)", R"({"a": 1, "b": [1, 2, {"a": 2}], "c": {"a": {"a": null}}})",
        R"([{"x": 1}, {"x": 2}, {"x": {"x": 3}}])", R"({"a": {"x": 1}, "b": {"x": 2}})",
        R"({"": 1, " ": 2, "A": 3, "a": 4})"}) {
    EXPECT_EQ(parse_json_refusing_duplicate_keys(text), nlohmann::json::parse(text)) << text;
    EXPECT_EQ(refusal(text), "") << text;
  }
}

TEST(StrictJson, ARepeatedKeyIsRefusedAtAnyDepthAndNamed) {
  EXPECT_EQ(refusal(R"({"outcome": "a", "outcome": "b"})"),
            "key \"outcome\" appears twice in one object");
  EXPECT_NE(refusal(R"({"o": {"k": 1, "k": 1}})").find("\"k\""), std::string::npos);
  EXPECT_NE(refusal(R"([1, {"k": 1, "j": [{"z": 0, "z": 0}]}])").find("\"z\""), std::string::npos);
  // The outer object's keys are still counted after a nested object has closed.
  EXPECT_NE(refusal(R"({"x": {"y": 1}, "x": 2})").find("\"x\""), std::string::npos);
  // Equal after unescaping is equal.
  EXPECT_NE(refusal(R"({"a": 1, "\u0061": 2})").find("\"a\""), std::string::npos);
  // A long key is cut in the message.
  const std::string key(5000, 'k');
  const std::string msg = refusal("{\"" + key + "\": 1, \"" + key + "\": 2}");
  EXPECT_LT(msg.size(), 120u) << msg.size();
}

// 2,000,000 nested arrays fit a 4 MiB body and took hundreds of MB to hold and walk.
TEST(StrictJson, NestingDeeperThanTheLimitIsRefused) {
  const auto nested = [](int n, char open, char close) {
    std::string t;
    for (int i = 0; i < n; ++i) t += open == '{' ? "{\"k\":" : "[";
    t += "1";
    for (int i = 0; i < n; ++i) t += close;
    return t;
  };
  for (const char* pair : {"[]", "{}"}) {
    EXPECT_EQ(refusal(nested(kMaxJsonDepth, pair[0], pair[1])), "") << pair;
    EXPECT_EQ(refusal(nested(kMaxJsonDepth + 1, pair[0], pair[1])), "nested deeper than 64 levels")
        << pair;
  }
  EXPECT_EQ(refusal(nested(2000000, '[', ']')), "nested deeper than 64 levels");
}

TEST(StrictJson, TextThatIsNotJsonIsAParseError) {
  EXPECT_THROW(parse_json_refusing_duplicate_keys("{\"a\": "), nlohmann::json::parse_error);
  EXPECT_THROW(parse_json_refusing_duplicate_keys(""), nlohmann::json::parse_error);
}

}  // namespace
}  // namespace prefpush
