#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cmgatlas::io {

/// A CSV table as text fields (RFC 4180: comma-separated, fields with a comma, quote or line break in double quotes,
/// quotes doubled). Every row has as many fields as the header.
struct CsvTable {
  std::string source;                          ///< file name for messages
  std::vector<std::string> header;             ///< column names, unique
  std::vector<std::vector<std::string>> rows;  ///< fields per row
  std::vector<int> row_lines;                  ///< 1-based line of each row in the source
};

/// Parses CSV text; throws InputError "SOURCE:LINE:COLUMN: rule" for an unterminated quote, a stray quote, a row with
/// the wrong number of fields, an empty or duplicated header name, or a NUL byte.
CsvTable parse_csv(std::string_view text, const std::string& source);

/// Reads and parses a CSV file; throws InputError naming the file when it cannot be read.
CsvTable read_csv_file(const std::string& path);

/// One field as CSV writes it: quoted (quotes doubled) when it holds a comma, a quote or a line break.
std::string csv_field(std::string_view text);

/// One CSV line (with "\n") from fields.
std::string csv_line(const std::vector<std::string>& fields);
/// The same line appended to `out`: a table's lines written in place, with no string per line or field.
void append_csv_line(std::string& out, const std::vector<std::string>& fields);

/// Typed access to one table with messages that name file, line and column.
class CsvReader {
 public:
  explicit CsvReader(const CsvTable& table);

  /// The index of a column; throws InputError naming the file and the column when it is missing.
  size_t column(std::string_view name) const;
  bool has_column(std::string_view name) const;

  const std::string& text(size_t row, size_t column) const;
  /// A finite number (strtod syntax, the whole field); throws InputError naming file:line:column otherwise.
  double number(size_t row, size_t column) const;
  /// Empty field -> nullopt; otherwise as number().
  std::optional<double> optional_number(size_t row, size_t column) const;
  /// An integer in [lo, hi]; throws InputError naming file:line:column otherwise.
  long long integer(size_t row, size_t column, long long lo, long long hi) const;
  /// One of `allowed`; throws InputError listing them otherwise.
  const std::string& choice(size_t row, size_t column, const std::vector<std::string>& allowed) const;

  /// "SOURCE:LINE:COLUMN (NAME)" of a field, for messages.
  std::string where(size_t row, size_t column) const;

 private:
  const CsvTable& table_;
  std::map<std::string, size_t, std::less<>> index_;  ///< column name -> index, built once
};

}  // namespace cmgatlas::io
