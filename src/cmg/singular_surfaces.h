#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cmg/spacecraft.h"

namespace cmgatlas {

/// One named singular surface of the roof array (Fig. 2), as data that meshing code samples.
struct SingularPart {
  enum class Kind { kSheet, kDisk };
  std::string name;  ///< e.g. "sheet_4H_upper", "disk_x_plus"
  Kind kind = Kind::kSheet;
  bool is_external = false;  ///< part of the momentum envelope (true) or inside it (false)
  // kSheet: z = z_sign · 2hw (√(1-(y/2hw)²) + xy_sign · √(1-(x/2hw)²)) over |x|, |y| ≤ 2hw (Eq. 14).
  int z_sign = 1;
  int xy_sign = 1;
  // kDisk: centre, unit normal and radius 2hw; Eq. 15 (normal y) and Eq. 16 (normal x).
  Eigen::Vector3d centre_Nms = Eigen::Vector3d::Zero();  ///< [N*m*s]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();     ///< [-]
  double radius_Nms = 0.0;                               ///< [N*m*s]
};

/// The eight singular parts for wheel momentum hw: four Eq. 14 sheets (two external 4H, two internal) and the six
/// disks of Eqs. 15–16 at x, y ∈ {-2hw, 0, 2hw} (the ±2hw ones external 2H faces, the 0 ones internal): ten in
/// all.
std::vector<SingularPart> singular_parts(double hw_Nms);

/// Height z [N*m*s] of an Eq. 14 sheet at (x, y) [N*m*s], |x|, |y| ≤ 2hw.
double singular_sheet_height(const SingularPart& sheet, double x_Nms, double y_Nms, double hw_Nms);

/// Gimbal angles [rad] of an Eq. 14 (4H-type) singular state: θ3 = π - θ1, θ4 = π - θ2 (Eq. 25).
/// Its momentum is hw [-2c2, 2c1, 2s1 + 2s2].
Vector4d singular_sheet_gimbals(double theta1_rad, double theta2_rad);

/// Gimbal angles [rad] of a singular state whose momentum is `h_Nms`, a point of `part` (within 1e-9 of it): on a
/// sheet the Eq. 25 state (θ1, θ2 from h_y = 2hw cos θ1, h_x = -2hw cos θ2 and the sheet's signs); on a disk two
/// gimbals at 0 or π (the 2H pair that sets the disk's offset, Eqs. 15–16) and the other two as the two-link
/// solution that reaches the point within the disk.
Vector4d singular_part_gimbals(const SingularPart& part, const Eigen::Vector3d& h_Nms, double hw_Nms);

}  // namespace cmgatlas
