#include "render/print_size.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "errors/input_error.h"

namespace cmgatlas::render {

int PrintSize::width_px() const { return static_cast<int>(std::lround(width_mm / 25.4 * dpi)); }
int PrintSize::height_px() const { return static_cast<int>(std::lround(height_mm / 25.4 * dpi)); }
double PrintSize::font_px() const { return font_pt * dpi / 72.0; }

PrintSize print_preset(const std::string& name, const std::string& field) {
  if (name == "single") return PrintSize{85.0, 64.0, 300.0, 8.0};
  if (name == "double") return PrintSize{170.0, 110.0, 300.0, 8.0};
  throw InputError(field + " = " + name + ": must be single (one column, 85 mm) or double (two columns, 170 mm)");
}

void validate(const PrintSize& s) {
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  if (!(s.width_mm >= 20 && s.width_mm <= 500))
    throw InputError("width_mm = " + num(s.width_mm) + ": must be in [20, 500]");
  if (!(s.height_mm >= 20 && s.height_mm <= 500))
    throw InputError("height_mm = " + num(s.height_mm) + ": must be in [20, 500]");
  if (!(s.dpi >= 50 && s.dpi <= 2400)) throw InputError("dpi = " + num(s.dpi) + ": must be in [50, 2400]");
  if (!(s.font_pt >= 4 && s.font_pt <= 30)) throw InputError("font_pt = " + num(s.font_pt) + ": must be in [4, 30]");
  validate_raster(s.width_px(), s.height_px());
}

void validate_raster(long width_px, long height_px) {
  if (width_px > 16384 || height_px > 16384)
    throw InputError("dpi: the figure would be " + std::to_string(width_px) + " x " + std::to_string(height_px) +
                     " px; at most 16384 on a side (a smaller size or dpi)");
}

std::pair<int, int> parse_size(const std::string& text, const std::string& field) {
  const auto x = text.find('x');
  int w = 0, h = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument(text);
    w = std::stoi(text.substr(0, x));
    h = std::stoi(text.substr(x + 1));
  } catch (const std::logic_error&) {
    throw InputError(field + " = " + text + ": expected WIDTHxHEIGHT, e.g. 1600x1200");
  }
  if (w < 16 || h < 16 || w > 8192 || h > 8192)
    throw InputError(field + " = " + text + ": each side must be in [16, 8192]");
  return {w, h};
}

namespace {

// The TrueType file's big-endian fields, each read checked against the file's size.
struct FontFile {
  const std::string& path;
  std::string f;
  unsigned u16(size_t at) const {
    if (at + 2 > f.size()) throw std::runtime_error(path + ": truncated font");
    return (static_cast<unsigned char>(f[at]) << 8) | static_cast<unsigned char>(f[at + 1]);
  }
  int s16(size_t at) const { return static_cast<int>(static_cast<std::int16_t>(u16(at))); }
  size_t u32(size_t at) const { return (static_cast<size_t>(u16(at)) << 16) | u16(at + 2); }
  size_t table(const std::string& tag) const {  // the table directory: tag, checksum, offset, length
    for (unsigned t = 0, n = u16(4); t < n; ++t) {
      const size_t rec = 12 + 16 * static_cast<size_t>(t);
      if (f.compare(rec, 4, tag) == 0) return u32(rec + 8);
    }
    return 0;
  }
};

// The glyph of every BMP code point from the first Unicode cmap subtable of format 4 (0: none).
std::vector<unsigned> glyphs_of_bmp(const FontFile& ff, size_t cmap) {
  std::vector<unsigned> glyph(0x10000, 0);
  for (unsigned t = 0, n = ff.u16(cmap + 2); t < n; ++t) {
    const size_t rec = cmap + 4 + 8 * static_cast<size_t>(t);
    const unsigned platform = ff.u16(rec), encoding = ff.u16(rec + 2);
    const size_t sub = cmap + ff.u32(rec + 4);
    if (!((platform == 3 && encoding == 1) || platform == 0) || ff.u16(sub) != 4) continue;
    const unsigned segs = ff.u16(sub + 6) / 2;
    const size_t ends = sub + 14, starts = ends + 2 * segs + 2, deltas = starts + 2 * segs, offsets = deltas + 2 * segs;
    for (unsigned s = 0; s < segs; ++s) {
      const unsigned end = ff.u16(ends + 2 * s), start = ff.u16(starts + 2 * s), delta = ff.u16(deltas + 2 * s);
      const unsigned range = ff.u16(offsets + 2 * s);
      for (unsigned c = start; c <= end && c < 0xFFFF; ++c) {
        unsigned g = 0;
        if (range == 0) {
          g = (c + delta) & 0xFFFF;
        } else {
          g = ff.u16(offsets + 2 * s + range + 2 * (c - start));
          if (g) g = (g + delta) & 0xFFFF;
        }
        glyph[c] = g;
      }
    }
    return glyph;
  }
  throw std::runtime_error(ff.path + ": no Unicode cmap of format 4");
}

}  // namespace

FontMetrics read_font_metrics(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const FontFile ff{path, std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>())};
  const size_t head = ff.table("head"), hhea = ff.table("hhea"), cmap = ff.table("cmap"), hmtx = ff.table("hmtx");
  if (!head || !hhea || !cmap || !hmtx)
    throw std::runtime_error(path + ": not a TrueType font with head, hhea, cmap and hmtx tables");
  const double em = ff.u16(head + 18);  // unitsPerEm
  FontMetrics m;
  m.ascender = ff.s16(hhea + 4) / em;
  m.descender = ff.s16(hhea + 6) / em;
  const unsigned metrics = ff.u16(hhea + 34);  // numberOfHMetrics: later glyphs have the last one's advance
  auto advance = [&](unsigned g) { return static_cast<float>(ff.u16(hmtx + 4 * std::min(g, metrics - 1)) / em); };
  const std::vector<unsigned> glyph = glyphs_of_bmp(ff, cmap);
  m.missing_advance = advance(0);
  m.advance.resize(glyph.size());
  for (size_t c = 0; c < glyph.size(); ++c) m.advance[c] = glyph[c] ? advance(glyph[c]) : m.missing_advance;
  return m;
}

double FontMetrics::width(const std::string& s) const {
  double w = 0.0;
  for (size_t i = 0; i < s.size();) {  // UTF-8: a lead byte gives the sequence's length
    const unsigned char b = static_cast<unsigned char>(s[i]);
    const int n = b < 0x80 ? 1 : b < 0xE0 ? 2 : b < 0xF0 ? 3 : 4;
    unsigned c = n == 1 ? b : b & (0x3F >> (n - 1));
    for (int k = 1; k < n && i + k < s.size(); ++k) c = (c << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    w += c < advance.size() ? advance[c] : missing_advance;
    i += n;
  }
  return w;
}

}  // namespace cmgatlas::render
