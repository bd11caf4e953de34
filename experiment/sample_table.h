#pragma once
// Runs as tables, for files and the wire alike: one row per sample, or per block, with the unit in
// every column name (feet, degrees, seconds; the paper's units). SI stays inside the libraries.
// The command-line tool and the server write these tables with these functions, so that one run
// gives the same columns and the same bytes from both.

#include <ostream>
#include <string>
#include <vector>

#include "detect/block_result.h"
#include "sim/twin_simulation.h"

namespace subfdc::experiment {

/// Column names of the sample table, in order: t_s; the reference of each of the eight measured
/// variables (reference_depth_ft, ...); then for the basis and the real vehicle (prefixes basis_
/// and real_) the eight measured variables as the sensors report them, the true depth, position
/// x/y, body velocities u/v/w, commanded and then applied surface angles.
const std::vector<std::string>& SampleColumns();
/// One row of numbers per sample, in the order of SampleColumns().
std::vector<double> SampleRow(const sim::Sample& sample);
/// The whole table as CSV: the header line, then one line per sample, each number the shortest
/// text that reads back as the same double (experiment/csv_text.h), non-finite ones empty.
void WriteSamplesCsv(std::ostream& out, const std::vector<sim::Sample>& samples);

/// Column names of the block table: index, first_sample, last_sample (0-based rows of the data,
/// inclusive), t_start_s, t_end_s, then per group <name>_t2_sum (empty unless its status is ok),
/// <name>_threshold, <name>_n_var, <name>_status, <name>_exceeded (0 or 1), and the block's
/// decision (none|fault|undecidable) and decided_class.
std::vector<std::string> BlockColumns(const std::vector<std::string>& group_names);
/// The block table as CSV; `group_names` in the order of each block's groups.
void WriteBlocksCsv(std::ostream& out, const std::vector<detect::BlockResult>& blocks,
                    const std::vector<std::string>& group_names);

}  // namespace subfdc::experiment
