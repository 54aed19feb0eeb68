pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)
# Dear ImGui: Debian's static libimgui (and the stb it needs) through pkg-config; only overlay.cpp includes it.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
# cairo (libcairo2-dev) writes the 3-D figures as PDF: only pdf_figure.cpp includes it.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)

add_library(cmgatlas_render STATIC
  axis_range.cpp
  camera.cpp
  figure.cpp
  gl_context.cpp
  gl_functions.cpp
  pdf_figure.cpp
  overlay.cpp
  plot2d.cpp
  plot_text.cpp
  print_size.cpp
  png_writer.cpp)
add_library(cmgatlas::render ALIAS cmgatlas_render)
target_include_directories(cmgatlas_render PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${OSMESA_INCLUDE_DIR})
# libOSMesa is opened with dlopen at run time, so a missing OSMesa is reported, not a load failure.
target_link_libraries(cmgatlas_render
  PUBLIC cmgatlas::mesh
  PRIVATE cmgatlas::io PkgConfig::IMGUI PkgConfig::PNG PkgConfig::PLPLOT PkgConfig::CAIRO ${CMAKE_DL_LIBS})
