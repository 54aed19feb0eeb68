#include "mesh/colormap.h"

#include <algorithm>
#include <cmath>

#include "errors/input_error.h"

namespace cmgatlas {
namespace {

// Matplotlib's viridis sampled at 11 equally spaced points (sRGB, 0–1).
const std::vector<std::array<double, 3>> kViridis = {
    {0.267004, 0.004874, 0.329415}, {0.282623, 0.140926, 0.457517}, {0.253935, 0.265254, 0.529983},
    {0.206756, 0.371758, 0.553117}, {0.163625, 0.471133, 0.558148}, {0.127568, 0.566949, 0.550556},
    {0.134692, 0.658636, 0.517649}, {0.266941, 0.748751, 0.440573}, {0.477504, 0.821444, 0.318195},
    {0.741388, 0.873449, 0.149561}, {0.993248, 0.906157, 0.143936}};
const std::vector<std::array<double, 3>> kGray = {{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};

}  // namespace

std::vector<std::string> Colormap::names() { return {"viridis", "gray"}; }

Colormap Colormap::by_name(const std::string& name, const std::string& field) {
  Colormap c;
  c.name_ = name;
  if (name == "viridis")
    c.stops_ = kViridis;
  else if (name == "gray")
    c.stops_ = kGray;
  else
    throw InputError(field + " = \"" + name + "\": unknown colour map; expected viridis or gray");
  return c;
}

std::array<std::uint8_t, 3> Colormap::operator()(double t) const {
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
  const double x = t * static_cast<double>(stops_.size() - 1);
  const size_t i = std::min(static_cast<size_t>(x), stops_.size() - 2);
  const double f = x - static_cast<double>(i);
  std::array<std::uint8_t, 3> rgb{};
  for (int k = 0; k < 3; ++k)
    rgb[k] = static_cast<std::uint8_t>(std::lround(255.0 * ((1 - f) * stops_[i][k] + f * stops_[i + 1][k])));
  return rgb;
}

}  // namespace cmgatlas
