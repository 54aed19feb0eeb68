#include "cmg/singular_surfaces.h"

#include <algorithm>
#include <cmath>
#include <numbers>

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

}  // namespace cmgatlas
