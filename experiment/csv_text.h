#pragma once
// The text of numbers and fields in every CSV file the project writes, for the command-line
// tool and the server alike, so that one run gives the same bytes from both.

#include <string>

namespace subfdc::experiment {

/// A number as the shortest text that reads back as the same double ("" for non-finite).
std::string FormatNumber(double value);
/// A CSV field, quoted when it holds a comma, quote or line break (RFC 4180).
std::string CsvField(const std::string& text);

}  // namespace subfdc::experiment
