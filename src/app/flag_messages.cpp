#include "app/flag_messages.h"

#include <cstdio>

namespace cmgatlas::app {

int failure_status(const std::string& message, int status) {
  std::fprintf(stderr, "cmgatlas: %s\n", message.c_str());
  return status;
}

std::string flag_message(const std::string& message, const std::vector<std::pair<std::string, std::string>>& fields) {
  for (const auto& [name, flag] : fields)
    if (message.rfind(name, 0) == 0 && message.size() > name.size() &&
        (message[name.size()] == ' ' || message[name.size()] == ':' || message[name.size()] == '['))
      return flag + message.substr(name.size());
  return message;
}

}  // namespace cmgatlas::app
