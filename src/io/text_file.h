#pragma once

#include <optional>
#include <string>

namespace cmgatlas::io {

/// The whole file as bytes, or nullopt when it cannot be opened or read (a directory, a read error).
std::optional<std::string> read_text_file(const std::string& path);

}  // namespace cmgatlas::io
