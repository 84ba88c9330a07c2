// Reading sweeps and their points: lists, one sweep, the filtered pages of
// points the results view pages through, and the finished points in pages
// of bounded size.
#include <cmath>
#include <string>
#include <vector>

#include "store_impl.hpp"

namespace floatarm::server::store {
namespace {

constexpr double kMassRatioRelativeTolerance = 1e-9;
constexpr double kTargetToleranceM = 1e-9;

// Finished points read per round trip by visit_finished_points.
constexpr std::int64_t kVisitPage = 1000;

std::uint64_t count_in_state(const PointCounts& counts, State state) {
  switch (state) {
    case State::Queued: return counts.queued;
    case State::Running: return counts.running;
    case State::Succeeded: return counts.succeeded;
    case State::Failed: return counts.failed;
    case State::Cancelled: return counts.cancelled;
  }
  return 0;
}

bool filters_beyond_state(const PointFilter& filter) {
  return filter.mass_ratio || filter.target_x_m || filter.target_y_m || filter.schedule_index;
}

// The WHERE clause of a point filter with its parameters from $4 on ($1 is
// the sweep, $2 and $3 the page). Every parameter is always bound (NULL when
// unused) so one prepared statement serves each shape of filter.
std::string filter_where(const PointFilter& filter) {
  std::string where = "sweep_id = $1";
  if (filter.state) where += " AND state = $4";
  if (filter.mass_ratio) where += " AND mass_ratio BETWEEN $5::float8 AND $6::float8";
  if (filter.target_x_m) where += " AND target_x_m BETWEEN $7::float8 AND $8::float8";
  if (filter.target_y_m) where += " AND target_y_m BETWEEN $9::float8 AND $10::float8";
  if (filter.schedule_index) where += " AND schedule_index = $11::int";
  return where;
}

// Parameters $4..$11 of filter_where, each unused one named anyway by a cast
// in the statement's tail (PostgreSQL wants a type for every parameter).
pg::Params filter_params(std::int64_t sweep_id, const PointFilter& filter, std::int64_t limit,
                         std::int64_t offset) {
  pg::Params params;
  params.add(sweep_id).add(limit).add(offset);
  if (filter.state) params.add(std::string(to_string(*filter.state))); else params.add_null();
  const auto add_range = [&](const std::optional<double>& value, double tolerance) {
    if (value) params.add(*value - tolerance).add(*value + tolerance);
    else params.add_null().add_null();
  };
  add_range(filter.mass_ratio,
            filter.mass_ratio ? kMassRatioRelativeTolerance * std::abs(*filter.mass_ratio) : 0.0);
  add_range(filter.target_x_m, kTargetToleranceM);
  add_range(filter.target_y_m, kTargetToleranceM);
  if (filter.schedule_index) params.add(*filter.schedule_index); else params.add_null();
  return params;
}

// Names every parameter with its type, whichever the filter uses
// (PostgreSQL wants a type for each); "true OR ..." folds away at planning.
constexpr const char* kTypedParameters =
    " AND (true OR $2::bigint IS NULL OR $3::bigint IS NULL OR $4::text IS NULL "
    "OR $5::float8 IS NULL OR $6::float8 IS NULL OR $7::float8 IS NULL OR $8::float8 IS NULL "
    "OR $9::float8 IS NULL OR $10::float8 IS NULL OR $11::int IS NULL)";

}  // namespace

std::optional<SweepRow> PostgresStore::sweep(std::int64_t id) {
  return impl_->run([&](pg::Connection& connection) {
    return pg::first_row<SweepRow>(pg::read_by_id(connection, "sweeps", pg::kSweepColumns, id),
                                   pg::read_sweep);
  });
}

PageOf<SweepRow> PostgresStore::sweeps(std::optional<State> state, Page page,
                                       std::int64_t study_id) {
  return impl_->run([&](pg::Connection& connection) {
    // Users' sweeps (0), or one study's evaluation grids (store.hpp, study_sweep).
    return pg::read_page<SweepRow>(connection, "sweeps", pg::kSweepColumns, state, page,
                                   pg::read_sweep, pg::Scope{"study_id", study_id});
  });
}

PageOf<PointRow> PostgresStore::points(std::int64_t sweep_id, const PointFilter& filter,
                                       Page page) {
  return impl_->run([&](pg::Connection& connection) {
    // The sweep, the page and the count from one snapshot.
    pg::Transaction snapshot(connection, pg::Transaction::Mode::Snapshot);
    PageOf<PointRow> result;
    const auto sweep = pg::first_row<SweepRow>(
        pg::read_by_id(connection, "sweeps", pg::kSweepColumns, sweep_id), pg::read_sweep);
    if (!sweep) return result;
    const std::string where = filter_where(filter);
    const pg::Params params =
        filter_params(sweep_id, filter, sql_limit(page.limit), sql_limit(page.offset));
    const std::string typed = kTypedParameters;
    const pg::Result rows = connection.exec(
        std::string("SELECT ") + pg::kPointColumns + " FROM sweep_points WHERE " + where + typed +
            " ORDER BY point_index LIMIT $2::bigint OFFSET $3::bigint",
        params);
    for (int i = 0; i < rows.rows(); ++i) result.items.push_back(pg::read_point(rows, i));
    if (!filters_beyond_state(filter)) {
      // The sweep's counters answer in O(1).
      result.total = filter.state ? count_in_state(sweep->counts, *filter.state)
                                  : sweep->counts.total();
    } else {
      const pg::Result count = connection.exec(
          "SELECT COUNT(*) FROM sweep_points WHERE " + where + typed, params);
      result.total = count.uint64(0, 0);
    }
    snapshot.commit();
    return result;
  });
}

void PostgresStore::visit_finished_points(std::int64_t sweep_id,
                                          const std::function<void(const PointRow&)>& visit) {
  // Keyset pages of kVisitPage points in index order, each its own short
  // statement, so neither this process nor the server holds a whole sweep
  // (10^6 points) at once and no transaction stays open while the visitor
  // works (a slow client would otherwise hold back vacuum). Finished points
  // never change, so each page is exact; points that finish during the visit
  // are seen if their index is past the last page read.
  std::int64_t after = -1;
  for (;;) {
    std::vector<PointRow> page = impl_->run([&](pg::Connection& connection) {
      const pg::Result rows = connection.exec(
          std::string("SELECT ") + pg::kPointColumns +
              " FROM sweep_points WHERE sweep_id = $1 AND point_index > $2::bigint "
              "AND state IN ('succeeded', 'failed') ORDER BY point_index LIMIT $3::bigint",
          pg::Params().add(sweep_id).add(after).add(kVisitPage));
      std::vector<PointRow> out;
      out.reserve(static_cast<std::size_t>(rows.rows()));
      for (int i = 0; i < rows.rows(); ++i) out.push_back(pg::read_point(rows, i));
      return out;
    });
    // The connection is back in the pool while the visitor runs.
    for (const PointRow& row : page) visit(row);
    if (static_cast<std::int64_t>(page.size()) < kVisitPage) return;
    after = static_cast<std::int64_t>(page.back().index);
  }
}

}  // namespace floatarm::server::store
