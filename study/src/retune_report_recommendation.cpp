// §7 of the retune report: the rule of recommend() applied to every front
// point, the coefficients it recommends (as a JSON snippet for a scenario's
// schedule.coefficients), and the numbers that justify them.

#include <cmath>

#include "retune_report_internal.hpp"

namespace floatarm::study::detail {
namespace {

const ChangeEstimate* whole(const std::vector<ChangeEstimate>& changes) {
  return changes.empty() ? nullptr : &changes.front();
}

std::string verdicts_of_groups(const std::vector<ChangeEstimate>& changes) {
  std::size_t better = 0, worse = 0, none = 0;
  for (std::size_t i = 1; i < changes.size(); ++i) {
    better += changes[i].verdict == ChangeVerdict::Better ? 1 : 0;
    worse += changes[i].verdict == ChangeVerdict::Worse ? 1 : 0;
    none += changes[i].verdict != ChangeVerdict::Better && changes[i].verdict != ChangeVerdict::Worse ? 1 : 0;
  }
  if (changes.size() < 2) return "–";
  return std::to_string(better) + " / " + std::to_string(worse) + " / " + std::to_string(none);
}

std::string json_coefficients(const core::HeuristicCoefficients& c) {
  std::string text = "{";
  for (const CoefficientInfo& i : kCoefficientTable) {
    text += std::string(text.size() > 1 ? ", " : "") + "\"" + std::string(i.name) + "\": " + fmt(c.*i.member, "%.6g");
  }
  return text + "}";
}

// The candidate whose held-out change came nearest to qualifying: the lowest upper end of its interval.
const FrontCandidate* nearest(const std::vector<FrontCandidate>& candidates) {
  const FrontCandidate* best = nullptr;
  for (const FrontCandidate& c : candidates) {
    const ChangeEstimate* h = whole(c.validation_changes.empty() ? c.training_changes : c.validation_changes);
    if (h == nullptr || !c.feasible) continue;
    const ChangeEstimate* b =
        best == nullptr ? nullptr : whole(best->validation_changes.empty() ? best->training_changes : best->validation_changes);
    if (b == nullptr || h->high < b->high) best = &c;
  }
  return best;
}

// The schedule bound's regrets of the paper's and the recommended set (§6), over all its scenarios.
void bound_evidence(std::ostringstream& md, const RetuneEvidence& e) {
  double error[2] = {0, 0}, regret[2] = {0, 0};
  std::uint64_t scenarios = 0;
  for (const MassRatioBound& m : e.bound.by_mass_ratio) {
    if (m.compared.size() < 2) return;
    for (int s = 0; s < 2; ++s) {
      error[s] += static_cast<double>(m.scenarios) * m.compared[s].mean_error_m;
      regret[s] += static_cast<double>(m.scenarios) * m.compared[s].mean_regret_m;
    }
    scenarios += m.scenarios;
  }
  if (scenarios == 0) return;
  const double n = static_cast<double>(scenarios);
  md << "- The schedule bound's " << scenarios << " scenarios (§6, first movement only): " << e.bound_spec.compare[1].name
     << " " << cm(error[1] / n) << " cm, regret " << cm(regret[1] / n) << " cm; " << e.bound_spec.compare[0].name << " "
     << cm(error[0] / n) << " cm, regret " << cm(regret[0] / n) << " cm.\n";
}

}  // namespace

void recommendation_section(std::ostringstream& md, const StudySpec& spec, const StudyResult& r,
                            const std::vector<EvaluationRecord>& records, const RetuneEvidence& e) {
  const bool validation = spec.validation.has_value();
  const char* held = validation ? "validation" : "training";
  md << "## 7. Recommendation\n\n"
     << "**The rule.** Among the front's points (each feasible on the training constraints), a point qualifies when "
        "it is no worse than the paper's coefficients in any of the front's objectives on training (it beats them "
        "as the study measures, not by trading one objective for another), its change against the paper's on the "
     << held << " grid is **better** with confidence (the 95 % paired-bootstrap interval of the change of the "
     << to_string(spec.objective.statistic)
     << " error lies below zero) and no group (mass ratio) of either grid is **worse** with confidence. Of the "
        "qualifying points the one with the lowest "
     << held << " error is recommended. If none qualifies, the paper's coefficients are. Each front point's "
                "changes were computed from its per-scenario errors on both grids (the training grid through the "
                "retune's cache, the validation grid run for it), with "
     << kChangeResamples << " resamples, seed " << spec.optimizer.seed << ".\n\n"
     << "| point | " << held << ", paper → point (cm) | change, 95 % interval | verdict | " << held
     << " groups better / worse / neither | training change | training groups better / worse / neither | rule |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < e.candidates.size(); ++i) {
    const FrontCandidate& c = e.candidates[i];
    const std::vector<ChangeEstimate>& hv = validation ? c.validation_changes : c.training_changes;
    const ChangeEstimate* h = whole(hv);
    const ChangeEstimate* t = whole(c.training_changes);
    std::string label = evaluation_label(c.index) + (c.knee ? " (knee)" : "");
    md << "| " << label << " | " << (h ? cm(h->paper) + " → " + cm(h->fitted) : "–") << " | "
       << (h ? change_with_interval(*h) : "–") << " | " << (h ? to_string(h->verdict) : "–") << " | "
       << verdicts_of_groups(hv) << " | " << (t ? change_with_interval(*t) + ", " + to_string(t->verdict) : "–")
       << " | " << verdicts_of_groups(c.training_changes) << " | "
       << (i < e.recommendation.verdicts.size() ? e.recommendation.verdicts[i] : "") << " |\n";
  }
  md << "\n";

  const FrontCandidate* chosen = recommended_candidate(e);
  const core::HeuristicCoefficients coefficients = recommended_coefficients(spec, r, e);
  if (chosen != nullptr) {
    md << "**Recommended: " << evaluation_label(chosen->index) << (chosen->knee ? ", the knee" : ", a front point")
       << ".** It is no worse than the paper's coefficients in any objective on training, beats them with confidence "
          "on the "
       << held << " grid and worsens no mass ratio with confidence.\n\n";
  } else {
    md << "**Recommended: the paper's coefficients.** No front point beats them with confidence on the " << held
       << " grid without worsening a mass ratio with confidence or an objective of the front.";
    if (const FrontCandidate* n = nearest(e.candidates)) {
      const ChangeEstimate& h = *whole(validation ? n->validation_changes : n->training_changes);
      const std::size_t i = static_cast<std::size_t>(n - e.candidates.data());
      md << " The nearest, " << evaluation_label(n->index) << ", changes the " << held << " error by "
         << change_with_interval(h) << " (" << to_string(h.verdict) << "); the rule: "
         << (i < e.recommendation.verdicts.size() ? e.recommendation.verdicts[i] : "–") << ".";
    }
    md << "\n\n";
  }
  md << "Paste as a scenario's `schedule.coefficients` (with `\"type\": \"heuristic\"`):\n\n```json\n"
     << json_coefficients(coefficients) << "\n```\n\n**The evidence.**\n\n";
  if (chosen != nullptr) {
    const ChangeEstimate* v = whole(chosen->validation_changes);
    const ChangeEstimate* t = whole(chosen->training_changes);
    if (v) md << "- Validation: " << cm(v->paper) << " → " << cm(v->fitted) << " cm, " << change_with_interval(*v) << ", " << to_string(v->verdict) << " (" << v->scenarios << " scenarios).\n";
    if (t) md << "- Training: " << cm(t->paper) << " → " << cm(t->fitted) << " cm, " << change_with_interval(*t) << ", " << to_string(t->verdict) << ".\n";
    md << "- Per group (validation, then training): ";
    std::string groups;
    for (const auto* list : {&chosen->validation_changes, &chosen->training_changes}) {
      for (std::size_t i = 1; i < list->size(); ++i) {
        const ChangeEstimate& g = (*list)[i];
        groups += (groups.empty() ? "" : "; ") + group_label(g) + " " + change_with_interval(g) + " " + to_string(g.verdict);
      }
    }
    md << (groups.empty() ? "no groups" : groups) << ".\n";
    if (r.pareto && chosen->index < records.size()) {
      md << "- On the front (training): ";
      const ParetoResult& p = *r.pareto;
      for (std::size_t i = 0; i < p.objectives.size(); ++i) {
        const double v2 = value_of(records[chosen->index].components, p.objectives[i]);
        md << (i ? ", " : "") << to_string(p.objectives[i]) << " " << metric_text(p.objectives[i], v2) << " (the paper's "
           << metric_text(p.objectives[i], p.paper_point[i]) << ", " << change(p.paper_point[i], v2) << ")";
      }
      md << "; feasible on every constraint (§2).\n";
    }
  } else {
    std::size_t better = 0, worse_somewhere = 0, trading = 0;
    for (const FrontCandidate& c : e.candidates) {
      trading += c.worse_objective.empty() ? 0 : 1;
      const ChangeEstimate* h = whole(validation ? c.validation_changes : c.training_changes);
      better += h && h->verdict == ChangeVerdict::Better ? 1 : 0;
      bool worse = false;
      for (const auto* list : {&c.validation_changes, &c.training_changes}) {
        for (std::size_t i = 1; i < list->size(); ++i) worse = worse || (*list)[i].verdict == ChangeVerdict::Worse;
      }
      worse_somewhere += worse ? 1 : 0;
    }
    md << "- Of " << e.candidates.size() << " front points, " << better << " are better with confidence on the "
       << held << " grid, " << worse_somewhere << " are worse with confidence at some mass ratio of either grid, and "
       << trading << " are worse than the paper's in an objective of the front on training.\n";
    if (!r.validation_changes.empty()) {
      const ChangeEstimate& k = r.validation_changes.front();
      md << "- The knee (the study's fitted point) on validation: " << change_with_interval(k) << ", " << to_string(k.verdict) << " (§4).\n";
    }
  }
  bound_evidence(md, e);
  md << "\n";
}

}  // namespace floatarm::study::detail
