// libFuzzer harness: the CSV reader and its typed field access. Any input returns a table or throws InputError
// "fuzz.csv:LINE:COLUMN: ..."; an accepted table written back with csv_line reads back to the same fields.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "io/csv.h"

namespace {

// Every typed accessor on every field: each returns or throws InputError naming the source.
void read_every_field(const cmgatlas::io::CsvTable& table) {
  const cmgatlas::io::CsvReader in(table);
  for (size_t r = 0; r < table.rows.size(); ++r) {
    for (size_t c = 0; c < table.header.size(); ++c) {
      for (int kind = 0; kind < 3; ++kind) {
        try {
          if (kind == 0)
            in.optional_number(r, c);
          else if (kind == 1)
            in.integer(r, c, -1000, 1000);
          else
            in.choice(r, c, {"ok", "failed"});
        } catch (const cmgatlas::InputError& e) {
          cmgatlas::fuzz::require_names_source(e, "fuzz.csv:");
        }
      }
    }
  }
  try {
    in.column("no such column");
  } catch (const cmgatlas::InputError& e) {
    cmgatlas::fuzz::require_names_source(e, "fuzz.csv:");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  cmgatlas::io::CsvTable table;
  try {
    table = cmgatlas::io::parse_csv(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csv");
  } catch (const cmgatlas::InputError& e) {
    cmgatlas::fuzz::require_names_source(e, "fuzz.csv:");
    return 0;
  }
  read_every_field(table);
  // What csv_line writes must read back; an InputError escaping from here is a bug the fuzzer reports.
  std::string written = cmgatlas::io::csv_line(table.header);
  for (const auto& row : table.rows) written += cmgatlas::io::csv_line(row);
  const cmgatlas::io::CsvTable again = cmgatlas::io::parse_csv(written, "written.csv");
  cmgatlas::fuzz::require(again.header == table.header && again.rows == table.rows,
                          "csv_line output reads back to the same fields");
  return 0;
}
