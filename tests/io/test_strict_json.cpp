// JSON read strictly (io/strict_json.hpp): a key repeated in one object refused, with the
// pointer of the repeat and its line; everything else parsed as nlohmann parses it.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "apogee/io/strict_json.hpp"

namespace apogee {
namespace {

using nlohmann::ordered_json;

//! The DuplicateJsonKey parsing `text` throws (fails the test if none).
DuplicateJsonKey duplicate_in(const std::string& text) {
  try {
    parse_json_unique_keys(text);
  } catch (const DuplicateJsonKey& e) {
    return e;
  }
  ADD_FAILURE() << "no DuplicateJsonKey for " << text;
  return {"", "", 0};
}

TEST(StrictJson, ParsesAsNlohmannDoesWithoutRepeats) {
  const std::string text = R"({"b": [1, {"x": 2, "y": [3]}], "a": {"x": 1}, "c": "x"})";
  EXPECT_EQ(parse_json_unique_keys(text), ordered_json::parse(text));
  EXPECT_EQ(parse_json_unique_keys(text).begin().key(), "b") << "key order kept";
  // The same key in different objects is no repeat.
  EXPECT_NO_THROW(parse_json_unique_keys(R"([{"k": 1}, {"k": 2}, {"a": {"k": 3}, "k": 4}])"));
}

TEST(StrictJson, RepeatNamedByPointerAndLine) {
  DuplicateJsonKey e = duplicate_in("{\"a\": 1,\n \"b\": 2,\n \"a\": 3}");
  EXPECT_EQ(e.pointer(), "/a");
  EXPECT_EQ(e.key(), "a");
  EXPECT_EQ(e.line(), 3U);
  e = duplicate_in(
      "{\"cases\": [\n{\"case\": 0},\n{\"case\": 1, \"x\": {\"y\": 1,\n\n \"y\": 2}}]}");
  EXPECT_EQ(e.pointer(), "/cases/1/x/y");
  EXPECT_EQ(e.line(), 5U);
  // Pointer tokens escaped per RFC 6901.
  EXPECT_EQ(duplicate_in(R"({"a/b": {"~": 1, "~": 2}})").pointer(), "/a~1b/~0");
  EXPECT_EQ(json_pointer_token("a/~b"), "a~1~0b");
}

TEST(StrictJson, CallerRulesSeeEveryEventFirst) {
  int objects = 0;
  const ordered_json::parser_callback_t count = [&](int, ordered_json::parse_event_t event,
                                                    ordered_json&) {
    if (event == ordered_json::parse_event_t::object_start && ++objects > 2)
      throw std::runtime_error("too many objects");
    return true;
  };
  EXPECT_NO_THROW(parse_json_unique_keys(R"({"a": {}})", count));
  EXPECT_EQ(objects, 2);
  EXPECT_THROW(parse_json_unique_keys(R"({"a": {}, "b": {}})", count), std::runtime_error);
  EXPECT_THROW(parse_json_unique_keys("{\"a\": 1,}"), ordered_json::parse_error);
}

}  // namespace
}  // namespace apogee
