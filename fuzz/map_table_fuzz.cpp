// libFuzzer harness: the map-table reader (map.csv, read by merge, mesh --map, plot and the report). Any input returns
// a table or throws InputError "map.csv:LINE:COLUMN ...".
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "atlas/maps.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cmgatlas::fuzz::read_or_reject(
      data, size, "map.csv:", [](std::string_view text) { cmgatlas::atlas::parse_map_table(text, "map.csv"); });
}
