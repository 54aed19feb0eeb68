#include <doctest/doctest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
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
  // UTF-8: ✓ (U+2713) in a --baseline path (issue 30), é, ö, ß, Å, φ, Ω, °, ±, ×, –, —, “”, ≤, an emoji, which LaTeX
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
  CHECK(contains(tex, "J {[}kg m\\textasciicircum{}2{]} & 50\\% \\& more & a\\_b \\\\\n"));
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
