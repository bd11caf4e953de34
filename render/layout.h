#pragma once

#include <optional>
#include <string>
#include <vector>

#include "render/canvas.h"
#include "render/figure_data.h"
#include "render/geometry.h"
#include "render/ticks.h"

namespace subfdc::render {

/// What a label is, so tests can find e.g. a tick label and check its ink.
enum class TextRole { kTitle, kAxisLabel, kTickLabel, kLegend };

/// A label with the box it occupies in the image.
struct PlacedText {
  TextItem item;
  Rect bounds;
  TextRole role = TextRole::kTickLabel;
};

/// How a legend entry's swatch looks.
struct LegendEntry {
  std::string label;
  Color color;
  bool line = true;
  double line_width_px = 2.0;  // at pixel density 1
  Dash dash;                   // at pixel density 1
  std::optional<MarkerShape> marker;
  bool marker_filled = false;
};

struct PlacedLegendEntry {
  LegendEntry entry;
  Rect swatch;
};

/// One plot area and its linear data -> pixel mapping.
struct Panel {
  Rect plot;                 // image pixels
  AxisTicks x, y;            // displayed ranges and ticks (figure units: ft, deg, s)
  bool y_down = false;       // values grow downward (depth)
  std::optional<Rect> band;  // extra strip above the plot (the sweep's missed detections)

  double XToPixel(double x) const {
    return plot.x + (x - this->x.lo) / (this->x.hi - this->x.lo) * plot.w;
  }
  double YToPixel(double y) const {
    const double f = (y - this->y.lo) / (this->y.hi - this->y.lo);
    return y_down ? plot.y + f * plot.h : plot.bottom() - f * plot.h;
  }
  Vec2 ToPixel(double x, double y) const { return {XToPixel(x), YToPixel(y)}; }
};

/// The geometry of a figure: every label and plot area in image pixels. Computed from font
/// metrics only (no GL), exposed so tests can check where data and labels land.
struct FigureLayout {
  int width_px = 0;
  int height_px = 0;
  double density = 1.0;
  bool thin = true;  // RenderOptions::thin_to_pixels
  std::vector<Panel> panels;
  std::vector<PlacedText> texts;
  std::vector<PlacedLegendEntry> legend;
};

/// Type sizes in pixels at density 1; readable at 1200x800 and scaled by pixel_density.
struct Typography {
  double title_px = 20.0;
  double label_px = 15.0;
  double tick_px = 13.0;
  double legend_px = 14.0;
  double pad_px = 8.0;
};

/// Typography at a pixel density.
Typography ScaledTypography(double density);

/// A label and its box, as Canvas::Text will draw it.
PlacedText PlaceText(const Font& font, TextItem item, TextRole role);

/// The figure's title, centred below `top` across `width_px`, added to `layout` (nothing for an
/// empty title). Returns where what follows starts: below the title and a pad, or `top`.
double PlaceFigureTitle(const Font& font, const Typography& type, const std::string& title,
                        double width_px, double top, FigureLayout& layout);

/// Describes one panel of a stack of 2-D plots sharing the x axis.
struct PanelSpec {
  double y_min = 0.0, y_max = 1.0;  // data extent, figure units
  double y_margin = 0.06;           // fraction of the span added on each side
  std::string y_label;
  bool y_down = false;
  std::string band_label;  // non-empty: reserve a labelled strip above the plot
};

struct Figure2DSpec {
  std::string title;
  std::string x_label;
  double x_min = 0.0, x_max = 1.0;  // data extent, figure units
  double x_margin = 0.02;
  std::vector<PanelSpec> panels;  // top to bottom
  std::vector<LegendEntry> legend;
};

/// Lays out a title, a legend band under it (entries in rows, so it never covers data), the
/// panels stacked with their y labels and ticks, and a shared x axis under the last panel.
/// Tick counts follow the room available; labels never overlap and stay inside the image.
FigureLayout LayoutFigure2D(const Font& font, const RenderOptions& options,
                            const Figure2DSpec& spec);

/// Labels must be whole and apart: a tick label that collides with an earlier label or leaves the
/// image is dropped (its grid line still shows the tick); any other label that does not fit throws
/// RenderError (the image is too small for the figure at that pixel density).
void KeepLabelsApart(FigureLayout& layout);

/// Places legend entries in rows across `width` from (x, y); returns the height used.
double LayoutLegend(const Font& font, const Typography& type, double density,
                    const std::vector<LegendEntry>& entries, double x, double y, double width,
                    FigureLayout& layout);

/// Draws what a layout holds: background, frames, grid lines, ticks, labels and legend swatches.
void DrawFigureFrame(Canvas& canvas, const FigureLayout& layout);

/// Colours shared by the figures (Okabe-Ito, readable by colour-blind readers).
namespace palette {
inline constexpr Color kBasis = Rgb(0, 114, 178);
inline constexpr Color kReal = Rgb(213, 94, 0);
inline constexpr Color kFault = Rgb(0, 0, 0);
inline constexpr Color kDetection = Rgb(0, 158, 115);
inline constexpr Color kSwitch = Rgb(204, 121, 167);  ///< The reconfigured controller's start.
inline constexpr Color kGrid = Rgb(225, 225, 225);
inline constexpr Color kFrame = Rgb(90, 90, 90);
inline constexpr Color kText = Rgb(20, 20, 20);
inline constexpr Color kBackground = Rgb(255, 255, 255);
/// The i-th colour of a series cycle.
Color Series(std::size_t i);
MarkerShape SeriesMarker(std::size_t i);
}  // namespace palette

}  // namespace subfdc::render
