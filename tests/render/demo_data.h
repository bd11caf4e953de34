#pragma once

#include "render/figure_data.h"

namespace subfdc::render::demo {

// Plausible synthetic inputs for each figure, shaped like the paper's scenario: a 12-knot
// combined dive from 200 ft to 600 ft and a 120 degree starboard turn over about 550 s, a stern
// plane jam at 250 s, blocks of 17 samples at 0.125 s. They exercise the figures (and let a
// person look at them); they are not simulation results. Deterministic.

TimeSeriesFigureData TimeSeries();
TrajectoryFigureData Trajectory();
StatisticsFigureData Statistics();
SweepFigureData Sweep();
StudyFigureData Study();

}  // namespace subfdc::render::demo
