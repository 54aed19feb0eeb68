#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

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

// The model's ASCII symbols (issue 31, item 3) and how each writer sets them: HTML content italic with sub- and
// superscripts as the figures set them, LaTeX in math mode, plain Unicode text where no markup can go (attributes,
// <option> labels). Each is a symbol only as a whole word: hw, not hw_Nms; theta0, not theta0_deg. The CSV keeps the
// ASCII (its headers are column names other programs read).
struct Symbol {
  const char *ascii, *html, *latex, *plain;
};
constexpr Symbol kSymbols[] = {{"T_opt / T_approx", "<i>T</i><sub>opt</sub> / <i>T</i><sub>approx</sub>",
                                "$T_\\mathrm{opt} / T_\\mathrm{approx}$", "T_opt / T_approx"},
                               {"T_opt", "<i>T</i><sub>opt</sub>", "$T_\\mathrm{opt}$", "T_opt"},
                               {"T_approx", "<i>T</i><sub>approx</sub>", "$T_\\mathrm{approx}$", "T_approx"},
                               {"phi_f", "<i>\u03c6</i><sub>f</sub>", "$\\varphi_f$", "\u03c6_f"},
                               {"theta0", "<i>\u03b8</i><sub>0</sub>", "$\\theta_0$", "\u03b8_0"},
                               {"det(AAT)", "det(<i>AA</i><sup>T</sup>)", "$\\det(AA^\\mathrm{T})$", "det(AA\u1d40)"},
                               {"J_r", "<i>J</i><sub>r</sub>", "$J_r$", "J_r"},
                               {"hw", "<i>h</i><sub>w</sub>", "$h_w$", "h_w"},
                               {"m^2", "m<sup>2</sup>", "m$^2$", "m\u00b2"},
                               {"s^2", "s<sup>2</sup>", "s$^2$", "s\u00b2"}};

bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// `s` with each symbol of kSymbols as `form` gives it and the text between through `text`.
template <class Text>
std::string with_symbols(const std::string& s, const char* Symbol::*form, Text text) {
  std::string o, run;
  for (size_t i = 0; i < s.size();) {
    const Symbol* found = nullptr;
    for (const Symbol& sym : kSymbols) {
      const std::string_view a = sym.ascii;
      const size_t end = i + a.size();
      if (s.compare(i, a.size(), a) != 0 || (i > 0 && is_word_char(s[i - 1])) ||
          (end < s.size() && is_word_char(s[end])))
        continue;
      found = &sym;
      break;
    }
    if (!found) {
      run += s[i++];
      continue;
    }
    o += text(run) + found->*form;
    run.clear();
    i += std::string_view(found->ascii).size();
  }
  return o + text(run);
}

// Text of the model as HTML content: escaped, its symbols typeset.
std::string typeset(const std::string& s) { return with_symbols(s, &Symbol::html, esc); }
// Text of the model as an attribute value or an <option> label: escaped, its symbols in plain Unicode.
std::string plain(const std::string& s) { return with_symbols(s, &Symbol::plain, esc); }
// Text of the model in a LaTeX table: escaped (latex_text), its symbols in math mode.
std::string latex_typeset(const std::string& s) { return with_symbols(s, &Symbol::latex, latex_text); }

// The symbols for the page's scripts (tables drawn from timings.js and history.js): cmgatlasTypeset(text) sets
// them as typeset() does.
std::string typeset_script() {
  std::string map, words;
  for (const Symbol& sym : kSymbols) {
    // As JS strings in double quotes: no form holds a quote or a backslash.
    map += std::string(map.empty() ? "" : ",") + "\"" + sym.ascii + "\":\"" + sym.html + "\"";
    std::string w;
    for (const char* c = sym.ascii; *c; ++c) w += std::string(std::strchr("\\^$.|?*+()[]{}/", *c) ? "\\" : "") + *c;
    words += (words.empty() ? "" : "|") + w;
  }
  return "<script>\n(function () {\n  var sym = {" + map + "};\n  var re = /(^|[^A-Za-z0-9_])(" + words +
         ")(?![A-Za-z0-9_])/g;\n  window.cmgatlasTypeset = function (s) {\n"
         "    var e = String(s).replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');\n"
         "    return e.replace(re, function (m, pre, w) { return pre + sym[w]; });\n  };\n})();\n</script>\n";
}

// A \label key: letters, digits and - : . only (other characters can be active or end the name).
std::string latex_label(const std::string& id) {
  std::string o;
  for (char c : id) o += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == ':' || c == '.' ? c : '-';
  return o;
}

std::string latex_row(const std::vector<std::string>& cells) {
  std::string s;
  for (size_t i = 0; i < cells.size(); ++i) s += (i ? " & " : "") + latex_typeset(cells[i]);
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
.wide{max-width:100%;overflow-x:auto}
table.compact{font-size:.82rem;line-height:1.3}
table.compact th,table.compact td{white-space:nowrap;padding:.15rem .45rem;text-align:left}
table.compact .num{text-align:right}
table.compact td:first-child{max-width:20rem;overflow:hidden;text-overflow:ellipsis}
figure{display:inline-block;margin:.6rem;vertical-align:top;max-width:34rem}
figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.9rem}
.mv{width:100%;height:22rem;background:#f4f4f4}
.note{font-size:.85rem;color:#555}
.failures{color:#a00}
code{font-size:.9rem}
pre{margin:0;font-size:.8rem;line-height:1.3;text-align:left}
#metadata td{vertical-align:top;text-align:left}
@page{margin:16mm 14mm}
@media print{
body{max-width:none;margin:0;padding:0;font-size:10pt;color:#000}
nav,model-viewer,.mv,.mv-choice,figure.interactive{display:none}
section+section{break-before:page}
h2{margin-top:0;break-after:avoid}
table{break-inside:auto}
tr,figure,pre{break-inside:avoid}
thead{display:table-header-group}
caption,p.note{break-after:avoid}
figure{max-width:48%;margin:.3rem}
figure img{border:none}
.wide{overflow:visible}
table.compact{font-size:8pt}
table.compact th,table.compact td{white-space:normal}
table.compact td:first-child{max-width:none}
a{color:inherit;text-decoration:none}
.note{color:#333}
pre{white-space:pre-wrap}
})";

// A table drawn from JSON, for the scripts below.
constexpr const char* kTableScript = R"(<script>
window.cmgatlasTable = function (box, title, header, rows, compact) {
  var el = document.createElement('table'), cap = el.createCaption(), head = el.createTHead().insertRow();
  cap.innerHTML = window.cmgatlasTypeset(title);
  if (compact) el.className = 'compact';
  // A compact table aligns its text left and its columns of numbers right.
  var num = header.map(function (h, i) {
    return compact && rows.every(function (r) { return /^(-|-?[0-9.]+)$/.test(r[i]); });
  });
  header.forEach(function (h, i) {
    var th = document.createElement('th');
    th.innerHTML = window.cmgatlasTypeset(h);
    if (num[i]) th.className = 'num';
    head.appendChild(th);
  });
  var body = el.createTBody();
  rows.forEach(function (r) {
    var tr = body.insertRow();
    r.forEach(function (c, i) {
      var td = tr.insertCell();
      td.innerHTML = window.cmgatlasTypeset(c);
      if (compact && i === 0) td.title = c;
      if (num[i]) td.className = 'num';
    });
  });
  if (!compact) { box.appendChild(el); return; }
  var wide = document.createElement('div'); wide.className = 'wide'; wide.appendChild(el); box.appendChild(wide);
};
</script>
)";

// Draws window.cmgatlasTimings (timings.js) as tables: Table 4 and the stages' wall times.
constexpr const char* kTimingsScript = R"(<script>
(function () {
  var t = window.cmgatlasTimings, box = document.getElementById('timings-tables');
  if (!t || !box) return;
  window.cmgatlasTable(box, t.table4.title, t.table4.header, t.table4.rows);
  if (t.table4.note) {
    var note = document.createElement('p');
    note.className = 'note';
    note.innerHTML = window.cmgatlasTypeset(t.table4.note);
    box.appendChild(note);
  }
  window.cmgatlasTable(box, 'Stages (total ' + t.total_wall_time_s.toFixed(1) + ' s)',
        ['stage', 'status', 'cache', 'wall time [s]', 'computed in [s]'],
        t.stages.map(function (s) {
          return [s.stage, s.status, s.cache, s.wall_time_s === null ? '-' : s.wall_time_s.toFixed(2),
                  s.computed_wall_time_s === null ? '-' : s.computed_wall_time_s.toFixed(2)];
        }), true);
})();
</script>
)";

// Draws window.cmgatlasHistory (history.js): its sentences, trend figures and table of the last runs.
constexpr const char* kHistoryScript = R"(<script>
(function () {
  var h = window.cmgatlasHistory, box = document.getElementById('history-content');
  if (!h || !box) return;
  h.paragraphs.forEach(function (p) {
    var el = document.createElement('p');
    el.innerHTML = window.cmgatlasTypeset(p);
    box.appendChild(el);
  });
  h.figures.forEach(function (f) {
    var fig = document.createElement('figure'), img = document.createElement('img');
    var cap = document.createElement('figcaption');
    img.src = f.image; img.alt = f.title;
    cap.innerHTML = window.cmgatlasTypeset(f.title);
    fig.appendChild(img); fig.appendChild(cap); box.appendChild(fig);
  });
  window.cmgatlasTable(box, h.table.title, h.table.header, h.table.rows);
})();
</script>
)";

}  // namespace

namespace {

// A cell that reads as a number (or "-", none): right-aligned in a compact table.
bool is_number_cell(const std::string& c) {
  if (c == "-") return true;
  char* end = nullptr;
  std::strtod(c.c_str(), &end);
  return !c.empty() && end == c.c_str() + c.size();
}

std::string table_html(const ReportTable& t) {
  // A compact table aligns its text left and its columns of numbers right.
  std::vector<bool> num(t.header.size(), t.compact);
  for (const auto& row : t.rows)
    for (size_t i = 0; i < row.size() && i < num.size(); ++i) num[i] = num[i] && is_number_cell(row[i]);
  auto cls = [&](size_t i) { return i < num.size() && num[i] ? std::string(" class=\"num\"") : std::string(); };
  std::string h = std::string(t.compact ? "<div class=\"wide\">\n" : "") + "<table id=\"tab-" + esc(t.id) + "\"" +
                  (t.compact ? " class=\"compact\"" : "") + ">\n<caption>" + typeset(t.title) +
                  "</caption>\n<thead><tr>";
  for (size_t i = 0; i < t.header.size(); ++i) h += "<th scope=\"col\"" + cls(i) + ">" + typeset(t.header[i]) + "</th>";
  h += "</tr></thead>\n<tbody>\n";
  for (const auto& row : t.rows) {
    h += "<tr>";
    for (size_t i = 0; i < row.size(); ++i)
      h += "<td" + cls(i) + (t.compact && i == 0 ? " title=\"" + plain(row[i]) + "\"" : std::string()) + ">" +
           typeset(row[i]) + "</td>";
    h += "</tr>\n";
  }
  return h + "</tbody>\n</table>\n" + (t.compact ? "</div>\n" : "") + "<p class=\"note\">" + typeset(t.note) +
         " Data: <a href=\"tables/" + esc(t.id) + ".csv\">CSV</a>, <a href=\"tables/" + esc(t.id) +
         ".tex\">LaTeX</a>.</p>\n";
}

// Links to `files`, each named by its path without the folder all of them share ("data/modify/a.csv" and
// "data/modify/b.csv" read "a.csv" and "b.csv"): distinct files, distinct names. A file listed twice is linked once.
std::string file_links(const std::string& what, std::vector<std::string> files) {
  std::vector<std::string> seen;
  for (const std::string& f : files)
    if (std::find(seen.begin(), seen.end(), f) == seen.end()) seen.push_back(f);
  if (seen.empty()) return "";
  size_t common = seen[0].size();
  for (const std::string& f : seen) {
    size_t k = 0;
    while (k < common && k < f.size() && f[k] == seen[0][k]) ++k;
    common = k;
  }
  const size_t slash = common == 0 ? std::string::npos : seen[0].rfind('/', common - 1);
  const size_t cut = slash == std::string::npos ? 0 : slash + 1;
  std::string h = " " + what + ":";
  for (size_t i = 0; i < seen.size(); ++i)
    h += std::string(i ? "," : "") + " <a href=\"" + esc(seen[i]) + "\">" + esc(seen[i].substr(cut)) + "</a>";
  return h + ".";
}

std::string figure_html(const ReportFigure& f, const ReportModel& m) {
  // A figure that is only an interactive view has nothing to print.
  const bool interactive_only =
      f.image.empty() && (!f.interactive_glb_base64.empty() || !f.interactive_choices.empty());
  std::string h = "<figure id=\"" + esc(f.id) + "\"" + (interactive_only ? " class=\"interactive\"" : "") + ">\n";
  if (!f.image.empty()) h += "<img src=\"" + esc(f.image) + "\" alt=\"" + plain(f.title) + "\">\n";
  if (!f.interactive_glb_base64.empty() && !m.model_viewer_script.empty())
    h += "<model-viewer class=\"mv\" src=\"data:model/gltf-binary;base64," + f.interactive_glb_base64 + "\" alt=\"" +
         plain(f.title) + " (interactive)\" loading=\"eager\" camera-controls></model-viewer>\n";
  if (!f.interactive_choices.empty() && !m.model_viewer_script.empty()) {
    // A choice of models for one view; the page's script swaps the view's src.
    const std::string mv = "mv-" + f.id;
    h += "<p class=\"mv-choice\"><label>Show <select class=\"mv-choice\" data-view=\"" + esc(mv) + "\">\n";
    for (const auto& [label, glb] : f.interactive_choices)
      h += "<option value=\"data:model/gltf-binary;base64," + glb + "\">" + plain(label) + "</option>\n";
    h += "</select></label></p>\n<model-viewer id=\"" + esc(mv) +
         "\" class=\"mv\" src=\"data:model/gltf-binary;base64," + f.interactive_choices.front().second + "\" alt=\"" +
         plain(f.title) + " (interactive)\" loading=\"eager\" camera-controls></model-viewer>\n";
  }
  // Title and caption as sentences, then the links.
  std::string text = f.title + (f.caption.empty() ? "" : ". " + f.caption);
  if (!text.empty() && text.back() != '.') text += '.';
  h += "<figcaption>" + typeset(text);
  if (!f.links.empty()) {
    h += " Single figures:";
    for (size_t i = 0; i < f.links.size(); ++i)
      h += std::string(i ? "," : "") + " <a href=\"" + esc(f.links[i].second) + "\">" + esc(f.links[i].first) + "</a>";
    h += ".";
  }
  h += file_links("Vector", f.vector_files) + file_links("Data", f.data_files) + file_links("Meshes", f.mesh_files);
  return h + "</figcaption>\n</figure>\n";
}

std::string head_html(const ReportModel& m) {
  const std::string short_title = m.title.size() > 60 ? m.title.substr(0, m.title.find(':')) + " report" : m.title;
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + esc(short_title) +
                  "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<h1>" + esc(m.title) +
                  "</h1>\n<nav><ul>\n";
  for (const ReportSection& s : m.sections)
    h += "<li><a href=\"#" + esc(s.id) + "\">" + typeset(s.title) + "</a></li>\n";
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
  for (const auto& [k, v] : m.metadata) {
    const bool lines = v.find('\n') != std::string::npos;  // a resolved TOML file: as it reads in the file
    h += "<tr><td>" + esc(k) + "</td><td>" + (lines ? "<pre><code>" : "<code>") + esc(v) +
         (lines ? "</code></pre>" : "</code>") + "</td></tr>\n";
  }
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
    h += "<section id=\"" + esc(s.id) + "\">\n<h2>" + typeset(s.title) + "</h2>\n";
    for (const std::string& p : s.paragraphs) h += "<p>" + typeset(p) + "</p>\n";
    for (const ReportTable& t : s.tables) h += table_html(t);
    for (const ReportFigure& f : s.figures) h += figure_html(f, m);
    h += "</section>\n";
  }
  h += failures_timings_metadata_html(m) + kCheckScript;
  if (!m.timings_script.empty() || !m.history_script.empty()) h += typeset_script() + kTableScript;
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
    s += "\\caption{" + latex_typeset(t.title) + "}\n";
    if (!t.id.empty()) s += "\\label{tab:" + latex_label(t.id) + "}\n";
  }
  s += "\\begin{tabular}{l" + std::string(columns - 1, 'r') + "}\n\\toprule\n";
  if (!t.header.empty()) s += latex_row(t.header) + "\\midrule\n";
  for (const auto& row : t.rows) s += latex_row(row);
  s += "\\bottomrule\n\\end{tabular}\n";
  if (!t.note.empty()) s += "\n\\smallskip\n{\\footnotesize " + latex_typeset(t.note) + "\\par}\n";
  return s + "\\end{table}\n";
}

}  // namespace cmgatlas::reports
