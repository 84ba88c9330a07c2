// Jobs: one scenario each, with its trajectory in a table of its own so list
// and detail reads never load it. The lifecycle is lifecycle.hpp's.
#include <stdexcept>
#include <string>

#include "store_impl.hpp"

namespace floatarm::server::store {

Admission PostgresStore::admit_job(const std::string& spec_json, std::uint64_t queue_limit,
                                   const std::optional<IdempotencyKey>& key) {
  return admit(*impl_, 1, queue_limit, key, [&](pg::Connection& connection) {
    const pg::Result inserted = connection.exec(
        "INSERT INTO jobs (spec_json, created_ms) VALUES ($1, " FLOATARM_PG_NOW_MS ") RETURNING id",
        pg::Params().add(spec_json));
    return inserted.int64(0, 0);
  });
}

std::optional<JobRow> PostgresStore::claim_job(const std::string& worker) {
  return impl_->run([&](pg::Connection& connection) {
    return pg::first_row<JobRow>(
        pg::claim_oldest(connection, pg::kJobsTable, worker, impl_->options.lease_ms), pg::read_job);
  });
}

bool PostgresStore::finish_job(std::int64_t id, const Claim& claim, const JobOutcome& outcome) {
  if (outcome.state != State::Succeeded && outcome.state != State::Failed) {
    throw std::logic_error("finish_job: the outcome must be succeeded or failed");
  }
  return impl_->run([&](pg::Connection& connection) {
    return pg::finish_unit(connection, pg::kJobsTable, id, claim, outcome, &outcome.summary_json,
                           &outcome.trajectory_json) != pg::Finished::NotHeld;
  });
}

std::optional<JobRow> PostgresStore::job(std::int64_t id) {
  return impl_->run([&](pg::Connection& connection) {
    return pg::first_row<JobRow>(pg::read_by_id(connection, "jobs", pg::kJobColumns, id),
                                 pg::read_job);
  });
}

PageOf<JobRow> PostgresStore::jobs(std::optional<State> state, Page page) {
  return impl_->run([&](pg::Connection& connection) {
    return pg::read_page<JobRow>(connection, "jobs", pg::kJobListColumns, state, page,
                                 pg::read_job);
  });
}

std::optional<std::string> PostgresStore::job_trajectory(std::int64_t id) {
  return impl_->run([&](pg::Connection& connection) -> std::optional<std::string> {
    const pg::Result found = connection.exec("SELECT body FROM job_trajectories WHERE job_id = $1",
                                             pg::Params().add(id));
    if (found.rows() == 0) return std::nullopt;
    return found.text(0, 0);
  });
}

CancelResult PostgresStore::cancel_job(std::int64_t id) {
  return impl_->run(
      [&](pg::Connection& connection) { return pg::cancel_unit(connection, pg::kJobsTable, id); });
}

bool PostgresStore::release_job(std::int64_t id, const Claim& claim) {
  return impl_->run([&](pg::Connection& connection) {
    return pg::release_unit(connection, pg::kJobsTable, id, claim);
  });
}

}  // namespace floatarm::server::store
