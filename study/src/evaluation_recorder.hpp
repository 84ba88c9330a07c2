#pragma once
// Private to study/: what stands between NLopt and the Objective. Every
// evaluation the optimiser asks for is answered from the store (a resumed
// study replaying its history, while the coefficients match bit for bit) or
// computed, recorded and counted; failures become the penalty; the
// constraints' g_j are computed from the components; the best successful
// feasible evaluation is kept.

#include <optional>
#include <vector>

#include "floatarm/study/constraints.hpp"
#include "floatarm/study/study.hpp"

namespace floatarm::study::detail {

class EvaluationRecorder {
 public:
  EvaluationRecorder(std::vector<Coefficient> names, Objective& objective, EvaluationStore& store,
                     StudyObserver* observer, const CancellationToken& cancel,
                     double failed_objective, const ConstraintSet& constraints);

  // The value to tell the optimiser, its g_j in last_violations(). After a
  // cancellation it returns the penalty without recording anything and
  // cancelled() turns true.
  double evaluate(const double* x, int phase);
  const std::vector<double>& last_violations() const { return last_violations_; }
  // A new run of a Pareto scan (another scalarisation): best() starts again.
  void begin_phase() { best_.reset(); }

  bool cancelled() const { return cancelled_; }
  const std::optional<EvaluationRecord>& best() const { return best_; }
  std::uint64_t evaluations() const { return evaluations_; }
  std::uint64_t failed() const { return failed_; }
  std::uint64_t replayed() const { return replayed_; }
  std::uint64_t discarded() const { return discarded_; }
  std::uint64_t infeasible() const { return infeasible_; }

 private:
  void account(const EvaluationRecord& record);
  bool replay(const std::vector<double>& x, int phase, double& value);
  void set_violations(EvaluationRecord& record) const;

  std::vector<Coefficient> names_;
  Objective& objective_;
  EvaluationStore& store_;
  StudyObserver* observer_;
  const CancellationToken& cancel_;
  double failed_objective_;
  const ConstraintSet& constraints_;
  std::vector<double> last_violations_;

  std::vector<EvaluationRecord> stored_;  // what the store held at the start
  bool replaying_ = true;
  std::uint64_t next_index_ = 0;
  bool cancelled_ = false;
  std::optional<EvaluationRecord> best_;
  std::uint64_t evaluations_ = 0;
  std::uint64_t failed_ = 0;
  std::uint64_t replayed_ = 0;
  std::uint64_t discarded_ = 0;
  std::uint64_t infeasible_ = 0;
};

}  // namespace floatarm::study::detail
