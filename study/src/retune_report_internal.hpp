#pragma once
// Private to study/: what the parts of the retune report (retune_report.hpp)
// share. One file per section: retune_report_optimisers.cpp (§1),
// retune_report_constraints.cpp (§2), retune_report_front.cpp (§3),
// retune_report_generalisation.cpp (§4), retune_report_sensitivity.cpp (§5),
// retune_report_bound.cpp (§6), retune_report_recommendation.cpp (§7);
// retune_report.cpp writes the header and puts them together. The number
// formatting is the refit report's (refit_report_internal.hpp).

#include <sstream>
#include <string>
#include <vector>

#include "floatarm/study/retune_report.hpp"
#include "refit_report_internal.hpp"

namespace floatarm::study::detail {

// A metric's value for a table cell, in the report's unit (errors in cm).
std::string metric_number(Metric metric, double value);
// That unit: "cm", "J", "updates", "%", "" ...
std::string metric_unit(Metric metric);
// "first_error_max_m (cm)"
std::string metric_heading(Metric metric);
// The value with its unit: "3.21 cm".
std::string metric_text(Metric metric, double value);

// "R_M = 15", or "all" for the whole grid.
std::string group_label(const ChangeEstimate& change);
// "−0.42 cm [−0.61, −0.20]": a change and its 95 % interval, in cm.
std::string change_with_interval(const ChangeEstimate& change);

// The recommended candidate, or null for the paper's coefficients.
const FrontCandidate* recommended_candidate(const RetuneEvidence& evidence);
// "evaluation 123" (1-based, as the refit report counts them).
std::string evaluation_label(std::uint64_t index);

void retune_header(std::ostringstream& md, const StudySpec& spec, const StudyResult& r, const RetuneEvidence& e,
                   const ReportProvenance& p);
void optimisers_section(std::ostringstream& md, const StudySpec& spec, const RetuneEvidence& e);
void constraints_section(std::ostringstream& md, const StudyResult& r, const std::vector<EvaluationRecord>& records,
                         const RetuneEvidence& e);
void front_section(std::ostringstream& md, const StudyResult& r, const std::vector<EvaluationRecord>& records,
                   const RetuneEvidence& e, const std::string& svg_link);
void generalisation_section(std::ostringstream& md, const StudySpec& spec, const StudyResult& r);
void sensitivity_section(std::ostringstream& md, const RetuneEvidence& e);
void bound_section(std::ostringstream& md, const StudySpec& spec, const RetuneEvidence& e);
void recommendation_section(std::ostringstream& md, const StudySpec& spec, const StudyResult& r,
                            const std::vector<EvaluationRecord>& records, const RetuneEvidence& e);

}  // namespace floatarm::study::detail
