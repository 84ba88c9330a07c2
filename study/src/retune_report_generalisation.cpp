// §4 of the retune report: how far the study's fitted point (the knee)
// generalises. The study's own paired-bootstrap changes on both grids
// (change_estimate.hpp) with their verdicts, as the study groups them, and
// the leave-one-mass-ratio-out folds (cross_validation.hpp).

#include "retune_report_internal.hpp"

namespace floatarm::study::detail {
namespace {

void change_rows(std::ostringstream& md, const char* grid, const std::vector<ChangeEstimate>& changes) {
  for (const ChangeEstimate& c : changes) {
    md << "| " << grid << " | " << group_label(c) << " | " << c.scenarios << " | " << cm(c.paper) << " | "
       << cm(c.fitted) << " | " << change_with_interval(c) << " | " << to_string(c.verdict) << " |\n";
  }
}

// "R_M = 3, 5" of the groups with this verdict, or "".
std::string groups_with(const std::vector<ChangeEstimate>& changes, ChangeVerdict verdict) {
  std::string text;
  for (std::size_t i = 1; i < changes.size(); ++i) {
    if (changes[i].verdict == verdict) text += (text.empty() ? "" : ", ") + group_label(changes[i]);
  }
  return text;
}

void reading(std::ostringstream& md, const char* grid, const std::vector<ChangeEstimate>& changes) {
  if (changes.empty()) return;
  const ChangeEstimate& all = changes.front();
  md << "- " << grid << ": " << cm(all.paper) << " → " << cm(all.fitted) << " cm over " << all.scenarios
     << " scenarios, **" << to_string(all.verdict) << "**";
  const std::string better = groups_with(changes, ChangeVerdict::Better);
  const std::string worse = groups_with(changes, ChangeVerdict::Worse);
  if (changes.size() > 1) {
    md << "; better with confidence at " << (better.empty() ? "no group" : better) << ", worse with confidence at "
       << (worse.empty() ? "no group" : worse);
  }
  md << ".\n";
}

}  // namespace

void generalisation_section(std::ostringstream& md, const StudySpec& spec, const StudyResult& r) {
  md << "## 4. Honest generalisation\n\n"
     << "The change of the objective's error statistic (the " << to_string(spec.objective.statistic) << " of e_i, "
     << (spec.objective.error == ErrorMeasure::FirstMovement ? "the first-movement error" : "the final error")
     << ") from the paper's coefficients to the study's fitted point (the knee), with its 95 % interval from a "
        "paired bootstrap over the scenarios ("
     << kChangeResamples << " resamples, seed " << spec.optimizer.seed
     << "). A verdict is \"better\" only where the whole interval is below zero, \"worse\" only where it is above; "
        "under "
     << kMinChangeScenarios << " scenarios there is none. The rows after \"all\" are the groups the study's change "
                               "estimates have, as the study groups them (on a grid of mass ratios, one per mass ratio).\n\n";
  if (spec.validation && spec.validation->axes.random) {
    const RandomSampler& s = *spec.validation->axes.random;
    md << "The validation grid has a **random axis** (`axes.random`, docs/sweep-format.md \"Random points\"): "
       << s.count << " points drawn from seed " << s.seed
       << ", off any grid, so the validation is on scenarios that share no structure with the training grid: "
       << describe_grid(*spec.validation)
       << ". Per-mass-ratio rows of random mass ratios are as the study groups them (one row per distinct R_M "
          "drawn, or bands of R_M where the study forms them).\n\n";
  }
  if (r.training_changes.empty() && r.validation_changes.empty()) {
    md << "The study has no change estimates (a report is missing or failed).\n\n";
  } else {
    md << "| grid | group | scenarios | paper (cm) | knee (cm) | change, 95 % interval | verdict |\n"
          "|---|---|---|---|---|---|---|\n";
    change_rows(md, "training", r.training_changes);
    change_rows(md, "validation", r.validation_changes);
    md << "\n";
    reading(md, "Training", r.training_changes);
    reading(md, "Validation", r.validation_changes);
    md << "\n";
  }

  md << "**Leave one mass ratio out.** For each training mass ratio, the evaluation the study would have chosen "
        "without it (the successful feasible one with the lowest mean first-movement error over the other mass "
        "ratios), and its error at the one left out, against the paper's and the best's (chosen with it). The "
        "candidates are this study's evaluations, so this measures how much the choice leans on each mass ratio, "
        "not what a run without it would find.\n\n";
  if (r.cross_validation.empty()) {
    md << "No folds (fewer than two training mass ratios, or no best).\n\n";
    return;
  }
  md << "| held out | points | chosen without it | its error there (cm) | the paper's (cm) | the best's (cm) |\n"
        "|---|---|---|---|---|---|\n";
  std::size_t beats_paper = 0, near_best = 0;
  std::string leaning;
  for (const HeldOutMassRatio& f : r.cross_validation) {
    md << "| R_M = " << fmt(f.mass_ratio, "%g") << " | " << f.points << " | "
       << (f.chosen_index ? evaluation_label(*f.chosen_index) : "none") << " | " << cm(f.chosen_error_m) << " | "
       << cm(f.paper_error_m) << " | " << cm(f.best_error_m) << " |\n";
    if (!f.chosen_index) continue;
    beats_paper += f.chosen_error_m < f.paper_error_m ? 1 : 0;
    // Within 10 % of what the best (chosen with m) reaches at m, or better.
    if (f.chosen_error_m <= f.best_error_m * 1.1) {
      ++near_best;
    } else {
      leaning += (leaning.empty() ? "" : ", ") + fmt(f.mass_ratio, "%g");
    }
  }
  md << "\nChosen without it, the point still beats the paper's coefficients at the mass ratio left out in "
     << beats_paper << " of " << r.cross_validation.size() << " folds, and is within 10 % of the best's error there (or "
     << "better) in " << near_best << ".";
  if (!leaning.empty()) md << " The choice leans on R_M = " << leaning << ": without it, the error there is over 10 % "
                              "above the best's.";
  md << "\n\n";
}

}  // namespace floatarm::study::detail
