// What every backend shares: the calls written over the others, and the
// choice of backend by location.
#include "floatarm/server/store/store.hpp"

#include <limits>

#include "floatarm/server/store/sqlite_store.hpp"

namespace floatarm::server::store {

std::int64_t Store::insert_job(const std::string& spec_json) {
  return *admit_job(spec_json, std::numeric_limits<std::uint64_t>::max()).id;
}

std::int64_t Store::insert_sweep(const std::string& spec_json,
                                 const std::vector<NewPoint>& points) {
  return *admit_sweep(spec_json, points, std::numeric_limits<std::uint64_t>::max()).id;
}

std::int64_t Store::insert_study(const std::string& spec_json, std::uint64_t maxeval) {
  return *admit_study(spec_json, maxeval, std::numeric_limits<std::uint64_t>::max()).id;
}

std::vector<EvaluationRow> Store::evaluations(std::int64_t study_id) {
  return evaluations_after(study_id, -1, std::numeric_limits<std::uint64_t>::max());
}

std::vector<PointRow> Store::finished_points(std::int64_t sweep_id) {
  std::vector<PointRow> rows;
  visit_finished_points(sweep_id, [&](const PointRow& row) { rows.push_back(row); });
  return rows;
}

std::unique_ptr<Store> open_store(const std::string& location) {
  return std::make_unique<SqliteStore>(location);
}

}  // namespace floatarm::server::store
