// The connection options, and the stream httplib reads a request through: the buffered head, how
// much of the declared body was consumed, the body-rate deadline (over a socketpair; the whole
// server's behaviour on real connections is tests/connections'); the encodings a request may be
// answered in.

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include "server/connection.h"
#include "server/http_util.h"
#include "server/options.h"

namespace subfdc::server {
namespace {

TEST(ConnectionOptions, DefaultsAndBadValuesAreNamed) {
  const auto o = ParseOptions({});
  EXPECT_DOUBLE_EQ(o.header_timeout_s, 5.0);
  EXPECT_DOUBLE_EQ(o.min_body_rate_bytes_s, 8192.0);
  EXPECT_EQ(o.max_connections, 4096u);
  EXPECT_EQ(o.max_connections_per_client, 1024u);
  try {
    ParseOptions({"--header-timeout-s", "0"});
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--header-timeout-s = '0': must lie in"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ParseOptions({"--max-connections", "0"}), std::invalid_argument);
}

TEST(Connection, HeadLengthEndsAtTheBlankLine) {
  Connection c;
  c.buffer = "GET / HTTP/1.1\r\nHost: x\r\n";
  EXPECT_FALSE(c.HeadLength());
  c.buffer += "\r\nBODY";
  ASSERT_TRUE(c.HeadLength());
  EXPECT_EQ(*c.HeadLength(), c.buffer.size() - 4);
  c.offset = 6;  // "GET / " consumed
  c.Compact();
  EXPECT_EQ(c.offset, 0u);
  EXPECT_EQ(c.buffer.substr(0, 4), "HTTP");
}

class StreamTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, fds_), 0);
    c_.fd = fds_[0];
    limits_.header_timeout_s = 0.05;
    limits_.min_body_rate_bytes_s = 1000.0;
    limits_.max_body_bytes = 64;
  }
  void TearDown() override {
    close(fds_[0]);
    close(fds_[1]);
  }
  static httplib::Request WithHeader(const std::string& name, const std::string& value) {
    httplib::Request r;
    r.headers.emplace(name, value);
    return r;
  }
  std::string ReadAll(ConnectionStream& s, std::size_t n) {
    std::string out(n, '\0');
    std::size_t got = 0;
    while (got < n) {
      const ssize_t k = s.read(out.data() + got, n - got);
      if (k <= 0) break;
      got += static_cast<std::size_t>(k);
    }
    return out.substr(0, got);
  }

  int fds_[2] = {-1, -1};
  Connection c_;
  ConnectionLimits limits_;
};

TEST_F(StreamTest, CountsTheDeclaredBodyFromBufferThenSocket) {
  c_.buffer = "abcd";  // the body's start arrived with the head
  ConnectionStream s(c_, limits_, SteadyClock::now());
  s.BeginBody(WithHeader("Content-Length", "10"));
  EXPECT_EQ(ReadAll(s, 4), "abcd");
  EXPECT_FALSE(s.BodyComplete());
  ASSERT_EQ(write(fds_[1], "efghij", 6), 6);
  EXPECT_EQ(ReadAll(s, 6), "efghij");
  EXPECT_TRUE(s.BodyComplete());
  EXPECT_FALSE(s.BodyTooSlow());
}

TEST_F(StreamTest, AnUnreadBodyOrATransferCodingIsNeverComplete) {
  ConnectionStream unread(c_, limits_, SteadyClock::now());
  EXPECT_FALSE(unread.BodyComplete());  // headers never parsed
  unread.BeginBody(WithHeader("Content-Length", "3"));
  EXPECT_FALSE(unread.BodyComplete());
  ConnectionStream none(c_, limits_, SteadyClock::now());
  none.BeginBody(httplib::Request{});
  EXPECT_TRUE(none.BodyComplete());  // no body declared
  ConnectionStream chunked(c_, limits_, SteadyClock::now());
  chunked.BeginBody(WithHeader("Transfer-Encoding", "Chunked"));
  ASSERT_EQ(write(fds_[1], "0\r\n\r\n", 5), 5);
  EXPECT_EQ(ReadAll(chunked, 5), "0\r\n\r\n");
  EXPECT_FALSE(chunked.BodyComplete());
}

TEST_F(StreamTest, ABodyOverTheLimitIsNotRead) {
  ASSERT_EQ(write(fds_[1], "xyz", 3), 3);
  ConnectionStream s(c_, limits_, SteadyClock::now());
  s.BeginBody(WithHeader("Content-Length", "65"));
  char byte;
  EXPECT_EQ(s.read(&byte, 1), -1);
  EXPECT_FALSE(s.BodyComplete());
}

// Bytes waiting on the peer's end of the socket pair, without blocking.
std::string Pending(int fd) {
  char chunk[256];
  const ssize_t n = recv(fd, chunk, sizeof chunk, MSG_DONTWAIT);
  return n > 0 ? std::string(chunk, static_cast<std::size_t>(n)) : std::string();
}

TEST_F(StreamTest, AHeldHeadLeavesWithItsBodyOrAtFlush) {
  ConnectionStream s(c_, limits_, SteadyClock::now());
  s.CoalesceHead();
  EXPECT_EQ(s.write("HEAD\r\n", 6), 6);
  EXPECT_EQ(Pending(fds_[1]), "");  // held
  EXPECT_EQ(s.write("body", 4), 4);
  EXPECT_EQ(Pending(fds_[1]), "HEAD\r\nbody");  // one send: both in one read
  EXPECT_EQ(s.write("more", 4), 4);             // later writes go out as they come
  EXPECT_EQ(Pending(fds_[1]), "more");
  EXPECT_TRUE(s.Flush());

  ConnectionStream head_only(c_, limits_, SteadyClock::now());
  head_only.CoalesceHead();
  EXPECT_EQ(head_only.write("204\r\n", 5), 5);
  EXPECT_EQ(Pending(fds_[1]), "");
  EXPECT_TRUE(head_only.Flush());
  EXPECT_EQ(Pending(fds_[1]), "204\r\n");

  ConnectionStream streamed(c_, limits_, SteadyClock::now());  // never held
  EXPECT_EQ(streamed.write("HTTP", 4), 4);
  EXPECT_EQ(Pending(fds_[1]), "HTTP");
}

TEST_F(StreamTest, AHeldHeadToAClosedPeerFailsAtFlush) {
  ConnectionStream s(c_, limits_, SteadyClock::now());
  s.CoalesceHead();
  EXPECT_EQ(s.write("HEAD", 4), 4);
  close(fds_[1]);
  fds_[1] = -1;
  EXPECT_FALSE(s.Flush());
}

TEST_F(StreamTest, ABodySlowerThanTheMinimumRateFailsAtItsDeadline) {
  // 10 bytes at once, then nothing: the next byte is due 0.05 s + 10 B / 1000 B/s after the
  // headers.
  ConnectionStream s(c_, limits_, SteadyClock::now());
  const auto start = SteadyClock::now();
  s.BeginBody(WithHeader("Content-Length", "50"));
  ASSERT_EQ(write(fds_[1], "0123456789", 10), 10);
  EXPECT_EQ(ReadAll(s, 50), "0123456789");
  const double took = std::chrono::duration<double>(SteadyClock::now() - start).count();
  EXPECT_TRUE(s.BodyTooSlow());
  EXPECT_GE(took, 0.06 - 0.002);  // poll's millisecond rounding
  EXPECT_LT(took, 1.0);
}

TEST(WithoutBrotli, DropsOnlyBrotliEntries) {
  EXPECT_EQ(WithoutBrotli("gzip, deflate, br"), "gzip, deflate");  // Chromium's
  EXPECT_EQ(WithoutBrotli("gzip, deflate, br, zstd"), "gzip, deflate, zstd");
  EXPECT_EQ(WithoutBrotli("br;q=1.0, gzip;q=0.8"), "gzip;q=0.8");
  EXPECT_EQ(WithoutBrotli(" BR ,gzip"), "gzip");
  EXPECT_EQ(WithoutBrotli("br"), "");
  EXPECT_EQ(WithoutBrotli("identity"), "identity");
  EXPECT_EQ(WithoutBrotli(""), "");
  EXPECT_EQ(WithoutBrotli("gzip,,brotli"), "gzip");  // httplib would take it for br
}

TEST(OfferNoBrotli, RewritesOrDropsTheHeader) {
  httplib::Request a;
  a.headers.emplace("Accept-Encoding", "gzip, deflate, br");
  OfferNoBrotli(a);
  EXPECT_EQ(a.get_header_value("Accept-Encoding"), "gzip, deflate");
  httplib::Request b;
  b.headers.emplace("Accept-Encoding", "br");
  OfferNoBrotli(b);
  EXPECT_FALSE(b.has_header("Accept-Encoding"));
  httplib::Request c;
  OfferNoBrotli(c);
  EXPECT_FALSE(c.has_header("Accept-Encoding"));
}

}  // namespace
}  // namespace subfdc::server
