#include "render/layout.h"

#include <algorithm>
#include <cmath>

#include "render/render_error.h"

namespace subfdc::render {
Typography ScaledTypography(double s) {
  Typography t;
  t.title_px *= s;
  t.label_px *= s;
  t.tick_px *= s;
  t.legend_px *= s;
  t.pad_px *= s;
  return t;
}

PlacedText PlaceText(const Font& font, TextItem item, TextRole role) {
  const Rect bounds = TextBounds(font, item);
  return {std::move(item), bounds, role};
}

double PlaceFigureTitle(const Font& font, const Typography& type, const std::string& title,
                        double width_px, double top, FigureLayout& layout) {
  if (title.empty()) return top;
  PlacedText placed = PlaceText(font,
                                {title,
                                 {width_px / 2, top},
                                 HAlign::kCenter,
                                 VAlign::kTop,
                                 type.title_px,
                                 palette::kText,
                                 false},
                                TextRole::kTitle);
  const double below = placed.bounds.bottom() + type.pad_px;
  layout.texts.push_back(std::move(placed));
  return below;
}

namespace {

PlacedText Place(const Font& font, TextItem item, TextRole role) {
  return PlaceText(font, std::move(item), role);
}

// Crisp 1-px lines: centre odd widths on pixel centres and even widths on pixel edges.
double Snap(double v, double width) {
  return (static_cast<long>(std::lround(width)) % 2 == 1) ? std::floor(v) + 0.5 : std::round(v);
}

// Chooses ticks for a span of `length_px`, fewer until neighbouring labels keep `min_gap_px`
// between them; `label_extent` gives a label's size along the axis.
// The densest ticks whose spacing is at least `min_spacing_px` and leaves `min_gap_px` between
// neighbouring labels.
template <typename Extent>
AxisTicks FitTicks(double lo, double hi, double margin, double length_px, double min_spacing_px,
                   double min_gap_px, Extent label_extent) {
  // A second pass without the preferred spacing keeps at least two ticks on short axes.
  for (double preferred : {min_spacing_px, 0.0}) {
    for (int target = 12; target >= 1; --target) {
      AxisTicks axis = NiceAxis(lo, hi, target, margin);
      const double px_per_step = axis.step / (axis.hi - axis.lo) * length_px;
      double widest = 0.0;
      for (double t : axis.ticks) widest = std::max(widest, label_extent(FormatTick(t, axis.step)));
      if (px_per_step >= preferred && px_per_step >= widest + min_gap_px &&
          (axis.ticks.size() >= 2 || preferred == 0.0)) {
        return axis;
      }
    }
  }
  return NiceAxis(lo, hi, 1, margin);
}

}  // namespace

namespace palette {
Color Series(std::size_t i) {
  static constexpr Color kCycle[] = {Rgb(0, 114, 178),   Rgb(213, 94, 0),  Rgb(0, 158, 115),
                                     Rgb(204, 121, 167), Rgb(230, 159, 0), Rgb(86, 180, 233),
                                     Rgb(120, 120, 120), Rgb(0, 0, 0)};
  return kCycle[i % std::size(kCycle)];
}
MarkerShape SeriesMarker(std::size_t i) {
  static constexpr MarkerShape kCycle[] = {MarkerShape::kCircle, MarkerShape::kSquare,
                                           MarkerShape::kTriangle, MarkerShape::kDiamond};
  return kCycle[i % std::size(kCycle)];
}
}  // namespace palette

double LayoutLegend(const Font& font, const Typography& type, double s,
                    const std::vector<LegendEntry>& entries, double x, double y, double width,
                    FigureLayout& layout) {
  if (entries.empty()) return 0.0;
  const double swatch_w = 30 * s, swatch_gap = 6 * s, entry_gap = 22 * s;
  const TextExtent probe = font.Measure("Ag", type.legend_px);
  const double row_h = std::max(probe.height(), 12 * s) + 4 * s;
  struct Item {
    const LegendEntry* entry;
    double text_w;
  };
  std::vector<std::vector<Item>> rows(1);
  double row_w = 0.0;
  for (const LegendEntry& e : entries) {
    const double text_w = font.Measure(e.label, type.legend_px).width;
    const double w = swatch_w + swatch_gap + text_w;
    if (!rows.back().empty() && row_w + entry_gap + w > width) {
      rows.emplace_back();
      row_w = 0.0;
    }
    row_w += (rows.back().empty() ? 0.0 : entry_gap) + w;
    rows.back().push_back({&e, text_w});
  }
  double row_y = y;
  for (const auto& row : rows) {
    double total = 0.0;
    for (const Item& it : row) total += swatch_w + swatch_gap + it.text_w;
    total += entry_gap * static_cast<double>(row.size() - 1);
    double cx = std::round(x + std::max(0.0, (width - total) / 2));
    const double mid = row_y + row_h / 2;
    for (const Item& it : row) {
      layout.legend.push_back({*it.entry, Rect{cx, mid - row_h / 2, swatch_w, row_h}});
      TextItem text{it.entry->label,
                    {cx + swatch_w + swatch_gap, mid},
                    HAlign::kLeft,
                    VAlign::kMiddle,
                    type.legend_px,
                    palette::kText,
                    false};
      layout.texts.push_back(Place(font, text, TextRole::kLegend));
      cx += swatch_w + swatch_gap + it.text_w + entry_gap;
    }
    row_y += row_h;
  }
  return row_y - y;
}

void KeepLabelsApart(FigureLayout& layout) {
  const double W = layout.width_px, H = layout.height_px;
  // Labels must be whole and apart: a tick label that would collide or leave the image is
  // dropped (the grid still shows the tick); any other label that does not fit is an error.
  const Rect image{0, 0, W, H};
  std::vector<PlacedText> kept;
  for (PlacedText& t : layout.texts) {
    bool ok = t.bounds.Inside(image);
    for (const PlacedText& k : kept) ok = ok && !t.bounds.Intersects(k.bounds);
    if (ok) {
      kept.push_back(std::move(t));
    } else if (t.role != TextRole::kTickLabel) {
      throw RenderError("the label '" + t.item.text + "' does not fit a " +
                        std::to_string(layout.width_px) + "x" + std::to_string(layout.height_px) +
                        " px image at pixel density " + std::to_string(layout.density));
    }
  }
  layout.texts = std::move(kept);
}

FigureLayout LayoutFigure2D(const Font& font, const RenderOptions& options,
                            const Figure2DSpec& spec) {
  const double s = options.pixel_density;
  const Typography type = ScaledTypography(s);
  const double W = options.width_px, H = options.height_px, pad = type.pad_px;
  const double tick_len = 5 * s, tick_gap = 3 * s;
  FigureLayout layout;
  layout.width_px = options.width_px;
  layout.height_px = options.height_px;
  layout.density = s;
  layout.thin = options.thin_to_pixels;

  double top = PlaceFigureTitle(font, type, spec.title, W, pad * 1.5, layout);
  const double legend_h =
      LayoutLegend(font, type, s, spec.legend, 2 * pad, top, W - 4 * pad, layout);
  if (legend_h > 0) top += legend_h + pad;
  top += pad;

  const double tick_h = font.Measure("0", type.tick_px).height();
  const double label_h = font.Measure("Ag", type.label_px).height();
  const double bottom_reserved = tick_len + tick_gap + tick_h + pad + label_h + pad;
  const std::size_t n = spec.panels.size();
  // Tick labels reach half their height past a panel edge: the gap keeps neighbours apart.
  const double gap = std::ceil(tick_h * 0.8 + 4 * s);
  const double band_h = tick_h + pad;
  double bands = 0.0;
  for (const PanelSpec& p : spec.panels) bands += p.band_label.empty() ? 0.0 : band_h;
  const double available = H - bottom_reserved - top - gap * static_cast<double>(n - 1) - bands;
  const double panel_h = std::floor(available / static_cast<double>(n));
  if (panel_h < 2 * tick_h) {
    throw RenderError("the image of " + std::to_string(options.width_px) + "x" +
                      std::to_string(options.height_px) + " px is too small for " +
                      std::to_string(n) + " panel(s) at pixel density " + std::to_string(s));
  }

  // Vertical layout and y axes first: the y tick labels decide the left margin.
  double cursor = top;
  double left_needed = 0.0;
  std::vector<bool> vertical_label(n);
  for (std::size_t i = 0; i < n; ++i) {
    const PanelSpec& ps = spec.panels[i];
    Panel panel;
    if (!ps.band_label.empty()) {
      panel.band = Rect{0, cursor, 0, band_h - 2 * s};
      cursor += band_h;
    }
    panel.plot = Rect{0, cursor, 0, panel_h};
    panel.y_down = ps.y_down;
    panel.y = FitTicks(ps.y_min, ps.y_max, ps.y_margin, panel_h, tick_h * 2.2, tick_h * 0.6,
                       [&](const std::string&) { return tick_h; });
    double tick_w = 0.0;
    for (double t : panel.y.ticks) {
      tick_w = std::max(tick_w, font.Measure(FormatTick(t, panel.y.step), type.tick_px).width);
    }
    if (!ps.band_label.empty()) {
      tick_w = std::max(tick_w, font.Measure(ps.band_label, type.tick_px).width);
    }
    const double label_w = font.Measure(ps.y_label, type.label_px).width;
    vertical_label[i] = label_w <= panel_h * 0.95;
    const double label_room =
        ps.y_label.empty() ? 0.0 : (vertical_label[i] ? label_h : label_w) + pad;
    left_needed = std::max(left_needed, pad + label_room + tick_w + tick_len + tick_gap);
    layout.panels.push_back(panel);
    cursor += panel_h + gap;
  }
  const double left = std::ceil(left_needed);
  const double right = std::ceil(pad * 4);
  const double plot_w = W - left - right;
  if (plot_w < 100 * s) {
    throw RenderError("the image width of " + std::to_string(options.width_px) +
                      " px leaves no room for the plot");
  }
  const AxisTicks x_axis =
      FitTicks(spec.x_min, spec.x_max, spec.x_margin, plot_w, 90 * s, 2.5 * pad,
               [&](const std::string& t) { return font.Measure(t, type.tick_px).width; });

  for (std::size_t i = 0; i < n; ++i) {
    Panel& panel = layout.panels[i];
    const PanelSpec& ps = spec.panels[i];
    panel.plot.x = left;
    panel.plot.w = plot_w;
    panel.x = x_axis;
    if (panel.band) {
      panel.band->x = left;
      panel.band->w = plot_w;
      layout.texts.push_back(Place(font,
                                   {ps.band_label,
                                    {left - tick_len - tick_gap, panel.band->y + panel.band->h / 2},
                                    HAlign::kRight,
                                    VAlign::kMiddle,
                                    type.tick_px,
                                    palette::kText,
                                    false},
                                   TextRole::kTickLabel));
    }
    if (!ps.y_label.empty()) {
      const double mid_y = panel.plot.y + panel.plot.h / 2;
      TextItem label{ps.y_label,    {pad, mid_y},   HAlign::kCenter,  VAlign::kTop,
                     type.label_px, palette::kText, vertical_label[i]};
      if (!vertical_label[i]) {
        label.h_align = HAlign::kLeft;
        label.v_align = VAlign::kMiddle;
      }
      layout.texts.push_back(Place(font, label, TextRole::kAxisLabel));
    }
  }
  // Tick labels after the axis labels so that the overlap pass below keeps the labels.
  for (Panel& panel : layout.panels) {
    for (double t : panel.y.ticks) {
      layout.texts.push_back(Place(font,
                                   {FormatTick(t, panel.y.step),
                                    {panel.plot.x - tick_len - tick_gap, panel.YToPixel(t)},
                                    HAlign::kRight,
                                    VAlign::kMiddle,
                                    type.tick_px,
                                    palette::kText,
                                    false},
                                   TextRole::kTickLabel));
    }
  }
  const Panel& last = layout.panels.back();
  for (double t : x_axis.ticks) {
    layout.texts.push_back(Place(font,
                                 {FormatTick(t, x_axis.step),
                                  {last.XToPixel(t), last.plot.bottom() + tick_len + tick_gap},
                                  HAlign::kCenter,
                                  VAlign::kTop,
                                  type.tick_px,
                                  palette::kText,
                                  false},
                                 TextRole::kTickLabel));
  }
  if (!spec.x_label.empty()) {
    layout.texts.push_back(Place(font,
                                 {spec.x_label,
                                  {last.plot.x + last.plot.w / 2, H - pad},
                                  HAlign::kCenter,
                                  VAlign::kBottom,
                                  type.label_px,
                                  palette::kText,
                                  false},
                                 TextRole::kAxisLabel));
  }

  KeepLabelsApart(layout);
  return layout;
}

void DrawFigureFrame(Canvas& canvas, const FigureLayout& layout) {
  const double s = layout.density;
  const double thin = std::max(1.0, std::round(s));
  for (const Panel& panel : layout.panels) {
    const Rect& r = panel.plot;
    if (panel.band) canvas.FillRect(*panel.band, Rgb(243, 243, 243));
    for (double t : panel.x.ticks) {
      const double x = Snap(panel.XToPixel(t), thin);
      canvas.Line({x, r.y}, {x, r.bottom()}, thin, palette::kGrid);
      canvas.Line({x, r.bottom()}, {x, r.bottom() + 5 * s}, thin, palette::kFrame);
    }
    for (double t : panel.y.ticks) {
      const double y = Snap(panel.YToPixel(t), thin);
      canvas.Line({r.x, y}, {r.right(), y}, thin, palette::kGrid);
      canvas.Line({r.x - 5 * s, y}, {r.x, y}, thin, palette::kFrame);
    }
    const double x0 = Snap(r.x, thin), x1 = Snap(r.right(), thin);
    const double y0 = Snap(r.y, thin), y1 = Snap(r.bottom(), thin);
    canvas.Polyline({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}}, thin, palette::kFrame);
  }
  for (const PlacedText& t : layout.texts) canvas.Text(t.item);
  for (const PlacedLegendEntry& l : layout.legend) {
    const LegendEntry& e = l.entry;
    const double mid = std::round(l.swatch.y + l.swatch.h / 2) + 0.5;
    if (e.line) {
      canvas.Line({l.swatch.x, mid}, {l.swatch.right(), mid}, e.line_width_px * s, e.color,
                  {e.dash.on_px * s, e.dash.off_px * s});
    }
    if (e.marker) {
      canvas.Marker({l.swatch.x + l.swatch.w / 2, mid}, *e.marker, 10 * s, e.color, e.marker_filled,
                    1.5 * s);
    }
  }
}

}  // namespace subfdc::render
