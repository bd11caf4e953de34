#pragma once
// The figures of render/ filled from runs and campaigns (render/ itself knows neither sim/ nor
// detect/). Used by the command-line tool and the server alike.

#include "experiment/campaign.h"
#include "experiment/run_experiment.h"
#include "render/figure_data.h"

namespace subfdc::experiment {

/// Fig. 2: both paths, with markers at the fault and at the detection.
render::TrajectoryFigureData TrajectoryFigure(const RunResult& run);
/// Figs. 5-7: T^2_sum per block for each group (blocks where a group is undefined are left out).
render::StatisticsFigureData StatisticsFigure(const RunResult& run,
                                              const DetectorSettings& detector);
/// Depth, pitch, roll, yaw and the three applied surface angles of both vehicles.
render::TimeSeriesFigureData TimeSeriesFigure(const RunResult& run);
/// Fig. 3: detection delay against fault time (runs that failed are left out).
render::SweepFigureData SweepFigure(const CampaignResult& campaign);
/// Fig. 4: detection delay against n_obsv - n_var, one series per (n_var, alpha); missed runs
/// take the paper's convention (end of run).
render::StudyFigureData StudyFigure(const CampaignResult& campaign);

}  // namespace subfdc::experiment
