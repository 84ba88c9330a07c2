#include "retune_report_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "floatarm/study/sweep_runner.hpp"
#include "input_output.hpp"
#include "progress_bar.hpp"

namespace floatarm::server::cli {
namespace {

// Counts a study's evaluations on a progress bar of its own.
class EvaluationBar final : public study::StudyObserver {
 public:
  EvaluationBar(std::string label, long total) : bar_(std::move(label)), total_(total) {}
  void on_evaluation(const study::EvaluationRecord&, const study::EvaluationRecord*) override {
    ++done_;
    bar_.update(done_, std::max(done_, total_));
  }
  void finish() { bar_.finish(); }

 private:
  ProgressBar bar_;
  long total_;
  long done_ = 0;
};

std::vector<study::AlgorithmComparison> compare(const study::StudySpec& spec, const study::RetuneBudgets& budgets,
                                                unsigned threads) {
  const study::StudySpec single = study::comparison_study(spec);
  EvaluationBar bar("report 1/4: optimisers",
                    static_cast<long>(study::max_evaluations(single) * budgets.algorithms.size()));
  study::StudyOptions options;
  options.threads = threads;
  options.observer = &bar;
  std::vector<study::AlgorithmComparison> rows = study::compare_algorithms(single, budgets.algorithms, options);
  bar.finish();
  return rows;
}

study::StudyResult morris(const study::StudySpec& spec, const study::RetuneBudgets& budgets, unsigned threads,
                          study::InMemoryEvaluationCache& cache) {
  const study::StudySpec design = study::morris_study(spec, budgets);
  EvaluationBar bar("report 3/4: Morris", static_cast<long>(study::max_evaluations(design)));
  study::StudyOptions options;
  options.threads = threads;
  options.cache = &cache;
  options.observer = &bar;
  study::StudyResult result = study::run_study(design, options);
  bar.finish();
  return result;
}

study::ScheduleBoundResult bound(const study::ScheduleBoundSpec& spec, unsigned threads) {
  ProgressBar bar("report 4/4: bound");
  study::ScheduleBoundOptions options;
  options.threads = study::resolve_threads(threads);
  options.progress = [&](std::uint64_t done, std::uint64_t total) {
    bar.update(static_cast<long>(done), static_cast<long>(total));
  };
  study::ScheduleBoundResult result = study::schedule_bound(spec, options);
  bar.finish();
  return result;
}

}  // namespace

std::string retune_front_path(const std::string& report_path) {
  if (report_path == "-" || report_path.empty()) return "";
  const std::string suffix = "-report.md";
  if (report_path.size() > suffix.size() && report_path.ends_with(suffix)) {
    return report_path.substr(0, report_path.size() - suffix.size()) + "-front.svg";
  }
  const std::string stem = report_path.ends_with(".md") ? report_path.substr(0, report_path.size() - 3) : report_path;
  return stem + "-front.svg";
}

void write_retune_report(const std::string& path, const std::string& spec_path, const study::StudySpec& spec,
                         const study::StudyResult& result, const std::vector<study::EvaluationRecord>& records,
                         study::InMemoryEvaluationCache& cache, unsigned threads, const StudyRunClock& clock,
                         const study::RetuneBudgets& budgets) {
  study::RetuneEvidence evidence;
  evidence.budgets = budgets;
  evidence.comparison = compare(spec, budgets, threads);

  std::fprintf(stderr, "report 2/4: the front's %zu points against the paper's on both grids\n",
               result.pareto ? result.pareto->front.size() : std::size_t{0});
  study::GridObjectiveOptions grid;
  grid.threads = threads;
  grid.cache = &cache;
  evidence.candidates = study::evaluate_front(spec, result, records, grid);
  evidence.recommendation = study::recommend(evidence.candidates);

  evidence.sensitivity = morris(spec, budgets, threads, cache);
  evidence.bound_spec = study::bound_study(spec, budgets, study::bound_comparison(spec, result, evidence));
  evidence.bound = bound(evidence.bound_spec, threads);

  const study::ReportProvenance provenance =
      report_provenance(path, spec_path, threads, clock, cache.hits() + cache.misses(), cache.misses());
  const std::string svg_path = retune_front_path(path);
  const std::string svg_link = svg_path.empty() ? "" : std::filesystem::path(svg_path).filename().string();
  if (!svg_path.empty()) write_text(svg_path, study::retune_front_svg(result));
  write_text(path == "-" ? std::nullopt : std::optional<std::string>(path),
             study::retune_report_markdown(spec, result, records, evidence, provenance, svg_link));
  std::cerr << "wrote " << (path == "-" ? "standard output" : path) << (svg_path.empty() ? "" : " and " + svg_path)
            << " in " << provenance.wall_time_s << " s\n";
}

}  // namespace floatarm::server::cli
