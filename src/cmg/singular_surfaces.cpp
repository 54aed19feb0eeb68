#include "cmg/singular_surfaces.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace cmgatlas {

std::vector<SingularPart> singular_parts(double hw) {
  std::vector<SingularPart> parts;
  const double r = 2.0 * hw;
  for (int z_sign : {1, -1}) {
    for (int xy_sign : {1, -1}) {
      SingularPart p;
      p.kind = SingularPart::Kind::kSheet;
      p.z_sign = z_sign;
      p.xy_sign = xy_sign;
      p.is_external = xy_sign > 0;  // same-sign sheets bound the envelope
      p.name =
          std::string(xy_sign > 0 ? "sheet_4H_external_" : "sheet_4H_internal_") + (z_sign > 0 ? "zplus" : "zminus");
      parts.push_back(p);
    }
  }
  const char* names[] = {"minus", "zero", "plus"};
  for (int axis : {0, 1}) {  // 0: disks normal to x (Eq. 16), 1: disks normal to y (Eq. 15)
    for (int k = -1; k <= 1; ++k) {
      SingularPart p;
      p.kind = SingularPart::Kind::kDisk;
      p.is_external = k != 0;
      p.normal = axis == 0 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      p.centre_Nms = p.normal * (k * r);
      p.radius_Nms = r;
      p.name = std::string(axis == 0 ? "disk_x_" : "disk_y_") + names[k + 1] + (k != 0 ? "_2H_external" : "_internal");
      parts.push_back(p);
    }
  }
  return parts;
}

double singular_sheet_height(const SingularPart& sheet, double x, double y, double hw) {
  const double r = 2.0 * hw;
  const double u = std::clamp(x / r, -1.0, 1.0), v = std::clamp(y / r, -1.0, 1.0);
  return sheet.z_sign * r * (std::sqrt(1.0 - v * v) + sheet.xy_sign * std::sqrt(1.0 - u * u));  // Eq. 14
}

Vector4d singular_sheet_gimbals(double theta1, double theta2) {
  return Vector4d(theta1, theta2, std::numbers::pi - theta1, std::numbers::pi - theta2);  // Eq. 25
}

namespace {

// Angles a, b of two unit vectors (cos a, sin a) + (cos b, sin b) = q, |q| <= 2: a = φ + δ, b = φ - δ.
std::pair<double, double> two_link(double q1, double q2) {
  const double phi = std::atan2(q2, q1), delta = std::acos(std::clamp(0.5 * std::hypot(q1, q2), 0.0, 1.0));
  return {phi + delta, phi - delta};
}

}  // namespace

Vector4d singular_part_gimbals(const SingularPart& p, const Eigen::Vector3d& h, double hw) {
  const double pi = std::numbers::pi;
  const Eigen::Vector3d q = h / hw;
  if (p.kind == SingularPart::Kind::kSheet) {
    // h = hw [-2 c2, 2 c1, 2 s1 + 2 s2] (Eq. 14); the sheet's signs fix sin θ1 = z_sign |sin θ1| and
    // sin θ2 = z_sign xy_sign |sin θ2|.
    const double v = std::acos(std::clamp(0.5 * q[1], -1.0, 1.0)), u = std::acos(std::clamp(-0.5 * q[0], -1.0, 1.0));
    return singular_sheet_gimbals(p.z_sign * v, p.z_sign * p.xy_sign * u);
  }
  const int offset = static_cast<int>(std::lround(p.centre_Nms.dot(p.normal) / (2.0 * hw)));  // -1, 0 or 1
  // The aligned pair: 0 and π (offset ±1) or both 0 (offset 0), so that its two cosines differ by 2·offset.
  const double first = offset < 0 ? pi : 0.0, second = offset > 0 ? pi : 0.0;
  if (p.normal.y() > 0.5) {
    // Eq. 15: h_y = hw (c1 - c3); (h_x, h_z) = hw [(-c2, s2) + (c4, s4)].
    const auto [a, b] = two_link(q[0], q[2]);
    return Vector4d(first, pi - a, second, b);
  }
  // Eq. 16: h_x = hw (c4 - c2); (h_y, h_z) = hw [(c1, s1) + (-c3, s3)].
  const auto [a, b] = two_link(q[1], q[2]);
  return Vector4d(a, second, pi - b, first);
}

}  // namespace cmgatlas
