#include "render/validate.h"

#include <cmath>
#include <sstream>

#include "render/render_error.h"

namespace subfdc::render {
namespace {

std::string Num(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

[[noreturn]] void Fail(const std::string& field, const std::string& value,
                       const std::string& rule) {
  throw RenderError(field + " = " + value + ": " + rule);
}

void Finite(const std::string& field, double v) {
  if (!std::isfinite(v)) Fail(field, Num(v), "must be finite");
}

void Series(const std::string& field, const std::vector<double>& v, std::size_t expected_size,
            bool increasing) {
  if (v.size() != expected_size) {
    Fail(field + ".size()", std::to_string(v.size()),
         "must equal the number of samples, " + std::to_string(expected_size));
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    Finite(field + "[" + std::to_string(i) + "]", v[i]);
    if (increasing && i > 0 && !(v[i] > v[i - 1])) {
      Fail(field + "[" + std::to_string(i) + "]", Num(v[i]),
           "must be greater than the previous value " + Num(v[i - 1]) + " (strictly increasing)");
    }
  }
}

void Length(const std::string& field, std::size_t n, std::size_t minimum) {
  if (n < minimum) {
    Fail(field + ".size()", std::to_string(n), "must be at least " + std::to_string(minimum));
  }
  if (n > kMaxSeriesLength) {
    Fail(field + ".size()", std::to_string(n),
         "must not exceed " + std::to_string(kMaxSeriesLength));
  }
}

void Point(const std::string& field, const Point3& p) {
  Finite(field + ".x_m", p.x_m);
  Finite(field + ".y_m", p.y_m);
  Finite(field + ".depth_m", p.depth_m);
}

void OptionalTime(const std::string& field, const std::optional<double>& t) {
  if (t) Finite(field, *t);
}

}  // namespace

void Validate(const RenderOptions& o) {
  const std::string limits = "must be within [" + std::to_string(kMinImageSidePx) + ", " +
                             std::to_string(kMaxImageSidePx) + "] px";
  if (o.width_px < kMinImageSidePx || o.width_px > kMaxImageSidePx) {
    Fail("RenderOptions.width_px", std::to_string(o.width_px), limits);
  }
  if (o.height_px < kMinImageSidePx || o.height_px > kMaxImageSidePx) {
    Fail("RenderOptions.height_px", std::to_string(o.height_px), limits);
  }
  if (!(o.pixel_density >= kMinPixelDensity && o.pixel_density <= kMaxPixelDensity)) {
    Fail("RenderOptions.pixel_density", Num(o.pixel_density),
         "must be within [" + Num(kMinPixelDensity) + ", " + Num(kMaxPixelDensity) + "]");
  }
}

void Validate(const TrajectoryFigureData& d) {
  Length("TrajectoryFigureData.basis", d.basis.size(), 2);
  if (!d.real.empty()) Length("TrajectoryFigureData.real", d.real.size(), 2);
  for (std::size_t i = 0; i < d.basis.size(); ++i) {
    Point("TrajectoryFigureData.basis[" + std::to_string(i) + "]", d.basis[i]);
  }
  for (std::size_t i = 0; i < d.real.size(); ++i) {
    Point("TrajectoryFigureData.real[" + std::to_string(i) + "]", d.real[i]);
  }
  if (d.fault_point) Point("TrajectoryFigureData.fault_point", *d.fault_point);
  if (d.detection_point) Point("TrajectoryFigureData.detection_point", *d.detection_point);
  if (d.switch_point) Point("TrajectoryFigureData.switch_point", *d.switch_point);
  Finite("TrajectoryFigureData.azimuth_deg", d.azimuth_deg);
  if (!(d.elevation_deg >= -90.0 && d.elevation_deg <= 90.0)) {
    Fail("TrajectoryFigureData.elevation_deg", Num(d.elevation_deg), "must be within [-90, 90]");
  }
}

void Validate(const StatisticsFigureData& d) {
  Length("StatisticsFigureData.groups", d.groups.size(), 1);
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    const GroupSeries& s = d.groups[g];
    const std::string f = "StatisticsFigureData.groups[" + std::to_string(g) + "]";
    Length(f + ".block_end_t_s", s.block_end_t_s.size(), 1);
    Series(f + ".block_end_t_s", s.block_end_t_s, s.block_end_t_s.size(), true);
    Series(f + ".t2_sum", s.t2_sum, s.block_end_t_s.size(), false);
    Series(f + ".threshold", s.threshold, s.block_end_t_s.size(), false);
  }
  OptionalTime("StatisticsFigureData.fault_time_s", d.fault_time_s);
  OptionalTime("StatisticsFigureData.detection_time_s", d.detection_time_s);
}

void Validate(const SweepFigureData& d) {
  Length("SweepFigureData.runs", d.runs.size(), 1);
  for (std::size_t i = 0; i < d.runs.size(); ++i) {
    const SweepRun& r = d.runs[i];
    const std::string f = "SweepFigureData.runs[" + std::to_string(i) + "]";
    Finite(f + ".fault_time_s", r.fault_time_s);
    const bool missed = r.outcome == SweepOutcome::kMissed;
    if (missed && r.detection_delay_s) {
      Fail(f + ".detection_delay_s", Num(*r.detection_delay_s),
           "must be empty when the outcome is missed");
    }
    if (!missed && !r.detection_delay_s) {
      Fail(f + ".detection_delay_s", "(empty)", "must be set unless the outcome is missed");
    }
    if (r.detection_delay_s) Finite(f + ".detection_delay_s", *r.detection_delay_s);
  }
}

void Validate(const StudyFigureData& d) {
  Length("StudyFigureData.series", d.series.size(), 1);
  for (std::size_t i = 0; i < d.series.size(); ++i) {
    const StudySeries& s = d.series[i];
    const std::string f = "StudyFigureData.series[" + std::to_string(i) + "]";
    Length(f + ".n_obsv_minus_n_var", s.n_obsv_minus_n_var.size(), 1);
    Series(f + ".n_obsv_minus_n_var", s.n_obsv_minus_n_var, s.n_obsv_minus_n_var.size(), true);
    Series(f + ".detection_delay_s", s.detection_delay_s, s.n_obsv_minus_n_var.size(), false);
  }
}

void Validate(const TimeSeriesFigureData& d) {
  Length("TimeSeriesFigureData.t_s", d.t_s.size(), 2);
  Series("TimeSeriesFigureData.t_s", d.t_s, d.t_s.size(), true);
  const auto vehicle = [&](const std::string& name, const VehicleTimeSeries& v, bool optional) {
    if (optional && v.depth_m.empty() && v.pitch_rad.empty() && v.roll_rad.empty() &&
        v.yaw_rad.empty() && v.rudder_rad.empty() && v.stern_plane_rad.empty() &&
        v.bow_plane_rad.empty()) {
      return;
    }
    const std::string f = "TimeSeriesFigureData." + name;
    const std::size_t n = d.t_s.size();
    Series(f + ".depth_m", v.depth_m, n, false);
    Series(f + ".pitch_rad", v.pitch_rad, n, false);
    Series(f + ".roll_rad", v.roll_rad, n, false);
    Series(f + ".yaw_rad", v.yaw_rad, n, false);
    Series(f + ".rudder_rad", v.rudder_rad, n, false);
    Series(f + ".stern_plane_rad", v.stern_plane_rad, n, false);
    Series(f + ".bow_plane_rad", v.bow_plane_rad, n, false);
  };
  vehicle("basis", d.basis, false);
  vehicle("real", d.real, true);
  OptionalTime("TimeSeriesFigureData.fault_time_s", d.fault_time_s);
  OptionalTime("TimeSeriesFigureData.detection_time_s", d.detection_time_s);
  OptionalTime("TimeSeriesFigureData.switch_time_s", d.switch_time_s);
}

}  // namespace subfdc::render
