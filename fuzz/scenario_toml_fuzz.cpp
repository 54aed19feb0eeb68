// libFuzzer harness: the TOML scenario reader. Any input returns a scenario or throws InputError naming the source;
// an accepted scenario prints as TOML that reads back to the same scenario.
#include <cstddef>
#include <cstdint>
#include <string>

#include "config/scenario.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  cmgatlas::Scenario scenario;
  try {
    scenario = cmgatlas::scenario_from_toml(std::string(reinterpret_cast<const char*>(data), size), "fuzz.toml");
  } catch (const cmgatlas::InputError& e) {
    cmgatlas::fuzz::require_names_source(e, "fuzz.toml: ");
    return 0;
  }
  // The printed scenario must read back; an InputError escaping from here is a bug the fuzzer reports.
  const std::string printed = cmgatlas::scenario_to_toml(scenario);
  const std::string reprinted = cmgatlas::scenario_to_toml(cmgatlas::scenario_from_toml(printed, "printed.toml"));
  cmgatlas::fuzz::require(reprinted == printed, "scenario_to_toml reads back to the same scenario");
  return 0;
}
