#pragma once

#include "render/canvas.h"
#include "render/figure_data.h"
#include "render/layout.h"

namespace subfdc::render {

/// Feet per metre and degrees per radian: the figures display the paper's units.
inline constexpr double kFeetPerMetre = 1.0 / 0.3048;
inline constexpr double kDegreesPerRadian = 57.295779513082320876798;

// Each figure is a layout (pure geometry from font metrics, exposed for tests) and a draw step
// that turns the layout and the data into triangles. Inputs must have passed Validate().

/// Figs. 5-7: T²_sum (Eq. 5) per block for each group, its threshold (Eq. 6) dashed in the same
/// colour, the fault time dashed black and the detection time in green. When the statistic spans
/// far below the thresholds (sums of logs of tiny T²) the axis stops at a floor under the lowest
/// threshold, and the legend says how many blocks lie below it.
FigureLayout LayoutStatistics(const Font& font, const StatisticsFigureData& data,
                              const RenderOptions& options);
void DrawStatistics(Canvas& canvas, const FigureLayout& layout, const StatisticsFigureData& data);

/// The lowest T²_sum the statistics figure shows (see LayoutStatistics).
double StatisticsFloor(const StatisticsFigureData& data);

/// Fig. 3: detection delay against fault time; correct runs as open circles, misclassified as
/// filled triangles, premature as diamonds (below zero), missed ones as crosses in a strip above.
FigureLayout LayoutSweep(const Font& font, const SweepFigureData& data,
                         const RenderOptions& options);
void DrawSweep(Canvas& canvas, const FigureLayout& layout, const SweepFigureData& data);

/// Fig. 4: detection delay against n_obsv - n_var, one line with markers per series.
FigureLayout LayoutStudy(const Font& font, const StudyFigureData& data,
                         const RenderOptions& options);
void DrawStudy(Canvas& canvas, const FigureLayout& layout, const StudyFigureData& data);

/// Seven stacked panels sharing the time axis: depth (ft, drawn downward), pitch, roll, yaw,
/// rudder, stern plane and bow plane (degrees), basis and real vehicle.
FigureLayout LayoutTimeSeries(const Font& font, const TimeSeriesFigureData& data,
                              const RenderOptions& options);
void DrawTimeSeries(Canvas& canvas, const FigureLayout& layout, const TimeSeriesFigureData& data);

/// Fig. 2's 3-D box: ranges in feet of the east-north-up plot frame and the view projection.
struct TrajectoryLayout {
  FigureLayout frame;                  // title, legend, tick and axis labels; no 2-D panels
  AxisTicks east_ft, north_ft, up_ft;  // up = -depth
  double azimuth_deg = 0.0, elevation_deg = 0.0;
  Vec2 center;         // image pixel of the box centre
  double scale = 1.0;  // pixels per unit of the normalized box
  Rect plot_area;      // where the box is fitted

  /// Pixel of a point in the box frame (feet, up positive).
  Vec2 BoxToPixel(double east_ft, double north_ft, double up_ft) const;
  /// Pixel of a vehicle position (metres, NED).
  Vec2 ToPixel(const Point3& p) const;
};

/// Fig. 2: orthographic view (MATLAB's view(az, el)) of the box with grid lines on its three far
/// faces, tick labels on three edges, and the basis and real paths with fault and detection marks.
TrajectoryLayout LayoutTrajectory(const Font& font, const TrajectoryFigureData& data,
                                  const RenderOptions& options);
void DrawTrajectory(Canvas& canvas, const TrajectoryLayout& layout,
                    const TrajectoryFigureData& data);

}  // namespace subfdc::render
