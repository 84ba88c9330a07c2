#pragma once
// Where a study records its objective evaluations (the Optuna "storage"): an
// in-memory implementation here, SQLite in the server.
//
// Contract: run_study calls the store from its own thread only. Records are
// appended in index order (0, 1, 2, ...) and never changed afterwards; the
// only removal is discard_from, when a resumed study finds that the optimiser
// no longer asks what the stored evaluations answered (the spec or the code
// changed), which drops that stale tail. InMemoryEvaluationStore is also safe
// to read from other threads while a study writes to it.

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "floatarm/study/objective.hpp"

namespace floatarm::study {

struct EvaluationRecord {
  std::uint64_t index = 0;           // 0, 1, 2, ... over the whole study
  int phase = 0;                     // 0 = main run, 1 = polish
  std::vector<double> coefficients;  // in the study's coefficient order
  double objective = 0.0;            // the value the optimiser was told
  ObjectiveComponents components;
  double wall_time_s = 0.0;
  bool failed = false;  // threw or gave a non-finite value: objective = the penalty
  std::string message;  // why it failed
  // g_j of each constraint (constraints.hpp), in the spec's order; empty
  // without constraints.
  std::vector<double> constraint_violations;
  bool feasible = true;  // every g_j within its tolerance (ConstraintSet::feasible)
};

class EvaluationStore {
 public:
  virtual ~EvaluationStore() = default;
  virtual std::vector<EvaluationRecord> load() = 0;  // every record, index order
  virtual void append(const EvaluationRecord& record) = 0;
  virtual void discard_from(std::uint64_t index) = 0;  // drops records with index >= index
};

class InMemoryEvaluationStore final : public EvaluationStore {
 public:
  std::vector<EvaluationRecord> load() override;
  void append(const EvaluationRecord& record) override;  // throws std::logic_error out of order
  void discard_from(std::uint64_t index) override;
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::vector<EvaluationRecord> records_;
};

}  // namespace floatarm::study
