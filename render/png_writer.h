#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cmgatlas::render {

/// An RGBA8 image, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
};

/// Panels in a grid, `cols` to a row, left to right and top to bottom, each cell as large as the largest panel
/// (smaller panels centred in theirs) on a white background: one image. Throws std::invalid_argument when empty.
Image compose(const std::vector<Image>& panels, int cols);

/// Writes a PNG with a pHYs chunk for `dpi` (pixels per metre = dpi / 0.0254). Throws std::runtime_error.
void write_png(const std::string& path, const Image& image, double dpi);

/// Makes a PDF that cairo wrote (3-D figures, PLplot's pdfcairo) the same bytes for the same drawing: its
/// /CreationDate, the time of writing, becomes SOURCE_DATE_EPOCH's (io::environment()) when that is set, else
/// 1970-01-01 (the reproducible-builds convention), in place and of the same length, so that the cross-reference
/// offsets hold. Throws std::runtime_error when the file cannot be read or written.
void make_pdf_reproducible(const std::string& path);

/// Reads an 8-bit RGBA/RGB PNG (for golden-image tests). Throws std::runtime_error.
Image read_png(const std::string& path, double* dpi = nullptr);

}  // namespace cmgatlas::render
