#pragma once
// The figures of render/ filled from runs and campaigns (render/ itself knows neither sim/ nor
// detect/). Used by the command-line tool and the server alike.

#include "experiment/campaign.h"
#include "experiment/robust_evaluation.h"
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
/// Operating curves of an evaluation: median delay of the first alarm after the fault against
/// log10 of the false-alarm probability per run, one series per method. Residual methods at the
/// nominal probabilities of their tail fits; the paper at its measured false-alarm fraction per
/// alpha (a point only where some jam was detected after its fault and the fraction is new).
render::StudyFigureData OperatingCurvesFigure(const Evaluation& evaluation);

/// What a recovery figure plots against the fault time.
enum class RecoveryQuantity { kDepthExcursion, kHeadingError };
/// A campaign and the name its series take in a figure ("" for a campaign on its own).
struct LabelledCampaign {
  std::string label;
  const CampaignResult* campaign = nullptr;
};
/// Fault-time sweeps flown with recovery: per campaign, the peak depth excursion (ft) or heading
/// error (deg) after each jam against its fault time and, when some run switched, the peak up to
/// the switch (what the detection and decision delay leave to the jam alone). Runs without a
/// fault time or recovery section are left out, and so is a campaign without any.
render::StudyFigureData RecoveryFigure(const std::vector<LabelledCampaign>& campaigns,
                                       RecoveryQuantity quantity);

}  // namespace subfdc::experiment
