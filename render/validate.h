#pragma once

#include "render/figure_data.h"

namespace subfdc::render {

// Each throws RenderError naming the offending field, its value and the rule it breaks:
// sizes within the documented limits, series non-empty, of equal lengths and finite, times
// strictly increasing, sweep outcomes consistent with their delays.
void Validate(const RenderOptions& options);
void Validate(const TrajectoryFigureData& data);
void Validate(const StatisticsFigureData& data);
void Validate(const SweepFigureData& data);
void Validate(const StudyFigureData& data);
void Validate(const TimeSeriesFigureData& data);

}  // namespace subfdc::render
