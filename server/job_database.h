#pragma once
// The durable record of the jobs a server accepted: one SQLite database in WAL mode under the
// data directory (<data-dir>/jobs.sqlite3), one row per job, written before the server answers
// or reports a state. Rendered plots are files beside it (<data-dir>/artifacts/<id>/<name>.png),
// written to a temporary name, flushed and renamed, so a crash leaves the old file or the new
// one, never half of one. A lock on <data-dir>/lock keeps a second server off the same folder.
//
// What is stored is what the API serves from a finished job: the request as it was posted, the
// state and its times, the error, and the result documents (a run's summary, record, detection
// and block lines; a campaign's summary and records as JSON and CSV). Sample series and plots
// not rendered before a restart are regenerated from the request on demand (runs are
// deterministic, bit for bit) and checked against the stored documents first (server/
// restored_results.h).

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

struct sqlite3;

namespace subfdc::server {

/// One job as stored. Times are microseconds since the Unix epoch (exact round trip).
struct StoredJob {
  std::int64_t seq = 0;  ///< Insertion order (SQLite rowid).
  std::string id;
  std::string kind;   ///< "run" or "campaign".
  std::string state;  ///< queued, running, succeeded, failed, cancelled.
  std::int64_t created_us = 0;
  std::optional<std::int64_t> started_us, finished_us;
  std::string error;
  std::string request;  ///< The request body as posted (JSON text).
  /// JSON object: a run's {summary, record, detection}, a campaign's {summary}; "" until final.
  std::string results;
  std::string blocks;        ///< A run's block lines, newline-terminated.
  std::string records_json;  ///< A campaign's runs as a JSON array.
  std::string records_csv;   ///< The same as CSV.
};

/// Thrown when the database cannot be opened, read or written; the message names the file and
/// SQLite's reason.
class StorageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class JobDatabase {
 public:
  /// Creates `dir` if needed, takes its lock (StorageError if another process holds it), opens or
  /// creates the database and checks its schema version. A write waits up to `busy_timeout_ms`
  /// for a lock held by another connection (a backup tool, say) before it fails.
  explicit JobDatabase(const std::filesystem::path& dir, int busy_timeout_ms = 5000);
  ~JobDatabase();
  JobDatabase(const JobDatabase&) = delete;
  JobDatabase& operator=(const JobDatabase&) = delete;

  /// Every stored job, oldest first.
  std::vector<StoredJob> LoadAll();
  /// Inserts a new job (its seq is assigned) or replaces the stored row of the same id.
  void Save(StoredJob& job);
  void Delete(const std::string& id);
  /// Marks every queued or running job failed with `reason`, finished at `now_us`; returns how
  /// many it marked. Called once at start, before anything runs.
  int FailUnfinished(const std::string& reason, std::int64_t now_us);

  /// Removes the artifact folders of jobs not in `ids`, the stored jobs' ids (a plot written
  /// while its job was being deleted); returns how many. Called once at start.
  int RemoveOrphanArtifacts(const std::set<std::string>& ids);

  /// <data-dir>/artifacts/<id>; the id is a safe path token (server/request_params.h).
  std::filesystem::path ArtifactDir(const std::string& id) const;
  /// Writes bytes to ArtifactDir(id)/name atomically (temporary file, fsync, rename).
  void WriteArtifact(const std::string& id, const std::string& name,
                     const std::vector<std::uint8_t>& bytes);
  /// The artifact's bytes, or nothing when it was never written.
  std::optional<std::vector<std::uint8_t>> ReadArtifact(const std::string& id,
                                                        const std::string& name) const;

  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path file() const { return dir_ / "jobs.sqlite3"; }

 private:
  void Exec(const char* sql);
  [[noreturn]] void Fail(const std::string& what) const;

  std::filesystem::path dir_;
  int lock_fd_ = -1;
  sqlite3* db_ = nullptr;
  std::mutex mutex_;  // one connection, used by every thread in turn
};

}  // namespace subfdc::server
