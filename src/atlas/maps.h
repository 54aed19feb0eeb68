#pragma once

// The atlas's maps: the approximate and time-optimal maps over rotation axes, their tables and output folders, maps
// imported from a folder (a Slurm run's), and the time-map slices that figures draw.
#include "atlas/maps/map_compute.h"
#include "atlas/maps/map_import.h"
#include "atlas/maps/map_output.h"
#include "atlas/maps/map_table.h"
#include "atlas/maps/optimal_map.h"
#include "atlas/maps/timemap_source.h"
