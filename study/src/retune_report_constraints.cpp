// §2 of the retune report: each constraint with its resolved threshold, how
// many evaluations it made infeasible, the paper's and the recommended
// point's values of the constrained metrics, and whether the recommendation
// is feasible.

#include <algorithm>
#include <cmath>

#include "retune_report_internal.hpp"

namespace floatarm::study::detail {
namespace {

// g_j beyond its tolerance (constraints.hpp): 1e-6 · max(1, |threshold|).
bool violates(const std::vector<double>& violations, std::size_t j, double threshold) {
  if (j >= violations.size()) return false;
  return !(violations[j] <= kConstraintRelativeTolerance * std::max(1.0, std::fabs(threshold)));
}

std::string sense_text(const ConstraintSpec& c) {
  std::string text = c.sense == ConstraintSense::AtMost ? "≤ " : "≥ ";
  text += fmt(c.limit, "%g");
  if (c.reference == ConstraintReference::Paper) text += " × the paper's";
  return text;
}

}  // namespace

void constraints_section(std::ostringstream& md, const StudyResult& r, const std::vector<EvaluationRecord>& records,
                         const RetuneEvidence& e) {
  md << "## 2. Constraints\n\n";
  if (r.constraints.empty()) {
    md << "The study has no constraints.\n\n";
    return;
  }
  const FrontCandidate* chosen = recommended_candidate(e);
  const EvaluationRecord* rec = chosen != nullptr && chosen->index < records.size() ? &records[chosen->index] : nullptr;
  const ObjectiveComponents* paper = r.paper_training && !r.paper_training->failed ? &r.paper_training->value.components
                                                                                    : nullptr;
  const ObjectiveComponents* paper_v =
      r.paper_validation && !r.paper_validation->failed ? &r.paper_validation->value.components : nullptr;
  const ObjectiveComponents* rec_v = chosen != nullptr && chosen->validation ? &*chosen->validation : paper_v;
  const std::string who = chosen != nullptr ? evaluation_label(chosen->index) : "the paper's";

  std::uint64_t succeeded = 0;
  for (const EvaluationRecord& x : records) succeeded += x.failed ? 0 : 1;
  md << "On the metrics of the training evaluation, g ≤ 0 feasible (within 1e-6 · max(1, |threshold|)). \"Recommended\" "
        "is the point §7 recommends ("
     << who << "). Validation is not constrained; its values are shown for what they say of the held-out grid.\n\n"
     << "| constraint | threshold | paper, training | recommended, training | infeasible evaluations | paper, "
        "validation | recommended, validation |\n|---|---|---|---|---|---|---|\n";
  bool recommended_feasible = true;
  for (std::size_t j = 0; j < r.constraints.size(); ++j) {
    const ConstraintSpec& c = r.constraints[j];
    const double threshold = j < r.constraint_thresholds.size() ? r.constraint_thresholds[j] : kNaN;
    std::uint64_t infeasible = 0;
    for (const EvaluationRecord& x : records) infeasible += !x.failed && violates(x.constraint_violations, j, threshold) ? 1 : 0;
    const double rec_value = rec != nullptr ? value_of(rec->components, c.metric)
                                            : (paper != nullptr ? value_of(*paper, c.metric) : kNaN);
    const bool ok = rec != nullptr ? !violates(rec->constraint_violations, j, threshold)
                                   : r.paper_training && !violates(r.paper_training->constraint_violations, j, threshold);
    recommended_feasible = recommended_feasible && ok;
    md << "| " << to_string(c.metric) << " " << sense_text(c) << " | " << metric_text(c.metric, threshold) << " | "
       << (paper != nullptr ? metric_text(c.metric, value_of(*paper, c.metric)) : "–") << " | "
       << metric_text(c.metric, rec_value) << (ok ? "" : " (violated)") << " | " << infeasible << " of " << succeeded
       << " | " << (paper_v != nullptr ? metric_text(c.metric, value_of(*paper_v, c.metric)) : "–") << " | "
       << (rec_v != nullptr ? metric_text(c.metric, value_of(*rec_v, c.metric)) : "–") << " |\n";
  }
  md << "\n" << r.infeasible_evaluations << " of " << succeeded
     << " successful evaluations violated at least one constraint (" << r.failed_evaluations
     << " failed). The recommended point (" << who << ") is **" << (recommended_feasible ? "feasible" : "infeasible")
     << "** on every constraint";
  if (!recommended_feasible) md << " (it violates the ones marked)";
  md << ".";
  // A constraint relative to the paper at factor 1 puts the paper on its edge.
  for (std::size_t j = 0; j < r.constraints.size(); ++j) {
    const ConstraintSpec& c = r.constraints[j];
    if (c.reference == ConstraintReference::Paper && c.limit == 1.0) {
      md << " " << to_string(c.metric) << " " << sense_text(c)
         << " puts the paper's coefficients on the constraint's edge: a feasible point is no worse there than the "
            "paper.";
    }
  }
  md << "\n\n";
}

}  // namespace floatarm::study::detail
