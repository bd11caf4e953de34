#include "detect/group_basis.h"

#include "detect/parallel_analysis.h"
#include "detect/resolution_regularization.h"
#include "detect/threshold.h"

namespace subfdc::detect {

std::vector<GroupContext> MakeGroupContexts(const DetectorConfig& config, int n_columns) {
  const Eigen::VectorXd floor = config.StdFloorOrZero(n_columns);
  const Eigen::VectorXd resolution = config.ResolutionOrZero(n_columns);
  const auto* pa = std::get_if<ParallelAnalysis>(&config.components);
  std::vector<GroupContext> contexts;
  for (const VariableGroup& group : config.groups) {
    GroupContext ctx;
    const int size = static_cast<int>(group.columns.size());
    ctx.std_floor = floor(group.columns);
    ctx.resolution = resolution(group.columns);
    ctx.regularized = (ctx.resolution.array() > 0.0).any();
    ctx.summary_threshold.assign(size + 1, 0.0);
    for (int n_var = 1; n_var <= size; ++n_var) {
      ctx.summary_threshold[n_var] = SummaryThreshold(n_var, config.n_obsv, config.alpha);
    }
    if (pa) {
      ctx.noise_singular_values =
          NoiseSingularValues(config.n_obsv, size, pa->num_matrices, pa->seed);
    }
    contexts.push_back(std::move(ctx));
  }
  return contexts;
}

BasisGroupModel PrepareGroupBasis(const Eigen::MatrixXd& basis, const GroupContext& ctx,
                                  const ComponentSelection& components) {
  const auto* fixed = std::get_if<FixedComponents>(&components);
  BasisGroupModel m;
  if (fixed) {
    m.n_var = fixed->n_var;
    m.threshold = ctx.summary_threshold[m.n_var];
  }
  // A group without resolution runs the paper's steps exactly (bit for bit).
  m.scaling = ctx.regularized ? ComputeRegularizedScaling(basis, ctx.std_floor, ctx.resolution)
                              : ComputeScaling(basis, ctx.std_floor);
  if (m.scaling.zero_scale) {
    m.status = GroupStatus::kZeroVariance;
    return m;
  }
  const PcaModel model =
      ctx.regularized ? DecomposeRegularizedBlock(ApplyScaling(basis, m.scaling),
                                                  ScaledResolution(ctx.resolution, m.scaling))
                      : DecomposeBlock(ApplyScaling(basis, m.scaling));
  if (!fixed) {
    m.n_var = ParallelAnalysisComponentCount(model.singular_values, ctx.noise_singular_values);
    m.threshold = ctx.summary_threshold[m.n_var];
  }
  if (m.n_var > NumericalRank(model)) {
    m.status = GroupStatus::kRankDeficient;
    return m;
  }
  m.components = SelectComponents(model, m.n_var);
  return m;
}

}  // namespace subfdc::detect
