#pragma once
// The one CSV reader: header-driven, remembering the line of every row, so each later
// complaint can name file:line; and the one way to write a CSV field.

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace yolotag::common {

struct CsvRow {
  std::size_t line = 0;
  std::vector<std::string> fields;
};

class CsvTable {
 public:
  // Parses `text`; blank lines and lines starting with '#' are skipped. The first remaining
  // line is the header. Throws InputError for an empty file, a header without data rows
  // (when `require_rows`), duplicate column names and rows whose field count differs from
  // the header's.
  CsvTable(const std::string& text, std::string name, bool require_rows = true);

  const std::string& name() const { return name_; }
  const std::vector<std::string>& header() const { return header_; }
  const std::vector<CsvRow>& rows() const { return rows_; }
  std::size_t header_line() const { return header_line_; }

  std::optional<std::size_t> column(const std::string& name) const;
  // Throws InputError listing every missing column and the header found.
  std::vector<std::size_t> require(const std::vector<std::string>& names) const;

  // Numeric value of a field; throws InputError naming file:line and column when the field
  // is empty, not a number, or not finite.
  double number(const CsvRow& row, std::size_t column) const;
  bool empty(const CsvRow& row, std::size_t column) const;

 private:
  std::string name_;
  std::vector<std::string> header_;
  std::map<std::string, std::size_t> index_;
  std::vector<CsvRow> rows_;
  std::size_t header_line_ = 0;
};

// Splits one line at `sep`, trimming spaces and a trailing '\r' around each field.
std::vector<std::string> split_fields(const std::string& line, char sep);
// Strict number parse: the whole field must be a finite number. nullopt otherwise.
std::optional<double> parse_finite(const std::string& field);

// Reads a whole file as text; throws InputError naming it when it cannot be opened.
std::string read_text_file(const std::string& path);

}  // namespace yolotag::common
