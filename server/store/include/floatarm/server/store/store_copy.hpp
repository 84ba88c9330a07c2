#pragma once
// Copying one store into another (`floatarm store copy`): typically a SQLite
// file into PostgreSQL when a study outgrows one machine, but any pair of
// backends works (PostgreSQL into SQLite, file to file, database to database).
//
// What a copy does:
// - Both stores are opened (open_store) and so migrated to the latest schema.
// - The target must hold no jobs, sweeps, studies or idempotency keys;
//   otherwise CopyRefused names it and nothing is written.
// - Every row of every table is copied with its id and every column (states,
//   times, attempts, workers, results, evaluations, trajectories, keys and
//   the process registry). PostgreSQL's id identities are moved past the
//   largest copied id, so later submissions get new ids.
// - A unit `running` in the source is copied running with its lease passed
//   (lease_expires_ms 0): the target's first expire_leases (at the start of
//   `floatarm serve` or `floatarm worker`, then every heartbeat) queues it
//   again with its attempt counted, or fails it past max attempts.
// - The source is read in one snapshot (a read transaction), table by table
//   in key order, `batch_rows` rows at a time: a store of millions of sweep
//   points is streamed, never held in memory.
// - The target is written in one transaction: all or nothing. A failure (a
//   dropped connection, a full disk, Ctrl-C) leaves it as it was. Before the
//   commit the copy checks that every table holds the rows it copied and that
//   the derived counters (queue_totals, each sweep's per-state counts) equal
//   the rows they count; a mismatch is an error and nothing is written.
//   While the copy runs, writers of the target wait (its unit tables are
//   locked); readers do not.
// Stop the servers and workers of the source first: what they write after
// the snapshot is not copied.

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace floatarm::server::store {

// The target is not empty, or is the source: nothing was written.
class CopyRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CopyProgress {
  std::string_view table;  // the table being copied
  std::uint64_t done = 0;   // rows copied so far, all tables
  std::uint64_t total = 0;  // rows to copy, all tables
};

struct CopyOptions {
  std::uint64_t batch_rows = 5000;  // rows read and inserted at a time
  // Called once at the start and after every batch, on the calling thread.
  std::function<void(const CopyProgress&)> progress;
};

struct TableCopy {
  std::string table;
  std::uint64_t rows = 0;
};

struct CopyReport {
  std::string from, to;                  // locations without passwords (Store::location())
  std::string from_backend, to_backend;  // "sqlite" or "postgresql"
  std::vector<TableCopy> tables;         // in copy order
  std::uint64_t rows = 0;                // all tables
  // Units copied `running` with their lease passed.
  std::uint64_t running_jobs = 0, running_points = 0, running_studies = 0;
  double seconds = 0.0;
};

// Copies the store at `from` into the store at `to` (locations as for
// open_store). Throws std::invalid_argument for a location open_store
// refuses, CopyRefused when the target is not empty or is the source, and
// std::runtime_error (naming the redacted location) for a failure on the way,
// after which the target is unchanged.
CopyReport copy_store(const std::string& from, const std::string& to, const CopyOptions& options = {});

}  // namespace floatarm::server::store
