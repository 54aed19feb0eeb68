#include "io/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace cmgatlas::io {

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  if (out) out << content;
  // Closed and checked before the rename: a full disk shows at the flush, and then no short file takes the name.
  if (out) out.close();
  if (!out) {
    const std::string why = std::strerror(errno);
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path + " (" + why + ")");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace cmgatlas::io
