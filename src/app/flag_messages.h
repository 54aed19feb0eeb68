#pragma once

#include <string>
#include <utility>
#include <vector>

#include "errors/input_error.h"

namespace cmgatlas::app {

// The CLI's words for the library's: an InputError naming a library quantity ("map.grid = x: ...") says the flag
// instead ("--grid = x: ..."), and a command that fails says why on stderr.

/// Writes "cmgatlas: MESSAGE" to stderr and returns `status`: a command that finished without the result it was
/// asked for says why (docs/commands.md#exit-status).
int failure_status(const std::string& message, int status = 1);

/// The message with a leading library name from `fields` replaced by its flag.
std::string flag_message(const std::string& message, const std::vector<std::pair<std::string, std::string>>& fields);

/// `f()`, with the library's name of a quantity in an InputError replaced by the CLI's flag for it: the atlas layer
/// says "map.grid = x: ...", the map command "--grid = x: ...". `fields` maps library names to flags.
template <class F>
auto with_flags(const std::vector<std::pair<std::string, std::string>>& fields, F f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(flag_message(e.what(), fields));
  }
}

template <class F>
auto with_flag(const std::string& flag, F f) -> decltype(f()) {
  return with_flags({{flag.substr(2), flag}}, f);
}

}  // namespace cmgatlas::app
