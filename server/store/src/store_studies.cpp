// Studies and their evaluations. An evaluation is appended in the transaction
// that moves the study's counter and best, so a restart resumes from a
// consistent prefix of evaluations.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "rows.hpp"
#include "store_impl.hpp"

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

}  // namespace

std::int64_t Store::insert_study(const std::string& spec_json, std::uint64_t maxeval) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  std::int64_t id = 0;
  {
    auto insert = connection->prepare(
        "INSERT INTO studies (spec_json, created_ms, maxeval) VALUES (?1, ?2, ?3) RETURNING id");
    insert->bind(1, spec_json).bind(2, now_ms()).bind(3, maxeval);
    insert->step();
    id = insert->column_int64(0);
  }
  transaction.commit();
  return id;
}

std::optional<StudyRow> Store::claim_study(const std::string& worker) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  std::optional<StudyRow> claimed;
  {
    auto claim = connection->prepare(
        std::string("UPDATE studies SET state = 'running', attempts = attempts + 1, worker = ?1, "
                    "started_ms = ?2 "
                    "WHERE id = (SELECT id FROM studies WHERE state = 'queued' ORDER BY id "
                    "LIMIT 1) RETURNING ") +
        kStudyColumns);
    claim->bind(1, worker).bind(2, now_ms());
    if (claim->step()) claimed = read_study(*claim);
  }
  transaction.commit();
  return claimed;
}

std::vector<EvaluationRow> Store::evaluations(std::int64_t study_id) {
  return evaluations_after(study_id, -1, std::numeric_limits<std::uint64_t>::max());
}

std::vector<EvaluationRow> Store::evaluations_after(std::int64_t study_id, std::int64_t after,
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

void Store::append_evaluation(std::int64_t study_id, const EvaluationRow& row,
                              std::optional<double> best_objective, const std::string& best_json) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  std::uint64_t count = 0;
  {
    auto query = connection->prepare("SELECT evaluations FROM studies WHERE id = ?1");
    query->bind(1, study_id);
    if (!query->step()) {
      throw std::logic_error("append_evaluation: no study " + std::to_string(study_id));
    }
    count = query->column_uint64(0);
  }
  if (row.index < count) {
    // A repeat after a lost acknowledgement is fine; a different evaluation
    // under a stored index means the caller's count is wrong.
    auto query = connection->prepare(std::string("SELECT ") + kEvaluationColumns +
                                     " FROM study_evaluations WHERE study_id = ?1 "
                                     "AND eval_index = ?2");
    query->bind(1, study_id).bind(2, row.index);
    if (query->step() && same_evaluation(read_evaluation(*query), row)) return;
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
}

void Store::discard_evaluations_from(std::int64_t study_id, std::uint64_t index) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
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
}

bool Store::finish_study(std::int64_t id, const std::string& worker, const StudyOutcome& outcome) {
  if (!is_final(outcome.state)) {
    throw std::logic_error("finish_study: the outcome must be succeeded, failed or cancelled");
  }
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  {
    auto finish = connection->prepare(
        "UPDATE studies SET state = ?3, finished_ms = ?4, result_json = ?5, error = ?6, "
        "error_field = ?7 WHERE id = ?1 AND state = 'running' AND worker = ?2");
    finish->bind(1, id)
        .bind(2, worker)
        .bind(3, to_string(outcome.state))
        .bind(4, now_ms())
        .bind(5, outcome.result_json)
        .bind(6, outcome.error)
        .bind(7, outcome.error_field)
        .run();
  }
  if (connection->changes() == 0) return false;
  transaction.commit();
  return true;
}

bool Store::release_study(std::int64_t id, const std::string& worker) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  {
    // A stop is not a failure: the attempt is given back. A study whose
    // cancel was requested ends cancelled instead of waiting for a restart.
    auto release = connection->prepare(
        "UPDATE studies SET "
        "state = CASE WHEN cancel_requested THEN 'cancelled' ELSE 'queued' END, "
        "attempts = CASE WHEN cancel_requested THEN attempts ELSE MAX(attempts - 1, 0) END, "
        "worker = CASE WHEN cancel_requested THEN worker ELSE '' END, "
        "started_ms = CASE WHEN cancel_requested THEN started_ms ELSE 0 END, "
        "finished_ms = CASE WHEN cancel_requested THEN ?3 ELSE 0 END "
        "WHERE id = ?1 AND state = 'running' AND worker = ?2");
    release->bind(1, id).bind(2, worker).bind(3, now_ms()).run();
  }
  if (connection->changes() == 0) return false;
  transaction.commit();
  return true;
}

bool Store::study_cancel_requested(std::int64_t id) {
  auto connection = impl_->pool.acquire();
  auto query = connection->prepare("SELECT cancel_requested FROM studies WHERE id = ?1");
  query->bind(1, id);
  return query->step() && query->column_int(0) != 0;
}

std::optional<StudyRow> Store::study(std::int64_t id) {
  auto connection = impl_->pool.acquire();
  auto query =
      connection->prepare(std::string("SELECT ") + kStudyColumns + " FROM studies WHERE id = ?1");
  query->bind(1, id);
  if (!query->step()) return std::nullopt;
  return read_study(*query);
}

PageOf<StudyRow> Store::studies(std::optional<State> state, Page page) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction snapshot(*connection, sqlite::Transaction::Mode::Deferred);
  PageOf<StudyRow> result;
  const std::string where = state ? " WHERE state = ?1" : "";
  {
    auto query = connection->prepare(std::string("SELECT ") + kStudyColumns + " FROM studies" +
                                     where + " ORDER BY id DESC LIMIT ?2 OFFSET ?3");
    if (state) query->bind(1, to_string(*state));
    query->bind(2, sql_limit(page)).bind(3, sql_offset(page));
    while (query->step()) result.items.push_back(read_study(*query));
  }
  {
    auto count = connection->prepare("SELECT COUNT(*) FROM studies" + where);
    if (state) count->bind(1, to_string(*state));
    count->step();
    result.total = count->column_uint64(0);
  }
  snapshot.commit();
  return result;
}

CancelResult Store::cancel_study(std::int64_t id) {
  auto connection = impl_->pool.acquire();
  return cancel_unit(*connection, "studies", id);
}

}  // namespace floatarm::server::store
