#include "cli/plot_command.h"

#include <map>
#include <optional>

#include "cli/csv_table.h"
#include "cli/figure_output.h"
#include "experiment/csv_text.h"
#include "flags/flag_reader.h"
#include "render/png_codec.h"
#include "render/renderer.h"
#include "sim/environment.h"

namespace subfdc::cli {

namespace {

constexpr double kFt = sim::kFeetToMeters;
constexpr double kDeg = sim::kDegToRad;

struct PlotOptions {
  std::string figure, samples, blocks, records, out;
  std::optional<double> fault_time_s, detection_time_s;
  double azimuth_deg = -37.5, elevation_deg = 30.0;
  render::RenderOptions render;
  bool help = false;
};

std::string Usage() {
  const PlotOptions defaults;
  return R"(usage: subfdc plot FIGURE --out FILE.png [options]

Renders a figure from the CSV output of the other commands:
  trajectory   --samples S.csv   3-D paths of both vehicles (the paper's Fig. 2)
  timeseries   --samples S.csv   depth, pitch, roll, yaw and the surfaces of both vehicles
  statistics   --blocks B.csv    T^2_sum and thresholds per block (Figs. 5-7)
  sweep        --records R.csv   detection delay against fault time (Fig. 3)
  study        --records R.csv   detection delay against n_obsv - n_var (Fig. 4)
(S.csv and B.csv from `subfdc run --samples-out/--blocks-out`, R.csv from `--records-out`.)
Options:
  --fault-time-s T --detection-time-s T   markers on trajectory, timeseries and statistics;
                                   statistics takes the detection from B.csv when not given
  --azimuth-deg A --elevation-deg E       trajectory view (default )" +
         experiment::FormatNumber(defaults.azimuth_deg) + ", " +
         experiment::FormatNumber(defaults.elevation_deg) + ")\n" + RenderFlagsUsage();
}

PlotOptions Parse(const std::vector<std::string>& args) {
  PlotOptions o;
  flags::FlagReader r(args);
  while (r.Next()) {
    const std::string& f = r.flag();
    if (f == "--help" || f == "-h") {
      o.help = true;
    } else if (f == "--samples") {
      o.samples = r.Value();
    } else if (f == "--blocks") {
      o.blocks = r.Value();
    } else if (f == "--records") {
      o.records = r.Value();
    } else if (f == "--out") {
      o.out = r.Value();
    } else if (f == "--fault-time-s") {
      o.fault_time_s = flags::ParseNumber<double>(f, r.Value());
    } else if (f == "--detection-time-s") {
      o.detection_time_s = flags::ParseNumber<double>(f, r.Value());
    } else if (f == "--azimuth-deg") {
      o.azimuth_deg = flags::ParseNumber<double>(f, r.Value());
    } else if (f == "--elevation-deg") {
      o.elevation_deg = flags::ParseNumber<double>(f, r.Value());
    } else if (!ApplyRenderFlag(r, o.render)) {
      if (o.figure.empty() && f.rfind("--", 0) != 0) {
        o.figure = f;
      } else {
        r.Unknown();
      }
    }
  }
  return o;
}

std::string Require(const std::string& value, const char* flag, const std::string& figure) {
  if (value.empty())
    throw flags::UsageError(std::string(flag) + " FILE.csv is required for " + figure);
  return value;
}

std::vector<double> Scaled(const CsvTable& t, const std::string& column, double factor) {
  std::vector<double> v = t.Column(t.ColumnIndex(column));
  for (double& x : v) x *= factor;
  return v;
}

render::VehicleTimeSeries Vehicle(const CsvTable& t, const std::string& p) {
  return {Scaled(t, p + "true_depth_ft", kFt), Scaled(t, p + "pitch_deg", kDeg),
          Scaled(t, p + "roll_deg", kDeg),     Scaled(t, p + "yaw_deg", kDeg),
          Scaled(t, p + "rudder_deg", kDeg),   Scaled(t, p + "stern_plane_deg", kDeg),
          Scaled(t, p + "bow_plane_deg", kDeg)};
}

std::vector<render::Point3> Path(const CsvTable& t, const std::string& p) {
  const auto x = Scaled(t, p + "x_ft", kFt), y = Scaled(t, p + "y_ft", kFt),
             z = Scaled(t, p + "true_depth_ft", kFt);
  std::vector<render::Point3> path;
  for (std::size_t i = 0; i < x.size(); ++i) path.push_back({x[i], y[i], z[i]});
  return path;
}

std::optional<render::Point3> PointAt(const CsvTable& t, const std::vector<render::Point3>& path,
                                      std::optional<double> time_s) {
  if (!time_s || path.empty()) return std::nullopt;
  const auto times = t.Column(t.ColumnIndex("t_s"));
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (times[i] >= *time_s) return path[i];
  }
  return path.back();
}

render::StatisticsFigureData Statistics(const CsvTextTable& t, const PlotOptions& o) {
  render::StatisticsFigureData fig;
  const std::string suffix = "_t2_sum";
  const int t_end = t.ColumnIndex("t_end_s");
  for (const auto& column : t.header) {
    if (column.size() <= suffix.size() ||
        column.compare(column.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string name = column.substr(0, column.size() - suffix.size());
    const int sum = t.ColumnIndex(column), threshold = t.ColumnIndex(name + "_threshold");
    render::GroupSeries series;
    series.name = name;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      if (t.rows[i][sum].empty() || t.rows[i][threshold].empty()) continue;  // undefined block
      series.block_end_t_s.push_back(ParseFiniteCell(t, i, t_end));
      series.t2_sum.push_back(ParseFiniteCell(t, i, sum));
      series.threshold.push_back(ParseFiniteCell(t, i, threshold));
    }
    fig.groups.push_back(std::move(series));
  }
  fig.fault_time_s = o.fault_time_s;
  fig.detection_time_s = o.detection_time_s;
  const int decision = t.ColumnIndex("decision"), decided = t.ColumnIndex("decided_class");
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (t.rows[i][decision] != "fault") continue;
    if (!fig.detection_time_s) fig.detection_time_s = ParseFiniteCell(t, i, t_end);
    fig.detected_class = t.rows[i][decided];
    for (auto& c : fig.detected_class) c = c == '_' ? ' ' : c;
    break;
  }
  return fig;
}

render::SweepFigureData Sweep(const CsvTextTable& t) {
  static const std::map<std::string, render::SweepOutcome> kOutcomes = {
      {"correct", render::SweepOutcome::kCorrect},
      {"misclassified", render::SweepOutcome::kMisclassified},
      {"missed", render::SweepOutcome::kMissed},
      {"premature", render::SweepOutcome::kPremature}};
  const int fault = t.ColumnIndex("fault_time_s"), delay = t.ColumnIndex("delay_s"),
            outcome = t.ColumnIndex("outcome");
  render::SweepFigureData fig;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto it = kOutcomes.find(t.rows[i][outcome]);
    if (it == kOutcomes.end() || t.rows[i][fault].empty()) continue;
    render::SweepRun run;
    run.fault_time_s = ParseFiniteCell(t, i, fault);
    if (!t.rows[i][delay].empty()) run.detection_delay_s = ParseFiniteCell(t, i, delay);
    run.outcome = it->second;
    fig.runs.push_back(run);
  }
  return fig;
}

render::StudyFigureData Study(const CsvTextTable& t) {
  const int n_var = t.ColumnIndex("n_var"), n_obsv = t.ColumnIndex("n_obsv"),
            alpha = t.ColumnIndex("alpha"), fault = t.ColumnIndex("fault_time_s"),
            reported = t.ColumnIndex("reported_detection_time_s");
  std::map<std::pair<double, double>, render::StudySeries> by_setting;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (t.rows[i][reported].empty() || t.rows[i][fault].empty()) continue;  // failed run
    const double nv = ParseFiniteCell(t, i, n_var), a = ParseFiniteCell(t, i, alpha);
    auto& series = by_setting[{nv, a}];
    if (series.label.empty()) {
      char label[64];
      std::snprintf(label, sizeof label, "n_{var} = %g, α = %g", nv, a);
      series.label = label;
    }
    series.n_obsv_minus_n_var.push_back(ParseFiniteCell(t, i, n_obsv) - nv);
    series.detection_delay_s.push_back(ParseFiniteCell(t, i, reported) -
                                       ParseFiniteCell(t, i, fault));
  }
  render::StudyFigureData fig;
  for (auto& [key, series] : by_setting) fig.series.push_back(std::move(series));
  return fig;
}

}  // namespace

int RunPlotCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream&) {
  const PlotOptions o = Parse(args);
  if (o.help) {
    out << Usage();
    return 0;
  }
  if (o.out.empty()) throw flags::UsageError("--out FILE.png is required");
  render::Renderer renderer;
  std::vector<std::uint8_t> png;
  if (o.figure == "trajectory") {
    const CsvTable t = ReadCsvFile(Require(o.samples, "--samples", o.figure));
    render::TrajectoryFigureData fig;
    fig.basis = Path(t, "basis_");
    fig.real = Path(t, "real_");
    fig.fault_point = PointAt(t, fig.real, o.fault_time_s);
    fig.detection_point = PointAt(t, fig.real, o.detection_time_s);
    fig.azimuth_deg = o.azimuth_deg;
    fig.elevation_deg = o.elevation_deg;
    png = renderer.RenderTrajectoryPng(fig, o.render);
  } else if (o.figure == "timeseries") {
    const CsvTable t = ReadCsvFile(Require(o.samples, "--samples", o.figure));
    render::TimeSeriesFigureData fig;
    fig.t_s = t.Column(t.ColumnIndex("t_s"));
    fig.basis = Vehicle(t, "basis_");
    fig.real = Vehicle(t, "real_");
    fig.fault_time_s = o.fault_time_s;
    fig.detection_time_s = o.detection_time_s;
    png = renderer.RenderTimeSeriesPng(fig, o.render);
  } else if (o.figure == "statistics") {
    png = renderer.RenderStatisticsPng(
        Statistics(ReadCsvTextFile(Require(o.blocks, "--blocks", o.figure)), o), o.render);
  } else if (o.figure == "sweep") {
    png = renderer.RenderSweepPng(Sweep(ReadCsvTextFile(Require(o.records, "--records", o.figure))),
                                  o.render);
  } else if (o.figure == "study") {
    png = renderer.RenderStudyPng(Study(ReadCsvTextFile(Require(o.records, "--records", o.figure))),
                                  o.render);
  } else {
    throw flags::UsageError(
        "figure must be trajectory, timeseries, statistics, sweep or study (got \"" + o.figure +
        "\")");
  }
  render::WriteFileAtomically(o.out, png);
  return 0;
}

}  // namespace subfdc::cli
