#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cmgatlas::atlas {

/// `cmgatlas bench timemap-figure`: the wall time of a level-L time-map figure of the approximate T, made as
/// `render timemap --kind approx` makes it (the scenario's map at the angle, the approximate T computed on the
/// icosphere's directions, the drawing), for the roof and the standard pyramid (β = 54.74°) on the paper's spacecraft
/// in the same run.
struct TimemapFigureBenchRequest {
  int level = 5;                                             ///< the icosphere's level, in [1, 7]
  std::vector<double> angles_deg = {5.0, 10.0, 30.0, 60.0};  ///< [deg] each in [0, 180], one figure each
  int threads = 0;                                           ///< worker threads, >= 0; 0: all cores
  int checks = 16;  ///< the pyramid's directions checked against the sampled inverse kinematics per angle, >= 0
};

/// One figure's timings.
struct FigureTiming {
  std::string array;                                  ///< array_label()
  double map_s = 0.0, surface_s = 0.0, draw_s = 0.0;  ///< [s]
  int computed = 0;                                   ///< directions whose T was computed (the others interpolated)
  double max_rel_dT = 0.0;  ///< [-] against the search with sampled inverse kinematics (the pyramid only)
  size_t checked = 0;       ///< directions so checked
  double figure_s() const { return map_s + surface_s + draw_s; }
};

/// One angle's two figures.
struct TimemapFigureBenchAngle {
  double angle_deg = 0.0;
  FigureTiming roof, pyramid;
  double pyramid_over_roof() const { return pyramid.figure_s() / roof.figure_s(); }
};

/// The target of issue 31: a level-5 figure of another array than the roof within 10 s on 2 cores.
inline constexpr double kTimemapFigureTargetS = 10.0;

struct TimemapFigureBenchResult {
  int level = 0;
  size_t directions = 0;  ///< the icosphere's
  int threads = 0;        ///< the request's, or the hardware's for 0
  int checks = 0;
  std::vector<TimemapFigureBenchAngle> angles;  ///< in the request's order
  double slowest_pyramid_figure_s = 0.0;        ///< [s]
  std::optional<bool> meets_target;             ///< at level 5 only: the slowest within kTimemapFigureTargetS
  std::string cpu;                              ///< cpu_model()
};

/// Throws InputError naming timemap_figure_bench.level, .threads, .checks or .angles_deg.
void validate(const TimemapFigureBenchRequest& request);

/// Validates the request, then makes and times the figures (PNGs in the temporary folder, removed after).
TimemapFigureBenchResult run_timemap_figure_bench(const TimemapFigureBenchRequest& request);

/// The result as `bench timemap-figure --json` prints it.
nlohmann::json bench_json(const TimemapFigureBenchResult& result);
/// A line per figure, the pyramid over the roof per angle, and the slowest pyramid figure against the target.
std::string bench_text(const TimemapFigureBenchResult& result);

}  // namespace cmgatlas::atlas
