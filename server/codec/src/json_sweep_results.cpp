#include "floatarm/server/codec/json_sweep_results.hpp"

#include <cmath>
#include <sstream>

#include "floatarm/server/codec/csv.hpp"

namespace floatarm::server::codec {
namespace {


Json summary_to_json(const study::Summary& s) {
  Json out = Json::object();
  out["count"] = s.count;
  out["mean"] = number_or_null(s.mean);
  out["median"] = number_or_null(s.median);
  out["p90"] = number_or_null(s.p90);
  out["max"] = number_or_null(s.max);
  return out;
}

Json group_to_json(const study::GroupAggregate& g) {
  Json out = Json::object();
  out["points"] = g.points;
  out["failed"] = g.failed;
  out["reached"] = g.reached;
  out["share_reached"] = number_or_null(g.share_reached);
  out["first_error_m"] = summary_to_json(g.first_error_m);
  out["final_error_m"] = summary_to_json(g.final_error_m);
  out["mean_servos"] = number_or_null(g.mean_servos);
  out["mean_num_updates"] = number_or_null(g.mean_num_updates);
  out["mean_energy_J"] = number_or_null(g.mean_energy_J);
  return out;
}

}  // namespace

Json aggregates_to_json(const study::SweepAggregates& a) {
  Json out = Json::object();
  out["overall"] = group_to_json(a.overall);
  Json axes = Json::array();
  for (const study::AxisAggregate& axis : a.axes) {
    Json values = Json::array();
    for (const study::AxisValueAggregate& v : axis.values) {
      Json value = Json::object();
      value["coordinate"] = v.coordinate;
      value["label"] = v.label;
      value["value"] = number_or_null(v.value);
      value["aggregate"] = group_to_json(v.aggregate);
      values.push_back(std::move(value));
    }
    Json entry = Json::object();
    entry["axis"] = axis.axis;
    entry["values"] = std::move(values);
    axes.push_back(std::move(entry));
  }
  out["axes"] = std::move(axes);
  Json tables = Json::array();
  for (const study::TargetTable& t : a.tables) {
    Json table = Json::object();
    table["label"] = t.label;
    table["mass_ratio"] = number_or_null(t.mass_ratio);
    table["x_m"] = t.x_m;
    table["y_m"] = t.y_m;
    Json cells = Json::array();
    for (const study::TableCell& c : t.cells) {
      if (!c.present) {
        cells.push_back(nullptr);
        continue;
      }
      Json cell = Json::object();
      cell["point_index"] = c.point_index;
      cell["failed"] = c.failed;
      if (c.failed) cell["error"] = c.error;
      Json errors = Json::array();
      for (double e : c.errors_cm) errors.push_back(number_or_null(e));
      cell["errors_cm"] = std::move(errors);
      cell["termination"] = core::to_string(c.termination);
      cells.push_back(std::move(cell));
    }
    table["cells"] = std::move(cells);
    tables.push_back(std::move(table));
  }
  out["tables"] = std::move(tables);
  return out;
}

std::string errors_text(const std::vector<double>& errors_cm) {
  std::string text;
  for (std::size_t i = 0; i < errors_cm.size(); ++i) {
    if (i) text += ':';
    text += format_number(errors_cm[i]);
  }
  return text;
}

std::string result_csv_cells(const core::ScenarioResult& r) {
  return core::to_string(r.termination) + ',' + errors_text(r.errors_cm()) + ',' +
         format_number(r.final_error_m) + ',' + std::to_string(r.servos()) + ',' +
         std::to_string(r.num_updates) + ',' + format_number(r.energy_J);
}

Json point_to_json(const study::SweepGrid& grid, const study::PointResult& p) {
  Json out = Json::object();
  out["index"] = p.point.index;
  out["mass_ratio"] = number_or_null(p.point.mass_ratio);
  out["target_m"] = Json::array({p.point.target_m.x(), p.point.target_m.y(), p.point.target_m.z()});
  out["schedule_index"] = p.point.schedule_index;
  Json fields = Json::object();
  for (std::size_t i = 0; i < grid.spec().axes.fields.size() && i < p.point.field_values.size(); ++i) {
    fields[grid.spec().axes.fields[i].path] = p.point.field_values[i];
  }
  out["fields"] = std::move(fields);
  out["failed"] = p.failed;
  if (p.failed) {
    out["error"] = p.error;
    out["error_field"] = p.error_field;
    return out;
  }
  out["termination"] = core::to_string(p.result.termination);
  Json errors = Json::array();
  for (double e : p.result.errors_cm()) errors.push_back(number_or_null(e));
  out["errors_cm"] = std::move(errors);
  out["final_error_m"] = number_or_null(p.result.final_error_m);
  out["servos"] = p.result.servos();
  out["num_updates"] = p.result.num_updates;
  out["energy_J"] = number_or_null(p.result.energy_J);
  out["wall_time_s"] = p.wall_time_s;
  return out;
}

std::string points_csv(const study::SweepGrid& grid, const std::vector<study::PointResult>& points) {
  std::ostringstream out;
  out << "index,mass_ratio,target_x_m,target_y_m,target_z_m,schedule_index";
  for (const study::FieldAxis& f : grid.spec().axes.fields) out << ',' << csv_field(f.path);
  out << ",failed,termination,errors_cm,final_error_m,servos,num_updates,energy_J,error\n";
  for (const study::PointResult& p : points) {
    out << p.point.index << ',' << format_number(p.point.mass_ratio) << ','
        << format_number(p.point.target_m.x()) << ',' << format_number(p.point.target_m.y()) << ','
        << format_number(p.point.target_m.z()) << ',' << p.point.schedule_index;
    for (double v : p.point.field_values) out << ',' << format_number(v);
    if (p.failed) {
      out << ",1,,,,,,," << csv_field(p.error) << '\n';
      continue;
    }
    out << ",0," << result_csv_cells(p.result) << ",\n";
  }
  return out.str();
}


}  // namespace floatarm::server::codec
