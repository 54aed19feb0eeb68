#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace cmgatlas::atlas {
struct MapRequest;
}

namespace cmgatlas::app {

/// Each command takes its arguments after the command word(s) and writes its result to `out`. Bad input throws
/// InputError before any file is written.
int envelope_command(const std::vector<std::string>& args, std::ostream& out);
int maneuver_command(const std::vector<std::string>& args, std::ostream& out);
int map_command(const std::vector<std::string>& args, std::ostream& out);
/// `agility` (the agility model for planners) and `slew-time` (its slew times), agility_command.cpp.
int agility_command(const std::vector<std::string>& args, std::ostream& out);
int slew_time_command(const std::vector<std::string>& args, std::ostream& out);
/// The `cmgatlas map` arguments that compute `request`, the spacecraft coming from the same --config: grid, angles,
/// mode, attitude and the optimal options (`report --plan-maps` prints them for jobs run elsewhere); with
/// `name_array`, --array too, for a map of another array than the config's (report --arrays).
std::vector<std::string> map_command_args(const atlas::MapRequest& request, bool name_array = false);
int bench_command(const std::vector<std::string>& args, std::ostream& out);
/// `bench robust`: verified share of optimal solves over seeded random scenarios (bench_robust.cpp).
int bench_robust(const std::vector<std::string>& args, std::ostream& out);
int mesh_command(const std::vector<std::string>& args, std::ostream& out);
int optimal_command(const std::vector<std::string>& args, std::ostream& out);
int merge_command(const std::vector<std::string>& args, std::ostream& out);
int modify_command(const std::vector<std::string>& args, std::ostream& out);
int simulate_command(const std::vector<std::string>& args, std::ostream& out);
int render_command(const std::vector<std::string>& args, std::ostream& out);
int plot_command(const std::vector<std::string>& args, std::ostream& out);
int report_command(const std::vector<std::string>& args, std::ostream& out);
int cache_command(const std::vector<std::string>& args, std::ostream& out);
int config_command(const std::vector<std::string>& args, std::ostream& out);

/// Dispatches `cmgatlas COMMAND ...`.
int run(int argc, char** argv, std::ostream& out);

}  // namespace cmgatlas::app
