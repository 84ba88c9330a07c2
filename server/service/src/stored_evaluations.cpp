#include "floatarm/server/service/stored_evaluations.hpp"

#include <cmath>
#include <limits>

#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/codec/json_study.hpp"

namespace floatarm::server::service {
namespace {

using codec::Json;

using codec::number_or_null;
double number_or_nan(const Json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>()
                                               : std::numeric_limits<double>::quiet_NaN();
}

std::string components_json(const study::ObjectiveComponents& c) {
  return Json({{"error_m", number_or_null(c.error_m)},
               {"mean_num_updates", number_or_null(c.mean_num_updates)},
               {"mean_energy_J", number_or_null(c.mean_energy_J)},
               {"mean_servos", number_or_null(c.mean_servos)},
               {"points", c.points},
               {"failed_points", c.failed_points},
               {"unfinished_points", c.unfinished_points},
               {"reached_points", c.reached_points}})
      .dump();
}

study::ObjectiveComponents components_from(const std::string& text) {
  study::ObjectiveComponents c;
  if (text.empty()) return c;
  const Json j = Json::parse(text);
  c.error_m = number_or_nan(j, "error_m");
  c.mean_num_updates = number_or_nan(j, "mean_num_updates");
  c.mean_energy_J = number_or_nan(j, "mean_energy_J");
  c.mean_servos = number_or_nan(j, "mean_servos");
  c.points = j.value("points", std::uint64_t{0});
  c.failed_points = j.value("failed_points", std::uint64_t{0});
  c.unfinished_points = j.value("unfinished_points", std::uint64_t{0});
  c.reached_points = j.value("reached_points", std::uint64_t{0});
  return c;
}

// Doubles are written with 17 significant digits, so the replay's bit-for-bit
// comparison of coefficients holds after a round trip through the text.
std::string coefficients_json(const std::vector<double>& values) { return Json(values).dump(); }

study::EvaluationRecord record_from(const store::EvaluationRow& row) {
  study::EvaluationRecord record;
  record.index = row.index;
  record.phase = row.phase;
  record.coefficients = Json::parse(row.coefficients_json).get<std::vector<double>>();
  record.objective = row.objective;
  record.components = components_from(row.components_json);
  record.wall_time_s = row.wall_time_s;
  record.failed = row.failed;
  record.message = row.message;
  return record;
}

}  // namespace

std::optional<study::EvaluationRecord> best_of(const std::vector<study::EvaluationRecord>& records) {
  std::optional<study::EvaluationRecord> best;
  for (const study::EvaluationRecord& r : records) {
    if (!r.failed && std::isfinite(r.objective) && (!best || r.objective < best->objective)) best = r;
  }
  return best;
}

StoredEvaluations::StoredEvaluations(store::Store& store, std::int64_t study_id,
                                     std::vector<study::Coefficient> names)
    : store_(store), study_id_(study_id), names_(std::move(names)) {}

std::vector<study::EvaluationRecord> StoredEvaluations::load() {
  std::vector<study::EvaluationRecord> records;
  for (const store::EvaluationRow& row : store_.evaluations(study_id_)) records.push_back(record_from(row));
  best_ = best_of(records);
  return records;
}

void StoredEvaluations::consider_best(const study::EvaluationRecord& record) {
  if (!record.failed && std::isfinite(record.objective) && (!best_ || record.objective < best_->objective)) {
    best_ = record;
  }
}

void StoredEvaluations::append(const study::EvaluationRecord& record) {
  consider_best(record);
  store::EvaluationRow row;
  row.index = record.index;
  row.phase = record.phase;
  row.coefficients_json = coefficients_json(record.coefficients);
  row.objective = record.objective;
  row.components_json = components_json(record.components);
  row.wall_time_s = record.wall_time_s;
  row.failed = record.failed;
  row.message = record.message;
  std::optional<double> best_objective;
  std::string best_json;
  if (best_) {
    best_objective = best_->objective;
    best_json = codec::evaluation_to_json(*best_, names_).dump();
  }
  store_.append_evaluation(study_id_, row, best_objective, best_json);
}

void StoredEvaluations::discard_from(std::uint64_t index) {
  store_.discard_evaluations_from(study_id_, index);
  load();  // the best among what is left
}

}  // namespace floatarm::server::service
