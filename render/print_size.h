#pragma once

#include <string>
#include <utility>
#include <vector>

namespace cmgatlas::render {

/// The printed size of a figure: what a journal asks for. Every text of the figure is font_pt high (its em) when
/// the figure is printed width_mm wide, in 3-D and 2-D figures alike.
struct PrintSize {
  double width_mm = 85.0, height_mm = 64.0;  ///< [mm]
  double dpi = 300.0;                        ///< [px/inch] of the raster
  double font_pt = 8.0;                      ///< [pt] text size (em) at that width
  int width_px() const;
  int height_px() const;
  double font_px() const;  ///< font_pt * dpi / 72
};

/// The presets: "single" (one journal column, 85 x 64 mm) and "double" (two columns, 170 x 110 mm), 8 pt at 300 dpi.
/// Throws InputError naming `field` for another name.
PrintSize print_preset(const std::string& name, const std::string& field);

/// Throws InputError naming the field (width_mm, height_mm, dpi, font_pt) unless width and height are in [20, 500] mm,
/// dpi in [50, 2400], font in [4, 30] pt and the raster at most 16384 px on a side.
void validate(const PrintSize& size);

/// Throws InputError naming "dpi" when a raster would be over 16384 px on a side.
void validate_raster(long width_px, long height_px);

/// "WIDTHxHEIGHT" in pixels -> {width_px, height_px}, each side in [16, 8192]; throws InputError naming `field`
/// otherwise.
std::pair<int, int> parse_size(const std::string& text, const std::string& field);

/// Font metrics from a TrueType file's head, hhea, cmap and hmtx tables, in ems.
struct FontMetrics {
  double ascender = 0.0, descender = 0.0;  ///< hhea: above and below the baseline (descender < 0)
  /// hmtx: the advance width of each code point of the Basic Multilingual Plane (cmap format 4); a code point without
  /// a glyph has the advance of glyph 0 (.notdef), as the renderers draw it.
  std::vector<float> advance;
  float missing_advance = 0.5f;
  /// [em] the advance width of UTF-8 text on one line: the sum of its code points' advances (no kerning: neither
  /// Dear ImGui nor cairo's toy text API kerns).
  double width(const std::string& utf8) const;
};
/// Throws std::runtime_error when the file is not a TrueType font with these tables.
FontMetrics read_font_metrics(const std::string& path);

}  // namespace cmgatlas::render
