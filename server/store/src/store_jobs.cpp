// Jobs: one scenario each, with its trajectory in a table of its own so list
// and detail reads never load it.
#include <limits>
#include <stdexcept>
#include <string>

#include "rows.hpp"
#include "store_impl.hpp"

namespace floatarm::server::store {

// Each write below shares its transaction with concurrent writers (group commit).
Admission Store::admit_job(const std::string& spec_json, std::uint64_t queue_limit) {
  return impl_->writes.run([&](sqlite::Connection& connection) {
    Admission admission;
    admission.queued = count_queued_units(connection);
    if (admission.queued >= queue_limit) return admission;  // refused: nothing written
    auto insert =
        connection.prepare("INSERT INTO jobs (spec_json, created_ms) VALUES (?1, ?2) RETURNING id");
    insert->bind(1, spec_json).bind(2, now_ms());
    insert->step();
    admission.id = insert->column_int64(0);
    return admission;
  });
}

std::int64_t Store::insert_job(const std::string& spec_json) {
  return *admit_job(spec_json, std::numeric_limits<std::uint64_t>::max()).id;
}

std::optional<JobRow> Store::claim_job(const std::string& worker) {
  return impl_->writes.run([&](sqlite::Connection& connection) -> std::optional<JobRow> {
    // One statement: the row chosen is the row changed, so two workers never
    // hold the same job.
    auto claim = connection.prepare(
        std::string("UPDATE jobs SET state = 'running', attempts = attempts + 1, worker = ?1, "
                    "started_ms = ?2 "
                    "WHERE id = (SELECT id FROM jobs WHERE state = 'queued' ORDER BY id LIMIT 1) "
                    "RETURNING ") +
        kJobColumns);
    claim->bind(1, worker).bind(2, now_ms());
    if (!claim->step()) return std::nullopt;
    return read_job(*claim);
  });
}

bool Store::finish_job(std::int64_t id, const std::string& worker, const JobOutcome& outcome) {
  if (outcome.state != State::Succeeded && outcome.state != State::Failed) {
    throw std::logic_error("finish_job: the outcome must be succeeded or failed");
  }
  return impl_->writes.run([&](sqlite::Connection& connection) {
    bool cancel_requested = false;
    {
      auto held = connection.prepare(
          "SELECT cancel_requested FROM jobs WHERE id = ?1 AND state = 'running' AND worker = ?2");
      held->bind(1, id).bind(2, worker);
      if (!held->step()) return false;  // not ours any more: nothing changes
      cancel_requested = held->column_int(0) != 0;
    }
    const TimeMs now = now_ms();
    if (cancel_requested) {
      auto cancel =
          connection.prepare("UPDATE jobs SET state = 'cancelled', finished_ms = ?2 WHERE id = ?1");
      cancel->bind(1, id).bind(2, now).run();
      return true;
    }
    auto finish = connection.prepare(
        "UPDATE jobs SET state = ?2, finished_ms = ?3, error = ?4, error_field = ?5, "
        "summary_json = ?6, result_json = ?7 WHERE id = ?1");
    finish->bind(1, id)
        .bind(2, to_string(outcome.state))
        .bind(3, now)
        .bind(4, outcome.error)
        .bind(5, outcome.error_field)
        .bind(6, outcome.summary_json)
        .bind(7, outcome.result_json)
        .run();
    if (!outcome.trajectory_json.empty()) {
      auto trajectory = connection.prepare(
          "INSERT OR REPLACE INTO job_trajectories (job_id, body) VALUES (?1, ?2)");
      trajectory->bind(1, id).bind(2, outcome.trajectory_json).run();
    }
    return true;
  });
}

std::optional<JobRow> Store::job(std::int64_t id) {
  auto connection = impl_->pool.acquire();
  auto query =
      connection->prepare(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?1");
  query->bind(1, id);
  if (!query->step()) return std::nullopt;
  return read_job(*query);
}

PageOf<JobRow> Store::jobs(std::optional<State> state, Page page) {
  auto connection = impl_->pool.acquire();
  // One read transaction: the page and the total come from the same snapshot.
  sqlite::Transaction snapshot(*connection, sqlite::Transaction::Mode::Deferred);
  PageOf<JobRow> result;
  const std::string where = state ? " WHERE state = ?1" : "";
  {
    auto query = connection->prepare(std::string("SELECT ") + kJobListColumns + " FROM jobs" +
                                     where + " ORDER BY id DESC LIMIT ?2 OFFSET ?3");
    if (state) query->bind(1, to_string(*state));
    query->bind(2, sql_limit(page)).bind(3, sql_offset(page));
    while (query->step()) result.items.push_back(read_job(*query));
  }
  {
    auto count = connection->prepare("SELECT COUNT(*) FROM jobs" + where);
    if (state) count->bind(1, to_string(*state));
    count->step();
    result.total = count->column_uint64(0);
  }
  snapshot.commit();
  return result;
}

std::optional<std::string> Store::job_trajectory(std::int64_t id) {
  auto connection = impl_->pool.acquire();
  auto query = connection->prepare("SELECT body FROM job_trajectories WHERE job_id = ?1");
  query->bind(1, id);
  if (!query->step()) return std::nullopt;
  return query->column_text(0);
}

CancelResult cancel_unit(sqlite::Connection& connection, const std::string& table,
                         std::int64_t id) {
  sqlite::Transaction transaction(connection);
  CancelResult result;
  {
    auto query = connection.prepare("SELECT state FROM " + table + " WHERE id = ?1");
    query->bind(1, id);
    if (!query->step()) return result;
    result.found = true;
    result.state = read_state(*query, 0);
  }
  if (is_final(result.state)) {
    result.conflict = true;
    return result;
  }
  if (result.state == State::Queued) {
    auto cancel =
        connection.prepare("UPDATE " + table +
                           " SET state = 'cancelled', cancel_requested = 1, finished_ms = ?2 "
                           "WHERE id = ?1");
    cancel->bind(1, id).bind(2, now_ms()).run();
    result.state = State::Cancelled;
  } else {
    // Running: a job's finish_job ends it cancelled; a study polls
    // study_cancel_requested between evaluations.
    auto request =
        connection.prepare("UPDATE " + table + " SET cancel_requested = 1 WHERE id = ?1");
    request->bind(1, id).run();
  }
  transaction.commit();
  return result;
}

CancelResult Store::cancel_job(std::int64_t id) {
  auto connection = impl_->pool.acquire();
  return cancel_unit(*connection, "jobs", id);
}

}  // namespace floatarm::server::store
