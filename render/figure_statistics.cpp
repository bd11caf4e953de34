#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/figures.h"
#include "render/render_error.h"
#include "render/thinning.h"

namespace subfdc::render {
namespace {

std::string Seconds(double t) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.1f s", t);
  return buffer;
}

const Dash kThresholdDash{9, 5};
const Dash kFaultDash{6, 4};

std::size_t CountBelow(const StatisticsFigureData& d, double floor) {
  std::size_t n = 0;
  for (const GroupSeries& g : d.groups) {
    n += static_cast<std::size_t>(
        std::count_if(g.t2_sum.begin(), g.t2_sum.end(), [&](double v) { return v < floor; }));
  }
  return n;
}

// True when every group has the same threshold in every block (one dashed line says it all).
bool SharedThreshold(const StatisticsFigureData& d) {
  const GroupSeries& first = d.groups.front();
  for (const GroupSeries& g : d.groups) {
    if (g.block_end_t_s != first.block_end_t_s || g.threshold != first.threshold) return false;
  }
  return true;
}

}  // namespace

double StatisticsFloor(const StatisticsFigureData& d) {
  double min_v = INFINITY, max_v = -INFINITY, min_th = INFINITY;
  for (const GroupSeries& g : d.groups) {
    for (double v : g.t2_sum) min_v = std::min(min_v, v), max_v = std::max(max_v, v);
    for (double v : g.threshold) min_th = std::min(min_th, v), max_v = std::max(max_v, v);
  }
  // The decision happens at the thresholds: keep them in the upper part of the plot by showing
  // at most twice the rise above the lowest threshold below it (and never less than 50 units).
  const double rise = std::max(max_v - min_th, 50.0);
  return std::max(min_v, min_th - 2.0 * rise);
}

FigureLayout LayoutStatistics(const Font& font, const StatisticsFigureData& d,
                              const RenderOptions& options) {
  Figure2DSpec spec;
  spec.title = d.title;
  spec.x_label = "time (s)";
  double x_min = INFINITY, x_max = -INFINITY, y_max = -INFINITY;
  for (const GroupSeries& g : d.groups) {
    x_min = std::min(x_min, g.block_end_t_s.front());
    x_max = std::max(x_max, g.block_end_t_s.back());
    for (double v : g.t2_sum) y_max = std::max(y_max, v);
    for (double v : g.threshold) y_max = std::max(y_max, v);
  }
  for (const auto& t : {d.fault_time_s, d.detection_time_s}) {
    if (t) x_min = std::min(x_min, *t), x_max = std::max(x_max, *t);
  }
  spec.x_min = x_min;
  spec.x_max = x_max;
  const double floor = StatisticsFloor(d);
  double y_min = INFINITY;
  for (const GroupSeries& g : d.groups) {
    for (double v : g.t2_sum) y_min = std::min(y_min, std::max(v, floor));
    for (double v : g.threshold) y_min = std::min(y_min, v);
  }
  spec.panels.push_back({y_min, y_max, 0.06, "T²_{sum}", false, ""});
  for (std::size_t i = 0; i < d.groups.size(); ++i) {
    const GroupSeries& g = d.groups[i];
    std::string label = g.name.empty() ? "group " + std::to_string(i + 1) : g.name;
    if (!g.fault_class.empty()) label += " \u2192 " + g.fault_class;
    spec.legend.push_back({label, palette::Series(i), true, 2.0, {}, MarkerShape::kCircle, true});
  }
  if (SharedThreshold(d)) {
    spec.legend.push_back({d.groups.size() > 1 ? "threshold (all groups)" : "threshold",
                           palette::kFrame, true, 1.5, kThresholdDash, std::nullopt, false});
  } else {
    for (std::size_t i = 0; i < d.groups.size(); ++i) {
      spec.legend.push_back({"threshold " + std::to_string(i + 1), palette::Series(i), true, 1.5,
                             kThresholdDash, std::nullopt, false});
    }
  }
  if (d.fault_time_s) {
    spec.legend.push_back({"fault at " + Seconds(*d.fault_time_s), palette::kFault, true, 1.5,
                           kFaultDash, std::nullopt, false});
  }
  if (d.detection_time_s || !d.detected_class.empty()) {
    std::string label = "detected";
    if (d.detection_time_s) label += " at " + Seconds(*d.detection_time_s);
    if (!d.detected_class.empty()) label += ": " + d.detected_class;
    spec.legend.push_back({label, palette::kDetection, true, 2.0, {}, std::nullopt, false});
  }
  if (const std::size_t below = CountBelow(d, floor); below > 0) {
    const std::string label = std::to_string(below) + (below == 1 ? " block" : " blocks") +
                              " below " + FormatTick(std::floor(floor), 1.0) + " not shown";
    spec.legend.push_back({label, palette::kFrame, false, 0, {}, std::nullopt, false});
  }
  return LayoutFigure2D(font, options, spec);
}

void DrawStatistics(Canvas& canvas, const FigureLayout& layout, const StatisticsFigureData& d) {
  const Panel& p = layout.panels.front();
  const double s = layout.density;
  const bool shared = SharedThreshold(d);
  canvas.SetClip(p.plot);
  for (const auto& [t, color, width, dash] :
       {std::tuple{d.fault_time_s, palette::kFault, 1.5, kFaultDash},
        std::tuple{d.detection_time_s, palette::kDetection, 2.0, Dash{}}}) {
    if (!t) continue;
    const double x = p.XToPixel(*t);
    canvas.Line({x, p.plot.y}, {x, p.plot.bottom()}, width * s, color,
                {dash.on_px * s, dash.off_px * s});
  }
  for (std::size_t i = 0; i < d.groups.size(); ++i) {
    const GroupSeries& g = d.groups[i];
    std::vector<Vec2> threshold, stat;
    for (std::size_t k = 0; k < g.block_end_t_s.size(); ++k) {
      threshold.push_back(p.ToPixel(g.block_end_t_s[k], g.threshold[k]));
      stat.push_back(p.ToPixel(g.block_end_t_s[k], g.t2_sum[k]));
    }
    if (threshold.size() == 1)
      threshold = {{p.plot.x, threshold[0].y}, {p.plot.right(), threshold[0].y}};
    if (!shared || i == 0) {
      canvas.Polyline(layout.thin ? ThinForDrawing(threshold) : threshold, 1.5 * s,
                      shared ? palette::kFrame : palette::Series(i),
                      {kThresholdDash.on_px * s, kThresholdDash.off_px * s});
    }
    canvas.Polyline(layout.thin ? ThinForDrawing(stat) : stat, 2.0 * s, palette::Series(i));
    // Block markers only while they stay apart.
    if (g.block_end_t_s.size() == 1 ||
        p.plot.w / static_cast<double>(g.block_end_t_s.size()) > 7 * s) {
      for (const Vec2& v : layout.thin ? OnePerPixel(stat) : stat)
        canvas.Marker(v, MarkerShape::kCircle, 5 * s, palette::Series(i), true, 0);
    }
  }
  canvas.SetClip(std::nullopt);
}

}  // namespace subfdc::render
