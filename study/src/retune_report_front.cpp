// §3 of the retune report: the non-dominated set of the retune as a table
// (its objectives and the other metrics worth showing), the hypervolume run
// by run, the knee, and the link to the drawing (retune_front_svg).

#include <algorithm>

#include "floatarm/study/pareto.hpp"
#include "retune_report_internal.hpp"

namespace floatarm::study::detail {
namespace {

// The objectives first, then these of the evaluation vector (metrics.hpp) not among them.
std::vector<Metric> shown_metrics(const ParetoResult& p) {
  std::vector<Metric> out = p.objectives;
  for (Metric m : {Metric::FirstErrorMean, Metric::FirstErrorP90, Metric::FirstErrorMax, Metric::MeanNumUpdates,
                   Metric::MeanEnergy, Metric::MinCf, Metric::LinearFallbackShare}) {
    if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  }
  return out;
}

std::string weights_text(const std::vector<double>& w) {
  std::string text;
  for (double v : w) text += (text.empty() ? "" : ", ") + fmt(v, "%.2g");
  return "(" + text + ")";
}

}  // namespace

void front_section(std::ostringstream& md, const StudyResult& r, const std::vector<EvaluationRecord>& records,
                   const RetuneEvidence& e, const std::string& svg_link) {
  md << "## 3. The front\n\n";
  if (!r.pareto) {
    md << "The study is not a Pareto scan.\n\n";
    return;
  }
  const ParetoResult& p = *r.pareto;
  const std::vector<Metric> metrics = shown_metrics(p);
  const FrontCandidate* chosen = recommended_candidate(e);
  md << "The non-dominated set of every successful feasible evaluation of every run (training grid), sorted by "
     << to_string(p.objectives.front()) << ": " << p.front.size() << (p.front.size() == 1 ? " point" : " points") << " from " << r.evaluations
     << " evaluations. The first row is the paper's coefficients, for comparison (not on the front unless a row "
        "says so).";
  if (!svg_link.empty()) {
    md << " The drawing plots the first two objectives:\n\n![The front: " << to_string(p.objectives[0])
       << " against " << to_string(p.objectives[1]) << ", the paper's coefficients and the knee](" << svg_link
       << ")";
  }
  md << "\n\n| point |";
  for (Metric m : metrics) md << " " << metric_heading(m) << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < metrics.size(); ++i) md << "---|";
  md << "\n";
  if (r.paper_training && !r.paper_training->failed) {
    md << "| the paper's |";
    for (Metric m : metrics) md << " " << metric_number(m, value_of(r.paper_training->value.components, m)) << " |";
    md << "\n";
  }
  for (const ParetoPoint& q : p.front) {
    std::string label = evaluation_label(q.index);
    const bool knee = p.knee_index && *p.knee_index == q.index;
    const bool recommended = chosen != nullptr && chosen->index == q.index;
    if (knee || recommended) {
      label += std::string(" (") + (knee ? "knee" : "") + (knee && recommended ? ", " : "") +
               (recommended ? "recommended" : "") + ")";
    }
    md << "| " << label << " |";
    for (Metric m : metrics) {
      md << " " << (q.index < records.size() ? metric_number(m, value_of(records[q.index].components, m)) : "–")
         << " |";
    }
    md << "\n";
  }

  // How many front points dominate the paper's point.
  std::size_t dominating = 0;
  for (const ParetoPoint& q : p.front) dominating += dominates(q.objectives, p.paper_point) ? 1 : 0;
  md << "\n" << dominating << " of the " << p.front.size()
     << " front points dominate the paper's coefficients (no worse in every objective, better in one).\n\n";

  md << "**Hypervolume**, in the normalised units (each objective divided by the paper's value: ";
  for (std::size_t i = 0; i < p.objectives.size(); ++i) {
    md << (i ? ", " : "") << to_string(p.objectives[i]) << " by " << metric_text(p.objectives[i], p.scales[i]);
  }
  md << ") against the reference point (";
  for (std::size_t i = 0; i < p.reference.size(); ++i) {
    md << (i ? ", " : "") << metric_text(p.objectives[i], p.reference[i]);
  }
  md << "): **" << fmt(p.hypervolume, "%.4f") << "**, against " << fmt(p.paper_hypervolume, "%.4f")
     << " for the paper's point alone";
  if (p.paper_hypervolume > 0.0) md << " (" << fmt(p.hypervolume / p.paper_hypervolume, "%.2f") << " times)";
  md << ". Run by run (each run minimises the " << to_string(p.method)
     << " scalarisation for its weights, warm-started from the run before):\n\n"
     << "| run | weights | result | evaluations | its best | front hypervolume after it |\n|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < p.runs.size(); ++i) {
    const ParetoRun& run = p.runs[i];
    md << "| " << i + 1 << " | " << weights_text(run.weights) << " | `" << to_string(run.result) << "` | "
       << run.evaluations << " | " << (run.best_index ? evaluation_label(*run.best_index) : "none") << " | "
       << (i < p.hypervolume_history.size() ? fmt(p.hypervolume_history[i].second, "%.4f") : "–") << " |\n";
  }
  if (p.hypervolume_history.size() >= 2) {
    const double first = p.hypervolume_history.front().second, last = p.hypervolume_history.back().second;
    const double before_last = p.hypervolume_history[p.hypervolume_history.size() - 2].second;
    md << "\nThe hypervolume grows from " << fmt(first, "%.4f") << " after the first run to " << fmt(last, "%.4f")
       << "; the last run added " << fmt(last - before_last, "%.4f")
       << (last - before_last < 0.01 * last ? ", under 1 %: more weights would add little." : ".");
  }
  md << "\n\n";
  if (p.knee_index) {
    md << "**The knee** (the point minimising the augmented Chebyshev function with equal weights; the study's "
          "fitted coefficients) is "
       << evaluation_label(*p.knee_index) << ":";
    for (const ParetoPoint& q : p.front) {
      if (q.index != *p.knee_index) continue;
      for (std::size_t i = 0; i < p.objectives.size(); ++i) {
        md << (i ? "," : "") << " " << to_string(p.objectives[i]) << " "
           << metric_text(p.objectives[i], q.objectives[i]) << " (the paper's "
           << metric_text(p.objectives[i], p.paper_point[i]) << ", " << change(p.paper_point[i], q.objectives[i])
           << ")";
      }
    }
    md << ".\n\n";
  }
}

}  // namespace floatarm::study::detail
