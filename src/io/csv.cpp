#include "io/csv.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <set>

#include "errors/input_error.h"
#include "io/text_file.h"

namespace cmgatlas::io {
namespace {

[[noreturn]] void fail(const std::string& source, int line, int column, const std::string& rule) {
  throw InputError(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + rule);
}

// Splits the text into records of fields, each record with its first line.
struct Record {
  std::vector<std::string> fields;
  int line = 1;
};

std::vector<Record> records(std::string_view text, const std::string& source) {
  std::vector<Record> out;
  Record rec;
  std::string field;
  int line = 1, column = 1;
  bool quoted = false, after_quote = false, any = false;
  auto end_field = [&] {
    rec.fields.push_back(std::move(field));
    field.clear();
    after_quote = false;
  };
  for (size_t i = 0; i < text.size(); ++i, ++column) {
    const char c = text[i];
    if (c == '\0') fail(source, line, column, "NUL byte: not a text CSV");
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i, ++column;
      } else if (c == '"') {
        quoted = false, after_quote = true;
      } else {
        field += c;
        if (c == '\n') ++line, column = 0;
      }
      continue;
    }
    if (c == ',') {
      end_field();
      any = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      end_field();
      out.push_back(std::move(rec));
      rec = Record{};
      any = false;
      rec.line = ++line;
      column = 0;
    } else if (after_quote) {
      fail(source, line, column, "text after a closing quote (quote the whole field, double the quotes inside)");
    } else if (c == '"') {
      if (!field.empty()) fail(source, line, column, "a quote inside an unquoted field");
      quoted = true;
      any = true;
    } else {
      field += c;
      any = true;
    }
  }
  if (quoted) fail(source, line, column, "unterminated quoted field");
  if (any || !rec.fields.empty() || !field.empty()) {
    end_field();
    out.push_back(std::move(rec));
  }
  return out;
}

}  // namespace

CsvTable parse_csv(std::string_view text, const std::string& source) {
  CsvTable t;
  t.source = source;
  std::vector<Record> recs = records(text, source);
  if (recs.empty()) fail(source, 1, 1, "empty file: expected a header line");
  t.header = std::move(recs[0].fields);
  std::set<std::string> names;
  for (size_t i = 0; i < t.header.size(); ++i) {
    if (t.header[i].empty()) fail(source, recs[0].line, static_cast<int>(i + 1), "empty column name in the header");
    if (!names.insert(t.header[i]).second)
      fail(source, recs[0].line, static_cast<int>(i + 1), "column \"" + t.header[i] + "\" appears twice in the header");
  }
  for (size_t r = 1; r < recs.size(); ++r) {
    if (recs[r].fields.size() != t.header.size())
      fail(source, recs[r].line, 1,
           "row has " + std::to_string(recs[r].fields.size()) + " fields, the header " +
               std::to_string(t.header.size()));
    t.rows.push_back(std::move(recs[r].fields));
    t.row_lines.push_back(recs[r].line);
  }
  return t;
}

CsvTable read_csv_file(const std::string& path) {
  const std::optional<std::string> text = read_text_file(path);
  if (!text) throw InputError(path + ": cannot be read");
  return parse_csv(*text, path);
}

namespace {

bool needs_quotes(std::string_view text) {
  // A plain loop: find_first_of searches the four characters once per character of the text.
  for (const char c : text)
    if (c == ',' || c == '"' || c == '\r' || c == '\n') return true;
  return false;
}

void append_csv_field(std::string& out, std::string_view text) {
  if (!needs_quotes(text)) {
    out += text;
    return;
  }
  out += '"';
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace

std::string csv_field(std::string_view text) {
  std::string out;
  append_csv_field(out, text);
  return out;
}

void append_csv_line(std::string& out, const std::vector<std::string>& fields) {
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i) out += ',';
    append_csv_field(out, fields[i]);
  }
  out += '\n';
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string s;
  append_csv_line(s, fields);
  return s;
}

CsvReader::CsvReader(const CsvTable& table) : table_(table) {
  for (size_t i = 0; i < table.header.size(); ++i) index_.emplace(table.header[i], i);
}

size_t CsvReader::column(std::string_view name) const {
  const auto it = index_.find(name);
  if (it == index_.end())
    throw InputError(table_.source + ":1: column \"" + std::string(name) + "\" is missing from the header");
  return it->second;
}

bool CsvReader::has_column(std::string_view name) const { return index_.find(name) != index_.end(); }

std::string CsvReader::where(size_t row, size_t column) const {
  return table_.source + ":" + std::to_string(table_.row_lines[row]) + ":" + std::to_string(column + 1) + " (" +
         table_.header[column] + ")";
}

const std::string& CsvReader::text(size_t row, size_t column) const { return table_.rows[row][column]; }

double CsvReader::number(size_t row, size_t column) const {
  const std::string& s = text(row, column);
  if (s.empty()) throw InputError(where(row, column) + ": empty, expected a number");
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v))
    throw InputError(where(row, column) + " = \"" + s + "\": not a finite number");
  return v;
}

std::optional<double> CsvReader::optional_number(size_t row, size_t column) const {
  if (text(row, column).empty()) return std::nullopt;
  return number(row, column);
}

long long CsvReader::integer(size_t row, size_t column, long long lo, long long hi) const {
  const std::string& s = text(row, column);
  long long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size())
    throw InputError(where(row, column) + " = \"" + s + "\": not an integer");
  if (v < lo || v > hi)
    throw InputError(where(row, column) + " = " + s + ": must be in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return v;
}

const std::string& CsvReader::choice(size_t row, size_t column, const std::vector<std::string>& allowed) const {
  const std::string& s = text(row, column);
  for (const std::string& a : allowed)
    if (s == a) return s;
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
  throw InputError(where(row, column) + " = \"" + s + "\": must be one of " + list);
}

}  // namespace cmgatlas::io
