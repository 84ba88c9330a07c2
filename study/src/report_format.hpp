#pragma once
// Private to study/: number formatting the generated reports share (the refit
// report, refit_report.hpp, and the paper reproduction, paper_reproduction.hpp).

#include <string>

namespace floatarm::study::detail {

// `value` by the printf pattern; "–" for NaN (a value there is none of).
std::string fmt(double value, const char* pattern = "%.2f");

}  // namespace floatarm::study::detail
