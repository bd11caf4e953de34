#include "api/monitor_json.h"

#include <limits>
#include <stdexcept>

#include "api/calibration_json.h"
#include "api/field_reader.h"
#include "api/field_routes.h"
#include "api/results_json.h"
#include "api/run_request_json.h"
#include "api/units.h"

namespace subfdc::api {

namespace {

using nlohmann::json;

constexpr std::size_t kMaxReportedValueProblems = 20;
const Bounds kAnyFinite{-std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
const Bounds kMonitorAlpha{0.0, 1.0, true, true};
const Bounds kMonitorStdFloor{0.0, std::numeric_limits<double>::max()};

int ColumnIndex(const std::vector<std::string>& columns, const std::string& name) {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

// Reads a rows x columns matrix; stops reporting after a few bad values.
Eigen::MatrixXd ReadMatrix(FieldReader& r, const char* key, std::size_t n_columns) {
  const json* rows = r.Array(key, 1, kMaxMonitorRows);
  if (!rows || n_columns == 0) return {};
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows->size()), static_cast<Eigen::Index>(n_columns));
  std::size_t reported = 0;
  auto* problems = r.problems();
  for (std::size_t i = 0; i < rows->size() && reported < kMaxReportedValueProblems; ++i) {
    const json& row = (*rows)[i];
    const std::string row_pointer = AppendPointer(r.PointerTo(key), i);
    if (!row.is_array() || row.size() != n_columns) {
      problems->push_back(
          {row_pointer, ProblemValue(row),
           "must be an array of " + std::to_string(n_columns) + " numbers (one per column)"});
      ++reported;
      continue;
    }
    for (std::size_t j = 0; j < n_columns; ++j) {
      const auto before = problems->size();
      const auto v = ReadNumber(row[j], AppendPointer(row_pointer, j), kAnyFinite, problems);
      if (v) {
        m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = *v;
      } else {
        reported += problems->size() - before;
        if (reported >= kMaxReportedValueProblems) break;
      }
    }
  }
  return m;
}

void ReadMonitorDetector(FieldReader r, const std::vector<std::string>& columns,
                         detect::DetectorConfig* config) {
  r.Integer("n_obsv", 2, kMaxNObsv, &config->n_obsv);
  config->components = ReadComponents(r, 2, static_cast<long long>(kMaxMonitorColumns));
  r.Number("alpha", 1.0, kMonitorAlpha, &config->alpha);
  if (!r.Has("groups")) r.Problem(r.PointerTo("groups"), nullptr, "is required");
  if (const json* groups = r.Array("groups", 1, kMaxGroups)) {
    for (std::size_t i = 0; i < groups->size(); ++i) {
      FieldReader g(&(*groups)[i], AppendPointer(r.PointerTo("groups"), i), r.problems());
      if (!g.present()) continue;
      for (const char* key : {"name", "fault_class", "columns"}) {
        if (!g.Has(key)) g.Problem(g.PointerTo(key), nullptr, "is required");
      }
      detect::VariableGroup group;
      g.String("name", 1, kMaxNameLength, &group.name);
      g.String("fault_class", 1, kMaxNameLength, &group.fault_class);
      if (const json* names = g.Array("columns", 1, kMaxMonitorColumns)) {
        for (std::size_t k = 0; k < names->size(); ++k) {
          const auto pointer = AppendPointer(g.PointerTo("columns"), k);
          const auto name = ReadString((*names)[k], pointer, 1, kMaxNameLength, r.problems());
          if (!name) continue;
          const int index = ColumnIndex(columns, *name);
          if (index < 0) {
            g.Problem(pointer, *name, "must name one of the document's columns");
          } else {
            group.columns.push_back(index);
          }
        }
      }
      config->groups.push_back(std::move(group));
    }
  }
  config->std_floor = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(columns.size()));
  if (const json* floor = r.Get("std_floor")) {
    if (!floor->is_object()) {
      r.Problem(r.PointerTo("std_floor"), ProblemValue(*floor), "must be an object");
    } else {
      for (const auto& [name, value] : floor->items()) {
        const auto pointer = AppendPointer(r.PointerTo("std_floor"), name);
        const int index = ColumnIndex(columns, name);
        if (index < 0) {
          r.Problem(pointer, ProblemValue(value), "must name one of the document's columns");
        } else if (const auto v = ReadNumber(value, pointer, kMonitorStdFloor, r.problems())) {
          config->std_floor(index) = *v;
        }
      }
    }
  }
}

}  // namespace

MonitorRequest ParseMonitorRequest(const json& doc) {
  std::vector<FieldProblem> problems;
  MonitorRequest request;
  {
    FieldReader root(&doc, "", &problems);
    for (const char* key : {"columns", "basis", "new"}) {
      if (!root.Has(key)) root.Problem(root.PointerTo(key), nullptr, "is required");
    }
    if (const json* columns = root.Array("columns", 1, kMaxMonitorColumns)) {
      for (std::size_t i = 0; i < columns->size(); ++i) {
        const auto pointer = AppendPointer(root.PointerTo("columns"), i);
        if (auto name = ReadString((*columns)[i], pointer, 1, kMaxNameLength, &problems)) {
          if (ColumnIndex(request.columns, *name) >= 0) {
            problems.push_back({pointer, *name, "column names must be unique"});
          }
          request.columns.push_back(std::move(*name));
        }
      }
    }
    const std::size_t n = request.columns.size();
    request.basis = ReadMatrix(root, "basis", n);
    request.real = ReadMatrix(root, "new", n);
    if (problems.empty() && request.basis.rows() != request.real.rows()) {
      problems.push_back(
          {"/new", nullptr,
           "must have as many rows as basis (" + std::to_string(request.basis.rows()) + ")"});
    }
    request.t_s = Eigen::VectorXd::LinSpaced(request.real.rows(), 0.0,
                                             static_cast<double>(request.real.rows() - 1));
    if (const json* t = root.Array("t_s", 1, kMaxMonitorRows)) {
      if (static_cast<Eigen::Index>(t->size()) != request.real.rows()) {
        problems.push_back({"/t_s", nullptr, "must have one entry per row of basis and new"});
      } else {
        for (std::size_t i = 0; i < t->size(); ++i) {
          const auto pointer = AppendPointer("/t_s", i);
          if (const auto v = ReadNumber((*t)[i], pointer, kAnyFinite, &problems)) {
            if (i > 0 && !(*v > request.t_s(static_cast<Eigen::Index>(i) - 1))) {
              problems.push_back({pointer, (*t)[i], "must be greater than the previous time"});
              break;
            }
            request.t_s(static_cast<Eigen::Index>(i)) = *v;
          }
          if (problems.size() >= kMaxReportedValueProblems) break;
        }
      }
    }
    ReadMonitorDetector(root.Object("detector"), request.columns, &request.config);
  }
  if (problems.empty()) {
    try {
      request.config.Validate(static_cast<int>(request.columns.size()));
    } catch (const FieldError& e) {
      problems.push_back(ProblemOf(e.Within({"detector"}), RunRequestRoutes(), ""));
    }
  }
  if (problems.empty() && request.real.rows() < request.config.n_obsv) {
    problems.push_back({"/new", nullptr,
                        "needs at least n_obsv = " + std::to_string(request.config.n_obsv) +
                            " rows for one block"});
  }
  if (!problems.empty()) throw RequestError(std::move(problems));
  return request;
}

json MonitorResultToJson(const MonitorRequest& request, const detect::DetectionRun& run) {
  const auto names = GroupNames(request.config);
  json blocks = json::array();
  std::optional<detect::Detection> so_far;
  for (const auto& b : run.blocks) {
    if (!so_far && run.detection && run.detection->block_index == b.index) so_far = run.detection;
    blocks.push_back(BlockToJson(b, names, so_far));
  }
  return {{"samples", request.real.rows()},
          {"blocks", blocks},
          {"detection", DetectionToJson(run.detection, names)}};
}

bool NamesCalibration(const json& doc) {
  return doc.is_object() && doc.contains("calibration_id");
}

const std::vector<std::string>& MonitorCalibratedColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c;
    for (int v = 0; v < sim::kMeasuredVariableCount; ++v) {
      c.push_back(std::string(sim::kMeasuredVariableKeys[v]) + "_" +
                  MeasuredVariableUnit(v).suffix);
    }
    for (const char* surface : {"rudder", "stern_plane", "bow_plane"}) {
      c.push_back(std::string(surface) + "_command_deg");
    }
    return c;
  }();
  return columns;
}

CalibratedMonitorRequest ParseCalibratedMonitorRequest(const json& doc) {
  std::vector<FieldProblem> problems;
  CalibratedMonitorRequest request;
  const auto& wanted = MonitorCalibratedColumns();
  std::vector<int> slot;  // per document column: its index in `wanted`
  Eigen::MatrixXd rows;
  {
    FieldReader root(&doc, "", &problems);
    for (const char* key : {"calibration_id", "columns", "new"}) {
      if (!root.Has(key)) root.Problem(root.PointerTo(key), nullptr, "is required");
    }
    root.String("calibration_id", 1, kMaxJobIdLength, &request.calibration_id);
    for (const char* key : {"basis", "t_s", "detector"}) {
      if (root.Has(key)) {
        root.Problem(root.PointerTo(key), nullptr,
                     "must be absent with calibration_id (the calibration's scenario gives the "
                     "basis, the times and the detectors)");
        root.Get(key);
      }
    }
    std::vector<bool> seen(wanted.size(), false);
    if (const json* columns = root.Array("columns", wanted.size(), wanted.size())) {
      for (std::size_t i = 0; i < columns->size(); ++i) {
        const auto pointer = AppendPointer(root.PointerTo("columns"), i);
        const auto name = ReadString((*columns)[i], pointer, 1, kMaxNameLength, &problems);
        if (!name) continue;
        const int index = ColumnIndex(wanted, *name);
        if (index < 0) {
          std::string all;
          for (const auto& w : wanted) all += (all.empty() ? "" : ", ") + w;
          problems.push_back({pointer, *name, "must be one of " + all});
        } else if (seen[static_cast<std::size_t>(index)]) {
          problems.push_back({pointer, *name, "column names must be unique"});
        } else {
          seen[static_cast<std::size_t>(index)] = true;
          slot.push_back(index);
        }
      }
    }
    rows = ReadMatrix(root, "new", slot.size() == wanted.size() ? wanted.size() : 0);
  }
  if (!problems.empty()) throw RequestError(std::move(problems));
  const int n_measured = sim::kMeasuredVariableCount;
  for (Eigen::Index i = 0; i < rows.rows(); ++i) {
    sim::Measurement m = sim::Measurement::Zero();
    sim::SurfaceAngles c{};
    for (std::size_t j = 0; j < slot.size(); ++j) {
      const double value = rows(i, static_cast<Eigen::Index>(j));
      const int k = slot[j];
      if (k < n_measured) {
        m(k) = value * MeasuredVariableUnit(k).factor;
      } else {
        c[static_cast<std::size_t>(k - n_measured)] = value * kDeg;
      }
    }
    request.measured.push_back(m);
    request.commanded_rad.push_back(c);
  }
  return request;
}

json CalibratedMonitorResultToJson(const CalibratedMonitorRequest& request,
                                   const std::vector<std::string>& names,
                                   const std::vector<experiment::MethodVerdict>& verdicts) {
  json judged = VerdictsToJson(names, verdicts);
  for (auto& v : judged) v.erase("outcome");
  return {{"samples", request.measured.size()},
          {"calibration_id", request.calibration_id},
          {"residual_detection", judged}};
}

}  // namespace subfdc::api
