#include "reports/latex_text.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <optional>

namespace cmgatlas::reports {
namespace {

// An ASCII character in text mode. Brackets and stars are braced: after \\ or a booktabs rule, "[" would open an
// optional length and "*" would be taken as \\*. < > | are OT1 slots for inverted punctuation and an em dash, so they
// get their text commands. Control characters (line breaks, tabs) become spaces: a blank line would end the paragraph
// inside a cell.
void append_ascii(std::string& o, char c) {
  switch (c) {
    case '\\':
      o += "\\textbackslash{}";
      return;
    case '{':
      o += "\\{";
      return;
    case '}':
      o += "\\}";
      return;
    case '$':
      o += "\\$";
      return;
    case '&':
      o += "\\&";
      return;
    case '#':
      o += "\\#";
      return;
    case '_':
      o += "\\_";
      return;
    case '%':
      o += "\\%";
      return;
    case '^':
      o += "\\textasciicircum{}";
      return;
    case '~':
      o += "\\textasciitilde{}";
      return;
    case '<':
      o += "\\textless{}";
      return;
    case '>':
      o += "\\textgreater{}";
      return;
    case '|':
      o += "\\textbar{}";
      return;
    case '[':
      o += "{[}";
      return;
    case ']':
      o += "{]}";
      return;
    case '*':
      o += "{*}";
      return;
    default:
      o += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? ' ' : c;
  }
}

// U+00C0 to U+00FF: the Latin-1 letters by OT1's accents and special letters ("" for the three it lacks).
const char* const kLatin1Letters[64] = {
    "\\`{A}", "\\'{A}", "\\^{A}", "\\~{A}",  "\\\"{A}",  "\\AA{}",   "\\AE{}",   "\\c{C}",
    "\\`{E}", "\\'{E}", "\\^{E}", "\\\"{E}", "\\`{I}",   "\\'{I}",   "\\^{I}",   "\\\"{I}",
    "",       "\\~{N}", "\\`{O}", "\\'{O}",  "\\^{O}",   "\\~{O}",   "\\\"{O}",  "\\ensuremath{\\times}",
    "\\O{}",  "\\`{U}", "\\'{U}", "\\^{U}",  "\\\"{U}",  "\\'{Y}",   "",         "\\ss{}",
    "\\`{a}", "\\'{a}", "\\^{a}", "\\~{a}",  "\\\"{a}",  "\\aa{}",   "\\ae{}",   "\\c{c}",
    "\\`{e}", "\\'{e}", "\\^{e}", "\\\"{e}", "\\`{\\i}", "\\'{\\i}", "\\^{\\i}", "\\\"{\\i}",
    "",       "\\~{n}", "\\`{o}", "\\'{o}",  "\\^{o}",   "\\~{o}",   "\\\"{o}",  "\\ensuremath{\\div}",
    "\\o{}",  "\\`{u}", "\\'{u}", "\\^{u}",  "\\\"{u}",  "\\'{y}",   "",         "\\\"{y}"};

// U+03B1 to U+03C9 in math mode (omicron is a plain o; U+03C2 is the final sigma).
const char* const kGreekSmall[25] = {"\\alpha", "\\beta", "\\gamma", "\\delta",    "\\epsilon", "\\zeta", "\\eta",
                                     "\\theta", "\\iota", "\\kappa", "\\lambda",   "\\mu",      "\\nu",   "\\xi",
                                     "o",       "\\pi",   "\\rho",   "\\varsigma", "\\sigma",   "\\tau",  "\\upsilon",
                                     "\\phi",   "\\chi",  "\\psi",   "\\omega"};
// U+0391 to U+03A9 (U+03A2 is unassigned); the capitals that look Latin are Latin letters.
const char* const kGreekCapital[25] = {
    "A",    "B", "\\Gamma", "\\Delta", "E", "Z",       "H", "\\Theta",   "I",     "K", "\\Lambda", "M",      "N",
    "\\Xi", "O", "\\Pi",    "P",       "",  "\\Sigma", "T", "\\Upsilon", "\\Phi", "X", "\\Psi",    "\\Omega"};

// A character LaTeX has a command for, in text mode ('t') or math mode ('m').
struct OtherCharacter {
  char32_t code;
  char mode;
  const char* command;
};

// The other characters LaTeX has a command for, by code point.
constexpr OtherCharacter kOtherCharacters[] = {{0x00A0, 't', "~"},
                                               {0x00A1, 't', "!`"},
                                               {0x00A3, 't', "\\pounds{}"},
                                               {0x00A7, 't', "\\S{}"},
                                               {0x00A9, 't', "\\copyright{}"},
                                               {0x00AB, 'm', "\\ll"},
                                               {0x00AC, 'm', "\\neg"},
                                               {0x00AD, 't', "-"},
                                               {0x00B0, 'm', "^\\circ"},
                                               {0x00B1, 'm', "\\pm"},
                                               {0x00B2, 'm', "^2"},
                                               {0x00B3, 'm', "^3"},
                                               {0x00B5, 'm', "\\mu"},
                                               {0x00B6, 't', "\\P{}"},
                                               {0x00B7, 'm', "\\cdot"},
                                               {0x00B9, 'm', "^1"},
                                               {0x00BB, 'm', "\\gg"},
                                               {0x00BC, 'm', "1/4"},
                                               {0x00BD, 'm', "1/2"},
                                               {0x00BE, 'm', "3/4"},
                                               {0x00BF, 't', "?`"},
                                               {0x0131, 't', "\\i{}"},
                                               {0x0141, 't', "\\L{}"},
                                               {0x0142, 't', "\\l{}"},
                                               {0x0152, 't', "\\OE{}"},
                                               {0x0153, 't', "\\oe{}"},
                                               {0x03D1, 'm', "\\vartheta"},
                                               {0x03D5, 'm', "\\phi"},
                                               {0x03F5, 'm', "\\epsilon"},
                                               {0x2010, 't', "-"},
                                               {0x2011, 't', "-"},
                                               {0x2013, 't', "--"},
                                               {0x2014, 't', "---"},
                                               {0x2018, 't', "`"},
                                               {0x2019, 't', "'"},
                                               {0x201C, 't', "``"},
                                               {0x201D, 't', "''"},
                                               {0x2020, 't', "\\dag{}"},
                                               {0x2021, 't', "\\ddag{}"},
                                               {0x2022, 'm', "\\bullet"},
                                               {0x2026, 't', "\\ldots{}"},
                                               {0x2032, 'm', "^\\prime"},
                                               {0x2070, 'm', "^0"},
                                               {0x2074, 'm', "^4"},
                                               {0x2075, 'm', "^5"},
                                               {0x2076, 'm', "^6"},
                                               {0x2077, 'm', "^7"},
                                               {0x2078, 'm', "^8"},
                                               {0x2079, 'm', "^9"},
                                               {0x207B, 'm', "^-"},
                                               {0x2080, 'm', "_0"},
                                               {0x2081, 'm', "_1"},
                                               {0x2082, 'm', "_2"},
                                               {0x2083, 'm', "_3"},
                                               {0x2084, 'm', "_4"},
                                               {0x2085, 'm', "_5"},
                                               {0x2086, 'm', "_6"},
                                               {0x2087, 'm', "_7"},
                                               {0x2088, 'm', "_8"},
                                               {0x2089, 'm', "_9"},
                                               {0x2126, 'm', "\\Omega"},
                                               {0x2190, 'm', "\\leftarrow"},
                                               {0x2192, 'm', "\\rightarrow"},
                                               {0x2194, 'm', "\\leftrightarrow"},
                                               {0x21D2, 'm', "\\Rightarrow"},
                                               {0x2202, 'm', "\\partial"},
                                               {0x2206, 'm', "\\Delta"},
                                               {0x2207, 'm', "\\nabla"},
                                               {0x2211, 'm', "\\sum"},
                                               {0x2212, 'm', "-"},
                                               {0x2217, 'm', "\\ast"},
                                               {0x221A, 'm', "\\surd"},
                                               {0x221D, 'm', "\\propto"},
                                               {0x221E, 'm', "\\infty"},
                                               {0x222B, 'm', "\\int"},
                                               {0x2248, 'm', "\\approx"},
                                               {0x2260, 'm', "\\neq"},
                                               {0x2261, 'm', "\\equiv"},
                                               {0x2264, 'm', "\\leq"},
                                               {0x2265, 'm', "\\geq"},
                                               {0x22C5, 'm', "\\cdot"},
                                               {0x2713, 'm', "\\surd"},
                                               {0x2714, 'm', "\\surd"},
                                               {0x2717, 'm', "\\times"},
                                               {0x2718, 'm', "\\times"}};
static_assert(std::is_sorted(std::begin(kOtherCharacters), std::end(kOtherCharacters),
                             [](const OtherCharacter& x, const OtherCharacter& y) { return x.code < y.code; }));

// The entry of kOtherCharacters for code point c, or nullptr.
const OtherCharacter* other_character(char32_t c) {
  const auto it = std::lower_bound(std::begin(kOtherCharacters), std::end(kOtherCharacters), c,
                                   [](const OtherCharacter& x, char32_t code) { return x.code < code; });
  return it != std::end(kOtherCharacters) && it->code == c ? it : nullptr;
}

// The LaTeX of one code point above U+007F.
std::string latex_of(char32_t c) {
  std::string command;
  bool math = false;
  if (c >= 0xC0 && c <= 0xFF) {
    command = kLatin1Letters[c - 0xC0];
  } else if (c >= 0x3B1 && c <= 0x3C9) {
    command = kGreekSmall[c - 0x3B1], math = true;
  } else if (c >= 0x391 && c <= 0x3A9) {
    command = kGreekCapital[c - 0x391], math = command.size() > 1;  // \Gamma in math mode, A as a letter
  } else if (const OtherCharacter* other = other_character(c)) {
    command = other->command, math = other->mode == 'm';
  }
  if (command.empty()) {
    char b[16];
    std::snprintf(b, sizeof b, "{[}U+%04X{]}", static_cast<unsigned>(c));
    return b;
  }
  return math ? "\\ensuremath{" + command + "}" : command;
}

// The code point of the UTF-8 sequence at s[i] and its length, or nullopt for a byte that does not start a valid one
// (a stray continuation byte, a cut-short, overlong or surrogate sequence, or one beyond U+10FFFF).
std::optional<std::pair<char32_t, size_t>> decode_utf8(const std::string& s, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b0 = byte(i);
  const size_t n = b0 >= 0xF0 ? 4 : b0 >= 0xE0 ? 3 : b0 >= 0xC0 ? 2 : 0;
  if (n == 0 || b0 > 0xF4 || i + n > s.size()) return std::nullopt;
  char32_t c = b0 & (0x7F >> n);
  for (size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return std::nullopt;
    c = (c << 6) | (byte(i + k) & 0x3F);
  }
  const char32_t lowest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (c < lowest[n] || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) return std::nullopt;
  return std::pair{c, n};
}

}  // namespace

std::string latex_text(const std::string& s) {
  std::string o;
  for (size_t i = 0; i < s.size();) {
    if (static_cast<unsigned char>(s[i]) < 0x80) {
      append_ascii(o, s[i++]);
      continue;
    }
    const auto decoded = decode_utf8(s, i);
    if (!decoded) {
      o += '?';
      ++i;
      continue;
    }
    o += latex_of(decoded->first);
    i += decoded->second;
  }
  return o;
}

}  // namespace cmgatlas::reports
