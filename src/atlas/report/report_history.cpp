#include "atlas/report/report_history.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "atlas/common.h"
#include "render/plot2d.h"

namespace cmgatlas::atlas {
namespace {

namespace fs = std::filesystem;

// A trend figure's page: as wide as the other 2-D figures, lower (a row of runs), at screen resolution.
constexpr render::PlotPage kTrendPage{6.4, 3.4, 110.0};
// The table of the last runs: enough to see the last week or two of nightly runs.
constexpr size_t kTableRuns = 10;

// One line of a trend figure: the runs' values of a metric (or of several, added).
struct TrendLine {
  std::string label;
  std::vector<std::string> metrics;
};

struct TrendFigure {
  std::string file, title, y_label;
  std::vector<TrendLine> lines;
  bool wall_time = false;  ///< the runs' total wall time instead of metrics
};

// The angles the metrics name ("...mean_T_s.45deg" -> "45"), in numeric order.
std::vector<std::string> angles_of(const std::vector<MetricTrend>& trends, const std::string& prefix) {
  std::vector<std::pair<double, std::string>> found;
  for (const MetricTrend& t : trends)
    if (t.name.rfind(prefix, 0) == 0 && t.name.size() > prefix.size() + 3 && t.name.ends_with("deg")) {
      const std::string a = t.name.substr(prefix.size(), t.name.size() - prefix.size() - 3);
      found.push_back({std::atof(a.c_str()), a});
    }
  std::sort(found.begin(), found.end());
  std::vector<std::string> out;
  for (const auto& [v, a] : found) out.push_back(a);
  return out;
}

std::vector<TrendFigure> trend_figures(const std::vector<MetricTrend>& trends) {
  auto per_angle = [&](const std::string& prefix, const std::string& file, const std::string& title,
                       const std::string& y_label) {
    TrendFigure f{file, title, y_label, {}, false};
    for (const std::string& a : angles_of(trends, prefix)) f.lines.push_back({a + " deg", {prefix + a + "deg"}});
    return f;
  };
  std::vector<TrendFigure> figs = {
      per_angle("table3.approx.mean_T_s.", "history/trend_approx_mean.png", "Table 3: approximate mean T", "T [s]"),
      per_angle("table3.free.ratio_mean.", "history/trend_ratio_free.png", "Table 3: free/free ratio mean",
                "optimal / approximate"),
      per_angle("table3.initial.ratio_mean.", "history/trend_ratio_initial.png", "Table 3: free/initial ratio mean",
                "optimal / approximate"),
      per_angle("table4.free.optimal_s.", "history/trend_optimal_time.png",
                "Optimal time per solve (free/free; runs that computed it)", "wall time [s]")};
  TrendFigure failures{"history/trend_failures.png", "Failures", "count", {}, false};
  failures.lines.push_back({"report failures", {"report.failures"}});
  for (const char* label : {"free", "initial"}) {
    TrendLine l{std::string("failed solves (") + label + ")", {}};
    for (const MetricTrend& t : trends)
      if (t.name.rfind(std::string("table3.") + label + ".failed.", 0) == 0) l.metrics.push_back(t.name);
    if (!l.metrics.empty()) failures.lines.push_back(l);
  }
  figs.push_back(failures);
  figs.push_back({"history/trend_wall_time.png", "Total wall time", "wall time [s]", {}, true});
  return figs;
}

const MetricTrend* trend_named(const std::vector<MetricTrend>& trends, const std::string& name) {
  for (const MetricTrend& t : trends)
    if (t.name == name) return &t;
  return nullptr;
}

// The figure's series: one per line (runs where every metric of the line is present), and a dashed vertical mark
// at the first run where one of its metrics moved beyond its tolerance, labelled with that run's commit.
std::vector<render::PlotSeries> figure_series(const TrendFigure& f, const std::vector<HistoryRun>& runs,
                                              const std::vector<MetricTrend>& trends) {
  std::vector<render::PlotSeries> out;
  std::optional<size_t> mark;
  double lo = INFINITY, hi = -INFINITY;
  auto add_point = [&](render::PlotSeries& s, size_t i, double v) {
    s.x.push_back(static_cast<double>(runs[i].id)), s.y.push_back(v);
    lo = std::min(lo, v), hi = std::max(hi, v);
  };
  if (f.wall_time) {
    render::PlotSeries s{"total", {}, {}, false, true};
    for (size_t i = 0; i < runs.size(); ++i) add_point(s, i, runs[i].total_wall_time_s);
    out.push_back(s);
  }
  for (const TrendLine& line : f.lines) {
    render::PlotSeries s{line.label, {}, {}, false, true};
    for (size_t i = 0; i < runs.size(); ++i) {
      double sum = 0.0;
      bool all = true;
      for (const std::string& m : line.metrics) {
        const MetricTrend* t = trend_named(trends, m);
        if (!t || !t->values[i]) {
          all = false;
          break;
        }
        sum += *t->values[i];
      }
      if (all) add_point(s, i, sum);
    }
    for (const std::string& m : line.metrics)
      if (const MetricTrend* t = trend_named(trends, m); t && t->first_move && (!mark || *t->first_move < *mark))
        mark = t->first_move;
    if (!s.x.empty()) out.push_back(s);
  }
  if (mark && std::isfinite(lo)) {
    const double x = static_cast<double>(runs[*mark].id);
    out.push_back(
        {"moved: run " + std::to_string(runs[*mark].id) + ", " + runs[*mark].commit, {x, x}, {lo, hi}, true, false});
  }
  return out;
}

std::string stage_name(const TrendFigure& f) { return "plot: history " + fs::path(f.file).stem().string(); }

}  // namespace

std::vector<std::string> history_stage_names(size_t runs) {
  std::vector<std::string> out;
  if (runs < kTrendMinRuns) return out;
  for (const TrendFigure& f : trend_figures({})) out.push_back(stage_name(f));
  return out;
}

std::vector<std::string> history_sentences(const std::vector<HistoryRun>& runs,
                                           const std::vector<MetricTrend>& trends) {
  std::vector<std::string> out;
  for (const MetricTrend& t : trends) {
    if (!t.first_move) continue;
    const size_t i = *t.first_move;
    std::optional<double> before;
    for (size_t k = 0; k < i; ++k)
      if (t.values[k]) before = t.values[k];
    const Metric& m = runs[i].metrics.at(t.name);
    out.push_back(t.name + " first moved beyond its tolerance (" + shortest(m.tolerance) +
                  (m.relative ? " relative" : "") + ") in run " + std::to_string(runs[i].id) + ", commit " +
                  runs[i].commit + " (" + utc_date_text(runs[i].date) + " UTC): " + (before ? shortest(*before) : "-") +
                  " -> " + shortest(m.value) + ".");
  }
  if (out.empty())
    out.push_back("No metric moved beyond its tolerance from one run to the next over these " +
                  std::to_string(runs.size()) + " runs.");
  return out;
}

namespace {

// The trend figures of `runs` (at least kTrendMinRuns) into `v`: their jobs, and their entries for history.js.
nlohmann::json add_trend_figures(const std::vector<HistoryRun>& runs, const std::vector<MetricTrend>& trends,
                                 const fs::path& dir, HistoryView& v) {
  nlohmann::json figures = nlohmann::json::array();
  fs::create_directories(dir / "history");
  for (const TrendFigure& f : trend_figures(trends)) {
    const std::vector<render::PlotSeries> series = figure_series(f, runs, trends);
    if (series.empty()) continue;
    figures.push_back({{"image", f.file}, {"title", f.title}});
    const std::string path = (dir / f.file).string();
    v.figures.push_back({stage_name(f),
                         {},
                         [path, f, series] {
                           render::plot_lines(path, kTrendPage, f.title, "run", f.y_label, series,
                                              render::XAxis::kWhole);
                           return std::string();
                         },
                         {f.file},
                         nullptr});
  }
  return figures;
}

}  // namespace

HistoryView history_view(const std::vector<HistoryRun>& runs, const fs::path& dir) {
  const std::vector<MetricTrend> trends = metric_trends(runs);
  HistoryView v;
  nlohmann::json paragraphs = nlohmann::json::array(), figures = nlohmann::json::array();
  if (runs.size() < kTrendMinRuns) {
    paragraphs.push_back("This is the first recorded run of preset " + runs.back().preset +
                         " and this scenario in the history database (run " + std::to_string(runs.back().id) +
                         "); trends appear from the second run.");
  } else {
    paragraphs.push_back("The last " + std::to_string(runs.size()) +
                         " runs of this preset and scenario, from the history database; this run is run " +
                         std::to_string(runs.back().id) + ".");
    for (const std::string& s : history_sentences(runs, trends)) paragraphs.push_back(s);
    figures = add_trend_figures(runs, trends, dir, v);
  }
  nlohmann::json rows = nlohmann::json::array();
  for (size_t k = runs.size(); k-- > 0 && rows.size() < kTableRuns;) {
    const HistoryRun& r = runs[k];
    rows.push_back({std::to_string(r.id), utc_date_text(r.date), r.commit, fixed_text(r.total_wall_time_s, 1),
                    std::to_string(r.cache_hits) + "/" + std::to_string(r.stages.size()),
                    std::to_string(r.failed_stages), std::to_string(r.failures), std::to_string(r.regressions)});
  }
  v.document = {
      {"paragraphs", paragraphs},
      {"figures", figures},
      {"table",
       {{"title", "The last runs, newest first"},
        {"header",
         {"run", "date [UTC]", "commit", "wall time [s]", "cached stages", "failed stages", "failures", "regressions"}},
        {"rows", rows}}}};
  return v;
}

std::string history_js(const nlohmann::json& document) {
  return "window.cmgatlasHistory = " + document.dump(1) + ";\n";
}

}  // namespace cmgatlas::atlas
