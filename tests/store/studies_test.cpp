// Studies: claims, evaluations (append, idempotent re-append, refusal,
// discard, paging, fencing by the claim), finishing, cancellation, release.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <stdexcept>

#include "store_contract.hpp"

namespace floatarm::server::store {
namespace {

using testing::TempFolder;

EvaluationRow evaluation(std::uint64_t index, double objective) {
  EvaluationRow row;
  row.index = index;
  row.phase = index < 2 ? 0 : 1;
  row.coefficients_json = "[" + std::to_string(index) + ",2]";
  row.objective = objective;
  row.components_json = "{\"training\":1}";
  row.wall_time_s = 0.5;
  row.message = index == 3 ? "diverged" : "";
  row.failed = index == 3;
  return row;
}

class StoreStudies : public testing::StoreContract {
 protected:
  void SetUp() override {
    testing::StoreContract::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    store_ = &store();
    study_ = store_->insert_study("{\"maxeval\":20}", 20);
  }
  // Claims the study (the oldest queued) for `worker`; appends use its claim.
  std::optional<StudyRow> claim(const std::string& worker = "w") {
    std::optional<StudyRow> claimed = store_->claim_study(worker);
    if (claimed) claim_ = claim_of(*claimed);
    return claimed;
  }
  bool append(std::uint64_t index, double objective) {
    return store_->append_evaluation(study_, claim_, evaluation(index, objective), objective,
                                     "{\"index\":" + std::to_string(index) + "}");
  }
  Store* store_ = nullptr;
  std::int64_t study_ = 0;
  Claim claim_;
};

TEST_P(StoreStudies, AppendedEvaluationsReadBackInOrderWithCounterAndBest) {
  const auto claimed = claim();
  ASSERT_TRUE(claimed);
  EXPECT_EQ(claimed->id, study_);
  EXPECT_EQ(claimed->maxeval, 20u);
  EXPECT_EQ(claimed->state, State::Running);
  EXPECT_FALSE(claimed->best_objective);
  append(0, 3.0);
  append(1, 2.0);
  append(2, 1.0);
  EXPECT_TRUE(store_->append_evaluation(
      study_, claim_, evaluation(3, std::numeric_limits<double>::quiet_NaN()), 1.0,
      "{\"index\":2}"));
  const auto rows = store_->evaluations(study_);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].index, 1u);
  EXPECT_EQ(rows[1].coefficients_json, "[1,2]");
  EXPECT_DOUBLE_EQ(rows[1].objective, 2.0);
  EXPECT_EQ(rows[2].phase, 1);
  EXPECT_EQ(rows[2].components_json, "{\"training\":1}");
  EXPECT_DOUBLE_EQ(rows[2].wall_time_s, 0.5);
  EXPECT_TRUE(std::isnan(rows[3].objective));
  EXPECT_TRUE(rows[3].failed);
  EXPECT_EQ(rows[3].message, "diverged");
  const auto study = store_->study(study_);
  EXPECT_EQ(study->evaluations, 4u);
  EXPECT_EQ(study->best_objective, 1.0);
  EXPECT_EQ(study->best_json, "{\"index\":2}");
}

TEST_P(StoreStudies, ReappendingTheSameEvaluationIsANoOp) {
  ASSERT_TRUE(claim());
  append(0, 3.0);
  append(1, 2.0);
  EXPECT_NO_THROW(append(1, 2.0));
  EXPECT_NO_THROW(append(0, 3.0));
  // NaN objectives are stored as NULL and still compare equal on a repeat.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(store_->append_evaluation(study_, claim_, evaluation(2, nan), 2.0, "{}"));
  EXPECT_TRUE(store_->append_evaluation(study_, claim_, evaluation(2, nan), 2.0, "{}"));
  EXPECT_THROW(append(2, 1.0), std::logic_error) << "index 2 holds NaN, not 1";
  EXPECT_EQ(store_->study(study_)->evaluations, 3u);
  EXPECT_EQ(store_->evaluations(study_).size(), 3u);
}

TEST_P(StoreStudies, OutOfOrderOrConflictingAppendsAreRefused) {
  ASSERT_TRUE(claim());
  EXPECT_THROW(append(1, 1.0), std::logic_error);
  append(0, 3.0);
  EXPECT_THROW(append(2, 1.0), std::logic_error);
  EXPECT_THROW(append(0, 2.5), std::logic_error) << "different content under a stored index";
  EXPECT_EQ(store_->study(study_)->evaluations, 1u);
  EXPECT_THROW(store_->append_evaluation(study_ + 1, claim_, evaluation(0, 1.0), 1.0, "{}"),
               std::logic_error);
}

// A driver whose lease was taken back (paused or cut off past it while
// another process claimed the study) must not write beside the new claim:
// its appends and discards are refused and change nothing.
TEST_P(StoreStudies, WritesAreFencedByTheClaimThatHoldsTheStudy) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(store_->append_evaluation(study_, Claim{"w", 1}, evaluation(0, 1.0), 1.0, "{}"))
      << "a queued study is held by nobody";
  ASSERT_TRUE(claim("w"));
  const Claim first = claim_;
  ASSERT_TRUE(append(0, 3.0));
  ASSERT_TRUE(append(1, 2.0));
  EXPECT_FALSE(store_->append_evaluation(study_, Claim{"w2", first.attempt}, evaluation(2, nan),
                                         1.0, "{}"))
      << "another worker";
  EXPECT_FALSE(store_->append_evaluation(study_, Claim{"w", first.attempt + 1}, evaluation(2, nan),
                                         1.0, "{}"))
      << "another attempt";
  EXPECT_FALSE(store_->discard_evaluations_from(study_, Claim{"w2", first.attempt}, 0));

  // The lease is taken back and another worker claims the study.
  ASSERT_TRUE(store_->release_study(study_, first));
  EXPECT_FALSE(store_->append_evaluation(study_, first, evaluation(2, 1.0), 1.0, "{}"));
  ASSERT_TRUE(claim("w2"));
  EXPECT_FALSE(store_->append_evaluation(study_, first, evaluation(2, 1.0), 1.0, "{}"));
  EXPECT_FALSE(store_->append_evaluation(study_, first, evaluation(1, 2.0), 2.0, "{}"))
      << "not even a repeat";
  EXPECT_FALSE(store_->discard_evaluations_from(study_, first, 1));
  auto study = store_->study(study_);
  EXPECT_EQ(study->evaluations, 2u);
  EXPECT_EQ(study->best_objective, 2.0);
  EXPECT_EQ(store_->evaluations(study_).size(), 2u);

  // The new claim writes.
  EXPECT_TRUE(append(2, 1.0));
  EXPECT_TRUE(store_->discard_evaluations_from(study_, claim_, 2));
  EXPECT_EQ(store_->study(study_)->evaluations, 2u);

  // A finished study takes no more evaluations, even from its last claim.
  StudyOutcome done;
  ASSERT_TRUE(store_->finish_study(study_, claim_, done));
  EXPECT_FALSE(append(2, 1.0));
  EXPECT_FALSE(store_->discard_evaluations_from(study_, claim_, 0));
  EXPECT_EQ(store_->evaluations(study_).size(), 2u);
}

TEST_P(StoreStudies, DiscardFromAnIndexFixesTheCounter) {
  ASSERT_TRUE(claim());
  for (std::uint64_t i = 0; i < 5; ++i) append(i, 10.0 - static_cast<double>(i));
  EXPECT_TRUE(store_->discard_evaluations_from(study_, claim_, 3));
  EXPECT_EQ(store_->study(study_)->evaluations, 3u);
  EXPECT_EQ(store_->evaluations(study_).size(), 3u);
  append(3, 1.0);  // the next index is 3 again
  EXPECT_TRUE(store_->discard_evaluations_from(study_, claim_, 10));
  EXPECT_EQ(store_->study(study_)->evaluations, 4u);
}

TEST_P(StoreStudies, EvaluationsAfterPagesByIndex) {
  ASSERT_TRUE(claim());
  for (std::uint64_t i = 0; i < 6; ++i) append(i, 1.0);
  auto rows = store_->evaluations_after(study_, -1, 2);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].index, 0u);
  rows = store_->evaluations_after(study_, 1, 100);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].index, 2u);
  EXPECT_EQ(rows[3].index, 5u);
  EXPECT_TRUE(store_->evaluations_after(study_, 5, 100).empty());
}

TEST_P(StoreStudies, FinishIsIdempotentAndOnlyForTheWorker) {
  ASSERT_TRUE(store_->claim_study("w1"));
  StudyOutcome outcome;
  outcome.result_json = "{\"fitted\":[1]}";
  EXPECT_FALSE(store_->finish_study(study_, Claim{"w2", 1}, outcome));
  ASSERT_TRUE(store_->finish_study(study_, Claim{"w1", 1}, outcome));
  StudyOutcome late;
  late.state = State::Failed;
  late.error = "late";
  EXPECT_FALSE(store_->finish_study(study_, Claim{"w1", 1}, late));
  const auto study = store_->study(study_);
  EXPECT_EQ(study->state, State::Succeeded);
  EXPECT_EQ(study->result_json, "{\"fitted\":[1]}");
  EXPECT_EQ(study->error, "");
}

TEST_P(StoreStudies, CancelInEachState) {
  EXPECT_FALSE(store_->cancel_study(study_ + 5).found);
  const auto second = store_->insert_study("{}", 5);
  ASSERT_EQ(store_->claim_study("w")->id, study_);
  auto result = store_->cancel_study(second);
  EXPECT_EQ(result.state, State::Cancelled);
  EXPECT_FALSE(result.conflict);
  EXPECT_FALSE(store_->claim_study("w"));

  EXPECT_FALSE(store_->study_cancel_requested(study_));
  result = store_->cancel_study(study_);
  EXPECT_EQ(result.state, State::Running);
  EXPECT_TRUE(store_->study_cancel_requested(study_));
  StudyOutcome stopped;
  stopped.state = State::Cancelled;
  ASSERT_TRUE(store_->finish_study(study_, Claim{"w", 1}, stopped));
  result = store_->cancel_study(study_);
  EXPECT_TRUE(result.conflict);
  EXPECT_EQ(result.state, State::Cancelled);
}

TEST_P(StoreStudies, ReleaseGivesTheAttemptBack) {
  ASSERT_TRUE(claim("w"));
  append(0, 1.0);
  EXPECT_FALSE(store_->release_study(study_, Claim{"other", 1}));
  ASSERT_TRUE(store_->release_study(study_, Claim{"w", 1}));
  auto study = store_->study(study_);
  EXPECT_EQ(study->state, State::Queued);
  EXPECT_EQ(study->attempts, 0);
  EXPECT_EQ(study->evaluations, 1u);
  ASSERT_EQ(store_->claim_study("w2")->attempts, 1);
}

TEST_P(StoreStudies, ListsAreNewestFirst) {
  const auto second = store_->insert_study("{}", 5);
  auto page = store_->studies(std::nullopt, Page{1, 0});
  EXPECT_EQ(page.total, 2u);
  ASSERT_EQ(page.items.size(), 1u);
  EXPECT_EQ(page.items[0].id, second);
  ASSERT_TRUE(store_->claim_study("w"));
  page = store_->studies(State::Running, Page{10, 0});
  EXPECT_EQ(page.total, 1u);
  EXPECT_EQ(page.items[0].id, study_);
  EXPECT_EQ(store_->queued_units(), 1u);
  EXPECT_EQ(store_->running_units(), 1u);
}

FLOATARM_STORE_BACKENDS(StoreStudies);

}  // namespace
}  // namespace floatarm::server::store
