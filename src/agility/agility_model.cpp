#include "agility/agility_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "agility/agility_file.h"
#include "errors/input_error.h"

namespace cmgatlas {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Catmull-Rom weights of the four taps around t ∈ [0, 1] (taps at -1, 0, 1, 2).
void catmull_rom_weights(double t, double w[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t3 + 2.0 * t2 - t);
  w[1] = 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0);
  w[2] = 0.5 * (-3.0 * t3 + 4.0 * t2 + t);
  w[3] = 0.5 * (t3 - t2);
}

// Fritsch-Carlson's slopes of the monotone cubic Hermite interpolant through (x, y), as SciPy's PchipInterpolator
// computes them: the weighted harmonic mean of the secants inside, 0 at a local extremum, and the one-sided
// three-point formula at the ends, limited to keep the shape.
std::vector<double> pchip_slopes(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  std::vector<double> h(n - 1), delta(n - 1), d(n, 0.0);
  for (size_t k = 0; k + 1 < n; ++k) h[k] = x[k + 1] - x[k], delta[k] = (y[k + 1] - y[k]) / h[k];
  if (n == 2) return {delta[0], delta[0]};
  for (size_t k = 1; k + 1 < n; ++k) {
    if (delta[k - 1] * delta[k] <= 0.0) continue;
    const double w1 = 2.0 * h[k] + h[k - 1], w2 = h[k] + 2.0 * h[k - 1];
    d[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k]);
  }
  const auto end_slope = [](double h0, double h1, double d0, double d1) {
    double e = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (e * d0 <= 0.0) return 0.0;
    if (d0 * d1 < 0.0 && std::abs(e) > std::abs(3.0 * d0)) e = 3.0 * d0;
    return e;
  };
  d[0] = end_slope(h[0], h[1], delta[0], delta[1]);
  d[n - 1] = end_slope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
  return d;
}

// The cubic Hermite on [0, 1] with end values y0, y1 and end slopes m0, m1 (already times the interval's length).
double hermite(double t, double y0, double m0, double y1, double m1) {
  const double t2 = t * t, t3 = t2 * t;
  return (2.0 * t3 - 3.0 * t2 + 1.0) * y0 + (t3 - 2.0 * t2 + t) * m0 + (-2.0 * t3 + 3.0 * t2) * y1 + (t3 - t2) * m1;
}

// A unit axis's latitude in [-90, 90] and longitude in [0, 360) [deg], the grid's coordinates.
std::pair<double, double> lat_lon_deg(const Eigen::Vector3d& axis) {
  const double lat = std::asin(std::clamp(axis.z(), -1.0, 1.0)) / kDeg;
  double lon = std::atan2(axis.y(), axis.x()) / kDeg;
  if (lon < 0.0) lon += 360.0;
  if (lon >= 360.0) lon -= 360.0;
  return {lat, lon};
}

}  // namespace

std::string_view to_string(AgilityKind kind) { return kind == AgilityKind::kOptimal ? "optimal" : "approx"; }

AgilityKind parse_agility_kind(std::string_view text, const std::string& field) {
  if (text == "approx") return AgilityKind::kApproximate;
  if (text == "optimal") return AgilityKind::kOptimal;
  throw InputError(field + " = " + std::string(text) + ": must be approx or optimal");
}

const std::vector<double>& AgilityData::table(AgilityKind k) const {
  return k == AgilityKind::kOptimal ? T_optimal_s : T_approx_s;
}

void validate(const AgilityData& m, const std::string& source) {
  const auto fail = [&](const std::string& what) { throw InputError(source + ": " + what); };
  const double steps = 180.0 / m.grid_step_deg;
  if (!(m.grid_step_deg > 0.0) || std::abs(steps - std::round(steps)) > 1e-9)
    fail("grid_step_deg = " + number_text(m.grid_step_deg) + ": must divide 180");
  const size_t n = static_cast<size_t>(std::round(steps));
  const size_t expected = n < 2 ? 2 : (n - 1) * 2 * n + 2;
  if (m.directions.size() != expected || m.latitude_deg.size() != expected || m.longitude_deg.size() != expected ||
      m.area_weights.size() != expected)
    fail(std::to_string(m.directions.size()) + " directions: the grid latlong:" + number_text(m.grid_step_deg) +
         " has " + std::to_string(expected));
  if (m.angles_deg.size() < 2 || m.angles_deg[0] != 0.0) fail("angles_deg: must start at 0 and hold another angle");
  for (size_t k = 1; k < m.angles_deg.size(); ++k)
    if (!(m.angles_deg[k] > m.angles_deg[k - 1]) || m.angles_deg[k] > 180.0)
      fail("angles_deg[" + std::to_string(k) + "] = " + number_text(m.angles_deg[k]) +
           ": angles must ascend within [0, 180]");
  for (size_t d = 0; d < m.directions.size(); ++d) {
    const double lat = m.latitude_deg[d], lon = m.longitude_deg[d];
    const Eigen::Vector3d e(std::cos(lat * kDeg) * std::cos(lon * kDeg), std::cos(lat * kDeg) * std::sin(lon * kDeg),
                            std::sin(lat * kDeg));
    const double i = (lat + 90.0) / m.grid_step_deg, j = lon / m.grid_step_deg;
    if (std::abs(i - std::round(i)) > 1e-6 || std::abs(j - std::round(j)) > 1e-6 || lon < 0.0 || lon >= 360.0 ||
        (m.directions[d] - e).norm() > 1e-9)
      fail("direction " + std::to_string(d) + " (latitude " + number_text(lat) + ", longitude " + number_text(lon) +
           "): not a node of the grid");
  }
  const auto check_table = [&](const std::vector<double>& t, const std::string& name, bool required) {
    if (t.empty() && !required) return;
    if (t.size() != m.cells())
      fail(name + ": " + std::to_string(t.size()) + " values, the grid and angles have " + std::to_string(m.cells()));
    for (size_t c = 0; c < t.size(); ++c)
      if (!std::isfinite(t[c]) || t[c] < 0.0 || (c < m.directions.size() && t[c] != 0.0))
        fail(name + "[" + std::to_string(c) + "] = " + number_text(t[c]) + ": must be finite, >= 0, and 0 at angle 0");
  };
  check_table(m.T_approx_s, "T_approx_s", true);
  check_table(m.T_optimal_s, "T_optimal_s", m.kind == AgilityKind::kOptimal);
  check_table(m.T_eigen_axis_s, "T_eigen_axis_s", false);
}

SlewAnswer body_rotation(const Quaternion& q_from, const Quaternion& q_to, const std::string& field) {
  for (const auto& [q, name] : {std::pair{&q_from, "from"}, std::pair{&q_to, "to"}}) {
    const double norm = q->norm();
    if (!q->allFinite() || !(norm >= 0.5 && norm <= 2.0))
      throw InputError(field + " " + name + " = [" + number_text((*q)[0]) + ", " + number_text((*q)[1]) + ", " +
                       number_text((*q)[2]) + ", " + number_text((*q)[3]) +
                       "]: must be a finite unit quaternion (x, y, z, w), norm " + number_text(norm));
  }
  Quaternion r = quaternion_multiply(quaternion_conjugate(q_from.normalized()), q_to.normalized());
  if (r[3] < 0.0) r = -r;
  const double s = r.head<3>().norm();
  SlewAnswer a;
  a.angle_deg = std::min(180.0, 2.0 * std::atan2(s, r[3]) / kDeg);
  if (s > 0.0) a.axis = r.head<3>() / s;
  return a;
}

AgilityModel::AgilityModel(AgilityData data, const std::string& source) : data_(std::move(data)) {
  validate(data_, source);
  const double step = data_.grid_step_deg;
  const int nl = static_cast<int>(std::lround(180.0 / step)) + 1, nc = static_cast<int>(std::lround(360.0 / step));
  rows_ = nl + 2, cols_ = nc + 3;
  for (const double a : data_.angles_deg) u_.push_back(std::cbrt(a));
  const size_t A = data_.angles_deg.size(), D = data_.directions.size();
  const std::vector<double>& table = data_.table(data_.kind);
  // The grid's values per angle (a pole fills its row), then the PCHIP slopes across angles at every grid node.
  std::vector<double> grid(A * nl * nc);
  for (size_t a = 0; a < A; ++a)
    for (size_t d = 0; d < D; ++d) {
      const int i = static_cast<int>(std::lround((data_.latitude_deg[d] + 90.0) / step));
      const bool pole = i == 0 || i == nl - 1;
      const int j = static_cast<int>(std::lround(data_.longitude_deg[d] / step));
      for (int jj = pole ? 0 : j; jj < (pole ? nc : j + 1); ++jj) grid[(a * nl + i) * nc + jj] = table[a * D + d];
    }
  nodes_.assign(A * rows_ * cols_, Node{0.0, 0.0});
  std::vector<double> y(A);
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) {
      // Padded row r is latitude row r - 1; beyond a pole it is the row on the other side, 180° away.
      int i = r - 1, j = c - 1;
      if (i < 0) i = -i, j += nc / 2;
      if (i > nl - 1) i = 2 * (nl - 1) - i, j += nc / 2;
      j = ((j % nc) + nc) % nc;
      for (size_t a = 0; a < A; ++a) y[a] = grid[(a * nl + i) * nc + j];
      const std::vector<double> slope = pchip_slopes(u_, y);
      for (size_t a = 0; a < A; ++a) nodes_[(a * rows_ + r) * cols_ + c] = Node{y[a], slope[a]};
    }
}

AgilityModel AgilityModel::load(const std::string& path) { return AgilityModel(read_agility_file(path), path); }

const AgilityModel::Node* AgilityModel::node(size_t k, int row, int col) const {
  return &nodes_[(k * rows_ + row) * cols_ + col];
}

double AgilityModel::bicubic(size_t k, double lat_deg, double lon_deg, double* slope) const {
  const double step = data_.grid_step_deg, u = (lat_deg + 90.0) / step, v = lon_deg / step;
  const int i0 = std::clamp(static_cast<int>(u), 0, rows_ - 4), j0 = std::clamp(static_cast<int>(v), 0, cols_ - 4);
  double wr[4], wc[4];
  catmull_rom_weights(u - i0, wr);
  catmull_rom_weights(v - j0, wc);
  double T = 0.0, s = 0.0;
  for (int a = 0; a < 4; ++a) {
    const Node* row = node(k, i0 + a, j0);  // padded row i0 + a is latitude row i0 + a - 1
    double rt = 0.0, rs = 0.0;
    for (int b = 0; b < 4; ++b) rt += wc[b] * row[b].T, rs += wc[b] * row[b].slope;
    T += wr[a] * rt, s += wr[a] * rs;
  }
  *slope = s;
  return T;
}

double AgilityModel::time_at(double lat_deg, double lon_deg, double angle_deg) const {
  if (angle_deg <= 0.0) return 0.0;
  const double u = std::cbrt(angle_deg);
  const size_t k = std::min<size_t>(std::upper_bound(u_.begin(), u_.end(), u) - u_.begin(), u_.size() - 1) - 1;
  const double h = u_[k + 1] - u_[k], t = std::min(1.0, (u - u_[k]) / h);
  double s0 = 0.0, s1 = 0.0;
  const double T0 = bicubic(k, lat_deg, lon_deg, &s0), T1 = bicubic(k + 1, lat_deg, lon_deg, &s1);
  return std::max(0.0, hermite(t, T0, h * s0, T1, h * s1));
}

double AgilityModel::time_for(const Eigen::Vector3d& axis, double angle_deg) const {
  if (!(angle_deg >= 0.0 && angle_deg <= max_angle_deg()))
    throw InputError("angle_deg = " + number_text(angle_deg) + ": the model holds angles in [0, " +
                     number_text(max_angle_deg()) + "]");
  if (angle_deg == 0.0) return 0.0;
  const auto [lat, lon] = lat_lon_deg(axis);
  return time_at(lat, lon, angle_deg);
}

SlewAnswer AgilityModel::slew(const Quaternion& q_from, const Quaternion& q_to) const {
  SlewAnswer a = body_rotation(q_from, q_to);
  a.T_s = time_for(a.axis, a.angle_deg);
  return a;
}

void AgilityModel::slew_times(const double* q_from, const double* q_to, size_t n, double* T_s) const {
  for (size_t i = 0; i < n; ++i) {
    const Quaternion a(q_from + 4 * i), b(q_to + 4 * i);
    try {
      T_s[i] = slew(a, b).T_s;
    } catch (const InputError& e) {
      throw InputError("pair " + std::to_string(i) + ": " + e.what());
    }
  }
}

double AgilityModel::reach_deg(const Eigen::Vector3d& axis, double T_s) const {
  if (!(T_s > 0.0)) return 0.0;
  const auto [lat, lon] = lat_lon_deg(axis.normalized());
  // The first node above T_s: PCHIP keeps each interval within its end values, so no earlier one crosses T_s, and on
  // this one (data rising through T_s) it is monotone: bisection in u.
  double slope = 0.0;
  size_t k = 1;
  while (k < u_.size() && bicubic(k, lat, lon, &slope) <= T_s) ++k;
  if (k == u_.size()) return max_angle_deg();
  double lo = u_[k - 1], hi = u_[k];
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (time_at(lat, lon, mid * mid * mid) <= T_s ? lo : hi) = mid;
  }
  return lo * lo * lo;
}

}  // namespace cmgatlas
