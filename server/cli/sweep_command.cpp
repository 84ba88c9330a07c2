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
#include "floatarm/server/codec/json_sweep_results.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/study/aggregates.hpp"
#include "floatarm/study/sweep_grid.hpp"
#include "floatarm/study/sweep_runner.hpp"
#include "input_output.hpp"
#include "progress_bar.hpp"

namespace floatarm::server::cli {
namespace {

using codec::Json;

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

  if (const auto csv = args.value("--output-csv")) write_text(csv, codec::points_csv(grid, result.points));
  const auto json_file = args.value("--output-json");
  if (json_file) {
    Json out = Json::object();
    out["total"] = result.total;
    out["done"] = result.done;
    out["failed"] = result.failed;
    out["threads"] = options.threads;
    out["wall_time_s"] = result.wall_time_s;
    out["aggregates"] = codec::aggregates_to_json(aggregates);
    Json points = Json::array();
    for (const study::PointResult& p : result.points) points.push_back(codec::point_to_json(grid, p));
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
