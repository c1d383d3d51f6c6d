// A comma-separated table with a header row, read for its numeric columns:
// open-loop input schedules now, identification logs later. Cells are kept
// as text until a column is asked for, so columns nobody uses may hold
// anything; a requested column must be all finite numbers. Every error
// names the file, the line and the column, e.g.
//
//   input.csv:7: column 3 "tau_y": "abc" is not a number
//
// Format: the first non-empty line is the header; blank lines are skipped;
// cells are trimmed of spaces and tabs; CRLF line ends are accepted; a
// UTF-8 byte order mark before the header is skipped (as JSON input
// skips it: spreadsheet exports write one); no quoting (the cells are
// numbers).
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace usvtune {

class CsvError : public std::runtime_error {
 public:
  // Control characters are escaped as in ConfigError (a header cell may
  // hold any byte).
  explicit CsvError(const std::string& what);
};

class CsvTable {
 public:
  // Throws CsvError when the file cannot be read (or is a directory), has
  // no header, names a column twice, or a row has a different number of
  // cells than the header.
  static CsvTable ReadFile(const std::string& path);
  // `source` names the text in messages.
  static CsvTable Parse(std::string_view text, std::string source);

  const std::string& source() const { return source_; }
  const std::vector<std::string>& header() const { return header_; }
  std::size_t rows() const { return rows_.size(); }
  // The 1-based source line of the header.
  int header_line() const { return header_line_; }
  // The 1-based source line of data row `row` (for messages about values).
  int line(std::size_t row) const { return rows_[row].line; }

  std::optional<std::size_t> FindColumn(std::string_view name) const;
  // Throws CsvError naming the missing column and the header.
  std::size_t RequireColumn(std::string_view name) const;
  // The column's cells as finite doubles; throws CsvError naming the first
  // bad cell's line and column.
  std::vector<double> Numeric(std::string_view name) const;

 private:
  struct Row {
    int line;  // 1-based line in the source
    std::vector<std::string> cells;
  };
  [[noreturn]] void Fail(int line, std::string_view what) const;

  std::string source_;
  int header_line_ = 0;
  std::vector<std::string> header_;
  std::unordered_map<std::string, std::size_t> column_;  // header name → index
  std::vector<Row> rows_;
};

}  // namespace usvtune
