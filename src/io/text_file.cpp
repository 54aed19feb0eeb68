#include "io/text_file.h"

#include <fstream>
#include <sstream>

namespace cmgatlas::io {

std::optional<std::string> read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  // A directory opens and fails on the first read (EISDIR): peek() sets badbit. Without this check it read as "".
  if (in.peek() == std::char_traits<char>::eof()) return in.bad() ? std::nullopt : std::optional<std::string>("");
  std::ostringstream os;
  os << in.rdbuf();
  if (!os) return std::nullopt;  // a read error part-way
  return os.str();
}

}  // namespace cmgatlas::io
