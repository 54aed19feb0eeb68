#include "render/camera.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "errors/input_error.h"
#include "render/axis_range.h"

namespace cmgatlas::render {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Matrix3d look_from(const Eigen::Vector3d& eye_dir, const Eigen::Vector3d& up_hint) {
  const Eigen::Vector3d z = eye_dir.normalized();
  Eigen::Vector3d x = up_hint.cross(z);
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitY().cross(z);
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.row(0) = x.transpose();
  r.row(1) = y.transpose();
  r.row(2) = z.transpose();
  return r;
}

}  // namespace

std::vector<std::string> view_presets() { return {"iso", "+x", "-x", "+y", "-y", "+z", "-z"}; }

Camera make_camera(const std::string& view, const Eigen::Vector3d& centre, double radius, int w, int h) {
  Camera c;
  c.target = centre;
  c.radius = radius > 0.0 ? radius : 1.0;
  c.width_px = w;
  c.height_px = h;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  if (view == "iso")
    c.world_to_view = look_from(Eigen::Vector3d(std::cos(30 * kDeg) * std::cos(-35 * kDeg),
                                                std::cos(30 * kDeg) * std::sin(-35 * kDeg), std::sin(30 * kDeg)),
                                z);
  else if (view == "+x")
    c.world_to_view = look_from(Eigen::Vector3d::UnitX(), z);
  else if (view == "-x")
    c.world_to_view = look_from(-Eigen::Vector3d::UnitX(), z);
  else if (view == "+y")
    c.world_to_view = look_from(Eigen::Vector3d::UnitY(), z);
  else if (view == "-y")
    c.world_to_view = look_from(-Eigen::Vector3d::UnitY(), z);
  else if (view == "+z")
    c.world_to_view = look_from(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
  else if (view == "-z")
    c.world_to_view = look_from(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
  else {
    double az = 0, el = 0;
    char comma = 0;
    std::istringstream is(view);
    if (!(is >> az >> comma >> el) || comma != ',' || !is.eof() || std::abs(el) > 90)
      throw InputError("view = " + view + ": expected iso, +x, -x, +y, -y, +z, -z or AZ,EL in degrees (|EL| <= 90)");
    c.world_to_view = look_from(Eigen::Vector3d(std::cos(el * kDeg) * std::cos(az * kDeg),
                                                std::cos(el * kDeg) * std::sin(az * kDeg), std::sin(el * kDeg)),
                                std::abs(el) > 89.9 ? Eigen::Vector3d::UnitY() : z);
  }
  return c;
}

Eigen::Matrix4f Camera::view_matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = world_to_view;
  const double dist = perspective ? radius / std::sin(0.5 * fov_deg * kDeg) : 3.0 * radius;
  m.block<3, 1>(0, 3) = -world_to_view * target - Eigen::Vector3d(0, 0, dist);
  return m.cast<float>();
}

Eigen::Matrix4f Camera::projection_matrix() const {
  const double aspect = static_cast<double>(width_px) / height_px;
  const double margin = 1.05;
  // The sphere fits the shorter side.
  const double half_h = margin * radius * (aspect >= 1.0 ? 1.0 : 1.0 / aspect), half_w = half_h * aspect;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  const double dist = perspective ? radius / std::sin(0.5 * fov_deg * kDeg) : 3.0 * radius;
  const double n = std::max(1e-6, dist - 2.0 * radius), f = dist + 2.0 * radius;
  if (!perspective) {
    p(0, 0) = 1.0 / half_w;
    p(1, 1) = 1.0 / half_h;
    p(2, 2) = -2.0 / (f - n);
    p(2, 3) = -(f + n) / (f - n);
    p(3, 3) = 1.0;
  } else {
    const double t = std::tan(0.5 * fov_deg * kDeg) * margin * (aspect >= 1.0 ? 1.0 : 1.0 / aspect);
    p(0, 0) = 1.0 / (t * aspect);
    p(1, 1) = 1.0 / t;
    p(2, 2) = -(f + n) / (f - n);
    p(2, 3) = -2.0 * f * n / (f - n);
    p(3, 2) = -1.0;
  }
  return p.cast<float>();
}

Eigen::Vector2d Camera::project_px(const Eigen::Vector3d& p) const {
  const Eigen::Vector4f clip = projection_matrix() * view_matrix() * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
  const double x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return {(x * 0.5 + 0.5) * width_px, (0.5 - y * 0.5) * height_px};
}

std::pair<Eigen::Vector3d, double> bounding_sphere(const std::vector<Eigen::Vector3d>& pts) {
  if (pts.empty()) return {Eigen::Vector3d::Zero(), 1.0};
  Eigen::Vector3d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3d c = 0.5 * (lo + hi);
  double r = 0.0;
  for (const auto& p : pts) r = std::max(r, (p - c).norm());
  return {c, r};
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  // A span at rounding level (drawable_range would widen it) has no ticks between its ends: adding a step of a few
  // ulps would not move a tick at all.
  const AxisRange drawable = drawable_range(lo, hi);
  if (!(hi > lo) || drawable.lo != lo || drawable.hi != hi || target < 1) {
    ticks.push_back(lo);
    return ticks;
  }
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  // The nice step whose tick count is closest to the target (the larger step on a tie).
  double step = mag;
  int best = 1 << 30;
  for (double m : {0.5, 1.0, 2.0, 2.5, 5.0, 10.0}) {
    const double st = m * mag;
    const int count = static_cast<int>(std::floor(hi / st + 1e-9) - std::ceil(lo / st - 1e-9)) + 1;
    if (std::abs(count - target) <= best) best = std::abs(count - target), step = st;
  }
  // Tick k is (first + k) steps, never a sum of steps, and there are at most a few times the target.
  const double first = std::ceil(lo / step - 1e-9);
  for (int k = 0; k <= 4 * target + 4; ++k) {
    const double t = (first + k) * step;
    if (t > hi + 1e-9 * step) break;
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

std::string tick_label(double v, double step) {
  int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  if (std::abs(step * std::pow(10.0, decimals) - std::round(step * std::pow(10.0, decimals))) > 1e-6) ++decimals;
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", std::min(decimals, 6), v);
  return b;
}

}  // namespace cmgatlas::render
