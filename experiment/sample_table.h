#pragma once
// Runs as tables for files and the wire: one row per sample, or per block, with the unit in every
// column name (feet, degrees, seconds; the paper's units). SI stays inside the libraries.

#include <ostream>
#include <string>
#include <vector>

#include "experiment/run_experiment.h"

namespace subfdc::experiment {

/// Column names of the sample table, in order: t_s, the references, then for the basis and the
/// real vehicle (prefixes basis_ and real_) the eight measured variables as the sensors report
/// them, the true depth, position x/y, body velocities, commanded and applied surface angles.
std::vector<std::string> SampleColumns();
/// One row of numbers per sample, in the order of SampleColumns().
std::vector<double> SampleRow(const sim::Sample& sample);
/// The whole table as CSV (header line, then one line per sample; numbers with 17 significant
/// digits so that a reader recovers the doubles exactly).
void WriteSamplesCsv(std::ostream& out, const std::vector<sim::Sample>& samples);

/// Column names of the block table: index, t_start_s, t_end_s, then per group <name>_t2_sum,
/// <name>_threshold, <name>_n_var, <name>_status, and the decision and decided class.
std::vector<std::string> BlockColumns(const DetectorSettings& detector);
void WriteBlocksCsv(std::ostream& out, const std::vector<detect::BlockResult>& blocks,
                    const DetectorSettings& detector);

}  // namespace subfdc::experiment
