// libFuzzer harness: the map-table reader (map.csv, read by merge, mesh --map, plot and the report). Any input returns
// a table or throws InputError "map.csv:LINE:COLUMN ...".
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "app/map_table.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    cmgatlas::app::parse_map_table(text, "map.csv");
  } catch (const cmgatlas::InputError& e) {
    cmgatlas::fuzz::require_names_source(e, "map.csv:");
  }
  return 0;
}
