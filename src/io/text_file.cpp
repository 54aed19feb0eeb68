#include "io/text_file.h"

#include <fstream>
#include <sstream>

namespace cmgatlas::io {

std::optional<std::string> read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace cmgatlas::io
