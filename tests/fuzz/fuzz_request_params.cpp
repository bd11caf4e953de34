// Path ids and figure names, ?format= and Last-Event-ID (server/request_params.h). The input is
// split at its first two NUL bytes into a path token, a format value and a header value.

#include <string_view>

#include "server/request_params.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace subfdc::server;
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  std::string_view part[3];
  for (int i = 0; i < 2; ++i) {
    const auto cut = rest.find('\0');
    part[i] = rest.substr(0, cut);
    rest = cut == std::string_view::npos ? std::string_view() : rest.substr(cut + 1);
  }
  part[2] = rest;

  if (IsSafePathToken(part[0])) {
    // A safe token can never leave the directory it is joined to.
    if (part[0].find('/') != std::string_view::npos ||
        part[0].find("..") != std::string_view::npos || part[0].front() == '.' ||
        part[0].size() > kMaxPathTokenLength) {
      __builtin_trap();
    }
  }
  const ResponseFormat f = ParseResponseFormat(&part[1], part[2]);
  if (f != ResponseFormat::kBad && part[1] != "csv" && part[1] != "json") __builtin_trap();
  ParseResponseFormat(nullptr, part[2]);
  if (const auto next = NextBlockAfterEventId(part[2])) {
    if (*next == 0) __builtin_trap();  // the index after an id is at least 1
  }
  return 0;
}
