#include "atlas/bench/render_bench.h"

#include <filesystem>
#include <sstream>
#include <tuple>
#include <vector>

#include "atlas/bench/bench_support.h"
#include "atlas/common/machine.h"
#include "errors/input_error.h"
#include "mesh/colormap.h"
#include "mesh/surface_meshes.h"
#include "render/figure.h"
#include "render/png_writer.h"
#include "render/print_size.h"

namespace cmgatlas::atlas {
namespace {

// Over 100k triangles: the envelope at level 6 (81 920) and the singular parts at 64 cells per part, with every
// overlay; returns the triangle count. The spec's layers point into `meshes`.
size_t bench_scene(render::FigureSpec& spec, std::vector<MeshData>& meshes) {
  const double hw = 0.05;
  meshes = singular_meshes(hw, 64);
  meshes.push_back(envelope_mesh(hw, 6));
  size_t triangles = 0;
  for (const MeshData& m : meshes) {
    spec.layers.push_back({&m, m.kind == "envelope" ? 0.3f : 1.0f});
    triangles += m.faces.size();
  }
  spec.position_scale = 1 / hw;
  spec.title = "bench: envelope over the singular surfaces";
  spec.caption = "overlays: title, caption, axes triad, colorbar";
  spec.colorbar = render::ColorbarSpec{Colormap::by_name("viridis"), ColorRange{0.0, 1.0}, "value [-]"};
  spec.axis_labels = {"hx/hw", "hy/hw", "hz/hw"};
  return triangles;
}

// `repeat` renders of the figure with `samples` MSAA samples, each with its PNG write.
bench::MedianP90 time_renders(render::FigureRenderer& renderer, render::FigureSpec& spec, int samples, int repeat) {
  const std::string path = (std::filesystem::temp_directory_path() / "cmgatlas_bench_render.png").string();
  spec.msaa_samples = samples;
  std::vector<double> t;
  for (int i = 0; i < repeat; ++i) {
    const double t0 = bench::now_s();
    render::write_png(path, renderer.render(spec), spec.dpi);
    t.push_back(bench::now_s() - t0);
  }
  std::filesystem::remove(path);
  return bench::median_p90(t);
}

}  // namespace

void validate(const RenderBenchRequest& q) {
  // The range is the message's (no value, as the CLI has always said it).
  if (q.repeat < 1 || q.repeat > 100) throw InputError("render_bench.repeat: must be in [1, 100]");
  render::parse_size(q.size, "render_bench.size");
}

RenderBenchResult run_render_bench(const RenderBenchRequest& q) {
  validate(q);
  RenderBenchResult r;
  render::FigureSpec spec;
  std::tie(spec.width_px, spec.height_px) = render::parse_size(q.size, "render_bench.size");
  std::vector<MeshData> meshes;
  r.triangles = bench_scene(spec, meshes);
  render::FigureRenderer renderer;
  const bench::MedianP90 msaa = time_renders(renderer, spec, 4, q.repeat);
  const bench::MedianP90 base = time_renders(renderer, spec, 0, q.repeat);
  r.width_px = spec.width_px;
  r.height_px = spec.height_px;
  r.repeat = q.repeat;
  r.median_s = msaa.median;
  r.p90_s = msaa.p90;
  r.no_msaa_median_s = base.median;
  r.gl_renderer = renderer.gl_renderer();
  r.cpu = cpu_model();
  return r;
}

nlohmann::json bench_json(const RenderBenchResult& r) {
  return {{"width_px", r.width_px},
          {"height_px", r.height_px},
          {"triangles", r.triangles},
          {"median_s", r.median_s},
          {"p90_s", r.p90_s},
          {"no_msaa_median_s", r.no_msaa_median_s},
          {"msaa_cost_ratio", r.msaa_cost_ratio()},
          {"gl_renderer", r.gl_renderer},
          {"cpu", r.cpu}};
}

std::string bench_text(const RenderBenchResult& r) {
  std::ostringstream out;  // the times in the stream's default format: six significant digits
  out << "bench render: " << r.width_px << "x" << r.height_px << ", " << r.triangles
      << " triangles, overlays, 4x MSAA, PNG write; " << r.gl_renderer << ", CPU " << r.cpu << "\n"
      << "  median " << r.median_s << " s, p90 " << r.p90_s << " s over " << r.repeat
      << " renders (target: under 1 s)\n"
      << "  without MSAA (same run): median " << r.no_msaa_median_s << " s; MSAA costs " << r.msaa_cost_ratio()
      << "x\n";
  return out.str();
}

}  // namespace cmgatlas::atlas
