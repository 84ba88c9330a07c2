// `floatarm bound`: how good can a schedule be (issue 14 §6,
// study/schedule_bound.hpp). For every scenario of a grid, the best
// first-movement error found with n free update instants, each compared
// coefficient set's regret against it, and the heuristic family fitted to
// that scenario alone; per mass ratio on stdout, everything with --output-json.

#include <cstdio>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "errors.hpp"
#include "floatarm/server/codec/json_schedule_bound.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/study/schedule_bound.hpp"
#include "floatarm/study/sweep_runner.hpp"
#include "input_output.hpp"
#include "progress_bar.hpp"

namespace floatarm::server::cli {
namespace {

using codec::Json;

std::string summary_text(const study::ScheduleBoundSpec& spec, const study::ScheduleBoundResult& r) {
  std::ostringstream out;
  char line[320];
  std::snprintf(line, sizeof line, "scenarios: %zu, %llu scenario runs in %.1f s%s\n", r.scenarios.size(),
                static_cast<unsigned long long>(r.runs), r.wall_time_s, r.cancelled ? " (cancelled)" : "");
  out << line;
  for (const study::MassRatioBound& m : r.by_mass_ratio) {
    if (m.mass_ratio_low < m.mass_ratio_high) {
      std::snprintf(line, sizeof line, "R_M %.3g-%.3g (%llu scenarios, %llu left out)",
                    m.mass_ratio_low, m.mass_ratio_high, static_cast<unsigned long long>(m.scenarios),
                    static_cast<unsigned long long>(m.excluded_scenarios));
    } else {
      std::snprintf(line, sizeof line, "R_M = %g (%llu scenarios, %llu left out)", m.mass_ratio,
                    static_cast<unsigned long long>(m.scenarios), static_cast<unsigned long long>(m.excluded_scenarios));
    }
    out << line << ": first-movement error, mean, cm\n";
    if (m.excluded_scenarios > 0) {
      out << "  (left out: a set's first movement ended early there, its error a penalty)\n";
    }
    std::snprintf(line, sizeof line, "  no update %24.3f\n", 100 * m.mean_no_update_error_m);
    out << line;
    for (std::size_t i = 0; i < m.num_updates.size(); ++i) {
      std::snprintf(line, sizeof line, "  best with at most %3d updates %6.3f\n", m.num_updates[i],
                    100 * m.mean_best_error_m[i]);
      out << line;
    }
    for (const study::ComparedSummary& c : m.compared) {
      std::snprintf(line, sizeof line,
                    "  %-12s %6.3f at NUM_u %.1f; regret %.3f (max %.3f, %.0f %% of its error)\n",
                    c.name.c_str(), 100 * c.mean_error_m, c.mean_num_updates, 100 * c.mean_regret_m,
                    100 * c.max_regret_m, 100 * c.mean_relative_regret);
      out << line;
    }
    if (m.mean_family_error_m) {
      std::snprintf(line, sizeof line,
                    "  %-12s %6.3f at NUM_u %.1f; the family's shape leaves %.3f to free instants\n",
                    "family fit", 100 * *m.mean_family_error_m, *m.mean_family_num_updates,
                    100 * *m.mean_family_shape_gap_m);
      out << line;
    }
  }
  (void)spec;
  return out.str();
}

int run(const ParsedArguments& args) {
  const codec::ScheduleBoundDocument document =
      codec::schedule_bound_document_from_json(read_json(args.positionals()[0]));
  const std::uint64_t cost = study::schedule_bound_cost(document.bound);
  if (args.flag("--cost")) {
    char line[160];
    std::snprintf(line, sizeof line, "scenario runs: at most %llu (limit max_runs %llu)\n",
                  static_cast<unsigned long long>(cost), static_cast<unsigned long long>(document.bound.max_runs));
    write_text(std::nullopt, line);
    return kExitOk;
  }
  ProgressBar bar("scenarios");
  study::ScheduleBoundOptions options;
  options.threads = study::resolve_threads(document.threads);
  options.progress = [&](std::uint64_t done, std::uint64_t total) {
    bar.update(static_cast<long>(done), static_cast<long>(total));
  };
  const study::ScheduleBoundResult result = study::schedule_bound(document.bound, options);
  bar.finish();
  if (const auto json_file = args.value("--output-json")) {
    Json out = codec::schedule_bound_result_to_json(result);
    out["spec"] = codec::schedule_bound_spec_to_json(document.bound);
    write_text(json_file, codec::format_json(out));
  }
  write_text(std::nullopt, summary_text(document.bound, result));
  return result.cancelled || result.scenarios.empty() ? kExitFailure : kExitOk;
}

constexpr OptionSpec kOptions[] = {
    {"--output-json", "FILE", "write every scenario's bests, regrets and family fit, and the means, to FILE"},
    {"--cost", "", "print how many scenario runs the bound can take, and do not run it"},
};

}  // namespace

const Command& bound_command() {
  static const Command command{
      "bound",
      "the best first-movement error any update schedule reaches, and the formulas' regret against it",
      "bound [--output-json FILE] [--cost] <bound.json>",
      "Reads a bound document (docs/study.md, \"How good can a schedule be\": a grid, the\n"
      "numbers of updates to search, the coefficient sets to compare), and for each scenario\n"
      "of the grid optimises the first movement's update instants themselves (n free instants\n"
      "for each n), runs each compared set's heuristic, and fits the heuristic's nine\n"
      "coefficients to that scenario alone. Prints, per mass ratio, the best error found with\n"
      "at most n updates and each set's regret (its error minus the best with as many\n"
      "updates); --output-json writes every scenario. The searches are local: a regret is a\n"
      "lower bound on the true one. Progress on stderr.\n"
      "Exit code 0 when it ran, 1 when cancelled, 2 for bad input.",
      kOptions,
      1,
      run};
  return command;
}

}  // namespace floatarm::server::cli
