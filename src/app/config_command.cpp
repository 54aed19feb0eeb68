#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "errors/input_error.h"

namespace cmgatlas::app {

int config_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas config", "Print or check a scenario");
  options.add_options()("print", "print the scenario as TOML")("preset",
                                                               "built-in scenario: table2 (default) or table5",
                                                               cxxopts::value<std::string>()->default_value("table2"))(
      "check", "validate a TOML file and print it resolved", cxxopts::value<std::string>())("h,help", "this help");
  const auto r = parse_options(options, "cmgatlas config", args);
  if (r.count("help")) return out << options.help(), 0;
  if (r.count("check")) {
    out << scenario_to_toml(scenario_from_file(r["check"].as<std::string>()));
    return 0;
  }
  if (!r.count("print")) throw InputError("cmgatlas config: expected --print [--preset NAME] or --check FILE");
  const Scenario s = builtin_scenario(r["preset"].as<std::string>());
  validate(s);
  out << scenario_to_toml(s);
  return 0;
}

}  // namespace cmgatlas::app
