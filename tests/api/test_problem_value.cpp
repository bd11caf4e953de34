// Offending values echoed into problems: long strings are cut, and the cut never splits a UTF-8
// character (found by tests/fuzz/fuzz_run_request: the 422 answer then failed to serialize and
// the server answered 500).

#include <gtest/gtest.h>

#include <string>

#include "api/field_reader.h"
#include "api/problem.h"

namespace subfdc::api {
namespace {

TEST(ProblemValue, CutsLongStringsBetweenCharacters) {
  for (const std::string character : {"\xc3\xa9", "\xe2\x82\xac", "\xf0\x9f\x8c\x8a"}) {
    for (std::size_t prefix = 0; prefix < 4; ++prefix) {
      std::string text(prefix, 'a');
      for (int i = 0; i < 300; ++i) text += character;
      const nlohmann::json value = ProblemValue(text);
      const std::string& cut = value.get_ref<const std::string&>();
      ASSERT_LT(cut.size(), text.size());
      EXPECT_EQ(cut.substr(cut.size() - 3), "...");
      // A whole number of characters before the ellipsis.
      EXPECT_EQ((cut.size() - 3 - prefix) % character.size(), 0u) << cut;
      const std::vector<FieldProblem> problems = {{"/x", value, "must be short"}};
      EXPECT_NO_THROW(Describe(problems));
      EXPECT_NO_THROW(ProblemJson(422, "t", "d", problems).dump());
    }
  }
}

TEST(ProblemValue, KeepsShortStringsWhole) {
  EXPECT_EQ(ProblemValue("\xe2\x82\xac"), "\xe2\x82\xac");
}

}  // namespace
}  // namespace subfdc::api
