// The bounds ParseJsonBody puts on a body before any field is read, each tested at the bound
// and one past it.

#include <gtest/gtest.h>

#include <string>

#include "api/json_body.h"

namespace subfdc::api {
namespace {

std::string Nested(std::size_t levels) {
  return std::string(levels, '[') + std::string(levels, ']');
}

std::string ArrayOf(std::size_t items) {
  std::string text = "[";
  for (std::size_t i = 0; i < items; ++i) text += i ? ",0" : "0";
  return text + "]";
}

TEST(JsonBody, NestingUpToTheDepthLimit) {
  EXPECT_NO_THROW(ParseJsonBody(Nested(kMaxJsonDepth)));
  EXPECT_THROW(ParseJsonBody(Nested(kMaxJsonDepth + 1)), JsonBodyError);
  // Far deeper than any stack would take recursively: refused at the bound, not by a crash.
  EXPECT_THROW(ParseJsonBody(std::string(1000000, '[')), JsonBodyError);
  EXPECT_THROW(ParseJsonBody(std::string(500000, '{') + "\"a\":"), JsonBodyError);
}

TEST(JsonBody, StringsAndKeysUpToTheLengthLimit) {
  const std::string at = std::string(kMaxJsonStringBytes, 'x');
  EXPECT_NO_THROW(ParseJsonBody("\"" + at + "\""));
  EXPECT_NO_THROW(ParseJsonBody("{\"" + at + "\": 1}"));
  EXPECT_THROW(ParseJsonBody("[\"" + at + "y\"]"), JsonBodyError);
  try {
    ParseJsonBody("{\"" + at + "y\": 1}");
    FAIL() << "a key over the limit was accepted";
  } catch (const JsonBodyError& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(kMaxJsonStringBytes + 1)),
              std::string::npos)
        << e.what();
  }
}

TEST(JsonBody, ArraysUpToTheItemLimit) {
  EXPECT_EQ(ParseJsonBody(ArrayOf(kMaxJsonArrayItems)).size(), kMaxJsonArrayItems);
  EXPECT_THROW(ParseJsonBody(ArrayOf(kMaxJsonArrayItems + 1)), JsonBodyError);
}

TEST(JsonBody, NumbersAreFiniteOrRefused) {
  EXPECT_THROW(ParseJsonBody("[NaN]"), JsonBodyError);
  EXPECT_THROW(ParseJsonBody("[Infinity]"), JsonBodyError);
  EXPECT_THROW(ParseJsonBody("[1e999]"), JsonBodyError);
  EXPECT_THROW(ParseJsonBody("[-1e999]"), JsonBodyError);
  EXPECT_DOUBLE_EQ(ParseJsonBody("[1.7976931348623157e308]")[0].get<double>(),
                   1.7976931348623157e308);
}

TEST(JsonBody, MalformedTextIsAnError) {
  EXPECT_THROW(ParseJsonBody(""), JsonBodyError);
  EXPECT_THROW(ParseJsonBody("{\"a\": "), JsonBodyError);
  EXPECT_THROW(ParseJsonBody("{} {}"), JsonBodyError);
  EXPECT_THROW(ParseJsonBody("\"\xff\""), JsonBodyError);  // not UTF-8
}

}  // namespace
}  // namespace subfdc::api
