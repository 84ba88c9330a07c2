#pragma once
// The study layer's EvaluationStore on the server's store: every
// evaluation a study records is a row before the optimiser sees its value, so
// a study interrupted by a crash or a shutdown replays its history from the
// rows at the next start (study.hpp, "Resume") instead of recomputing it.
// While the database is briefly away each call waits for it (store_retry.hpp)
// until `stop` is set; then it throws StoreAway.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "floatarm/server/store/store.hpp"
#include "floatarm/study/cancellation.hpp"
#include "floatarm/study/coefficients.hpp"
#include "floatarm/study/evaluation_store.hpp"

namespace floatarm::server::service {

class StoredEvaluations final : public study::EvaluationStore {
 public:
  StoredEvaluations(store::Store& store, std::int64_t study_id, std::vector<study::Coefficient> names,
                    const study::CancellationToken& stop);

  std::vector<study::EvaluationRecord> load() override;
  void append(const study::EvaluationRecord& record) override;
  void discard_from(std::uint64_t index) override;

 private:
  store::Store& store_;
  std::int64_t study_id_;
  std::vector<study::Coefficient> names_;
  const study::CancellationToken& stop_;
  std::optional<study::EvaluationRecord> best_;
};

// The best successful record of `records` (lowest objective), if any.
std::optional<study::EvaluationRecord> best_of(const std::vector<study::EvaluationRecord>& records);

}  // namespace floatarm::server::service
