#include <algorithm>
#include <cctype>
#include <string>

#include "io/csv.h"
#include "reports/latex_text.h"
#include "reports/report_model.h"

namespace cmgatlas::reports {
namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

// A \label key: letters, digits and - : . only (other characters can be active or end the name).
std::string latex_label(const std::string& id) {
  std::string o;
  for (char c : id) o += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == ':' || c == '.' ? c : '-';
  return o;
}

std::string latex_row(const std::vector<std::string>& cells) {
  std::string s;
  for (size_t i = 0; i < cells.size(); ++i) s += (i ? " & " : "") + latex_text(cells[i]);
  return s + " \\\\\n";
}

constexpr const char* kStyle =
    R"(body{font-family:"DejaVu Sans",sans-serif;max-width:72rem;margin:2rem auto;padding:0 1rem;color:#1a1a1a;
line-height:1.45}
h1{font-size:1.6rem}
h2{font-size:1.25rem;border-bottom:1px solid #ccc;padding-bottom:.2rem;margin-top:2rem}
table{border-collapse:collapse;margin:.8rem 0;font-variant-numeric:tabular-nums}
th,td{padding:.25rem .6rem;text-align:right}
th{border-bottom:2px solid #333}
tr:last-child td{border-bottom:2px solid #333}
td:first-child,th:first-child{text-align:left}
figure{display:inline-block;margin:.6rem;vertical-align:top;max-width:34rem}
figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.9rem}
.mv{width:100%;height:22rem;background:#f4f4f4}
.note{font-size:.85rem;color:#555}
.failures{color:#a00}
code{font-size:.9rem})";

// A table drawn from JSON, for the scripts below.
constexpr const char* kTableScript = R"(<script>
window.cmgatlasTable = function (box, title, header, rows) {
  var el = document.createElement('table'), cap = el.createCaption(), head = el.createTHead().insertRow();
  cap.textContent = title;
  header.forEach(function (h) { var th = document.createElement('th'); th.textContent = h; head.appendChild(th); });
  var body = el.createTBody();
  rows.forEach(function (r) {
    var tr = body.insertRow();
    r.forEach(function (c) { tr.insertCell().textContent = c; });
  });
  box.appendChild(el);
};
</script>
)";

// Draws window.cmgatlasTimings (timings.js) as tables: Table 4 and the stages' wall times.
constexpr const char* kTimingsScript = R"(<script>
(function () {
  var t = window.cmgatlasTimings, box = document.getElementById('timings-tables');
  if (!t || !box) return;
  window.cmgatlasTable(box, t.table4.title, t.table4.header, t.table4.rows);
  window.cmgatlasTable(box, 'Stages (total ' + t.total_wall_time_s.toFixed(1) + ' s)',
        ['stage', 'status', 'cache', 'wall time [s]', 'computed in [s]'],
        t.stages.map(function (s) {
          return [s.stage, s.status, s.cache, s.wall_time_s === null ? '-' : s.wall_time_s.toFixed(2),
                  s.computed_wall_time_s === null ? '-' : s.computed_wall_time_s.toFixed(2)];
        }));
})();
</script>
)";

// Draws window.cmgatlasHistory (history.js): its sentences, trend figures and table of the last runs.
constexpr const char* kHistoryScript = R"(<script>
(function () {
  var h = window.cmgatlasHistory, box = document.getElementById('history-content');
  if (!h || !box) return;
  h.paragraphs.forEach(function (p) {
    var el = document.createElement('p'); el.textContent = p; box.appendChild(el);
  });
  h.figures.forEach(function (f) {
    var fig = document.createElement('figure'), img = document.createElement('img');
    var cap = document.createElement('figcaption');
    img.src = f.image; img.alt = f.title; cap.textContent = f.title;
    fig.appendChild(img); fig.appendChild(cap); box.appendChild(fig);
  });
  window.cmgatlasTable(box, h.table.title, h.table.header, h.table.rows);
})();
</script>
)";

}  // namespace

namespace {

std::string table_html(const ReportTable& t) {
  std::string h = "<table id=\"tab-" + esc(t.id) + "\">\n<caption>" + esc(t.title) + "</caption>\n<thead><tr>";
  for (const std::string& c : t.header) h += "<th scope=\"col\">" + esc(c) + "</th>";
  h += "</tr></thead>\n<tbody>\n";
  for (const auto& row : t.rows) {
    h += "<tr>";
    for (const std::string& c : row) h += "<td>" + esc(c) + "</td>";
    h += "</tr>\n";
  }
  return h + "</tbody>\n</table>\n<p class=\"note\">" + esc(t.note) + " Data: <a href=\"tables/" + esc(t.id) +
         ".csv\">CSV</a>, <a href=\"tables/" + esc(t.id) + ".tex\">LaTeX</a>.</p>\n";
}

std::string figure_html(const ReportFigure& f, const ReportModel& m) {
  std::string h = "<figure id=\"" + esc(f.id) + "\">\n";
  if (!f.image.empty()) h += "<img src=\"" + esc(f.image) + "\" alt=\"" + esc(f.title) + "\">\n";
  if (!f.interactive_glb_base64.empty() && !m.model_viewer_script.empty())
    h += "<model-viewer class=\"mv\" src=\"data:model/gltf-binary;base64," + f.interactive_glb_base64 + "\" alt=\"" +
         esc(f.title) + " (interactive)\" loading=\"eager\" camera-controls></model-viewer>\n";
  if (!f.interactive_choices.empty() && !m.model_viewer_script.empty()) {
    // A choice of models for one view; the page's script swaps the view's src.
    const std::string mv = "mv-" + f.id;
    h += "<p><label>Show <select class=\"mv-choice\" data-view=\"" + esc(mv) + "\">\n";
    for (const auto& [label, glb] : f.interactive_choices)
      h += "<option value=\"data:model/gltf-binary;base64," + glb + "\">" + esc(label) + "</option>\n";
    h += "</select></label></p>\n<model-viewer id=\"" + esc(mv) +
         "\" class=\"mv\" src=\"data:model/gltf-binary;base64," + f.interactive_choices.front().second + "\" alt=\"" +
         esc(f.title) + " (interactive)\" loading=\"eager\" camera-controls></model-viewer>\n";
  }
  h += "<figcaption>" + esc(f.title) + (f.caption.empty() ? "" : ". " + esc(f.caption));
  if (!f.links.empty()) {
    h += " Single figures:";
    for (size_t i = 0; i < f.links.size(); ++i)
      h += std::string(i ? "," : "") + " <a href=\"" + esc(f.links[i].second) + "\">" + esc(f.links[i].first) + "</a>";
    h += ".";
  }
  for (const std::string& d : f.data_files) h += " <a href=\"" + esc(d) + "\">data</a>";
  for (const std::string& d : f.mesh_files) {
    const auto dot = d.rfind('.');
    h += " <a href=\"" + esc(d) + "\">" + esc(dot == std::string::npos ? d : d.substr(dot + 1)) + "</a>";
  }
  return h + "</figcaption>\n</figure>\n";
}

std::string head_html(const ReportModel& m) {
  const std::string short_title = m.title.size() > 60 ? m.title.substr(0, m.title.find(':')) + " report" : m.title;
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + esc(short_title) +
                  "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<h1>" + esc(m.title) +
                  "</h1>\n<nav><ul>\n";
  for (const ReportSection& s : m.sections) h += "<li><a href=\"#" + esc(s.id) + "\">" + esc(s.title) + "</a></li>\n";
  h += "<li><a href=\"#failures\">Failures</a></li>\n";
  if (!m.history_note.empty()) h += "<li><a href=\"#history\">History</a></li>\n";
  if (!m.timings_script.empty()) h += "<li><a href=\"#timings\">Timings</a></li>\n";
  return h + "<li><a href=\"#metadata\">Run metadata</a></li>\n</ul></nav>\n";
}

std::string failures_timings_metadata_html(const ReportModel& m) {
  std::string h = "<section id=\"failures\">\n<h2>Failures</h2>\n";
  if (m.failures.empty()) {
    h += "<p>No stage or solve failed.</p>\n";
  } else {
    h += "<p class=\"failures\">" + std::to_string(m.failures.size()) + " failed:</p>\n<ul class=\"failures\">\n";
    for (const std::string& f : m.failures) h += "<li>" + esc(f) + "</li>\n";
    h += "</ul>\n";
  }
  h += "</section>\n";
  if (!m.history_note.empty()) {
    h += "<section id=\"history\">\n<h2>History</h2>\n<p class=\"note\">" + esc(m.history_note) + "</p>\n";
    if (!m.history_script.empty()) h += "<div id=\"history-content\"></div>\n";
    h += "</section>\n";
  }
  if (!m.timings_script.empty())
    h += "<section id=\"timings\">\n<h2>Timings</h2>\n<p class=\"note\">Wall times of this run, from <a href=\"" +
         esc(m.timings_script) + "\">" + esc(m.timings_script) +
         "</a>: they differ from run to run, and every other file of this folder is the same for the same inputs.</p>"
         "\n<div id=\"timings-tables\"></div>\n</section>\n";
  h += "<section id=\"metadata\">\n<h2>Run metadata</h2>\n<table>\n<tbody>\n";
  for (const auto& [k, v] : m.metadata) h += "<tr><td>" + esc(k) + "</td><td><code>" + esc(v) + "</code></td></tr>\n";
  return h + "</tbody>\n</table>\n</section>\n";
}

// Marks for headless checks: every image decoded, every interactive view loaded (listeners set before the viewer's
// script runs, so no load event is missed).
constexpr const char* kCheckScript = R"(<script>
(function () {
  var views = document.querySelectorAll('model-viewer'), loaded = 0;
  document.body.setAttribute('data-views', String(views.length));
  views.forEach(function (v) { v.addEventListener('load', function () { loaded += 1;
    document.body.setAttribute('data-views-loaded', String(loaded)); }); });
  document.querySelectorAll('select.mv-choice').forEach(function (s) { s.addEventListener('change', function () {
    document.getElementById(s.getAttribute('data-view')).setAttribute('src', s.value); }); });
  window.addEventListener('load', function () {
    var imgs = Array.prototype.slice.call(document.images);
    document.body.setAttribute('data-images-ok',
      String(imgs.every(function (i) { return i.complete && i.naturalWidth > 0; })));
  });
})();
</script>
)";

}  // namespace

std::string report_html(const ReportModel& m) {
  std::string h = head_html(m);
  for (const ReportSection& s : m.sections) {
    h += "<section id=\"" + esc(s.id) + "\">\n<h2>" + esc(s.title) + "</h2>\n";
    for (const std::string& p : s.paragraphs) h += "<p>" + esc(p) + "</p>\n";
    for (const ReportTable& t : s.tables) h += table_html(t);
    for (const ReportFigure& f : s.figures) h += figure_html(f, m);
    h += "</section>\n";
  }
  h += failures_timings_metadata_html(m) + kCheckScript;
  if (!m.timings_script.empty() || !m.history_script.empty()) h += kTableScript;
  if (!m.timings_script.empty()) h += "<script src=\"" + esc(m.timings_script) + "\"></script>\n" + kTimingsScript;
  if (!m.history_script.empty()) h += "<script src=\"" + esc(m.history_script) + "\"></script>\n" + kHistoryScript;
  if (!m.model_viewer_script.empty()) h += "<script src=\"" + esc(m.model_viewer_script) + "\"></script>\n";
  return h + "</body>\n</html>\n";
}

std::string table_csv(const ReportTable& t) {
  std::string s = io::csv_line(t.header);
  for (const auto& row : t.rows) s += io::csv_line(row);
  return s;
}

std::string table_latex(const ReportTable& t) {
  size_t columns = std::max<size_t>(t.header.size(), 1);
  for (const auto& row : t.rows) columns = std::max(columns, row.size());
  std::string s = "% Needs \\usepackage{booktabs}.\n\\begin{table}[htbp]\n\\centering\n";
  if (!t.title.empty()) {
    s += "\\caption{" + latex_text(t.title) + "}\n";
    if (!t.id.empty()) s += "\\label{tab:" + latex_label(t.id) + "}\n";
  }
  s += "\\begin{tabular}{l" + std::string(columns - 1, 'r') + "}\n\\toprule\n";
  if (!t.header.empty()) s += latex_row(t.header) + "\\midrule\n";
  for (const auto& row : t.rows) s += latex_row(row);
  s += "\\bottomrule\n\\end{tabular}\n";
  if (!t.note.empty()) s += "\n\\smallskip\n{\\footnotesize " + latex_text(t.note) + "\\par}\n";
  return s + "\\end{table}\n";
}

}  // namespace cmgatlas::reports
