#include "evaluation_recorder.hpp"

#include <bit>
#include <chrono>
#include <cmath>
#include <sstream>

namespace floatarm::study::detail {
namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  }
  return true;
}

}  // namespace

EvaluationRecorder::EvaluationRecorder(std::vector<Coefficient> names, Objective& objective,
                                       EvaluationStore& store, StudyObserver* observer,
                                       const CancellationToken& cancel, double failed_objective,
                                       const ConstraintSet& constraints)
    : names_(std::move(names)),
      objective_(objective),
      store_(store),
      observer_(observer),
      cancel_(cancel),
      failed_objective_(failed_objective),
      constraints_(constraints),
      last_violations_(constraints.penalties(failed_objective)),
      stored_(store.load()) {}

// g_j from the components (a stored record's too: they round-trip exactly, and
// the thresholds are the same, so a replay gives the optimiser the same values).
void EvaluationRecorder::set_violations(EvaluationRecord& record) const {
  record.constraint_violations = record.failed ? constraints_.penalties(failed_objective_)
                                               : constraints_.violations(record.components, failed_objective_);
  record.feasible = constraints_.feasible(record.constraint_violations);
}

void EvaluationRecorder::account(const EvaluationRecord& record) {
  ++evaluations_;
  if (record.failed) ++failed_;
  const bool feasible = record.feasible;
  if (!record.failed && !feasible) ++infeasible_;
  last_violations_ = record.constraint_violations;
  // Strictly lower: on a tie the earlier evaluation stays the best.
  if (!record.failed && feasible && (!best_ || record.objective < best_->objective)) best_ = record;
  ++next_index_;
  if (observer_ != nullptr) observer_->on_evaluation(record, best_ ? &*best_ : nullptr);
}

bool EvaluationRecorder::replay(const std::vector<double>& x, int phase, double& value) {
  if (!replaying_) return false;
  if (next_index_ >= stored_.size()) {
    replaying_ = false;
    return false;
  }
  EvaluationRecord& stored = stored_[next_index_];
  if (stored.phase == phase && same_bits(stored.coefficients, x)) {
    ++replayed_;
    value = stored.objective;
    set_violations(stored);
    account(stored);
    return true;
  }
  // The optimiser asks something else than it did: the rest of the history is stale.
  discarded_ = stored_.size() - next_index_;
  store_.discard_from(next_index_);
  stored_.resize(next_index_);
  replaying_ = false;
  return false;
}

double EvaluationRecorder::evaluate(const double* x, int phase) {
  if (cancel_.cancelled()) {
    cancelled_ = true;
    last_violations_ = constraints_.penalties(failed_objective_);
    return failed_objective_;
  }
  EvaluationRecord record;
  record.coefficients.assign(x, x + names_.size());
  double value = 0.0;
  if (replay(record.coefficients, phase, value)) return value;

  record.index = next_index_;
  record.phase = phase;
  CoefficientValues values;
  for (std::size_t i = 0; i < names_.size(); ++i) values.push_back({names_[i], x[i]});
  const auto start = std::chrono::steady_clock::now();
  try {
    const ObjectiveValue v = objective_.evaluate(values, cancel_);
    record.components = v.components;
    record.objective = v.value;
    if (!std::isfinite(v.value)) {
      std::ostringstream message;
      message << "the objective is not finite (" << v.value << ")";
      record.failed = true;
      record.message = message.str();
    }
  } catch (const std::exception& e) {
    record.failed = true;
    record.message = e.what();
  } catch (...) {
    record.failed = true;
    record.message = "unknown exception";
  }
  record.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (cancel_.cancelled()) {  // interrupted: not a real evaluation, not recorded
    cancelled_ = true;
    last_violations_ = constraints_.penalties(failed_objective_);
    return failed_objective_;
  }
  if (record.failed) record.objective = failed_objective_;
  set_violations(record);
  store_.append(record);
  account(record);
  return record.objective;
}

}  // namespace floatarm::study::detail
