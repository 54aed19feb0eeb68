#pragma once

// The property tests' generators (tests/app/property_test.cpp): their settings from the environment, a seeded
// generator per case, numbers as a person types them, and random valid scenarios written as TOML.

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace cmgatlas::property {

namespace fs = std::filesystem;

// ---- Settings from the environment ----------------------------------------------------------------------------------

/// The default seed; CMGATLAS_PROPERTY_SEED overrides it.
constexpr std::uint64_t kDefaultSeed = 20240611;
/// The default base number of cases; each family runs a share of it (see cases_for).
constexpr int kDefaultCases = 40;
/// Seconds a single command may take before it counts as hung; CMGATLAS_PROPERTY_TIMEOUT_S overrides it.
constexpr double kDefaultTimeoutS = 300.0;

inline std::optional<std::string> env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? std::optional<std::string>(v) : std::nullopt;
}

inline std::uint64_t seed() {
  const auto v = env("CMGATLAS_PROPERTY_SEED");
  return v ? std::stoull(*v) : kDefaultSeed;
}

inline int base_cases() {
  const auto v = env("CMGATLAS_PROPERTY_CASES");
  return v ? std::max(1, std::stoi(*v)) : kDefaultCases;
}

/// The number of cases of a family whose cost is `weight` times a cheap family's.
inline int cases_for(double weight) { return std::max(1, static_cast<int>(std::lround(base_cases() * weight))); }

/// CMGATLAS_PROPERTY_CASE=K runs only case K of every family (to reproduce a failure).
inline std::optional<int> only_case() {
  const auto v = env("CMGATLAS_PROPERTY_CASE");
  return v ? std::optional<int>(std::stoi(*v)) : std::nullopt;
}

inline double timeout_s() {
  const auto v = env("CMGATLAS_PROPERTY_TIMEOUT_S");
  return v ? std::stod(*v) : kDefaultTimeoutS;
}

/// The binary under test: CMGATLAS_TEST_BINARY (a stand-in, for the test of this harness in
/// tests/app/property_harness_test.sh) or the built cmgatlas.
inline std::string binary() { return env("CMGATLAS_TEST_BINARY").value_or(CMGATLAS_BINARY); }

// ---- Random numbers -------------------------------------------------------------------------------------------------

/// One case's generator: a function of (seed, family, case index) only, so that case K is the same whatever the count.
class Rng {
 public:
  Rng(std::uint64_t seed, std::string_view family, int index) {
    std::uint32_t h = 2166136261u;  // FNV-1a of the family name
    for (char c : family) h = (h ^ static_cast<unsigned char>(c)) * 16777619u;
    std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), h,
                      static_cast<std::uint32_t>(index)};
    g_.seed(seq);
  }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(g_); }
  double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(g_); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  double normal() { return std::normal_distribution<double>(0.0, 1.0)(g_); }
  template <typename T>
  const T& pick(const std::vector<T>& v) {
    return v[static_cast<size_t>(integer(0, static_cast<int>(v.size()) - 1))];
  }

 private:
  std::mt19937_64 g_;
};

// ---- Numbers as a person types them
// -----------------------------------------------------------------------------------

/// The shortest text that reads back to v ("0.05", "2", "1e-04").
inline std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

inline double round_to(double v, int decimals) {
  const double f = std::pow(10.0, decimals);
  return std::round(v * f) / f;
}

inline double round_significant(double v, int digits) {
  if (v == 0.0) return 0.0;
  return round_to(v, digits - 1 - static_cast<int>(std::floor(std::log10(std::abs(v)))));
}

/// A TOML number: sometimes an integer literal when the value is whole, as people write `hw_Nms = 1`.
inline std::string toml_num(double v, bool integer_ok) {
  std::string s = num(v);
  if (!integer_ok && s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

inline std::string csv3(const Eigen::Vector3d& v) { return num(v[0]) + "," + num(v[1]) + "," + num(v[2]); }

// ---- Random valid inputs --------------------------------------------------------------------------------------------

/// Axes and directions: random on the sphere, the poles and coordinate axes, the envelope's corner directions with sign
/// variants, lengths other than one, and directions a hair off an axis.
inline Eigen::Vector3d random_axis(Rng& rng) {
  const int kind = rng.integer(0, 5);
  Eigen::Vector3d v;
  if (kind <= 1) {
    do v = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    while (v.norm() < 1e-3);
    if (rng.chance(0.5)) v = v.unaryExpr([](double x) { return round_to(x, 3); });  // typed to 3 decimals
    if (v.norm() == 0.0) v = Eigen::Vector3d::UnitZ();
  } else if (kind == 2) {
    v = Eigen::Vector3d::Zero();
    v[rng.integer(0, 2)] = rng.chance(0.5) ? 1.0 : -1.0;  // poles (0,0,±1) and the coordinate axes
  } else if (kind == 3) {
    static const std::vector<Eigen::Vector3d> corners = {{1, 1, 0}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
    v = rng.pick(corners);
    for (int i = 0; i < 3; ++i) v[i] *= rng.chance(0.5) ? -1.0 : 1.0;
  } else if (kind == 4) {
    v = Eigen::Vector3d::Zero();
    v[rng.integer(0, 2)] = rng.chance(0.5) ? 1.0 : -1.0;
    v[rng.integer(0, 2)] += rng.pick(std::vector<double>{1e-12, -1e-9, 1e-6, 1e-3});  // a hair off an axis
  } else {
    static const std::vector<Eigen::Vector3d> typed = {{0, 0, 2}, {3, 4, 0}, {1, 2, 3}, {-1, 0.5, 0}, {0.1, 0, 0}};
    v = rng.pick(typed);
  }
  if (rng.chance(0.2)) v *= rng.pick(std::vector<double>{0.5, 2.0, 10.0, 1e-3});
  return v;
}

/// Rotation angles in (0, 180]: the round values people type, uniform, and small ones.
inline double random_angle_deg(Rng& rng) {
  const int kind = rng.integer(0, 3);
  if (kind <= 1) return rng.pick(std::vector<double>{1, 5, 10, 30, 45, 60, 90, 120, 179.9, 180});
  if (kind == 2) return round_to(rng.uniform(1e-3, 180.0), rng.integer(0, 3));
  return round_significant(rng.log_uniform(1e-3, 1.0), 2);
}

inline double nonzero_angle(double a) { return a > 0.0 ? a : 1.0; }

/// θ0 from the zero-momentum families [a, b, −a, −b] and [a, −a, a, −a] [deg].
inline std::array<double, 4> random_theta0_deg(Rng& rng) {
  auto angle = [&] {
    if (rng.chance(0.5))
      return rng.pick(std::vector<double>{0, 15, 30, -30, 45, 60, -60, 90, -90, 120, 135, 150, 180, -180});
    return round_to(rng.uniform(-180.0, 180.0), rng.integer(0, 2));
  };
  const double a = angle(), b = angle();
  if (rng.chance(0.5)) return {a, b, -a, -b};
  return {a, -a, a, -a};
}

inline double random_hw_Nms(Rng& rng) {
  if (rng.chance(0.5))
    return rng.pick(std::vector<double>{0.0025, 0.005, 0.01, 0.02, 0.025, 0.04, 0.05, 0.08, 0.1, 0.16, 0.25, 0.32, 0.5,
                                        0.64, 1, 1.28, 2, 5, 10});
  return round_significant(rng.log_uniform(0.001, 10.0), rng.integer(2, 4));
}

inline double random_gimbal_limit(Rng& rng) {
  if (rng.chance(0.5)) return rng.pick(std::vector<double>{0.1, 0.5, 1, 2, 5, 10});
  return round_significant(rng.log_uniform(0.1, 10.0), rng.integer(2, 3));
}

inline bool is_spd(const Eigen::Matrix3d& m) {
  if ((m - m.transpose()).cwiseAbs().maxCoeff() != 0.0) return false;
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues().minCoeff() > 1e-9 * m.norm();
}

/// J = R diag(d) Rᵀ with d in [0.5, 50] kg m² and a random rotation R, rounded entry by entry as a person would type
/// it.
inline Eigen::Matrix3d random_inertia(Rng& rng) {
  for (;;) {
    const Eigen::Vector3d d(rng.log_uniform(0.5, 50.0), rng.log_uniform(0.5, 50.0), rng.log_uniform(0.5, 50.0));
    Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    if (rng.chance(0.2))
      q = Eigen::AngleAxisd(rng.uniform(0, 2 * std::numbers::pi), Eigen::Vector3d::Unit(rng.integer(0, 2)));
    const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
    Eigen::Matrix3d J = R * d.asDiagonal() * R.transpose();
    const int decimals = rng.integer(1, 3);
    for (int r = 0; r < 3; ++r)
      for (int c = r; c < 3; ++c) J(r, c) = J(c, r) = round_to(J(r, c), decimals);
    if (is_spd(J)) return J;
  }
}

struct ControlSection {
  double kp_Nm = 5.0, kd_Nms_rad = 5.0, epsilon = 0.05, settle_time_s = 5.0;
  std::string reference = "modified";
  std::optional<Eigen::Matrix3d> J_actual_offset_kgm2;  ///< unset: the preset's (Eq. 58)
};

/// A valid scenario, and its TOML as a person would write it.
struct Scenario {
  std::string preset;  ///< "" (key omitted), "table2" or "table5"
  Eigen::Matrix3d J_kgm2;
  double hw_Nms = 0.05, rate_max_rad_s = 1.0, accel_max_rad_s2 = 2.0;
  std::array<double, 4> theta0_deg{30, -30, 30, -30};
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double angle_deg = 30.0;
  std::string mode = "paper";
  std::string grid = "latlong:45";
  std::vector<double> map_angles_deg = {10.0};
  std::optional<ControlSection> control;
  bool integers_ok = true;  ///< whole numbers written as TOML integers

  std::string toml() const {
    std::ostringstream o;
    auto n = [&](double v) { return toml_num(v, integers_ok); };
    auto list = [&](const auto& v) {
      std::string s = "[";
      for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + n(v[i]);
      return s + "]";
    };
    auto matrix = [&](const Eigen::Matrix3d& m) {
      std::string s = "[";
      for (int r = 0; r < 3; ++r) s += (r ? ", " : "") + list(std::vector<double>{m(r, 0), m(r, 1), m(r, 2)});
      return s + "]";
    };
    if (!preset.empty()) o << "preset = \"" << preset << "\"\n\n";
    o << "[spacecraft]\nJ_kgm2 = " << matrix(J_kgm2) << "\nhw_Nms = " << n(hw_Nms)
      << "\ngimbal_rate_max_rad_s = " << n(rate_max_rad_s) << "\ngimbal_accel_max_rad_s2 = " << n(accel_max_rad_s2)
      << "\ntheta0_deg = " << list(theta0_deg)
      << "\n\n[maneuver]\naxis = " << list(std::vector<double>{axis[0], axis[1], axis[2]})
      << "\nangle_deg = " << n(angle_deg) << "\nmode = \"" << mode << "\"\n\n[map]\ngrid = \"" << grid
      << "\"\nangles_deg = " << list(map_angles_deg) << "\n";
    if (control) {
      o << "\n[control]\nkp_Nm = " << n(control->kp_Nm) << "\nkd_Nms_rad = " << n(control->kd_Nms_rad)
        << "\nepsilon = " << n(control->epsilon) << "\nsettle_time_s = " << n(control->settle_time_s)
        << "\nreference = \"" << control->reference << "\"\n";
      if (control->J_actual_offset_kgm2)
        o << "J_actual_offset_kgm2 = " << matrix(*control->J_actual_offset_kgm2) << "\n";
    }
    return o.str();
  }
};

inline ControlSection random_control(Rng& rng, const Eigen::Matrix3d& J) {
  ControlSection c;
  c.kp_Nm = rng.chance(0.5) ? rng.pick(std::vector<double>{0.5, 1, 2, 5, 10}) : round_to(rng.uniform(0.1, 20.0), 2);
  c.kd_Nms_rad =
      rng.chance(0.5) ? rng.pick(std::vector<double>{0.5, 1, 2, 5, 10}) : round_to(rng.uniform(0.1, 20.0), 2);
  c.epsilon = rng.chance(0.5) ? rng.pick(std::vector<double>{0.01, 0.05, 0.1})
                              : round_significant(rng.log_uniform(1e-3, 1.0), 2);
  c.settle_time_s = rng.pick(std::vector<double>{1, 2, 5});
  c.reference = rng.chance(0.7) ? "modified" : "approximate";
  if (rng.chance(0.4)) {
    for (;;) {  // an inertia error of a few percent, symmetric, with J + offset still positive definite
      Eigen::Matrix3d off;
      const double scale = 0.05 * J.diagonal().minCoeff();
      for (int r = 0; r < 3; ++r)
        for (int col = r; col < 3; ++col) off(r, col) = off(col, r) = round_to(rng.uniform(-scale, scale), 3);
      if (is_spd(J + off)) {
        c.J_actual_offset_kgm2 = off;
        break;
      }
    }
  }
  return c;
}

inline Scenario random_scenario(Rng& rng) {
  Scenario s;
  s.preset = rng.pick(std::vector<std::string>{"", "table2", "table5"});
  s.integers_ok = rng.chance(0.5);
  s.J_kgm2 = random_inertia(rng);
  s.hw_Nms = random_hw_Nms(rng);
  s.rate_max_rad_s = random_gimbal_limit(rng);
  s.accel_max_rad_s2 = random_gimbal_limit(rng);
  s.theta0_deg = random_theta0_deg(rng);
  s.axis = random_axis(rng);
  s.angle_deg = nonzero_angle(random_angle_deg(rng));
  s.mode = rng.chance(0.7) ? "paper" : "exact";
  s.grid = rng.pick(std::vector<std::string>{"latlong:30", "latlong:45", "latlong:60", "latlong:90", "fibonacci:50",
                                             "fibonacci:20", "icosphere:0", "icosphere:1"});
  s.map_angles_deg.clear();
  // Distinct angles: a map has one slice per angle, and the validator refuses an angle given twice.
  for (int i = rng.integer(1, 3); i > 0; --i) {
    const double a = nonzero_angle(random_angle_deg(rng));
    if (std::find(s.map_angles_deg.begin(), s.map_angles_deg.end(), a) == s.map_angles_deg.end())
      s.map_angles_deg.push_back(a);
  }
  if (rng.chance(0.6)) s.control = random_control(rng, s.J_kgm2);  // the preset's offset is positive definite itself
  return s;
}

}  // namespace cmgatlas::property
