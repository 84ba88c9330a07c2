#include "floatarm/study/refit_report.hpp"

#include <sstream>

#include "refit_report_internal.hpp"

namespace floatarm::study {

std::string refit_report_markdown(const StudySpec& spec, const StudyResult& result,
                                  const std::vector<EvaluationRecord>& evaluations, const RefitEvaluation& grids,
                                  const ReportProvenance& provenance) {
  std::ostringstream md;
  detail::header(md, spec, result, grids, provenance);
  detail::coefficient_table(md, spec, result);
  detail::results_table(md, grids);
  detail::mass_ratio_table(md, detail::mass_ratio_rows(grids));
  detail::formulas(md, spec, result, grids);
  detail::regimes_table(md, grids);
  detail::history(md, result, evaluations);
  detail::reading(md, spec, result, grids);
  return md.str();
}

}  // namespace floatarm::study
