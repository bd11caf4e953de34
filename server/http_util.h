#pragma once
// Small pieces every route uses: problem+json answers, JSON answers, reading a JSON body
// (400 / 415 / 422 as documented), content negotiation and CORS.

// Eigen before httplib: httplib pulls in <resolv.h>, whose `_res` macro breaks Eigen headers
// included after it.
// clang-format off
#include <Eigen/Dense>
#include <httplib.h>
// clang-format on

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "api/problem.h"

namespace subfdc::server {

/// An RFC 9457 answer; `retry_after_s` > 0 adds Retry-After.
void SendProblem(httplib::Response& res, int status, const std::string& detail,
                 const std::vector<api::FieldProblem>& problems = {}, int retry_after_s = 0,
                 const std::string& instance = "");
/// A whole HTTP/1.1 answer with a problem document and Connection: close, for the connection
/// front, which answers before httplib has a request (refusals, 408, 431).
std::string ProblemMessage(int status, const std::string& detail, int retry_after_s);
void SendJson(httplib::Response& res, int status, const nlohmann::json& body);

/// The parsed body, or nullopt after answering 415 (not JSON) or 400 (malformed JSON).
std::optional<nlohmann::json> ReadJsonBody(const httplib::Request& req, httplib::Response& res);

/// Answers 422 with the problems of a RequestError.
void SendRequestError(httplib::Response& res, const api::RequestError& e,
                      const std::string& instance);

/// Whether the client asked for CSV: ?format=csv, or Accept naming text/csv (and format absent).
/// nullopt after answering 422 when format is neither json nor csv.
std::optional<bool> WantsCsv(const httplib::Request& req, httplib::Response& res);

/// `accept_encoding` (an Accept-Encoding value) without its entries whose coding holds "br".
/// httplib compresses with Brotli at quality 11 whenever a request accepts it, which takes
/// seconds per megabyte (a 1000 s run's samples, 5.7 MB of JSON: 36.5 s for Chromium's
/// Accept-Encoding, 1.0 s with gzip; curl on loopback), and every browser accepts it; so the
/// server offers gzip at most.
std::string WithoutBrotli(std::string_view accept_encoding);

/// Applies WithoutBrotli to the request's Accept-Encoding (dropping the header when nothing is
/// left), before httplib chooses the answer's encoding.
void OfferNoBrotli(httplib::Request& request);

/// Access-Control-Expose-Headers, which every answer carries (the allowed origin depends on the
/// request: see AllowedOrigin).
httplib::Headers CorsHeaders();

}  // namespace subfdc::server
