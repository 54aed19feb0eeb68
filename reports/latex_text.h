#pragma once

// Internal to the reports layer (report_writers.cpp): not part of its public header.

#include <string>

namespace cmgatlas::reports {

/// Text that pdflatex typesets as written in any text-mode place (cell, caption, note) with the default OT1 encoding
/// and no package: the ASCII specials escaped, control characters as spaces, and every other character of the UTF-8
/// text as a command of LaTeX's own (accented Latin letters, Greek
/// letters, °, ±, ×, dashes, quotes, ≤, ✓ as √, ...)
/// or, for one it has none for, as "[U+XXXX]"; a byte that is not part of valid UTF-8 becomes "?". The output is ASCII.
std::string latex_text(const std::string& s);

}  // namespace cmgatlas::reports
