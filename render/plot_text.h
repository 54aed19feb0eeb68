#pragma once

#include <string>

namespace cmgatlas::render {

/// PLplot text's width in ems, from the overlay font's advances (the cairo drivers draw the same DejaVu Sans):
/// "#gx" is a Greek letter, "#d" ... "#u" a subscript at 75%, "##" a '#'. For plot2d's layout (internal).
double plplot_text_em(const std::string& text);

}  // namespace cmgatlas::render
