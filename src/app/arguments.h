#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <cxxopts.hpp>

#include "atlas/maps.h"
#include "atlas/stages.h"
#include "config/scenario.h"

namespace cmgatlas::app {

// The CLI's reading of its arguments: numbers, lists and vectors, the shared flag groups, the scenario and the cache
// folder. Each throws InputError naming the flag.

/// "X,Y,Z" -> vector; throws InputError naming `field`.
Eigen::Vector3d parse_vector3(const std::string& text, const std::string& field);

/// The parts of `text` between each `sep` (a trailing `sep` gives an empty last part).
std::vector<std::string> split(const std::string& text, char sep);

/// "5,10,30" -> numbers; throws InputError naming `field`.
std::vector<double> parse_number_list(const std::string& text, const std::string& field);

/// "0:180:5" or "0,1,2:10:0.5": numbers and START:STOP:STEP ranges (STOP included when the steps reach it), joined by
/// commas. Throws InputError naming `field` for a malformed item, a step that is not positive, or more than 10000
/// numbers.
std::vector<double> parse_number_ranges(const std::string& text, const std::string& field);

/// The scenario from --config (validated) or the built-in preset, with any CMG array.
Scenario load_scenario(const std::optional<std::string>& config_path, const std::string& preset = "table2");

/// The optimal-solve flags shared by `optimal` and `map --optimal`, and their parsed options.
void add_optimal_options(cxxopts::Options& options);
OptimalOptions optimal_options_from(const cxxopts::ParseResult& r);

/// The printed-size flags of figures (render, plot, report): --column single|double, --width-mm, --height-mm,
/// --font-pt and --dpi, each over `size` (the command's default, which `defaults` describes in the help).
void add_print_options(cxxopts::Options& options, const std::string& defaults);
render::PrintSize print_size_from(const cxxopts::ParseResult& r, render::PrintSize size = {});

/// The stage cache folder of --cache, else the default (XDG_CACHE_HOME/cmgatlas or ~/.cache/cmgatlas).
std::filesystem::path cache_dir_flag(const cxxopts::ParseResult& r);

}  // namespace cmgatlas::app
