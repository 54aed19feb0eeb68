#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cmgatlas {

/// A named colour map; t ∈ [0, 1] -> sRGB.
class Colormap {
 public:
  /// "viridis" (default, perceptually uniform) or "gray". Throws InputError naming `field` otherwise.
  static Colormap by_name(const std::string& name, const std::string& field = "colormap");
  static std::vector<std::string> names();

  std::array<std::uint8_t, 3> operator()(double t) const;
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::vector<std::array<double, 3>> stops_;  // equally spaced over [0, 1]
};

/// A fixed range shared by all meshes of one figure.
struct ColorRange {
  double lo = 0.0, hi = 1.0;
  double normalise(double v) const { return hi > lo ? (v - lo) / (hi - lo) : 0.5; }
};

}  // namespace cmgatlas
