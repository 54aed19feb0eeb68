#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Dense>

#include "cmg/spacecraft.h"
#include "errors/input_error.h"

#ifndef CMGATLAS_TEST_SANITIZED
#define CMGATLAS_TEST_SANITIZED 0
#endif

namespace cmgatlas::test {

/// True in the sanitizer build (build-asan), where code runs 10 to 40 times slower: the heaviest tests run a subset of
/// their cases there (each case still runs in the Release build).
inline constexpr bool kSanitized = CMGATLAS_TEST_SANITIZED != 0;

/// The standard output of a shell command (pdftotext, pdfinfo, ...); "" when it cannot be started.
inline std::string shell_output(const std::string& command) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  pclose(p);
  return out;
}

/// A fixed-seed generator so that every run checks the same cases.
inline std::mt19937_64& rng() {
  static std::mt19937_64 g(20261213);
  return g;
}

inline double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng()); }

inline Eigen::Vector3d random_unit_vector() {
  std::normal_distribution<double> n(0.0, 1.0);
  // One draw per statement: the evaluation order of constructor arguments is unspecified (GCC and clang differ).
  const double x = n(rng());
  const double y = n(rng());
  const double z = n(rng());
  return Eigen::Vector3d(x, y, z).normalized();
}

/// A random array of n CMGs: random unit gimbal axes, each reference direction a random one perpendicular to it.
/// The arrays issue 33 names: a 6-CMG standard pyramid, the standard pyramid with CMG 1 failed (3 CMGs), and a
/// mixed-skew 4-CMG pyramid (50°, 55°, 60°, 65°).
inline std::vector<CmgArray> flown_arrays() {
  const double d = 3.14159265358979323846 / 180.0;
  return {CmgArray::pyramid(6, {54.74 * d}), CmgArray::pyramid(54.74 * d).without({1}, "array.failed"),
          CmgArray::pyramid(4, {50 * d, 55 * d, 60 * d, 65 * d})};
}

inline CmgArray random_cmg_array(int n) {
  std::vector<Eigen::Vector3d> g(n), a(n);
  for (int i = 0; i < n; ++i) {
    g[i] = random_unit_vector();
    a[i] = g[i].cross(random_unit_vector()).normalized();
  }
  return CmgArray::custom(g, a, "array");
}

/// The paper's Table 2 spacecraft, written out here independently of the config presets.
inline Spacecraft table2_spacecraft() {
  Spacecraft sc;
  sc.J_kgm2 = Eigen::Vector3d(1.0, 1.2, 1.5).asDiagonal();
  sc.hw_Nms = 0.05;
  sc.gimbal_rate_max_rad_s = 1.0;
  sc.gimbal_accel_max_rad_s2 = 2.0;
  sc.theta0_rad = Eigen::Vector4d(30, -30, 30, -30) * (3.141592653589793 / 180.0);
  return sc;
}

/// The paper's Table 5 spacecraft (the control simulation), written out here independently of the config presets.
inline Spacecraft table5_spacecraft() {
  Spacecraft sc;
  sc.J_kgm2 = Eigen::Vector3d(0.66, 0.66, 1.0).asDiagonal();
  sc.hw_Nms = 0.0576;
  sc.gimbal_rate_max_rad_s = 4.0;
  sc.gimbal_accel_max_rad_s2 = 4.0;
  sc.theta0_rad = Eigen::Vector4d(30, -30, 30, -30) * (3.141592653589793 / 180.0);
  return sc;
}

/// A spacecraft other than the paper's (issues 33 and 34): J = [[1.4, 0.1, 0.05], [0.1, 1.1, 0], [0.05, 0, 0.9]]
/// kg m^2 (products of inertia), hw = 0.02 N m s, the CMG array `array` at θ0 = `theta0_rad` [rad, one per CMG], and
/// the gimbal bounds θ̇max = `gimbal_rate_max_rad_s` [rad/s] and θ̈max = `gimbal_accel_max_rad_s2` [rad/s^2], which
/// each test file chooses.
inline Spacecraft other_spacecraft(const CmgArray& array, const GimbalVector& theta0_rad, double gimbal_rate_max_rad_s,
                                   double gimbal_accel_max_rad_s2) {
  Spacecraft sc;
  sc.J_kgm2 << 1.4, 0.1, 0.05, 0.1, 1.1, 0.0, 0.05, 0.0, 0.9;
  sc.hw_Nms = 0.02;
  sc.gimbal_rate_max_rad_s = gimbal_rate_max_rad_s;
  sc.gimbal_accel_max_rad_s2 = gimbal_accel_max_rad_s2;
  sc.array = array;
  sc.theta0_rad = theta0_rad;
  return sc;
}

/// The message of the InputError that f() throws, or "" when it returns.
template <typename F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// The message of the InputError that validate(request) throws (the library's check, found by argument-dependent
/// lookup), or "valid".
template <typename R>
std::string validation_message(const R& request) {
  const std::string m = input_error_of([&] { validate(request); });
  return m.empty() ? "valid" : m;
}

/// CMGATLAS_TEST_TMP/name with nothing there (removed, not created): where a test checks what a call writes.
inline std::string fresh_path(const std::string& name) {
  const std::string d = std::string(CMGATLAS_TEST_TMP) + "/" + name;
  std::filesystem::remove_all(d);
  return d;
}

/// A fresh empty folder CMGATLAS_TEST_TMP/name (`name` may hold subfolders); returns its path.
inline std::string fresh_dir(const std::string& name) {
  const std::string d = std::string(CMGATLAS_TEST_TMP) + "/" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// Writes `text` to `path` byte for byte, its folder created first; returns the path.
inline std::string write_file(const std::string& path, const std::string& text) {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
  return path;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace cmgatlas::test
