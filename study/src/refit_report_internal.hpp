#pragma once
// Private to study/: what the parts of the refit report (refit_report.hpp)
// share. refit_evaluation.cpp re-runs the comparison grids and counts the
// sequences' regimes (evaluate_refit), refit_report_format.cpp holds the
// markdown formatting helpers (report_format.hpp those it shares with the
// paper reproduction), refit_report_sections.cpp the report's table
// sections, refit_report_reading.cpp the written reading, and refit_report.cpp
// puts the report together (refit_report_markdown).

#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "floatarm/core/update_schedule.hpp"
#include "floatarm/study/refit_report.hpp"
#include "report_format.hpp"

namespace floatarm::study::detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- evaluation (refit_evaluation.cpp) --------------------------------------

CoefficientValues values_of(const std::vector<Coefficient>& names, const std::vector<double>& values);
core::NegativeShift negative_shift_of(const SweepSpec& sweep);
core::HeuristicCoefficients base_coefficients(const SweepSpec& sweep);

// ---- formatting (refit_report_format.cpp; fmt is report_format.hpp's) -------

std::string cm(double metres, const char* pattern = "%.2f");
std::string change(double from, double to);
double relative_gain(double paper, double fitted);
std::string share(const GroupAggregate& g);
std::string name(Coefficient c);
std::string describe_grid(const SweepSpec& sweep);
const AxisAggregate* mass_ratio_axis(const SweepAggregates& a);
std::vector<double> sorted_unique(std::vector<double> v);
bool same_bits(double a, double b);

// ---- sections (refit_report_sections.cpp) -----------------------------------

struct MassRatioRow {
  double mass_ratio;
  const char* grid;
  const GroupAggregate* paper;
  const GroupAggregate* fitted;
  const RefitGrid::PerMassRatio* sequences = nullptr;
};

std::vector<MassRatioRow> mass_ratio_rows(const RefitEvaluation& grids);

void header(std::ostringstream& md, const StudySpec& spec, const StudyResult& r, const RefitEvaluation& grids,
            const ReportProvenance& p);
void coefficient_table(std::ostringstream& md, const StudySpec& spec, const StudyResult& r);
void results_table(std::ostringstream& md, const RefitEvaluation& grids);
void mass_ratio_table(std::ostringstream& md, const std::vector<MassRatioRow>& rows);
void history(std::ostringstream& md, const StudyResult& r, const std::vector<EvaluationRecord>& evaluations);
void formulas(std::ostringstream& md, const StudySpec& spec, const StudyResult& r, const RefitEvaluation& grids);
void regimes_table(std::ostringstream& md, const RefitEvaluation& grids);

// ---- the reading (refit_report_reading.cpp) ---------------------------------

void reading(std::ostringstream& md, const StudySpec& spec, const StudyResult& r, const RefitEvaluation& grids);

}  // namespace floatarm::study::detail
