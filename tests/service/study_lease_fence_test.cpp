// A study driver that outlived its lease (this process paused, or cut off
// from the database, past the lease while another process claimed the
// study) must not write beside the claim that holds the study now: its next
// write is refused (store.hpp, append_evaluation), it ends interrupted with
// nothing recorded, and the new claim's run is the one an uninterrupted run
// would have given. Before the fence, the old driver appended an evaluation
// the new one had already stored under the same index (another wall time),
// and the study failed on the conflict.

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/codec/study_documents.hpp"
#include "floatarm/server/service/study_runner.hpp"
#include "floatarm/server/store/sqlite_store.hpp"
#include "floatarm/study/study.hpp"
#include "floatarm/study/sweep_runner.hpp"
#include "temp_folder.hpp"

namespace floatarm::server::service {
namespace {

using codec::Json;

std::string study_text() {
  Json list = Json::array();
  for (int i = 0; i < 6; ++i) list.push_back({-1.0 + 0.4 * i, 1.3});
  return Json({{"training", {{"base", {{"movement_time_s", 4}, {"servoing", {{"max_servos", 0}}}}},
                             {"axes", {{"targets", list}}}}},
               {"coefficients", {{"a0", {{"lower", 40}, {"upper", 70}}}, {"a1", Json::object()}}},
               {"optimizer", {{"algorithm", "BOBYQA"}, {"maxeval", 8}}}})
      .dump();
}

// Each grid computed here; before grid number `at` (from 0) runs, `before` is called once.
class GridsInProcess final : public study::GridRunner {
 public:
  GridsInProcess(std::size_t at, std::function<void()> before) : at_(at), before_(std::move(before)) {}
  study::SweepResult run(const study::SweepGrid& grid, const study::CancellationToken& cancel) override {
    if (grids_++ == at_ && before_) before_();
    study::SweepOptions options;
    options.threads = 1;
    options.cancel = &cancel;
    return study::run_sweep(grid, options);
  }

 private:
  std::size_t at_;
  std::function<void()> before_;
  std::size_t grids_ = 0;
};

TEST(StudyLeaseFence, ADriverWhoseStudyWasClaimedByAnotherEndsInterruptedAndWritesNothing) {
  floatarm::testing::TempFolder folder{"floatarm-study-lease-fence"};
  store::SqliteStore store{folder.file("floatarm.db")};
  const std::string text = study_text();
  const std::int64_t id = store.insert_study(text, 8);
  const std::optional<store::StudyRow> first = store.claim_study("paused#0");
  ASSERT_TRUE(first);

  // While its third grid runs, its lease passes and another process claims
  // the study (what expire_leases and claim_study do, here in one step).
  std::optional<store::StudyRow> second;
  GridsInProcess grids(2, [&] {
    ASSERT_TRUE(store.release_study(id, store::claim_of(*first)));
    second = store.claim_study("other#0");
  });
  study::CancellationToken never;
  const StudyRun old_run = run_stored_study(store, *first, grids, never);
  ASSERT_TRUE(second) << store::to_string(old_run.outcome.state) << " " << old_run.outcome.error
                      << " after " << store.evaluations(id).size() << " evaluations";
  EXPECT_TRUE(old_run.interrupted) << "state " << store::to_string(old_run.outcome.state) << ": "
                                   << old_run.outcome.error;
  EXPECT_EQ(store.evaluations(id).size(), 2u) << "the third evaluation came after the lease";
  EXPECT_EQ(store.study(id)->worker, "other#0");
  EXPECT_EQ(store.study(id)->state, store::State::Running);

  // The new claim goes on from the two rows and ends as one uninterrupted run.
  GridsInProcess plain(SIZE_MAX, {});
  const StudyRun new_run = run_stored_study(store, *second, plain, never);
  ASSERT_FALSE(new_run.interrupted);
  ASSERT_EQ(new_run.outcome.state, store::State::Succeeded) << new_run.outcome.error;
  study::InMemoryEvaluationStore reference_records;
  study::StudyOptions options;
  options.threads = 1;
  options.store = &reference_records;
  study::run_study(codec::decode_study(text), options);
  const std::vector<store::EvaluationRow> stored = store.evaluations(id);
  const std::vector<study::EvaluationRecord> expected = reference_records.load();
  ASSERT_EQ(stored.size(), expected.size());
  for (std::size_t i = 0; i < stored.size(); ++i) {
    EXPECT_EQ(stored[i].objective, expected[i].objective) << "evaluation " << i;
    EXPECT_FALSE(stored[i].failed) << "evaluation " << i << ": " << stored[i].message;
  }
}

}  // namespace
}  // namespace floatarm::server::service
