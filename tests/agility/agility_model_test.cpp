// The agility model's library (src/agility): the body-frame rotation, the interpolants against functions they must
// reproduce, the envelope's inverse, the file's round trip and the data it refuses.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <thread>

#include <doctest/doctest.h>

#include "agility/agility_file.h"
#include "agility/agility_model.h"
#include "errors/input_error.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A model on latlong:STEP at `angles` whose T is f(axis, angle_deg) at every node (0 at angle 0).
template <typename F>
AgilityData model_of(double step, const std::vector<double>& angles, F f) {
  AgilityData m;
  m.grid_step_deg = step;
  m.angles_deg = angles;
  const int n = static_cast<int>(std::lround(180.0 / step));
  for (int i = 0; i <= n; ++i) {
    const double lat = -90.0 + i * step;
    const int cols = (i == 0 || i == n) ? 1 : 2 * n;
    for (int j = 0; j < cols; ++j) {
      const double lon = j * step;
      m.latitude_deg.push_back(lat), m.longitude_deg.push_back(lon);
      m.directions.emplace_back(std::cos(lat * kDeg) * std::cos(lon * kDeg),
                                std::cos(lat * kDeg) * std::sin(lon * kDeg), std::sin(lat * kDeg));
    }
  }
  m.area_weights.assign(m.directions.size(), 1.0 / m.directions.size());
  for (const double a : angles)
    for (const Eigen::Vector3d& e : m.directions) m.T_approx_s.push_back(a == 0.0 ? 0.0 : f(e, a));
  return m;
}

Eigen::Vector3d random_axis(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
}

}  // namespace

TEST_CASE("body_rotation: q_to = q_from ⊗ q(ê, φ) gives ê and φ, -q the same, and bad quaternions are refused") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(0.5, 179.5);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d a = random_axis(rng), e = random_axis(rng);
    const double phi = angle(rng);
    const Quaternion q_from = quaternion_from_axis_angle(a, angle(rng) * kDeg);
    const Quaternion q_to = quaternion_multiply(q_from, quaternion_from_axis_angle(e, phi * kDeg));
    const SlewAnswer s = body_rotation(q_from, q_to), t = body_rotation(-q_from, 2.0 * q_to / 1.5);
    CHECK(s.angle_deg == doctest::Approx(phi).epsilon(1e-9));
    CHECK((s.axis - e).norm() < 1e-9);
    CHECK(t.angle_deg == doctest::Approx(phi).epsilon(1e-9));
    CHECK((t.axis - e).norm() < 1e-9);
  }
  const SlewAnswer none = body_rotation(Quaternion(0, 0, 0, 1), Quaternion(0, 0, 0, -1));
  CHECK(none.angle_deg == 0.0);
  CHECK(none.axis.norm() == 0.0);
  CHECK_THROWS_WITH_AS(body_rotation(Quaternion(0, 0, 0, 0.1), Quaternion(0, 0, 0, 1)),
                       doctest::Contains("quaternion from = [0, 0, 0, 0.1]: must be a finite unit quaternion"),
                       InputError);
  CHECK_THROWS_AS(body_rotation(Quaternion(0, 0, 0, 1), Quaternion(0, NAN, 0, 1)), InputError);
}

TEST_CASE("The model is its table at every node, and between nodes converges to a smooth T on the sphere") {
  // T = g(ê) φ^(1/3), g smooth on the sphere: linear in u = φ^(1/3), which PCHIP reproduces, so the error is the
  // interpolant's across directions alone.
  const Eigen::Vector3d c(0.3, -0.5, 0.4);
  const auto f = [&](const Eigen::Vector3d& e, double a) {
    const double x = e.dot(c);
    return (2.0 + x + 0.5 * x * x) * std::cbrt(a);
  };
  const std::vector<double> angles = {0, 5, 10, 20, 40, 60, 90, 120, 150, 180};
  std::vector<double> max_error;
  for (const double step : {15.0, 7.5}) {
    const AgilityModel m(model_of(step, angles, f));
    const AgilityData& d = m.data();
    for (size_t a = 1; a < angles.size(); a += 3)
      for (size_t k = 0; k < d.directions.size(); k += 7)
        CHECK(m.time_for(d.directions[k], angles[a]) == doctest::Approx(f(d.directions[k], angles[a])).epsilon(1e-12));
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> angle(1.0, 180.0);
    double worst = 0.0;
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Vector3d e = random_axis(rng);
      const double phi = angle(rng);
      worst = std::max(worst, std::abs(m.time_for(e, phi) / f(e, phi) - 1.0));
    }
    max_error.push_back(worst);
  }
  MESSAGE("largest relative error on latlong:15 " << max_error[0] << ", on latlong:7.5 " << max_error[1]);
  CHECK(max_error[0] < 0.01);
  CHECK(max_error[1] < 0.5 * max_error[0]);  // it converges with the grid
}

TEST_CASE("PCHIP across angles keeps a monotone T monotone, and reach_deg inverts it") {
  // A T that rises in steps: a cubic spline would overshoot between the nodes, the monotone one never does.
  const auto f = [](const Eigen::Vector3d& e, double a) {
    return (a < 30 ? a : 30.0 + 0.05 * (a - 30)) * (1.5 + e.x());
  };
  const AgilityModel m(model_of(10.0, {0, 10, 20, 30, 40, 60, 90, 180}, f));
  std::mt19937_64 rng(4);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d e = random_axis(rng);
    double last = 0.0;
    for (double a = 0.25; a <= 180.0; a += 0.25) {
      const double T = m.time_for(e, a);
      CHECK(T >= last - 1e-12);
      last = T;
    }
    for (const double phi : {3.0, 17.0, 33.0, 100.0}) {
      const double T = m.time_for(e, phi);
      CHECK(m.reach_deg(e, T) == doctest::Approx(phi).epsilon(1e-9));
    }
    CHECK(m.reach_deg(e, 1e9) == 180.0);
    CHECK(m.reach_deg(e, 0.0) == 0.0);
  }
}

TEST_CASE("The HDF5 file and its CSV twin read back as written, and other files and data are refused") {
  const std::string dir = test::fresh_dir("agility_file");
  AgilityData d = model_of(30.0, {0, 30, 90}, [](const Eigen::Vector3d& e, double a) { return a * (1.1 + e.z()); });
  d.kind = AgilityKind::kOptimal;
  d.T_optimal_s = d.T_approx_s;
  for (double& t : d.T_optimal_s) t *= 0.97;
  d.optimal_verified.assign(d.cells(), 1);
  d.optimal_verified[70] = 0;
  d.scenario_toml = "[spacecraft]\nhw_Nms = 0.02\n";
  d.provenance_json = R"({"grid": "latlong:30"})";
  write_agility_file(d, dir + "/m.h5");
  const AgilityData h = read_agility_file(dir + "/m.h5"), c = read_agility_file(dir + "/m.csv");
  for (const AgilityData* r : {&h, &c}) {
    CHECK(r->kind == AgilityKind::kOptimal);
    CHECK(r->angles_deg == d.angles_deg);
    CHECK(r->T_approx_s == d.T_approx_s);  // bit for bit: HDF5 doubles, shortest round-trip text
    CHECK(r->T_optimal_s == d.T_optimal_s);
    CHECK(r->optimal_verified == d.optimal_verified);
    CHECK(r->latitude_deg == d.latitude_deg);
  }
  CHECK(h.scenario_toml == d.scenario_toml);
  // The same model gives the same bytes (no HDF5 modification times): the report's files and cache rely on it.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // HDF5's times are in whole seconds
  write_agility_file(d, dir + "/again.h5");
  CHECK(test::read_text(dir + "/again.h5") == test::read_text(dir + "/m.h5"));
  CHECK(h.provenance_json == d.provenance_json);
  CHECK(c.scenario_toml.empty());
  // A user's file in the model's place is refused and left alone.
  test::write_file(dir + "/notes.h5", "notes\n");
  CHECK_THROWS_WITH_AS(write_agility_file(d, dir + "/notes.h5"),
                       doctest::Contains("exists and is not an agility file; it is left as it is"), InputError);
  CHECK(test::read_text(dir + "/notes.h5") == "notes\n");
  CHECK_THROWS_WITH_AS(read_agility_file(dir + "/notes.h5"), doctest::Contains("not an agility table"), InputError);
  CHECK_THROWS_WITH_AS(read_agility_file(dir + "/none.h5"), doctest::Contains("no such agility file"), InputError);
  // Data that is no model.
  AgilityData bad = d;
  bad.T_approx_s[100] = -1.0;
  CHECK_THROWS_WITH_AS(validate(bad, "x"), doctest::Contains("T_approx_s[100] = -1: must be finite, >= 0"), InputError);
  bad = d;
  bad.angles_deg = {0, 90, 30};
  CHECK_THROWS_WITH_AS(validate(bad, "x"), doctest::Contains("angles_deg[2] = 30: angles must ascend"), InputError);
  bad = d;
  bad.directions.pop_back();
  CHECK_THROWS_WITH_AS(validate(bad, "x"), doctest::Contains("61 directions: the grid latlong:30 has 62"), InputError);
}
