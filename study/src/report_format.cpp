#include "report_format.hpp"

#include <cmath>
#include <cstdio>

namespace floatarm::study::detail {

std::string fmt(double value, const char* pattern) {
  if (std::isnan(value)) return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

}  // namespace floatarm::study::detail
