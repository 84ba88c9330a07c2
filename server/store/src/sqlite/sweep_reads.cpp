// Reading sweeps and their points: lists, one sweep, and the filtered pages
// of points the results view pages through.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sqlite_store_impl.hpp"

namespace floatarm::server::store {
namespace {

constexpr double kMassRatioRelativeTolerance = 1e-9;
constexpr double kTargetToleranceM = 1e-9;

// The WHERE clause of a point filter (parameters from ?4 on; ?1 is the
// sweep, ?2 and ?3 the page) and the index that answers it. The index is
// chosen here rather than by the planner, which has no statistics. The filter
// indices hold every filter column and point_index but not the state (see
// migrations.cpp), so they answer a filter without a state from the index
// alone; a state on top is tested on each candidate's row.
struct FilterSql {
  std::string index;
  std::string where;
};

std::uint64_t count_in_state(const PointCounts& counts, State state) {
  switch (state) {
    case State::Queued:
      return counts.queued;
    case State::Running:
      return counts.running;
    case State::Succeeded:
      return counts.succeeded;
    case State::Failed:
      return counts.failed;
    case State::Cancelled:
      return counts.cancelled;
  }
  return 0;
}

FilterSql filter_sql(const PointFilter& filter, bool use_state_index) {
  FilterSql sql;
  if (filter.state && use_state_index)
    sql.index = "sweep_points_by_state";
  else if (filter.target_x_m)
    sql.index = "sweep_points_by_target";
  else if (filter.mass_ratio)
    sql.index = "sweep_points_by_mass_ratio";
  else if (filter.target_y_m)
    sql.index = "sweep_points_by_target_y";
  else if (filter.schedule_index)
    sql.index = "sweep_points_by_schedule";
  else if (filter.state)
    sql.index = "sweep_points_by_state";
  sql.where = "sweep_id = ?1";
  if (filter.state) sql.where += " AND state = ?4";
  if (filter.mass_ratio) sql.where += " AND mass_ratio BETWEEN ?5 AND ?6";
  if (filter.target_x_m) sql.where += " AND target_x_m BETWEEN ?7 AND ?8";
  if (filter.target_y_m) sql.where += " AND target_y_m BETWEEN ?9 AND ?10";
  if (filter.schedule_index) sql.where += " AND schedule_index = ?11";
  return sql;
}

std::string from_clause(const FilterSql& sql) {
  return sql.index.empty() ? " FROM sweep_points" : " FROM sweep_points INDEXED BY " + sql.index;
}

void bind_filter(sqlite::Statement& statement, std::int64_t sweep_id, const PointFilter& filter) {
  statement.bind(1, sweep_id);
  if (filter.state) statement.bind(4, to_string(*filter.state));
  if (filter.mass_ratio) {
    const double tolerance = kMassRatioRelativeTolerance * std::abs(*filter.mass_ratio);
    statement.bind(5, *filter.mass_ratio - tolerance).bind(6, *filter.mass_ratio + tolerance);
  }
  if (filter.target_x_m) {
    statement.bind(7, *filter.target_x_m - kTargetToleranceM)
        .bind(8, *filter.target_x_m + kTargetToleranceM);
  }
  if (filter.target_y_m) {
    statement.bind(9, *filter.target_y_m - kTargetToleranceM)
        .bind(10, *filter.target_y_m + kTargetToleranceM);
  }
  if (filter.schedule_index) statement.bind(11, *filter.schedule_index);
}

bool filters_beyond_state(const PointFilter& filter) {
  return filter.mass_ratio || filter.target_x_m || filter.target_y_m || filter.schedule_index;
}

std::uint64_t count_matching(sqlite::Connection& connection, std::int64_t sweep_id,
                             const PointFilter& filter, const FilterSql& sql) {
  auto count = connection.prepare("SELECT COUNT(*)" + from_clause(sql) + " WHERE " + sql.where);
  bind_filter(*count, sweep_id, filter);
  count->step();
  return count->column_uint64(0);
}

// The page in index order, its indices from the index alone (every index
// holds point_index); only the page's rows are read from the table.
std::vector<PointRow> page_in_index_order(sqlite::Connection& connection, std::int64_t sweep_id,
                                          const PointFilter& filter, const FilterSql& sql,
                                          const Page& page) {
  auto query = connection.prepare(
      std::string("SELECT ") + kPointColumns +
      " FROM sweep_points WHERE sweep_id = ?1 AND point_index IN (SELECT point_index" +
      from_clause(sql) + " WHERE " + sql.where +
      " ORDER BY point_index LIMIT ?2 OFFSET ?3) ORDER BY point_index");
  bind_filter(*query, sweep_id, filter);
  query->bind(2, sql_limit(page)).bind(3, sql_offset(page));
  std::vector<PointRow> rows;
  while (query->step()) rows.push_back(read_point(*query));
  return rows;
}

// A state with other filters: testing the state reads each candidate's row,
// so they are read once and give the total and the page together.
PageOf<PointRow> page_of_candidates(sqlite::Connection& connection, std::int64_t sweep_id,
                                    const PointFilter& filter, const FilterSql& sql,
                                    const Page& page) {
  std::vector<std::uint64_t> matching;
  {
    auto query =
        connection.prepare("SELECT point_index" + from_clause(sql) + " WHERE " + sql.where);
    bind_filter(*query, sweep_id, filter);
    while (query->step()) matching.push_back(query->column_uint64(0));
  }
  std::sort(matching.begin(), matching.end());
  PageOf<PointRow> result;
  result.total = matching.size();
  const std::uint64_t first = std::min<std::uint64_t>(page.offset, matching.size());
  const std::uint64_t last = first + std::min<std::uint64_t>(page.limit, matching.size() - first);
  auto query = connection.prepare(std::string("SELECT ") + kPointColumns +
                                  " FROM sweep_points WHERE sweep_id = ?1 AND point_index = ?2");
  for (std::uint64_t i = first; i < last; ++i) {
    query->bind(1, sweep_id).bind(2, matching[i]);
    if (query->step()) result.items.push_back(read_point(*query));
    query->reset();
  }
  return result;
}

}  // namespace

std::optional<SweepRow> SqliteStore::sweep(std::int64_t id) {
  auto connection = impl_->pool.acquire();
  return read_by_id<SweepRow>(*connection, "sweeps", kSweepColumns, id, read_sweep);
}

PageOf<SweepRow> SqliteStore::sweeps(std::optional<State> state, Page page,
                                     std::int64_t study_id) {
  auto connection = impl_->pool.acquire();
  // Users' sweeps (0), or one study's evaluation grids (store.hpp, study_sweep).
  return read_page<SweepRow>(*connection, "sweeps", kSweepColumns, state, page, read_sweep,
                             Scope{"study_id", study_id});
}

PageOf<PointRow> SqliteStore::points(std::int64_t sweep_id, const PointFilter& filter, Page page) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction snapshot(*connection, sqlite::Transaction::Mode::Deferred);
  PageOf<PointRow> result;
  const auto sweep = read_by_id<SweepRow>(*connection, "sweeps", kSweepColumns, sweep_id, read_sweep);
  if (!sweep) return result;

  PointFilter effective = filter;
  bool use_state_index = false;
  if (filter.state && filters_beyond_state(filter)) {
    // Count the other filters' candidates from their index alone, then test
    // the state on the smaller set: those candidates or the state's points
    // (known from the counters). Candidates = every point: the other filters
    // do not narrow and the state alone answers from its index.
    PointFilter others = filter;
    others.state.reset();
    const std::uint64_t candidates =
        count_matching(*connection, sweep_id, others, filter_sql(others, false));
    if (candidates == 0) return result;
    if (candidates == sweep->counts.total()) {
      effective = PointFilter{};
      effective.state = filter.state;
    } else {
      use_state_index = count_in_state(sweep->counts, *filter.state) < candidates;
    }
  }
  const FilterSql sql = filter_sql(effective, use_state_index);

  if (effective.state && filters_beyond_state(effective)) {
    result = page_of_candidates(*connection, sweep_id, effective, sql, page);
  } else {
    result.items = page_in_index_order(*connection, sweep_id, effective, sql, page);
    if (!filters_beyond_state(effective)) {
      // The sweep's counters answer in O(1).
      result.total =
          effective.state ? count_in_state(sweep->counts, *effective.state) : sweep->counts.total();
    } else {
      result.total = count_matching(*connection, sweep_id, effective, sql);
    }
  }
  snapshot.commit();
  return result;
}

void SqliteStore::visit_finished_points(std::int64_t sweep_id,
                                        const std::function<void(const PointRow&)>& visit) {
  auto connection = impl_->pool.acquire();
  // One read transaction: the points come from one snapshot however long the visit takes.
  sqlite::Transaction snapshot(*connection, sqlite::Transaction::Mode::Deferred);
  auto query = connection->prepare(std::string("SELECT ") + kPointColumns +
                                   " FROM sweep_points WHERE sweep_id = ?1 "
                                   "AND state IN ('succeeded', 'failed') ORDER BY point_index");
  query->bind(1, sweep_id);
  while (query->step()) visit(read_point(*query));
  snapshot.commit();
}

}  // namespace floatarm::server::store
