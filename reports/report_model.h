#pragma once

#include <string>
#include <utility>
#include <vector>

namespace cmgatlas::reports {

/// A figure of the report: an image file and the data behind it (paths relative to the report folder).
struct ReportFigure {
  std::string id, title, caption, image;
  std::vector<std::string> data_files;  ///< CSV behind it
  std::vector<std::string> mesh_files;  ///< .glb, .ply, ... for 3-D figures
  /// The single figures a composite is made of, and related ones: (label, image), linked from the caption.
  std::vector<std::pair<std::string, std::string>> links = {};
  /// When set: an interactive view of this GLB (model-viewer, bundled locally).
  std::string interactive_glb_base64 = {};
  /// When set instead: one interactive view with a choice of GLBs, (label, base64), the first shown.
  std::vector<std::pair<std::string, std::string>> interactive_choices = {};
  /// The image and its single figures as PDF (vector text; 2-D plots fully vector)
  std::vector<std::string> vector_files = {};
};

/// A table: header and rows of text cells, already formatted; `note` says how the numbers were sampled.
struct ReportTable {
  std::string id, title, note;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// One line per row in the HTML page: no wrapping, a compact font, a long first cell ellipsised (its full text in
  /// a title attribute). For tables of few, wide rows.
  bool compact = false;
};

struct ReportSection {
  std::string id, title;
  std::vector<std::string> paragraphs;
  std::vector<ReportTable> tables;
  std::vector<ReportFigure> figures;
};

/// Everything the writers print; they compute nothing.
struct ReportModel {
  std::string title;
  /// Relative path of the bundled model-viewer script, or "" for no interactive views.
  std::string model_viewer_script;
  std::vector<ReportSection> sections;
  std::vector<std::pair<std::string, std::string>> metadata;  ///< (key, value)
  std::vector<std::string> failures;                          ///< failed stages and solves, shown in the report
  /// Relative path of the timings script (window.cmgatlasTimings: wall times, Table 4), shown by index.html, or "".
  std::string timings_script;
  /// The History section: its one static line (what it shows, or that there is no history), and the relative path
  /// of the history script (window.cmgatlasHistory: trends, moves, the last runs) or "". No section when both are "".
  std::string history_note, history_script;
};

/// index.html: one self-contained page (inline CSS, no network URL), every figure linked to its data and meshes (each
/// link named by its file, so no two links of a caption read alike). A metadata value of several lines is shown
/// preformatted. A print stylesheet makes it a document: no navigation or interactive view (a figure with a static
/// image prints that), a page break before each section, no table row or figure split across pages, plain links.
std::string report_html(const ReportModel& model);

/// A table as CSV (RFC 4180, io::csv_line): the header line, then one line per row.
std::string table_csv(const ReportTable& table);

/// A table as a LaTeX `table` float for pdflatex: title as \caption (id as its \label{tab:ID}), header and rows as a
/// booktabs tabular (first column left, the others right), note in small type below. Every character of the text is
/// escaped (\ { } $ & # ^ _ % ~ < > | [ ] *; line breaks become spaces), and every non-ASCII one written as a LaTeX
/// command (é as \'{e}, ° and ✓ in math mode, one without a command as [U+XXXX]), so the file is ASCII and compiles
/// in any document. The including document needs \usepackage{booktabs}.
std::string table_latex(const ReportTable& table);

}  // namespace cmgatlas::reports
