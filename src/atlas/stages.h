#pragma once

// The atlas's single stages: the envelope and the maneuver in one direction, the meshes, the time-optimal solve, the
// trajectory modification, the attitude control simulation, the figures and the time-map surfaces.
#include "atlas/stages/figures.h"
#include "atlas/stages/meshes.h"
#include "atlas/stages/modification.h"
#include "atlas/stages/optimal_solve.h"
#include "atlas/stages/plot_figure.h"
#include "atlas/stages/point_queries.h"
#include "atlas/stages/render_figure.h"
#include "atlas/stages/simulation.h"
#include "atlas/stages/timemap_surface.h"
