#include "maneuver/array_gimbal_search.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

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
// [-] |g_b × g_c| of the best pair of three CMGs at least this (30° apart): well conditioned for ThreeCmgInverse.
constexpr double kWellConditioned = 0.5;
// The largest |g_b × g_c| over pairs of the three CMGs not in `held_mask` [-]: ThreeCmgInverse's conditioning.
double conditioning(const CmgArray& arr, unsigned held_mask) {
  double best = 0.0;
  for (int i = 0; i < arr.size(); ++i)
    for (int j = i + 1; j < arr.size(); ++j)
      if (!(held_mask >> i & 1u) && !(held_mask >> j & 1u))
        best = std::max(best, arr.gimbal_axis(i).cross(arr.gimbal_axis(j)).norm());
  return best;
}

// The CMGs to hold (n - 3 of them): the last CMGs (by the highest index, then the next) whose removal leaves three
// well conditioned; else the set that leaves the best conditioned three. For n = 4: CMG 4 as on the roof.
std::vector<int> held_cmgs_of(const CmgArray& arr) {
  const int n = arr.size(), m = n - 3;
  unsigned chosen = 0;
  double chosen_R = -1.0;
  for (unsigned mask = (1u << n) - 1;; --mask) {
    if (std::popcount(mask) == m) {
      const double R = conditioning(arr, mask);
      if (R >= kWellConditioned) {
        chosen = mask;
        break;
      }
      if (R > chosen_R) chosen = mask, chosen_R = R;
    }
    if (mask == 0) break;
  }
  std::vector<int> held;
  for (int i = 0; i < n; ++i)
    if (chosen >> i & 1u) held.push_back(i);
  return held;
}

double grid_angle(int k, int samples) { return -std::numbers::pi + 2.0 * std::numbers::pi * k / samples; }

double travel_inf(GimbalAngles theta, GimbalAngles theta0) {
  double m = 0.0;
  for (int i = 0; i < theta.size(); ++i) m = std::max(m, std::abs(wrap_angle(theta[i] - theta0[i])));
  return m;
}

}  // namespace

ArrayGimbalSearch::ArrayGimbalSearch(const CmgArray& array, GimbalAngles theta0, int samples, Roots roots)
    : array_(array), theta0_(theta0), held_(held_cmgs_of(array)), samples_(samples), roots_(roots) {
  if (theta0.size() != array.size())
    throw std::invalid_argument("ArrayGimbalSearch: theta0 has " + std::to_string(theta0.size()) + " angles for " +
                                std::to_string(array.size()) + " CMGs");
  std::array<int, 3> others{};
  for (int i = 0, n = 0; i < array.size(); ++i)
    if (std::find(held_.begin(), held_.end(), i) == held_.end()) others[n++] = i;
  solved_ = ThreeCmgInverse::conditioned_order(array, others);
  inverse_.emplace(array, solved_, Eigen::Vector3d(theta0[solved_[0]], theta0[solved_[1]], theta0[solved_[2]]));
  const int m = static_cast<int>(held_.size());
  by_travel_.resize(m);
  for (int j = 0; j < m; ++j) {
    sizes_.push_back(j < 2 ? samples : extra_samples(samples, m));
    offsets_.push_back(static_cast<int>(held_travel_.size()));
    for (int k = 0; k < sizes_[j]; ++k) {
      const double angle = grid_angle(k, sizes_[j]);
      held_momentum_.push_back(array.cmg_direction(held_[j], angle));
      held_angle_.push_back(angle);
      held_travel_.push_back(std::abs(wrap_angle(angle - theta0[held_[j]])));
      by_travel_[j].emplace_back(held_travel_.back(), k);
    }
    std::sort(by_travel_[j].begin(), by_travel_[j].end());
  }
}

template <class Visit>
void ArrayGimbalSearch::visit_solutions(const GridPoint& k, const Eigen::Vector3d& r, double held,
                                        const Eigen::Vector3d& h0, double max_travel, const Visit& visit) const {
  const int m = static_cast<int>(held_.size());
  GimbalVector theta(array_.size());
  for (int j = 0; j < m; ++j) theta[held_[j]] = held_angle_[offsets_[j] + k[j]];
  if (roots_ == Roots::kExact) {
    thread_local std::vector<Eigen::Vector3d> three;
    three.clear();
    if (inverse_->solve(r, max_travel, three) == ThreeCmgInverse::Outcome::kSolved) {
      for (const Eigen::Vector3d& t : three) {
        double travel = held;
        for (int j = 0; j < 3; ++j) {
          theta[solved_[j]] = t[j];
          travel = std::max(travel, std::abs(wrap_angle(t[j] - theta0_[solved_[j]])));
        }
        visit(theta, travel);
      }
      return;
    }
  }
  const Eigen::VectorXd th0 = theta0_;
  Eigen::VectorXd fixed(m);
  for (int j = 0; j < m; ++j) fixed[j] = theta[held_[j]];
  const ArrayIkResult ik = array_inverse_kinematics(array_, h0, held_, fixed, kIkSamples, &th0);
  for (const Eigen::VectorXd& th : ik.solutions) visit(GimbalVector(th), travel_inf(th, theta0_));
}

double ArrayGimbalSearch::visit_bound(const Scan& scan) {
  if (!scan.best.found) return scan.max_travel_rad + kTieRad;
  return scan.ties ? scan.best.travel_rad - kTieRad : std::min(scan.best.travel_rad, scan.max_travel_rad) + kTieRad;
}

void ArrayGimbalSearch::improve(const GridPoint& k, const Eigen::Vector3d& r, double held, const Eigen::Vector3d& h0,
                                Scan& scan) const {
  Best& best = scan.best;
  const double limit = best.found ? best.travel_rad : scan.max_travel_rad;
  visit_solutions(k, r, held, h0, scan.ties ? limit : limit + kTieRad, [&](const GimbalVector& theta, double travel) {
    if (best.found ? !(travel < best.travel_rad - (scan.ties ? kTieRad : 0.0)) : travel > scan.max_travel_rad) return;
    best.found = true;
    best.travel_rad = travel;
    best.k = k;
    if (scan.ties) best.theta_rad = theta;
  });
}

void ArrayGimbalSearch::scan_from(int j, GridPoint& k, const Eigen::Vector3d& r, double held, const Eigen::Vector3d& h0,
                                  Scan& scan) const {
  if (j == static_cast<int>(held_.size())) return improve(k, r, held, h0, scan);
  for (const auto& [travel, kj] : by_travel_[j]) {
    // Every solution here travels at least as far as the held CMGs: none can beat the bound.
    if (!(travel < visit_bound(scan))) {
      scan.cut = true;
      return;
    }
    k[j] = kj;
    scan_from(j + 1, k, r - held_momentum_[offsets_[j] + kj], std::max(held, travel), h0, scan);
  }
}

GimbalSearch::Result ArrayGimbalSearch::result_of(const Best& best) const {
  GimbalSearch::Result r;
  if (!best.found) return r;
  r.found = true;
  r.travel_rad = best.travel_rad;
  r.theta_rad = best.theta_rad;
  r.grid_index = 0;
  for (size_t j = 0; j < held_.size(); ++j) r.grid_index = r.grid_index * sizes_[j] + best.k[j];
  return r;
}

GimbalSearch::Result ArrayGimbalSearch::nearest_on_grid(const Eigen::Vector3d& h0) const {
  Scan scan;
  if (held_.size() == 1) {
    for (int k = 0; k < samples_; ++k)  // n = 4 in grid order, as the roof's scan: of equal travels, the least θ4
      if (held_travel_[k] < visit_bound(scan)) improve({k}, h0 - held_momentum_[k], held_travel_[k], h0, scan);
  } else {
    GridPoint k{};
    scan_from(0, k, h0, 0.0, h0, scan);
  }
  return result_of(scan.best);
}

double ArrayGimbalSearch::travel_on_grid(const Eigen::Vector3d& h0, double max_travel) const {
  Scan scan;
  scan.ties = false;
  scan.max_travel_rad = max_travel;
  GridPoint k{};
  scan_from(0, k, h0, 0.0, h0, scan);
  if (scan.best.found) return scan.best.travel_rad;
  // A scan cut short, or kExact's roots within max_travel only: none found says nothing of beyond it.
  return scan.cut || (roots_ == Roots::kExact && max_travel < std::numbers::pi) ? -2.0 : -1.0;
}

}  // namespace cmgatlas
