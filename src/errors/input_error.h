#pragma once

#include <stdexcept>
#include <string>

namespace cmgatlas {

/// Bad user input (config, CLI flag, file), thrown by every layer and caught by the CLI. Its own layer: the physics
/// core throws it but does not own it. The message names the field, the value and the rule, e.g.
/// `maneuver.angle_deg = 270: must be in [0, 180]`. The CLI prints it and exits with status 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace cmgatlas
