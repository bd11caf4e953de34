#include "cli/monitor_command.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "api/monitor_json.h"
#include "api/results_json.h"
#include "cli/csv_table.h"
#include "detect/block_detector.h"
#include "experiment/csv_text.h"
#include "experiment/sample_table.h"
#include "flags/flag_reader.h"

namespace subfdc::cli {
namespace {

// Bad flags or input: reported on stderr with exit status 2.
struct GroupSpec {
  std::string name, fault_class;
  std::vector<std::string> columns;
};

struct Options {
  std::string basis_path, data_path, rows_out, time_column, format = "csv";
  std::vector<GroupSpec> groups;
  std::optional<int> n_obsv, n_var;
  std::optional<double> alpha;
  bool parallel_analysis = false;
  std::optional<int> pa_matrices;
  std::optional<std::uint64_t> pa_seed;
  int first_block_start = 0;
  std::vector<std::pair<std::string, double>> std_floors;
  std::vector<std::pair<std::string, double>> resolutions;
  bool help = false;
};

// NAME=CLASS:col1,col2
GroupSpec ParseGroup(const std::string& text) {
  const auto eq = text.find('='), colon = text.find(':');
  if (eq == std::string::npos || colon == std::string::npos || colon < eq || eq == 0 ||
      colon == eq + 1 || colon + 1 == text.size()) {
    flags::Reject("--group", text, "expected NAME=CLASS:COLUMN[,COLUMN...]");
  }
  GroupSpec g{text.substr(0, eq), text.substr(eq + 1, colon - eq - 1),
              flags::SplitOn(text.substr(colon + 1), ',')};
  for (const auto& c : g.columns) {
    if (c.empty()) flags::Reject("--group", text, "empty column name");
  }
  return g;
}

// COLUMN=VALUE; the column name may itself contain '='.
std::pair<std::string, double> ParseColumnValue(const std::string& flag, const std::string& text) {
  const auto eq = text.rfind('=');
  if (eq == std::string::npos || eq == 0) {
    flags::Reject(flag, text, "expected COLUMN=VALUE");
  }
  return {text.substr(0, eq), flags::ParseNumber<double>(flag, text.substr(eq + 1))};
}

Options ParseOptions(const std::vector<std::string>& args) {
  Options o;
  flags::FlagReader r(args);
  while (r.Next()) {
    const std::string& flag = r.flag();
    if (flag == "--help" || flag == "-h") {
      o.help = true;
    } else if (flag == "--basis") {
      o.basis_path = r.Value();
    } else if (flag == "--data") {
      o.data_path = r.Value();
    } else if (flag == "--group") {
      o.groups.push_back(ParseGroup(r.Value()));
    } else if (flag == "--n-obsv") {
      o.n_obsv = flags::ParseNumber<int>(flag, r.Value());
    } else if (flag == "--n-var") {
      o.n_var = flags::ParseNumber<int>(flag, r.Value());
    } else if (flag == "--parallel-analysis") {
      r.NoValue();
      o.parallel_analysis = true;
    } else if (flag == "--pa-matrices") {
      o.pa_matrices = flags::ParseNumber<int>(flag, r.Value());
    } else if (flag == "--pa-seed") {
      o.pa_seed = flags::ParseNumber<std::uint64_t>(flag, r.Value());
    } else if (flag == "--alpha") {
      o.alpha = flags::ParseNumber<double>(flag, r.Value());
    } else if (flag == "--time-column") {
      o.time_column = r.Value();
    } else if (flag == "--first-block-start") {
      o.first_block_start = flags::ParseNumber<int>(flag, r.Value());
    } else if (flag == "--std-floor") {
      o.std_floors.push_back(ParseColumnValue(flag, r.Value()));
    } else if (flag == "--resolution") {
      o.resolutions.push_back(ParseColumnValue(flag, r.Value()));
    } else if (flag == "--format") {
      o.format = r.Value();
      if (o.format != "csv" && o.format != "json") {
        flags::Reject(flag, o.format, "expected csv or json");
      }
    } else if (flag == "--rows-out") {
      o.rows_out = r.Value();
    } else {
      r.Unknown();
    }
  }
  if (o.help) return o;
  if (o.basis_path.empty()) throw flags::UsageError("--basis FILE is required");
  if (o.data_path.empty()) throw flags::UsageError("--data FILE is required");
  if (o.groups.empty())
    throw flags::UsageError("at least one --group NAME=CLASS:COLUMNS is required");
  if (!o.n_obsv) throw flags::UsageError("--n-obsv N is required");
  if (!o.alpha) throw flags::UsageError("--alpha A is required (the paper uses 0.05 and 0.01)");
  if (o.n_var.has_value() == o.parallel_analysis) {
    throw flags::UsageError("give exactly one of --n-var N and --parallel-analysis");
  }
  if (!o.parallel_analysis && (o.pa_matrices || o.pa_seed)) {
    throw flags::UsageError("--pa-matrices and --pa-seed need --parallel-analysis");
  }
  return o;
}

// Per-column values given by name, zero for the columns not named.
Eigen::VectorXd PerColumn(const std::string& flag,
                          const std::vector<std::pair<std::string, double>>& given,
                          const std::map<std::string, int>& index) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(index.size()));
  for (const auto& [column, value] : given) {
    const auto it = index.find(column);
    if (it == index.end()) {
      throw flags::UsageError(flag + " " + column + "=" + experiment::FormatNumber(value) +
                              ": column is not in any --group");
    }
    v(it->second) = value;
  }
  return v;
}

api::MonitorRequest Prepare(const Options& o) {
  const CsvTable basis = ReadCsvFile(o.basis_path);
  const CsvTable data = ReadCsvFile(o.data_path);
  if (basis.rows.size() != data.rows.size()) {
    throw flags::UsageError("--basis has " + std::to_string(basis.rows.size()) +
                            " rows but --data has " + std::to_string(data.rows.size()) +
                            "; rows are paired by position and must match in number");
  }
  api::MonitorRequest p;
  std::map<std::string, int> index;
  for (const GroupSpec& g : o.groups) {
    detect::VariableGroup group{g.name, g.fault_class, {}};
    for (const std::string& c : g.columns) {
      auto [it, inserted] = index.try_emplace(c, static_cast<int>(p.columns.size()));
      if (inserted) p.columns.push_back(c);
      group.columns.push_back(it->second);
    }
    p.config.groups.push_back(std::move(group));
  }
  const auto n = static_cast<Eigen::Index>(basis.rows.size());
  const auto k = static_cast<Eigen::Index>(p.columns.size());
  p.basis.resize(n, k);
  p.real.resize(n, k);
  for (Eigen::Index j = 0; j < k; ++j) {
    const int bj = basis.ColumnIndex(p.columns[j]), dj = data.ColumnIndex(p.columns[j]);
    for (Eigen::Index i = 0; i < n; ++i) {
      p.basis(i, j) = basis.rows[i][bj];
      p.real(i, j) = data.rows[i][dj];
    }
  }
  p.t_s.resize(n);
  if (o.time_column.empty()) {
    for (Eigen::Index i = 0; i < n; ++i) p.t_s(i) = static_cast<double>(i);
  } else {
    const int tj = data.ColumnIndex(o.time_column);
    for (Eigen::Index i = 0; i < n; ++i) p.t_s(i) = data.rows[i][tj];
  }
  p.config.n_obsv = *o.n_obsv;
  p.config.alpha = *o.alpha;
  p.config.first_block_start = o.first_block_start;
  if (o.parallel_analysis) {
    detect::ParallelAnalysis pa;
    if (o.pa_matrices) pa.num_matrices = *o.pa_matrices;
    if (o.pa_seed) pa.seed = *o.pa_seed;
    p.config.components = pa;
  } else {
    p.config.components = detect::FixedComponents{*o.n_var};
  }
  p.config.std_floor = PerColumn("--std-floor", o.std_floors, index);
  p.config.resolution = PerColumn("--resolution", o.resolutions, index);
  return p;
}

void WriteRowsCsv(const detect::DetectionRun& run, const api::MonitorRequest& p,
                  std::ostream& out) {
  out << "row,t_s,block";
  for (const auto& g : p.config.groups) out << ',' << g.name << "_t2";
  out << '\n';
  for (const auto& b : run.blocks) {
    for (long r = b.first_sample; r <= b.last_sample; ++r) {
      out << r << ',' << experiment::FormatNumber(p.t_s(r)) << ',' << b.index;
      for (const auto& g : b.groups) {
        out << ',';
        if (g.row_t2.size()) out << experiment::FormatNumber(g.row_t2(r - b.first_sample));
      }
      out << '\n';
    }
  }
}

}  // namespace

std::string MonitorUsage() {
  return R"(usage: subfdc monitor --basis FILE --data FILE --group NAME=CLASS:COL[,COL...] [--group ...]
                      --n-obsv N (--n-var N | --parallel-analysis [--pa-matrices M] [--pa-seed S])
                      --alpha A [--time-column NAME] [--std-floor COL=VALUE ...]
                      [--resolution COL=VALUE ...]
                      [--first-block-start ROW] [--format csv|json] [--rows-out FILE]

Runs the block T^2 detector of the paper (Eqs. 1-7, Section 2.E) on data you bring: the basis
(expected behaviour) and the new data, as CSV files with a header line. Rows are paired by
position; both files must have the same number of rows and every column named in a group.

  --basis FILE            basis vehicle's CSV
  --data FILE             real vehicle's CSV
  --group NAME=CLASS:COLS a variable group: its name, the fault class it signals, and its columns
                          by header name, e.g. vertical=stern_plane_jam:depth,pitch (repeatable;
                          any number of groups, which may share columns)
  --n-obsv N              samples per block (must exceed each group's column count)
  --n-var N               retained principal components (1 .. smallest group size), or
  --parallel-analysis     choose n_var per block and group by parallel analysis, averaging the
                          singular values of M autoscaled standard-normal matrices (--pa-matrices,
                          default )" +
         std::to_string(detect::ParallelAnalysis{}.num_matrices) +
         R"() drawn from seed S (--pa-seed, default )" +
         std::to_string(detect::ParallelAnalysis{}.seed) + R"()
  --alpha A               significance level of the threshold, in (0, 1)
  --time-column NAME      column of --data holding the sample time in seconds (strictly
                          increasing); without it t_s is the row index
  --std-floor COL=VALUE   least standard deviation used to scale COL, in its units (default 0; a
                          basis block whose column has zero spread and a zero floor is undecidable)
  --resolution COL=VALUE  measurement resolution r of COL, in its units (default 0 = the paper's
                          algorithm): each basis block's covariance becomes Sigma + diag(r^2) and
                          COL is scaled by sqrt(sd^2 + r^2), so differences well below r give a
                          small T^2 and a zero-spread column with r > 0 is decidable
  --first-block-start ROW first row (0-based) of the first block; default )" +
         std::to_string(detect::DetectorConfig{}.first_block_start) + R"(. Blocks are
                          consecutive; a trailing partial block is not evaluated.
  --format csv|json       csv (default): the blocks table on stdout, the detection on stderr;
                          json: the document POST /v1/monitor answers (samples, every block,
                          the detection) on stdout
  --rows-out FILE         also write the per-row T^2 table (row,t_s,block,<group>_t2...) as CSV

Blocks table columns (those of `subfdc run --blocks-out`, which `subfdc plot statistics` reads):
index, first_sample, last_sample (0-based rows), t_start_s, t_end_s, then per group <g>_t2_sum
(Eq. 5; empty unless ok), <g>_threshold (Eq. 6), <g>_n_var, <g>_status
(ok|zero_variance|rank_deficient|non_finite), <g>_exceeded, then decision (none|fault|undecidable)
and decided_class.
A decision picks the group with the largest margin T2_sum - threshold among those over threshold.
Exit status: 0 on success (fault or not), 2 on bad flags or input, 1 on an internal error.
)";
}

int RunMonitorCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const Options o = ParseOptions(args);
  if (o.help) {
    out << MonitorUsage();
    return 0;
  }
  const api::MonitorRequest p = Prepare(o);
  const detect::DetectionRun run = detect::DetectAll(p.basis, p.real, p.t_s, p.config);
  if (!o.rows_out.empty()) {
    std::ofstream rows(o.rows_out);
    if (!rows) throw flags::UsageError("--rows-out " + o.rows_out + ": cannot open for writing");
    WriteRowsCsv(run, p, rows);
    if (!rows.flush()) throw flags::UsageError("--rows-out " + o.rows_out + ": write failed");
  }
  if (o.format == "json") {
    out << api::MonitorResultToJson(p, run).dump(2) << '\n';
  } else {
    experiment::WriteBlocksCsv(out, run.blocks, api::GroupNames(p.config));
    if (run.detection) {
      err << "subfdc monitor: detection at t_s = " << experiment::FormatNumber(run.detection->t_s)
          << " (block " << run.detection->block_index << "): " << run.detection->fault_class
          << '\n';
    } else {
      err << "subfdc monitor: no detection in " << run.blocks.size() << " blocks\n";
    }
  }
  return 0;
}

}  // namespace subfdc::cli
