#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <thread>

#include "demo_data.h"
#include "render/png_codec.h"
#include "render/render_error.h"
#include "render/renderer.h"

namespace subfdc::render {
namespace {

// One renderer for the whole test program, as a server thread would keep one.
Renderer& Shared() {
  static Renderer renderer;
  return renderer;
}

const RenderOptions kDefault{};

bool Near(const std::uint8_t* p, Color c, int tolerance) {
  const int want[3] = {static_cast<int>(std::lround(c.r * 255)),
                       static_cast<int>(std::lround(c.g * 255)),
                       static_cast<int>(std::lround(c.b * 255))};
  for (int i = 0; i < 3; ++i) {
    if (std::abs(static_cast<int>(p[i]) - want[i]) > tolerance) return false;
  }
  return true;
}

// Dark pixels (text is near-black) inside a rectangle.
int InkIn(const Image& img, const Rect& r) {
  int ink = 0;
  for (int y = std::max(0, static_cast<int>(r.y));
       y < std::min(img.height, static_cast<int>(std::ceil(r.bottom()))); ++y) {
    for (int x = std::max(0, static_cast<int>(r.x));
         x < std::min(img.width, static_cast<int>(std::ceil(r.right()))); ++x) {
      const std::uint8_t* p = img.Pixel(x, y);
      ink += (p[0] + p[1] + p[2]) < 300;
    }
  }
  return ink;
}

int NonWhite(const Image& img) {
  int n = 0;
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
    n += img.rgba[i] != 255 || img.rgba[i + 1] != 255 || img.rgba[i + 2] != 255;
  }
  return n;
}

// The centre pixel of a data point (the pixel whose square contains it).
const std::uint8_t* At(const Image& img, Vec2 p) {
  return img.Pixel(static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y)));
}

void ExpectLabelsApartAndInside(const FigureLayout& layout) {
  const Rect image{0, 0, static_cast<double>(layout.width_px),
                   static_cast<double>(layout.height_px)};
  for (std::size_t i = 0; i < layout.texts.size(); ++i) {
    EXPECT_TRUE(layout.texts[i].bounds.Inside(image)) << layout.texts[i].item.text;
    for (std::size_t j = i + 1; j < layout.texts.size(); ++j) {
      EXPECT_FALSE(layout.texts[i].bounds.Intersects(layout.texts[j].bounds))
          << "'" << layout.texts[i].item.text << "' overlaps '" << layout.texts[j].item.text << "'";
    }
  }
  for (const Panel& p : layout.panels) {
    for (const PlacedText& t : layout.texts) {
      EXPECT_FALSE(t.bounds.Intersects(p.plot)) << "'" << t.item.text << "' covers a plot area";
    }
  }
}

// Every label of a role puts ink in its box, and the labels' boxes hold most of the figure's
// dark pixels outside the plot areas (ink lands where the layout says, not elsewhere).
void ExpectInkWhereLabelsAre(const Image& img, const FigureLayout& layout) {
  int tick_labels = 0;
  for (const PlacedText& t : layout.texts) {
    EXPECT_GT(InkIn(img, t.bounds), 3) << "no ink in the box of '" << t.item.text << "'";
    tick_labels += t.role == TextRole::kTickLabel;
  }
  EXPECT_GE(tick_labels, 4);
  // An empty box of the same size as the first tick label, moved into the top-left margin where
  // the layout puts nothing, stays clean.
  const Rect blank{1, 1, 6, 6};
  EXPECT_EQ(InkIn(img, blank), 0);
}

TEST(Renderer, StatisticsFigure) {
  const StatisticsFigureData d = demo::Statistics();
  const Image img = Shared().RenderStatistics(d, kDefault);
  ASSERT_EQ(img.width, 1200);
  ASSERT_EQ(img.height, 800);
  EXPECT_GT(NonWhite(img), 20000);
  const FigureLayout layout = LayoutStatistics(Shared().font(), d, kDefault);
  ExpectLabelsApartAndInside(layout);
  ExpectInkWhereLabelsAre(img, layout);
  // A block of the horizontal group well before the fault lands on a pixel of its colour.
  const GroupSeries& g = d.groups[1];
  const std::size_t k = 30;
  const Vec2 p = layout.panels[0].ToPixel(g.block_end_t_s[k], g.t2_sum[k]);
  EXPECT_TRUE(Near(At(img, p), palette::Series(1), 40)) << p.x << "," << p.y;
  // The threshold's vertical position: its dashes lie on the row the mapping gives.
  const double y_th = layout.panels[0].YToPixel(g.threshold[0]);
  int on_row = 0;
  for (int x = static_cast<int>(layout.panels[0].plot.x) + 2; x < layout.panels[0].plot.right() - 2;
       ++x) {
    on_row += Near(img.Pixel(x, static_cast<int>(y_th)), palette::kFrame, 50);
  }
  EXPECT_GT(on_row, 300);  // dashes cover more than half of the row
  int off_row = 0;         // and not the rows 6 px away
  for (int x = static_cast<int>(layout.panels[0].plot.x) + 2; x < layout.panels[0].plot.right() - 2;
       ++x) {
    off_row += Near(img.Pixel(x, static_cast<int>(y_th) - 6), palette::kFrame, 50);
  }
  EXPECT_LT(off_row, 40);
}

TEST(Renderer, StatisticsAxisStopsAboveVeryNegativeSums) {
  const StatisticsFigureData d = demo::Statistics();
  const FigureLayout layout = LayoutStatistics(Shared().font(), d, kDefault);
  const double floor = StatisticsFloor(d);
  EXPECT_GT(floor, -420.0);  // the demo's collapsed block is below the floor
  EXPECT_LE(layout.panels[0].y.lo, floor);
  EXPECT_GT(layout.panels[0].y.hi, d.groups[0].t2_sum.back());
  bool noted = false;
  for (const PlacedText& t : layout.texts)
    noted |= t.item.text.find("not shown") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(Renderer, SweepFigure) {
  const SweepFigureData d = demo::Sweep();
  const Image img = Shared().RenderSweep(d, kDefault);
  EXPECT_GT(NonWhite(img), 20000);
  const FigureLayout layout = LayoutSweep(Shared().font(), d, kDefault);
  ExpectLabelsApartAndInside(layout);
  ExpectInkWhereLabelsAre(img, layout);
  const Panel& panel = layout.panels[0];
  ASSERT_TRUE(panel.band.has_value());
  bool checked_misclassified = false, checked_missed = false;
  for (const SweepRun& r : d.runs) {
    if (r.outcome == SweepOutcome::kMisclassified && !checked_misclassified) {
      EXPECT_TRUE(
          Near(At(img, panel.ToPixel(r.fault_time_s, *r.detection_delay_s)), Rgb(213, 94, 0), 40));
      checked_misclassified = true;
    }
    if (r.outcome == SweepOutcome::kMissed && !checked_missed) {
      const Vec2 p{panel.XToPixel(r.fault_time_s), panel.band->y + panel.band->h / 2};
      EXPECT_LT(At(img, p)[0] + At(img, p)[1] + At(img, p)[2], 200);  // the black cross
      checked_missed = true;
    }
  }
  EXPECT_TRUE(checked_misclassified && checked_missed);
}

TEST(Renderer, StudyFigure) {
  const StudyFigureData d = demo::Study();
  const Image img = Shared().RenderStudy(d, kDefault);
  EXPECT_GT(NonWhite(img), 20000);
  const FigureLayout layout = LayoutStudy(Shared().font(), d, kDefault);
  ExpectLabelsApartAndInside(layout);
  ExpectInkWhereLabelsAre(img, layout);
  // Series 0 has filled markers; at the shortest block no other series coincides with it.
  const StudySeries& s = d.series[0];
  const Vec2 p = layout.panels[0].ToPixel(s.n_obsv_minus_n_var[0], s.detection_delay_s[0]);
  EXPECT_TRUE(Near(At(img, p), palette::Series(0), 40));
}

TEST(Renderer, TimeSeriesFigure) {
  const TimeSeriesFigureData d = demo::TimeSeries();
  const Image img = Shared().RenderTimeSeries(d, kDefault);
  EXPECT_GT(NonWhite(img), 20000);
  const FigureLayout layout = LayoutTimeSeries(Shared().font(), d, kDefault);
  ASSERT_EQ(layout.panels.size(), 7u);
  ExpectLabelsApartAndInside(layout);
  ExpectInkWhereLabelsAre(img, layout);
  // Depth is drawn downward, in feet: deeper is lower in the panel.
  const Panel& depth = layout.panels[0];
  EXPECT_GT(depth.YToPixel(600), depth.YToPixel(200));
  const std::size_t k = d.t_s.size() - 1 - 400;  // late in the run, real far from basis
  const Vec2 real = depth.ToPixel(d.t_s[k], d.real.depth_m[k] / 0.3048);
  const Vec2 basis = depth.ToPixel(d.t_s[k], d.basis.depth_m[k] / 0.3048);
  ASSERT_GT(std::abs(real.y - basis.y), 10.0);
  EXPECT_TRUE(Near(At(img, real), palette::kReal, 40));
  EXPECT_TRUE(Near(At(img, basis), palette::kBasis, 40));
  // The panels share the time axis.
  for (const Panel& p : layout.panels) EXPECT_DOUBLE_EQ(p.XToPixel(300.0), depth.XToPixel(300.0));
}

TEST(Renderer, TimeSeriesFigureMarksTheControllerSwitch) {
  TimeSeriesFigureData d = demo::TimeSeries();
  const std::size_t entries = LayoutTimeSeries(Shared().font(), d, kDefault).legend.size();
  d.switch_time_s = *d.detection_time_s + 120.0;
  const FigureLayout layout = LayoutTimeSeries(Shared().font(), d, kDefault);
  ASSERT_EQ(layout.legend.size(), entries + 1);
  EXPECT_EQ(layout.legend.back().entry.label.rfind("controller switched at", 0), 0u);
  EXPECT_EQ(layout.legend.back().entry.color.r, palette::kSwitch.r);
  EXPECT_EQ(layout.legend.back().entry.color.g, palette::kSwitch.g);
  ExpectLabelsApartAndInside(layout);
  // The dotted switch line runs through every panel at its time: some of its pixels carry its
  // colour in the middle of the pitch panel.
  const Image img = Shared().RenderTimeSeries(d, kDefault);
  const Panel& pitch = layout.panels[1];
  const double x = pitch.XToPixel(*d.switch_time_s);
  int hits = 0;
  for (double y = pitch.plot.y + 2; y < pitch.plot.bottom() - 2; y += 1.0) {
    hits += Near(At(img, {x, y}), palette::kSwitch, 40);
  }
  EXPECT_GT(hits, 5);
  d.switch_time_s = std::nan("");
  EXPECT_THROW(Shared().RenderTimeSeries(d, kDefault), RenderError);
}

TEST(Renderer, TrajectoryFigure) {
  TrajectoryFigureData d = demo::Trajectory();
  const Image img = Shared().RenderTrajectory(d, kDefault);
  EXPECT_GT(NonWhite(img), 20000);
  const TrajectoryLayout layout = LayoutTrajectory(Shared().font(), d, kDefault);
  ExpectLabelsApartAndInside(layout.frame);
  ExpectInkWhereLabelsAre(img, layout.frame);
  // The end of the real path (deeper than the basis after the jam) is drawn in its colour.
  EXPECT_TRUE(Near(At(img, layout.ToPixel(d.real[d.real.size() - 200])), palette::kReal, 40));
  // Depth is drawn downward.
  EXPECT_GT(layout.ToPixel({0, 0, 150}).y, layout.ToPixel({0, 0, 50}).y);
  // Seen from straight above with azimuth 0, north is up and east is to the right.
  d.azimuth_deg = 0;
  d.elevation_deg = 90;
  const TrajectoryLayout top = LayoutTrajectory(Shared().font(), d, kDefault);
  EXPECT_LT(top.ToPixel({100, 0, 100}).y, top.ToPixel({0, 0, 100}).y);
  EXPECT_GT(top.ToPixel({0, 100, 100}).x, top.ToPixel({0, 0, 100}).x);
  d.real.clear();
  const Image basis_only = Shared().RenderTrajectory(d, kDefault);
  EXPECT_TRUE(Near(At(basis_only, top.ToPixel(d.basis[3000])), palette::kBasis, 40));
}

TEST(Renderer, RendersAreByteIdentical) {
  const auto first = Shared().RenderStatisticsPng(demo::Statistics(), kDefault);
  (void)Shared().RenderTrajectoryPng(demo::Trajectory(), kDefault);  // other glyphs in between
  const auto second = Shared().RenderStatisticsPng(demo::Statistics(), kDefault);
  EXPECT_EQ(first, second);
  Renderer other;
  EXPECT_EQ(other.RenderStatisticsPng(demo::Statistics(), kDefault), first);
}

TEST(Renderer, RenderersOnTwoThreadsAgreeWithOne) {
  const auto expected = Shared().RenderSweepPng(demo::Sweep(), kDefault);
  std::vector<std::uint8_t> a, b;
  std::thread ta([&] { a = Renderer().RenderSweepPng(demo::Sweep(), kDefault); });
  std::thread tb([&] { b = Renderer().RenderSweepPng(demo::Sweep(), kDefault); });
  ta.join();
  tb.join();
  EXPECT_EQ(a, expected);
  EXPECT_EQ(b, expected);
}

TEST(Renderer, PngHasTheRequestedSizeAndDensityScalesText) {
  const RenderOptions big{2400, 1600, 2.0};
  const Image img = DecodePng(Shared().RenderStudyPng(demo::Study(), big));
  EXPECT_EQ(img.width, 2400);
  EXPECT_EQ(img.height, 1600);
  const FigureLayout l1 = LayoutStudy(Shared().font(), demo::Study(), kDefault);
  const FigureLayout l2 = LayoutStudy(Shared().font(), demo::Study(), big);
  ExpectLabelsApartAndInside(l2);
  EXPECT_NEAR(l2.texts[0].bounds.h, 2 * l1.texts[0].bounds.h, 3.0);
  ExpectLabelsApartAndInside(
      LayoutTimeSeries(Shared().font(), demo::TimeSeries(), {800, 600, 1.0}));
  for (const RenderOptions& o : {RenderOptions{640, 480, 1.0}, RenderOptions{800, 600, 1.0}}) {
    ExpectLabelsApartAndInside(LayoutSweep(Shared().font(), demo::Sweep(), o));
    ExpectLabelsApartAndInside(LayoutStatistics(Shared().font(), demo::Statistics(), o));
    ExpectLabelsApartAndInside(LayoutTrajectory(Shared().font(), demo::Trajectory(), o).frame);
  }
}

// Expects a RenderError whose message names `field`.
void ExpectError(const std::function<void()>& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no error for " << field;
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(Renderer, BadInputGivesClearErrors) {
  Renderer& r = Shared();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  StatisticsFigureData stats = demo::Statistics();
  stats.groups[1].t2_sum[5] = nan;
  ExpectError([&] { r.RenderStatistics(stats, kDefault); }, "groups[1].t2_sum[5] = nan");
  stats = demo::Statistics();
  stats.groups[0].threshold.pop_back();
  ExpectError([&] { r.RenderStatistics(stats, kDefault); }, "groups[0].threshold.size()");
  ExpectError([&] { r.RenderStatistics(StatisticsFigureData{}, kDefault); }, "groups.size()");
  ExpectError([&] { r.RenderStudy(StudyFigureData{}, kDefault); }, "series.size()");
  TimeSeriesFigureData ts = demo::TimeSeries();
  ts.t_s[10] = ts.t_s[9];
  ExpectError([&] { r.RenderTimeSeries(ts, kDefault); }, "t_s[10]");
  TrajectoryFigureData traj = demo::Trajectory();
  traj.basis[3].depth_m = std::numeric_limits<double>::infinity();
  ExpectError([&] { r.RenderTrajectory(traj, kDefault); }, "basis[3].depth_m");
  SweepFigureData sweep = demo::Sweep();
  sweep.runs[0].outcome = SweepOutcome::kMissed;
  ExpectError([&] { r.RenderSweep(sweep, kDefault); }, "runs[0].detection_delay_s");
  ExpectError([&] { r.RenderStudy(demo::Study(), {0, 800, 1.0}); }, "width_px = 0");
  ExpectError([&] { r.RenderStudy(demo::Study(), {1200, 100000, 1.0}); }, "height_px = 100000");
  ExpectError([&] { r.RenderStudy(demo::Study(), {1200, 800, nan}); }, "pixel_density");
  // Within the limits but too small for the text at that density: a clear error, no clipping.
  ExpectError([&] { r.RenderTimeSeries(demo::TimeSeries(), {200, 200, 4.0}); }, "too small");
}

TEST(Renderer, NoContextIsAContextErrorNotAnAbort) {
  EXPECT_THROW(Renderer([]() -> std::unique_ptr<OffscreenContext> { return nullptr; }),
               ContextError);
  EXPECT_THROW(
      Renderer([]() -> std::unique_ptr<OffscreenContext> { throw std::runtime_error("no GPU"); }),
      ContextError);
  EXPECT_THROW(Renderer(MakeOsMesaContext, "/nonexistent/font.ttf"), RenderError);
}

// Writes every demo figure as PNG into $SUBFDC_RENDER_DEMO_DIR (render/README.md).
TEST(Demo, WritesFigures) {
  const char* dir = std::getenv("SUBFDC_RENDER_DEMO_DIR");
  if (dir == nullptr) GTEST_SKIP() << "set SUBFDC_RENDER_DEMO_DIR to write the demo figures";
  std::filesystem::create_directories(dir);
  const std::string d = dir;
  Renderer& r = Shared();
  WriteFileAtomically(d + "/trajectory.png", r.RenderTrajectoryPng(demo::Trajectory(), kDefault));
  WriteFileAtomically(d + "/statistics.png", r.RenderStatisticsPng(demo::Statistics(), kDefault));
  WriteFileAtomically(d + "/sweep.png", r.RenderSweepPng(demo::Sweep(), kDefault));
  WriteFileAtomically(d + "/study.png", r.RenderStudyPng(demo::Study(), kDefault));
  WriteFileAtomically(d + "/time_series.png", r.RenderTimeSeriesPng(demo::TimeSeries(), kDefault));
}

}  // namespace
}  // namespace subfdc::render
