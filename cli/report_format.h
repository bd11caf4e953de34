#pragma once
// Numbers as the generated reports (docs/reproduction.md, docs/robust-detection.md) print them.

#include <string>

namespace subfdc::cli {

/// `digits` decimals ("%.*f"): Fixed(4.4625, 2) is "4.46".
std::string Fixed(double value, int digits = 2);

/// `digits` significant digits ("%.*g"): Significant(7.63e-8, 2) is "7.6e-08".
std::string Significant(double value, int digits);

/// 100 part / whole with one decimal and " %", or "-" when whole <= 0.
std::string Percent(int part, int whole);

}  // namespace subfdc::cli
