#pragma once

#include <string>

namespace cmgatlas::io {

/// Writes `content` to `path` through a temporary file and a rename, so a reader never sees half a file.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace cmgatlas::io
