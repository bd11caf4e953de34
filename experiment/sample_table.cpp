#include "experiment/sample_table.h"

#include "experiment/csv_text.h"
#include "sim/environment.h"

namespace subfdc::experiment {

namespace {

constexpr double kFt = sim::kFeetToMeters;
constexpr double kDeg = sim::kDegToRad;

// The measured variables in wire units: name and the SI value of one unit, in
// sim::MeasuredVariable order. Values are divided by it (not multiplied by its inverse), so that
// 60.96 m is 200 ft exactly, as everywhere on the wire (api/units.h).
struct MeasuredColumn {
  const char* name;
  double si_per_unit;
};
constexpr MeasuredColumn kMeasuredColumns[sim::kMeasuredVariableCount] = {
    {"depth_ft", kFt},  {"pitch_deg", kDeg}, {"depth_rate_ft_s", kFt},  {"pitch_rate_deg_s", kDeg},
    {"roll_deg", kDeg}, {"yaw_deg", kDeg},   {"roll_rate_deg_s", kDeg}, {"yaw_rate_deg_s", kDeg}};
constexpr const char* kSurfaceNames[sim::kSurfaceCount] = {"rudder", "stern_plane", "bow_plane"};

void AppendMeasuredColumns(std::vector<std::string>& columns, const std::string& prefix) {
  for (const auto& m : kMeasuredColumns) columns.push_back(prefix + m.name);
}

void AppendMeasured(std::vector<double>& row, const sim::Measurement& m) {
  for (int i = 0; i < sim::kMeasuredVariableCount; ++i) {
    row.push_back(m(i) / kMeasuredColumns[i].si_per_unit);
  }
}

void AppendVehicleColumns(std::vector<std::string>& columns, const std::string& prefix) {
  AppendMeasuredColumns(columns, prefix);
  columns.push_back(prefix + "true_depth_ft");
  columns.push_back(prefix + "x_ft");
  columns.push_back(prefix + "y_ft");
  for (const char* v : {"u_ft_s", "v_ft_s", "w_ft_s"}) columns.push_back(prefix + v);
  for (const char* s : kSurfaceNames) columns.push_back(prefix + s + "_command_deg");
  for (const char* s : kSurfaceNames) columns.push_back(prefix + s + "_deg");
}

void AppendVehicleRow(std::vector<double>& row, const sim::VehicleSample& v) {
  AppendMeasured(row, v.measured);
  row.push_back(v.true_measured(sim::Index(sim::MeasuredVariable::kDepth)) / kFt);
  row.push_back(v.eta(0) / kFt);
  row.push_back(v.eta(1) / kFt);
  for (int i = 0; i < 3; ++i) row.push_back(v.nu(i) / kFt);
  for (int s = 0; s < sim::kSurfaceCount; ++s) row.push_back(v.commanded_rad[s] / kDeg);
  for (int s = 0; s < sim::kSurfaceCount; ++s) row.push_back(v.applied_rad[s] / kDeg);
}

void WriteLine(std::ostream& out, const std::vector<std::string>& cells) {
  for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << CsvField(cells[i]);
  out << '\n';
}

std::string Optional(const std::optional<double>& value) {
  return value ? FormatNumber(*value) : "";
}

}  // namespace

const std::vector<std::string>& SampleColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c = {"t_s"};
    AppendMeasuredColumns(c, "reference_");
    AppendVehicleColumns(c, "basis_");
    AppendVehicleColumns(c, "real_");
    return c;
  }();
  return columns;
}

std::vector<double> SampleRow(const sim::Sample& s) {
  std::vector<double> row;
  row.reserve(SampleColumns().size());
  row.push_back(s.t_s);
  AppendMeasured(row, s.reference);
  AppendVehicleRow(row, s.basis);
  AppendVehicleRow(row, s.real);
  return row;
}

void WriteSamplesCsv(std::ostream& out, const std::vector<sim::Sample>& samples) {
  WriteLine(out, SampleColumns());
  for (const auto& s : samples) {
    const std::vector<double> row = SampleRow(s);
    for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << FormatNumber(row[i]);
    out << '\n';
  }
}

std::vector<std::string> BlockColumns(const std::vector<std::string>& group_names) {
  std::vector<std::string> columns = {"index", "first_sample", "last_sample", "t_start_s",
                                      "t_end_s"};
  for (const auto& name : group_names) {
    for (const char* c : {"_t2_sum", "_threshold", "_n_var", "_status", "_exceeded"}) {
      columns.push_back(name + c);
    }
  }
  columns.push_back("decision");
  columns.push_back("decided_class");
  return columns;
}

void WriteBlocksCsv(std::ostream& out, const std::vector<detect::BlockResult>& blocks,
                    const std::vector<std::string>& group_names) {
  WriteLine(out, BlockColumns(group_names));
  for (const auto& b : blocks) {
    std::vector<std::string> cells = {std::to_string(b.index), std::to_string(b.first_sample),
                                      std::to_string(b.last_sample), FormatNumber(b.t_start_s),
                                      FormatNumber(b.t_end_s)};
    for (const auto& g : b.groups) {
      cells.push_back(Optional(g.t2_sum));
      cells.push_back(Optional(g.threshold));
      cells.push_back(std::to_string(g.n_var));
      cells.push_back(std::string(detect::ToString(g.status)));
      cells.push_back(g.exceeded ? "1" : "0");
    }
    cells.push_back(std::string(detect::ToString(b.decision.kind)));
    cells.push_back(b.decision.fault_class);
    WriteLine(out, cells);
  }
}

}  // namespace subfdc::experiment
