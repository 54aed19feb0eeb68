#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "atlas/maps.h"
#include "atlas/timemap_source.h"
#include "mesh/colormap.h"
#include "mesh/mesh_data.h"

namespace cmgatlas::atlas {

/// A smooth interpolant of values given at directions on the unit sphere: the cubic polyharmonic spline in the chordal
/// distance, φ(r) = r³, with a linear polynomial, f(x) = Σ w_i |x - x_i|³ + c0 + c·x, exact at every node and
/// reproducing any linear function of x exactly. A global solve: for hundreds of nodes, not millions.
class SphereSpline {
 public:
  /// Throws std::invalid_argument for fewer than 4 nodes or sizes that differ; nodes closer than 1e-9 count once.
  SphereSpline(const std::vector<Eigen::Vector3d>& directions, const std::vector<double>& values);
  double operator()(const Eigen::Vector3d& direction) const;
  size_t nodes() const { return nodes_.size(); }

 private:
  std::vector<Eigen::Vector3d> nodes_;
  Eigen::VectorXd weights_;
  Eigen::Vector4d linear_;
};

/// How a time map is drawn: on an icosphere of `level` (its 10 · 4^level + 2 directions), the approximate T computed
/// there for `approximate` (the map's own spacecraft and mode) or, without it, interpolated from the map's directions.
struct SurfaceSampling {
  int level = 5;
  std::optional<MapRequest> approximate;
  /// Where the approximate T computed at an angle is kept for the next surface of that angle (several figures of one
  /// run draw the same angle); none: computed each time.
  std::shared_ptr<std::map<double, std::vector<double>>> memo;
};

/// A time map as a smooth surface, and what it was made of.
struct TimemapSurface {
  MeshData mesh;                        ///< r(α̂) = value · α̂ on the icosphere, coloured over `range`
  std::vector<Eigen::Vector3d> solves;  ///< optimal and ratio maps: each verified solve's point on the surface
  std::string description;              ///< what was computed and how it was interpolated, for captions
  std::string note;                     ///< the same in a few words, for the figure's own caption line
};

/// How timemap_surface draws a slice's `kind` at `level`, as a caption: the solves and the interpolation, from the
/// slice's counts; `approximate_computed`: with SurfaceSampling::approximate.
std::string timemap_surface_description(const TimemapSlice& slice, const std::string& kind, int level,
                                        bool approximate_computed);

/// The approx, optimal or ratio surface of a slice. Optimal and ratio come from the verified solves: their ratio to
/// the approximate T is interpolated with SphereSpline, and the optimal T is the fine approximate T times that ratio,
/// so the surface passes through every solve. Throws InputError naming "kind" when the slice has fewer than 4 values
/// of that kind.
TimemapSurface timemap_surface(const TimemapSlice& slice, const std::string& kind, const Colormap& colormap,
                               const ColorRange& range, const SurfaceSampling& sampling);

}  // namespace cmgatlas::atlas
