#pragma once

#include <string_view>

#include <Eigen/Dense>

namespace cmgatlas {

/// Which singular surface bounds the momentum envelope in a direction (Table 1).
/// Table 1's regions of the roof's envelope; kNotRoof for another array, which has no such regions.
enum class EnvelopeType { k2Hx, k2Hy, k4H, kNotRoof };

/// "2H-x", "2H-y", "4H" or "-".
std::string_view to_string(EnvelopeType type);

/// The envelope in one direction.
struct EnvelopeRadius {
  double h_env_Nms = 0.0;  ///< [N*m*s] largest CMG momentum along the direction
  EnvelopeType type = EnvelopeType::k4H;
};

/// Envelope radius along `direction` (any non-zero vector; it is normalised), Table 1:
/// |ĥ1| ≥ √2/2: 2hw/|ĥ1| (2H-x, Eq. 21, with Eq. 19 read as ĥ2² + ĥ3² ≤ ĥ1²);
/// |ĥ2| ≥ √2/2: 2hw/|ĥ2| (2H-y, Eq. 23); otherwise 4hw|ĥ3|/√(1 - 4ĥ1²ĥ2²) (4H, Eq. 29).
EnvelopeRadius envelope_radius(const Eigen::Vector3d& direction, double hw_Nms);

/// True when h [N*m*s] lies in the reachable momentum set, the Minkowski sum of the y–z disk of CMGs 1, 3 and the
/// x–z disk of CMGs 2, 4 (radius 2hw each): |x|, |y| ≤ 2hw and |z| ≤ √(4hw² - x²) + √(4hw² - y²).
bool is_in_momentum_set(const Eigen::Vector3d& h_Nms, double hw_Nms);

/// Volume of the momentum set [(N*m*s)^3]: 32π hw³ exactly.
double momentum_set_volume(double hw_Nms);

}  // namespace cmgatlas
