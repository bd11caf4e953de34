#include "cli/report_format.h"

#include <cstdio>

namespace subfdc::cli {

std::string Fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string Significant(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string Percent(int part, int whole) {
  return whole > 0 ? Fixed(100.0 * part / whole, 1) + " %" : "-";
}

}  // namespace subfdc::cli
