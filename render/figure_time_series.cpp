#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "render/figures.h"
#include "render/thinning.h"

namespace subfdc::render {
namespace {

struct Channel {
  const char* label;
  std::vector<double> VehicleTimeSeries::*field;
  double scale;
  bool down;
};

const std::array<Channel, 7> kChannels = {{
    {"depth (ft)", &VehicleTimeSeries::depth_m, kFeetPerMetre, true},
    {"pitch (°)", &VehicleTimeSeries::pitch_rad, kDegreesPerRadian, false},
    {"roll (°)", &VehicleTimeSeries::roll_rad, kDegreesPerRadian, false},
    {"yaw (°)", &VehicleTimeSeries::yaw_rad, kDegreesPerRadian, false},
    {"rudder (°)", &VehicleTimeSeries::rudder_rad, kDegreesPerRadian, false},
    {"stern plane (°)", &VehicleTimeSeries::stern_plane_rad, kDegreesPerRadian, false},
    {"bow plane (°)", &VehicleTimeSeries::bow_plane_rad, kDegreesPerRadian, false},
}};

const Dash kFaultLineDash{6, 4};
const Dash kSwitchLineDash{2, 3};

std::string FormatSeconds(double t) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.1f s", t);
  return buffer;
}

}  // namespace

FigureLayout LayoutTimeSeries(const Font& font, const TimeSeriesFigureData& d,
                              const RenderOptions& options) {
  Figure2DSpec spec;
  spec.title = d.title;
  spec.x_label = "time (s)";
  spec.x_margin = 0.0;
  spec.x_min = d.t_s.front();
  spec.x_max = d.t_s.back();
  const bool has_real = !d.real.depth_m.empty();
  for (const Channel& c : kChannels) {
    double lo = INFINITY, hi = -INFINITY;
    for (const VehicleTimeSeries* v : {&d.basis, &d.real}) {
      for (double x : v->*c.field) lo = std::min(lo, x * c.scale), hi = std::max(hi, x * c.scale);
    }
    spec.panels.push_back({lo, hi, 0.08, c.label, c.down, ""});
  }
  spec.legend.push_back({"basis", palette::kBasis, true, 4.0, {}, std::nullopt, false});
  if (has_real) spec.legend.push_back({"real", palette::kReal, true, 2.0, {}, std::nullopt, false});
  if (d.fault_time_s) {
    spec.legend.push_back({"fault at " + FormatSeconds(*d.fault_time_s), palette::kFault, true, 1.5,
                           kFaultLineDash, std::nullopt, false});
  }
  if (d.detection_time_s) {
    spec.legend.push_back({"detected at " + FormatSeconds(*d.detection_time_s),
                           palette::kDetection,
                           true,
                           2.0,
                           {},
                           std::nullopt,
                           false});
  }
  if (d.switch_time_s) {
    spec.legend.push_back({"controller switched at " + FormatSeconds(*d.switch_time_s),
                           palette::kSwitch, true, 2.0, kSwitchLineDash, std::nullopt, false});
  }
  return LayoutFigure2D(font, options, spec);
}

void DrawTimeSeries(Canvas& canvas, const FigureLayout& layout, const TimeSeriesFigureData& d) {
  const double s = layout.density;
  for (std::size_t i = 0; i < kChannels.size(); ++i) {
    const Panel& p = layout.panels[i];
    const Channel& c = kChannels[i];
    canvas.SetClip(p.plot);
    for (const auto& [t, color, width, dash] :
         {std::tuple{d.fault_time_s, palette::kFault, 1.5, kFaultLineDash},
          std::tuple{d.detection_time_s, palette::kDetection, 2.0, Dash{}},
          std::tuple{d.switch_time_s, palette::kSwitch, 2.0, kSwitchLineDash}}) {
      if (!t) continue;
      const double x = p.XToPixel(*t);
      canvas.Line({x, p.plot.y}, {x, p.plot.bottom()}, width * s, color,
                  {dash.on_px * s, dash.off_px * s});
    }
    // Real over basis: where they coincide (before the fault) the real colour shows, and the
    // basis line is drawn wider so it stays visible around it.
    for (const auto& [v, color, width] :
         {std::tuple{&d.basis, palette::kBasis, 4.5}, std::tuple{&d.real, palette::kReal, 1.6}}) {
      const std::vector<double>& values = v->*c.field;
      if (values.empty()) continue;
      std::vector<Vec2> points(values.size());
      for (std::size_t k = 0; k < values.size(); ++k)
        points[k] = p.ToPixel(d.t_s[k], values[k] * c.scale);
      canvas.Polyline(layout.thin ? ThinForDrawing(points) : points, width * s, color);
    }
  }
  canvas.SetClip(std::nullopt);
}

}  // namespace subfdc::render
