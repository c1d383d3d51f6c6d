#include "io/csv_table.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace usvtune {
namespace {

std::string_view Trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string> SplitCells(std::string_view line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.emplace_back(
        Trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

}  // namespace

CsvTable CsvTable::ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CsvError(path + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw CsvError(path + ": read error");
  return Parse(text.str(), path);
}

CsvTable CsvTable::Parse(std::string_view text, std::string source) {
  CsvTable t;
  t.source_ = std::move(source);
  int line_no = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    const std::string_view line =
        text.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start);
    start = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line_no;
    if (Trim(line).empty()) continue;
    std::vector<std::string> cells = SplitCells(line);
    if (t.header_.empty()) {
      t.header_line_ = line_no;
      t.header_ = std::move(cells);
      for (std::size_t i = 0; i < t.header_.size(); ++i) {
        if (t.header_[i].empty())
          t.Fail(line_no, "column " + std::to_string(i + 1) + " of the header has no name");
        for (std::size_t j = 0; j < i; ++j)
          if (t.header_[j] == t.header_[i])
            t.Fail(line_no, "column name \"" + t.header_[i] + "\" appears twice in the header");
      }
      continue;
    }
    if (cells.size() != t.header_.size())
      t.Fail(line_no, "has " + std::to_string(cells.size()) + " cells; the header has " +
                          std::to_string(t.header_.size()));
    t.rows_.push_back({line_no, std::move(cells)});
  }
  if (t.header_.empty()) throw CsvError(t.source_ + ": empty file (no header line)");
  return t;
}

void CsvTable::Fail(int line, std::string_view what) const {
  throw CsvError(source_ + ":" + std::to_string(line) + ": " + std::string(what));
}

std::optional<std::size_t> CsvTable::FindColumn(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  return std::nullopt;
}

std::size_t CsvTable::RequireColumn(std::string_view name) const {
  if (const std::optional<std::size_t> c = FindColumn(name)) return *c;
  std::string names;
  for (const std::string& h : header_) names += (names.empty() ? "" : ",") + h;
  Fail(header_line_, "missing column \"" + std::string(name) + "\" (header: " + names + ")");
}

std::vector<double> CsvTable::Numeric(std::string_view name) const {
  const std::size_t c = RequireColumn(name);
  std::vector<double> out;
  out.reserve(rows_.size());
  for (const Row& row : rows_) {
    const std::string& cell = row.cells[c];
    const std::string where = "column " + std::to_string(c + 1) + " \"" + header_[c] + "\": ";
    double x = 0.0;
    // from_chars rejects a leading '+', which strtod-style writers rarely
    // emit; allow it.
    const char* first = cell.data() + (cell.size() > 1 && cell[0] == '+' ? 1 : 0);
    const char* last = cell.data() + cell.size();
    const auto [end, ec] = std::from_chars(first, last, x);
    if (cell.empty()) Fail(row.line, where + "empty cell");
    if (ec == std::errc::result_out_of_range)
      Fail(row.line, where + "\"" + cell + "\" is out of the range of a double");
    if (ec != std::errc() || end != last)
      Fail(row.line, where + "\"" + cell + "\" is not a number");
    if (!std::isfinite(x)) Fail(row.line, where + "\"" + cell + "\" is not finite");
    out.push_back(x);
  }
  return out;
}

}  // namespace usvtune
