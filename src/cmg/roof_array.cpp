#include "cmg/roof_array.h"

#include <cmath>
#include <numbers>

namespace cmgatlas {

Eigen::Vector3d cmg_momentum(const Vector4d& theta, double hw) {
  const double c1 = std::cos(theta[0]), c2 = std::cos(theta[1]), c3 = std::cos(theta[2]), c4 = std::cos(theta[3]);
  const double s_sum = std::sin(theta[0]) + std::sin(theta[1]) + std::sin(theta[2]) + std::sin(theta[3]);
  return hw * Eigen::Vector3d(-c2 + c4, c1 - c3, s_sum);  // Eq. 7
}

Matrix34d cmg_jacobian(const Vector4d& theta) {
  const double s1 = std::sin(theta[0]), s2 = std::sin(theta[1]), s3 = std::sin(theta[2]), s4 = std::sin(theta[3]);
  const double c1 = std::cos(theta[0]), c2 = std::cos(theta[1]), c3 = std::cos(theta[2]), c4 = std::cos(theta[3]);
  Matrix34d A;  // Eq. 9
  A << 0.0, s2, 0.0, -s4, -s1, 0.0, s3, 0.0, c1, c2, c3, c4;
  return A;
}

Eigen::Vector3d cmg_momentum(const Spacecraft& sc, GimbalAngles theta, double hw) {
  if (sc.array.analytic_roof()) return cmg_momentum(Vector4d(theta), hw);  // Eq. 7
  Eigen::Vector3d h = Eigen::Vector3d::Zero();                             // no allocation in the solver's inner loops
  for (int i = 0; i < sc.array.size(); ++i) h += sc.array.cmg_direction(i, theta[i]);
  return hw * h;
}

GimbalJacobian cmg_jacobian(const Spacecraft& sc, GimbalAngles theta) { return sc.array.jacobian(theta); }

Eigen::Vector3d cmg_second_derivative(const Vector4d& th, int i) {
  switch (i) {  // minus Eq. 7's column i
    case 0:
      return {0.0, -std::cos(th[0]), -std::sin(th[0])};
    case 1:
      return {std::cos(th[1]), 0.0, -std::sin(th[1])};
    case 2:
      return {0.0, std::cos(th[2]), -std::sin(th[2])};
    default:
      return {-std::cos(th[3]), 0.0, -std::sin(th[3])};
  }
}

Eigen::Vector3d cmg_second_derivative(const Spacecraft& sc, GimbalAngles theta, int i) {
  return sc.array.second_derivative(theta, i);
}

double singularity_measure(const Vector4d& theta) {
  const Matrix34d A = cmg_jacobian(theta);
  return (A * A.transpose()).determinant();  // Eq. 10
}

double singularity_measure_eq12(const Vector4d& t) {
  const double a = std::sin(t[0]) * std::sin(t[1] + t[3]);
  const double b = std::sin(t[1]) * std::sin(t[0] + t[2]);
  const double c = std::sin(t[2]) * std::sin(t[1] + t[3]);
  const double d = std::sin(t[3]) * std::sin(t[0] + t[2]);
  return a * a + b * b + c * c + d * d;  // Eq. 12
}

double wrap_angle(double angle) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double w = std::remainder(angle, kTwoPi);  // in [-π, π]
  if (w <= -std::numbers::pi) w += kTwoPi;
  return w;
}

double gimbal_travel_inf(const Vector4d& theta, const Vector4d& theta0) {
  double m = 0.0;
  for (int i = 0; i < 4; ++i) m = std::max(m, std::abs(wrap_angle(theta[i] - theta0[i])));
  return m;
}

}  // namespace cmgatlas
