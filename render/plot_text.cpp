// PLplot's text measured for plot2d's layout (plot_text.h).
#include "render/plot_text.h"

#include <cctype>

#include "render/overlay.h"
#include "render/print_size.h"

namespace cmgatlas::render {

double plplot_text_em(const std::string& s) {
  static const std::string latin = "abgdezyhiklmncoprstufxqw";
  static const std::string greek = "αβγδεζηθικλμνξοπρστυφχψω";  // two bytes each in UTF-8
  const FontMetrics& m = overlay_font_metrics();
  double w = 0.0, scale = 1.0;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '#' && i + 1 < s.size()) {
      const char c = s[i + 1];
      if (c == 'd') scale *= 0.75;
      if (c == 'u') scale /= 0.75;
      if (c == 'g' && i + 2 < s.size()) {
        const size_t k = latin.find(static_cast<char>(std::tolower(s[i + 2])));
        w += scale * m.width(k == std::string::npos ? "o" : greek.substr(2 * k, 2));
        ++i;
      }
      if (c == '#') w += scale * m.width("#");
      ++i;
      continue;
    }
    const unsigned char b = static_cast<unsigned char>(s[i]);
    const size_t n = b < 0x80 ? 1 : b < 0xE0 ? 2 : b < 0xF0 ? 3 : 4;
    w += scale * m.width(s.substr(i, n));
    i += n - 1;
  }
  return w;
}

}  // namespace cmgatlas::render
