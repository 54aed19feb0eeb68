#include <iomanip>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "cmg/envelope.h"
#include "config/scenario.h"
#include "errors/input_error.h"

namespace cmgatlas::app {

int envelope_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas envelope",
                           "CMG momentum envelope in one direction (Table 1 for the roof; any array of --config's "
                           "[array] by its support function)");
  options.add_options()("dir", "direction X,Y,Z (any non-zero length)", cxxopts::value<std::string>())(
      "config", "scenario TOML (default: built-in Table 2)", cxxopts::value<std::string>())("json", "print JSON")(
      "h,help", "this help");
  const auto r = parse_options(options, "cmgatlas envelope", args);
  if (r.count("help")) return out << options.help(), 0;
  if (!r.count("dir")) throw InputError("--dir: required (X,Y,Z)");
  const Eigen::Vector3d dir = parse_vector3(r["dir"].as<std::string>(), "--dir");
  validate_axis(dir, "--dir");
  const Scenario s =
      load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table2");
  const double hw = s.spacecraft.hw_Nms;
  // The roof by Table 1 (the fast path, with its envelope type); any other array by its support function.
  const bool roof = s.array.is_roof();
  const EnvelopeRadius env = roof ? envelope_radius(dir, hw) : EnvelopeRadius{};
  const double h_env = roof ? env.h_env_Nms : to_cmg_array(s.array).envelope_radius(dir, hw);
  if (r.count("json")) {
    nlohmann::json j = {{"dir", {dir[0] / dir.norm(), dir[1] / dir.norm(), dir[2] / dir.norm()}},
                        {"h_env_Nms", h_env},
                        {"h_env_over_hw", h_env / hw},
                        {"type", roof ? nlohmann::json(std::string(to_string(env.type))) : nlohmann::json(nullptr)},
                        {"array", s.array.kind},
                        {"hw_Nms", hw}};
    if (s.array.kind == "pyramid") j["skew_deg"] = s.array.skew_deg;
    out << j.dump(2) << "\n";
  } else {
    out << std::setprecision(10) << "h_env_Nms " << h_env << "\n";
    if (roof)
      out << "type " << to_string(env.type) << "\n";
    else
      out << "array " << s.array.kind << "\n";
  }
  return 0;
}

}  // namespace cmgatlas::app
