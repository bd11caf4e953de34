// The durable job record (server/job_database.h) and the store on top of it: rows survive a
// reopen exactly, unfinished jobs come back failed, ids continue, the folder is locked, plot
// files are written whole, and the retention limits delete rows and say why.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "server/job_database.h"
#include "server/jobs.h"

namespace subfdc::server {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "subfdc-db-XXXXXX").string();
    path_ = mkdtemp(pattern.data());
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

StoredJob Row(const std::string& id, const std::string& state) {
  StoredJob row;
  row.id = id;
  row.kind = "run";
  row.state = state;
  row.created_us = 1765500000123456;
  row.started_us = 1765500000223456;
  row.request = R"({"scenario":{"maneuver":{"duration_s":60}}})";
  row.results = R"({"summary":null})";
  row.blocks = "{\"type\":\"block\",\"index\":0}\n{\"type\":\"block\",\"index\":1}\n";
  return row;
}

TEST(JobDatabase, KeepsEveryFieldAcrossAReopen) {
  TempDir dir;
  StoredJob a = Row("r-1", "succeeded");
  a.finished_us = 1765500001000000;
  a.error = "ünïcode and 'quotes'";
  a.records_csv = std::string("a,b\n1,2\n") + std::string(100000, 'x');
  {
    JobDatabase db(dir.path());
    db.Save(a);
    EXPECT_EQ(a.seq, 1);
    StoredJob b = Row("r-2", "queued");
    db.Save(b);
    EXPECT_EQ(b.seq, 2);
  }
  JobDatabase db(dir.path());
  const auto rows = db.LoadAll();
  ASSERT_EQ(rows.size(), 2u);
  const StoredJob& r = rows[0];
  EXPECT_EQ(r.seq, a.seq);
  EXPECT_EQ(r.id, a.id);
  EXPECT_EQ(r.state, a.state);
  EXPECT_EQ(r.created_us, a.created_us);
  EXPECT_EQ(r.started_us, a.started_us);
  EXPECT_EQ(r.finished_us, a.finished_us);
  EXPECT_EQ(r.error, a.error);
  EXPECT_EQ(r.request, a.request);
  EXPECT_EQ(r.results, a.results);
  EXPECT_EQ(r.blocks, a.blocks);
  EXPECT_EQ(r.records_csv, a.records_csv);
  EXPECT_FALSE(rows[1].finished_us.has_value());
}

TEST(JobDatabase, SavingAgainUpdatesTheRowInPlace) {
  TempDir dir;
  JobDatabase db(dir.path());
  StoredJob a = Row("r-1", "queued");
  db.Save(a);
  a.state = "succeeded";
  a.finished_us = 5;
  db.Save(a);
  const auto rows = db.LoadAll();
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].state, "succeeded");
  EXPECT_EQ(rows[0].seq, 1);
}

TEST(JobDatabase, MarksQueuedAndRunningJobsFailedOnly) {
  TempDir dir;
  JobDatabase db(dir.path());
  for (const auto& [id, state] : std::vector<std::pair<std::string, std::string>>{
           {"r-1", "queued"}, {"r-2", "running"}, {"r-3", "succeeded"}, {"r-4", "cancelled"}}) {
    StoredJob row = Row(id, state);
    db.Save(row);
  }
  EXPECT_EQ(db.FailUnfinished("interrupted by restart", 42), 2);
  const auto rows = db.LoadAll();
  EXPECT_EQ(rows[0].state, "failed");
  EXPECT_EQ(rows[0].error, "interrupted by restart");
  EXPECT_EQ(rows[0].finished_us, 42);
  EXPECT_EQ(rows[1].state, "failed");
  EXPECT_EQ(rows[2].state, "succeeded");
  EXPECT_EQ(rows[3].state, "cancelled");
  EXPECT_EQ(rows[3].error, "");
}

TEST(JobDatabase, RefusesASecondOpenOfTheSameFolder) {
  TempDir dir;
  JobDatabase db(dir.path());
  try {
    JobDatabase second(dir.path());
    FAIL() << "a second database opened the locked folder";
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another subfdc-server"), std::string::npos);
  }
}

TEST(JobDatabase, RefusesAnotherSchemaVersion) {
  TempDir dir;
  { JobDatabase db(dir.path()); }
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open((dir.path() / "jobs.sqlite3").c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "PRAGMA user_version=99", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  EXPECT_THROW(JobDatabase db(dir.path()), StorageError);
}

TEST(JobDatabase, UsesWriteAheadLogging) {
  TempDir dir;
  JobDatabase db(dir.path());
  StoredJob a = Row("r-1", "queued");
  db.Save(a);
  sqlite3* raw = nullptr;
  ASSERT_EQ(
      sqlite3_open_v2((dir.path() / "jobs.sqlite3").c_str(), &raw, SQLITE_OPEN_READONLY, nullptr),
      SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(raw, "PRAGMA journal_mode", -1, &stmt, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)), "wal");
  sqlite3_finalize(stmt);
  sqlite3_close(raw);
}

TEST(JobDatabase, WritesArtifactsWholeAndDeletesThemWithTheJob) {
  TempDir dir;
  JobDatabase db(dir.path());
  StoredJob a = Row("r-7", "succeeded");
  db.Save(a);
  const std::vector<std::uint8_t> first(300000, 1), second(200000, 2);
  EXPECT_FALSE(db.ReadArtifact("r-7", "trajectory.png").has_value());
  db.WriteArtifact("r-7", "trajectory.png", first);
  db.WriteArtifact("r-7", "trajectory.png", second);  // replaced, never mixed
  EXPECT_EQ(db.ReadArtifact("r-7", "trajectory.png"), second);
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(db.ArtifactDir("r-7"))) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "trajectory.png");  // no temporary left behind
  }
  EXPECT_EQ(files, 1u);
  db.Delete("r-7");
  EXPECT_TRUE(db.LoadAll().empty());
  EXPECT_FALSE(fs::exists(db.ArtifactDir("r-7")));
}

TEST(JobDatabase, RemovesArtifactFoldersWithoutAJob) {
  TempDir dir;
  JobDatabase db(dir.path());
  StoredJob kept = Row("r-1", "succeeded");
  db.Save(kept);
  db.WriteArtifact("r-1", "trajectory.png", {1, 2});
  db.WriteArtifact("r-2", "trajectory.png", {3});  // its row was deleted meanwhile
  EXPECT_EQ(db.RemoveOrphanArtifacts({"r-1"}), 1);
  EXPECT_TRUE(db.ReadArtifact("r-1", "trajectory.png").has_value());
  EXPECT_FALSE(fs::exists(db.ArtifactDir("r-2")));
}

TEST(JobDatabase, RejectsArtifactNamesOutsideItsFolder) {
  TempDir dir;
  JobDatabase db(dir.path());
  EXPECT_THROW(db.WriteArtifact("..", "x.png", {1}), StorageError);
  EXPECT_THROW(db.WriteArtifact("r-1", "../x.png", {1}), StorageError);
  EXPECT_THROW(db.ReadArtifact("r-1", "/etc/passwd"), StorageError);
}

// The store over a database: what one store wrote, the next one restores.
TEST(JobStoreWithDatabase, RestoresFinishedJobsAndFailsUnfinishedOnes) {
  TempDir dir;
  const auto ignore = [](const Job&, const std::string&, const std::string&) {};
  std::string done_id, waiting_id;
  nlohmann::json done_status;
  {
    JobDatabase db(dir.path());
    JobStore store({}, ignore, &db);
    EXPECT_EQ(store.Restore(), 0);
    auto done = store.AddRun(experiment::PaperRunRequest(), R"({"scenario":{}})");
    auto waiting = store.AddRun(experiment::PaperRunRequest(), "{}");
    store.Transition(*done, JobState::kRunning);
    {
      std::lock_guard<std::mutex> lock(done->mutex);
      done->block_lines = {"{\"type\":\"block\",\"index\":0}"};
    }
    store.Transition(*done, JobState::kCancelled, "cancelled");
    done_id = done->id;
    waiting_id = waiting->id;
    std::lock_guard<std::mutex> lock(done->mutex);
    done_status = done->StatusJson();
  }
  JobDatabase db(dir.path());
  JobStore store({}, ignore, &db);
  EXPECT_EQ(store.Restore(), 1);
  auto done = std::dynamic_pointer_cast<RunJob>(store.Find(done_id));
  ASSERT_NE(done, nullptr);
  {
    std::lock_guard<std::mutex> lock(done->mutex);
    EXPECT_TRUE(done->restored);
    EXPECT_EQ(done->StatusJson(), done_status);
    EXPECT_EQ(done->block_lines, std::vector<std::string>{"{\"type\":\"block\",\"index\":0}"});
  }
  auto waiting = store.Find(waiting_id);
  ASSERT_NE(waiting, nullptr);
  {
    std::lock_guard<std::mutex> lock(waiting->mutex);
    EXPECT_EQ(waiting->state, JobState::kFailed);
    EXPECT_EQ(waiting->error, "interrupted by restart");
  }
  EXPECT_EQ(store.AddRun(experiment::PaperRunRequest())->id, "r-3");  // after r-1 and r-2
}

TEST(JobStoreWithDatabase, AgeLimitRemovesOldFinishedJobsAndTheirRows) {
  TempDir dir;
  JobDatabase db(dir.path());
  std::vector<std::string> reasons;
  JobStore store(
      {64, std::size_t{1} << 30, 0.2}, [](const Job&, const std::string&, const std::string&) {},
      &db, [&](const Job&, const std::string& reason) { reasons.push_back(reason); });
  auto old_job = store.AddRun(experiment::PaperRunRequest());
  auto active = store.AddRun(experiment::PaperRunRequest());
  store.Transition(*old_job, JobState::kFailed, "boom");
  store.Transition(*active, JobState::kRunning);
  store.Enforce();
  EXPECT_NE(store.Find(old_job->id), nullptr);  // not old yet
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  store.Enforce();
  EXPECT_EQ(store.Find(old_job->id), nullptr);
  EXPECT_NE(store.Find(active->id), nullptr);  // active jobs never age out
  EXPECT_EQ(reasons, std::vector<std::string>{"age"});
  const auto rows = db.LoadAll();
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].id, active->id);
}

TEST(JobStoreWithDatabase, RefusesAJobItCannotStore) {
  TempDir dir;
  JobDatabase db(dir.path(), 50);
  JobStore store(
      {}, [](const Job&, const std::string&, const std::string&) {}, &db);
  // Another connection (a backup tool, say) holds the write lock.
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open((dir.path() / "jobs.sqlite3").c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr), SQLITE_OK);
  EXPECT_THROW(store.AddRun(experiment::PaperRunRequest()), StorageError);
  EXPECT_TRUE(store.List("run").empty());  // not accepted, so not there
  ASSERT_EQ(sqlite3_exec(other, "COMMIT", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(other);
  const auto job = store.AddRun(experiment::PaperRunRequest());
  EXPECT_EQ(db.LoadAll().size(), 1u);
  EXPECT_EQ(store.List("run").size(), 1u);
  EXPECT_EQ(store.Find(job->id), job);
}

}  // namespace
}  // namespace subfdc::server
