// Studies and their evaluations. An evaluation is appended in the transaction
// that moves the study's counter and best, so a restart resumes from a
// consistent prefix of evaluations.
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "store_impl.hpp"

namespace floatarm::server::store {
namespace {

bool same_number(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

// Doubles go through PostgreSQL exactly; non-finite ones come back as NaN.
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
// The study's row stays locked to the end of the transaction: a study's
// evaluations are written one transaction at a time, and a claim waits.
std::optional<std::uint64_t> held_study_evaluations(pg::Connection& connection,
                                                    std::int64_t study_id, const Claim& claim) {
  const pg::Result study = connection.exec(
      "SELECT evaluations, state = 'running' AND worker = $2 AND attempts = $3::int "
      "FROM studies WHERE id = $1 FOR NO KEY UPDATE",
      pg::Params().add(study_id).add(claim.worker).add(claim.attempt));
  if (study.rows() == 0) {
    throw std::logic_error("study evaluations: no study " + std::to_string(study_id));
  }
  if (!study.boolean(0, 1)) return std::nullopt;
  return study.uint64(0, 0);
}

}  // namespace

Admission PostgresStore::admit_study(const std::string& spec_json, std::uint64_t maxeval,
                                     std::uint64_t queue_limit,
                                     const std::optional<IdempotencyKey>& key) {
  return admit(*impl_, 1, queue_limit, key, [&](pg::Connection& connection) {
    const pg::Result inserted = connection.exec(
        "INSERT INTO studies (spec_json, created_ms, maxeval) "
        "VALUES ($1, " FLOATARM_PG_NOW_MS ", $2::bigint) RETURNING id",
        pg::Params().add(spec_json).add(sql_limit(maxeval)));
    return inserted.int64(0, 0);
  });
}

std::optional<StudyRow> PostgresStore::claim_study(const std::string& worker) {
  return impl_->run([&](pg::Connection& connection) {
    return pg::first_row<StudyRow>(
        pg::claim_oldest(connection, pg::kStudiesTable, worker, impl_->options.lease_ms),
        pg::read_study);
  });
}

std::vector<EvaluationRow> PostgresStore::evaluations_after(std::int64_t study_id,
                                                            std::int64_t after,
                                                            std::uint64_t limit) {
  return impl_->run([&](pg::Connection& connection) {
    const pg::Result found = connection.exec(
        std::string("SELECT ") + pg::kEvaluationColumns +
            " FROM study_evaluations WHERE study_id = $1 AND eval_index > $2::bigint "
            "ORDER BY eval_index LIMIT $3::bigint",
        pg::Params().add(study_id).add(after < 0 ? std::int64_t{-1} : after).add(sql_limit(limit)));
    std::vector<EvaluationRow> rows;
    rows.reserve(static_cast<std::size_t>(found.rows()));
    for (int i = 0; i < found.rows(); ++i) rows.push_back(pg::read_evaluation(found, i));
    return rows;
  });
}

bool PostgresStore::append_evaluation(std::int64_t study_id, const Claim& claim,
                                      const EvaluationRow& row,
                                      std::optional<double> best_objective,
                                      const std::string& best_json) {
  return impl_->run([&](pg::Connection& connection) {
    pg::Transaction transaction(connection);
    const std::optional<std::uint64_t> held = held_study_evaluations(connection, study_id, claim);
    if (!held) return false;  // fenced out: another claim holds the study now
    const std::uint64_t count = *held;
    if (row.index < count) {
      // A repeat after a lost acknowledgement is fine; a different evaluation
      // under a stored index means the caller's count is wrong.
      const pg::Result stored = connection.exec(
          std::string("SELECT ") + pg::kEvaluationColumns +
              " FROM study_evaluations WHERE study_id = $1 AND eval_index = $2::bigint",
          pg::Params().add(study_id).add(row.index));
      if (stored.rows() == 1 && same_evaluation(pg::read_evaluation(stored, 0), row)) return true;
      throw std::logic_error("append_evaluation: study " + std::to_string(study_id) +
                             " already has a different evaluation " + std::to_string(row.index));
    }
    if (row.index != count) {
      throw std::logic_error("append_evaluation: study " + std::to_string(study_id) +
                             " expects evaluation " + std::to_string(count) + ", not " +
                             std::to_string(row.index));
    }
    // The row and the study's counter and best in one statement.
    connection.exec(
        "WITH appended AS (INSERT INTO study_evaluations (study_id, eval_index, phase, "
        "coefficients_json, objective, components_json, wall_time_s, failed, message) "
        "VALUES ($1, $2::bigint, $3::int, $4, $5::float8, $6, $7::float8, $8::boolean, $9)) "
        "UPDATE studies SET evaluations = evaluations + 1, best_objective = $10::float8, "
        "best_json = $11 WHERE id = $1",
        pg::Params()
            .add(study_id)
            .add(row.index)
            .add(row.phase)
            .add(row.coefficients_json)
            .add(row.objective)
            .add(row.components_json)
            .add(row.wall_time_s)
            .add(row.failed)
            .add(row.message)
            .add(best_objective)
            .add(best_json));
    transaction.commit();
    return true;
  });
}

bool PostgresStore::discard_evaluations_from(std::int64_t study_id, const Claim& claim,
                                             std::uint64_t index) {
  return impl_->run([&](pg::Connection& connection) {
    pg::Transaction transaction(connection);
    if (!held_study_evaluations(connection, study_id, claim)) return false;  // fenced out
    // Indices are 0..n-1 without gaps, so the count left is min(n, index).
    connection.exec(
        "WITH discarded AS (DELETE FROM study_evaluations WHERE study_id = $1 "
        "AND eval_index >= $2::bigint) "
        "UPDATE studies SET evaluations = LEAST(evaluations, $2::bigint) WHERE id = $1",
        pg::Params().add(study_id).add(index));
    transaction.commit();
    return true;
  });
}

bool PostgresStore::finish_study(std::int64_t id, const Claim& claim,
                                 const StudyOutcome& outcome) {
  if (!is_final(outcome.state)) {
    throw std::logic_error("finish_study: the outcome must be succeeded, failed or cancelled");
  }
  return impl_->run([&](pg::Connection& connection) {
    pg::Transaction transaction(connection);
    if (pg::finish_unit(connection, pg::kStudiesTable, id, claim, outcome) ==
        pg::Finished::NotHeld) {
      return false;  // nothing written
    }
    cancel_sweeps_of_studies(connection, {id});  // its evaluation grids end with it
    transaction.commit();
    return true;
  });
}

bool PostgresStore::release_study(std::int64_t id, const Claim& claim) {
  return impl_->run([&](pg::Connection& connection) {
    return pg::release_unit(connection, pg::kStudiesTable, id, claim);
  });
}

bool PostgresStore::study_cancel_requested(std::int64_t id) {
  return impl_->run([&](pg::Connection& connection) {
    return pg::cancel_requested(connection, pg::kStudiesTable, id);
  });
}

std::optional<StudyRow> PostgresStore::study(std::int64_t id) {
  return impl_->run([&](pg::Connection& connection) {
    return pg::first_row<StudyRow>(pg::read_by_id(connection, "studies", pg::kStudyColumns, id),
                                   pg::read_study);
  });
}

PageOf<StudyRow> PostgresStore::studies(std::optional<State> state, Page page) {
  return impl_->run([&](pg::Connection& connection) {
    return pg::read_page<StudyRow>(connection, "studies", pg::kStudyColumns, state, page,
                                   pg::read_study);
  });
}

CancelResult PostgresStore::cancel_study(std::int64_t id) {
  return impl_->run([&](pg::Connection& connection) {
    pg::Transaction transaction(connection);
    const CancelResult result = pg::cancel_unit(connection, pg::kStudiesTable, id);
    // Its evaluation grids stop with the request, not when its run notices
    // it: queued points at once, running ones as their holders finish.
    if (result.found && !result.conflict) cancel_sweeps_of_studies(connection, {id});
    transaction.commit();
    return result;
  });
}

}  // namespace floatarm::server::store
