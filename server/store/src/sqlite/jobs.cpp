// Jobs: one scenario each, with its trajectory in a table of its own so list
// and detail reads never load it. The lifecycle is lifecycle.hpp's.
#include <stdexcept>
#include <string>

#include "idempotency_keys.hpp"
#include "sqlite_store_impl.hpp"

namespace floatarm::server::store {

// Each write below shares its transaction with concurrent writers (group commit).
Admission SqliteStore::admit_job(const std::string& spec_json, std::uint64_t queue_limit,
                                 const std::optional<IdempotencyKey>& key) {
  return impl_->writes.run([&](sqlite::Connection& connection) {
    const TimeMs now = now_ms();
    Admission admission;
    // Refused, or the key's earlier use: nothing written.
    if (!admissible(connection, key, 1, queue_limit, now, admission)) return admission;
    auto insert =
        connection.prepare("INSERT INTO jobs (spec_json, created_ms) VALUES (?1, ?2) RETURNING id");
    insert->bind(1, spec_json).bind(2, now);
    insert->step();
    admission.id = insert->column_int64(0);
    if (key) record_key(connection, *key, *admission.id, now);
    return admission;
  });
}

std::optional<KeyUse> SqliteStore::key_use(const std::string& key, TimeMs ttl_ms) {
  auto connection = impl_->pool.acquire();
  return find_key(*connection, key, ttl_ms, now_ms());
}

std::optional<JobRow> SqliteStore::claim_job(const std::string& worker) {
  return impl_->writes.run([&](sqlite::Connection& connection) {
    return claim_oldest<JobRow>(connection, kJobsTable, worker, impl_->lease_ms, read_job);
  });
}

bool SqliteStore::finish_job(std::int64_t id, const Claim& claim, const JobOutcome& outcome) {
  if (outcome.state != State::Succeeded && outcome.state != State::Failed) {
    throw std::logic_error("finish_job: the outcome must be succeeded or failed");
  }
  return impl_->writes.run([&](sqlite::Connection& connection) {
    const Finished finished = finish_unit(connection, kJobsTable, id, claim, outcome,
                                          "summary_json", outcome.summary_json);
    if (finished != Finished::WithOutcome) return finished == Finished::Cancelled;
    if (!outcome.trajectory_json.empty()) {
      auto trajectory = connection.prepare(
          "INSERT OR REPLACE INTO job_trajectories (job_id, body) VALUES (?1, ?2)");
      trajectory->bind(1, id).bind(2, outcome.trajectory_json).run();
    }
    return true;
  });
}

std::optional<JobRow> SqliteStore::job(std::int64_t id) {
  auto connection = impl_->pool.acquire();
  return read_by_id<JobRow>(*connection, "jobs", kJobColumns, id, read_job);
}

PageOf<JobRow> SqliteStore::jobs(std::optional<State> state, Page page) {
  auto connection = impl_->pool.acquire();
  return read_page<JobRow>(*connection, "jobs", kJobListColumns, state, page, read_job);
}

std::optional<std::string> SqliteStore::job_trajectory(std::int64_t id) {
  auto connection = impl_->pool.acquire();
  auto query = connection->prepare("SELECT body FROM job_trajectories WHERE job_id = ?1");
  query->bind(1, id);
  if (!query->step()) return std::nullopt;
  return query->column_text(0);
}

CancelResult SqliteStore::cancel_job(std::int64_t id) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  const CancelResult result = cancel_unit(*connection, kJobsTable, id);
  transaction.commit();
  return result;
}

bool SqliteStore::release_job(std::int64_t id, const Claim& claim) {
  auto connection = impl_->pool.acquire();
  return release_unit(*connection, kJobsTable, id, claim);
}

}  // namespace floatarm::server::store
