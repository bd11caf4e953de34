#pragma once

#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

namespace subfdc::cli {

/// A malformed or unreadable CSV; the message names the source, line and column.
class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A numeric CSV table: one header line of unique, non-empty column names, then rows of finite
/// numbers, every row as wide as the header. Fields are separated by commas and may carry
/// surrounding spaces; CRLF line ends and blank lines are accepted; quoting is not supported.
struct CsvTable {
  std::string source;  ///< File name (or label) for messages.
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;

  /// Index of the column called `name`; throws CsvError naming the source and the columns present.
  int ColumnIndex(const std::string& name) const;
  /// Copy of column `index`.
  std::vector<double> Column(int index) const;
};

/// A CSV table of text cells (empty cells and words allowed), with the same header rules.
struct CsvTextTable {
  std::string source;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<long> line_numbers;  ///< File line of each row, for messages.
  /// Index of the column called `name`; throws CsvError naming the source and the columns present.
  int ColumnIndex(const std::string& name) const;
  bool HasColumn(const std::string& name) const;
};

/// Parses CSV text from `in` into text cells; `source` names it in error messages.
CsvTextTable ParseCsvText(std::istream& in, const std::string& source);
CsvTextTable ReadCsvTextFile(const std::string& path);
/// Cell (row, column) as a finite number; throws CsvError naming the file line and column.
double ParseFiniteCell(const CsvTextTable& table, std::size_t row, std::size_t column);

/// Parses CSV text from `in`; `source` names it in error messages. Throws CsvError.
CsvTable ParseCsv(std::istream& in, const std::string& source);

/// Reads and parses the file at `path`. Throws CsvError when it cannot be opened or is malformed.
CsvTable ReadCsvFile(const std::string& path);

}  // namespace subfdc::cli
