#include "io/base64.h"

#include <algorithm>
#include <iterator>
#include <optional>
#include <stdexcept>

#include "io/text_file.h"

extern "C" {  // libb64's header has no C++ guard
#include <b64/cencode.h>
}

namespace cmgatlas::io {
namespace {

// libb64 takes int lengths: longer input goes through in chunks, the encoder state carrying partial groups across.
constexpr size_t kChunkBytes = size_t{1} << 20;

// libb64 1.2 breaks its output every 72 characters and ends it with a line break, with no option to turn that off.
void append_without_line_breaks(std::string& out, const char* code, int length) {
  std::copy_if(code, code + length, std::back_inserter(out), [](char c) { return c != '\n'; });
}

}  // namespace

std::string base64_encode(std::string_view bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  // At most 4 characters per 3 bytes (plus a carried partial group) and a line break per 72: 2 per byte is ample.
  std::string code(2 * kChunkBytes, '\0');
  base64_encodestate state;
  base64_init_encodestate(&state);
  for (size_t i = 0; i < bytes.size(); i += kChunkBytes) {
    const int n = static_cast<int>(std::min(kChunkBytes, bytes.size() - i));
    append_without_line_breaks(out, code.data(), base64_encode_block(bytes.data() + i, n, code.data(), &state));
  }
  append_without_line_breaks(out, code.data(), base64_encode_blockend(code.data(), &state));
  return out;
}

std::string base64_of_file(const std::string& path) {
  const std::optional<std::string> bytes = read_text_file(path);
  if (!bytes) throw std::runtime_error(path + ": cannot be read for base64 encoding");
  return base64_encode(*bytes);
}

}  // namespace cmgatlas::io
