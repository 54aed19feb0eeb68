#include <string>

#include "reports/report_model.h"

namespace cmgatlas::reports {
namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string latex_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '%' || c == '&' || c == '_' || c == '#' || c == '$') o += '\\';
    o += c;
  }
  return o;
}

constexpr const char* kStyle = R"(body{font-family:"DejaVu Sans",sans-serif;max-width:72rem;margin:2rem auto;padding:0 1rem;color:#1a1a1a;line-height:1.45}
h1{font-size:1.6rem}h2{font-size:1.25rem;border-bottom:1px solid #ccc;padding-bottom:.2rem;margin-top:2rem}
table{border-collapse:collapse;margin:.8rem 0;font-variant-numeric:tabular-nums}th,td{padding:.25rem .6rem;text-align:right}
th{border-bottom:2px solid #333}tr:last-child td{border-bottom:2px solid #333}td:first-child,th:first-child{text-align:left}
figure{display:inline-block;margin:.6rem;vertical-align:top;max-width:34rem}figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.9rem}.mv{width:100%;height:22rem;background:#f4f4f4}.note{font-size:.85rem;color:#555}.failures{color:#a00}code{font-size:.9rem})";

}  // namespace

std::string report_html(const ReportModel& m) {
  const std::string short_title = m.title.size() > 60 ? m.title.substr(0, m.title.find(':')) + " report" : m.title;
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + esc(short_title) +
                  "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<h1>" + esc(m.title) + "</h1>\n<nav><ul>\n";
  for (const ReportSection& s : m.sections) h += "<li><a href=\"#" + esc(s.id) + "\">" + esc(s.title) + "</a></li>\n";
  h += "<li><a href=\"#failures\">Failures</a></li>\n<li><a href=\"#metadata\">Run metadata</a></li>\n</ul></nav>\n";
  for (const ReportSection& s : m.sections) {
    h += "<section id=\"" + esc(s.id) + "\">\n<h2>" + esc(s.title) + "</h2>\n";
    for (const std::string& p : s.paragraphs) h += "<p>" + esc(p) + "</p>\n";
    for (const ReportTable& t : s.tables) {
      h += "<table id=\"tab-" + esc(t.id) + "\">\n<caption>" + esc(t.title) + "</caption>\n<thead><tr>";
      for (const std::string& c : t.header) h += "<th scope=\"col\">" + esc(c) + "</th>";
      h += "</tr></thead>\n<tbody>\n";
      for (const auto& row : t.rows) {
        h += "<tr>";
        for (const std::string& c : row) h += "<td>" + esc(c) + "</td>";
        h += "</tr>\n";
      }
      h += "</tbody>\n</table>\n<p class=\"note\">" + esc(t.note) + " Data: <a href=\"tables/" + esc(t.id) +
           ".csv\">CSV</a>, <a href=\"tables/" + esc(t.id) + ".tex\">LaTeX</a>.</p>\n";
    }
    for (const ReportFigure& f : s.figures) {
      h += "<figure id=\"" + esc(f.id) + "\">\n<img src=\"" + esc(f.image) + "\" alt=\"" + esc(f.title) + "\">\n";
      if (!f.interactive_glb_base64.empty() && !m.model_viewer_script.empty())
        h += "<model-viewer class=\"mv\" src=\"data:model/gltf-binary;base64," + f.interactive_glb_base64 + "\" alt=\"" +
             esc(f.title) + " (interactive)\" loading=\"eager\" camera-controls></model-viewer>\n";
      h += "<figcaption>" +
           esc(f.title) + (f.caption.empty() ? "" : ". " + esc(f.caption));
      for (const std::string& d : f.data_files) h += " <a href=\"" + esc(d) + "\">data</a>";
      for (const std::string& d : f.mesh_files) {
        const auto dot = d.rfind('.');
        h += " <a href=\"" + esc(d) + "\">" + esc(dot == std::string::npos ? d : d.substr(dot + 1)) + "</a>";
      }
      h += "</figcaption>\n</figure>\n";
    }
    h += "</section>\n";
  }
  h += "<section id=\"failures\">\n<h2>Failures</h2>\n";
  if (m.failures.empty()) h += "<p>No stage or solve failed.</p>\n";
  else {
    h += "<p class=\"failures\">" + std::to_string(m.failures.size()) + " failed:</p>\n<ul class=\"failures\">\n";
    for (const std::string& f : m.failures) h += "<li>" + esc(f) + "</li>\n";
    h += "</ul>\n";
  }
  h += "</section>\n<section id=\"metadata\">\n<h2>Run metadata</h2>\n<table>\n<tbody>\n";
  for (const auto& [k, v] : m.metadata) h += "<tr><td>" + esc(k) + "</td><td><code>" + esc(v) + "</code></td></tr>\n";
  h += "</tbody>\n</table>\n</section>\n";
  // Marks for headless checks: every image decoded, every interactive view loaded (listeners set before the viewer's
  // script runs, so no load event is missed).
  h += "<script>\n(function () {\n"
       "  var views = document.querySelectorAll('model-viewer'), loaded = 0;\n"
       "  document.body.setAttribute('data-views', String(views.length));\n"
       "  views.forEach(function (v) { v.addEventListener('load', function () { loaded += 1;\n"
       "    document.body.setAttribute('data-views-loaded', String(loaded)); }); });\n"
       "  window.addEventListener('load', function () {\n"
       "    var imgs = Array.prototype.slice.call(document.images);\n"
       "    document.body.setAttribute('data-images-ok', String(imgs.every(function (i) { return i.complete && i.naturalWidth > 0; })));\n"
       "  });\n"
       "})();\n</script>\n";
  if (!m.model_viewer_script.empty()) h += "<script src=\"" + esc(m.model_viewer_script) + "\"></script>\n";
  h += "</body>\n</html>\n";
  return h;
}

std::string table_csv(const ReportTable& t) {
  auto cell = [](const std::string& c) { return c.find_first_of(",\"") == std::string::npos ? c : "\"" + c + "\""; };
  std::string s;
  for (size_t i = 0; i < t.header.size(); ++i) s += (i ? "," : "") + cell(t.header[i]);
  s += "\n";
  for (const auto& row : t.rows) {
    for (size_t i = 0; i < row.size(); ++i) s += (i ? "," : "") + cell(row[i]);
    s += "\n";
  }
  return s;
}

std::string table_latex(const ReportTable& t) {
  std::string s = "% " + latex_escape(t.title) + "\n\\begin{tabular}{l" + std::string(t.header.size() - 1, 'r') + "}\n\\toprule\n";
  for (size_t i = 0; i < t.header.size(); ++i) s += (i ? " & " : "") + latex_escape(t.header[i]);
  s += " \\\\\n\\midrule\n";
  for (const auto& row : t.rows) {
    for (size_t i = 0; i < row.size(); ++i) s += (i ? " & " : "") + latex_escape(row[i]);
    s += " \\\\\n";
  }
  return s + "\\bottomrule\n\\end{tabular}\n";
}

}  // namespace cmgatlas::reports
