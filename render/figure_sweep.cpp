#include <algorithm>
#include <cmath>

#include "render/figures.h"
#include "render/thinning.h"

namespace subfdc::render {
namespace {

struct OutcomeStyle {
  SweepOutcome outcome;
  const char* name;
  Color color;
  MarkerShape marker;
  bool filled;
};

constexpr OutcomeStyle kStyles[] = {
    {SweepOutcome::kCorrect, "correct", Rgb(0, 114, 178), MarkerShape::kCircle, false},
    {SweepOutcome::kMisclassified, "misclassified", Rgb(213, 94, 0), MarkerShape::kTriangle, true},
    {SweepOutcome::kPremature, "premature", Rgb(204, 121, 167), MarkerShape::kDiamond, true},
    {SweepOutcome::kMissed, "missed", Rgb(0, 0, 0), MarkerShape::kCross, false},
};

const OutcomeStyle& StyleOf(SweepOutcome o) {
  for (const OutcomeStyle& s : kStyles) {
    if (s.outcome == o) return s;
  }
  return kStyles[0];
}

}  // namespace

FigureLayout LayoutSweep(const Font& font, const SweepFigureData& d, const RenderOptions& options) {
  Figure2DSpec spec;
  spec.title = d.title;
  spec.x_label = "fault time (s)";
  double x_min = INFINITY, x_max = -INFINITY, y_min = 0.0, y_max = -INFINITY;
  std::size_t counts[4] = {};
  for (const SweepRun& r : d.runs) {
    x_min = std::min(x_min, r.fault_time_s);
    x_max = std::max(x_max, r.fault_time_s);
    if (r.detection_delay_s) {
      y_min = std::min(y_min, *r.detection_delay_s);
      y_max = std::max(y_max, *r.detection_delay_s);
    }
    ++counts[static_cast<int>(r.outcome)];
  }
  if (!std::isfinite(y_max)) y_max = 1.0;  // every run missed
  spec.x_min = x_min;
  spec.x_max = x_max;
  const bool any_missed = counts[static_cast<int>(SweepOutcome::kMissed)] > 0;
  spec.panels.push_back(
      {y_min, y_max, 0.05, "detection delay (s)", false, any_missed ? "missed" : ""});
  for (const OutcomeStyle& s : kStyles) {
    const std::size_t n = counts[static_cast<int>(s.outcome)];
    // Correct and misclassified always appear (zero misclassified is a result worth showing).
    if (n == 0 && s.outcome != SweepOutcome::kCorrect &&
        s.outcome != SweepOutcome::kMisclassified) {
      continue;
    }
    spec.legend.push_back({std::string(s.name) + " (" + std::to_string(n) + ")",
                           s.color,
                           false,
                           0,
                           {},
                           s.marker,
                           s.filled});
  }
  return LayoutFigure2D(font, options, spec);
}

void DrawSweep(Canvas& canvas, const FigureLayout& layout, const SweepFigureData& d) {
  const Panel& p = layout.panels.front();
  const double s = layout.density;
  if (p.y.lo < 0.0 && p.y.hi > 0.0) {
    canvas.SetClip(p.plot);
    const double y0 = p.YToPixel(0.0);
    canvas.Line({p.plot.x, y0}, {p.plot.right(), y0}, 1.0 * s, palette::kFrame);
  }
  // Correct runs first: the rarer outcomes are drawn over them and stay visible.
  for (SweepOutcome o : {SweepOutcome::kCorrect, SweepOutcome::kPremature,
                         SweepOutcome::kMisclassified, SweepOutcome::kMissed}) {
    const OutcomeStyle& style = StyleOf(o);
    canvas.SetClip(o == SweepOutcome::kMissed ? p.band : std::optional<Rect>(p.plot));
    std::vector<Vec2> centres;
    for (const SweepRun& r : d.runs) {
      if (r.outcome != o) continue;
      const double x = p.XToPixel(r.fault_time_s);
      const double y =
          r.detection_delay_s ? p.YToPixel(*r.detection_delay_s) : p.band->y + p.band->h / 2;
      centres.push_back({x, y});
    }
    for (const Vec2& c : layout.thin ? OnePerPixel(centres) : centres) {
      canvas.Marker(c, style.marker, 8 * s, style.color, style.filled, 1.2 * s);
    }
  }
  canvas.SetClip(std::nullopt);
}

}  // namespace subfdc::render
