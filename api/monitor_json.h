#pragma once
// The monitor document: the detector on data the client brings (no simulation). Columns are
// named by the client and carry the client's units; the detector is unit-free.
//   {"columns": ["depth_ft", ...], "basis": [[...], ...], "new": [[...], ...],
//    "t_s": [...] (optional; default 0, 1, 2, ...),
//    "detector": {"n_obsv", "n_var" | "parallel_analysis": {matrices, seed}, "alpha",
//                 "groups": [{"name", "fault_class", "columns": ["depth_ft", ...]}],
//                 "std_floor": {"depth_ft": 0.01, ...}}}

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "detect/block_detector.h"

namespace subfdc::api {

inline constexpr std::size_t kMaxMonitorColumns = 64;
inline constexpr std::size_t kMaxMonitorRows = 200000;

struct MonitorRequest {
  std::vector<std::string> columns;
  Eigen::MatrixXd basis;  ///< rows x columns.
  Eigen::MatrixXd real;   ///< The "new" data, same shape.
  Eigen::VectorXd t_s;
  detect::DetectorConfig config;
};

/// Parses and validates (detect::DetectorConfig::Validate included); throws RequestError.
MonitorRequest ParseMonitorRequest(const nlohmann::json& doc);

/// {samples, blocks: [BlockToJson...], detection}.
nlohmann::json MonitorResultToJson(const MonitorRequest& request, const detect::DetectionRun& run);

}  // namespace subfdc::api
