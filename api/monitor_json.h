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
#include "experiment/robust_evaluation.h"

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

// The calibrated monitor document: a stored calibration's residual methods (and the paper's
// detector) on the record of a real vehicle the client brings, flying the calibrated scenario
// from t = 0 at its sample period; the basis is the calibrated scenario's, which the server
// simulates. Columns in any order, each exactly once: every measured variable in its wire unit
// (MonitorCalibratedColumns()) and the three surfaces' saturated autopilot commands.
//   {"calibration_id": "cal-1",
//    "columns": ["depth_ft", "pitch_deg", ..., "rudder_command_deg", "stern_plane_command_deg",
//                "bow_plane_command_deg"],
//    "new": [[...], ...]}

/// Whether a monitor document names a calibration (and is read by ParseCalibratedMonitorRequest).
bool NamesCalibration(const nlohmann::json& doc);

/// The columns a calibrated monitor document must have, in the order of sim::MeasuredVariable
/// and then sim::Surface.
const std::vector<std::string>& MonitorCalibratedColumns();

struct CalibratedMonitorRequest {
  std::string calibration_id;
  std::vector<sim::Measurement> measured;         ///< SI, one per row.
  std::vector<sim::SurfaceAngles> commanded_rad;  ///< One per row.
};

/// Parses a calibrated monitor document (without the calibration: the caller looks it up and
/// checks the row count against its scenario); throws RequestError listing every problem.
CalibratedMonitorRequest ParseCalibratedMonitorRequest(const nlohmann::json& doc);

/// {samples, calibration_id, residual_detection}: VerdictsToJson of every calibrated method and
/// then the paper's, without "outcome" (nothing is known of faults in a client's record).
nlohmann::json CalibratedMonitorResultToJson(
    const CalibratedMonitorRequest& request, const std::vector<std::string>& names,
    const std::vector<experiment::MethodVerdict>& verdicts);

}  // namespace subfdc::api
