// libFuzzer harness: the --baseline reader of report.json metrics. Any input returns the metrics or throws
// InputError "report.json: ...".
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "app/baseline.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    cmgatlas::app::parse_report_metrics(text, "report.json");
  } catch (const cmgatlas::InputError& e) {
    cmgatlas::fuzz::require_names_source(e, "report.json: ");
  }
  return 0;
}
