#pragma once
// How a campaign's runs are split over the processes of a job: contiguous blocks of run indices
// in rank order, sizes differing by at most one. Blocks rather than round robin: the plans
// repeat a pattern along the index (a noise study cycles stern plane jam, rudder jam, no fault,
// and a run stops at its first detection, which comes at different times in the three cases),
// and dealing every p-th run to a process would give each process the runs of one case only
// when p is a multiple of the period. Blocks also arrive at the gathering process already in
// index order.

#include <cstddef>
#include <vector>

namespace subfdc::cluster {

/// The run indices of process `rank` among `processes` for a plan of `runs` runs:
/// [rank * runs / processes, (rank + 1) * runs / processes), ascending (empty when
/// processes > runs for some ranks). Throws std::invalid_argument unless 0 <= rank < processes.
std::vector<std::size_t> RunsOfRank(std::size_t runs, int processes, int rank);

}  // namespace subfdc::cluster
