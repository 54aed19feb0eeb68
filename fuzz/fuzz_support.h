#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "errors/input_error.h"

namespace cmgatlas::fuzz {

/// Aborts (a crash libFuzzer reports, with the input) when a reader's InputError does not start with `prefix`: every
/// reader here promises messages that name the source ("SOURCE: ..." or "SOURCE:LINE:COLUMN: ...").
inline void require_names_source(const InputError& e, std::string_view prefix) {
  const std::string_view message = e.what();
  if (message.size() > prefix.size() && message.substr(0, prefix.size()) == prefix) return;
  std::fprintf(stderr, "InputError without the source name \"%.*s\": \"%s\"\n", static_cast<int>(prefix.size()),
               prefix.data(), e.what());
  std::abort();
}

/// One harness run: `read(text)` must return or throw an InputError that starts with `prefix`; anything else escapes
/// and libFuzzer reports it.
template <typename Read>
int read_or_reject(const uint8_t* data, size_t size, std::string_view prefix, Read read) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    read(text);
  } catch (const InputError& e) {
    require_names_source(e, prefix);
  }
  return 0;
}

/// Aborts with a message when a property of an accepted input fails.
inline void require(bool holds, const char* what) {
  if (holds) return;
  std::fprintf(stderr, "property failed: %s\n", what);
  std::abort();
}

}  // namespace cmgatlas::fuzz
