// copy_store (store_copy.hpp): a SQLite store holding rows in every state is
// copied into a fresh PostgreSQL database (and back into SQLite, and file to
// file), and every row is read back through the target's Store interface.
#include "floatarm/server/store/store_copy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "floatarm/server/store/store.hpp"
#include "store_test_support.hpp"
#ifdef FLOATARM_WITH_POSTGRESQL
#include "postgres_server.hpp"
#endif

namespace floatarm::server::store {
namespace {

using testing::TempFolder;

constexpr std::uint64_t kNoLimit = std::numeric_limits<std::uint64_t>::max();
constexpr TimeMs kKeyTtl = 24LL * 3600 * 1000;
constexpr const char* kProcess = "copyhost/4242/1700000000000";

// Ids and names of what fill() wrote.
struct Filled {
  std::vector<std::int64_t> jobs;
  std::int64_t running_job = 0, keyed_job = 0;
  std::vector<std::int64_t> sweeps;
  std::vector<std::int64_t> studies;
  // The queued study's evaluation grid: a study sweep under grid_key.
  std::int64_t study_sweep = 0, grid_owner = 0;
  std::string grid_key = "grid-digest-1";
  std::string key = "copy-key-1";
  std::uint64_t running_points = 0;
};

std::string worker(int k) { return std::string(kProcess) + "#" + std::to_string(k); }

// Jobs in every state (one with a trajectory, one running, one running with
// its cancel requested, one under an idempotency key), a sweep with points in
// several states and one that finished, studies with evaluations (one failed,
// with a NaN objective) and one queued with an evaluation grid (a study
// sweep, one of its points done), and the process that holds the running units.
Filled fill(Store& store) {
  Filled f;
  ProcessInfo process;
  process.id = kProcess;
  process.host = "copyhost";
  process.pid = 4242;
  process.started_ms = 1700000000000;
  process.role = "worker";
  process.threads = 3;
  process.version = "test";
  store.register_process(process);

  // Succeeded, with a summary, a result and a trajectory.
  const std::int64_t succeeded = store.insert_job("{\"job\":\"succeeded\",\"q\":\"a\\\"b\\\\c\"}");
  auto claimed = store.claim_job(worker(0));
  JobOutcome ok;
  ok.state = State::Succeeded;
  ok.summary_json = "{\"final_error_m\":0.001}";
  ok.result_json = "{\"termination\":\"converged\",\"final_error_m\":0.0012345678901234567}";
  ok.trajectory_json = "{\"t\":[0,0.1,0.2],\"q\":[[1,2],[3,4],[5,6]]}";
  EXPECT_TRUE(store.finish_job(succeeded, claim_of(*claimed), ok));
  // Failed, with its field.
  const std::int64_t failed = store.insert_job("{\"job\":\"failed\"}");
  claimed = store.claim_job(worker(0));
  JobOutcome bad;
  bad.state = State::Failed;
  bad.error = "target out of reach";
  bad.error_field = "target.x_m";
  EXPECT_TRUE(store.finish_job(failed, claim_of(*claimed), bad));
  // Running (its lease is passed by the copy), and running with a cancel requested.
  f.running_job = store.insert_job("{\"job\":\"running\"}");
  EXPECT_EQ(store.claim_job(worker(1))->id, f.running_job);
  const std::int64_t cancelling = store.insert_job("{\"job\":\"cancelling\"}");
  EXPECT_EQ(store.claim_job(worker(2))->id, cancelling);
  EXPECT_EQ(store.cancel_job(cancelling).state, State::Running);
  // Cancelled while queued, queued, queued under a key.
  const std::int64_t cancelled = store.insert_job("{\"job\":\"cancelled\"}");
  store.cancel_job(cancelled);
  const std::int64_t queued = store.insert_job("{\"job\":\"queued\"}");
  IdempotencyKey key{f.key, "jobs", "hash-of-the-request", kKeyTtl};
  f.keyed_job = *store.admit_job("{\"job\":\"keyed\"}", kNoLimit, key).id;
  f.jobs = {succeeded, failed, f.running_job, cancelling, cancelled, queued, f.keyed_job};

  // A sweep with succeeded, failed, running and queued points.
  std::vector<NewPoint> points = testing::grid_points(12);
  points[3].mass_ratio = std::numeric_limits<double>::quiet_NaN();  // stored NULL
  const std::int64_t open = store.insert_sweep("{\"sweep\":\"open\"}", points);
  const auto batch = store.claim_points(open, worker(0), 6);
  EXPECT_EQ(batch.size(), 6u);
  EXPECT_EQ(store.finish_points(open, worker(0),
                                {testing::succeeded_outcome(0, 0.01), testing::succeeded_outcome(1, 0.02),
                                 testing::failed_outcome(2)}),
            3u);
  f.running_points = 3;  // 3, 4, 5
  // A sweep that finished.
  const std::int64_t done = store.insert_sweep("{\"sweep\":\"done\"}", testing::grid_points(2));
  store.claim_points(done, worker(0), 2);
  store.finish_points(done, worker(0), {testing::succeeded_outcome(0, 0.5), testing::succeeded_outcome(1, 0.25)});
  // A sweep cancelled while queued.
  const std::int64_t dropped = store.insert_sweep("{\"sweep\":\"dropped\"}", testing::grid_points(3));
  store.cancel_sweep(dropped);
  f.sweeps = {open, done, dropped};

  // A finished study with evaluations (one failed, NaN objective), and a queued one.
  const std::int64_t study = store.insert_study("{\"study\":\"done\"}", 10);
  const auto claimed_study = store.claim_study(worker(1));
  for (std::uint64_t i = 0; i < 3; ++i) {
    EvaluationRow row;
    row.index = i;
    row.phase = static_cast<int>(i % 2);
    row.coefficients_json = "[0.5," + std::to_string(i) + "]";
    row.objective = i == 1 ? std::numeric_limits<double>::quiet_NaN() : 1.0 / 3.0 + static_cast<double>(i);
    row.components_json = "{\"error\":0.1}";
    row.wall_time_s = 0.125;
    row.failed = i == 1;
    row.message = i == 1 ? "diverged" : "";
    EXPECT_TRUE(store.append_evaluation(study, claim_of(*claimed_study), row, 1.0 / 3.0,
                                        "{\"index\":0}"));
  }
  StudyOutcome study_ok;
  study_ok.state = State::Succeeded;
  study_ok.result_json = "{\"best\":[0.5,0]}";
  EXPECT_TRUE(store.finish_study(study, claim_of(*claimed_study), study_ok));
  const std::int64_t queued_study = store.insert_study("{\"study\":\"queued\"}", 4);
  f.studies = {study, queued_study};
  // A resumed study finds its grid by key, the point done before included.
  f.grid_owner = queued_study;
  f.study_sweep = store.study_sweep(queued_study, f.grid_key, "{\"grid\":1}", testing::grid_points(4));
  EXPECT_EQ(store.claim_points(f.study_sweep, worker(0), 1).size(), 1u);
  EXPECT_EQ(store.finish_points(f.study_sweep, worker(0), {testing::succeeded_outcome(0, 0.125)}), 1u);
  f.sweeps.push_back(f.study_sweep);
  return f;
}

void expect_same_double(double a, double b, const std::string& what) {
  if (std::isnan(a) || std::isnan(b)) {
    EXPECT_TRUE(std::isnan(a) && std::isnan(b)) << what << ": " << a << " vs " << b;
  } else {
    EXPECT_EQ(a, b) << what;
  }
}

// The lifecycle's columns; a unit running in the source has lease 0 in the copy.
void expect_same_unit(const UnitRow& a, const UnitRow& b) {
  const std::string what = "unit " + std::to_string(a.id);
  EXPECT_EQ(a.id, b.id) << what;
  EXPECT_EQ(a.state, b.state) << what;
  EXPECT_EQ(a.spec_json, b.spec_json) << what;
  EXPECT_EQ(a.created_ms, b.created_ms) << what;
  EXPECT_EQ(a.started_ms, b.started_ms) << what;
  EXPECT_EQ(a.finished_ms, b.finished_ms) << what;
  EXPECT_EQ(a.attempts, b.attempts) << what;
  EXPECT_EQ(a.worker, b.worker) << what;
  EXPECT_EQ(b.lease_expires_ms, 0) << what;
  if (a.state == State::Running) {
    EXPECT_GT(a.lease_expires_ms, 0) << what;
  }
  EXPECT_EQ(a.cancel_requested, b.cancel_requested) << what;
  EXPECT_EQ(a.error, b.error) << what;
  EXPECT_EQ(a.error_field, b.error_field) << what;
  EXPECT_EQ(a.result_json, b.result_json) << what;
}

void expect_same_point(const PointRow& a, const PointRow& b) {
  const std::string what = "point " + std::to_string(a.sweep_id) + "/" + std::to_string(a.index);
  EXPECT_EQ(a.sweep_id, b.sweep_id) << what;
  EXPECT_EQ(a.index, b.index) << what;
  EXPECT_EQ(a.state, b.state) << what;
  EXPECT_EQ(a.attempts, b.attempts) << what;
  EXPECT_EQ(a.worker, b.worker) << what;
  EXPECT_EQ(b.lease_expires_ms, 0) << what;
  EXPECT_EQ(a.point.index, b.point.index) << what;
  expect_same_double(a.point.mass_ratio, b.point.mass_ratio, what + " mass_ratio");
  EXPECT_EQ(a.point.target_x_m, b.point.target_x_m) << what;
  EXPECT_EQ(a.point.target_y_m, b.point.target_y_m) << what;
  EXPECT_EQ(a.point.target_z_m, b.point.target_z_m) << what;
  EXPECT_EQ(a.point.schedule_index, b.point.schedule_index) << what;
  EXPECT_EQ(a.error, b.error) << what;
  EXPECT_EQ(a.error_field, b.error_field) << what;
  EXPECT_EQ(a.result_json, b.result_json) << what;
  expect_same_double(a.wall_time_s, b.wall_time_s, what + " wall_time_s");
  EXPECT_EQ(a.cached, b.cached) << what;
  EXPECT_EQ(a.started_ms, b.started_ms) << what;
  EXPECT_EQ(a.finished_ms, b.finished_ms) << what;
}

// Every row `filled` wrote into `source` reads back the same from `target`.
void expect_same_rows(Store& source, Store& target, const Filled& filled) {
  for (const std::int64_t id : filled.jobs) {
    const auto a = source.job(id);
    const auto b = target.job(id);
    ASSERT_TRUE(a && b) << "job " << id;
    expect_same_unit(*a, *b);
    EXPECT_EQ(a->summary_json, b->summary_json);
    EXPECT_EQ(source.job_trajectory(id), target.job_trajectory(id)) << "job " << id;
  }
  EXPECT_EQ(source.jobs(std::nullopt, {1000, 0}).total, target.jobs(std::nullopt, {1000, 0}).total);
  for (const std::int64_t id : filled.sweeps) {
    const auto a = source.sweep(id);
    const auto b = target.sweep(id);
    ASSERT_TRUE(a && b) << "sweep " << id;
    EXPECT_EQ(a->state, b->state);
    EXPECT_EQ(a->spec_json, b->spec_json);
    EXPECT_EQ(a->total_points, b->total_points);
    EXPECT_EQ(a->created_ms, b->created_ms);
    EXPECT_EQ(a->started_ms, b->started_ms);
    EXPECT_EQ(a->finished_ms, b->finished_ms);
    EXPECT_EQ(a->cancel_requested, b->cancel_requested);
    EXPECT_EQ(a->counts.queued, b->counts.queued);
    EXPECT_EQ(a->counts.running, b->counts.running);
    EXPECT_EQ(a->counts.succeeded, b->counts.succeeded);
    EXPECT_EQ(a->counts.failed, b->counts.failed);
    EXPECT_EQ(a->counts.cancelled, b->counts.cancelled);
    EXPECT_EQ(a->study_id, b->study_id);
    const auto pa = source.points(id, {}, {1000, 0});
    const auto pb = target.points(id, {}, {1000, 0});
    EXPECT_EQ(pa.total, pb.total);
    ASSERT_EQ(pa.items.size(), pb.items.size());
    for (std::size_t i = 0; i < pa.items.size(); ++i) expect_same_point(pa.items[i], pb.items[i]);
  }
  for (const std::int64_t id : filled.studies) {
    const auto a = source.study(id);
    const auto b = target.study(id);
    ASSERT_TRUE(a && b) << "study " << id;
    expect_same_unit(*a, *b);
    EXPECT_EQ(a->evaluations, b->evaluations);
    EXPECT_EQ(a->maxeval, b->maxeval);
    EXPECT_EQ(a->best_objective, b->best_objective);
    EXPECT_EQ(a->best_json, b->best_json);
    const auto ea = source.evaluations(id);
    const auto eb = target.evaluations(id);
    ASSERT_EQ(ea.size(), eb.size());
    for (std::size_t i = 0; i < ea.size(); ++i) {
      EXPECT_EQ(ea[i].index, eb[i].index);
      EXPECT_EQ(ea[i].phase, eb[i].phase);
      EXPECT_EQ(ea[i].coefficients_json, eb[i].coefficients_json);
      expect_same_double(ea[i].objective, eb[i].objective, "objective");
      EXPECT_EQ(ea[i].components_json, eb[i].components_json);
      EXPECT_EQ(ea[i].wall_time_s, eb[i].wall_time_s);
      EXPECT_EQ(ea[i].failed, eb[i].failed);
      EXPECT_EQ(ea[i].message, eb[i].message);
    }
  }
  const auto key_a = source.key_use(filled.key, kKeyTtl);
  const auto key_b = target.key_use(filled.key, kKeyTtl);
  ASSERT_TRUE(key_a && key_b);
  EXPECT_EQ(key_a->kind, key_b->kind);
  EXPECT_EQ(key_a->request_hash, key_b->request_hash);
  EXPECT_EQ(key_a->id, key_b->id);
  EXPECT_EQ(key_a->created_ms, key_b->created_ms);
  const auto processes_a = source.processes(true);
  const auto processes_b = target.processes(true);
  ASSERT_EQ(processes_a.size(), processes_b.size());
  for (std::size_t i = 0; i < processes_a.size(); ++i) {
    EXPECT_EQ(processes_a[i].id, processes_b[i].id);
    EXPECT_EQ(processes_a[i].host, processes_b[i].host);
    EXPECT_EQ(processes_a[i].pid, processes_b[i].pid);
    EXPECT_EQ(processes_a[i].started_ms, processes_b[i].started_ms);
    EXPECT_EQ(processes_a[i].role, processes_b[i].role);
    EXPECT_EQ(processes_a[i].threads, processes_b[i].threads);
    EXPECT_EQ(processes_a[i].version, processes_b[i].version);
    EXPECT_EQ(processes_a[i].heartbeat_ms, processes_b[i].heartbeat_ms);
    EXPECT_EQ(processes_a[i].stopped_ms, processes_b[i].stopped_ms);
    EXPECT_EQ(processes_a[i].jobs_held, processes_b[i].jobs_held);
    EXPECT_EQ(processes_a[i].points_held, processes_b[i].points_held);
    EXPECT_EQ(processes_a[i].studies_held, processes_b[i].studies_held);
  }
  // The users' sweep list leaves the study's sweep out in both.
  EXPECT_EQ(source.sweeps(std::nullopt, {1000, 0}).total, filled.sweeps.size() - 1);
  EXPECT_EQ(target.sweeps(std::nullopt, {1000, 0}).total, filled.sweeps.size() - 1);
  // The derived totals agree with the rows they count.
  EXPECT_EQ(source.queued_units(), target.queued_units());
  EXPECT_EQ(source.running_units(), target.running_units());
}

// The copied study sweep keeps its study and grid key: its study finds it
// again by the key on the target (no second sweep, no points inserted again).
void expect_grid_found(Store& target, const Filled& filled) {
  const auto sweep = target.sweep(filled.study_sweep);
  ASSERT_TRUE(sweep);
  EXPECT_EQ(sweep->study_id, filled.grid_owner);
  EXPECT_EQ(target.study_sweep(filled.grid_owner, filled.grid_key, "{\"grid\":1}", testing::grid_points(4)),
            filled.study_sweep);
  EXPECT_EQ(target.sweep(filled.study_sweep)->total_points, 4u);
  EXPECT_EQ(target.sweep(filled.study_sweep)->counts.succeeded, 1u);
}

// What happens on the target after the copy: new ids past the copied ones,
// and the copied running units queued again by the first lease expiry.
void expect_target_carries_on(Store& target, const Filled& filled) {
  const std::int64_t job = target.insert_job("{\"job\":\"after the copy\"}");
  EXPECT_GT(job, *std::max_element(filled.jobs.begin(), filled.jobs.end()));
  const std::int64_t sweep = target.insert_sweep("{\"sweep\":\"after\"}", testing::grid_points(2));
  EXPECT_GT(sweep, *std::max_element(filled.sweeps.begin(), filled.sweeps.end()));
  const std::int64_t study = target.insert_study("{\"study\":\"after\"}", 3);
  EXPECT_GT(study, *std::max_element(filled.studies.begin(), filled.studies.end()));

  const RecoveryReport expired = target.expire_leases(3);
  EXPECT_EQ(expired.jobs_requeued, 1u);  // the running one; the cancelling one ends cancelled
  EXPECT_EQ(expired.points_requeued, filled.running_points);
  EXPECT_EQ(expired.studies_requeued, 0u);
  const auto requeued = target.job(filled.running_job);
  ASSERT_TRUE(requeued);
  EXPECT_EQ(requeued->state, State::Queued);
  const auto sweep_row = target.sweep(filled.sweeps.front());
  ASSERT_TRUE(sweep_row);
  EXPECT_EQ(sweep_row->counts.running, 0u);
  EXPECT_EQ(sweep_row->counts.queued, 6u + filled.running_points);
  EXPECT_EQ(target.running_units(), 0u);
}

CopyReport copy_quietly(const std::string& from, const std::string& to) {
  CopyOptions options;
  options.batch_rows = 4;  // several batches per table
  std::uint64_t last_done = 0;
  options.progress = [&](const CopyProgress& progress) {
    EXPECT_GE(progress.done, last_done);
    EXPECT_LE(progress.done, progress.total);
    last_done = progress.done;
  };
  return copy_store(from, to, options);
}

std::uint64_t rows_of(const CopyReport& report, const std::string& table) {
  for (const TableCopy& copied : report.tables) {
    if (copied.table == table) return copied.rows;
  }
  return ~std::uint64_t{0};
}

void expect_report(const CopyReport& report, const Filled& filled) {
  EXPECT_EQ(rows_of(report, "jobs"), filled.jobs.size());
  EXPECT_EQ(rows_of(report, "job_trajectories"), 1u);
  EXPECT_EQ(rows_of(report, "sweeps"), filled.sweeps.size());
  EXPECT_EQ(rows_of(report, "sweep_points"), 12u + 2u + 3u + 4u);
  EXPECT_EQ(rows_of(report, "studies"), filled.studies.size());
  EXPECT_EQ(rows_of(report, "study_evaluations"), 3u);
  EXPECT_EQ(rows_of(report, "idempotency_keys"), 1u);
  EXPECT_EQ(rows_of(report, "processes"), 1u);
  EXPECT_EQ(report.running_jobs, 2u);
  EXPECT_EQ(report.running_points, filled.running_points);
  EXPECT_EQ(report.running_studies, 0u);
}

TEST(StoreCopy, SqliteFileIntoAnotherFile) {
  TempFolder folder;
  const std::string from = folder.file("source.db");
  const std::string to = folder.file("copy/target.db");
  Filled filled;
  {
    auto source = open_store(from);
    filled = fill(*source);
  }
  const CopyReport report = copy_quietly(from, to);
  expect_report(report, filled);
  EXPECT_EQ(report.from_backend, "sqlite");
  EXPECT_EQ(report.to_backend, "sqlite");
  auto source = open_store(from);
  auto target = open_store(to);
  expect_same_rows(*source, *target, filled);
  expect_grid_found(*target, filled);
  EXPECT_TRUE(testing::counters_match_rows(dynamic_cast<SqliteStore&>(*target), filled.sweeps.front()));
  expect_target_carries_on(*target, filled);
  EXPECT_TRUE(testing::counters_match_rows(dynamic_cast<SqliteStore&>(*target), filled.sweeps.front()));
}

TEST(StoreCopy, RefusesANonEmptyTargetAndWritesNothing) {
  TempFolder folder;
  const std::string from = folder.file("source.db");
  const std::string to = folder.file("target.db");
  {
    auto source = open_store(from);
    fill(*source);
    auto target = open_store(to);
    target->insert_study("{\"study\":\"already here\"}", 2);
  }
  try {
    copy_store(from, to);
    FAIL() << "copied into a store that holds a study";
  } catch (const CopyRefused& refused) {
    EXPECT_NE(std::string(refused.what()).find("not empty"), std::string::npos) << refused.what();
    EXPECT_NE(std::string(refused.what()).find("1 studies"), std::string::npos) << refused.what();
    EXPECT_NE(std::string(refused.what()).find(to), std::string::npos) << refused.what();
  }
  auto target = open_store(to);
  EXPECT_EQ(target->jobs(std::nullopt, {}).total, 0u);
  EXPECT_EQ(target->sweeps(std::nullopt, {}).total, 0u);
  EXPECT_EQ(target->studies(std::nullopt, {}).total, 1u);
  EXPECT_TRUE(target->processes(true).empty());
  EXPECT_EQ(testing::query_int(to, "SELECT COUNT(*) FROM sweep_points"), 0);
  EXPECT_EQ(testing::query_int(to, "SELECT COUNT(*) FROM idempotency_keys"), 0);
}

TEST(StoreCopy, RefusesTheSameStoreAndAMissingSource) {
  TempFolder folder;
  const std::string file = folder.file("one.db");
  open_store(file);
  EXPECT_THROW(copy_store(file, file), CopyRefused);
  EXPECT_THROW(copy_store(folder.file("missing.db"), folder.file("new.db")), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(folder.file("missing.db")));
  EXPECT_THROW(copy_store(file, "mysql://somewhere/db"), std::invalid_argument);
}

TEST(StoreCopy, AnEmptyStoreCopiesNothing) {
  TempFolder folder;
  open_store(folder.file("empty.db"));
  const CopyReport report = copy_store(folder.file("empty.db"), folder.file("new.db"));
  EXPECT_EQ(report.rows, 0u);
  EXPECT_EQ(report.tables.size(), 8u);
  EXPECT_EQ(open_store(folder.file("new.db"))->insert_job("{}"), 1);
}

#ifdef FLOATARM_WITH_POSTGRESQL

class StoreCopyPostgres : public ::testing::Test {
 protected:
  void SetUp() override {
    FLOATARM_POSTGRES_OR_SKIP(server_);
    target_ = std::make_unique<floatarm::testing::TestDatabase>(*server_, floatarm::testing::current_test_hint());
    source_file_ = folder_.file("source.db");
    auto source = open_store(source_file_);
    filled_ = fill(*source);
  }
  void TearDown() override { target_.reset(); }

  floatarm::testing::PostgresServer* server_ = nullptr;
  std::unique_ptr<floatarm::testing::TestDatabase> target_;
  TempFolder folder_;
  std::string source_file_;
  Filled filled_;
};

TEST_F(StoreCopyPostgres, SqliteIntoPostgresReadsBackEqual) {
  const CopyReport report = copy_quietly(source_file_, target_->uri());
  expect_report(report, filled_);
  EXPECT_EQ(report.from_backend, "sqlite");
  EXPECT_EQ(report.to_backend, "postgresql");
  auto source = open_store(source_file_);
  auto target = open_store(target_->conninfo());
  expect_same_rows(*source, *target, filled_);
  expect_grid_found(*target, filled_);
  // Counters against rows, read independently of the store's code.
  const std::string open = std::to_string(filled_.sweeps.front());
  EXPECT_EQ(server_->query_value(target_->name(),
                                 "SELECT COUNT(*) FROM sweep_points WHERE state = 'running' AND sweep_id = " + open),
            "3");
  EXPECT_EQ(server_->query_value(target_->name(), "SELECT running FROM sweeps WHERE id = " + open), "3");
  EXPECT_EQ(server_->query_value(target_->name(), "SELECT running FROM queue_totals WHERE kind = 'job'"), "2");
  EXPECT_EQ(server_->query_value(target_->name(), "SELECT queued FROM queue_totals WHERE kind = 'job'"), "2");
  EXPECT_EQ(server_->query_value(target_->name(), "SELECT queued FROM queue_totals WHERE kind = 'study'"), "1");
  expect_target_carries_on(*target, filled_);
  EXPECT_EQ(server_->query_value(target_->name(), "SELECT running FROM queue_totals WHERE kind = 'job'"), "0");
}

TEST_F(StoreCopyPostgres, RefusesANonEmptyTargetAndWritesNothing) {
  {
    auto target = open_store(target_->conninfo());
    target->insert_job("{\"job\":\"already here\"}");
  }
  try {
    copy_store(source_file_, target_->conninfo() + " password=hunter2");
    FAIL() << "copied into a database that holds a job";
  } catch (const CopyRefused& refused) {
    const std::string message = refused.what();
    EXPECT_NE(message.find("not empty (1 jobs)"), std::string::npos) << message;
    EXPECT_NE(message.find(target_->name()), std::string::npos) << message;
    EXPECT_EQ(message.find("hunter2"), std::string::npos) << message;
  }
  for (const char* table : {"sweeps", "sweep_points", "studies", "study_evaluations", "idempotency_keys",
                            "processes", "job_trajectories"}) {
    EXPECT_EQ(server_->query_value(target_->name(), std::string("SELECT COUNT(*) FROM ") + table), "0") << table;
  }
  EXPECT_EQ(server_->query_value(target_->name(), "SELECT COUNT(*) FROM jobs"), "1");
}

TEST_F(StoreCopyPostgres, PostgresBackIntoSqlite) {
  copy_store(source_file_, target_->conninfo());
  // A running unit of the PostgreSQL copy has lease 0 already; copied again it stays so.
  const std::string back = folder_.file("back.db");
  CopyOptions options;
  options.batch_rows = 5;
  const CopyReport report = copy_store(target_->conninfo(), back, options);
  expect_report(report, filled_);
  EXPECT_EQ(report.from_backend, "postgresql");
  auto source = open_store(source_file_);
  auto copy = open_store(back);
  expect_same_rows(*source, *copy, filled_);
  expect_grid_found(*copy, filled_);
  expect_target_carries_on(*copy, filled_);
}

TEST_F(StoreCopyPostgres, AFailedCopyLeavesTheTargetUnchanged) {
  // A sweep whose counters disagree with its points: the check before the
  // commit refuses it, and nothing of the rows already inserted stays.
  testing::exec_sql(source_file_, "UPDATE sweeps SET succeeded = succeeded + 1 WHERE id = " +
                                      std::to_string(filled_.sweeps.front()));
  try {
    copy_store(source_file_, target_->conninfo());
    FAIL() << "copied a sweep whose counters are wrong";
  } catch (const CopyRefused&) {
    FAIL() << "not a refusal";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("counters of sweep"), std::string::npos) << error.what();
  }
  for (const char* table : {"jobs", "sweeps", "sweep_points", "studies", "processes"}) {
    EXPECT_EQ(server_->query_value(target_->name(), std::string("SELECT COUNT(*) FROM ") + table), "0") << table;
  }
}

#endif  // FLOATARM_WITH_POSTGRESQL

}  // namespace
}  // namespace floatarm::server::store
