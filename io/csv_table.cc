#include "io/csv_table.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/json_path.h"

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

CsvError::CsvError(const std::string& what) : std::runtime_error(EscapeControl(what)) {}

CsvTable CsvTable::ReadFile(const std::string& path) {
  // A directory opens as a stream that reads nothing: say what it is
  // rather than "empty file".
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw CsvError(path + ": is a directory, not a CSV file");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw CsvError(path + ": cannot open file" +
                   (err != 0 ? std::string(": ") + std::strerror(err) : std::string()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw CsvError(path + ": read error");
  return Parse(text.str(), path);
}

CsvTable CsvTable::Parse(std::string_view text, std::string source) {
  CsvTable t;
  t.source_ = std::move(source);
  int line_no = 0;
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  std::size_t start = text.substr(0, kBom.size()) == kBom ? kBom.size() : 0;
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
      // One hash lookup per column: a header of 100k names is checked in
      // linear time.
      t.column_.reserve(t.header_.size());
      for (std::size_t i = 0; i < t.header_.size(); ++i) {
        if (t.header_[i].empty())
          t.Fail(line_no, "column " + std::to_string(i + 1) + " of the header has no name");
        const auto [it, fresh] = t.column_.emplace(t.header_[i], i);
        if (!fresh)
          t.Fail(line_no,
                 "column name \"" + t.header_[i] + "\" appears twice in the header (columns " +
                     std::to_string(it->second + 1) + " and " + std::to_string(i + 1) + ")");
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
  const auto it = column_.find(std::string(name));
  if (it == column_.end()) return std::nullopt;
  return it->second;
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
