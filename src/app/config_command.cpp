#include <set>
#include <sstream>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

// The keys of a resolved scenario's TOML, each as "section.key = value" (scenario_to_toml writes one key a line).
std::vector<std::string> key_lines(const std::string& toml) {
  std::vector<std::string> keys;
  std::istringstream in(toml);
  std::string section, line;
  while (std::getline(in, line)) {
    if (line.size() > 2 && line.front() == '[' && line.back() == ']') section = line.substr(1, line.size() - 2) + ".";
    const size_t eq = line.find(" = ");
    const bool is_key = eq != std::string::npos && eq > 0 &&
                        line.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") == eq;
    if (is_key) keys.push_back(section + line);
  }
  return keys;
}

// The one line that ends `config --check`, a TOML comment so that the output stays a scenario file: the file is
// valid, how many keys it resolves to, how many of them differ from its preset's, its array and map angles.
std::string check_line(const std::string& path, const Scenario& s, const std::string& toml) {
  const std::vector<std::string> keys = key_lines(toml);
  const std::vector<std::string> preset_keys = key_lines(scenario_to_toml(builtin_scenario(s.preset)));
  const std::set<std::string> preset(preset_keys.begin(), preset_keys.end());
  long long changed = 0;
  for (const std::string& k : keys) changed += preset.count(k) == 0;
  return "# " + path + ": valid scenario (" + count_text(static_cast<long long>(keys.size()), "key") + ", " +
         std::to_string(changed) + " of them differing from preset " + s.preset + "; " + array_label(s.array) +
         " array, " + count_text(static_cast<long long>(s.map.angles_deg.size()), "map angle") + ")\n";
}

}  // namespace

int config_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas config", "Print or check a scenario");
  options.add_options()("print", "print the scenario as TOML")("preset", "built-in scenario: table2 or table5",
                                                               cxxopts::value<std::string>()->default_value("table2"))(
      "check", "validate a TOML file and print it resolved, then one line saying that it is valid",
      cxxopts::value<std::string>())("h,help", "this help");
  const auto r = parse_options(options, "cmgatlas config", args);
  if (r.count("help")) return out << options.help(), 0;
  if (r.count("check")) {
    const std::string path = r["check"].as<std::string>();
    const Scenario s = scenario_from_file(path);
    const std::string toml = scenario_to_toml(s);
    out << toml << check_line(path, s, toml);
    return 0;
  }
  if (!r.count("print")) throw InputError("cmgatlas config: expected --print [--preset NAME] or --check FILE");
  const Scenario s = with_flag("--preset", [&] { return builtin_scenario(r["preset"].as<std::string>()); });
  validate(s);
  out << scenario_to_toml(s);
  return 0;
}

}  // namespace cmgatlas::app
