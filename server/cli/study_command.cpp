// `floatarm study`: an NLopt refit of the §9.1 heuristic's coefficients over a
// training sweep, compared with the paper's on training and validation.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "errors.hpp"
#include "floatarm/server/codec/csv.hpp"
#include "floatarm/server/codec/json_study.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/study/algorithm_comparison.hpp"
#include "floatarm/study/evaluation_store.hpp"
#include "floatarm/study/metrics.hpp"
#include "floatarm/study/study.hpp"
#include "input_output.hpp"
#include "progress_bar.hpp"
#include "retune_report_writer.hpp"
#include "study_report.hpp"

namespace floatarm::server::cli {
namespace {

using codec::Json;

class Progress final : public study::StudyObserver {
 public:
  // `bests`: print each new best evaluation too.
  Progress(std::vector<study::Coefficient> names, long maxeval, bool bests = true)
      : names_(std::move(names)), maxeval_(maxeval), bests_(bests), bar_("study"),
        terminal_(isatty(STDERR_FILENO) == 1) {}

  void on_evaluation(const study::EvaluationRecord& record, const study::EvaluationRecord* best) override {
    ++done_;
    if (bests_ && best != nullptr && best->index == record.index) {
      std::string line = terminal_ ? "\r\033[K" : "";
      char text[64];
      std::snprintf(text, sizeof text, "evaluation %llu: best so far J = %.6g (",
                    static_cast<unsigned long long>(record.index + 1), best->objective);
      line += text;
      for (std::size_t i = 0; i < names_.size() && i < best->coefficients.size(); ++i) {
        line += (i ? ", " : "") + std::string(study::to_string(names_[i])) + " = " +
                codec::format_number(best->coefficients[i]);
      }
      line += ")\n";
      std::fputs(line.c_str(), stderr);
    }
    bar_.update(done_, std::max(done_, maxeval_));
  }

  void finish() { bar_.finish(); }
  // A line above the bar (the bar redraws on the next update).
  void say(const std::string& text) {
    std::fputs(((terminal_ ? "\r\033[K" : "") + text).c_str(), stderr);
    bar_.update(done_, std::max(done_, maxeval_));
  }

 private:
  std::vector<study::Coefficient> names_;
  long maxeval_;
  bool bests_;
  long done_ = 0;
  ProgressBar bar_;
  bool terminal_;
};

// One row per evaluation: the coefficients, the objective, every metric of
// the evaluation vector (metrics.hpp), the counts, and each constraint's g_j.
std::string evaluations_csv(const std::vector<study::EvaluationRecord>& records,
                            const std::vector<study::Coefficient>& names, std::size_t constraints) {
  std::ostringstream out;
  out << "index,phase";
  for (study::Coefficient c : names) out << ',' << study::to_string(c);
  out << ",objective,error_m";
  for (const study::MetricInfo& m : study::kMetricTable) out << ',' << m.name;
  out << ",points,failed_points,unfinished_points,reached_points";
  for (std::size_t j = 0; j < constraints; ++j) out << ",constraint_" << j;
  out << ",feasible,wall_time_s,failed,message\n";
  for (const study::EvaluationRecord& r : records) {
    out << r.index << ',' << r.phase;
    for (std::size_t i = 0; i < names.size(); ++i) {
      out << ',' << (i < r.coefficients.size() ? codec::format_number(r.coefficients[i]) : "");
    }
    const study::ObjectiveComponents& c = r.components;
    std::string message = r.message;
    for (char& ch : message) {
      if (ch == '\n' || ch == ',') ch = ' ';
      if (ch == '"') ch = '\'';
    }
    out << ',' << codec::format_number(r.objective) << ',' << codec::format_number(c.error_m);
    for (const study::MetricInfo& m : study::kMetricTable) out << ',' << codec::format_number(c.*m.member);
    out << ',' << c.points << ',' << c.failed_points << ',' << c.unfinished_points << ',' << c.reached_points;
    for (std::size_t j = 0; j < constraints; ++j) {
      out << ',' << (j < r.constraint_violations.size() ? codec::format_number(r.constraint_violations[j]) : "");
    }
    out << ',' << (r.feasible ? 1 : 0) << ',' << codec::format_number(r.wall_time_s) << ','
        << (r.failed ? 1 : 0) << ',' << message << '\n';
  }
  return out.str();
}

std::string report_line(const char* label, const std::optional<study::ObjectiveReport>& report) {
  if (!report) return "";
  char text[200];
  if (report->failed) {
    std::snprintf(text, sizeof text, "  %-20s failed: %s\n", label, report->message.c_str());
  } else {
    const study::ObjectiveComponents& c = report->value.components;
    std::snprintf(text, sizeof text, "  %-20s J = %.6g (error %.3g cm, %llu/%llu reached)\n", label,
                  report->value.value, 100 * c.error_m, static_cast<unsigned long long>(c.reached_points),
                  static_cast<unsigned long long>(c.points));
  }
  return text;
}

// Each constraint, its resolved threshold, and g_j at the paper's and the
// fitted coefficients on training (feasible when <= 0).
std::string constraints_text(const study::StudyResult& r) {
  if (r.constraints.empty()) return "";
  std::ostringstream out;
  out << "constraint                          threshold    g paper      g fitted\n";
  const auto g = [](const std::optional<study::ObjectiveReport>& report, std::size_t j) {
    return report && j < report->constraint_violations.size() ? report->constraint_violations[j] : NAN;
  };
  for (std::size_t j = 0; j < r.constraints.size(); ++j) {
    const study::ConstraintSpec& c = r.constraints[j];
    const std::string name = std::string(study::to_string(c.metric)) + " " + study::to_string(c.sense);
    char line[256];
    std::snprintf(line, sizeof line, "  %-32s %12.6g %12.6g %12.6g\n", name.c_str(),
                  j < r.constraint_thresholds.size() ? r.constraint_thresholds[j] : NAN, g(r.paper_training, j),
                  g(r.fitted_training, j));
    out << line;
  }
  return out.str();
}

// A multi-objective study's front: its size and hypervolume, then each point.
std::string pareto_text(const study::StudyResult& r) {
  if (!r.pareto) return "";
  const study::ParetoResult& p = *r.pareto;
  std::ostringstream out;
  out << "pareto: " << study::to_string(p.method) << " over";
  for (study::Metric m : p.objectives) out << ' ' << study::to_string(m);
  out << ", " << p.runs.size() << " runs, a front of " << p.front.size() << " points\n";
  char line[256];
  std::snprintf(line, sizeof line, "hypervolume %.6g (the paper's point alone: %.6g), normalised by the paper's values, to the reference",
                p.hypervolume, p.paper_hypervolume);
  out << line;
  for (double v : p.reference) out << ' ' << codec::format_number(v);
  out << "\n  index";
  for (study::Metric m : p.objectives) out << "  " << study::to_string(m);
  out << (p.knee_index ? "  (* = the knee, the fitted point)\n" : "\n");
  // At most 30 rows on the terminal, spread along the front; --output-json has them all.
  const std::size_t shown = std::min<std::size_t>(p.front.size(), 30);
  for (std::size_t row = 0; row < shown; ++row) {
    const study::ParetoPoint& q = p.front[shown < 2 ? row : row * (p.front.size() - 1) / (shown - 1)];
    out << "  " << q.index;
    for (double v : q.objectives) out << "  " << codec::format_number(v);
    if (p.knee_index && *p.knee_index == q.index) out << "  *";
    out << '\n';
  }
  if (shown < p.front.size()) out << "  (" << shown << " of " << p.front.size() << " points; all in --output-json)\n";
  return out.str();
}

// A sensitivity study's indices: per metric and mass ratio, the coefficients
// in order of importance (mu* for Morris, the total index for Sobol).
std::string sensitivity_text(const study::StudyResult& r) {
  if (!r.sensitivity) return "";
  const study::SensitivityResult& s = *r.sensitivity;
  const bool morris = s.method == study::SensitivityMethod::Morris;
  std::ostringstream out;
  out << "sensitivity: " << study::to_string(s.method) << ", " << s.design_size << " grid evaluations; "
      << (morris ? "mu* (sigma)" : "total index [95 % interval], first order") << " per unit of each range:\n";
  for (const study::MetricSensitivity& m : s.indices) {
    out << "  " << study::to_string(m.metric);
    if (m.mass_ratio) out << ", R_M = " << codec::format_number(*m.mass_ratio);
    out << ':';
    if (!m.computed) {
      out << ' ' << m.message << '\n';
      continue;
    }
    std::vector<std::size_t> order(r.names.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto weight = [&](std::size_t i) { return morris ? m.morris.mu_star[i] : m.sobol.total[i].value; };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return weight(a) > weight(b); });
    char cell[160];
    for (std::size_t i : order) {
      if (morris) {
        std::snprintf(cell, sizeof cell, " %s %.3g (%.3g)", std::string(study::to_string(r.names[i])).c_str(),
                      m.morris.mu_star[i], m.morris.sigma[i]);
      } else {
        const study::SensitivityIndex& t = m.sobol.total[i];
        std::snprintf(cell, sizeof cell, " %s %.3f [%.3f, %.3f] %.3f", std::string(study::to_string(r.names[i])).c_str(),
                      t.value, t.low, t.high, m.sobol.first_order[i].value);
      }
      out << cell;
    }
    out << '\n';
  }
  return out.str();
}

// "R_M = 25", or "R_M 3.1-8.7" (3 digits) for a band of random mass ratios (mass_ratio_groups.hpp).
std::string mass_ratio_label(double mass_ratio, double low, double high) {
  if (low < high) {
    char text[64];
    std::snprintf(text, sizeof text, "R_M %.3g-%.3g", low, high);
    return text;
  }
  return "R_M = " + codec::format_number(mass_ratio);
}

// The changes from the paper's to the fitted coefficients, each with its
// 95 % paired bootstrap interval and what it allows one to say.
std::string changes_text(const char* grid, const std::vector<study::ChangeEstimate>& changes) {
  std::ostringstream out;
  for (const study::ChangeEstimate& c : changes) {
    char line[256];
    const std::string where =
        c.mass_ratio ? mass_ratio_label(*c.mass_ratio, c.mass_ratio_low, c.mass_ratio_high) : std::string("all");
    std::snprintf(line, sizeof line, "  %-10s %-14s %8.2f -> %8.2f cm: %+7.2f cm [%+.2f, %+.2f] %s (%llu scenarios)\n",
                  grid, where.c_str(), 100 * c.paper, 100 * c.fitted, 100 * c.difference, 100 * c.low, 100 * c.high,
                  study::to_string(c.verdict), static_cast<unsigned long long>(c.scenarios));
    out << line;
  }
  return out.str();
}

std::string summary_text(const study::StudyResult& r) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "result: %s after %llu evaluations (%llu failed) in %.1f s\n",
                std::string(study::to_string(r.result)).c_str(), static_cast<unsigned long long>(r.evaluations),
                static_cast<unsigned long long>(r.failed_evaluations), r.wall_time_s);
  out << line;
  if (r.infeasible_evaluations > 0) {
    out << r.infeasible_evaluations << " evaluations violated a constraint\n";
  }
  if (!r.message.empty()) out << "message: " << r.message << '\n';
  out << constraints_text(r) << pareto_text(r) << sensitivity_text(r);
  out << "coefficient      paper        fitted\n";
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    std::snprintf(line, sizeof line, "  %-10s %12.6g %12.6g\n", std::string(study::to_string(r.names[i])).c_str(),
                  study::paper_value(r.names[i]), i < r.fitted.size() ? r.fitted[i] : NAN);
    out << line;
  }
  out << "objective:\n"
      << report_line("training, paper", r.paper_training) << report_line("training, fitted", r.fitted_training)
      << report_line("validation, paper", r.paper_validation)
      << report_line("validation, fitted", r.fitted_validation);
  if (!r.training_changes.empty() || !r.validation_changes.empty()) {
    out << "change of the error, fitted - paper, with its 95 % paired bootstrap interval:\n"
        << changes_text("training", r.training_changes) << changes_text("validation", r.validation_changes);
  }
  if (!r.cross_validation.empty()) {
    out << "leave one mass ratio out: the evaluation chosen without it, its mean first-movement error there:\n";
    for (const study::HeldOutMassRatio& f : r.cross_validation) {
      char line[256];
      std::snprintf(line, sizeof line, "  %-14s evaluation %-5s %7.2f cm (paper %.2f cm, the best %.2f cm)\n",
                    mass_ratio_label(f.mass_ratio, f.mass_ratio_low, f.mass_ratio_high).c_str(),
                    f.chosen_index ? std::to_string(*f.chosen_index).c_str() : "none", 100 * f.chosen_error_m,
                    100 * f.paper_error_m, 100 * f.best_error_m);
      out << line;
    }
  }
  return out.str();
}

// What the study will cost, before it runs: its evaluations, each a run of
// the training grid, and the reports' four grids at the end.
std::string cost_text(const study::StudySpec& spec) {
  const std::uint64_t evaluations = study::max_evaluations(spec);
  const std::uint64_t points = study::point_count(spec.training);
  const std::uint64_t validation = spec.validation ? study::point_count(*spec.validation) : 0;
  std::ostringstream out;
  out << "evaluations: at most " << evaluations << " (" << (spec.sensitivity ? "the design's grids" : "maxeval")
      << "), each a run of the " << points << "-point training grid\n"
      << "scenarios: at most " << evaluations * points << " for the evaluations, plus " << 2 * (points + validation)
      << " for the reports (the paper's and the fitted coefficients on training and validation);"
      << " repeated coefficients come from the cache\n";
  return out.str();
}

// "BOBYQA,COBYLA,ISRES": the algorithms to compare, by the table's names.
std::vector<study::Algorithm> algorithms_named(const std::string& list, const char* option = "--compare") {
  std::vector<study::Algorithm> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    const std::string name = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto algorithm = study::algorithm_from_name(name);
    if (!algorithm) throw UsageError(std::string(option) + ": no algorithm named '" + name + "' (floatarm study --help lists them)");
    out.push_back(*algorithm);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// The comparison (issue 14 §1): one line per algorithm.
std::string comparison_text(const std::vector<study::AlgorithmComparison>& rows) {
  std::ostringstream out;
  out << "algorithm    result             best J     validation J  evaluations (failed, infeasible)  wall\n";
  for (const study::AlgorithmComparison& r : rows) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-10s %-17s %10.6g %12.6g   %5llu (%llu, %llu) %21.1f s\n",
                  std::string(study::to_string(r.algorithm)).c_str(), std::string(study::to_string(r.result)).c_str(),
                  r.best_objective.value_or(NAN), r.validation_objective.value_or(NAN),
                  static_cast<unsigned long long>(r.evaluations), static_cast<unsigned long long>(r.failed_evaluations),
                  static_cast<unsigned long long>(r.infeasible_evaluations), r.wall_time_s);
    out << line;
  }
  return out.str();
}

Json comparison_json(const std::vector<study::AlgorithmComparison>& rows) {
  Json out = Json::array();
  for (const study::AlgorithmComparison& r : rows) {
    out.push_back({{"algorithm", std::string(study::to_string(r.algorithm))},
                   {"result", std::string(study::to_string(r.result))},
                   {"message", r.message},
                   {"best_objective", r.best_objective ? Json(*r.best_objective) : Json(nullptr)},
                   {"validation_objective", r.validation_objective ? Json(*r.validation_objective) : Json(nullptr)},
                   {"evaluations", r.evaluations},
                   {"failed_evaluations", r.failed_evaluations},
                   {"infeasible_evaluations", r.infeasible_evaluations},
                   {"wall_time_s", r.wall_time_s},
                   {"fitted", r.fitted}});
  }
  return out;
}

// A non-negative integer option's value, or `fallback` when it is absent.
unsigned count_option(const ParsedArguments& args, const char* name, unsigned fallback, unsigned least) {
  const auto text = args.value(name);
  if (!text) return fallback;
  char* end = nullptr;
  const unsigned long value = std::strtoul(text->c_str(), &end, 10);
  if (text->empty() || *end != '\0' || (*text)[0] == '-' || value < least || value > 100000) {
    throw UsageError(std::string(name) + ": must be an integer in [" + std::to_string(least) + ", 100000] (got '" +
                     *text + "')");
  }
  return static_cast<unsigned>(value);
}

// The retune report's budgets (study::RetuneBudgets), from the --report-* options.
study::RetuneBudgets retune_budgets(const ParsedArguments& args) {
  study::RetuneBudgets budgets;
  if (const auto list = args.value("--report-compare")) budgets.algorithms = algorithms_named(*list, "--report-compare");
  budgets.morris_trajectories = count_option(args, "--report-morris", budgets.morris_trajectories, 2);
  budgets.bound_targets_per_mass_ratio =
      count_option(args, "--report-bound-targets", static_cast<unsigned>(budgets.bound_targets_per_mass_ratio), 0);
  if (args.value("--report-bound-maxeval")) {
    budgets.bound_maxeval = static_cast<int>(count_option(args, "--report-bound-maxeval", 0, 1));
    budgets.bound_family_maxeval = budgets.bound_maxeval + budgets.bound_maxeval / 2;  // the defaults' ratio, 40 : 60
  }
  return budgets;
}

constexpr const char* kRetuneBudgetOptions[] = {"--report-compare", "--report-morris", "--report-bound-targets",
                                                "--report-bound-maxeval"};

int run(const ParsedArguments& args) {
  const StudyRunClock clock;
  const codec::StudyDocument document = codec::study_document_from_json(read_json(args.positionals()[0]));
  for (const char* option : kRetuneBudgetOptions) {
    if (args.value(option) && (!args.value("--report") || !document.study.pareto)) {
      throw UsageError(std::string(option) + " sets a budget of the retune report: it needs --report and a study with "
                                             "pareto");
    }
  }
  const study::RetuneBudgets budgets = retune_budgets(args);
  if (args.flag("--cost")) {
    write_text(std::nullopt, cost_text(document.study));
    return kExitOk;
  }
  if (const auto list = args.value("--compare")) {
    if (args.value("--report") || args.value("--output-csv")) {
      throw UsageError("--compare writes its table (and --output-json); not --report or --output-csv");
    }
    const std::vector<study::Algorithm> algorithms = algorithms_named(*list);
    std::fprintf(stderr, "comparing %zu algorithms on the same study, one after another\n", algorithms.size());
    std::vector<study::Coefficient> names;
    for (const study::CoefficientSpec& c : study::resolve_coefficients(document.study.coefficients)) names.push_back(c.name);
    Progress progress(names, static_cast<long>(study::max_evaluations(document.study) * algorithms.size()), false);
    study::StudyOptions options;
    options.threads = document.threads;
    options.observer = &progress;
    const std::vector<study::AlgorithmComparison> rows = study::compare_algorithms(
        document.study, algorithms, options, [&](const study::AlgorithmComparison& row) {
          char line[160];
          std::snprintf(line, sizeof line, "%s: best J = %.6g after %llu evaluations in %.1f s\n",
                        std::string(study::to_string(row.algorithm)).c_str(), row.best_objective.value_or(NAN),
                        static_cast<unsigned long long>(row.evaluations), row.wall_time_s);
          progress.say(line);
        });
    progress.finish();
    if (const auto json_file = args.value("--output-json")) write_text(json_file, codec::format_json(comparison_json(rows)));
    write_text(std::nullopt, comparison_text(rows));
    return kExitOk;
  }
  if (args.value("--report") && document.study.sensitivity) {
    throw UsageError("--report writes the refit report of an optimised study; a sensitivity study's indices are "
                     "in the summary and --output-json");
  }
  const std::vector<study::CoefficientSpec> resolved = study::resolve_coefficients(document.study.coefficients);
  std::vector<study::Coefficient> names;
  for (const study::CoefficientSpec& c : resolved) names.push_back(c.name);

  study::InMemoryEvaluationStore store;
  study::InMemoryEvaluationCache cache;
  Progress progress(names, static_cast<long>(study::max_evaluations(document.study)));
  study::StudyOptions options;
  options.threads = document.threads;
  options.store = &store;
  options.cache = &cache;
  options.observer = &progress;
  const study::StudyResult result = study::run_study(document.study, options);
  progress.finish();

  const std::vector<study::EvaluationRecord> records = store.load();
  if (const auto csv = args.value("--output-csv")) write_text(csv, evaluations_csv(records, result.names, result.constraints.size()));
  if (const auto json_file = args.value("--output-json")) {
    Json out = codec::study_result_to_json(result);
    Json evaluations = Json::array();
    for (const study::EvaluationRecord& r : records) evaluations.push_back(codec::evaluation_to_json(r, result.names));
    out["evaluation_records"] = std::move(evaluations);
    write_text(json_file, codec::format_json(out));
  }
  write_text(std::nullopt, summary_text(result));
  if (const auto report = args.value("--report"); report && !result.cancelled) {
    // A multi-objective study gets the retune report, any other optimised one the refit report.
    if (document.study.pareto) {
      write_retune_report(*report, args.positionals()[0], document.study, result, records, cache, document.threads,
                          clock, budgets);
    } else {
      write_study_report(*report, args.positionals()[0], document.study, result, records, cache, document.threads,
                         clock);
    }
  }
  if (result.sensitivity) return result.cancelled ? kExitFailure : kExitOk;
  return result.best ? kExitOk : kExitFailure;
}

constexpr OptionSpec kOptions[] = {
    {"--output-json", "FILE", "write the result (fitted vs paper coefficients, objectives) as JSON to FILE"},
    {"--output-csv", "FILE", "write one CSV row per evaluation to FILE"},
    {"--report", "FILE",
     "write a markdown report to FILE: the retune report for a study with pareto (and its front's drawing, "
     "FILE's name with -front.svg), the refit report otherwise"},
    {"--report-compare", "LIST", "the retune report's optimisers compared (default BOBYQA,COBYLA,SBPLX,DIRECT_L,ISRES)"},
    {"--report-morris", "R", "the retune report's Morris trajectories (default 6)"},
    {"--report-bound-targets", "N", "the retune report's schedule bound: training targets kept per mass ratio (default 3, 0 = all)"},
    {"--report-bound-maxeval", "N", "the retune report's schedule bound: maxeval per search (default 40; the family fit 1.5 N)"},
    {"--cost", "", "print how many evaluations and scenarios the study asks for, and do not run it"},
    {"--compare", "LIST", "run the study once per algorithm of LIST (BOBYQA,COBYLA,...) and compare them"},
};

// The coefficients a study may fit and the algorithms it may run, from the
// study tables (study/coefficients.hpp, study/optimizer_spec.hpp), so the help
// lists exactly what the codec accepts.
std::string tables_help() {
  std::ostringstream out;
  char line[256];
  out << "coefficients (eqs 43-50): name, the paper's value, the default bounds of a fit:\n";
  for (const study::CoefficientInfo& c : study::kCoefficientTable) {
    // A dimensionless one ("–") shows no unit, which keeps the columns ASCII.
    const std::string unit(c.unit == "–" ? std::string_view() : c.unit);
    char bounds[64];
    std::snprintf(bounds, sizeof bounds, "[%g, %g] %s", c.default_bounds.lower,
                  c.default_bounds.upper, unit.c_str());
    std::snprintf(line, sizeof line, "  %-9s %6g  %-20s %s (%s)\n", std::string(c.name).c_str(),
                  study::paper_value(c.coefficient), bounds, std::string(c.meaning).c_str(),
                  std::string(c.equation).c_str());
    out << line;
  }
  out << "algorithms (NLopt; optimizer.algorithm, local_algorithm, polish):\n";
  for (const study::AlgorithmInfo& a : study::kAlgorithmTable) {
    const std::string kind = std::string(a.global ? "global" : "local") +
                             (a.stochastic ? ", stochastic" : "") +
                             (a.min_dimension > 1 ? ", 2+ coefficients" : "");
    std::snprintf(line, sizeof line, "  %-11s %-23s %s\n", std::string(a.name).c_str(),
                  kind.c_str(), std::string(a.description).c_str());
    out << line;
  }
  return out.str();
}

const std::string& description() {
  static const std::string text =
      "Reads a study (docs/sweep-format.md: training and validation sweeps, the coefficients\n"
      "to fit, the objective and the NLopt optimizer), runs the optimisation with progress\n"
      "on stderr (evaluations done of maxeval, each new best), then evaluates the paper's and\n"
      "the fitted coefficients on training and validation and prints them with NLopt's\n"
      "result code. --output-csv writes every evaluation; --output-json the result;\n"
      "--report writes a report (run from the repository root, so it can name the commit):\n"
      "  - a study with pareto gets the retune report: after the study it compares the\n"
      "    optimisers on the study reduced to one objective, evaluates every front point\n"
      "    against the paper's on both grids, runs a Morris design and the schedule bound,\n"
      "    and recommends coefficients (or the paper's) with the evidence; the front's\n"
      "    drawing goes beside it (docs/retune-report.md -> docs/retune-front.svg). Its\n"
      "    budgets: --report-compare, --report-morris, --report-bound-targets,\n"
      "    --report-bound-maxeval. floatarm study --report docs/retune-report.md\n"
      "    examples/studies/retune.json (about ten minutes on two cores);\n"
      "  - any other optimised study gets the refit report: paper against fitted on both\n"
      "    grids, per mass ratio, the formulas of Figs. 14-16 and a reading. floatarm study\n"
      "    --report docs/refit-report.md examples/studies/default-study.json\n\n" +
      tables_help() +
      "\nExit code 0 when some evaluation succeeded, 1 when none did, 2 for bad input.";
  return text;
}

}  // namespace

const Command& study_command() {
  static const Command command{
      "study",
      "fit the heuristic's coefficients with NLopt over a training sweep and validate them",
      "study [--output-json FILE] [--output-csv FILE] [--report FILE [--report-compare LIST] [--report-morris R]\n"
      "       [--report-bound-targets N] [--report-bound-maxeval N]] [--cost] [--compare LIST] <study.json>",
      description(),
      kOptions,
      1,
      run};
  return command;
}

}  // namespace floatarm::server::cli
