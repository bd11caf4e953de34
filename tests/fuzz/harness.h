#pragma once
// What every harness checks once a parser has answered: the answer the server would send
// serializes (problem+json for a RequestError, the status document for an accepted request).
// Only the documented exceptions may leave a parser; anything else escapes the harness and
// libFuzzer reports it as a crash.

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>

#include "api/json_body.h"
#include "api/problem.h"

namespace subfdc::fuzz {

/// The body as ReadJsonBody reads it; nullopt where the server answers 400.
inline std::optional<nlohmann::json> ParseBody(const std::uint8_t* data, std::size_t size) {
  try {
    return api::ParseJsonBody(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const api::JsonBodyError&) {
    return std::nullopt;
  }
}

/// The 422 answer as SendRequestError builds it (Describe and ProblemJson, dumped).
inline void ServeRequestError(const api::RequestError& e) {
  const std::string detail = api::Describe(e.problems());
  api::ProblemJson(422, "Unprocessable Content", detail, e.problems(), "/fuzz")
      .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace subfdc::fuzz
