// Service routes: health, readiness, metrics, the OpenAPI document, the browser page and its
// assets, the preset scenarios (paper, realistic), and the monitor (the detector, or a
// calibration's methods, on client data, computed on the worker pool).

#include <functional>
#include <future>

#include "api/calibration_json.h"
#include "api/monitor_json.h"
#include "api/openapi.h"
#include "api/run_request_json.h"
#include "server/app.h"
#include "server/http_util.h"
#include "server/job_lookup.h"
#include "web/assets.h"

namespace subfdc::server {

namespace {

// Computes `compute` on the worker pool and answers its document, or 429 (queue full), 503
// (longer than monitor_timeout_s, or stopping) or 422 (the domain refused the input).
void AnswerFromPool(const httplib::Request& req, httplib::Response& res, App& app,
                    std::function<nlohmann::json()> compute) {
  auto promise = std::make_shared<std::promise<nlohmann::json>>();
  auto future = promise->get_future();
  const bool queued = app.pool.TrySubmit(
      {[compute = std::move(compute), promise] {
         try {
           promise->set_value(compute());
         } catch (...) {
           promise->set_exception(std::current_exception());
         }
       },
       [promise] {
         promise->set_exception(std::make_exception_ptr(std::runtime_error("server stopping")));
       }});
  if (!queued) {
    SendProblem(res, 429, "the job queue is full; retry later", {}, kRetryAfterS, req.path);
    return;
  }
  const auto timeout = std::chrono::duration<double>(app.options.monitor_timeout_s);
  if (future.wait_for(timeout) != std::future_status::ready) {
    SendProblem(res, 503, "the computation took longer than monitor_timeout_s", {}, kRetryAfterS,
                req.path);
    return;
  }
  try {
    SendJson(res, 200, future.get());
  } catch (const std::invalid_argument& e) {
    SendProblem(res, 422, e.what(), {{"/detector", nullptr, e.what()}}, 0, req.path);
  } catch (const std::exception& e) {
    SendProblem(res, 503, e.what(), {}, kRetryAfterS, req.path);
  }
}

// The calibrated form: the calibration's methods on the client's record of a real vehicle.
void MonitorCalibrated(const nlohmann::json& body, const httplib::Request& req,
                       httplib::Response& res, App& app) {
  std::shared_ptr<api::CalibratedMonitorRequest> request;
  try {
    request =
        std::make_shared<api::CalibratedMonitorRequest>(api::ParseCalibratedMonitorRequest(body));
  } catch (const api::RequestError& e) {
    SendRequestError(res, e, req.path);
    return;
  }
  std::shared_ptr<JudgeSlot> judges;
  auto calibration =
      FindCalibration(app, request->calibration_id, "/calibration_id", req, res, &judges);
  if (!calibration) return;
  const std::size_t samples = calibration->scenario.SampleCount();
  if (request->measured.size() > samples) {
    SendProblem(res, 422, "more rows than the calibrated scenario has samples",
                {{"/new", nullptr,
                  "must have at most " + std::to_string(samples) +
                      " rows (the calibrated scenario's samples, from t = 0)"}},
                0, req.path);
    return;
  }
  AnswerFromPool(req, res, app, [request, calibration, judges, &app] {
    // A new kept judge counts towards the retained memory.
    const auto judge = judges->Get(calibration, experiment::PaperDetectorSettings(),
                                   [&app] { app.store.Enforce(); });
    const auto verdicts = judge->JudgeMeasurements(request->measured, request->commanded_rad);
    return api::CalibratedMonitorResultToJson(*request, api::VerdictMethodNames(*calibration),
                                              verdicts);
  });
}

void Monitor(const httplib::Request& req, httplib::Response& res, App& app) {
  if (app.stopping) {
    SendProblem(res, 503, "the server is stopping", {}, kRetryAfterS, req.path);
    return;
  }
  const auto body = ReadJsonBody(req, res);
  if (!body) return;
  if (api::NamesCalibration(*body)) {
    MonitorCalibrated(*body, req, res, app);
    return;
  }
  std::shared_ptr<api::MonitorRequest> request;
  try {
    request = std::make_shared<api::MonitorRequest>(api::ParseMonitorRequest(*body));
  } catch (const api::RequestError& e) {
    SendRequestError(res, e, req.path);
    return;
  }
  AnswerFromPool(req, res, app, [request] {
    const auto run =
        detect::DetectAll(request->basis, request->real, request->t_s, request->config);
    return api::MonitorResultToJson(*request, run);
  });
}

/// Answers a file of the page. The policy lets the page load nothing from another origin (it has
/// no CDN, font or image from elsewhere) and run no inline script; images may be blob: URLs,
/// since figures are fetched with the bearer token and shown from memory.
void SendAsset(const web::Asset& asset, httplib::Response& res) {
  res.set_header("Content-Security-Policy",
                 "default-src 'self'; img-src 'self' blob: data:; style-src 'self' "
                 "'unsafe-inline'; frame-ancestors 'none'; base-uri 'none'; form-action 'none'");
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("Cache-Control", "no-cache");
  res.set_content(std::string(asset.body), std::string(asset.content_type));
}

}  // namespace

void RegisterServiceRoutes(httplib::Server& server, App& app) {
  server.Get("/healthz", [](const httplib::Request&, httplib::Response& res) {
    SendJson(res, 200, {{"status", "ok"}});
  });
  server.Get("/readyz", [&app](const httplib::Request&, httplib::Response& res) {
    const bool ready = !app.stopping;
    SendJson(res, ready ? 200 : 503,
             {{"status", ready ? "ready" : "not_ready"},
              {"queued_jobs", app.pool.queued()},
              {"running_jobs", app.pool.running()},
              {"workers", app.pool.threads() > 0 ? app.pool.threads() : 1},
              {"rendering", app.renderers.State()},
              {"jobs_durable", app.database != nullptr}});
  });
  server.Get("/metrics", [&app](const httplib::Request&, httplib::Response& res) {
    app.metrics.SetQueueLength(static_cast<double>(app.pool.queued()));
    app.metrics.ObserveBasisCache(app.basis_cache);
    res.set_content(app.metrics.Serialize(), "text/plain; version=0.0.4; charset=utf-8");
  });
  server.Get(R"(/openapi\.json)", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(std::string(api::OpenApiText()), "application/json");
  });
  server.Get(R"(/|/docs|/ui/[^/]+)", [](const httplib::Request& req, httplib::Response& res) {
    const web::Asset* asset = web::FindAsset(req.path);
    if (asset) {
      SendAsset(*asset, res);
    } else {
      SendProblem(res, 404, "no such file of the page: " + req.path, {}, 0, req.path);
    }
  });
  server.Get("/v1/scenarios/paper", [](const httplib::Request&, httplib::Response& res) {
    SendJson(res, 200, api::ToJson(experiment::PaperRunRequest()));
  });
  server.Get("/v1/scenarios/realistic", [](const httplib::Request&, httplib::Response& res) {
    SendJson(res, 200, api::ToJson(experiment::RealisticRunRequest()));
  });
  server.Post("/v1/monitor", [&app](const httplib::Request& req, httplib::Response& res) {
    Monitor(req, res, app);
  });
}

}  // namespace subfdc::server
