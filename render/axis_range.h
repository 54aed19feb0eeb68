#pragma once

#include <vector>

namespace cmgatlas::render {

/// A span at or below this many ulps of max(|lo|, |hi|) is rounding, not data. PLplot's tick loop never ends on a
/// span of 2 to 4 ulps (measured with plenv and plbox at centres from 1e-5 to 1e300; 5 ulps and more finish): 64 is
/// far above that and far below any span a tick label can show (about 1.4e-14 of the value).
inline constexpr double kRoundingUlps = 64.0;
/// Half the span drawn around a single value v: 0.1% of |v|, so that the ticks and bins around it are round numbers.
inline constexpr double kFixedRelativeHalfSpan = 1e-3;
/// Half the span drawn around 0, which has no magnitude of its own to scale by: ticks at -1, 0 and 1.
inline constexpr double kZeroHalfSpan = 1.0;
/// Values of at most this magnitude are 0 to a plot: a fixed span around them would be a few subnormal ulps wide.
inline constexpr double kTinyMagnitude = 1e-280;
/// The ends are clamped to ±kMaxMagnitude, so that hi - lo and its fractions are finite.
inline constexpr double kMaxMagnitude = 1e300;

/// A closed interval to draw an axis, a colour bar or histogram bins over.
struct AxisRange {
  double lo = 0.0, hi = 1.0;
};

/// [lo, hi] made safe to draw: ordered, finite and at most ±kMaxMagnitude, with a span that tick and bin arithmetic
/// can divide. A span of at most kRoundingUlps ulps of max(|lo|, |hi|) (every value equal, or 0.2 ± 4e-17) becomes
/// v ± kFixedRelativeHalfSpan·|v| around its centre v, and ±kZeroHalfSpan around a v of at most kTinyMagnitude. A
/// non-finite end takes the other's value; two non-finite ends (no data) are 0.
AxisRange drawable_range(double lo, double hi);

/// The smallest and largest finite value of `values` (lo > hi when there is none: +inf and -inf).
AxisRange finite_extent(const std::vector<double>& values);

}  // namespace cmgatlas::render
