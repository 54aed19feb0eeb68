#pragma once

#include <string>
#include <vector>

#include <cxxopts.hpp>

namespace cmgatlas::app {

/// Parses a command's arguments with cxxopts; rejects stray positional arguments with InputError.
cxxopts::ParseResult parse_options(cxxopts::Options& options, const std::string& program,
                                   const std::vector<std::string>& args);

}  // namespace cmgatlas::app
