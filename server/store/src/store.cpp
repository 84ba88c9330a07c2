// What every backend shares: the calls written over the others, and the
// choice of backend by location.
#include "floatarm/server/store/store.hpp"

#include <limits>
#include <optional>
#include <utility>

#include "floatarm/server/store/sqlite_store.hpp"
#ifdef FLOATARM_WITH_POSTGRESQL
#include "floatarm/server/store/postgres_store.hpp"
#endif

namespace floatarm::server::store {

std::int64_t Store::insert_job(const std::string& spec_json) {
  return *admit_job(spec_json, std::numeric_limits<std::uint64_t>::max()).id;
}

std::int64_t Store::insert_sweep(const std::string& spec_json,
                                 const std::vector<NewPoint>& points) {
  return *admit_sweep(spec_json, points, std::numeric_limits<std::uint64_t>::max()).id;
}

PageOf<SweepRow> Store::sweeps(std::optional<State> state, Page page) {
  return sweeps(state, page, 0);
}

std::int64_t Store::insert_study(const std::string& spec_json, std::uint64_t maxeval) {
  return *admit_study(spec_json, maxeval, std::numeric_limits<std::uint64_t>::max()).id;
}

std::vector<EvaluationRow> Store::evaluations(std::int64_t study_id) {
  return evaluations_after(study_id, -1, std::numeric_limits<std::uint64_t>::max());
}

std::vector<std::int64_t> Store::sweeps_with_queued_points() {
  std::vector<std::int64_t> ids;
  for (const QueuedSweep& sweep : queued_sweeps()) ids.push_back(sweep.id);
  return ids;
}

std::optional<PointRow> Store::claim_point(std::int64_t sweep_id, const std::string& worker) {
  std::vector<PointRow> claimed = claim_points(sweep_id, worker, 1);
  if (claimed.empty()) return std::nullopt;
  return std::move(claimed.front());
}

std::vector<PointRow> Store::finished_points(std::int64_t sweep_id) {
  std::vector<PointRow> rows;
  visit_finished_points(sweep_id, [&](const PointRow& row) { rows.push_back(row); });
  return rows;
}

bool postgresql_supported() {
#ifdef FLOATARM_WITH_POSTGRESQL
  return true;
#else
  return false;
#endif
}

std::unique_ptr<Store> open_store(const std::string& location, const StoreOptions& options) {
  const StoreLocation parsed = parse_store_location(location);
#ifdef FLOATARM_WITH_POSTGRESQL
  if (parsed.kind == StoreLocation::Kind::Postgresql) {
    return std::make_unique<PostgresStore>(parsed, options);
  }
#endif
  return std::make_unique<SqliteStore>(parsed.text, options);
}

}  // namespace floatarm::server::store
