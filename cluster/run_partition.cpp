#include "cluster/run_partition.h"

#include <numeric>
#include <stdexcept>
#include <string>

namespace subfdc::cluster {

std::vector<std::size_t> RunsOfRank(std::size_t runs, int processes, int rank) {
  if (processes < 1 || rank < 0 || rank >= processes) {
    throw std::invalid_argument("rank " + std::to_string(rank) + " of " +
                                std::to_string(processes) + " processes: must be in [0, " +
                                std::to_string(processes) + ")");
  }
  // runs <= experiment::kMaxCampaignRuns, so the products cannot overflow.
  const auto p = static_cast<std::size_t>(processes);
  const auto r = static_cast<std::size_t>(rank);
  std::vector<std::size_t> share(((r + 1) * runs) / p - (r * runs) / p);
  std::iota(share.begin(), share.end(), (r * runs) / p);
  return share;
}

}  // namespace subfdc::cluster
