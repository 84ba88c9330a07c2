// `floatarm sweep`: a grid of scenarios on the thread pool, with progress, as
// CSV (one row per point) and JSON (the aggregates and the points).

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "errors.hpp"
#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/csv.hpp"
#include "floatarm/server/codec/json_schedule.hpp"
#include "floatarm/server/codec/json_sweep.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/study/aggregates.hpp"
#include "floatarm/study/sweep_grid.hpp"
#include "floatarm/study/sweep_runner.hpp"
#include "input_output.hpp"
#include "progress_bar.hpp"

namespace floatarm::server::cli {
namespace {

using codec::Json;

Json number_or_null(double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); }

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
    text += codec::format_number(errors_cm[i]);
  }
  return text;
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

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

std::string points_csv(const study::SweepGrid& grid, const std::vector<study::PointResult>& points) {
  std::ostringstream out;
  out << "index,mass_ratio,target_x_m,target_y_m,target_z_m,schedule_index";
  for (const study::FieldAxis& f : grid.spec().axes.fields) out << ',' << csv_field(f.path);
  out << ",failed,termination,errors_cm,final_error_m,servos,num_updates,energy_J,error\n";
  for (const study::PointResult& p : points) {
    out << p.point.index << ',' << codec::format_number(p.point.mass_ratio) << ','
        << codec::format_number(p.point.target_m.x()) << ',' << codec::format_number(p.point.target_m.y()) << ','
        << codec::format_number(p.point.target_m.z()) << ',' << p.point.schedule_index;
    for (double v : p.point.field_values) out << ',' << codec::format_number(v);
    if (p.failed) {
      out << ",1,,,,,,," << csv_field(p.error) << '\n';
      continue;
    }
    out << ",0," << core::to_string(p.result.termination) << ',' << errors_text(p.result.errors_cm()) << ','
        << codec::format_number(p.result.final_error_m) << ',' << p.result.servos() << ','
        << p.result.num_updates << ',' << codec::format_number(p.result.energy_J) << ",\n";
  }
  return out.str();
}

std::string cm(const study::Summary& s) {
  if (s.count == 0) return "-";
  char text[160];
  std::snprintf(text, sizeof text, "mean %.3g, median %.3g, p90 %.3g, max %.3g cm (%zu points)", 100 * s.mean,
                100 * s.median, 100 * s.p90, 100 * s.max, s.count);
  return text;
}

std::string summary_text(const study::SweepResult& r, const study::SweepAggregates& a) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "points: %llu of %llu done, %llu failed, in %.1f s\n",
                static_cast<unsigned long long>(r.done), static_cast<unsigned long long>(r.total),
                static_cast<unsigned long long>(r.failed), r.wall_time_s);
  out << line;
  const study::GroupAggregate& g = a.overall;
  std::snprintf(line, sizeof line, "reached: %llu (%.1f %%)\n", static_cast<unsigned long long>(g.reached),
                100 * g.share_reached);
  out << line;
  out << "error after movement 1: " << cm(g.first_error_m) << '\n';
  out << "final error: " << cm(g.final_error_m) << '\n';
  std::snprintf(line, sizeof line, "mean servos %.3g, NUM_u %.3g, EN_j %.3g J\n", g.mean_servos,
                g.mean_num_updates, g.mean_energy_J);
  out << line;
  return out.str();
}

class BarProgress final : public study::SweepProgressSink {
 public:
  explicit BarProgress(ProgressBar& bar) : bar_(bar) {}
  void on_progress(const study::SweepProgress& p) override {
    bar_.update(static_cast<long>(p.done), static_cast<long>(p.total));
  }

 private:
  ProgressBar& bar_;
};

unsigned parse_threads(const std::string& text) {
  try {
    std::size_t used = 0;
    const unsigned long n = std::stoul(text, &used);
    if (used == text.size() && n >= 1 && n <= 4096 && text[0] != '-') return static_cast<unsigned>(n);
  } catch (const std::exception&) {
  }
  throw UsageError("--threads: must be an integer in [1, 4096] (got \"" + text + "\")");
}

int run(const ParsedArguments& args) {
  codec::SweepDocument document = codec::sweep_document_from_json(read_json(args.positionals()[0]));
  if (const auto threads = args.value("--threads")) document.threads = parse_threads(*threads);
  const study::SweepGrid grid(document.sweep);

  ProgressBar bar("sweep");
  BarProgress progress(bar);
  study::SweepOptions options;
  options.threads = study::resolve_threads(document.threads);
  options.progress = &progress;
  const study::SweepResult result = study::run_sweep(grid, options);
  bar.finish();
  const study::SweepAggregates aggregates = study::aggregate(grid, result.points);

  if (const auto csv = args.value("--output-csv")) write_text(csv, points_csv(grid, result.points));
  const auto json_file = args.value("--output-json");
  if (json_file) {
    Json out = Json::object();
    out["total"] = result.total;
    out["done"] = result.done;
    out["failed"] = result.failed;
    out["threads"] = options.threads;
    out["wall_time_s"] = result.wall_time_s;
    out["aggregates"] = aggregates_to_json(aggregates);
    Json points = Json::array();
    for (const study::PointResult& p : result.points) points.push_back(point_to_json(grid, p));
    out["points"] = std::move(points);
    write_text(json_file, codec::format_json(out));
  }
  write_text(std::nullopt, summary_text(result, aggregates));
  return result.failed > 0 ? kExitFailure : kExitOk;
}

constexpr OptionSpec kOptions[] = {
    {"--output-json", "FILE", "write the aggregates and every point as JSON to FILE"},
    {"--output-csv", "FILE", "write one CSV row per point to FILE"},
    {"--threads", "N", "worker threads (default: the spec's \"threads\", else one per core)"},
};

}  // namespace

const Command& sweep_command() {
  static const Command command{
      "sweep",
      "run a grid of scenarios (mass ratios x targets x schedules x fields) on a thread pool",
      "sweep [--output-json FILE] [--output-csv FILE] [--threads N] <sweep.json>",
      "Reads a sweep (docs/sweep-format.md: a base scenario and axes), refuses it before\n"
      "running when it is invalid or has more points than max_points, runs every point on\n"
      "a pool of threads with progress on stderr, and prints the counts and the overall\n"
      "aggregates. --output-csv writes one row per point (axis values, termination, the\n"
      "error after each movement, final error, servos, NUM_u, EN_j); --output-json the\n"
      "aggregates (overall, per axis value, the paper's target tables) and the points.\n"
      "Exit code 0 when every point ran, 1 when some point failed, 2 for bad input.",
      kOptions,
      1,
      run};
  return command;
}

}  // namespace floatarm::server::cli
