#pragma once
// The study layer's EvaluationStore on the server's store: every
// evaluation a study records is a row before the optimiser sees its value, so
// a study interrupted by a crash or a shutdown replays its history from the
// rows at the next start (study.hpp, "Resume") instead of recomputing it.
// While the database is briefly away each call waits for it (store_retry.hpp)
// until `stop` is set; then it throws StoreAway.
//
// Every write is fenced by the study's claim (store.hpp, append_evaluation):
// once the lease was taken back (this process paused or cut off past it, and
// another claimed the study), a write is refused and StudyTakenBack ends this
// driver as interrupted, with nothing recorded; the claim that holds the
// study now goes on from the stored rows.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "floatarm/server/store/store.hpp"
#include "floatarm/study/cancellation.hpp"
#include "floatarm/study/coefficients.hpp"
#include "floatarm/study/evaluation_store.hpp"

namespace floatarm::server::service {

// A write refused because another claim holds the study now.
class StudyTakenBack : public std::runtime_error {
 public:
  explicit StudyTakenBack(std::int64_t study_id);
};

class StoredEvaluations final : public study::EvaluationStore {
 public:
  StoredEvaluations(store::Store& store, std::int64_t study_id, store::Claim claim,
                    std::vector<study::Coefficient> names, const study::CancellationToken& stop);

  std::vector<study::EvaluationRecord> load() override;
  void append(const study::EvaluationRecord& record) override;
  void discard_from(std::uint64_t index) override;

 private:
  store::Store& store_;
  std::int64_t study_id_;
  store::Claim claim_;
  std::vector<study::Coefficient> names_;
  const study::CancellationToken& stop_;
  std::optional<study::EvaluationRecord> best_;
};

// The best successful record of `records` (lowest objective), if any.
std::optional<study::EvaluationRecord> best_of(const std::vector<study::EvaluationRecord>& records);

}  // namespace floatarm::server::service
