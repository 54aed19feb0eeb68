#include "atlas/report/report_internal.h"
#include "atlas/runner/result_codec.h"
#include "atlas/stages/agility_figures.h"

namespace cmgatlas::atlas {
namespace {

// A 3-D figure job: `draw` renders into the image's path, a PNG, and its PDF twin. `inputs`: what it draws besides
// the results of `needs` (the cache key).
BatchJob render_job(const FigureContext& c, const std::string& name, std::vector<std::string> needs,
                    std::function<void(render::FigureRenderer&, const std::string&)> draw, const std::string& image,
                    nlohmann::json inputs) {
  return {name,
          std::move(needs),
          [c, draw, image] {
            render::FigureRenderer& r = c.renderer();
            draw(r, (c.dir / image).string());
            return r.gl_renderer();
          },
          {image, pdf_twin(image)},
          std::move(inputs)};
}

nlohmann::json style_json(const FigureStyle& s) { return {s.width_px, s.height_px, s.dpi, s.font_pt}; }

// One 3-D figure at the report's print size.
BatchJob surface_job(const FigureContext& c, const std::string& name, std::vector<std::string> needs,
                     std::function<SurfaceFigure()> make, const std::string& image, nlohmann::json inputs) {
  const FigureStyle style = figure_style(c.request.preset.print);
  inputs["style"] = style_json(style);
  return render_job(
      c, name, std::move(needs),
      [make, style](render::FigureRenderer& r, const std::string& path) {
        draw_surface_figure(r, make(), style, path, true);
      },
      image, std::move(inputs));
}

// Panels of 3-D figures as one image in `layout`.
BatchJob composite_job(const FigureContext& c, const std::string& name, std::vector<std::string> needs,
                       std::function<std::vector<SurfaceFigure>()> make, const CompositeLayout& layout,
                       const std::string& image, nlohmann::json inputs) {
  const FigureStyle style = figure_style(layout.panel);
  inputs["style"] = style_json(style);
  inputs["cols"] = layout.cols;
  return render_job(
      c, name, std::move(needs),
      [make, style, layout](render::FigureRenderer& r, const std::string& path) {
        draw_composite(r, make(), layout.cols, style, path, true);
      },
      image, std::move(inputs));
}

// A 2-D figure job on a page of `size`, as PNG and PDF; the page is part of its cache key.
BatchJob plot_job(const FigureContext& c, const std::string& name, std::vector<std::string> needs,
                  std::function<void(const std::string&, const render::PlotPage&)> plot, const std::string& image,
                  nlohmann::json inputs, std::optional<render::PrintSize> size = std::nullopt) {
  const render::PlotPage page = render::plot_page(size.value_or(c.request.preset.print));
  inputs["page"] = {page.width_in, page.height_in, page.dpi, page.font_pt};
  return {name,
          std::move(needs),
          [c, plot, image, page] {
            plot((c.dir / image).string(), page);
            plot((c.dir / pdf_twin(image)).string(), page);  // fully vector
            return std::string();
          },
          {image, pdf_twin(image)},
          std::move(inputs)};
}

// Two journal columns at the report's dpi and text: the small multiples of every angle.
render::PrintSize overview_size(const ReportRequest& q) {
  render::PrintSize s = q.preset.print;
  s.width_mm = render::print_preset("double", "column").width_mm;
  return s;
}

void add_angle_jobs(const FigureContext& c, double angle, const SurfaceSampling& sampling,
                    std::vector<BatchJob>& jobs) {
  const std::string as = shortest(angle);
  const ReportRuns& runs = c.runs;
  const Colormap cmap = Colormap::by_name("viridis");
  const nlohmann::json surface = {{"level", sampling.level}};
  // Fig. 7: approximate | optimal | ratio in one figure, and the same as heat maps.
  jobs.push_back(composite_job(
      c, "figure: Fig. 7 " + as + " deg", {kFreeStage},
      [&runs, angle, cmap, sampling] { return fig7_panels(select_slice(runs.free_slices, angle), cmap, &sampling); },
      composite_layout(c.request.preset.print), "figures/fig7_" + as + "deg.png",
      {{"angle_deg", angle}, {"surface", surface}}));
  const CompositeLayout heat = composite_layout(c.request.preset.print);
  const int heat_cols = heat.cols;
  jobs.push_back(plot_job(
      c, "plot: heat maps " + as + " deg", {kFreeStage},
      [&runs, angle, heat_cols](const std::string& path, const render::PlotPage& page) {
        render::plot_heatmaps(path, page, heatmap_panels(select_slice(runs.free_slices, angle)), heat_cols);
      },
      "figures/heatmaps_" + as + "deg.png", {{"angle_deg", angle}, {"cols", heat_cols}}, heat.panel));
  for (TimemapKind kind : kTimemapKinds) {
    const std::string k(to_string(kind));
    jobs.push_back(surface_job(c, "figure: time map " + k + " " + as + " deg", {kFreeStage},
                               [&runs, angle, kind, cmap, sampling] {
                                 return timemap_figure(select_slice(runs.free_slices, angle), kind, cmap, &sampling);
                               },
                               "figures/timemap_" + k + "_" + as + "deg.png",
                               {{"angle_deg", angle}, {"kind", k}, {"surface", surface}}));
  }
  for (TimemapKind kind : {TimemapKind::kOptimal, TimemapKind::kRatio}) {  // the other formulation: gimbals to theta0
    const std::string k(to_string(kind));
    jobs.push_back(surface_job(c, "figure: time map " + k + " (initial) " + as + " deg", {kInitialStage},
                               [&runs, angle, kind, cmap, sampling] {
                                 return timemap_figure(select_slice(runs.initial_slices, angle), kind, cmap, &sampling);
                               },
                               "figures/timemap_" + k + "_initial_" + as + "deg.png",
                               {{"angle_deg", angle}, {"kind", k}, {"surface", surface}}));
  }
  jobs.push_back(plot_job(c, "plot: heat map " + as + " deg", {kApproxStage},
                          [&runs, angle](const std::string& path, const render::PlotPage& page) {
                            plot_timemap_heatmap(select_slice(runs.approx_slices, angle), TimemapKind::kApprox, page,
                                                 path);
                          },
                          "figures/heatmap_approx_" + as + "deg.png", {{"angle_deg", angle}}));
  jobs.push_back(plot_job(c, "plot: ratio heat map " + as + " deg", {kFreeStage},
                          [&runs, angle](const std::string& path, const render::PlotPage& page) {
                            plot_timemap_heatmap(select_slice(runs.free_slices, angle), TimemapKind::kRatio, page,
                                                 path);
                          },
                          "figures/heatmap_ratio_" + as + "deg.png", {{"angle_deg", angle}}));
}

// report --arrays: the compared arrays' envelopes, singular surfaces and, per angle, time maps side by side, one
// array to a column across two journal columns.
void add_comparison_jobs(const FigureContext& c, std::vector<BatchJob>& jobs) {
  const ReportRequest& q = c.request;
  const std::vector<ComparedArray> arrays = compared_arrays(q);
  if (arrays.empty()) return;
  CompositeLayout layout{static_cast<int>(arrays.size()), overview_size(q)};
  layout.panel.width_mm /= layout.cols;
  layout.panel.height_mm = 0.75 * layout.panel.width_mm;
  const double hw = q.maps_scenario.spacecraft.hw_Nms;
  const int level = q.preset.mesh_level;
  nlohmann::json keys = nlohmann::json::array();  // each array whole ("roof" for the roof), for the cache keys
  std::vector<std::string> free_stages;
  for (const ComparedArray& a : arrays) keys.push_back(array_key(a.array)), free_stages.push_back(a.free_stage);
  const nlohmann::json inputs = {{"hw_Nms", hw}, {"level", level}, {"arrays", keys}};
  for (const bool singular : {false, true})
    jobs.push_back(composite_job(
        c, singular ? "figure: compared singular surfaces" : "figure: compared envelopes", {},
        [arrays, hw, level, singular] {
          std::vector<SurfaceFigure> panels;
          for (const ComparedArray& a : arrays) {
            panels.push_back(singular ? singular_figure(a.array, hw, level) : envelope_figure(a.array, hw, level));
            panels.back().spec.title = a.label;
          }
          return panels;
        },
        layout, singular ? "figures/compare_singular.png" : "figures/compare_envelope.png", inputs));
  const ReportRuns& runs = c.runs;
  const Colormap cmap = Colormap::by_name("viridis");
  const SurfaceSampling sampling{level, std::nullopt, nullptr};  // every array's surface made the same way
  for (double angle : q.maps_scenario.map.angles_deg) {
    const std::string as = shortest(angle);
    jobs.push_back(composite_job(
        c, "figure: compared time maps " + as + " deg", free_stages,
        [&runs, arrays, angle, cmap, sampling] {
          const ColorRange range = compared_range(runs, arrays, angle);
          std::vector<SurfaceFigure> panels;  // approximate in the first row, optimal in the second
          for (TimemapKind kind : {TimemapKind::kApprox, TimemapKind::kOptimal})
            for (const ComparedArray& a : arrays) {
              panels.push_back(
                  timemap_figure(select_slice(compared_slices_of(runs, a), angle), kind, cmap, &sampling, &range));
              panels.back().spec.title = a.label + (kind == TimemapKind::kApprox ? ", approximate" : ", optimal") +
                                         ", " + shortest(angle) + "°";
              panels.back().spec.caption.clear();  // the report's caption says how the surfaces were made
            }
          return panels;
        },
        layout, "figures/compare_timemaps_" + as + "deg.png",
        {{"angle_deg", angle}, {"arrays", keys}, {"surface", {{"level", level}}}}));
  }
}

// The main array's envelope and singular surfaces.
void add_array_jobs(const FigureContext& c, std::vector<BatchJob>& jobs) {
  const double hw = c.request.maps_scenario.spacecraft.hw_Nms;
  const int level = c.request.preset.mesh_level;
  const ArrayConfig& array = c.request.maps_scenario.array;
  nlohmann::json inputs = {{"hw_Nms", hw}, {"level", level}};
  add_array_key(inputs, array);
  jobs.push_back(surface_job(
      c, kEnvelopeFigure, {}, [hw, level, array] { return envelope_figure(array, hw, level); }, "figures/envelope.png",
      inputs));
  jobs.push_back(surface_job(
      c, "figure: singular surfaces", {}, [hw, level, array] { return singular_figure(array, hw, level); },
      "figures/singular.png", inputs));
}

// Fig. 7's surfaces and the heat maps of every angle, each on one page.
void add_overview_jobs(const FigureContext& c, const SurfaceSampling& sampling, std::vector<BatchJob>& jobs) {
  const ReportRuns& runs = c.runs;
  const std::vector<double>& angles = c.request.maps_scenario.map.angles_deg;
  const Colormap cmap = Colormap::by_name("viridis");
  const render::PrintSize overview = overview_size(c.request);
  jobs.push_back(composite_job(c, "figure: Fig. 7 overview", {kFreeStage},
                               [&runs, angles, cmap, sampling] {
                                 std::vector<SurfaceFigure> panels;
                                 for (double a : angles)
                                   for (SurfaceFigure& f :
                                        fig7_panels(select_slice(runs.free_slices, a), cmap, &sampling, true))
                                     panels.push_back(std::move(f));
                                 return panels;
                               },
                               composite_layout(overview), "figures/fig7_overview.png",
                               {{"angles_deg", angles}, {"surface", {{"level", sampling.level}}}}));
  jobs.push_back(plot_job(
      c, "plot: heat map overview", {kFreeStage},
      [&runs, angles](const std::string& path, const render::PlotPage& page) {
        std::vector<render::HeatmapPanel> panels;
        for (double a : angles)
          for (render::HeatmapPanel& p : heatmap_panels(select_slice(runs.free_slices, a), true))
            panels.push_back(std::move(p));
        render::plot_heatmaps(path, page, panels, 3);
      },
      "figures/heatmaps_overview.png", {{"angles_deg", angles}}, composite_layout(overview).panel));
}

// Fig. 9: the approximate and the modified trajectory.
BatchJob fig9_job(const FigureContext& c, const PlotStyle& control_style) {
  const ReportRuns& runs = c.runs;
  return plot_job(c, "plot: Fig. 9", {kModifyStage},
                  [&runs, control_style](const std::string& path, const render::PlotPage& page) {
                    plot_fig9(runs.modification->approximate, runs.modification->modified, page, path, control_style);
                  },
                  "figures/fig9.png", {{"paper_title", control_style.paper}});
}

// Fig. 10's panels of the closed-loop simulation, one plot each.
void add_fig10_jobs(const FigureContext& c, const PlotStyle& control_style, std::vector<BatchJob>& jobs) {
  const ReportRuns& runs = c.runs;
  for (const std::string& panel : fig10_panels())
    jobs.push_back(plot_job(c, "plot: Fig. 10 " + panel, {kSimulateStage},
                            [&runs, panel, control_style](const std::string& path, const render::PlotPage& page) {
                              plot_fig10(runs.simulation->result.samples, panel, page, path, control_style);
                            },
                            "figures/fig10_" + panel + ".png",
                            {{"panel", panel}, {"paper_title", control_style.paper}}));
}

}  // namespace

const std::vector<TimemapSlice>& compared_slices_of(const ReportRuns& runs, const ComparedArray& a) {
  static const std::vector<TimemapSlice> none;
  if (a.is_main) return runs.free_slices;
  const auto it = runs.compared_slices.find(a.free_stage);
  return it == runs.compared_slices.end() ? none : it->second;
}

ColorRange compared_range(const ReportRuns& runs, const std::vector<ComparedArray>& arrays, double angle) {
  ColorRange r{INFINITY, -INFINITY};
  for (const ComparedArray& a : arrays) {
    for (const TimemapSlice& sl : compared_slices_of(runs, a))
      if (sl.angle_deg == angle) {
        const ColorRange own = timemap_range(sl, TimemapKind::kApprox);
        r.lo = std::min(r.lo, own.lo), r.hi = std::max(r.hi, own.hi);
      }
  }
  return r.hi >= r.lo ? r : ColorRange{0.0, 1.0};
}

SurfaceSampling report_sampling(const ReportRequest& q) {
  // The approximate T computed at every vertex of the icosphere, for any array (another array's exact three-CMG
  // roots take some 0.4 ms a direction: 10,242 directions of level 5 in about 4 s an angle on one core).
  return SurfaceSampling{q.preset.mesh_level, report_maps(q).front().request, nullptr};
}

namespace {

// report --laws: per angle the laws' settle ratios as heat maps in one colour range, per law its worst cell's
// momentum path inside the singular surfaces.
void add_laws_jobs(const FigureContext& c, std::vector<BatchJob>& jobs) {
  const ReportRequest& q = c.request;
  if (q.laws.empty()) return;
  const ReportRuns& runs = c.runs;
  const int cols = std::min<int>(static_cast<int>(q.laws.size()), 2);
  for (double angle : q.maps_scenario.map.angles_deg) {
    const std::string as = shortest(angle);
    jobs.push_back(plot_job(c, "plot: steering laws " + as + " deg", {kLawsStage},
                            [&runs, angle, cols](const std::string& path, const render::PlotPage& page) {
                              render::plot_heatmaps(path, page,
                                                    law_heatmap_panels(select_slice(runs.laws_slices, angle)), cols);
                            },
                            "figures/laws_settle_ratio_" + as + "deg.png", {{"angle_deg", angle}, {"cols", cols}}));
  }
  const double hw = q.maps_scenario.spacecraft.hw_Nms;
  const int level = std::min(q.preset.mesh_level, 4);
  const ArrayConfig array = q.maps_scenario.array;
  for (SteeringLaw law : q.laws) {
    const std::string name(to_string(law));
    jobs.push_back(surface_job(c, "figure: steering law " + name + " worst path", {kLawsStage},
                               [&runs, law, array, hw, level] {
                                 for (const ClosedLoopPath& p : runs.law_paths)
                                   if (p.law == law) return law_path_figure(array, hw, level, p);
                                 throw std::runtime_error("no closed-loop cell of law " + std::string(to_string(law)));
                               },
                               "figures/laws_worst_path_" + name + ".png", {{"law", name}, {"level", level}}));
  }
}

// report --agility: the agility envelope as heat maps, a panel per T, two to a row across two journal columns, and
// as a surface.
void add_agility_jobs(const FigureContext& c, std::vector<BatchJob>& jobs) {
  const ReportRequest& q = c.request;
  if (!q.agility) return;
  const ReportRuns& runs = c.runs;
  const CompositeLayout heat = composite_layout(overview_size(q), 2);
  const int cols = heat.cols;
  jobs.push_back(plot_job(
      c, "plot: agility envelope", {kAgilityStage},
      [&runs, cols](const std::string& path, const render::PlotPage& page) {
        const AgilityModel model(*runs.agility);
        render::plot_heatmaps(
            path, page, agility_envelope_panels(model.data(), agility_envelope(model, report_agility_times_s(model))),
            cols);
      },
      "figures/agility_envelope.png", {{"cols", cols}}, heat.panel));
  const int level = q.preset.mesh_level;
  jobs.push_back(surface_job(c, "figure: agility surface", {kAgilityStage},
                             [&runs, level] {
                               const AgilityModel model(*runs.agility);
                               return agility_surface_figure(model, report_agility_surface_time_s(model), level,
                                                             Colormap::by_name("viridis"));
                             },
                             "figures/agility_surface.png", {{"level", level}}));
}

}  // namespace

std::vector<BatchJob> figure_jobs(const FigureContext& c) {
  std::vector<BatchJob> jobs;
  add_array_jobs(c, jobs);
  // Smooth surfaces on the mesh level's icosphere, the approximate T computed there for the approximate map's request
  // once per angle for all of its figures.
  SurfaceSampling sampling = report_sampling(c.request);
  sampling.memo = std::make_shared<std::map<double, std::vector<double>>>();
  for (double angle : c.request.maps_scenario.map.angles_deg) add_angle_jobs(c, angle, sampling, jobs);
  add_overview_jobs(c, sampling, jobs);
  // The paper's figure numbers in the titles only when the figures draw the paper's Table 5 scenario.
  const PlotStyle control_style{true, is_paper_control_scenario(c.request.control_scenario)};
  jobs.push_back(fig9_job(c, control_style));
  add_comparison_jobs(c, jobs);
  add_laws_jobs(c, jobs);
  add_agility_jobs(c, jobs);
  add_fig10_jobs(c, control_style, jobs);
  return jobs;
}

}  // namespace cmgatlas::atlas
