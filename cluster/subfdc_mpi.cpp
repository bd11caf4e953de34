// subfdc-mpi: subfdc's campaign, calibrate and evaluate commands over the processes of an MPI
// job, with subfdc's flags, checks, outputs and exit statuses (cli::RunCampaignCommand,
// RunCalibrateCommand, RunEvaluateCommand, run through cli::RunCommand as subfdc runs them). Every
// process plans the same campaign from the same flags (planning is deterministic), runs its block
// of run indices (cluster/run_partition.h) on --threads threads, and sends its runs as bytes
// (cluster/campaign_run_codec.h) to rank 0, which merges them and writes exactly what `subfdc
// <command>` writes. A calibration goes pass by pass (experiment::CalibrationPasses): each process
// runs its block of the pass's seeds, rank 0 adds its own runs and then every other process's in
// rank order -- the seed order one process adds them in -- fits, and sends what it fitted to every
// process for the next pass (cluster/calibration_codec.h). An evaluation's seeds are split the same
// way. The only code that calls MPI.
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "cli/calibrate_command.h"
#include "cli/campaign_command.h"
#include "cli/command_status.h"
#include "cli/evaluate_command.h"
#include "cluster/calibration_codec.h"
#include "cluster/campaign_run_codec.h"
#include "cluster/run_partition.h"
#include "experiment/campaign_verdicts.h"

namespace {

using subfdc::experiment::Calibration;
using subfdc::experiment::CalibrationPass;
using subfdc::experiment::CalibrationRunData;
using subfdc::experiment::CampaignOptions;
using subfdc::experiment::CampaignResult;
using subfdc::experiment::CampaignRun;
using subfdc::experiment::Evaluation;
using subfdc::experiment::PlannedRun;

/// Every process's bytes at rank 0, in rank order (empty elsewhere). Sizes travel first
/// (MPI_Gather), then the bytes (MPI_Gatherv); MPI counts are int, so rank 0's total must stay
/// under 2 GiB (a 100,000-run campaign gathers about 10 MB).
std::vector<std::string> GatherAtRoot(const std::string& bytes, int rank, int processes) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) {
    throw std::runtime_error("this process's runs are over 2 GiB as bytes");
  }
  const int size = static_cast<int>(bytes.size());
  std::vector<int> sizes(rank == 0 ? processes : 0);
  MPI_Gather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(sizes.size());
  long long total = 0;
  for (std::size_t p = 0; p < sizes.size(); ++p) {
    if (total + sizes[p] > INT_MAX) throw std::runtime_error("the gathered runs are over 2 GiB");
    offsets[p] = static_cast<int>(total);
    total += sizes[p];
  }
  std::string all(static_cast<std::size_t>(total), '\0');
  MPI_Gatherv(bytes.data(), size, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  std::vector<std::string> parts;
  for (std::size_t p = 0; p < sizes.size(); ++p) {
    parts.push_back(
        all.substr(static_cast<std::size_t>(offsets[p]), static_cast<std::size_t>(sizes[p])));
  }
  return parts;
}

/// Waits for `request` without spinning: a blocking MPI call polls at full speed while it
/// waits, so a rank done with its block would take a core from the ranks (and threads) still
/// running on its node. Polls every millisecond instead.
void Wait(MPI_Request& request) {
  int done = 0;
  MPI_Test(&request, &done, MPI_STATUS_IGNORE);
  while (!done) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
  }
}

/// Returns once every rank has called it, without spinning (Wait).
void WaitForEveryRank() {
  MPI_Request request;
  MPI_Ibarrier(MPI_COMM_WORLD, &request);
  Wait(request);
}

/// MPI counts are int: larger byte strings travel in pieces of at most 1 GiB, after their size.
constexpr std::size_t kPieceBytes = std::size_t{1} << 30;
constexpr int kRunsTag = 1;

/// Sends `bytes` to rank 0 (ReceiveFrom there).
void SendToRoot(const std::string& bytes) {
  std::uint64_t size = bytes.size();
  MPI_Request request;
  MPI_Isend(&size, 1, MPI_UINT64_T, 0, kRunsTag, MPI_COMM_WORLD, &request);
  Wait(request);
  for (std::size_t at = 0; at < bytes.size(); at += kPieceBytes) {
    const auto piece = static_cast<int>(std::min(kPieceBytes, bytes.size() - at));
    MPI_Isend(bytes.data() + at, piece, MPI_CHAR, 0, kRunsTag, MPI_COMM_WORLD, &request);
    Wait(request);
  }
}

/// The bytes rank `source` sent with SendToRoot.
std::string ReceiveFrom(int source) {
  std::uint64_t size = 0;
  MPI_Request request;
  MPI_Irecv(&size, 1, MPI_UINT64_T, source, kRunsTag, MPI_COMM_WORLD, &request);
  Wait(request);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  for (std::size_t at = 0; at < bytes.size(); at += kPieceBytes) {
    const auto piece = static_cast<int>(std::min(kPieceBytes, bytes.size() - at));
    MPI_Irecv(bytes.data() + at, piece, MPI_CHAR, source, kRunsTag, MPI_COMM_WORLD, &request);
    Wait(request);
  }
  return bytes;
}

/// Rank 0's `bytes` in every process.
void Broadcast(std::string& bytes) {
  std::uint64_t size = bytes.size();
  MPI_Request request;
  MPI_Ibcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD, &request);
  Wait(request);
  bytes.resize(static_cast<std::size_t>(size));
  for (std::size_t at = 0; at < bytes.size(); at += kPieceBytes) {
    const auto piece = static_cast<int>(std::min(kPieceBytes, bytes.size() - at));
    MPI_Ibcast(bytes.data() + at, piece, MPI_CHAR, 0, MPI_COMM_WORLD, &request);
    Wait(request);
  }
}

/// Names the rank and the reason, then ends the whole job (exit status 1): there is no partial
/// result. The line goes out in one write: std::cerr is unbuffered, so streaming its pieces would
/// be one write each, and mpirun's own abort notice could land between them.
[[noreturn]] void FailTheJob(int rank, int processes, const std::exception& e) {
  const std::string line = "subfdc-mpi: rank " + std::to_string(rank) + " of " +
                           std::to_string(processes) + ": failed: " + e.what() +
                           "; ending the job\n";
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();  // MPI_Abort does not return.
}

/// For the tests of a failing process only: SUBFDC_MPI_TEST_FAIL=RANK:abort makes that rank die
/// (abort()), RANK:throw makes it throw, once its runs are done and before they are gathered.
void FailForTestIfAsked(int rank) {
  const char* value = std::getenv("SUBFDC_MPI_TEST_FAIL");
  if (!value) return;
  const std::string spec(value);
  const std::string me = std::to_string(rank) + ":";
  if (spec == me + "abort") std::abort();
  if (spec == me + "throw")
    throw std::runtime_error("SUBFDC_MPI_TEST_FAIL asked this rank to fail");
}

/// This process's share of the plan, gathered at rank 0: the whole result there, nullopt on the
/// other ranks. A failure anywhere ends the whole job (MPI_Abort, exit status 1) after naming
/// the rank and the reason: there is no partial result.
std::optional<CampaignResult> RunShare(const std::vector<PlannedRun>& plan,
                                       const CampaignOptions& options, int rank, int processes,
                                       std::size_t& gathered_bytes) {
  try {
    CampaignOptions share = options;
    share.only_runs = subfdc::cluster::RunsOfRank(plan.size(), processes, rank);
    if (rank != 0) share.on_progress = nullptr;  // Progress is rank 0's own share.
    std::vector<CampaignRun> runs;
    if (!share.only_runs->empty()) runs = subfdc::experiment::RunCampaign(plan, share).runs;
    if (runs.size() != share.only_runs->size()) {
      throw std::runtime_error(std::to_string(share.only_runs->size() - runs.size()) +
                               " of its runs did not finish");
    }
    FailForTestIfAsked(rank);
    WaitForEveryRank();
    const std::vector<std::string> parts =
        GatherAtRoot(subfdc::cluster::EncodeCampaignRuns(runs), rank, processes);
    if (rank != 0) return std::nullopt;
    std::vector<CampaignRun> all;
    all.reserve(plan.size());
    gathered_bytes = 0;
    for (const auto& part : parts) {
      gathered_bytes += part.size();
      for (auto& run : subfdc::cluster::DecodeCampaignRuns(part)) all.push_back(std::move(run));
    }
    CampaignResult result = subfdc::experiment::MergeCampaignShares(std::move(all), plan.size());
    if (result.runs.size() != plan.size()) {
      throw std::runtime_error("gathered " + std::to_string(result.runs.size()) + " of " +
                               std::to_string(plan.size()) + " runs");
    }
    if (options.calibration) {
      subfdc::experiment::SummarizeResidualVerdicts(*options.calibration, plan, result);
    }
    return result;
  } catch (const std::exception& e) {
    FailTheJob(rank, processes, e);
  }
}

/// What travelled between the processes of a calibration or evaluation, as rank 0 counts it.
struct Traffic {
  std::size_t gathered = 0;       ///< Bytes rank 0 received from the other processes.
  std::size_t broadcast = 0;      ///< Bytes rank 0 sent to each other process.
  std::size_t gathered_runs = 0;  ///< Runs (calibration runs, evaluation seeds) among them.
};

/// The calibration, pass by pass: each process runs its block of the pass's runs, rank 0 adds
/// its own and then the other processes' in rank order (index order) and fits, and every
/// process adopts what it fitted before the next pass. The calibration in rank 0 (and, when
/// `everywhere`, in every process), nullopt elsewhere. A failure anywhere ends the job.
std::optional<Calibration> CalibrateShares(const subfdc::sim::Scenario& scenario,
                                           const subfdc::experiment::CalibrationSettings& settings,
                                           const subfdc::experiment::CalibrationOptions& options,
                                           bool everywhere, int rank, int processes,
                                           Traffic& traffic) {
  try {
    subfdc::experiment::CalibrationPasses passes(scenario, settings);
    const std::vector<CalibrationPass> order = passes.Passes();
    std::size_t mine = 0;  // This process's runs over every pass, for the progress line.
    for (CalibrationPass pass : order) {
      mine += subfdc::cluster::RunsOfRank(passes.Runs(pass), processes, rank).size();
    }
    std::size_t done_before = 0;
    for (CalibrationPass pass : order) {
      const std::vector<std::size_t> runs =
          subfdc::cluster::RunsOfRank(passes.Runs(pass), processes, rank);
      subfdc::experiment::CalibrationOptions share = options;
      share.on_progress = nullptr;
      if (rank == 0 && options.on_progress) {
        share.on_progress = [&](std::size_t done, std::size_t) {
          options.on_progress(done_before + done, mine);
        };
      }
      if (rank == 0) {
        passes.RunShare(pass, runs, share, [&](std::size_t i, const CalibrationRunData& d) {
          passes.Add(pass, i, d);
        });
        FailForTestIfAsked(rank);
        for (int p = 1; p < processes; ++p) {
          const std::string bytes = ReceiveFrom(p);
          traffic.gathered += bytes.size();
          subfdc::cluster::ForEachCalibrationRun(bytes, [&](std::size_t i, CalibrationRunData&& d) {
            passes.Add(pass, i, d);
            ++traffic.gathered_runs;
          });
        }
        passes.Finish(pass, options.threads);
      } else {
        std::string bytes;
        passes.RunShare(pass, runs, share, [&](std::size_t i, const CalibrationRunData& d) {
          subfdc::cluster::AppendCalibrationRun(bytes, i, d);
        });
        FailForTestIfAsked(rank);
        SendToRoot(bytes);
      }
      done_before += runs.size();
      if (processes == 1 || (pass == order.back() && !everywhere)) continue;
      std::string fits =
          rank == 0 ? subfdc::cluster::EncodeCalibrationFits(passes.calibration()) : "";
      Broadcast(fits);
      if (rank == 0) {
        traffic.broadcast += fits.size();
      } else {
        Calibration fitted = passes.calibration();
        subfdc::cluster::DecodeCalibrationFits(fits, fitted);
        passes.Adopt(fitted);
      }
    }
    if (rank != 0 && !everywhere) return std::nullopt;
    return passes.calibration();
  } catch (const std::exception& e) {
    FailTheJob(rank, processes, e);
  }
}

/// The evaluation: each process evaluates its block of seeds, rank 0 merges the shares in rank
/// (seed) order. The whole evaluation in rank 0, nullopt elsewhere. A failure anywhere ends the
/// job.
std::optional<Evaluation> EvaluateShares(const Calibration& calibration,
                                         const subfdc::experiment::EvaluationSettings& settings,
                                         const subfdc::experiment::EvaluationOptions& options,
                                         int rank, int processes, Traffic& traffic) {
  try {
    subfdc::experiment::EvaluationOptions share = options;
    share.only_seeds = subfdc::cluster::RunsOfRank(
        static_cast<std::size_t>(std::max(settings.seeds, 0)), processes, rank);
    if (rank != 0) share.on_progress = nullptr;
    Evaluation mine = subfdc::experiment::Evaluate(calibration, settings, share);
    FailForTestIfAsked(rank);
    if (rank != 0) {
      SendToRoot(subfdc::cluster::EncodeEvaluationShare(mine));
      return std::nullopt;
    }
    std::vector<Evaluation> shares;
    shares.push_back(std::move(mine));
    for (int p = 1; p < processes; ++p) {
      const std::string bytes = ReceiveFrom(p);
      traffic.gathered += bytes.size();
      traffic.gathered_runs +=
          subfdc::cluster::RunsOfRank(static_cast<std::size_t>(settings.seeds), processes, p)
              .size();
      shares.push_back(subfdc::cluster::DecodeEvaluationShare(bytes));
    }
    return subfdc::experiment::MergeEvaluationShares(std::move(shares));
  } catch (const std::exception& e) {
    FailTheJob(rank, processes, e);
  }
}

int Main(const std::vector<std::string>& args, int rank, int processes) {
  std::ostream silent(nullptr);  // Only rank 0 speaks.
  std::ostream& out = rank == 0 ? std::cout : silent;
  std::ostream& err = rank == 0 ? std::cerr : silent;
  const std::string usage =
      "usage: mpirun -n N subfdc-mpi <command> [options]\n\n"
      "subfdc's Monte Carlo commands over the processes of an MPI job: the runs are split in\n"
      "contiguous blocks of run indices, each process runs its block on --threads threads, and\n"
      "rank 0 writes exactly what `subfdc <command>` writes. commands:\n"
      "  sweep        a fault-time sweep (the paper's B.1 and B.2)\n"
      "  study        a parameter study (the paper's Fig. 4)\n"
      "  noise-study  runs under measurement noise (the paper's Section 3.C)\n"
      "  calibrate    calibrates the residual detectors on no-fault runs\n"
      "  evaluate     calibrates, then judges the residual detectors and the paper's detector\n"
      "               on fresh seeds\n\n"
      "`subfdc-mpi <command> --help` describes a command's options (those of subfdc's).\n"
      "docs/cluster.md: hostfiles, Slurm.\n";
  if (args.empty()) {
    err << usage;
    return 2;
  }
  const std::string& command = args[0];
  if (command == "--help" || command == "-h" || command == "help") {
    out << usage;
    return 0;
  }
  if (command == "calibrate" || command == "evaluate") {
    subfdc::cli::RobustExecution execution;
    execution.processes = processes;
    Traffic traffic;
    execution.calibrate = [&, rank, processes](const auto& scenario, const auto& settings,
                                               const auto& options, bool everywhere) {
      return CalibrateShares(scenario, settings, options, everywhere, rank, processes, traffic);
    };
    execution.evaluate = [&, rank, processes](const auto& calibration, const auto& settings,
                                              const auto& options) {
      return EvaluateShares(calibration, settings, options, rank, processes, traffic);
    };
    // The communication volume, measured as rank 0 counts it.
    execution.detail = [&] {
      return "; gathered " + std::to_string(traffic.gathered) + " bytes from " +
             std::to_string(traffic.gathered_runs) + " runs of other processes, broadcast " +
             std::to_string(traffic.broadcast) + " bytes to each";
    };
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    return subfdc::cli::RunCommand(command, err, [&] {
      return command == "calibrate" ? subfdc::cli::RunCalibrateCommand(rest, out, err, &execution)
                                    : subfdc::cli::RunEvaluateCommand(rest, out, err, &execution);
    });
  }
  if (command != "sweep" && command != "study" && command != "noise-study") {
    err << "subfdc-mpi: unknown command \"" << command << "\"\n" << usage;
    return 2;
  }
  subfdc::cli::CampaignExecution execution;
  execution.processes = processes;
  std::size_t gathered_bytes = 0, runs = 0;
  execution.run = [&, rank, processes](const std::vector<PlannedRun>& plan,
                                       const CampaignOptions& options) {
    runs = plan.size();
    return RunShare(plan, options, rank, processes, gathered_bytes);
  };
  // The communication volume, measured: every byte rank 0 received (its own share included).
  execution.detail = [&] {
    char per_run[32];
    std::snprintf(per_run, sizeof per_run, "%.1f", static_cast<double>(gathered_bytes) / runs);
    return "; gathered " + std::to_string(gathered_bytes) + " bytes, " + per_run + " per run";
  };
  return subfdc::cli::RunCommand(command, err, [&] {
    return subfdc::cli::RunCampaignCommand(command, {args.begin() + 1, args.end()}, out, err,
                                           &execution);
  });
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  int processes = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &processes);
  const int status = Main({argv + 1, argv + argc}, rank, processes);
  MPI_Finalize();
  return status;
}
