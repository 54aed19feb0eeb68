// libFuzzer harness: the --baseline reader of report.json metrics. Any input returns the metrics or throws
// InputError "report.json: ...".
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "atlas/report.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cmgatlas::fuzz::read_or_reject(data, size, "report.json: ", [](std::string_view text) {
    cmgatlas::atlas::parse_report_metrics(text, "report.json");
  });
}
