#pragma once
// Jobs as rows of the database (StoredJob, server/job_database.h) and back: what JobStore writes
// on every change and reads at start-up. Job::ToStored writes a row; RestoredJob reads one.

#include <cstdint>
#include <memory>

#include "server/jobs.h"

namespace subfdc::server {

/// `t` as microseconds since the epoch, as the database keeps times.
std::int64_t EpochMicros(Clock::time_point t);

/// A job as the database holds it, back in memory (restored, its final documents as stored).
/// Throws (std::exception) when the stored request no longer parses.
std::shared_ptr<Job> RestoredJob(const StoredJob& row);

}  // namespace subfdc::server
