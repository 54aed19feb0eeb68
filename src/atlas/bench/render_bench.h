#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace cmgatlas::atlas {

/// `cmgatlas bench render`: the wall time of a full figure (over 100 000 triangles, every overlay, the MSAA resolve,
/// the read-back and the PNG write), against a same-run baseline without MSAA.
struct RenderBenchRequest {
  std::string size = "1600x1200";  ///< [px] WIDTHxHEIGHT (render::parse_size: each side in [16, 8192])
  int repeat = 5;                  ///< renders timed of each kind, in [1, 100]; the median is reported
};

struct RenderBenchResult {
  int width_px = 0, height_px = 0;
  size_t triangles = 0;
  int repeat = 0;
  double median_s = 0.0, p90_s = 0.0;  ///< [s] with 4x MSAA
  double no_msaa_median_s = 0.0;       ///< [s] the same figure without MSAA
  std::string gl_renderer;             ///< the OpenGL renderer's name (OSMesa: llvmpipe)
  std::string cpu;                     ///< cpu_model()
  double msaa_cost_ratio() const { return median_s / no_msaa_median_s; }
};

/// Throws InputError naming render_bench.repeat or render_bench.size.
void validate(const RenderBenchRequest& request);

/// Validates the request, then renders (a PNG in the temporary folder, removed after).
RenderBenchResult run_render_bench(const RenderBenchRequest& request);

/// The result as `bench render --json` prints it.
nlohmann::json bench_json(const RenderBenchResult& result);
/// The figure, the median and p90 against the 1 s target, and the cost of MSAA.
std::string bench_text(const RenderBenchResult& result);

}  // namespace cmgatlas::atlas
