// validate(const OptimalOptions&): each option's rule, the option named by its member ("optimal.starts").
#include <charconv>
#include <cmath>
#include <string>

#include "errors/input_error.h"
#include "optimal/time_optimal.h"

namespace cmgatlas {
namespace {

std::string number_text(double v) {
  char b[32];
  return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}

[[noreturn]] void refuse(const std::string& member, const std::string& value, const std::string& rule) {
  throw InputError("optimal." + member + " = " + value + ": must " + rule);
}

void check_count(int value, const CountRange& range, const std::string& member) {
  if (!range.contains(value)) refuse(member, std::to_string(value), std::string("be a whole number in ") + range.text);
}

void check_at_least(int value, int lo, const std::string& member) {
  if (value < lo) refuse(member, std::to_string(value), "be >= " + std::to_string(lo));
}

// `value` finite and above `lo` (at least `lo` when `inclusive`).
void check_above(double value, double lo, bool inclusive, const std::string& member) {
  if (std::isfinite(value) && (inclusive ? value >= lo : value > lo)) return;
  refuse(member, number_text(value), std::string("be finite and ") + (inclusive ? ">= " : "> ") + number_text(lo));
}

}  // namespace

void validate(const OptimalOptions& o) {
  check_count(o.starts, kOptimalStarts, "starts");
  if (o.segments != 0 && !kOptimalSegments.contains(o.segments))
    refuse("segments", std::to_string(o.segments),
           std::string("be auto or a whole number in ") + kOptimalSegments.text);
  check_count(o.max_segments, kOptimalMaxSegments, "max_segments");
  if (o.segments > o.max_segments)
    refuse("segments", std::to_string(o.segments),
           "not exceed optimal.max_segments = " + std::to_string(o.max_segments));
  check_above(o.attitude_tolerance_rad, 0.0, false, "attitude_tolerance_rad");
  check_above(o.bound_tolerance, 0.0, false, "bound_tolerance");
  check_above(o.final_rate_tolerance_rad_s, 0.0, false, "final_rate_tolerance_rad_s");
  check_above(o.final_momentum_tolerance, 0.0, false, "final_momentum_tolerance");
  check_above(o.final_gimbal_tolerance_rad, 0.0, false, "final_gimbal_tolerance_rad");
  check_at_least(o.max_iterations, 1, "max_iterations");
  check_above(o.max_wall_time_s, 0.0, true, "max_wall_time_s");
  check_above(o.max_solve_wall_time_s, 0.0, true, "max_solve_wall_time_s");
  check_above(o.T_widening, 1.0, false, "T_widening");
  check_at_least(o.max_T_widenings, 0, "max_T_widenings");
}

}  // namespace cmgatlas
