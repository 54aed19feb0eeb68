#include "atlas/stages/render_figure.h"

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "atlas/stages/agility_figures.h"
#include "atlas/stages/timemap_surface.h"
#include "errors/input_error.h"
#include "render/camera.h"
#include "render/figure.h"

namespace cmgatlas::atlas {
namespace {

void validate_fig7(const RenderRequest& q) {
  // Its three panels have the printed size's layout, each its own title: nothing else sets their size or text.
  if (q.size_px) throw InputError("size_px: not for fig7 (its three panels are fixed)");
  if (q.title && *q.title != "none") throw InputError("title = " + *q.title + ": not for fig7 (only none)");
  if (q.caption) throw InputError("caption: not for fig7 (its three panels are fixed)");
  const CompositeLayout layout = composite_layout(q.print);
  const FigureStyle panel = figure_style(layout.panel);
  render::validate_raster(layout.cols * panel.width_px, (3 / layout.cols) * panel.height_px);
}

// One figure, or Fig. 7's three panels.
std::vector<SurfaceFigure> request_figures(const RenderRequest& q) {
  const double hw = q.scenario.spacecraft.hw_Nms;
  if (q.figure == RenderFigure::kEnvelope) return {envelope_figure(q.scenario.array, hw, q.level)};
  if (q.figure == RenderFigure::kSingular) return {singular_figure(q.scenario.array, hw, q.level)};
  if (q.figure == RenderFigure::kAgility) {
    const AgilityModel model = AgilityModel::load(q.model);  // InputError naming the file
    return {agility_surface_figure(model, q.T_s.value_or(default_surface_time_s(model)), q.level,
                                   Colormap::by_name(q.colormap))};
  }
  std::vector<TimemapSlice> slices = timemap_slices_from(q.scenario, q.map_dir, q.progress);
  if (q.kind == TimemapKind::kSettleRatio) slices = select_law(std::move(slices), q.law, "law");
  const TimemapSlice& sl = select_slice(slices, q.angle_deg);
  // The approximate T on the icosphere computed once for all of fig7's panels (a memo per angle), and only for the
  // map's own spacecraft and mode: another scenario's map is interpolated.
  SurfaceSampling sampling{q.level, fine_approximate_request(q.scenario, q.map_dir),
                           std::make_shared<std::map<double, std::vector<double>>>()};
  if (sampling.approximate) sampling.approximate->progress = q.progress;
  const SurfaceSampling* how = q.drawing == TimemapDrawing::kSmooth ? &sampling : nullptr;
  const Colormap cmap = Colormap::by_name(q.colormap);
  if (q.figure == RenderFigure::kFig7) return fig7_panels(sl, cmap, how);
  return {timemap_figure(sl, q.kind, cmap, how)};
}

// Approximate | optimal | ratio: three to a row at two-column width, else stacked in one column.
RenderedFigure draw_fig7(render::FigureRenderer& renderer, std::vector<SurfaceFigure> panels, const RenderRequest& q) {
  const CompositeLayout layout = composite_layout(q.print);
  FigureStyle panel = figure_style(layout.panel);
  panel.view = q.view, panel.perspective = q.perspective, panel.title = q.title.value_or("");
  const DrawnFigure d = draw_composite(renderer, std::move(panels), layout.cols, panel, q.out);
  RenderedFigure f;
  f.out = q.out, f.dpi = q.print.dpi, f.font_pt = q.print.font_pt, f.triangles = d.triangles;
  f.width_px = layout.cols * panel.width_px;  // as render::compose sets the panels
  f.height_px = (3 / layout.cols) * d.panel_height_px;
  return f;
}

RenderedFigure draw_single(render::FigureRenderer& renderer, SurfaceFigure figure, const RenderRequest& q) {
  FigureStyle style = figure_style(q.print);
  if (q.size_px) style.width_px = (*q.size_px)[0], style.height_px = (*q.size_px)[1];
  style.view = q.view, style.perspective = q.perspective;
  style.title = q.title.value_or(""), style.caption = q.caption.value_or("");
  const DrawnFigure d = draw_surface_figure(renderer, std::move(figure), style, q.out);
  RenderedFigure f;
  f.out = q.out, f.dpi = style.dpi, f.font_pt = style.font_pt, f.triangles = d.triangles;
  f.width_px = style.width_px;
  f.height_px = d.panel_height_px;  // taller than asked when its text needed the room
  return f;
}

}  // namespace

TimemapDrawing parse_timemap_drawing(std::string_view text, std::string_view field) {
  if (text == "smooth") return TimemapDrawing::kSmooth;
  if (text == "hull") return TimemapDrawing::kHull;
  throw InputError(std::string(field) + " = " + std::string(text) + ": must be smooth or hull");
}

void validate(const RenderRequest& q) {
  render::validate(q.print);
  if (q.size_px) {
    const auto [w, h] = *q.size_px;
    if (w < 16 || h < 16 || w > 8192 || h > 8192)
      throw InputError("size_px = " + std::to_string(w) + "x" + std::to_string(h) +
                       ": each side must be in [16, 8192]");
  }
  const std::string ext = std::filesystem::path(q.out).extension().string();
  if (ext != ".png" && ext != ".pdf") throw InputError("out = " + q.out + ": must end in .png or .pdf");
  if (q.figure == RenderFigure::kFig7) validate_fig7(q);
  render::make_camera(q.view, Eigen::Vector3d::Zero(), 1.0, 10, 10);  // throws naming view
  if (q.level < 1 || q.level > 7) throw InputError("level = " + std::to_string(q.level) + ": must be in [1, 7]");
  Colormap::by_name(q.colormap);
  if (q.figure == RenderFigure::kAgility && q.model.empty())
    throw InputError("model: required (a `cmgatlas agility --out` file)");
  if (q.T_s && (!(*q.T_s > 0.0) || !std::isfinite(*q.T_s)))
    throw InputError("T_s = " + shortest(*q.T_s) + ": must be > 0");
}

RenderedFigure render_figure(const RenderRequest& q) {
  validate(q);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<SurfaceFigure> figures = request_figures(q);
  render::FigureRenderer renderer;  // fails here, before anything is written, when OSMesa is missing
  RenderedFigure f = q.figure == RenderFigure::kFig7 ? draw_fig7(renderer, std::move(figures), q)
                                                     : draw_single(renderer, std::move(figures.front()), q);
  f.view = q.view;
  f.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  f.gl_renderer = renderer.gl_renderer();
  return f;
}

}  // namespace cmgatlas::atlas
