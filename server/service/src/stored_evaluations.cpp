#include "floatarm/server/service/stored_evaluations.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "floatarm/server/codec/study_documents.hpp"
#include "store_retry.hpp"

namespace floatarm::server::service {
namespace {

// A successful feasible evaluation with a lower objective than the best so
// far (the study layer's rule, evaluation_recorder.cpp).
bool improves(const study::EvaluationRecord& record,
              const std::optional<study::EvaluationRecord>& best) {
  return !record.failed && record.feasible && std::isfinite(record.objective) &&
         (!best || record.objective < best->objective);
}

}  // namespace

std::optional<study::EvaluationRecord> best_of(const std::vector<study::EvaluationRecord>& records) {
  std::optional<study::EvaluationRecord> best;
  for (const study::EvaluationRecord& r : records) {
    if (improves(r, best)) best = r;
  }
  return best;
}

StudyTakenBack::StudyTakenBack(std::int64_t study_id)
    : std::runtime_error("study " + std::to_string(study_id) +
                         ": its lease was taken back; another claim holds it now") {}

StoredEvaluations::StoredEvaluations(store::Store& store, std::int64_t study_id, store::Claim claim,
                                     std::vector<study::Coefficient> names,
                                     const study::CancellationToken& stop)
    : store_(store),
      study_id_(study_id),
      claim_(std::move(claim)),
      names_(std::move(names)),
      stop_(stop) {}

std::vector<study::EvaluationRecord> StoredEvaluations::load() {
  std::vector<study::EvaluationRecord> records;
  const std::vector<store::EvaluationRow> rows =
      until_the_store_answers(stop_, [&] { return store_.evaluations(study_id_); });
  for (const store::EvaluationRow& row : rows) {
    records.push_back(codec::evaluation_record(row));
  }
  best_ = best_of(records);
  return records;
}

void StoredEvaluations::append(const study::EvaluationRecord& record) {
  if (improves(record, best_)) best_ = record;
  std::optional<double> best_objective;
  std::string best_json;
  if (best_) {
    best_objective = best_->objective;
    best_json = codec::encode_evaluation(*best_, names_);
  }
  const store::EvaluationRow row = codec::evaluation_row(record);
  // Idempotent for an index already stored, so a retry after a lost answer is safe.
  const bool held = until_the_store_answers(stop_, [&] {
    return store_.append_evaluation(study_id_, claim_, row, best_objective, best_json);
  });
  if (!held) throw StudyTakenBack(study_id_);
}

void StoredEvaluations::discard_from(std::uint64_t index) {
  const bool held = until_the_store_answers(
      stop_, [&] { return store_.discard_evaluations_from(study_id_, claim_, index); });
  if (!held) throw StudyTakenBack(study_id_);
  load();  // the best among what is left
}

}  // namespace floatarm::server::service
