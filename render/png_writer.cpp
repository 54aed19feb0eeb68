#include "render/png_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>

#include <png.h>

#include "io/environment.h"

namespace cmgatlas::render {

Image compose(const std::vector<Image>& panels, int cols) {
  if (panels.empty() || cols < 1) throw std::invalid_argument("compose: no panels");
  int cw = 0, ch = 0;
  for (const Image& p : panels) cw = std::max(cw, p.width), ch = std::max(ch, p.height);
  const int n = static_cast<int>(panels.size()), c = std::min(cols, n), r = (n + c - 1) / c;
  Image out;
  out.width = c * cw, out.height = r * ch;
  out.rgba.assign(static_cast<size_t>(out.width) * out.height * 4, 255);
  for (int k = 0; k < n; ++k) {
    const Image& p = panels[static_cast<size_t>(k)];
    const int x0 = (k % c) * cw + (cw - p.width) / 2, y0 = (k / c) * ch + (ch - p.height) / 2;
    for (int y = 0; y < p.height; ++y)
      std::copy_n(p.rgba.data() + static_cast<size_t>(y) * p.width * 4, static_cast<size_t>(p.width) * 4,
                  out.rgba.data() + (static_cast<size_t>(y0 + y) * out.width + x0) * 4);
  }
  return out;
}

void write_png(const std::string& path, const Image& img, double dpi) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) throw std::runtime_error("cannot write " + path);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) throw std::runtime_error("libpng could not start");
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng failed writing " + path);
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, img.width, img.height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  const auto ppm = static_cast<png_uint_32>(std::lround(dpi / 0.0254));
  png_set_pHYs(png, info, ppm, ppm, PNG_RESOLUTION_METER);
  png_set_compression_level(png, 3);  // fast: a 1600×1200 figure is written well under 0.1 s
  png_write_info(png, info);
  for (int y = 0; y < img.height; ++y)
    png_write_row(png, const_cast<png_bytep>(img.rgba.data() + static_cast<size_t>(y) * img.width * 4));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

Image read_png(const std::string& path, double* dpi) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw std::runtime_error("cannot read " + path);
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) throw std::runtime_error("libpng could not start");
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("libpng failed reading " + path);
  }
  png_init_io(png, f.get());
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  Image img;
  img.width = static_cast<int>(png_get_image_width(png, info));
  img.height = static_cast<int>(png_get_image_height(png, info));
  img.rgba.resize(static_cast<size_t>(img.width) * img.height * 4);
  for (int y = 0; y < img.height; ++y)
    png_read_row(png, img.rgba.data() + static_cast<size_t>(y) * img.width * 4, nullptr);
  if (dpi) {
    png_uint_32 xr = 0, yr = 0;
    int unit = 0;
    *dpi = png_get_pHYs(png, info, &xr, &yr, &unit) && unit == PNG_RESOLUTION_METER ? xr * 0.0254 : 0.0;
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return img;
}

void make_pdf_reproducible(const std::string& path) {
  std::string pdf;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + path);
    pdf.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::string key = "/CreationDate (D:";
  const size_t at = pdf.find(key);
  if (at == std::string::npos) return;
  const size_t from = at + key.size(), to = pdf.find(')', from);
  if (to == std::string::npos || to - from != 15) return;  // cairo's YYYYMMDDHHMMSSZ
  std::time_t t = 0;
  if (const auto& e = io::environment().source_date_epoch; e && !e->empty())
    t = static_cast<std::time_t>(std::strtoll(e->c_str(), nullptr, 10));
  std::tm utc{};
  gmtime_r(&t, &utc);
  char date[16];
  std::strftime(date, sizeof date, "%Y%m%d%H%M%SZ", &utc);
  pdf.replace(from, 15, date, 15);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << pdf;
  if (!out.flush()) throw std::runtime_error("cannot write " + path);
}

}  // namespace cmgatlas::render
