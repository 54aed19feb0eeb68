#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace cmgatlas::render {

/// An orthographic (default) or perspective camera looking at a bounding sphere, with a fixed aspect ratio.
struct Camera {
  Eigen::Matrix3d world_to_view = Eigen::Matrix3d::Identity();  ///< rows: view x (right), y (up), z (towards viewer)
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double radius = 1.0;  ///< of the bounding sphere it frames
  int width_px = 640, height_px = 480;
  bool perspective = false;
  double fov_deg = 30.0;

  Eigen::Matrix4f view_matrix() const;
  Eigen::Matrix4f projection_matrix() const;
  /// Pixel coordinates (x right, y down, origin top-left) of a world point.
  Eigen::Vector2d project_px(const Eigen::Vector3d& p) const;
  /// View direction (from the scene towards the viewer), world frame.
  Eigen::Vector3d eye_direction() const { return world_to_view.row(2).transpose(); }
};

/// The view names: iso, +x, -x, +y, -y, +z, -z, or "AZ,EL" in degrees (azimuth about z from +x, elevation).
std::vector<std::string> view_presets();

/// A camera for `view` framing the sphere (centre, radius) with a 5% margin. Throws InputError for an unknown view.
Camera make_camera(const std::string& view, const Eigen::Vector3d& centre, double radius, int width_px, int height_px);

/// The bounding sphere (centre of the box, largest distance) of points.
std::pair<Eigen::Vector3d, double> bounding_sphere(const std::vector<Eigen::Vector3d>& points);

/// "Nice" tick values covering [lo, hi] with about `target` ticks (1, 2, 2.5, 5 × 10^k steps), all inside [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 5);

/// Tick label with as many decimals as the tick step needs.
std::string tick_label(double value, double step);

}  // namespace cmgatlas::render
