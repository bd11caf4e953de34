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

}  // namespace

int CsvTable::ColumnIndex(const std::string& name) const {
  for (std::size_t j = 0; j < header.size(); ++j) {
    if (header[j] == name) return static_cast<int>(j);
  }
  std::string present;
  for (const auto& h : header) present += (present.empty() ? "" : ", ") + h;
  throw CsvError(source + ": no column named \"" + name + "\" (columns: " + present + ")");
}

std::vector<double> CsvTable::Column(int index) const {
  std::vector<double> column;
  column.reserve(rows.size());
  for (const auto& row : rows) column.push_back(row.at(index));
  return column;
}

CsvTable ParseCsv(std::istream& in, const std::string& source) {
  CsvTable table;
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
    std::vector<double> row(fields.size());
    for (std::size_t j = 0; j < fields.size(); ++j) {
      const std::string_view f = fields[j];
      // from_chars rejects a leading '+', which spreadsheets write.
      const char* begin = f.data() + (f.size() > 1 && f[0] == '+' ? 1 : 0);
      const char* end = f.data() + f.size();
      const auto [ptr, ec] = std::from_chars(begin, end, row[j]);
      if (f.empty() || ec != std::errc() || ptr != end || !std::isfinite(row[j])) {
        throw CsvError(Where(source, line_no) + "column \"" + table.header[j] + "\": \"" +
                       std::string(f) + "\" is not a finite number");
      }
    }
    table.rows.push_back(std::move(row));
  }
  if (in.bad()) throw CsvError(source + ": read error");
  if (!have_header) throw CsvError(source + ": empty file (no header line)");
  return table;
}

CsvTable ReadCsvFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CsvError(path + ": cannot open file");
  return ParseCsv(in, path);
}

}  // namespace subfdc::cli
