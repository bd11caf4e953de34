#include "cli/csv_table.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>

namespace subfdc::cli {
namespace {

std::string_view Trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(Trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string Where(const std::string& source, long line) {
  return source + ":" + std::to_string(line) + ": ";
}

int FindColumn(const std::vector<std::string>& header, const std::string& source,
               const std::string& name) {
  for (std::size_t j = 0; j < header.size(); ++j) {
    if (header[j] == name) return static_cast<int>(j);
  }
  std::string present;
  for (const auto& h : header) present += (present.empty() ? "" : ", ") + h;
  throw CsvError(source + ": no column named \"" + name + "\" (columns: " + present + ")");
}

}  // namespace

int CsvTable::ColumnIndex(const std::string& name) const {
  return FindColumn(header, source, name);
}

int CsvTextTable::ColumnIndex(const std::string& name) const {
  return FindColumn(header, source, name);
}

bool CsvTextTable::HasColumn(const std::string& name) const {
  for (const auto& h : header) {
    if (h == name) return true;
  }
  return false;
}

std::vector<double> CsvTable::Column(int index) const {
  std::vector<double> column;
  column.reserve(rows.size());
  for (const auto& row : rows) column.push_back(row.at(index));
  return column;
}

CsvTextTable ParseCsvText(std::istream& in, const std::string& source) {
  CsvTextTable table;
  table.source = source;
  std::string line;
  long line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty()) continue;
    const std::vector<std::string_view> fields = Split(line);
    if (!have_header) {
      std::set<std::string> seen;
      for (std::size_t j = 0; j < fields.size(); ++j) {
        if (fields[j].empty()) {
          throw CsvError(Where(source, line_no) + "header column " + std::to_string(j + 1) +
                         " has no name");
        }
        if (!seen.insert(std::string(fields[j])).second) {
          throw CsvError(Where(source, line_no) + "header names column \"" +
                         std::string(fields[j]) + "\" twice");
        }
        table.header.emplace_back(fields[j]);
      }
      have_header = true;
      continue;
    }
    if (fields.size() != table.header.size()) {
      throw CsvError(Where(source, line_no) + "row has " + std::to_string(fields.size()) +
                     " fields but the header has " + std::to_string(table.header.size()));
    }
    table.rows.emplace_back(fields.begin(), fields.end());
    table.line_numbers.push_back(line_no);
  }
  if (in.bad()) throw CsvError(source + ": read error");
  if (!have_header) throw CsvError(source + ": empty file (no header line)");
  return table;
}

CsvTextTable ReadCsvTextFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CsvError(path + ": cannot open file");
  return ParseCsvText(in, path);
}

double ParseFiniteCell(const CsvTextTable& table, std::size_t row, std::size_t column) {
  const std::string& f = table.rows[row][column];
  // from_chars rejects a leading '+', which spreadsheets write.
  const char* begin = f.data() + (f.size() > 1 && f[0] == '+' ? 1 : 0);
  const char* end = f.data() + f.size();
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (f.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
    throw CsvError(Where(table.source, table.line_numbers[row]) + "column \"" +
                   table.header[column] + "\": \"" + f + "\" is not a finite number");
  }
  return value;
}

CsvTable ParseCsv(std::istream& in, const std::string& source) {
  const CsvTextTable text = ParseCsvText(in, source);
  CsvTable table;
  table.source = text.source;
  table.header = text.header;
  table.rows.reserve(text.rows.size());
  for (std::size_t i = 0; i < text.rows.size(); ++i) {
    std::vector<double> row(text.header.size());
    for (std::size_t j = 0; j < row.size(); ++j) row[j] = ParseFiniteCell(text, i, j);
    table.rows.push_back(std::move(row));
  }
  return table;
}

CsvTable ReadCsvFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CsvError(path + ": cannot open file");
  return ParseCsv(in, path);
}

}  // namespace subfdc::cli
