#include "render/print_size.h"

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

FontMetrics read_font_metrics(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string f((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto u16 = [&](size_t at) -> unsigned {
    if (at + 2 > f.size()) throw std::runtime_error(path + ": truncated font");
    return (static_cast<unsigned char>(f[at]) << 8) | static_cast<unsigned char>(f[at + 1]);
  };
  auto s16 = [&](size_t at) { return static_cast<int>(static_cast<std::int16_t>(u16(at))); };
  auto u32 = [&](size_t at) { return (static_cast<size_t>(u16(at)) << 16) | u16(at + 2); };
  size_t head = 0, hhea = 0;
  for (unsigned t = 0, n = u16(4); t < n; ++t) {  // the table directory: tag, checksum, offset, length
    const size_t rec = 12 + 16 * static_cast<size_t>(t);
    const std::string tag = f.substr(rec, 4);
    if (tag == "hhea") hhea = u32(rec + 8);
    if (tag == "head") head = u32(rec + 8);
  }
  if (!head || !hhea) throw std::runtime_error(path + ": not a TrueType font with head and hhea tables");
  const double em = u16(head + 18);  // unitsPerEm
  FontMetrics m;
  m.ascender = s16(hhea + 4) / em;
  m.descender = s16(hhea + 6) / em;
  return m;
}

}  // namespace cmgatlas::render
