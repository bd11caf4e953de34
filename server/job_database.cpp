#include "server/job_database.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "server/request_params.h"

namespace subfdc::server {

namespace {

// Bumped whenever the table changes; a database of another version is refused, not guessed at.
constexpr int kSchemaVersion = 1;

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS jobs (
  seq          INTEGER PRIMARY KEY AUTOINCREMENT,
  id           TEXT NOT NULL UNIQUE,
  kind         TEXT NOT NULL,
  state        TEXT NOT NULL,
  created_us   INTEGER NOT NULL,
  started_us   INTEGER,
  finished_us  INTEGER,
  error        TEXT NOT NULL,
  request      TEXT NOT NULL,
  results      TEXT NOT NULL,
  blocks       TEXT NOT NULL,
  records_json TEXT NOT NULL,
  records_csv  TEXT NOT NULL
);
)sql";

// A prepared statement, finalized on every path out.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) stmt_ = nullptr;
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  sqlite3_stmt* get() const { return stmt_; }
  explicit operator bool() const { return stmt_ != nullptr; }

  void Text(int i, const std::string& s) {
    sqlite3_bind_text(stmt_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
  }
  void Int(int i, std::int64_t v) { sqlite3_bind_int64(stmt_, i, v); }
  void OptionalInt(int i, const std::optional<std::int64_t>& v) {
    if (v) {
      Int(i, *v);
    } else {
      sqlite3_bind_null(stmt_, i);
    }
  }
  std::string ColumnText(int i) const {
    const auto* text = sqlite3_column_text(stmt_, i);
    return text ? std::string(reinterpret_cast<const char*>(text),
                              static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)))
                : std::string();
  }
  std::optional<std::int64_t> ColumnOptionalInt(int i) const {
    if (sqlite3_column_type(stmt_, i) == SQLITE_NULL) return std::nullopt;
    return sqlite3_column_int64(stmt_, i);
  }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

void CheckSafe(const std::string& token, const char* what) {
  if (!IsSafePathToken(token)) {
    throw StorageError(std::string("unsafe ") + what + " '" + token + "' for an artifact path");
  }
}

}  // namespace

JobDatabase::JobDatabase(const std::filesystem::path& dir, int busy_timeout_ms) : dir_(dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir_ / "artifacts", ec);
  if (ec)
    throw StorageError("cannot create " + (dir_ / "artifacts").string() + ": " + ec.message());
  const std::string lock = (dir_ / "lock").string();
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (lock_fd_ < 0) throw StorageError("cannot open " + lock + ": " + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(lock_fd_);
    throw StorageError(dir_.string() + " is in use by another subfdc-server (" + lock +
                       " is locked: " + std::strerror(err) + ")");
  }
  // FULLMUTEX is not needed: mutex_ serializes every use of the one connection.
  if (sqlite3_open_v2(file().c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    ::close(lock_fd_);
    throw StorageError("cannot open " + file().string() + ": " + why);
  }
  try {
    sqlite3_busy_timeout(db_, busy_timeout_ms);
    Exec("PRAGMA journal_mode=WAL");
    // FULL: each commit is on disk (the WAL fsynced) before the server answers, so an accepted
    // job survives a power loss too, not only a killed process.
    Exec("PRAGMA synchronous=FULL");
    Statement version(db_, "PRAGMA user_version");
    if (!version || sqlite3_step(version.get()) != SQLITE_ROW) Fail("reading the schema version");
    const int found = sqlite3_column_int(version.get(), 0);
    if (found == 0) {
      Exec(kSchema);
      Exec(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str());
    } else if (found != kSchemaVersion) {
      throw StorageError(file().string() + " has schema version " + std::to_string(found) +
                         ", this server reads version " + std::to_string(kSchemaVersion));
    }
  } catch (...) {
    sqlite3_close(db_);
    ::close(lock_fd_);
    throw;
  }
}

JobDatabase::~JobDatabase() {
  sqlite3_close(db_);
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

void JobDatabase::Exec(const char* sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string why = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    throw StorageError(file().string() + ": " + why);
  }
}

void JobDatabase::Fail(const std::string& what) const {
  throw StorageError(file().string() + ": " + what + ": " + sqlite3_errmsg(db_));
}

std::vector<StoredJob> JobDatabase::LoadAll() {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement select(db_,
                   "SELECT seq, id, kind, state, created_us, started_us, finished_us, error, "
                   "request, results, blocks, records_json, records_csv FROM jobs ORDER BY seq");
  if (!select) Fail("preparing the job query");
  std::vector<StoredJob> jobs;
  int rc;
  while ((rc = sqlite3_step(select.get())) == SQLITE_ROW) {
    StoredJob j;
    j.seq = sqlite3_column_int64(select.get(), 0);
    j.id = select.ColumnText(1);
    j.kind = select.ColumnText(2);
    j.state = select.ColumnText(3);
    j.created_us = sqlite3_column_int64(select.get(), 4);
    j.started_us = select.ColumnOptionalInt(5);
    j.finished_us = select.ColumnOptionalInt(6);
    j.error = select.ColumnText(7);
    j.request = select.ColumnText(8);
    j.results = select.ColumnText(9);
    j.blocks = select.ColumnText(10);
    j.records_json = select.ColumnText(11);
    j.records_csv = select.ColumnText(12);
    jobs.push_back(std::move(j));
  }
  if (rc != SQLITE_DONE) Fail("reading the jobs");
  return jobs;
}

void JobDatabase::Save(StoredJob& job) {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement upsert(db_,
                   "INSERT INTO jobs (id, kind, state, created_us, started_us, finished_us, "
                   "error, request, results, blocks, records_json, records_csv) "
                   "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12) "
                   "ON CONFLICT(id) DO UPDATE SET state = ?3, started_us = ?5, "
                   "finished_us = ?6, error = ?7, results = ?9, blocks = ?10, "
                   "records_json = ?11, records_csv = ?12 RETURNING seq");
  if (!upsert) Fail("preparing the job update");
  upsert.Text(1, job.id);
  upsert.Text(2, job.kind);
  upsert.Text(3, job.state);
  upsert.Int(4, job.created_us);
  upsert.OptionalInt(5, job.started_us);
  upsert.OptionalInt(6, job.finished_us);
  upsert.Text(7, job.error);
  upsert.Text(8, job.request);
  upsert.Text(9, job.results);
  upsert.Text(10, job.blocks);
  upsert.Text(11, job.records_json);
  upsert.Text(12, job.records_csv);
  if (sqlite3_step(upsert.get()) != SQLITE_ROW) Fail("saving job " + job.id);
  job.seq = sqlite3_column_int64(upsert.get(), 0);
  if (sqlite3_step(upsert.get()) != SQLITE_DONE) Fail("saving job " + job.id);
}

void JobDatabase::Delete(const std::string& id) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement remove(db_, "DELETE FROM jobs WHERE id = ?1");
    if (!remove) Fail("preparing the job deletion");
    remove.Text(1, id);
    if (sqlite3_step(remove.get()) != SQLITE_DONE) Fail("deleting job " + id);
  }
  CheckSafe(id, "job id");
  std::error_code ec;
  std::filesystem::remove_all(ArtifactDir(id), ec);  // a leftover folder is harmless
}

int JobDatabase::FailUnfinished(const std::string& reason, std::int64_t now_us) {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement update(db_,
                   "UPDATE jobs SET state = 'failed', error = ?1, finished_us = ?2 "
                   "WHERE state IN ('queued', 'running')");
  if (!update) Fail("preparing the restart update");
  update.Text(1, reason);
  update.Int(2, now_us);
  if (sqlite3_step(update.get()) != SQLITE_DONE) Fail("marking interrupted jobs");
  return sqlite3_changes(db_);
}

int JobDatabase::RemoveOrphanArtifacts(const std::set<std::string>& ids) {
  int removed = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir_ / "artifacts", ec)) {
    if (ids.count(entry.path().filename().string())) continue;
    std::error_code remove_ec;
    std::filesystem::remove_all(entry.path(), remove_ec);
    if (!remove_ec) ++removed;
  }
  return removed;
}

std::filesystem::path JobDatabase::ArtifactDir(const std::string& id) const {
  return dir_ / "artifacts" / id;
}

void JobDatabase::WriteArtifact(const std::string& id, const std::string& name,
                                const std::vector<std::uint8_t>& bytes) {
  CheckSafe(id, "job id");
  CheckSafe(name, "artifact name");
  const auto folder = ArtifactDir(id);
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw StorageError("cannot create " + folder.string() + ": " + ec.message());
  const auto target = folder / name;
  const auto temporary = folder / ("." + name + ".tmp");
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw StorageError("cannot write " + temporary.string() + ": " + std::strerror(errno));
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      throw StorageError("cannot write " + temporary.string() + ": " + std::strerror(err));
    }
    written += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (!synced || ::rename(temporary.c_str(), target.c_str()) != 0) {
    throw StorageError("cannot store " + target.string() + ": " + std::strerror(errno));
  }
  // The rename itself lasts only once the folder's entry is on disk.
  const int folder_fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (folder_fd >= 0) {
    ::fsync(folder_fd);
    ::close(folder_fd);
  }
}

std::optional<std::vector<std::uint8_t>> JobDatabase::ReadArtifact(const std::string& id,
                                                                   const std::string& name) const {
  CheckSafe(id, "job id");
  CheckSafe(name, "artifact name");
  std::ifstream in(ArtifactDir(id) / name, std::ios::binary);
  if (!in) return std::nullopt;
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

}  // namespace subfdc::server
