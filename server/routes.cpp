// The handlers every request passes: CORS preflight, problem+json for errors that have no body
// yet (404, 405 with Allow, 413 from the body limit, 408 for a body slower than its minimum
// rate), exceptions -> 500, Connection: close on every answer given before its body was read,
// an answer in memory sent in one piece, and one log line plus metrics per request.

#include <chrono>
#include <regex>

#include "server/app.h"
#include "server/auth.h"
#include "server/connection.h"
#include "server/http_util.h"
#include "server/log.h"

namespace subfdc::server {

namespace {

struct Route {
  std::regex pattern;
  std::string prefix;  ///< The pattern's literal start: a path without it cannot match.
  std::string name;    ///< The OpenAPI path.
  std::string allow;
};

const std::vector<Route>& Routes() {
  static const std::vector<Route> routes = [] {
    const std::vector<std::tuple<const char*, const char*, const char*>> table = {
        {"/", "/", "GET"},
        {"/docs", "/docs", "GET"},
        {"/ui/[^/]+", "/ui/{file}", "GET"},
        {"/healthz", "/healthz", "GET"},
        {"/readyz", "/readyz", "GET"},
        {"/metrics", "/metrics", "GET"},
        {"/openapi\\.json", "/openapi.json", "GET"},
        {"/v1/scenarios/paper", "/v1/scenarios/paper", "GET"},
        {"/v1/scenarios/realistic", "/v1/scenarios/realistic", "GET"},
        {"/v1/runs", "/v1/runs", "GET, POST"},
        {"/v1/runs/[^/]+", "/v1/runs/{id}", "GET, DELETE"},
        {"/v1/runs/[^/]+/blocks", "/v1/runs/{id}/blocks", "GET"},
        {"/v1/runs/[^/]+/samples", "/v1/runs/{id}/samples", "GET"},
        {"/v1/runs/[^/]+/plots/[^/]+", "/v1/runs/{id}/plots/{figure}", "GET"},
        {"/v1/campaigns", "/v1/campaigns", "GET, POST"},
        {"/v1/campaigns/[^/]+", "/v1/campaigns/{id}", "GET, DELETE"},
        {"/v1/campaigns/[^/]+/records", "/v1/campaigns/{id}/records", "GET"},
        {"/v1/campaigns/[^/]+/summary", "/v1/campaigns/{id}/summary", "GET"},
        {"/v1/campaigns/[^/]+/plots/[^/]+", "/v1/campaigns/{id}/plots/{figure}", "GET"},
        {"/v1/calibrations", "/v1/calibrations", "GET, POST"},
        {"/v1/calibrations/[^/]+", "/v1/calibrations/{id}", "GET, DELETE"},
        {"/v1/calibrations/[^/]+/model", "/v1/calibrations/{id}/model", "GET"},
        {"/v1/evaluations", "/v1/evaluations", "GET, POST"},
        {"/v1/evaluations/[^/]+", "/v1/evaluations/{id}", "GET, DELETE"},
        {"/v1/evaluations/[^/]+/runs", "/v1/evaluations/{id}/runs", "GET"},
        {"/v1/monitor", "/v1/monitor", "POST"},
    };
    std::vector<Route> out;
    for (const auto& [pattern, name, allow] : table) {
      const std::string text = pattern;
      out.push_back({std::regex(text), text.substr(0, text.find_first_of("[\\")), name, allow});
    }
    return out;
  }();
  return routes;
}

// Every request's log line and metrics name its route: the prefix test leaves the regex to the
// two or three routes that can match.
const Route* FindRoute(const std::string& path) {
  for (const auto& r : Routes()) {
    if (path.compare(0, r.prefix.size(), r.prefix) == 0 && std::regex_match(path, r.pattern))
      return &r;
  }
  return nullptr;
}

thread_local std::chrono::steady_clock::time_point request_start;

}  // namespace

void RegisterRoutes(httplib::Server& server, App& app) {
  server.set_default_headers(CorsHeaders());
  server.set_payload_max_length(app.options.max_body_bytes);
  server.set_pre_routing_handler([&app](const httplib::Request& req, httplib::Response& res) {
    request_start = std::chrono::steady_clock::now();
    const AccessPolicy& access = app.options.access;
    const std::string origin = AllowedOrigin(access, req.get_header_value("Origin"));
    if (!origin.empty()) res.set_header("Access-Control-Allow-Origin", origin);
    if (origin != "*" && !access.cors_origins.empty()) res.set_header("Vary", "Origin");
    if (NeedsToken(access, req.method, req.path) &&
        !TokensEqual(access.token, BearerToken(req.get_header_value("Authorization")))) {
      // The detail says what is missing, never what was sent or expected.
      res.set_header("WWW-Authenticate", "Bearer realm=\"subfdc\"");
      SendProblem(res, 401,
                  req.has_header("Authorization")
                      ? "the bearer token is not valid"
                      : "this request needs an Authorization: Bearer <token> header",
                  {}, 0, req.path);
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  server.Options(R"(/.*)", [](const httplib::Request& req, httplib::Response& res) {
    const Route* route = FindRoute(req.path);
    res.status = 204;
    res.set_header("Allow", route ? route->allow + ", OPTIONS" : "OPTIONS");
    res.set_header("Access-Control-Allow-Methods", "GET, POST, DELETE, OPTIONS");
    res.set_header("Access-Control-Allow-Headers",
                   "Authorization, Content-Type, Accept, Last-Event-ID");
    res.set_header("Access-Control-Max-Age", "600");
  });
  RegisterServiceRoutes(server, app);
  RegisterRunRoutes(server, app);
  RegisterCampaignRoutes(server, app);
  RegisterCalibrationRoutes(server, app);

  server.set_error_handler(httplib::Server::HandlerWithResponse([&app](const httplib::Request& req,
                                                                       httplib::Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    const Route* route = FindRoute(req.path);
    // A method the route does not have: httplib answers 404 (or 400 when it expected a body).
    const bool allowed = route && route->allow.find(req.method) != std::string::npos;
    const ConnectionStream* stream = ActiveStream();
    if (stream && stream->BodyTooSlow() && res.status != 413) {
      SendProblem(res, 408,
                  "the body arrived slower than min_body_rate_bytes_s = " +
                      nlohmann::json(app.options.min_body_rate_bytes_s).dump() + " B/s",
                  {}, 0, req.path);
    } else if ((res.status == 404 || res.status == 400) && route && !allowed) {
      res.set_header("Allow", route->allow + ", OPTIONS");
      SendProblem(
          res, 405,
          req.method + " is not allowed on " + route->name + " (allowed: " + route->allow + ")", {},
          0, req.path);
    } else if (res.status == 404) {
      SendProblem(res, 404, "no such resource: " + req.path + " (see /openapi.json)", {}, 0,
                  req.path);
    } else if (res.status == 413) {
      SendProblem(
          res, 413,
          "the body is larger than max_body_bytes = " + std::to_string(app.options.max_body_bytes),
          {}, 0, req.path);
    } else {
      SendProblem(res, res.status, "the request could not be served", {}, 0, req.path);
    }
    return httplib::Server::HandlerResponse::Handled;
  }));
  // An answer given before its body was read (401, 413, a GET with a body, ...) must not leave
  // that body to be parsed as the next request: the connection front closes the connection after
  // it, and the answer says so.
  server.set_post_routing_handler([](const httplib::Request&, httplib::Response& res) {
    ConnectionStream* stream = ActiveStream();
    if (!stream) return;
    if (!stream->BodyComplete()) {
      res.headers.erase("Keep-Alive");
      res.headers.erase("Connection");
      res.set_header("Connection", "close");
    }
    // An answer in memory leaves in one send, head and body together.
    if (!res.body.empty()) stream->CoalesceHead();
  });
  server.set_exception_handler(
      [](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
        std::string what = "unknown error";
        try {
          std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
        }
        LogEvent("error", {{"path", req.path}, {"what", what}});
        SendProblem(res, 500, "internal error: " + what, {}, 0, req.path);
      });
  server.set_logger([&app](const httplib::Request& req, const httplib::Response& res) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - request_start).count();
    const Route* route = FindRoute(req.path);
    const std::string name = route ? route->name : "(unmatched)";
    app.metrics.CountRequest(req.method, name, res.status, seconds);
    LogEvent("request", {{"method", req.method},
                         {"path", req.path},
                         {"route", name},
                         {"status", res.status},
                         {"duration_ms", seconds * 1000.0},
                         {"bytes", res.body.size()},
                         {"remote", req.remote_addr}});
  });
}

}  // namespace subfdc::server
