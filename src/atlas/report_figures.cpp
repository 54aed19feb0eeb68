#include "atlas/report_model_builder.h"

namespace cmgatlas::atlas {
namespace {

// A 3-D figure job in the report's style. `inputs`: what it draws besides the results of `needs` (the cache key).
BatchJob surface_job(const FigureContext& c, const std::string& name, std::vector<std::string> needs,
                     std::function<SurfaceFigure()> make, const std::string& image, nlohmann::json inputs) {
  const ReportPreset& p = c.request.preset;
  const FigureStyle style = figure_style(p.print);
  inputs["style"] = {style.width_px, style.height_px, style.dpi, style.font_pt};
  return {name,
          std::move(needs),
          [c, make, style, image] {
            render::FigureRenderer& r = c.renderer();
            draw_surface_figure(r, make(), style, (c.dir / image).string());
            return r.gl_renderer();
          },
          {image},
          std::move(inputs)};
}

// A 2-D figure job on the report's page; the page is part of its cache key.
BatchJob plot_job(const FigureContext& c, const std::string& name, std::vector<std::string> needs,
                  std::function<void(const std::string&, const render::PlotPage&)> plot, const std::string& image,
                  nlohmann::json inputs) {
  const render::PlotPage page = render::plot_page(c.request.preset.print);
  inputs["page"] = {page.width_in, page.height_in, page.dpi, page.font_pt};
  return {name,
          std::move(needs),
          [c, plot, image, page] {
            plot((c.dir / image).string(), page);
            return std::string();
          },
          {image},
          std::move(inputs)};
}

void add_angle_jobs(const FigureContext& c, double angle, std::vector<BatchJob>& jobs) {
  const std::string as = shortest(angle);
  const ReportRuns& runs = c.runs;
  const Colormap cmap = Colormap::by_name("viridis");
  // Smooth surfaces on the mesh level's icosphere, the approximate T computed there for the approximate map's request.
  const SurfaceSampling sampling = report_sampling(c.request);
  const nlohmann::json surface = {{"level", sampling.level}};
  for (const std::string kind : {"approx", "optimal", "ratio"})
    jobs.push_back(surface_job(c, "figure: time map " + kind + " " + as + " deg", {kFreeStage},
                               [&runs, angle, kind, cmap, sampling] {
                                 return timemap_figure(select_slice(runs.free_slices, angle), kind, cmap, &sampling);
                               },
                               "figures/timemap_" + kind + "_" + as + "deg.png",
                               {{"angle_deg", angle}, {"kind", kind}, {"surface", surface}}));
  for (const std::string kind : {"optimal", "ratio"})  // the other formulation: free path, gimbals back to theta0
    jobs.push_back(surface_job(c, "figure: time map " + kind + " (initial) " + as + " deg", {kInitialStage},
                               [&runs, angle, kind, cmap, sampling] {
                                 return timemap_figure(select_slice(runs.initial_slices, angle), kind, cmap, &sampling);
                               },
                               "figures/timemap_" + kind + "_initial_" + as + "deg.png",
                               {{"angle_deg", angle}, {"kind", kind}, {"surface", surface}}));
  jobs.push_back(plot_job(c, "plot: heat map " + as + " deg", {kApproxStage},
                          [&runs, angle](const std::string& path, const render::PlotPage& page) {
                            plot_timemap_heatmap(select_slice(runs.approx_slices, angle), "approx", page, path);
                          },
                          "figures/heatmap_approx_" + as + "deg.png", {{"angle_deg", angle}}));
  jobs.push_back(plot_job(c, "plot: ratio heat map " + as + " deg", {kFreeStage},
                          [&runs, angle](const std::string& path, const render::PlotPage& page) {
                            plot_timemap_heatmap(select_slice(runs.free_slices, angle), "ratio", page, path);
                          },
                          "figures/heatmap_ratio_" + as + "deg.png", {{"angle_deg", angle}}));
}

}  // namespace

SurfaceSampling report_sampling(const ReportRequest& q) {
  return SurfaceSampling{q.preset.mesh_level, report_maps(q).front().request};
}

std::vector<BatchJob> figure_jobs(const FigureContext& c) {
  const double hw = c.request.maps_scenario.spacecraft.hw_Nms;
  const int level = c.request.preset.mesh_level;
  const ReportRuns& runs = c.runs;
  std::vector<BatchJob> jobs;
  jobs.push_back(surface_job(c, kEnvelopeFigure, {}, [hw, level] { return envelope_figure(hw, level); },
                             "figures/envelope.png", {{"hw_Nms", hw}, {"level", level}}));
  jobs.push_back(surface_job(c, "figure: singular surfaces", {}, [hw, level] { return singular_figure(hw, level); },
                             "figures/singular.png", {{"hw_Nms", hw}, {"level", level}}));
  for (double angle : c.request.maps_scenario.map.angles_deg) add_angle_jobs(c, angle, jobs);
  jobs.push_back(plot_job(
      c, "plot: Fig. 9", {kModifyStage},
      [&runs](const std::string& path, const render::PlotPage& page) {
        plot_fig9(runs.modification->approximate, runs.modification->modified, page, path);
      },
      "figures/fig9.png", nlohmann::json::object()));
  for (const std::string& panel : fig10_panels())
    jobs.push_back(plot_job(c, "plot: Fig. 10 " + panel, {kSimulateStage},
                            [&runs, panel](const std::string& path, const render::PlotPage& page) {
                              plot_fig10(runs.simulation->result.samples, panel, page, path);
                            },
                            "figures/fig10_" + panel + ".png", {{"panel", panel}}));
  return jobs;
}

}  // namespace cmgatlas::atlas
