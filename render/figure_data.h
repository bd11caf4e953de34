#pragma once

#include <optional>
#include <string>
#include <vector>

namespace subfdc::render {

// Inputs of the figures. Plain structs so that render/ depends on neither sim/ nor detect/.
// Everything is SI (metres, radians, seconds); the figures display feet and degrees like the paper.

/// Limits that RenderOptions must respect (checked; a violation throws RenderError).
inline constexpr int kMinImageSidePx = 200;
inline constexpr int kMaxImageSidePx = 8192;
inline constexpr double kMinPixelDensity = 0.5;
inline constexpr double kMaxPixelDensity = 4.0;
/// Longest series accepted per vector (about 25 h of samples at the paper's 0.125 s step).
inline constexpr std::size_t kMaxSeriesLength = 1'000'000;

/// Size of the output image. pixel_density scales text, line widths, markers and margins (2.0 for
/// a "retina" rendering of the same figure at twice the width and height).
struct RenderOptions {
  int width_px = 1200;
  int height_px = 800;
  double pixel_density = 1.0;
  /// Thin dense data to the pixel grid before drawing (render/thinning.h): polylines to the
  /// extremes of each pixel column within a quarter pixel, markers to one per occupied pixel,
  /// each drawn as a sprite of the glyph atlas (Canvas). false draws every sample where it falls
  /// and markers as triangles, as the figures did before; benchmarks compare both.
  bool thin_to_pixels = true;
};

/// A position in the vehicle's local frame: x north, y east, depth down (a right-handed NED frame).
struct Point3 {
  double x_m = 0.0;
  double y_m = 0.0;
  double depth_m = 0.0;
};

/// The paper's Fig. 2: the 3-D paths of the basis and real vehicles. The view follows MATLAB's
/// view(az, el) in an east-north-up plot frame: azimuth_deg turns about the vertical axis,
/// elevation_deg raises the eye above the horizontal plane (90 looks straight down, north up).
struct TrajectoryFigureData {
  std::vector<Point3> basis;
  std::vector<Point3> real;  // may be empty (a basis-only run)
  std::optional<Point3> fault_point;
  std::optional<Point3> detection_point;
  /// Where the reconfigured controller took over (a run with recovery), if it did.
  std::optional<Point3> switch_point;
  double azimuth_deg = -37.5;
  double elevation_deg = 30.0;
  std::string title = "Trajectory";
};

/// One T²_sum statistic (one group of measured variables) over the blocks of a run.
struct GroupSeries {
  std::string name;                   // e.g. "vertical plane (depth, pitch)"
  std::string fault_class;            // the class this group detects, e.g. "stern plane jam"
  std::vector<double> block_end_t_s;  // strictly increasing
  std::vector<double> t2_sum;         // Eq. (5), one per block
  std::vector<double> threshold;      // Eq. (6), one per block (may vary between blocks)
};

/// The paper's Figs. 5 to 7: T²_sum per block for each group, with thresholds and event times.
struct StatisticsFigureData {
  std::vector<GroupSeries> groups;
  std::optional<double> fault_time_s;
  std::optional<double> detection_time_s;
  std::string detected_class;  // empty when nothing was detected
  std::string title = "T²_{sum} statistics";
};

enum class SweepOutcome { kCorrect, kMisclassified, kMissed, kPremature };

/// One run of a sweep over the fault time. detection_delay_s is detection time minus fault time;
/// it is empty for a missed detection and negative for a premature one.
struct SweepRun {
  double fault_time_s = 0.0;
  std::optional<double> detection_delay_s;
  SweepOutcome outcome = SweepOutcome::kCorrect;
};

/// The paper's Fig. 3: detection delay against fault time for every run of a sweep.
struct SweepFigureData {
  std::vector<SweepRun> runs;
  std::string title = "Detection delay against fault time";
};

/// One (n_var, alpha) series of the parameter study.
struct StudySeries {
  std::string label;                       // e.g. "n_{var} = 2, α = 0.05"
  std::vector<double> n_obsv_minus_n_var;  // x values (increasing), named by x_label
  std::vector<double> detection_delay_s;   // one per x value
};

/// The paper's Fig. 4: detection delay against n_obsv - n_var, one series per (n_var, alpha).
/// Any other increasing abscissa and ordinate with their own labels draw the same way (the
/// operating curves of docs/robust-detection.md: delay against the log of the false-alarm
/// probability per run; a recovery sweep's depth excursion against the fault time).
struct StudyFigureData {
  std::vector<StudySeries> series;
  std::string title = "Detection delay against block length";
  std::string x_label = "n_{obsv} \u2212 n_{var}";
  std::string y_label = "detection delay (s)";
};

/// The recorded motions and surfaces of one vehicle, sampled at TimeSeriesFigureData::t_s.
struct VehicleTimeSeries {
  std::vector<double> depth_m;
  std::vector<double> pitch_rad;
  std::vector<double> roll_rad;
  std::vector<double> yaw_rad;
  std::vector<double> rudder_rad;
  std::vector<double> stern_plane_rad;
  std::vector<double> bow_plane_rad;
};

/// Stacked panels sharing the time axis: depth, pitch, roll, yaw and the three surfaces for the
/// basis and the real vehicle. `real` may be left empty (all vectors empty).
struct TimeSeriesFigureData {
  std::vector<double> t_s;  // strictly increasing
  VehicleTimeSeries basis;
  VehicleTimeSeries real;
  std::optional<double> fault_time_s;
  std::optional<double> detection_time_s;
  /// When the reconfigured controller took over (a run with recovery), if it did.
  std::optional<double> switch_time_s;
  std::string title = "Motions and control surfaces";
};

}  // namespace subfdc::render
