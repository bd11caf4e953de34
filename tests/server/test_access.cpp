// Access control pieces: the constant-time comparison, Bearer parsing, which requests need the
// token, CORS origins, and the token options (file, environment, defaults).

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>

#include "server/auth.h"
#include "server/options.h"

namespace subfdc::server {
namespace {

TEST(TokensEqual, EqualOnlyForTheSameBytes) {
  EXPECT_TRUE(TokensEqual("abc123", "abc123"));
  EXPECT_FALSE(TokensEqual("abc123", "abc124"));
  EXPECT_FALSE(TokensEqual("abc123", "bbc123"));
  EXPECT_FALSE(TokensEqual("abc123", "abc12"));               // a prefix
  EXPECT_FALSE(TokensEqual("abc123", "abc1230"));             // longer
  EXPECT_FALSE(TokensEqual("abc", std::string("abc\0", 4)));  // padding bytes do not match
  EXPECT_FALSE(TokensEqual("abc", ""));
  EXPECT_TRUE(TokensEqual("", ""));
}

TEST(BearerToken, ParsesTheSchemeCaseInsensitively) {
  EXPECT_EQ(BearerToken("Bearer t0k"), "t0k");
  EXPECT_EQ(BearerToken("bearer  t0k "), "t0k");
  EXPECT_EQ(BearerToken("Basic dTp0"), "");
  EXPECT_EQ(BearerToken("Bearer"), "");
  EXPECT_EQ(BearerToken("t0k"), "");
}

TEST(NeedsToken, WritesAlwaysReadsOnlyWhenProtected) {
  AccessPolicy open;
  EXPECT_FALSE(NeedsToken(open, "POST", "/v1/runs"));
  AccessPolicy p{"secret", false, {}};
  EXPECT_TRUE(NeedsToken(p, "POST", "/v1/runs"));
  EXPECT_TRUE(NeedsToken(p, "DELETE", "/v1/runs/r1"));
  EXPECT_TRUE(NeedsToken(p, "PUT", "/v1/runs/r1"));
  EXPECT_FALSE(NeedsToken(p, "GET", "/v1/runs"));
  EXPECT_FALSE(NeedsToken(p, "OPTIONS", "/v1/runs"));
  p.protect_reads = true;
  EXPECT_TRUE(NeedsToken(p, "GET", "/v1/runs"));
  EXPECT_TRUE(NeedsToken(p, "HEAD", "/metrics"));
  EXPECT_FALSE(NeedsToken(p, "GET", "/healthz"));
  EXPECT_FALSE(NeedsToken(p, "GET", "/readyz"));
  EXPECT_FALSE(NeedsToken(p, "OPTIONS", "/v1/runs"));
}

TEST(NeedsToken, ThePageLoadsWithoutTheTokenItAsksFor) {
  const AccessPolicy p{"secret", true, {}};
  EXPECT_FALSE(NeedsToken(p, "GET", "/"));
  EXPECT_FALSE(NeedsToken(p, "GET", "/docs"));
  EXPECT_FALSE(NeedsToken(p, "GET", "/ui/app.js"));
  EXPECT_TRUE(NeedsToken(p, "GET", "/openapi.json"));
  EXPECT_TRUE(NeedsToken(p, "GET", "/v1/scenarios/paper"));
  EXPECT_TRUE(NeedsToken(p, "GET", "/docs/x"));
  EXPECT_TRUE(NeedsToken(p, "POST", "/ui/app.js"));
}

TEST(AllowedOrigin, StarListedOrNone) {
  EXPECT_EQ(AllowedOrigin({"", false, {"*"}}, ""), "*");
  const AccessPolicy listed{"t", false, {"https://a.example", "https://b.example"}};
  EXPECT_EQ(AllowedOrigin(listed, "https://b.example"), "https://b.example");
  EXPECT_EQ(AllowedOrigin(listed, "https://c.example"), "");
  EXPECT_EQ(AllowedOrigin(listed, ""), "");
  EXPECT_EQ(AllowedOrigin({"t", false, {}}, "https://a.example"), "");
}

class TokenOptions : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv("SUBFDC_TOKEN");
    file_ = std::filesystem::temp_directory_path() /
            ("subfdc-token-test-" + std::to_string(::getpid()));
  }
  void TearDown() override {
    unsetenv("SUBFDC_TOKEN");
    std::filesystem::remove(file_);
  }
  void Write(const std::string& text) { std::ofstream(file_) << text; }
  std::filesystem::path file_;
};

TEST_F(TokenOptions, DefaultsWithoutAToken) {
  const ServerOptions o = ParseOptions({});
  EXPECT_TRUE(o.access.token.empty());
  EXPECT_EQ(o.access.cors_origins, std::vector<std::string>{"*"});
  EXPECT_EQ(o.host, "127.0.0.1");
}

TEST_F(TokenOptions, FileTrimsTheNewlineAndDropsTheDefaultOrigin) {
  Write("s3cret-token\n");
  const ServerOptions o = ParseOptions({"--token-file", file_.string()});
  EXPECT_EQ(o.access.token, "s3cret-token");
  EXPECT_TRUE(o.access.cors_origins.empty());
  const ServerOptions c =
      ParseOptions({"--token-file", file_.string(), "--cors-origin", "https://a.example",
                    "--cors-origin", "https://b.example", "--protect-reads"});
  EXPECT_EQ(c.access.cors_origins.size(), 2u);
  EXPECT_TRUE(c.access.protect_reads);
}

TEST_F(TokenOptions, EnvironmentToken) {
  setenv("SUBFDC_TOKEN", "from-env", 1);
  EXPECT_EQ(ParseOptions({}).access.token, "from-env");
}

TEST_F(TokenOptions, BadFilesAreNamedButNotQuoted) {
  Write("has space inside");
  try {
    ParseOptions({"--token-file", file_.string()});
    FAIL() << "a token with a space was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(file_.string()), std::string::npos);
    EXPECT_EQ(std::string(e.what()).find("space inside"), std::string::npos);
  }
  Write("\n");
  EXPECT_THROW(ParseOptions({"--token-file", file_.string()}), std::invalid_argument);
  EXPECT_THROW(ParseOptions({"--token-file", "/nonexistent/token"}), std::invalid_argument);
  EXPECT_THROW(ParseOptions({"--protect-reads"}), std::invalid_argument);  // needs a token
}

}  // namespace
}  // namespace subfdc::server
