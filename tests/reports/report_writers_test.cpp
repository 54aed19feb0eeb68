#include <doctest/doctest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "reports/report_model.h"
#include "test_support.h"

using namespace cmgatlas;
using reports::ReportTable;

namespace {

// Every character LaTeX treats specially in text, the ones OT1 prints as other glyphs, and those that change the
// meaning of a following \\ or booktabs rule.
const std::vector<std::string> kSpecials = {"\\", "{", "}", "$", "&", "#", "^", "_",  "%",
                                            "~",  "<", ">", "|", "[", "]", "*", "\"", "'"};

std::string fresh_dir(const std::string& name) {
  const std::string d = std::string(CMGATLAS_TEST_TMP) + "/reports/" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The exit status of a shell command, or -1 when it did not exit normally.
int run_shell(const std::string& cmd) {
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

struct Compiled {
  int status = -1;
  bool has_pdf = false;
  std::string log;
};

// Compiles `table_tex` alone in DIR inside the smallest document table_latex asks for (article + booktabs).
Compiled compile_alone(const std::string& table_tex, const std::string& dir) {
  std::ofstream(dir + "/table.tex") << table_tex;
  std::ofstream(dir + "/doc.tex") << "\\documentclass{article}\n\\usepackage{booktabs}\n\\begin{document}\n"
                                     "\\input{table}\n\\end{document}\n";
  Compiled c;
  c.status = run_shell("cd " + dir +
                       " && pdflatex -interaction=nonstopmode -halt-on-error doc.tex </dev/null >/dev/null 2>&1");
  c.has_pdf = std::filesystem::exists(dir + "/doc.pdf") && std::filesystem::file_size(dir + "/doc.pdf") > 0;
  c.log = test::read_text(dir + "/doc.log");
  return c;
}

void check_compiles(const ReportTable& t, const std::string& name) {
  const std::string dir = fresh_dir("latex_" + name);
  const std::string tex = reports::table_latex(t);
  const Compiled c = compile_alone(tex, dir);
  INFO("table ", name, ":\n", tex, "\npdflatex log:\n", c.log);
  REQUIRE_MESSAGE(contains(c.log, "This is pdfTeX"),
                  "pdflatex did not run; scripts/setup.sh installs texlive-latex-base texlive-latex-recommended");
  CHECK(c.status == 0);
  CHECK(c.has_pdf);
  CHECK_FALSE(contains(c.log, "\n! "));
}

ReportTable specials_table() {
  std::string all;
  for (const std::string& s : kSpecials) all += s;
  ReportTable t{
      "specials", "Every special: " + all, "Note with every special: " + all, {"char", "alone", "in text"}, {}};
  for (const std::string& s : kSpecials) t.rows.push_back({s, s, "a" + s + "b" + s + s});
  t.rows.push_back({all, all + all, "x " + all + " y"});
  return t;
}

}  // namespace

TEST_CASE("LaTeX tables whose cells, caption and note hold every special character compile with pdflatex") {
  check_compiles(specials_table(), "specials");

  const ReportTable units{"units",
                          "Table 3: approximate and optimal maneuver time, ours | paper",
                          "Final error <= 0.01 deg, bound violation <= 1e-6; 50% & more > 1.",
                          {"J [kg m^2]", "accel max [rad/s^2]", "50% & more", "a_b", "h~[N m s]"},
                          {{"[1]", "*2", "3 \\\\ 4", "x_{1}^{2}", "~"},
                           {"*", "[", "]", "{unbalanced", "}"},
                           {"two\nlines", "a\n\nparagraph", "tab\there", "\\end{tabular}", "$x$"}}};
  check_compiles(units, "units");

  // No header, ragged rows, an id with characters a label cannot hold; then no title and no note.
  ReportTable ragged{"id with_sp%ce#1", "t", "", {}, {{"a"}, {"[b]", "c", "d"}, {}, {"e", "f"}}};
  check_compiles(ragged, "ragged");
  ragged.title = "";
  check_compiles(ragged, "untitled");
}

TEST_CASE("LaTeX tables of non-ASCII text compile with pdflatex: a check mark in a path, accents, Greek, symbols") {
  // UTF-8: ✓ (U+2713) in a --baseline path (issue 30), é, ö, ß, Å, φ,
  // Ω, °, ±, ×, –, —, “”, ≤, an emoji, which LaTeX
  // has no command for, and two bytes that are not UTF-8 (a lone continuation byte, a cut-short sequence).
  const std::string path = "/tmp/base\xE2\x9C\x93line/old";
  const std::string text =
      "caf\xC3\xA9 K\xC3\xB6ln Stra\xC3\x9F"
      "e \xC3\x85 \xCF\x86\xE2\x82\x90 \xCE\xA9 30\xC2\xB0 "
      "\xC2\xB1 2\xC3\x97"
      "3 a\xE2\x80\x93"
      "b\xE2\x80\x94"
      "c \xE2\x80\x9Cq\xE2\x80\x9D "
      "\xE2\x89\xA4 \xF0\x9F\x98\x80 bad\x80 cut\xE2\x9C";
  const ReportTable t{"baseline",
                      "Baseline " + path,
                      "Compared with " + path + "; " + text,
                      {"metric", "now", "baseline"},
                      {{path, text, "\xE2\x9C\x93"}, {"\xCF\x86", "\xC2\xB0", "x"}}};
  const std::string tex = reports::table_latex(t);
  CHECK(std::all_of(tex.begin(), tex.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; }));
  CHECK(contains(tex, "/tmp/base\\ensuremath{\\surd}line/old"));
  CHECK(contains(tex, "caf\\'{e} K\\\"{o}ln Stra\\ss{}e \\AA{} \\ensuremath{\\phi}{[}U+2090{]}"));
  CHECK(contains(tex, "30\\ensuremath{^\\circ} \\ensuremath{\\pm} 2\\ensuremath{\\times}3 a--b---c ``q''"));
  CHECK(contains(tex, "\\ensuremath{\\leq} {[}U+1F600{]} bad? cut??"));
  check_compiles(t, "non_ascii");
}

TEST_CASE("LaTeX escaping: text commands for the specials, braced brackets, one line per row") {
  const std::string tex = reports::table_latex(
      {"units", "Ours | paper", "<= 0.01 deg", {"J [kg m^2]", "50% & more", "a_b"}, {{"two\nlines", "$", "\\"}}});
  CHECK(contains(tex, "J {[}kg m$^2${]} & 50\\% \\& more & a\\_b \\\\\n"));
  CHECK(contains(tex, "two lines & \\$ & \\textbackslash{} \\\\\n"));
  CHECK(contains(tex, "\\caption{Ours \\textbar{} paper}"));
  CHECK(contains(tex, "\\textless{}= 0.01 deg"));
  CHECK(contains(tex, "\\label{tab:units}"));
  CHECK(contains(tex, "\\begin{tabular}{lrr}\n\\toprule\n"));
  CHECK(contains(tex, "\\midrule\n"));
  CHECK(contains(tex, "\\bottomrule\n\\end{tabular}\n"));
  CHECK(contains(reports::table_latex({"a b_c%", "t", "", {"x"}, {}}), "\\label{tab:a-b-c-}"));
  // More cells in a row than in the header: the column spec covers the widest row.
  CHECK(contains(reports::table_latex({"w", "", "", {"x"}, {{"1", "2", "3"}}}), "\\begin{tabular}{lrr}"));
}

TEST_CASE("compile_tex.sh compiles every tables/*.tex and names the first that fails") {
  const std::string script = std::string(CMGATLAS_SOURCE_DIR) + "/tests/reports/compile_tex.sh";
  const std::string dir = fresh_dir("compile_tex");
  const std::string err = dir + "/stderr.txt", out = dir + "/stdout.txt";
  auto run_script = [&] { return run_shell("bash " + script + " " + dir + " >" + out + " 2>" + err); };

  CHECK(run_script() == 1);  // no tables
  CHECK(contains(test::read_text(err), "no " + dir + "/tables/*.tex"));

  std::filesystem::create_directories(dir + "/tables");
  std::ofstream(dir + "/tables/b_good.tex") << reports::table_latex(specials_table());
  std::ofstream(dir + "/tables/a_bad.tex") << "\\begin{tabular}{l}\nkg m^2 \\\\\n\\end{tabular}\n";
  std::ofstream(dir + "/tables/c_bad.tex") << "\\begin{tabular}{ll}\na_b & c \\\\\n\\end{tabular}\n";
  CHECK(run_script() == 1);
  const std::string failed = test::read_text(err);
  INFO(failed);
  CHECK(contains(failed, "compile_tex: " + dir + "/tables/a_bad.tex: pdflatex failed"));
  CHECK(contains(failed, "Missing $ inserted"));
  CHECK_FALSE(contains(failed, "c_bad.tex"));

  std::filesystem::remove(dir + "/tables/a_bad.tex");
  CHECK(run_script() == 1);
  CHECK(contains(test::read_text(err), "c_bad.tex: pdflatex failed"));

  std::filesystem::remove(dir + "/tables/c_bad.tex");
  std::ofstream(dir + "/tables/d_units.tex") << reports::table_latex({"u", "t", "", {"J [kg m^2]"}, {{"[1]"}}});
  CHECK(run_script() == 0);
  CHECK(test::read_text(out) == "compile_tex: 2 files compiled\n");
}

TEST_CASE("table_csv cells with quotes, commas and line breaks read back with Python's csv module") {
  const ReportTable t{"csv",
                      "",
                      "",
                      {"plain", "a,b", "say \"hi\"", "multi\nline"},
                      {{"\"", "\"\"", "trailing,", " spaces "},
                       {"", "two\nlines", "cr\r\nlf", "\"a\",\"b\""},
                       {"J [kg m^2]", "50% & more", "a_b",
                        "\xC2\xB0"
                        "C"}}};
  const std::string dir = fresh_dir("csv");
  std::ofstream(dir + "/t.csv", std::ios::binary) << reports::table_csv(t);
  const std::string py =
      "import csv, json, sys; rows = list(csv.reader(open(sys.argv[1], newline=\"\", encoding=\"utf-8\"))); "
      "json.dump(rows, open(sys.argv[2], \"w\"))";
  REQUIRE(run_shell("python3 -c '" + py + "' " + dir + "/t.csv " + dir + "/t.json") == 0);
  const auto parsed =
      nlohmann::json::parse(test::read_text(dir + "/t.json")).get<std::vector<std::vector<std::string>>>();
  std::vector<std::vector<std::string>> expected = {t.header};
  expected.insert(expected.end(), t.rows.begin(), t.rows.end());
  CHECK(parsed == expected);
}

namespace {

// A page with one of each: a compact table, a figure with two data files in one folder and two in two folders,
// meshes of two stems, an interactive view with its static image and one without, and a resolved TOML.
reports::ReportModel page_model() {
  reports::ReportModel m;
  m.title = "cmgatlas: a page";
  m.model_viewer_script = "assets/mv.js";
  reports::ReportSection s{"sec", "Section", {"A paragraph."}, {}, {}};
  s.tables.push_back({"stages",
                      "Stages",
                      "A note.",
                      {"stages", "hw [Nms]", "settings"},
                      {{"modification and control", "0.0576", "axis [0, 0, 1], phi_f 30 deg"}, {"maps", "-", "x"}},
                      true});
  s.tables.push_back({"plain", "Plain", "", {"a", "b"}, {{"x", "1"}}});
  s.figures.push_back(
      {"fig-a",
       "Fig A",
       "no full stop",
       "figures/a.png",
       {"data/modify/approximate.csv", "data/modify/modified.csv"},
       {"meshes/timemap_approx_5deg.glb", "meshes/timemap_approx_5deg.ply", "meshes/timemap_ratio_5deg.glb"}});
  s.figures.push_back(
      {"fig-b",
       "Fig B",
       "",
       "figures/b.png",
       {"data/map_optimal_free/map.csv", "data/map_optimal_initial/map.csv", "data/x/only.csv", "data/x/only.csv"},
       {}});
  s.figures.back().interactive_glb_base64 = "Z2xi";
  s.figures.push_back({"fig-c", "Fig C", "drag to turn.", "", {}, {}});
  s.figures.back().interactive_choices = {{"one", "b25l"}, {"two", "dHdv"}};
  m.sections.push_back(s);
  m.metadata = {{"preset", "quick"}, {"maps scenario (resolved)", "[spacecraft]\nhw_Nms = 0.0576\n\n[map]\n"}};
  return m;
}

// The texts of the links (<a ...>TEXT</a>) between `from` and the next `to`.
std::vector<std::string> link_texts(const std::string& html, const std::string& from, const std::string& to) {
  const size_t b = html.find(from), e = html.find(to, b);
  std::vector<std::string> out;
  for (size_t p = html.find("<a ", b); p < e; p = html.find("<a ", p + 1)) {
    const size_t open = html.find('>', p), close = html.find("</a>", open);
    out.push_back(html.substr(open + 1, close - open - 1));
  }
  return out;
}

}  // namespace

TEST_CASE("report_html: a multi-line metadata value preformatted, a one-line one in code") {
  const std::string html = reports::report_html(page_model());
  CHECK(contains(html,
                 "<td>maps scenario (resolved)</td><td><pre><code>[spacecraft]\nhw_Nms = 0.0576\n\n[map]\n"
                 "</code></pre></td>"));
  CHECK(contains(html, "<td>preset</td><td><code>quick</code></td>"));
}

TEST_CASE("report_html: a compact table is one line per row, its first cells titled, numbers right") {
  const std::string html = reports::report_html(page_model());
  CHECK(contains(html, "<div class=\"wide\">\n<table id=\"tab-stages\" class=\"compact\">"));
  // The hw column (a number and "-") right-aligned; the text columns not; the long stage name has its title.
  CHECK(contains(html,
                 "<th scope=\"col\">stages</th><th scope=\"col\" class=\"num\"><i>h</i><sub>w</sub> [Nms]</th>"
                 "<th scope=\"col\">settings</th>"));
  CHECK(contains(html,
                 "<tr><td title=\"modification and control\">modification and control</td>"
                 "<td class=\"num\">0.0576</td><td>axis [0, 0, 1], <i>\u03c6</i><sub>f</sub> 30 deg</td></tr>"));
  CHECK(contains(html, "table.compact th,table.compact td{white-space:nowrap;"));
  CHECK(contains(html, "text-overflow:ellipsis"));
  // A plain table keeps its markup.
  CHECK(contains(html, "<table id=\"tab-plain\">\n<caption>Plain</caption>\n<thead><tr><th scope=\"col\">a</th>"));
  CHECK(contains(html, "<tr><td>x</td><td>1</td></tr>"));
}

TEST_CASE("report_html: every link of a caption named by its file, none twice, and the caption ends its sentence") {
  const std::string html = reports::report_html(page_model());
  for (const char* fig : {"<figure id=\"fig-a\"", "<figure id=\"fig-b\""}) {
    CAPTURE(fig);
    const std::vector<std::string> texts = link_texts(html, fig, "</figcaption>");
    CHECK(texts.size() >= 3);
    std::set<std::string> distinct(texts.begin(), texts.end());
    CHECK(distinct.size() == texts.size());
    CHECK(distinct.count("data") == 0);
  }
  CHECK(contains(html,
                 "Fig A. no full stop. Data: <a href=\"data/modify/approximate.csv\">approximate.csv</a>, "
                 "<a href=\"data/modify/modified.csv\">modified.csv</a>. Meshes: "
                 "<a href=\"meshes/timemap_approx_5deg.glb\">timemap_approx_5deg.glb</a>, "
                 "<a href=\"meshes/timemap_approx_5deg.ply\">timemap_approx_5deg.ply</a>, "
                 "<a href=\"meshes/timemap_ratio_5deg.glb\">timemap_ratio_5deg.glb</a>.</figcaption>"));
  // Files of several folders keep the folder that tells them apart; a file listed twice is linked once.
  CHECK(contains(html,
                 "Fig B. Data: <a href=\"data/map_optimal_free/map.csv\">map_optimal_free/map.csv</a>, "
                 "<a href=\"data/map_optimal_initial/map.csv\">map_optimal_initial/map.csv</a>, "
                 "<a href=\"data/x/only.csv\">x/only.csv</a>.</figcaption>"));
  CHECK(contains(html, "Fig C. drag to turn.</figcaption>"));
}

TEST_CASE("report_html: a print stylesheet without the interactive views, a page per section, rows kept whole") {
  const std::string html = reports::report_html(page_model());
  const size_t print = html.find("@media print{");
  REQUIRE(print != std::string::npos);
  const std::string css = html.substr(print, html.find("</style>") - print);
  CHECK(contains(css, "nav,model-viewer,.mv,.mv-choice,figure.interactive{display:none}"));
  CHECK(contains(css, "section+section{break-before:page}"));
  CHECK(contains(css, "tr,figure,pre{break-inside:avoid}"));
  CHECK(contains(css, "a{color:inherit;text-decoration:none}"));
  CHECK(contains(html, "@page{margin:"));
  // The figure that is only an interactive view is marked to be left out; the one with a static image is not, and
  // its image is in the page for print.
  CHECK(contains(html, "<figure id=\"fig-c\" class=\"interactive\">"));
  CHECK(contains(html, "<figure id=\"fig-b\">\n<img src=\"figures/b.png\""));
  CHECK(contains(html, "<p class=\"mv-choice\"><label>Show <select class=\"mv-choice\""));
}

TEST_CASE("report_html sets the model's symbols as the figures do: phi_f, theta0, hw, T_opt / T_approx, det(AAT)") {
  reports::ReportModel m = page_model();
  reports::ReportSection sec;
  sec.id = "symbols";
  sec.title = "Symbols";
  sec.paragraphs = {
      "T_opt / T_approx at phi_f = 30 deg, gimbals back to theta0, axes in hw, min det(AAT); hw_Nms, "
      "theta0_deg and graphi_fx stay as they are."};
  m.sections.push_back(sec);
  const std::string html = reports::report_html(m);
  CHECK(contains(html,
                 "<p><i>T</i><sub>opt</sub> / <i>T</i><sub>approx</sub> at <i>\u03c6</i><sub>f</sub> = 30 deg, "
                 "gimbals back to <i>\u03b8</i><sub>0</sub>, axes in <i>h</i><sub>w</sub>, min "
                 "det(<i>AA</i><sup>T</sup>); hw_Nms, theta0_deg and graphi_fx stay as they are.</p>"));
}

TEST_CASE("LaTeX tables typeset the model's symbols in math mode, only as whole words, and compile") {
  const ReportTable t{"symbols",
                      "T_opt / T_approx at phi_f = 30 deg",
                      "Gimbals back to theta0; axes in hw; min det(AAT); J_r = J + offset; hw_Nms and theta0_deg stay.",
                      {"phi_f [deg]", "J [kg m^2]", "accel max [rad/s^2]", "T_opt [s]", "T_approx [s]"},
                      {{"30", "phi_fx", "graphi_f", "xhw", "T_optimal"}}};
  const std::string tex = reports::table_latex(t);
  CHECK(contains(tex, "\\caption{$T_\\mathrm{opt} / T_\\mathrm{approx}$ at $\\varphi_f$ = 30 deg}"));
  CHECK(contains(tex,
                 "$\\varphi_f$ {[}deg{]} & J {[}kg m$^2${]} & accel max {[}rad/s$^2${]} & $T_\\mathrm{opt}$ {[}s{]} & "
                 "$T_\\mathrm{approx}$ {[}s{]} \\\\\n"));
  CHECK(contains(tex,
                 "Gimbals back to $\\theta_0$; axes in $h_w$; min $\\det(AA^\\mathrm{T})$; $J_r$ = J + offset; "
                 "hw\\_Nms and theta0\\_deg stay."));
  // Near-misses stay text.
  CHECK(contains(tex, "30 & phi\\_fx & graphi\\_f & xhw & T\\_optimal \\\\\n"));
  check_compiles(t, "symbols");
}

TEST_CASE("report_html: section headings typeset, attributes and view choices in plain Unicode, scripts' tables too") {
  reports::ReportModel m = page_model();
  reports::ReportSection sec;
  sec.id = "maps";
  sec.title = "Maps at phi_f";
  sec.figures.push_back({"f", "Ratio T_opt / T_approx, phi_f = 30 deg", "", "figures/f.png", {}, {}});
  reports::ReportFigure views{"v", "Views in hw", "", "", {}, {}};
  views.interactive_choices = {{"ratio, phi_f = 30 deg", "AAAA"}};
  sec.figures.push_back(views);
  m.sections.push_back(sec);
  m.model_viewer_script = "assets/mv.js";
  m.timings_script = "timings.js";
  const std::string html = reports::report_html(m);
  CHECK(contains(html, "<h2>Maps at <i>\u03c6</i><sub>f</sub></h2>"));
  CHECK(contains(html, "<li><a href=\"#maps\">Maps at <i>\u03c6</i><sub>f</sub></a></li>"));
  CHECK(contains(html, "alt=\"Ratio T_opt / T_approx, \u03c6_f = 30 deg\""));
  CHECK(contains(html, "alt=\"Views in h_w (interactive)\""));
  CHECK(contains(html, "\">ratio, \u03c6_f = 30 deg</option>"));
  CHECK_FALSE(contains(html.substr(0, html.find("<script")), "phi_f"));  // the page; the script maps phi_f below
  // The tables drawn from timings.js and history.js set the same symbols (cmgatlasTypeset, before the table script).
  const size_t typeset = html.find("window.cmgatlasTypeset = function"), table = html.find("window.cmgatlasTable =");
  REQUIRE(typeset != std::string::npos);
  CHECK(typeset < table);
  CHECK(contains(html, "\"phi_f\":\"<i>\u03c6</i><sub>f</sub>\""));
  CHECK(contains(html, "th.innerHTML = window.cmgatlasTypeset(h);"));
}
