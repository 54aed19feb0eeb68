#include "maneuver/array_gimbal_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "cmg/array_inverse_kinematics.h"
#include "cmg/roof_array.h"

namespace cmgatlas {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// [rad] travels closer than this tie (rounding), as the scan of the roof's GimbalSearch ties them.
constexpr double kTieRad = 1e-12;
// 256 samples a branch for array_inverse_kinematics: on latlong:15 at 10° and 60° (532 maneuvers of the standard
// pyramid) T equals that with 1024 to 1e-13 s; with 64 or 128, one maneuver's T differed by 4e-4 s.
constexpr int kIkSamples = 256;

// The CMG to hold: θ4, unless CMGs 1–3 share one gimbal axis; then the last whose removal leaves two axes apart.
int held_cmg_of(const CmgArray& arr) {
  for (int c = 3; c >= 0; --c)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (i != c && j != c && arr.gimbal_axis(i).cross(arr.gimbal_axis(j)).norm() > 1e-9) return c;
  return 3;  // all four parallel: CmgArray::custom refuses such an array
}

double grid_angle(int k, int samples) { return -std::numbers::pi + 2.0 * std::numbers::pi * k / samples; }

}  // namespace

ArrayGimbalSearch::ArrayGimbalSearch(const CmgArray& array, const Vector4d& theta0, int samples, Roots roots)
    : array_(array), theta0_(theta0), held_(held_cmg_of(array)), samples_(samples), roots_(roots) {
  std::array<int, 3> others{};
  for (int i = 0, n = 0; i < 4; ++i)
    if (i != held_) others[n++] = i;
  solved_ = ThreeCmgInverse::conditioned_order(array, others);
  inverse_.emplace(array, solved_, Eigen::Vector3d(theta0[solved_[0]], theta0[solved_[1]], theta0[solved_[2]]));
  for (int k = 0; k < samples; ++k) {
    held_momentum_.push_back(array.cmg_direction(held_, grid_angle(k, samples)));
    held_travel_.push_back(std::abs(wrap_angle(grid_angle(k, samples) - theta0[held_])));
    by_travel_.emplace_back(held_travel_.back(), k);
  }
  std::sort(by_travel_.begin(), by_travel_.end());
}

template <class Visit>
void ArrayGimbalSearch::visit_solutions(int k, const Eigen::Vector3d& h0, double max_travel, const Visit& visit) const {
  if (roots_ == Roots::kExact) {
    thread_local std::vector<Eigen::Vector3d> three;
    three.clear();
    if (inverse_->solve(h0 - held_momentum_[k], max_travel, three) == ThreeCmgInverse::Outcome::kSolved) {
      for (const Eigen::Vector3d& t : three) {
        Vector4d theta;
        theta[held_] = grid_angle(k, samples_);
        for (int j = 0; j < 3; ++j) theta[solved_[j]] = t[j];
        visit(theta, gimbal_travel_inf(theta, theta0_));
      }
      return;
    }
  }
  const Eigen::VectorXd th0 = theta0_;
  const ArrayIkResult ik = array_inverse_kinematics(
      array_, h0, {held_}, Eigen::VectorXd::Constant(1, grid_angle(k, samples_)), kIkSamples, &th0);
  for (const Eigen::VectorXd& th : ik.solutions) visit(Vector4d(th), gimbal_travel_inf(Vector4d(th), theta0_));
}

GimbalSearch::Result ArrayGimbalSearch::nearest_on_grid(const Eigen::Vector3d& h0) const {
  GimbalSearch::Result best;
  for (int k = 0; k < samples_; ++k) {
    // Every solution at k travels at least as far as the held CMG: none there can beat the best by a tie.
    if (best.found && held_travel_[k] >= best.travel_rad - kTieRad) continue;
    visit_solutions(k, h0, best.found ? best.travel_rad : GimbalSearch::kNoTravelBound,
                    [&](const Vector4d& theta, double travel) {
                      if (best.found && !(travel < best.travel_rad - kTieRad)) return;
                      best.found = true;
                      best.travel_rad = travel;
                      best.theta_rad = theta;
                      best.grid_index = k;
                    });
  }
  return best;
}

double ArrayGimbalSearch::travel_on_grid(const Eigen::Vector3d& h0, double max_travel) const {
  double best = -1.0;
  for (const auto& [bound, k] : by_travel_) {
    const double limit = std::min(best < 0.0 ? kInf : best, max_travel);
    if (bound > limit + kTieRad) return best < 0.0 ? -2.0 : best;
    visit_solutions(k, h0, limit + kTieRad, [&](const Vector4d&, double travel) {
      if (best < 0.0 || travel < best) best = travel;
    });
  }
  // kExact looked only within max_travel: none there says nothing of beyond it.
  if (best < 0.0 && roots_ == Roots::kExact && max_travel < std::numbers::pi) return -2.0;
  return best;
}

}  // namespace cmgatlas
