#pragma once

#include <string>
#include <string_view>

namespace cmgatlas::io {

/// The base64 of `bytes` (RFC 4648 section 4: the standard alphabet, '=' padding) as one line without line breaks,
/// e.g. for a data: URL. Encoded by libb64.
std::string base64_encode(std::string_view bytes);

/// base64_encode() of a whole file; throws std::runtime_error naming the file when it cannot be read.
std::string base64_of_file(const std::string& path);

}  // namespace cmgatlas::io
