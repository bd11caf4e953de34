#include "experiment/sample_table.h"

#include <cstdio>

#include "sim/environment.h"

namespace subfdc::experiment {

namespace {

constexpr double kFt = sim::kFeetToMeters;
constexpr double kDeg = sim::kDegToRad;

// The measured variables in API units: name suffix and SI-to-unit factor.
struct MeasuredColumn {
  const char* name;
  double per_si;
};
constexpr MeasuredColumn kMeasuredColumns[sim::kMeasuredVariableCount] = {
    {"depth_ft", 1 / kFt},          {"pitch_deg", 1 / kDeg},     {"depth_rate_ft_s", 1 / kFt},
    {"pitch_rate_deg_s", 1 / kDeg}, {"roll_deg", 1 / kDeg},      {"yaw_deg", 1 / kDeg},
    {"roll_rate_deg_s", 1 / kDeg},  {"yaw_rate_deg_s", 1 / kDeg}};
constexpr const char* kSurfaceNames[sim::kSurfaceCount] = {"rudder", "stern_plane", "bow_plane"};

void AppendVehicleColumns(std::vector<std::string>& columns, const std::string& prefix) {
  for (const auto& m : kMeasuredColumns) columns.push_back(prefix + m.name);
  columns.push_back(prefix + "true_depth_ft");
  columns.push_back(prefix + "x_ft");
  columns.push_back(prefix + "y_ft");
  for (const char* v : {"u_ft_s", "v_ft_s", "w_ft_s"}) columns.push_back(prefix + v);
  for (const char* s : kSurfaceNames) columns.push_back(prefix + s + "_command_deg");
  for (const char* s : kSurfaceNames) columns.push_back(prefix + s + "_deg");
}

void AppendVehicleRow(std::vector<double>& row, const sim::VehicleSample& v) {
  for (int i = 0; i < sim::kMeasuredVariableCount; ++i) {
    row.push_back(v.measured(i) * kMeasuredColumns[i].per_si);
  }
  row.push_back(v.true_measured(sim::Index(sim::MeasuredVariable::kDepth)) / kFt);
  row.push_back(v.eta(0) / kFt);
  row.push_back(v.eta(1) / kFt);
  for (int i = 0; i < 3; ++i) row.push_back(v.nu(i) / kFt);
  for (int s = 0; s < sim::kSurfaceCount; ++s) row.push_back(v.commanded_rad[s] / kDeg);
  for (int s = 0; s < sim::kSurfaceCount; ++s) row.push_back(v.applied_rad[s] / kDeg);
}

void WriteCell(std::ostream& out, double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  out << buffer;
}

template <typename T>
void WriteLine(std::ostream& out, const std::vector<T>& cells) {
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) out << ',';
    if constexpr (std::is_same_v<T, double>) {
      WriteCell(out, cells[i]);
    } else {
      out << cells[i];
    }
  }
  out << '\n';
}

}  // namespace

std::vector<std::string> SampleColumns() {
  std::vector<std::string> columns = {"t_s", "reference_depth_ft", "reference_pitch_deg",
                                      "reference_yaw_deg"};
  AppendVehicleColumns(columns, "basis_");
  AppendVehicleColumns(columns, "real_");
  return columns;
}

std::vector<double> SampleRow(const sim::Sample& s) {
  std::vector<double> row = {s.t_s, s.reference(sim::Index(sim::MeasuredVariable::kDepth)) / kFt,
                             s.reference(sim::Index(sim::MeasuredVariable::kPitch)) / kDeg,
                             s.reference(sim::Index(sim::MeasuredVariable::kYaw)) / kDeg};
  AppendVehicleRow(row, s.basis);
  AppendVehicleRow(row, s.real);
  return row;
}

void WriteSamplesCsv(std::ostream& out, const std::vector<sim::Sample>& samples) {
  WriteLine(out, SampleColumns());
  for (const auto& s : samples) WriteLine(out, SampleRow(s));
}

std::vector<std::string> BlockColumns(const DetectorSettings& detector) {
  std::vector<std::string> columns = {"index", "t_start_s", "t_end_s"};
  for (const auto& g : detector.groups) {
    for (const char* c : {"_t2_sum", "_threshold", "_n_var", "_status"})
      columns.push_back(g.name + c);
  }
  columns.push_back("decision");
  columns.push_back("decided_class");
  return columns;
}

void WriteBlocksCsv(std::ostream& out, const std::vector<detect::BlockResult>& blocks,
                    const DetectorSettings& detector) {
  WriteLine(out, BlockColumns(detector));
  for (const auto& b : blocks) {
    out << b.index << ',';
    WriteCell(out, b.t_start_s);
    out << ',';
    WriteCell(out, b.t_end_s);
    for (const auto& g : b.groups) {
      out << ',';
      if (g.t2_sum) WriteCell(out, *g.t2_sum);
      out << ',';
      if (g.threshold) WriteCell(out, *g.threshold);
      out << ',' << g.n_var << ',' << detect::ToString(g.status);
    }
    out << ',' << detect::ToString(b.decision.kind) << ',' << b.decision.fault_class << '\n';
  }
}

}  // namespace subfdc::experiment
