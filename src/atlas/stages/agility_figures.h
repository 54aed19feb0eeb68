#pragma once

#include <string>
#include <vector>

#include "agility/agility_model.h"
#include "atlas/agility/agility_compute.h"
#include "atlas/stages/figures.h"
#include "mesh/colormap.h"
#include "render/plot2d.h"

namespace cmgatlas::atlas {

/// The figures of an agility model (issue 35), drawn by the time maps' paths: heat maps on the model's own
/// latitude-longitude grid (render::plot_heatmaps) and a surface on an icosphere (draw_surface_figure).

/// An angle [deg] of the envelope as its texts give it: one decimal, or 3 significant digits under 1 deg (a tiny T).
std::string reach_text(double angle_deg);

/// The agility envelope as heat maps: per row of agility_envelope() a panel of the reach [deg] of every direction
/// over latitude × longitude, all panels in one colour range (the least to the largest reach), each titled with its
/// T and the row's worst and area-weighted mean.
std::vector<render::HeatmapPanel> agility_envelope_panels(const AgilityData& model,
                                                          const std::vector<EnvelopeRow>& rows);

/// The eigen-axis comparison as heat maps: per angle of `angles_deg` (each one of the model's) a panel of
/// T / T_eigen_axis [-] per direction (T of the model's kind; a cell where either solve did not verify left blank),
/// all in one colour range, each titled with the angle and the cells' mean, least and largest (eigen_axis_ratios).
/// Throws InputError naming "model" when the model has no eigen-axis table, "angles_deg" for an angle not in it.
std::vector<render::HeatmapPanel> agility_ratio_panels(const AgilityData& model, const std::vector<double>& angles_deg);

/// The angles a ratio map shows when none are given: the model's angles nearest 30, 90 and 180 deg (each once).
std::vector<double> default_ratio_angles_deg(const AgilityData& model);

/// The agility envelope for one T as a surface: r(ê) = reach_deg(ê, T_s) · ê [deg] on the icosphere of `level`
/// (the model's interpolant between its directions), coloured by the reach, its caption the worst and the
/// area-weighted mean over the model's directions (agility_envelope). Throws InputError naming "T_s" unless T_s > 0.
SurfaceFigure agility_surface_figure(const AgilityModel& model, double T_s, int level, const Colormap& colormap);

/// The T of a surface when none is given: the middle one of default_envelope_times_s.
double default_surface_time_s(const AgilityModel& model);

}  // namespace cmgatlas::atlas
