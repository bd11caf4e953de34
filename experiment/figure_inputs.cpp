#include "experiment/figure_inputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

namespace subfdc::experiment {

namespace {

render::Point3 Position(const sim::VehicleSample& v) {
  return {v.eta(0), v.eta(1), v.eta(2)};
}

std::optional<render::Point3> PositionAt(const RunResult& run, std::optional<double> t_s) {
  if (!t_s || run.samples.empty()) return std::nullopt;
  for (const auto& s : run.samples) {
    if (s.t_s >= *t_s) return Position(s.real);
  }
  return Position(run.samples.back().real);
}

std::string Readable(std::string s) {
  for (auto& c : s) c = c == '_' ? ' ' : c;
  return s;
}

void AppendVehicle(render::VehicleTimeSeries& out, const sim::VehicleSample& v) {
  out.depth_m.push_back(v.eta(2));
  out.roll_rad.push_back(v.eta(3));
  out.pitch_rad.push_back(v.eta(4));
  out.yaw_rad.push_back(v.eta(5));
  out.rudder_rad.push_back(v.applied_rad[sim::Index(sim::Surface::kRudder)]);
  out.stern_plane_rad.push_back(v.applied_rad[sim::Index(sim::Surface::kSternPlane)]);
  out.bow_plane_rad.push_back(v.applied_rad[sim::Index(sim::Surface::kBowPlane)]);
}

}  // namespace

render::TrajectoryFigureData TrajectoryFigure(const RunResult& run) {
  render::TrajectoryFigureData fig;
  for (const auto& s : run.samples) {
    fig.basis.push_back(Position(s.basis));
    fig.real.push_back(Position(s.real));
  }
  fig.fault_point = PositionAt(run, run.record.fault_time_s);
  fig.detection_point = PositionAt(run, run.record.detection_time_s);
  if (run.recovery) fig.switch_point = PositionAt(run, run.recovery->switch_t_s);
  return fig;
}

render::StatisticsFigureData StatisticsFigure(const RunResult& run,
                                              const DetectorSettings& detector) {
  render::StatisticsFigureData fig;
  for (std::size_t g = 0; g < detector.groups.size(); ++g) {
    const GroupSpec& spec = detector.groups[g];
    render::GroupSeries series;
    series.name = spec.name + " (";
    for (std::size_t k = 0; k < spec.variables.size(); ++k) {
      series.name +=
          (k ? ", " : "") +
          Readable(std::string(sim::kMeasuredVariableKeys[sim::Index(spec.variables[k])]));
    }
    series.name += ")";
    series.fault_class = Readable(spec.fault_class);
    for (const auto& block : run.blocks) {
      const auto& gr = block.groups[g];
      if (!gr.t2_sum || !gr.threshold) continue;
      series.block_end_t_s.push_back(block.t_end_s);
      series.t2_sum.push_back(*gr.t2_sum);
      series.threshold.push_back(*gr.threshold);
    }
    fig.groups.push_back(std::move(series));
  }
  fig.fault_time_s = run.record.fault_time_s;
  fig.detection_time_s = run.record.detection_time_s;
  fig.detected_class = Readable(run.record.detected_class);
  return fig;
}

render::TimeSeriesFigureData TimeSeriesFigure(const RunResult& run) {
  render::TimeSeriesFigureData fig;
  for (const auto& s : run.samples) {
    fig.t_s.push_back(s.t_s);
    AppendVehicle(fig.basis, s.basis);
    AppendVehicle(fig.real, s.real);
  }
  fig.fault_time_s = run.record.fault_time_s;
  fig.detection_time_s = run.record.detection_time_s;
  if (run.recovery) fig.switch_time_s = run.recovery->switch_t_s;
  return fig;
}

render::SweepFigureData SweepFigure(const CampaignResult& campaign) {
  render::SweepFigureData fig;
  for (const auto& run : campaign.runs) {
    if (!run.error.empty() || !run.fault_time_s) continue;
    render::SweepRun point;
    point.fault_time_s = *run.fault_time_s;
    const auto& r = run.record;
    if (r.detection_time_s) point.detection_delay_s = *r.detection_time_s - *run.fault_time_s;
    switch (r.outcome) {
      case detect::RunOutcome::kCorrect:
        point.outcome = render::SweepOutcome::kCorrect;
        break;
      case detect::RunOutcome::kMisclassified:
        point.outcome = render::SweepOutcome::kMisclassified;
        break;
      case detect::RunOutcome::kPremature:
        point.outcome = render::SweepOutcome::kPremature;
        break;
      default:
        point.outcome = render::SweepOutcome::kMissed;
        break;
    }
    fig.runs.push_back(point);
  }
  return fig;
}

render::StudyFigureData StudyFigure(const CampaignResult& campaign) {
  std::map<std::pair<int, double>, render::StudySeries> by_setting;
  for (const auto& run : campaign.runs) {
    if (!run.error.empty() || !run.fault_time_s) continue;
    auto& series = by_setting[{run.n_var, run.alpha}];
    if (series.label.empty()) {
      char label[64];
      std::snprintf(label, sizeof label, "n_{var} = %d, α = %g", run.n_var, run.alpha);
      series.label = label;
    }
    series.n_obsv_minus_n_var.push_back(run.n_obsv - run.n_var);
    series.detection_delay_s.push_back(run.record.ReportedDetectionTimeS() - *run.fault_time_s);
  }
  render::StudyFigureData fig;
  for (auto& [key, series] : by_setting) fig.series.push_back(std::move(series));
  return fig;
}

render::StudyFigureData RecoveryFigure(const std::vector<LabelledCampaign>& campaigns,
                                       RecoveryQuantity quantity) {
  const bool depth = quantity == RecoveryQuantity::kDepthExcursion;
  const double scale = depth ? 1.0 / sim::kFeetToMeters : 1.0 / sim::kDegToRad;
  render::StudyFigureData d;
  d.title = depth ? "Depth excursion after the jam" : "Heading error after the jam";
  d.x_label = "fault time (s)";
  d.y_label = depth ? "peak depth excursion (ft)" : "peak heading error (°)";
  for (const LabelledCampaign& c : campaigns) {
    std::vector<std::tuple<double, double, double>> points;  // fault time, peak, before switch
    bool switched = false;
    for (const CampaignRun& run : c.campaign->runs) {
      if (!run.error.empty() || !run.fault_time_s || !run.recovery) continue;
      const RecoveryOutcome& r = *run.recovery;
      switched = switched || r.switch_t_s.has_value();
      points.emplace_back(
          *run.fault_time_s, (depth ? r.peak_depth_error_m : r.peak_heading_error_rad) * scale,
          (depth ? r.depth_error_before_switch_m : r.heading_error_before_switch_rad) * scale);
    }
    if (points.empty()) continue;
    std::sort(points.begin(), points.end());
    const std::string prefix = c.label.empty() ? "" : c.label + ": ";
    render::StudySeries peak, before;
    peak.label = prefix + "peak after the jam";
    before.label = prefix + "peak before the switch";
    for (const auto& [t, p, b] : points) {
      if (!peak.n_obsv_minus_n_var.empty() && t <= peak.n_obsv_minus_n_var.back()) continue;
      for (const auto& [series, y] : {std::pair{&peak, p}, std::pair{&before, b}}) {
        series->n_obsv_minus_n_var.push_back(t);
        series->detection_delay_s.push_back(y);
      }
    }
    d.series.push_back(std::move(peak));
    if (switched) d.series.push_back(std::move(before));
  }
  return d;
}

render::StudyFigureData OperatingCurvesFigure(const Evaluation& evaluation) {
  render::StudyFigureData d;
  d.title = "Detection delay against false-alarm probability";
  d.x_label = "log_{10} false-alarm probability per run";
  for (std::size_t j = 0; j < evaluation.summaries.size(); ++j) {
    const MethodSummary& m = evaluation.summaries[j];
    const bool paper = j + 1 == evaluation.summaries.size();
    std::vector<std::pair<double, double>> points;
    for (const OperatingPoint& p : m.curve) {
      if (p.delay.count == 0) continue;
      double x = std::log10(p.nominal);
      if (paper) {
        if (p.false_alarms == 0 || p.no_fault_runs == 0) continue;
        x = std::log10(static_cast<double>(p.false_alarms) / p.no_fault_runs);
      }
      points.emplace_back(x, p.delay.median_s);
    }
    std::sort(points.begin(), points.end());
    render::StudySeries series;
    series.label = m.name;
    for (const auto& [x, y] : points) {
      if (!series.n_obsv_minus_n_var.empty() && x <= series.n_obsv_minus_n_var.back()) continue;
      series.n_obsv_minus_n_var.push_back(x);
      series.detection_delay_s.push_back(y);
    }
    if (!series.n_obsv_minus_n_var.empty()) d.series.push_back(std::move(series));
  }
  return d;
}

}  // namespace subfdc::experiment
