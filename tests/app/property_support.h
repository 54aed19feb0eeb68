#pragma once

// Support for the CLI property tests (tests/app/property_test.cpp): seeded random valid scenarios written as TOML the
// way a person types them, the real binary run in a child process with a timeout, the exit-status property, JSON checks
// and a few closed-form references the tests compare the CLI's numbers with.

#include <doctest/doctest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

extern char** environ;

namespace cmgatlas::property {

namespace fs = std::filesystem;
using nlohmann::json;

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

// ---- Running the binary ---------------------------------------------------------------------------------------------

struct Result {
  bool timed_out = false;
  bool signaled = false;
  int signal = 0;
  int exit_code = -1;
  double wall_s = 0.0;
  std::string out, err;

  std::string status_text() const {
    if (timed_out) return "timed out (killed after the timeout)";
    if (signaled) return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
    return "exit " + std::to_string(exit_code);
  }
};

inline std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./,:@%") ==
                        std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// Runs `binary args...` in `cwd` in its own process group, stdout and stderr to files, killing the group after
/// `timeout` seconds. The status is taken from waitpid, so a signal is seen as a signal.
inline Result run_binary(const std::string& binary, const std::vector<std::string>& args,
                         const std::vector<std::string>& extra_env, const fs::path& cwd, double timeout) {
  static int serial = 0;
  const std::string tag = std::to_string(getpid()) + "." + std::to_string(++serial);
  const fs::path out_file = cwd / ("stdout." + tag), err_file = cwd / ("stderr." + tag);
  std::vector<std::string> envs;
  for (char** e = environ; *e; ++e) envs.emplace_back(*e);
  // The report's stage cache and history in the case's folder, never the user's (a later entry wins in execve).
  envs.push_back("XDG_CACHE_HOME=" + (cwd / ".xdg").string());
  envs.insert(envs.end(), extra_env.begin(), extra_env.end());
  std::vector<std::string> argv_s = {binary};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv, envp;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (auto& e : envs) envp.push_back(e.data());
  envp.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    if (chdir(cwd.c_str()) != 0) _exit(126);
    const int in = open("/dev/null", O_RDONLY);
    const int o = open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || o < 0 || e < 0) _exit(126);
    dup2(in, 0), dup2(o, 1), dup2(e, 2);
    execve(binary.c_str(), argv.data(), envp.data());
    _exit(127);
  }
  Result r;
  REQUIRE_MESSAGE(pid > 0, "fork failed");
  setpgid(pid, pid);
  int status = 0;
  auto sleep_us = std::chrono::microseconds(500);
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (elapsed > timeout) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(sleep_us);
    sleep_us = std::min(sleep_us * 2, std::chrono::microseconds(20000));
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.timed_out) {
    r.signaled = WIFSIGNALED(status);
    r.signal = r.signaled ? WTERMSIG(status) : 0;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  r.out = read_file(out_file);
  r.err = read_file(err_file);
  fs::remove(out_file);
  fs::remove(err_file);
  return r;
}

// ---- JSON -----------------------------------------------------------------------------------------------------------

/// Paths (a.b[2].c) of every number in `j` that is not finite.
inline void non_finite_numbers(const json& j, const std::string& path, std::vector<std::string>& bad) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) bad.push_back(path);
  if (j.is_object())
    for (const auto& [k, v] : j.items()) non_finite_numbers(v, path.empty() ? k : path + "." + k, bad);
  if (j.is_array())
    for (size_t i = 0; i < j.size(); ++i) non_finite_numbers(j[i], path + "[" + std::to_string(i) + "]", bad);
}

/// An unquoted NaN / Infinity token in JSON text (which nlohmann would reject anyway, with a less clear message).
inline bool has_non_finite_token(const std::string& text) {
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"' && (i == 0 || text[i - 1] != '\\')) in_string = !in_string;
    if (in_string) continue;
    for (const char* t : {"NaN", "nan", "Infinity", "inf"})
      if (text.compare(i, std::strlen(t), t) == 0) return true;
  }
  return false;
}

/// A "nan" or "inf" word in printed text (case-insensitive, as a whole word: "infeasible" is not one).
inline bool has_nan_word(const std::string& text) {
  auto word_char = [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; };
  for (size_t i = 0; i < text.size(); ++i) {
    if (i > 0 && word_char(text[i - 1])) continue;
    for (const char* w : {"nan", "inf", "infinity"}) {
      const size_t n = std::strlen(w);
      if (i + n > text.size() || (i + n < text.size() && word_char(text[i + n]))) continue;
      if (std::equal(w, w + n, text.begin() + static_cast<long>(i),
                     [](char a, char b) { return a == std::tolower(static_cast<unsigned char>(b)); }))
        return true;
    }
  }
  return false;
}

// ---- Closed-form references -----------------------------------------------------------------------------------------

/// h_cmg(θ) of Eq. 7 [N*m*s], written out here independently of the library.
inline Eigen::Vector3d h_cmg(const std::array<double, 4>& th, double hw) {
  return hw * Eigen::Vector3d(-std::cos(th[1]) + std::cos(th[3]), std::cos(th[0]) - std::cos(th[2]),
                              std::sin(th[0]) + std::sin(th[1]) + std::sin(th[2]) + std::sin(th[3]));
}

/// v / |v|, also for lengths whose square over- or underflows (1e160, 1e-160).
inline Eigen::Vector3d unit(const Eigen::Vector3d& v) { return (v / v.cwiseAbs().maxCoeff()).normalized(); }

/// The envelope radius along d [N*m*s]: the momentum set is the Minkowski sum of the disk of radius 2hw in the x–z
/// plane (CMGs 2, 4) and that in the y–z plane (CMGs 1, 3), so r d is reachable iff |r dx|, |r dy| ≤ 2hw and
/// |r dz| ≤ √(4hw² − r²dx²) + √(4hw² − r²dy²). Bisection on r, independent of Table 1.
inline double envelope_radius_reference(const Eigen::Vector3d& dir, double hw) {
  const Eigen::Vector3d d = unit(dir);
  const double R = 2.0 * hw;
  auto reachable = [&](double r) {
    const double x = r * std::abs(d.x()), y = r * std::abs(d.y()), z = r * std::abs(d.z());
    return x <= R && y <= R && z <= std::sqrt(R * R - x * x) + std::sqrt(R * R - y * y);
  };
  double lo = 0.0, hi = 2.0 * R * (1.0 + 1e-12);
  for (int i = 0; i < 200; ++i) (reachable(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  return lo;
}

/// Rest-to-rest time of a gimbal through `travel` [rad] under rate and acceleration limits (Eq. 35): bang-bang
/// 2√(d/θ̈max) while the peak rate stays under θ̇max, else d/θ̇max + θ̇max/θ̈max.
inline double drive_time_reference(double travel, double rate_max, double accel_max) {
  if (travel <= rate_max * rate_max / accel_max) return 2.0 * std::sqrt(travel / accel_max);
  return travel / rate_max + rate_max / accel_max;
}

/// An angle wrapped into (−π, π].
inline double wrap(double a) {
  double w = std::remainder(a, 2.0 * std::numbers::pi);
  if (w <= -std::numbers::pi) w += 2.0 * std::numbers::pi;
  return w;
}

inline constexpr double kDeg = std::numbers::pi / 180.0;

/// Width and height from a PNG's IHDR chunk, if the file is a PNG.
inline std::optional<std::pair<int, int>> png_size(const fs::path& p) {
  const std::string b = read_file(p);
  if (b.size() < 24 || b.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return std::nullopt;
  auto be32 = [&](size_t i) {
    return (static_cast<unsigned char>(b[i]) << 24) | (static_cast<unsigned char>(b[i + 1]) << 16) |
           (static_cast<unsigned char>(b[i + 2]) << 8) | static_cast<unsigned char>(b[i + 3]);
  };
  return std::pair<int, int>(static_cast<int>(be32(16)), static_cast<int>(be32(20)));
}

/// Rows of a CSV with a header, as maps from column name to field.
inline std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) {
  std::istringstream in(read_file(p));
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::string cur;
    for (char c : line) (c == ',') ? (f.push_back(cur), cur.clear()) : cur.push_back(c);
    f.push_back(cur);
    return f;
  };
  std::string line;
  std::vector<std::map<std::string, std::string>> rows;
  if (!std::getline(in, line)) return rows;
  const auto header = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size(); ++i) row[header[i]] = i < f.size() ? f[i] : "<missing>";
    if (f.size() != header.size()) row["<field count>"] = std::to_string(f.size());
    rows.push_back(std::move(row));
  }
  return rows;
}

// ---- Cases and the exit-status property -----------------------------------------------------------------------------

/// What a command may legitimately do besides exiting 0. A valid input must succeed, or fail only for a reason the
/// command documents: exit 1 counts only with one of `exit1_reasons` on stderr, never as "some error".
struct Expect {
  bool input_error_possible = false;    ///< exit 2 is legitimate here (e.g. a map too small for a surface)
  bool stage_failure_possible = false;  ///< exit 3 is documented (report: a stage failed)
  /// The command's documented run-time failures: the start of its stderr line after "cmgatlas: " (e.g. "optimal: no
  /// solution: "). Empty: exit 1 is a failure of the property.
  std::vector<std::string> exit1_reasons = {};
  std::optional<fs::path> out = std::nullopt;  ///< the command's --out: nothing there after exit 2, no *.tmp left
};

struct Run {
  std::vector<std::string> args, env;
  Result res;

  std::string command_line() const {
    std::string s;
    for (const auto& e : env) s += shell_quote(e) + " ";
    s += "cmgatlas";
    for (const auto& a : args) s += " " + shell_quote(a);
    return s;
  }
  bool ok() const { return !res.timed_out && !res.signaled && res.exit_code == 0; }
  /// The command's words that name it in the summary: "maneuver", "mesh singular", ...
  std::string name() const {
    std::string n = args.empty() ? "" : args[0];
    if (args.size() > 1 && (n == "mesh" || n == "render" || n == "plot")) n += " " + args[1];
    return n;
  }
};

inline std::string first_lines(const std::string& text, size_t n) {
  std::istringstream in(text);
  std::string line, out;
  for (size_t i = 0; i < n && std::getline(in, line); ++i) out += "    " + line + "\n";
  return out;
}

inline std::string last_lines(const std::string& text, size_t n) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::string out;
  for (size_t i = lines.size() > n ? lines.size() - n : 0; i < lines.size(); ++i) out += "    " + lines[i] + "\n";
  return out;
}

inline bool has_line_starting(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) return true;
  return false;
}

/// The first of `reasons` that a "cmgatlas: REASON..." line of `err` gives, if any.
inline std::optional<std::string> exit1_reason(const std::string& err, const std::vector<std::string>& reasons) {
  for (const auto& reason : reasons)
    if (has_line_starting(err, "cmgatlas: " + reason)) return reason;
  return std::nullopt;
}

inline std::string exit1_rule(const std::vector<std::string>& reasons) {
  if (reasons.empty()) return "no exit 1 (a run-time error) for a valid input: the command documents none here";
  std::string s = "exit 1 only for a documented reason: stderr has a line starting";
  for (size_t i = 0; i < reasons.size(); ++i) s += (i ? " or " : " ") + ("\"cmgatlas: " + reasons[i] + "\"");
  return s;
}

/// Every file under `dir` whose name ends in ".tmp" (a write_file_atomically that did not finish).
inline std::vector<std::string> leftover_tmp_files(const fs::path& dir) {
  std::vector<std::string> bad;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return bad;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (e.path().extension() == ".tmp") bad.push_back(e.path().string());
  return bad;
}

/// One family of property cases (one TEST_CASE): its folder, its counts, and a summary of what the commands did.
class Family {
 public:
  explicit Family(std::string name)
      : name_(std::move(name)),
        dir_(fs::path(CMGATLAS_TEST_TMP) / "property" / (name_ + "." + std::to_string(getpid()))) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~Family() {
    std::ostringstream o;
    o << "property " << name_ << ": " << cases_ << " cases, " << runs_ << " command runs, " << wall_s_
      << " s in commands (CMGATLAS_PROPERTY_SEED=" << seed() << ")\n";
    for (const auto& [k, n] : outcomes_) o << "  " << k << ": " << n << "\n";
    for (auto it = slowest_.rbegin(); it != slowest_.rend(); ++it)
      o << "  slow: " << it->first << " s, " << it->second << "\n";
    for (const auto& [m, where] : messages_) o << "  seen on stderr: " << m << "\n      (" << where << ")\n";
    if (failures_ == 0 && !env("CMGATLAS_PROPERTY_KEEP"))
      fs::remove_all(dir_);
    else
      o << "  kept the cases' folders under " << dir_.string() << "\n";
    MESSAGE(o.str());
  }
  Family(const Family&) = delete;
  Family& operator=(const Family&) = delete;

  const std::string& name() const { return name_; }
  const fs::path& dir() const { return dir_; }
  /// Counts a run of case `index`; the first of each distinct failure message is kept with its command line.
  void note(const Run& r, int index) {
    ++runs_;
    wall_s_ += r.res.wall_s;
    ++outcomes_[r.name() + " -> " + r.res.status_text()];
    slowest_.emplace(r.res.wall_s, "case " + std::to_string(index) + ": " + r.command_line());
    if (slowest_.size() > 3) slowest_.erase(slowest_.begin());
    if (r.ok() || messages_.size() >= 16) return;
    std::string first, line;
    std::istringstream in(r.res.err);
    while (first.empty() && std::getline(in, line))
      if (line.rfind("cmgatlas:", 0) == 0) first = line;
    if (first.empty()) first = "(no cmgatlas: line) " + r.res.status_text() + " from " + r.name();
    messages_.try_emplace(first.substr(0, 200), "case " + std::to_string(index) + ": " + r.command_line());
  }
  void count_case(int failures) { ++cases_, failures_ += failures; }

 private:
  std::string name_;
  fs::path dir_;
  int cases_ = 0, runs_ = 0, failures_ = 0;
  double wall_s_ = 0.0;
  std::map<std::string, int> outcomes_;
  std::map<std::string, std::string> messages_;  ///< first stderr line -> where it was first seen
  std::multimap<double, std::string> slowest_;   ///< the three slowest runs: wall time -> where
};

/// One random case: its generator, its scenario (written to case.toml in its own folder), and checks whose failure
/// messages carry everything needed to reproduce it.
class Case {
 public:
  Case(Family& family, int index)
      : rng(seed(), family.name(), index),
        dir(family.dir() / ("case-" + std::to_string(index))),
        family_(family),
        index_(index) {
    fs::create_directories(dir);
    scenario = random_scenario(rng);
    toml = scenario.toml();
    std::ofstream(dir / "case.toml") << toml;
  }
  ~Case() {
    family_.count_case(failures);
    if (failures == 0 && !env("CMGATLAS_PROPERTY_KEEP")) {
      fs::remove_all(dir);
      return;
    }
    // A kept case keeps its scenario and small outputs; a long maneuver's CSV can be hundreds of MB.
    std::error_code ec;
    std::vector<fs::path> big;
    for (const auto& e : fs::recursive_directory_iterator(dir, ec))
      if (e.is_regular_file(ec) && e.file_size(ec) > (16u << 20)) big.push_back(e.path());
    for (const auto& p : big) fs::remove(p, ec);
  }
  Case(const Case&) = delete;
  Case& operator=(const Case&) = delete;

  int index() const { return index_; }

  /// Replaces the random scenario (and case.toml) with `s`.
  void set_scenario(const Scenario& s) {
    scenario = s;
    toml = s.toml();
    std::ofstream(dir / "case.toml") << toml;
  }

  /// Runs the binary in the case's folder (paths in `args` are relative to it) and checks the exit-status property.
  Run run(std::vector<std::string> args, const Expect& expect = {}, std::vector<std::string> env_vars = {}) {
    Run r{std::move(args), std::move(env_vars), {}};
    r.res = run_binary(binary(), r.args, r.env, dir, timeout_s());
    family_.note(r, index_);
    check_status(r, expect);
    return r;
  }

  /// Records a failed property with the seed, the case, the command line, what it printed and the scenario.
  bool check(bool ok, const std::string& property, const Run& r) {
    if (ok) return true;
    ++failures;
    std::ostringstream o;
    o << "PROPERTY FAILED: " << property << "\n  family " << family_.name() << ", case " << index_
      << "; reproduce with CMGATLAS_PROPERTY_SEED=" << seed() << " CMGATLAS_PROPERTY_CASE=" << index_
      << "\n  command (in a folder holding case.toml below): " << r.command_line()
      << "\n  result: " << r.res.status_text() << " after " << r.res.wall_s << " s\n  stderr (last lines):\n"
      << last_lines(r.res.err, 12) << "  stdout (first lines):\n"
      << first_lines(r.res.out, 30) << "  case.toml:\n"
      << toml;
    FAIL_CHECK(o.str());
    return false;
  }

  /// stdout as JSON, checked: it parses, holds no NaN/Infinity token and no non-finite number.
  std::optional<json> json_out(const Run& r) { return parse_checked(r.res.out, "stdout of --json", r); }

  /// A JSON file the command wrote, checked like json_out.
  std::optional<json> json_file(const fs::path& p, const Run& r) {
    if (!check(fs::exists(dir / p), p.string() + " exists after exit 0", r)) return std::nullopt;
    return parse_checked(read_file(dir / p), p.string(), r);
  }

  /// A number field of a JSON object, with a failed check when it is missing or not a number.
  std::optional<double> number(const json& j, const std::string& key, const Run& r) {
    if (!check(j.is_object() && j.contains(key) && j[key].is_number(), "\"" + key + "\" is a number", r))
      return std::nullopt;
    return j[key].get<double>();
  }

  Rng rng;
  fs::path dir;  ///< the case's folder, the commands' working directory
  Scenario scenario;
  std::string toml;
  int failures = 0;

 private:
  Family& family_;
  int index_;

  std::optional<json> parse_checked(const std::string& text, const std::string& what, const Run& r) {
    if (!check(!has_non_finite_token(text), what + " has no NaN/Infinity token", r)) return std::nullopt;
    json j = json::parse(text, nullptr, false);
    if (!check(!j.is_discarded(), what + " parses as JSON", r)) return std::nullopt;
    std::vector<std::string> bad;
    non_finite_numbers(j, "", bad);
    check(bad.empty(), what + ": every number is finite (non-finite: " + (bad.empty() ? "" : bad[0]) + ")", r);
    return j;
  }

  void check_status(const Run& r, const Expect& e) {
    const Result& s = r.res;
    if (!check(!s.timed_out, "the command finishes within " + num(timeout_s()) + " s", r)) return;
    if (!check(!s.signaled, "the command never dies of a signal", r)) return;
    for (const char* t : {"terminate called", "Assertion", "AddressSanitizer", "runtime error:", "double free"})
      check(s.err.find(t) == std::string::npos, std::string("stderr has no \"") + t + "\"", r);
    const int c = s.exit_code;
    if (c == 1)
      check(exit1_reason(s.err, e.exit1_reasons).has_value(), exit1_rule(e.exit1_reasons), r);
    else if (c == 2)
      check(e.input_error_possible, "no exit 2 (bad input) for a scenario that config --check accepts and valid flags",
            r);
    else if (c == 3)
      check(e.stage_failure_possible, "exit 3 only where a stage failure is documented (report)", r);
    else
      check(c == 0, "exit status is 0, or 1 / 2 / 3 where documented", r);
    if (c != 0)
      check(has_line_starting(s.err, "cmgatlas:"), "a non-zero exit prints a \"cmgatlas: ...\" message on stderr", r);
    if (c == 0) check(!has_nan_word(s.out), "stdout prints no nan or inf", r);
    if (e.out) {
      if (c == 2) check(!fs::exists(dir / *e.out), "exit 2 writes nothing: " + e.out->string() + " does not exist", r);
      const auto tmp = leftover_tmp_files(dir / *e.out);
      check(tmp.empty(), "no half-written *.tmp file is left in --out" + (tmp.empty() ? "" : ": " + tmp[0]), r);
    }
  }
};

/// Runs `body(Case&)` for `count` cases of `family` (or only CMGATLAS_PROPERTY_CASE).
template <typename F>
void for_each_case(Family& family, int count, F&& body) {
  const int first = only_case().value_or(0), end = only_case() ? first + 1 : count;
  for (int i = first; i < end; ++i) {
    Case c(family, i);
    body(c);
  }
}

}  // namespace cmgatlas::property
