#include <algorithm>
#include <cmath>

#include "render/figures.h"
#include "render/thinning.h"

namespace subfdc::render {

FigureLayout LayoutStudy(const Font& font, const StudyFigureData& d, const RenderOptions& options) {
  Figure2DSpec spec;
  spec.title = d.title;
  spec.x_label = d.x_label;
  spec.x_margin = 0.04;
  double x_min = INFINITY, x_max = -INFINITY, y_max = -INFINITY, y_min = 0.0;
  for (const StudySeries& s : d.series) {
    x_min = std::min(x_min, s.n_obsv_minus_n_var.front());
    x_max = std::max(x_max, s.n_obsv_minus_n_var.back());
    for (double v : s.detection_delay_s) y_min = std::min(y_min, v), y_max = std::max(y_max, v);
  }
  spec.x_min = x_min;
  spec.x_max = x_max;
  spec.panels.push_back({y_min, y_max, 0.06, d.y_label, false, ""});
  for (std::size_t i = 0; i < d.series.size(); ++i) {
    const std::string label =
        d.series[i].label.empty() ? "series " + std::to_string(i + 1) : d.series[i].label;
    spec.legend.push_back(
        {label, palette::Series(i), true, 2.0, {}, palette::SeriesMarker(i), i % 2 == 0});
  }
  return LayoutFigure2D(font, options, spec);
}

void DrawStudy(Canvas& canvas, const FigureLayout& layout, const StudyFigureData& d) {
  const Panel& p = layout.panels.front();
  const double s = layout.density;
  canvas.SetClip(p.plot);
  for (std::size_t i = 0; i < d.series.size(); ++i) {
    const StudySeries& series = d.series[i];
    std::vector<Vec2> points;
    for (std::size_t k = 0; k < series.n_obsv_minus_n_var.size(); ++k) {
      points.push_back(p.ToPixel(series.n_obsv_minus_n_var[k], series.detection_delay_s[k]));
    }
    canvas.Polyline(layout.thin ? ThinForDrawing(points) : points, 2.0 * s, palette::Series(i));
    // Filled and open markers alternate so that coinciding series (equal delays at both alpha)
    // remain distinguishable.
    for (const Vec2& v : layout.thin ? OnePerPixel(points) : points) {
      canvas.Marker(v, palette::SeriesMarker(i), 10 * s, palette::Series(i), i % 2 == 0, 1.5 * s);
    }
  }
  canvas.SetClip(std::nullopt);
}

}  // namespace subfdc::render
