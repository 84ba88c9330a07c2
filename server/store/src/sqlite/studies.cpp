// Studies and their evaluations. An evaluation is appended in the transaction
// that moves the study's counter and best, so a restart resumes from a
// consistent prefix of evaluations.
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "idempotency_keys.hpp"
#include "sqlite_store_impl.hpp"

namespace floatarm::server::store {
namespace {

bool same_number(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

// Doubles go through SQLite exactly; non-finite ones come back as NaN.
bool same_evaluation(const EvaluationRow& stored, const EvaluationRow& row) {
  const auto as_stored = [](double value) { return std::isfinite(value) ? value : std::nan(""); };
  return stored.index == row.index && stored.phase == row.phase &&
         stored.coefficients_json == row.coefficients_json &&
         same_number(stored.objective, as_stored(row.objective)) &&
         stored.components_json == row.components_json &&
         same_number(stored.wall_time_s, as_stored(row.wall_time_s)) &&
         stored.failed == row.failed && stored.message == row.message;
}

// The study's evaluation count while `claim` holds it (running under this
// worker and attempt); nothing once its lease was taken back, so a driver
// that outlived its lease cannot write beside the one that claimed it since.
std::optional<std::uint64_t> held_study_evaluations(sqlite::Connection& connection,
                                                    std::int64_t study_id, const Claim& claim) {
  auto query = connection.prepare(
      "SELECT evaluations, state = 'running' AND worker = ?2 AND attempts = ?3 "
      "FROM studies WHERE id = ?1");
  query->bind(1, study_id).bind(2, claim.worker).bind(3, claim.attempt);
  if (!query->step()) {
    throw std::logic_error("study evaluations: no study " + std::to_string(study_id));
  }
  if (query->column_int(1) == 0) return std::nullopt;
  return query->column_uint64(0);
}

}  // namespace

Admission SqliteStore::admit_study(const std::string& spec_json, std::uint64_t maxeval,
                                   std::uint64_t queue_limit,
                                   const std::optional<IdempotencyKey>& key) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  const TimeMs now = now_ms();
  Admission admission;
  if (admissible(*connection, key, 1, queue_limit, now, admission)) {
    auto insert = connection->prepare(
        "INSERT INTO studies (spec_json, created_ms, maxeval) VALUES (?1, ?2, ?3) RETURNING id");
    insert->bind(1, spec_json).bind(2, now).bind(3, maxeval);
    insert->step();
    admission.id = insert->column_int64(0);
    if (key) record_key(*connection, *key, *admission.id, now);
  }
  transaction.commit();  // refused: only the purge of expired keys, if any
  return admission;
}

std::optional<StudyRow> SqliteStore::claim_study(const std::string& worker) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  std::optional<StudyRow> claimed =
      claim_oldest<StudyRow>(*connection, kStudiesTable, worker, impl_->lease_ms, read_study);
  transaction.commit();
  return claimed;
}

std::vector<EvaluationRow> SqliteStore::evaluations_after(std::int64_t study_id, std::int64_t after,
                                                    std::uint64_t limit) {
  auto connection = impl_->pool.acquire();
  auto query = connection->prepare(std::string("SELECT ") + kEvaluationColumns +
                                   " FROM study_evaluations WHERE study_id = ?1 "
                                   "AND eval_index > ?2 ORDER BY eval_index LIMIT ?3");
  query->bind(1, study_id).bind(2, after < 0 ? std::int64_t{-1} : after);
  query->bind(3, sql_limit(Page{limit, 0}));
  std::vector<EvaluationRow> rows;
  while (query->step()) rows.push_back(read_evaluation(*query));
  return rows;
}

bool SqliteStore::append_evaluation(std::int64_t study_id, const Claim& claim,
                                    const EvaluationRow& row, std::optional<double> best_objective,
                                    const std::string& best_json) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  const std::optional<std::uint64_t> held = held_study_evaluations(*connection, study_id, claim);
  if (!held) return false;  // fenced out: another claim holds the study now
  const std::uint64_t count = *held;
  if (row.index < count) {
    // A repeat after a lost acknowledgement is fine; a different evaluation
    // under a stored index means the caller's count is wrong.
    auto query = connection->prepare(std::string("SELECT ") + kEvaluationColumns +
                                     " FROM study_evaluations WHERE study_id = ?1 "
                                     "AND eval_index = ?2");
    query->bind(1, study_id).bind(2, row.index);
    if (query->step() && same_evaluation(read_evaluation(*query), row)) return true;
    throw std::logic_error("append_evaluation: study " + std::to_string(study_id) +
                           " already has a different evaluation " + std::to_string(row.index));
  }
  if (row.index != count) {
    throw std::logic_error("append_evaluation: study " + std::to_string(study_id) + " expects " +
                           "evaluation " + std::to_string(count) + ", not " +
                           std::to_string(row.index));
  }
  {
    auto insert = connection->prepare(
        "INSERT INTO study_evaluations (study_id, eval_index, phase, coefficients_json, "
        "objective, components_json, wall_time_s, failed, message) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
    insert->bind(1, study_id)
        .bind(2, row.index)
        .bind(3, row.phase)
        .bind(4, row.coefficients_json)
        .bind(5, row.objective)
        .bind(6, row.components_json)
        .bind(7, row.wall_time_s)
        .bind(8, row.failed ? 1 : 0)
        .bind(9, row.message)
        .run();
  }
  {
    auto update = connection->prepare(
        "UPDATE studies SET evaluations = evaluations + 1, best_objective = ?2, best_json = ?3 "
        "WHERE id = ?1");
    update->bind(1, study_id).bind(2, best_objective).bind(3, best_json).run();
  }
  transaction.commit();
  return true;
}

bool SqliteStore::discard_evaluations_from(std::int64_t study_id, const Claim& claim,
                                           std::uint64_t index) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  if (!held_study_evaluations(*connection, study_id, claim)) return false;  // fenced out
  {
    auto discard = connection->prepare(
        "DELETE FROM study_evaluations WHERE study_id = ?1 AND eval_index >= ?2");
    discard->bind(1, study_id).bind(2, index).run();
  }
  {
    // Indices are 0..n-1 without gaps, so the count left is min(n, index).
    auto update =
        connection->prepare("UPDATE studies SET evaluations = MIN(evaluations, ?2) WHERE id = ?1");
    update->bind(1, study_id).bind(2, index).run();
  }
  transaction.commit();
  return true;
}

bool SqliteStore::finish_study(std::int64_t id, const Claim& claim,
                               const StudyOutcome& outcome) {
  if (!is_final(outcome.state)) {
    throw std::logic_error("finish_study: the outcome must be succeeded, failed or cancelled");
  }
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  if (finish_unit(*connection, kStudiesTable, id, claim, outcome) == Finished::NotHeld) {
    return false;
  }
  cancel_sweeps_of_stopped_studies(*connection, now_ms());  // its evaluation grids end with it
  transaction.commit();
  return true;
}

bool SqliteStore::release_study(std::int64_t id, const Claim& claim) {
  auto connection = impl_->pool.acquire();
  return release_unit(*connection, kStudiesTable, id, claim);
}

bool SqliteStore::study_cancel_requested(std::int64_t id) {
  auto connection = impl_->pool.acquire();
  return cancel_requested(*connection, kStudiesTable, id);
}

std::optional<StudyRow> SqliteStore::study(std::int64_t id) {
  auto connection = impl_->pool.acquire();
  return read_by_id<StudyRow>(*connection, "studies", kStudyColumns, id, read_study);
}

PageOf<StudyRow> SqliteStore::studies(std::optional<State> state, Page page) {
  auto connection = impl_->pool.acquire();
  return read_page<StudyRow>(*connection, "studies", kStudyColumns, state, page, read_study);
}

CancelResult SqliteStore::cancel_study(std::int64_t id) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  const CancelResult result = cancel_unit(*connection, kStudiesTable, id);
  // Its evaluation grids stop too: queued points at once, running ones at their heartbeat.
  if (result.found && !result.conflict) cancel_sweeps_of_stopped_studies(*connection, now_ms());
  transaction.commit();
  return result;
}

}  // namespace floatarm::server::store
