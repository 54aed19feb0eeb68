#include "render/axis_range.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cmgatlas::render {

AxisRange drawable_range(double lo, double hi) {
  if (!std::isfinite(lo) && !std::isfinite(hi)) lo = hi = 0.0;
  if (!std::isfinite(lo)) lo = hi;
  if (!std::isfinite(hi)) hi = lo;
  if (hi < lo) std::swap(lo, hi);
  lo = std::clamp(lo, -kMaxMagnitude, kMaxMagnitude);
  hi = std::clamp(hi, -kMaxMagnitude, kMaxMagnitude);
  const double scale = std::max(std::abs(lo), std::abs(hi));
  if (scale <= kTinyMagnitude) return {-kZeroHalfSpan, kZeroHalfSpan};
  if (hi - lo > kRoundingUlps * std::numeric_limits<double>::epsilon() * scale) return {lo, hi};
  const double centre = 0.5 * lo + 0.5 * hi;
  const double half = kFixedRelativeHalfSpan * std::abs(centre);
  return {centre - half, centre + half};
}

AxisRange finite_extent(const std::vector<double>& values) {
  AxisRange r{INFINITY, -INFINITY};
  for (double v : values)
    if (std::isfinite(v)) r.lo = std::min(r.lo, v), r.hi = std::max(r.hi, v);
  return r;
}

}  // namespace cmgatlas::render
