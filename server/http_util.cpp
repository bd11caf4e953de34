#include "server/http_util.h"

#include <algorithm>
#include <cctype>

#include "api/json_body.h"
#include "server/request_params.h"

namespace subfdc::server {

namespace {

const char* Title(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 401:
      return "Unauthorized";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 406:
      return "Not Acceptable";
    case 408:
      return "Request Timeout";
    case 409:
      return "Conflict";
    case 413:
      return "Content Too Large";
    case 415:
      return "Unsupported Media Type";
    case 422:
      return "Unprocessable Content";
    case 429:
      return "Too Many Requests";
    case 431:
      return "Request Header Fields Too Large";
    case 500:
      return "Internal Server Error";
    case 503:
      return "Service Unavailable";
    case 504:
      return "Gateway Timeout";
    default:
      return "Error";
  }
}

}  // namespace

void SendProblem(httplib::Response& res, int status, const std::string& detail,
                 const std::vector<api::FieldProblem>& problems, int retry_after_s,
                 const std::string& instance) {
  res.status = status;
  if (retry_after_s > 0) res.set_header("Retry-After", std::to_string(retry_after_s));
  res.set_content(api::ProblemJson(status, Title(status), detail, problems, instance)
                      .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                  "application/problem+json");
}

std::string ProblemMessage(int status, const std::string& detail, int retry_after_s) {
  const std::string body = api::ProblemJson(status, Title(status), detail, {}, "")
                               .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string head = "HTTP/1.1 " + std::to_string(status) + " " + Title(status) +
                     "\r\nContent-Type: application/problem+json\r\nContent-Length: " +
                     std::to_string(body.size()) + "\r\nConnection: close\r\n";
  if (retry_after_s > 0) head += "Retry-After: " + std::to_string(retry_after_s) + "\r\n";
  return head + "\r\n" + body;
}

void SendJson(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                  "application/json");
}

std::optional<nlohmann::json> ReadJsonBody(const httplib::Request& req, httplib::Response& res) {
  const std::string type = req.get_header_value("Content-Type");
  const std::string media = type.substr(0, type.find(';'));
  if (!type.empty() && media != "application/json" &&
      !(media.size() > 5 && media.compare(media.size() - 5, 5, "+json") == 0)) {
    SendProblem(res, 415,
                "the body must be application/json (got '" + type +
                    "'); with curl use --json or -H 'Content-Type: application/json'",
                {}, 0, req.path);
    return std::nullopt;
  }
  try {
    return api::ParseJsonBody(req.body);
  } catch (const api::JsonBodyError& e) {
    SendProblem(res, 400, e.what(), {}, 0, req.path);
    return std::nullopt;
  }
}

void SendRequestError(httplib::Response& res, const api::RequestError& e,
                      const std::string& instance) {
  SendProblem(res, 422, api::Describe(e.problems()), e.problems(), 0, instance);
}

std::optional<bool> WantsCsv(const httplib::Request& req, httplib::Response& res) {
  const std::string format = req.get_param_value("format");
  const std::string_view format_view = format;
  const ResponseFormat parsed = ParseResponseFormat(
      req.has_param("format") ? &format_view : nullptr, req.get_header_value("Accept"));
  if (parsed == ResponseFormat::kBad) {
    SendProblem(res, 422, "format must be json or csv",
                {{"/format", format, "must be one of json, csv"}}, 0, req.path);
    return std::nullopt;
  }
  return parsed == ResponseFormat::kCsv;
}

httplib::Headers CorsHeaders() {
  return {
      {"Access-Control-Expose-Headers", "Location, Retry-After, Content-Type, WWW-Authenticate"}};
}

std::string WithoutBrotli(std::string_view accept_encoding) {
  const auto trim = [](std::string_view v) {
    while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
    while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.remove_suffix(1);
    return v;
  };
  std::string out;
  for (std::size_t start = 0; start <= accept_encoding.size();) {
    const std::size_t comma = std::min(accept_encoding.find(',', start), accept_encoding.size());
    const std::string_view entry = trim(accept_encoding.substr(start, comma - start));
    start = comma + 1;
    const std::string_view coding = trim(entry.substr(0, entry.find(';')));
    // httplib picks Brotli when "br" occurs anywhere in the header.
    std::string lower(coding);
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    const bool brotli = lower.find("br") != std::string::npos;
    if (entry.empty() || brotli) continue;
    if (!out.empty()) out += ", ";
    out += entry;
  }
  return out;
}

void OfferNoBrotli(httplib::Request& request) {
  if (!request.has_header("Accept-Encoding")) return;
  const std::string offered = WithoutBrotli(request.get_header_value("Accept-Encoding"));
  request.headers.erase("Accept-Encoding");
  if (!offered.empty()) request.headers.emplace("Accept-Encoding", offered);
}

}  // namespace subfdc::server
