#pragma once

#include <string>
#include <string_view>

namespace cmgatlas::io {

/// SHA-256 (OpenSSL's libcrypto) as 64 lower-case hex digits: the stage cache's keys and checksums.
std::string sha256_hex(std::string_view data);

/// The SHA-256 of a file's bytes; throws std::runtime_error naming the file when it cannot be read.
std::string sha256_of_file(const std::string& path);

}  // namespace cmgatlas::io
